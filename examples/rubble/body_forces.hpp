#pragma once
// The forces on each block from outside the field: the rigid lighthouse (crushing contact of the
// block's footprint, erosion, the panel shares) and the water (buoyancy, drag, gravity on the 8
// corner nodes, mass damping). Parallel over blocks, each writing its own slot; the panel and
// structure sums are taken in block order.
#include "simulation.hpp"

namespace icefrac::rubble {

template <class T> void Rubble<T>::body_forces() {
  const std::ptrdiff_t n = std::ptrdiff_t(p_.size());
  scene::parallel_for(n, [&](std::ptrdiff_t qq) {
    const std::size_t q = std::size_t(qq);
    touches_[q] = 0;
    panel_part_[q].fill(T(0));
    wall_force_[q].setZero();
    crush_step_[q] = T(0);
    near_[q] = 0;
    if (opt_.structure && !eroded_[q] && structure_contact(q)) return; // eroded on this step
    if (p_.blocked[q] != 0) return;
    water_forces(q);
  });
  // the serial passes visit only the blocks within reach of the wall: the others have no panel
  // part, wall force or crushing (zeros, which would leave the sums' bits as they are)
  if (opt_.pile_up)
    for (std::size_t q = 0; q < p_.size(); ++q)
      if (near_[q] && through_[q]) pile_up(q); // serially, in block order: each piece looks for room among the others
  panels_.fill(T(0));
  structure_force_.setZero();
  for (std::size_t q = 0; q < p_.size(); ++q) {
    if (!near_[q]) continue;
    if (touches_[q])
      for (int i = 0; i < panel_count; ++i) panels_[std::size_t(i)] += panel_part_[q][std::size_t(i)];
    structure_force_ += wall_force_[q];
    crush_dissipated_ += crush_step_[q];
  }
}

/// Block q's footprint relative to the lighthouse axis and its vertical extent H [m]. The
/// footprint is the rectangle of the two local axes away from the one nearest the vertical,
/// turned by their yaw (a tilt shortens it by cos(tilt): ignored, rubble tilts little).
template <class T> std::pair<Footprint<T>, T> Rubble<T>::footprint(std::size_t q) const noexcept {
  const Mat3<T>& R = rot_[q];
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

/// Block q against the lighthouse: the part the wall has entered crushes at C_x over H times the
/// chord (or in load-drop cycles: RunOptions::crush_cycle), behind the elastic spring; a block
/// crushed through its extent is piled up (pile_up), or eroded (LS-DYNA's eroding contact) when
/// it already was or RunOptions::pile_up is off. Returns true when q was crushed through on this
/// step.
template <class T> bool Rubble<T>::structure_contact(std::size_t q) {
  // a block farther from the axis than R plus its half diagonal cannot reach the wall: what the
  // footprint would give then (depth < 0) without computing it
  const T x = p_.position[q][0], y = p_.position[q][1] - structure_y_;
  if (x * x + y * y > reach2_[q]) {
    wall_springs_[q] = {};
    return false;
  }
  near_[q] = 1;
  const auto [plan, H] = footprint(q);
  const WallCrush<T> w = crush_footprint(plan, field_.spec.structure_radius);
  T elastic = w.depth - crush_[q];
  if (w.through) elastic = T(0);
  bool crushing = false;
  if (opt_.crushing && elastic > T(0) && cycle_) { // in load-drop cycles over H times the chord
    CrushingCycleState<T> s{crush_[q], cycle_start_[q]};
    const CrushingCycleStep<T> c = cycle_->update(w.depth, H * w.chord, wall_law_[q].normal().stiffness(), s);
    crushing = s.crushed > crush_[q];
    crush_step_[q] = c.dissipated;
    crush_[q] = s.crushed;
    cycle_start_[q] = s.cycle_start;
    elastic = c.elastic;
  } else if (opt_.crushing && elastic > T(0)) { // the entered part crushes at C_x over H times the chord
    const T limit = mat_.compressive * H * w.chord / wall_law_[q].normal().stiffness();
    if (elastic > limit) {
      crushing = true;
      crush_step_[q] = mat_.compressive * H * w.chord * (elastic - limit);
      crush_[q] = w.depth - limit;
      elastic = limit;
    }
  }
  if (w.depth > T(0) && (w.through || crush_[q] > opt_.erosion * w.extent)) {
    wall_springs_[q] = {};
    if (opt_.pile_up && !loose_[q]) {
      through_[q] = 1;
      return true;
    }
    eroded_[q] = 1;
    p_.prescribe(q, Vec3<T>::Zero());
    return true;
  }
  if (elastic > T(0)) wall_force(q, w, elastic, crushing);
  else wall_springs_[q] = {};
  return false;
}

/// Crushed ice piles up instead of vanishing (seed 001 section 5: "ice rubble accumulated above
/// and below water line", the paper's crushed bulk elements stay in the model): block q, crushed
/// through, leaves the sheet as a loose piece of rubble. Its ice is not lost: the whole block, its
/// mass and inertia, moves out of the sheet's plane beside the wall, on the top of the sheet if it
/// came from the upper half of the thickness (else under it, where it floats up against the
/// sheet), at the first height where its contact sphere overlaps no other block, moving with the
/// wall. It keeps no bond; crushed through a second time, it is eroded. The lift is an instant
/// extrusion: the work against weight and buoyancy it skips is not in the energy books.
template <class T> void Rubble<T>::pile_up(std::size_t q) {
  through_[q] = 0;
  loose_[q] = 1;
  crush_[q] = T(0);
  cycle_start_[q] = T(0);
  const Block<T>& b = field_.blocks[q];
  const T r = p_.radius[q];
  // beside the wall on the line from the axis through the block, its footprint clear of the wall
  Vec3<T> out(p_.position[q][0], p_.position[q][1] - structure_y_, T(0));
  const T len = out.norm();
  out = len > T(0) ? Vec3<T>(out / len) : Vec3<T>(T(0), T(-1), T(0));
  const T radial = field_.spec.structure_radius + std::hypot(b.half[0], b.half[1]) * T(1.01);
  const Vec3<T> plan = Vec3<T>(T(0), structure_y_, T(0)) + radial * out;
  const T bottom = -field_.spec.draft(), top = bottom + field_.spec.thickness;
  const bool above = p_.position[q][2] >= (top + bottom) / T(2);
  const T first = above ? top + b.half[2] * T(1.01) : bottom - b.half[2] * T(1.01);
  const T rise = (above ? T(2) : T(-2)) * b.half[2] * T(1.01);
  const auto clear = [&](const Vec3<T>& c) {
    for (std::size_t k = 0; k < p_.size(); ++k) {
      if (k == q || eroded_[k]) continue;
      const T gap = r + p_.radius[k];
      if ((p_.position[k] - c).squaredNorm() < gap * gap) return false;
    }
    return true;
  };
  constexpr int levels = 8; // a pile this high has long slid off in any real scene
  for (int level = 0; level < levels; ++level) {
    const Vec3<T> c = plan + Vec3<T>(T(0), T(0), first + T(level) * rise);
    if (!clear(c)) continue;
    p_.position[q] = c;
    p_.velocity[q] = -drift(); // at rest on the ground, as the wall
    p_.angular_velocity[q].setZero();
    p_.force[q].setZero(); // the forces of this step were those of its place in the sheet
    p_.torque[q].setZero();
    p_.blocked[q] = 0;
    bonded_dirty_ = true; // new neighbours: search again at the end of the step
    return;
  }
  eroded_[q] = 1; // no room left beside the wall: the ice clears away
  p_.prescribe(q, Vec3<T>::Zero());
}

/// The wall's force on block q at its elastic overlap [m] (the dashpot off while it crushes, as
/// for block contacts), and each panel's share of it along the panel's own normal.
template <class T> void Rubble<T>::wall_force(std::size_t q, const WallCrush<T>& w, T elastic, bool crushing) {
  const Vec3<T> nw(w.normal_x, w.normal_y, T(0));
  const Vec3<T> axis(T(0), structure_y_, T(0));
  const Vec3<T> on_wall = axis + field_.spec.structure_radius * nw + Vec3<T>(T(0), T(0), p_.position[q][2]);
  const Vec3<T> arm = on_wall - p_.position[q];
  const Vec3<T> vc = ground_velocity(q) + p_.angular_velocity[q].cross(arm); // the wall is at rest on the ground
  ContactKinematics<T, 3> k;
  k.overlap = elastic;
  k.normal_speed = crushing ? std::min(-vc.dot(nw), T(0)) : -vc.dot(nw);
  k.tangential_velocity = vc - vc.dot(nw) * nw;
  k.effective_radius = T(1); // ignored by the linear law
  k.effective_mass = p_.mass[q];
  const ContactResult<T, 3> r = wall_law_[q].update(project_spring(wall_springs_[q], nw), k, dt_);
  wall_springs_[q] = r.spring;
  const Vec3<T> F = r.normal_force * nw + r.tangential_force; // on the block
  p_.force[q] += F;
  p_.torque[q] += arm.cross(F);
  wall_force_[q] = -F;
  for (int i = 0; i < panel_count; ++i) {
    const T share = panel_share(i, w.arc_from, w.arc_to);
    if (share > T(0)) {
      touches_[q] = 1;
      panel_part_[q][std::size_t(i)] = share * F.dot(Lighthouse<T>::panel_normal(i));
    }
  }
}

template <class T> std::pair<Vec3<T>, Vec3<T>> Rubble<T>::hydro(std::size_t q) const noexcept {
  return hydro(q, p_.orientation[q].toRotationMatrix());
}

template <class T> std::pair<Vec3<T>, Vec3<T>> Rubble<T>::hydro(std::size_t q, const Mat3<T>& R) const noexcept {
  using V = Eigen::Array<T, 8, 1>; // the 8 corners at once
  // corner c's arm is +-ax +-ay +-az with ax = h_x R e_x etc., + where bit 0, 1, 2 of c is set
  const V sx = (V() << -1, 1, -1, 1, -1, 1, -1, 1).finished();
  const V sy = (V() << -1, -1, 1, 1, -1, -1, 1, 1).finished();
  const V sz = (V() << -1, -1, -1, -1, 1, 1, 1, 1).finished();
  const Block<T>& b = field_.blocks[q];
  const Vec3<T> ax = b.half[0] * R.col(0), ay = b.half[1] * R.col(1), az = b.half[2] * R.col(2);
  const V arm_x = (sx * ax[0] + sy * ay[0]) + sz * az[0];
  const V arm_y = (sx * ax[1] + sy * ay[1]) + sz * az[1];
  const V arm_z = (sx * ax[2] + sy * ay[2]) + sz * az[2];
  const Vec3<T>& v = p_.velocity[q];
  const Vec3<T>& w = p_.angular_velocity[q];
  const V vz = v[2] + (w[0] * arm_y - w[1] * arm_x); // (v + w x arm)_z
  const V z_node = p_.position[q][2] + arm_z;
  const V f = columns_[q].total(V((sz > T(0)).select(z_node - b.half[2], z_node)), vz); // top nodes: the half below
  // arm x (0, 0, f) summed over the corners
  return {Vec3<T>(T(0), T(0), f.sum()), Vec3<T>((arm_y * f).sum(), -(arm_x * f).sum(), T(0))};
}

/// Buoyancy, drag and gravity, and the mass damping of seed 001 eq 22 on the physical mass and
/// inertia, against the ground velocity.
template <class T> void Rubble<T>::water_forces(std::size_t q) {
  const T D = mat_.mass_damping;
  const auto [Fh, Mh] = hydro(q, rot_[q]);
  p_.force[q] += Fh - D * mass_phys_[q] * ground_velocity(q);
  p_.torque[q] += Mh - D * inertia_phys_[q].cwiseProduct(p_.angular_velocity[q]);
}

} // namespace icefrac::rubble
