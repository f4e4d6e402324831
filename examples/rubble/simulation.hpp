#pragma once
// The rubble scene in motion: blocks bonded by the mixed-mode TSLC cohesive law (seed 001 eq
// 8-11), free blocks in Hertz contact with friction decay (eq 21) and 20 % contact damping,
// buoyancy, drag and gravity on the 8 corner nodes of each block (eq 18-20), mass damping
// (eq 22), the outer ring driven at the drift speed, and the rigid lighthouse whose 9 panels
// record the force normal to their faces. Leapfrog with rotations from the scene kit.
//
// A block meets the lighthouse with its box footprint, not its contact sphere: the part the wall
// has entered crushes at C_x over the block's height times the wall's chord inside the footprint
// (seed 001 eq 6-7 over the true contact area), behind a stiff elastic spring E* H; friction is
// the ice-structure set. The contact dashpot damps only the elastic overlap, so it adds nothing
// while a block crushes. A block crushed through its extent is eroded.
//
// The scene is integrated in the frame that drifts with the field (Galilean): the field starts at
// rest, its driven ring is held at rest, and the lighthouse moves at -V along Y. Positions of
// blocks at rest then never accumulate rounding (bond separations are fractions of a mm on
// coordinates of tens of m: in float a moving field would tear itself apart), and the water's
// forces (drag, mass damping) use the ground velocity v + V e_y.
//
// Order of one step (fixed, so 1 thread == 2 threads bit for bit):
//   forces reset; bonds (parallel over bonds); contacts (parallel over pairs); assembly per
//   block in ascending interaction order; structure, hydro, mass damping (parallel over blocks,
//   each writing its own slot); panel sums in block order; leapfrog; failed bonds dropped; the
//   contact list rebuilt when a block has moved half the search margin or a bond has failed.
#include "field.hpp"
#include "lighthouse.hpp"
#include "materials.hpp"

#include <scene/integrator.hpp>
#include <scene/interactions.hpp>
#include <scene/neighbours.hpp>
#include <scene/parallel.hpp>
#include <scene/particles.hpp>

#include <icefrac/contact/contact.hpp>
#include <icefrac/hydro/buoyancy_drag.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace icefrac::rubble {

template <class T> struct RunOptions {
  T drift_speed = T(0.25);     ///< V [m/s] of the field (driven ring and initial state) over the ground
  T mass_scaling = T(1);       ///< inertial mass / physical mass [-] >= 1 (weight and buoyancy use the physical mass)
  T dt_safety = T(0.5);       ///< fraction of the stable step 2/omega_max [-]
  bool structure = true;       ///< the lighthouse is there
  int intfail = 4;             ///< failed points (of 4) that delete a bond (LS-DYNA INTFAIL)
  T scatter = T(0);            ///< bond strengths scaled by a factor uniform in [1 - s, 1 + s] [-]
  unsigned long long seed = 1; ///< for the scatter
  T gravity = T(9.81);         ///< [m/s^2]
  bool crushing = true;        ///< bulk compressive strength C_x caps compression (seed 001 eq 6-7)
  T erosion = T(1);            ///< a block crushed against the structure through this fraction of its extent is eroded [-]
};

template <class T> struct BondState {
  int face = -1;
  std::array<CohesiveState<T>, 4> point{};
  T dissipated = T(0); ///< this step [J]
  T work = T(0);       ///< this step: force times separation increment [J]
  T crushed = T(0);    ///< this step: plastic work of compression [J]
  std::array<Vec3<T>, 4> last{Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero()}; ///< separation at the previous step [m]
  std::array<T, 4> closure{T(0), T(0), T(0), T(0)}; ///< plastic normal closure of each point (<= 0) [m]
  std::array<Vec3<T>, 4> last_force{Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero()}; ///< on i at the previous step [N]
};

template <class T> struct ContactState {
  TangentialSpring<T, 3> spring{};
  T plastic = T(0); ///< crushed overlap [m]: the elastic overlap is the overlap minus this
};

