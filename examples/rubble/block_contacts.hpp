#pragma once
// Contact between blocks: the Hertz law with friction decay (seed 001 eq 21) and viscous
// damping, crushing at C_x, and the contact list kept within a search margin.
#include "simulation.hpp"

#include <algorithm>

namespace icefrac::rubble {

/// Hertz contacts between unbonded blocks on their contact spheres, crushing at C_x over the
/// smaller block's face (parallel over pairs, applied in pair order).
template <class T> void Rubble<T>::contact_forces() {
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

template <class T> bool Rubble<T>::moved_beyond_margin() const noexcept {
  const T worst = scene::parallel_max<T>(std::ptrdiff_t(p_.size()), [&](std::ptrdiff_t q) {
    return (p_.position[std::size_t(q)] - searched_at_[std::size_t(q)]).squaredNorm();
  });
  return T(4) * worst > margin_ * margin_;
}

/// The contact list: the pairs within the margin that are not bonded, keeping the history of
/// those already in contact.
template <class T> void Rubble<T>::search() {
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

/// The pairs of bonds that ended, merged into the contact list in pair order (as search() orders
/// it) with fresh histories. No search is needed: the other pairs' candidacy does not depend on
/// the bonds, and a pair that search() would have left out (beyond the margin) only costs a
/// contact that carries no force.
template <class T> void Rubble<T>::admit(std::vector<scene::Pair>& pairs) {
  std::sort(pairs.begin(), pairs.end());
  scene::Interactions<T, ContactState<T>> next;
  next.reserve(contacts_.size() + pairs.size());
  std::size_t old = 0;
  const auto keep = [&](std::size_t k) { // an existing contact, with its history
    next.add(contacts_.pair[k], contacts_.state[k]);
    next.normal.back() = contacts_.normal[k];
  };
  for (const scene::Pair& pr : pairs) {
    for (; old < contacts_.size() && contacts_.pair[old] < pr; ++old) keep(old);
    if (old < contacts_.size() && contacts_.pair[old] == pr) continue; // already a candidate
    next.add(pr, {});
  }
  for (; old < contacts_.size(); ++old) keep(old);
  contacts_ = std::move(next);
}

} // namespace icefrac::rubble
