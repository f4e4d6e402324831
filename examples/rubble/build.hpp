#pragma once
// Building the rubble scene: blocks to particles, one TSLC law per distinct bonded face (with
// the strength scatter), each face's bond geometry, each block's wall contact, and the stable
// time step.
#include "simulation.hpp"

#include <array>
#include <map>
#include <random>

namespace icefrac::rubble {

/// The blocks as particles (inertial mass scaled, weight and buoyancy on the physical one), one
/// bond law per face, the wall contact of each block, the integrator, the step, the first search.
template <class T> void Rubble<T>::build() {
  const std::size_t n = field_.blocks.size();
  p_.reserve(n);
  mass_phys_.reserve(n);
  for (const Block<T>& b : field_.blocks) {
    const T m = field_.spec.density * T(8) * b.half.prod();
    const Vec3<T> e2 = b.half.cwiseProduct(b.half);
    const Vec3<T> I = m / T(3) * Vec3<T>(e2[1] + e2[2], e2[0] + e2[2], e2[0] + e2[1]); // box, half sides
    const std::size_t q = p_.add(b.centre, b.contact_radius, opt_.mass_scaling * m, opt_.mass_scaling * I);
    mass_phys_.push_back(m);
    inertia_phys_.push_back(I);
    // each corner node carries an eighth of the block: volume h_x h_y h_z, footprint h_x h_y / 2
    // (hex_node's L_ex L_ey L_ez / 8, L_ex L_ey / 8) over half the height
    columns_.push_back(hydro_.prepare(b.half[2], b.half.prod(), b.half[0] * b.half[1] / T(2)));
    if (b.boundary) p_.prescribe(q, Vec3<T>::Zero()); // at rest in the drifting frame
  }
  // the strength scatter gives each face its own strengths
  std::mt19937_64 rng(opt_.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // faces with the same strengths, distance and energy scale share one law (without scatter a
  // handful for the whole field: fewer bytes per bond-step, and one TSLC tail fit each)
  std::map<std::array<T, 4>, std::uint32_t> distinct;
  laws_.clear();
  geometry_.clear();
  geometry_.reserve(field_.faces.size());
  bonds_.reserve(field_.faces.size());
  for (std::size_t k = 0; k < field_.faces.size(); ++k) {
    const Face<T>& f = field_.faces[k];
    const T G_scale = f.axis == 2 ? T(2) * field_.blocks[std::size_t(f.i)].half[2] / field_.spec.block : T(1);
    RubbleMaterial<T> m = mat_;
    if (opt_.scatter > T(0)) {
      const T s = T(1) + opt_.scatter * T(u(rng));
      m.tensile *= s;
      m.shear *= s;
    }
    const std::array<T, 4> key{m.tensile, m.shear, f.distance, G_scale};
    const auto [at, fresh] = distinct.try_emplace(key, std::uint32_t(laws_.size()));
    if (fresh) laws_.push_back(m.bond_law(f.distance, G_scale));
    geometry_.push_back(bond_geometry(f, at->second));
    BondState<T> s;
    s.face = int(k);
    s.secant.fill(laws_[at->second].secant(T(0)));
    bonds_.add({f.i, f.j}, s);
  }
  // the lane pass reads the laws' constants side by side; a law without them (XMU != 1) leaves it to the bond-by-bond pass
  lane_laws_.clear();
  for (const BondLaw<T>& law : laws_) {
    const auto c = CohesiveLaneConstants<T>::of(law);
    if (!c) {
      lane_laws_.clear();
      break;
    }
    lane_laws_.push_back(*c);
  }
  wall_springs_.assign(n, {});
  touches_.assign(n, 0);
  near_.assign(n, 0);
  panel_part_.assign(n, Panels{});
  wall_law_.clear();
  wall_law_.reserve(n);
  for (std::size_t q = 0; q < n; ++q)
    wall_law_.push_back(WallLaw<T>(LinearNormal<T>::make(wall_stiffness(q)), mat_.friction_ice_structure(),
                                   ViscousDamping<T>::make(mat_.contact_damping)));
  wall_force_.assign(n, Vec3<T>::Zero());
  crush_.assign(n, T(0));
  crush_step_.assign(n, T(0));
  cycle_start_.assign(n, T(0));
  eroded_.assign(n, 0);
  loose_.assign(n, 0);
  through_.assign(n, 0);
  face_area_.resize(n);
  for (std::size_t q = 0; q < n; ++q) face_area_[q] = T(4) * field_.blocks[q].half[0] * field_.blocks[q].half[2];
  reach2_.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const T reach = field_.spec.structure_radius + field_.blocks[q].half.norm();
    reach2_[q] = reach * reach;
  }
  newton_ = scene::Newton<T>::make(T(0));
  newton_.orientations = true; // cubes have isotropic inertia but their bond arms must turn
  margin_ = T(0.2) * min_contact_radius();
  dt_ = stable_step();
  search();
}

/// Face f's points as a centre and two offsets (connect_faces puts point n at mid + su qu e_u +
/// sv qv e_v, su = -1, -1, +1, +1 and sv = -1, +1, -1, +1).
template <class T> BondGeometry<T> Rubble<T>::bond_geometry(const Face<T>& f, std::uint32_t law) const {
  BondGeometry<T> g;
  const int u = (f.axis + 1) % 3, v = (f.axis + 2) % 3;
  g.mid_i = (f.points[0].arm_i + f.points[3].arm_i) / T(2);
  g.mid_j = (f.points[0].arm_j + f.points[3].arm_j) / T(2);
  g.qu = (f.points[3].arm_i[u] - f.points[0].arm_i[u]) / T(2);
  g.qv = (f.points[3].arm_i[v] - f.points[0].arm_i[v]) / T(2);
  g.share = f.area / T(4);
  g.cap = mat_.compressive * f.area / T(4);
  g.sign = field_.blocks[std::size_t(f.j)].centre[f.axis] > field_.blocks[std::size_t(f.i)].centre[f.axis] ? T(1) : T(-1);
  g.law = law;
  g.axis = std::uint8_t(f.axis);
  g.u = std::uint8_t(u);
  g.v = std::uint8_t(v);
  return g;
}

/// The elastic stiffness of block q against the wall [N/m]: E* H, a block pressed over its
/// height (its elastic indentation is a small fraction of the crushing depth).
template <class T> T Rubble<T>::wall_stiffness(std::size_t q) const noexcept {
  return mat_.block_structure().effective_modulus() * T(2) * field_.blocks[q].half[2];
}

template <class T> T Rubble<T>::min_contact_radius() const noexcept {
  T r = std::numeric_limits<T>::infinity();
  for (const auto& b : field_.blocks) r = std::min(r, b.contact_radius);
  return r;
}

/// dt = safety 2/omega_max with omega_max^2 <= 2 sum(k)/m (Gershgorin on the bond springs of
/// each block, translations) and 2 sum(k |arm|^2)/I_min (rotations), plus the heave spring.
template <class T> T Rubble<T>::stable_step() const {
  const std::size_t n = p_.size();
  std::vector<T> kt(n, T(0)), kr(n, T(0));
  for (std::size_t k = 0; k < field_.faces.size(); ++k) {
    const Face<T>& f = field_.faces[k];
    const BondLaw<T>& law = laws_[geometry_[k].law];
    const T kpt = std::max(law.normal_stiffness(), law.shear_stiffness()) * f.area / T(4);
    for (const auto& pt : f.points) {
      kt[std::size_t(f.i)] += kpt;
      kt[std::size_t(f.j)] += kpt;
      kr[std::size_t(f.i)] += kpt * pt.arm_i.squaredNorm();
      kr[std::size_t(f.j)] += kpt * pt.arm_j.squaredNorm();
    }
  }
  T w2 = 0;
  for (std::size_t q = 0; q < n; ++q) {
    const Block<T>& b = field_.blocks[q];
    const T heave = hydro_.spring_stiffness(T(2) * b.half[2], T(8) * b.half.prod());
    // the wall's spring, and block contacts as stiff as Hertz at a 2 % overlap of the radius, a few at a time
    const T r = b.contact_radius;
    const T kc = wall_stiffness(q) + T(6) * T(2) * block_contact_.normal().effective_modulus() * std::sqrt(r * T(0.02) * r);
    w2 = std::max(w2, T(2) * (kt[q] + heave + kc) / p_.mass[q]);
    w2 = std::max(w2, T(2) * (kr[q] + kc * r * r) / p_.inertia[q].minCoeff());
  }
  return opt_.dt_safety * T(2) / std::sqrt(w2);
}

} // namespace icefrac::rubble