/// Overlap [m] at which a Hertz contact of effective modulus E* [Pa] and radius R* [m] carries F [N].
template <class T> T hertz_overlap(T F, T E_star, T R) noexcept {
  return std::cbrt(std::pow(T(3) * F / (T(4) * E_star * std::sqrt(R)), T(2)));
}

template <class T> using ContactLaw = Contact<HertzNormal<T>, Friction<T>, ViscousDamping<T>>;
template <class T> using WallLaw = Contact<LinearNormal<T>, Friction<T>, ViscousDamping<T>>;

template <class T> class Rubble {
public:
  using Panels = std::array<T, panel_count>;

  Rubble(Field<T> field, const RubbleMaterial<T>& material, const RunOptions<T>& options)
      : field_(std::move(field)), mat_(material), opt_(options),
        block_contact_(mat_.block_block(), mat_.friction_ice_ice(), ViscousDamping<T>::make(mat_.contact_damping)),
        hydro_(field_.spec.water_density, field_.spec.density, T(drag_coefficient), options.gravity) {
    check::require(std::isfinite(opt_.mass_scaling) && opt_.mass_scaling >= T(1), "mass_scaling", opt_.mass_scaling, "[1, inf)");
    check::open("dt_safety", opt_.dt_safety, T(0), T(1), "(0, 1)");
    check::require(opt_.intfail >= 1 && opt_.intfail <= 4, "intfail", T(opt_.intfail), "{1, 2, 3, 4}");
    check::half_open("scatter", opt_.scatter, T(0), T(1), "[0, 1)");
    check::finite("drift_speed", opt_.drift_speed);
    check::positive("erosion", opt_.erosion, "(0, inf) of the block size");
    build();
  }

  // --- the run ---
  void step() {
    scene::reset_forces(p_);
    bond_forces();
    contact_forces();
    body_forces();
    scene::leapfrog(p_, newton_, dt_);
    ++steps_;
    time_ = dt_ * T(steps_);
    structure_y_ = -opt_.drift_speed * dt_ * T(steps_); // no accumulated rounding
    const std::size_t before = bonds_.size();
    bonds_.compact();
    if (bonds_.size() != before) bonded_dirty_ = true;
    if (bonded_dirty_ || moved_beyond_margin()) search();
  }

  // --- what a driver or a test reads ---
  T time() const noexcept { return time_; }
  /// Where the lighthouse axis is in the field's frame: (0, structure_y, 0) [m].
  T structure_y() const noexcept { return structure_y_; }
  /// Velocity of block q over the ground [m/s].
  Vec3<T> ground_velocity(std::size_t q) const noexcept { return p_.velocity[q] + drift(); }
  Vec3<T> drift() const noexcept { return Vec3<T>(T(0), opt_.drift_speed, T(0)); }
  T dt() const noexcept { return dt_; }
  long steps() const noexcept { return steps_; }
  const Field<T>& field() const noexcept { return field_; }
  const RubbleMaterial<T>& material() const noexcept { return mat_; }
  const scene::Particles<T>& particles() const noexcept { return p_; }
  scene::Particles<T>& particles() noexcept { return p_; }
  std::size_t bonds() const noexcept { return bonds_.size(); }
  std::size_t initial_bonds() const noexcept { return field_.faces.size(); }
  std::size_t contacts() const noexcept { return contacts_.size(); }
  const Panels& panel_forces() const noexcept { return panels_; } ///< this step, [N], pressing each panel
  Vec3<T> structure_force() const noexcept { return structure_force_; } ///< on the structure, all contacts [N]
  T bond_dissipation() const noexcept { return bond_dissipated_; } ///< cumulative [J]
  T bond_work() const noexcept { return bond_work_; }                ///< cumulative work into bonds [J]
  T physical_mass(std::size_t q) const noexcept { return mass_phys_[q]; }
  T crushing_dissipation() const noexcept { return crush_dissipated_; } ///< cumulative, bonds and structure [J]
  std::size_t eroded() const noexcept {
    std::size_t n = 0;
    for (auto e : eroded_) n += e;
    return n;
  }
  bool is_eroded(std::size_t q) const noexcept { return eroded_[q] != 0; }
  const BondLaw<T>& law(int face) const noexcept { return laws_[std::size_t(face)]; }
  /// Failed bond points of each block [-], for pictures.
  std::vector<double> broken_fraction() const {
    std::vector<double> alive(p_.size(), 0), total(p_.size(), 0), out(p_.size(), 0);
    for (const Face<T>& f : field_.faces) {
      total[std::size_t(f.i)] += 4;
      total[std::size_t(f.j)] += 4;
    }
    for (std::size_t k = 0; k < bonds_.size(); ++k) {
      int ok = 0;
      for (const auto& s : bonds_.state[k].point) ok += s.failed ? 0 : 1;
      alive[std::size_t(bonds_.pair[k].i)] += ok;
      alive[std::size_t(bonds_.pair[k].j)] += ok;
    }
    for (std::size_t q = 0; q < p_.size(); ++q) out[q] = total[q] > 0 ? 1.0 - alive[q] / total[q] : 0.0;
    return out;
  }

  /// Buoyancy, drag and gravity of block q in its current pose (seed 001 eq 18-20 on the 8
  /// corner nodes): force [N] and torque about the centre [N m].
  std::pair<Vec3<T>, Vec3<T>> hydro(std::size_t q) const noexcept {
    const Block<T>& b = field_.blocks[q];
    const Mat3<T> R = p_.orientation[q].toRotationMatrix();
    Vec3<T> F = Vec3<T>::Zero(), M = Vec3<T>::Zero();
    for (int c = 0; c < 8; ++c) {
      const Vec3<T> local((c & 1) ? b.half[0] : -b.half[0], (c & 2) ? b.half[1] : -b.half[1], (c & 4) ? b.half[2] : -b.half[2]);
      const Vec3<T> arm = R * local;
      const T vz = (p_.velocity[q] + p_.angular_velocity[q].cross(arm))[2];
      const HydroForce<T> h = hydro_.hex_node((c & 4) ? HexFace::top : HexFace::bottom, p_.position[q][2] + arm[2],
                                              T(2) * b.half[0], T(2) * b.half[1], T(2) * b.half[2], vz);
      const Vec3<T> f(T(0), T(0), h.total);
      F += f;
      M += arm.cross(f);
    }
    return {F, M};
  }

private:
  void build() {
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
      if (b.boundary) p_.prescribe(q, Vec3<T>::Zero()); // at rest in the drifting frame
    }
    // one law per face (the strength scatter makes each its own)
    std::mt19937_64 rng(opt_.seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    laws_.reserve(field_.faces.size());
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
      laws_.push_back(m.bond_law(f.distance, G_scale));
      BondState<T> s;
      s.face = int(k);
      bonds_.add({f.i, f.j}, s);
    }
    wall_springs_.assign(n, {});
    touches_.assign(n, 0);
    panel_part_.assign(n, Panels{});
    wall_law_.clear();
    wall_law_.reserve(n);
    for (std::size_t q = 0; q < n; ++q)
      wall_law_.push_back(WallLaw<T>(LinearNormal<T>::make(wall_stiffness(q)), mat_.friction_ice_structure(),
                                     ViscousDamping<T>::make(mat_.contact_damping)));
    wall_force_.assign(n, Vec3<T>::Zero());
    crush_.assign(n, T(0));
    crush_step_.assign(n, T(0));
    eroded_.assign(n, 0);
    face_area_.resize(n);
    for (std::size_t q = 0; q < n; ++q) face_area_[q] = T(4) * field_.blocks[q].half[0] * field_.blocks[q].half[2];
    newton_ = scene::Newton<T>::make(T(0));
    // cubes have isotropic inertia but their bond arms must turn: orientations always integrated
    // (the kit's flag was renamed orient_spheres -> orientations; accept either)
    if constexpr (requires(scene::Newton<T>& nw) { nw.orient_spheres = true; }) newton_.orient_spheres = true;
    else newton_.orientations = true;
    margin_ = T(0.2) * min_contact_radius();
    dt_ = stable_step();
    search();
  }

  /// Block q's footprint relative to the lighthouse axis and its vertical extent H [m]. The
  /// footprint is the rectangle of the two local axes away from the one nearest the vertical,
  /// turned by their yaw (a tilt shortens it by cos(tilt): ignored, rubble tilts little).
  std::pair<Footprint<T>, T> footprint(std::size_t q) const noexcept {
    const Mat3<T> R = p_.orientation[q].toRotationMatrix();
    int k = 0;
    for (int c = 1; c < 3; ++c)
      if (std::abs(R(2, c)) > std::abs(R(2, k))) k = c;
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    T ux = R(0, a), uy = R(1, a);
    const T len = std::hypot(ux, uy);
    if (len > T(0)) {
      ux /= len;
      uy /= len;
    } else {
      ux = T(1);
      uy = T(0);
    }
    const Vec3<T>& h = field_.blocks[q].half;
    return {{p_.position[q][0], p_.position[q][1] - structure_y_, ux, uy, h[a], h[b]}, T(2) * h[k]};
  }

  /// The elastic stiffness of block q against the wall [N/m]: E* H, a block pressed over its
  /// height (its elastic indentation is a small fraction of the crushing depth).
  T wall_stiffness(std::size_t q) const noexcept {
    return mat_.block_structure().effective_modulus() * T(2) * field_.blocks[q].half[2];
  }

  T min_contact_radius() const noexcept {
    T r = std::numeric_limits<T>::infinity();
    for (const auto& b : field_.blocks) r = std::min(r, b.contact_radius);
    return r;
  }

  /// dt = safety 2/omega_max with omega_max^2 <= 2 sum(k)/m (Gershgorin on the bond springs of
  /// each block, translations) and 2 sum(k |arm|^2)/I_min (rotations), plus the heave spring.
  T stable_step() const {
    const std::size_t n = p_.size();
    std::vector<T> kt(n, T(0)), kr(n, T(0));
    for (std::size_t k = 0; k < field_.faces.size(); ++k) {
      const Face<T>& f = field_.faces[k];
      const BondLaw<T>& law = laws_[k];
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

  void bond_forces() {
    const auto& faces = field_.faces;
    bonds_.compute(p_, [&](std::size_t, const scene::Pair& pr, BondState<T>& s) {
      scene::PairForce<T> out;
      const Face<T>& f = faces[std::size_t(s.face)];
      const BondLaw<T>& law = laws_[std::size_t(s.face)];
      const std::size_t i = std::size_t(pr.i), j = std::size_t(pr.j);
      s.dissipated = T(0);
      s.work = T(0);
      s.crushed = T(0);
      if (eroded_[i] || eroded_[j]) { // a block crushed away takes its bonds with it
        out.keep = false;
        return out;
      }
      const Mat3<T> Ri = p_.orientation[i].toRotationMatrix(), Rj = p_.orientation[j].toRotationMatrix();
      Vec3<T> n0 = Vec3<T>::Zero();
      n0[f.axis] = field_.blocks[j].centre[f.axis] > field_.blocks[i].centre[f.axis] ? T(1) : T(-1);
      Vec3<T> n = Ri * n0 + Rj * n0;
      n.normalize();
      std::array<Vec3<T>, 4> at;
      std::array<Vec3<T>, 4> force;
      Vec3<T> centre = Vec3<T>::Zero(), total = Vec3<T>::Zero();
      const T cap = mat_.compressive * f.area / T(4); // C_x on the point's share of the face [N]
      int failed = 0;
      for (int q = 0; q < 4; ++q) {
        const Vec3<T> ai = p_.position[i] + Ri * f.points[std::size_t(q)].arm_i;
        const Vec3<T> aj = p_.position[j] + Rj * f.points[std::size_t(q)].arm_j;
        at[std::size_t(q)] = (ai + aj) / T(2);
        centre += at[std::size_t(q)] / T(4);
        force[std::size_t(q)].setZero();
        CohesiveState<T>& st = s.point[std::size_t(q)];
        if (st.failed) {
          ++failed;
          continue;
        }
        const Vec3<T> d = aj - ai;
        const T dn = d.dot(n);
        const Vec3<T> dt = d - dn * n;
        const T dtn = dt.norm();
        T& closure = s.closure[std::size_t(q)];
        CohesiveBondResult<T> r = law.update(st, Vec3<T>(dtn, T(0), dn - closure), f.area / T(4));
        if (r.status != Status::ok) continue; // non-finite pose: no force, state kept
        if (opt_.crushing && r.force[2] < -cap) { // the bulk yields in compression at C_x (perfectly plastic)
          const T elastic = -cap / (law.compression_stiffness() * f.area / T(4));
          const T next = dn - elastic;
          s.crushed += cap * (closure - next); // closure only grows more negative here
          closure = next;
          r.force[2] = -cap;
        }
        const Vec3<T> tdir = dtn > T(0) ? Vec3<T>(dt / dtn) : Vec3<T>::Zero();
        const Vec3<T> F = r.force[0] * tdir + r.force[2] * n; // on i; j feels -F
        force[std::size_t(q)] = F;
        total += F;
        s.dissipated += r.dissipated;
        // work into the bond on this step's separation increment (trapezoidal rule)
        s.work += (F + s.last_force[std::size_t(q)]).dot(d - s.last[std::size_t(q)]) / T(2);
        s.last[std::size_t(q)] = d;
        s.last_force[std::size_t(q)] = F;
        st = r.state;
        if (st.failed) ++failed;
      }
      out.force = total;
      out.point = centre;
      Vec3<T> moment = Vec3<T>::Zero();
      for (int q = 0; q < 4; ++q) moment += (at[std::size_t(q)] - centre).cross(force[std::size_t(q)]);
      out.moment = moment;
      out.keep = failed < opt_.intfail;
      return out;
    });
    T dsum = 0, wsum = 0, csum = 0;
    for (std::size_t k = 0; k < bonds_.size(); ++k) {
      dsum += bonds_.state[k].dissipated;
      wsum += bonds_.state[k].work;
      csum += bonds_.state[k].crushed;
    }
    bond_dissipated_ += dsum;
    bond_work_ += wsum;
    crush_dissipated_ += csum;
    bonds_.apply(p_);
  }

  void contact_forces() {
    contacts_.compute_spheres(p_, dt_, [&](std::size_t k, const scene::SphereContact<T>& g, ContactState<T>& s) {
      scene::PairForce<T> out;
      out.point = g.point;
      if (!(g.penetration > T(0))) {
        s.spring = {};
        return out;
      }
      const scene::Pair pr = contacts_.pair[k];
      const std::size_t i = std::size_t(pr.i), j = std::size_t(pr.j);
      if (eroded_[i] || eroded_[j]) return out;
      const T ri = p_.radius[i], rj = p_.radius[j];
      const T arm_i = ri - g.penetration / T(2), arm_j = rj - g.penetration / T(2);
      const Vec3<T> vi = p_.velocity[i] + p_.angular_velocity[i].cross(arm_i * g.normal);
      const Vec3<T> vj = p_.velocity[j] + p_.angular_velocity[j].cross(-arm_j * g.normal);
      const Vec3<T> rel = vi - vj; // body 1 (i) with respect to body 2 (j)
      ContactKinematics<T, 3> kin;
      kin.effective_radius = effective_radius(ri, rj);
      T elastic = g.penetration - s.plastic;
      bool crushing = false;
      if (opt_.crushing && elastic > T(0)) { // crushing at C_x over the smaller block's face
        const T cap = mat_.compressive * std::min(face_area_[i], face_area_[j]);
        const T limit = hertz_overlap(cap, block_contact_.normal().effective_modulus(), kin.effective_radius);
        if (elastic > limit) {
          s.plastic = g.penetration - limit;
          elastic = limit;
          crushing = true;
        }
      }
      if (!(elastic > T(0))) {
        s.spring = {};
        return out;
      }
      kin.overlap = elastic;
      kin.normal_speed = rel.dot(g.normal); // i moving toward j closes the gap
      // the dashpot damps the elastic overlap: while the contact crushes that overlap stays put,
      // so no damping force adds to the crushing strength
      if (crushing) kin.normal_speed = std::min(kin.normal_speed, T(0));
      kin.tangential_velocity = rel - rel.dot(g.normal) * g.normal;
      kin.effective_mass = effective_mass(p_.mass[i], p_.mass[j]);
      const ContactResult<T, 3> r = block_contact_.update(project_spring(s.spring, Vec3<T>(g.normal)), kin, dt_);
      s.spring = r.spring;
      out.force = -r.normal_force * g.normal + r.tangential_force; // on i: pushed away from j
      return out;
    });
    contacts_.apply(p_);
  }

  void body_forces() {
    const std::ptrdiff_t n = std::ptrdiff_t(p_.size());
    const T D = mat_.mass_damping;
    scene::parallel_for(n, [&](std::ptrdiff_t qq) {
      const std::size_t q = std::size_t(qq);
      touches_[q] = 0;
      panel_part_[q].fill(T(0));
      wall_force_[q].setZero();
      crush_step_[q] = T(0);
      if (opt_.structure && !eroded_[q]) {
        const auto [plan, H] = footprint(q);
        const WallCrush<T> w = crush_footprint(plan, field_.spec.structure_radius);
        T elastic = w.depth - crush_[q];
        if (w.through) elastic = T(0);
        bool crushing = false;
        if (opt_.crushing && elastic > T(0)) { // the entered part crushes at C_x over H times the chord
          const T limit = mat_.compressive * H * w.chord / wall_law_[q].normal().stiffness();
          if (elastic > limit) {
            crushing = true;
            crush_step_[q] = mat_.compressive * H * w.chord * (elastic - limit);
            crush_[q] = w.depth - limit;
            elastic = limit;
          }
        }
        if (w.depth > T(0) && (w.through || crush_[q] > opt_.erosion * w.extent)) { // crushed through: eroded (LS-DYNA's eroding contact)
          eroded_[q] = 1;
          p_.prescribe(q, Vec3<T>::Zero());
          wall_springs_[q] = {};
          return;
        }
        if (elastic > T(0)) {
          const Vec3<T> nw(w.normal_x, w.normal_y, T(0));
          const Vec3<T> axis(T(0), structure_y_, T(0));
          const Vec3<T> on_wall = axis + field_.spec.structure_radius * nw + Vec3<T>(T(0), T(0), p_.position[q][2]);
          const Vec3<T> arm = on_wall - p_.position[q];
          const Vec3<T> vc = ground_velocity(q) + p_.angular_velocity[q].cross(arm); // the wall is at rest on the ground
          ContactKinematics<T, 3> k;
          k.overlap = elastic;
          k.normal_speed = crushing ? std::min(-vc.dot(nw), T(0)) : -vc.dot(nw); // as for block contacts
          k.tangential_velocity = vc - vc.dot(nw) * nw;
          k.effective_radius = T(1); // ignored by the linear law
          k.effective_mass = p_.mass[q];
          const ContactResult<T, 3> r = wall_law_[q].update(project_spring(wall_springs_[q], nw), k, dt_);
          wall_springs_[q] = r.spring;
          const Vec3<T> F = r.normal_force * nw + r.tangential_force; // on the block
          p_.force[q] += F;
          p_.torque[q] += arm.cross(F);
          wall_force_[q] = -F;
          for (int i = 0; i < panel_count; ++i) { // each panel measures its share of the arc along its own normal
            const T share = panel_share(i, w.arc_from, w.arc_to);
            if (share > T(0)) {
              touches_[q] = 1;
              panel_part_[q][std::size_t(i)] = share * F.dot(Lighthouse<T>::panel_normal(i));
            }
          }
        } else {
          wall_springs_[q] = {};
        }
      }
      if (p_.blocked[q] != 0) return;
      const auto [Fh, Mh] = hydro(q);
      p_.force[q] += Fh - D * mass_phys_[q] * ground_velocity(q); // seed 001 eq 22 with the physical mass
      p_.torque[q] += Mh - D * inertia_phys_[q].cwiseProduct(p_.angular_velocity[q]);
    });
    panels_.fill(T(0));
    structure_force_.setZero();
    for (std::size_t q = 0; q < p_.size(); ++q) {
      if (touches_[q])
        for (int i = 0; i < panel_count; ++i) panels_[std::size_t(i)] += panel_part_[q][std::size_t(i)];
      structure_force_ += wall_force_[q];
      crush_dissipated_ += crush_step_[q];
    }
  }

  bool moved_beyond_margin() const noexcept {
    T worst = 0;
    for (std::size_t q = 0; q < p_.size(); ++q) worst = std::max(worst, (p_.position[q] - searched_at_[q]).squaredNorm());
    return T(4) * worst > margin_ * margin_;
  }

  void search() {
    bonded_.clear();
    bonded_.reserve(bonds_.size());
    for (const auto& pr : bonds_.pair) bonded_.push_back(pr);
    std::sort(bonded_.begin(), bonded_.end());
    const std::vector<scene::Pair>& found = searcher_.find(p_.position, p_.radius, T(1), margin_);
    scene::Interactions<T, ContactState<T>> next;
    next.reserve(found.size());
    std::size_t old = 0;
    for (const scene::Pair& pr : found) {
      if (std::binary_search(bonded_.begin(), bonded_.end(), pr)) continue;
      while (old < contacts_.size() && contacts_.pair[old] < pr) ++old;
      if (old < contacts_.size() && contacts_.pair[old] == pr) {
        next.add(pr, contacts_.state[old]);
        next.normal.back() = contacts_.normal[old];
      } else {
        next.add(pr, {});
      }
    }
    contacts_ = std::move(next);
    searched_at_ = p_.position;
    bonded_dirty_ = false;
  }

  Field<T> field_;
  RubbleMaterial<T> mat_;
  RunOptions<T> opt_;
  ContactLaw<T> block_contact_;
  BuoyancyDrag<T> hydro_;
  scene::Newton<T> newton_{};
  scene::Particles<T> p_;
  std::vector<T> mass_phys_;
  std::vector<Vec3<T>> inertia_phys_;
  std::vector<BondLaw<T>> laws_;
  scene::Interactions<T, BondState<T>> bonds_;
  scene::Interactions<T, ContactState<T>> contacts_;
  std::vector<scene::Pair> bonded_;
  scene::NeighbourSearch<T> searcher_;
  std::vector<Vec3<T>> searched_at_;
  std::vector<TangentialSpring<T, 3>> wall_springs_;
  std::vector<WallLaw<T>> wall_law_;
  std::vector<std::uint8_t> touches_;
  std::vector<Panels> panel_part_;
  std::vector<Vec3<T>> wall_force_;
  std::vector<T> crush_, crush_step_, face_area_;
  std::vector<std::uint8_t> eroded_;
  T crush_dissipated_ = 0;
  Panels panels_{};
  Vec3<T> structure_force_ = Vec3<T>::Zero();
  T margin_ = 0, dt_ = 0, time_ = 0, structure_y_ = 0, bond_dissipated_ = 0, bond_work_ = 0;
  long steps_ = 0;
  bool bonded_dirty_ = true;
};

} // namespace icefrac::rubble
