#pragma once
// The bonds between blocks: 2 x 2 points per face, each a mixed-mode TSLC cohesive point (seed
// 001 eq 8-11) whose normal compression is capped by the bulk crushing strength C_x (eq 6-7);
// a bond is deleted when intfail of its points have failed or a block it holds is eroded.
#include "simulation.hpp"

namespace icefrac::rubble {

/// Each block's rotation matrix, once per step (parallel over blocks): the bonds read it twice
/// per bond, the footprint and the water forces once per block.
template <class T> void Rubble<T>::rotations() {
  rot_.resize(p_.size());
  scene::parallel_for(std::ptrdiff_t(p_.size()), [&](std::ptrdiff_t q) {
    rot_[std::size_t(q)] = p_.orientation[std::size_t(q)].toRotationMatrix();
  });
}

/// Each bond's 4 points through the mixed-mode TSLC law (parallel over bonds), the compression
/// cap C_x on each point's share of the face, the work and dissipation books, then the sums.
template <class T> void Rubble<T>::bond_forces() {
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
    const Mat3<T>& Ri = rot_[i];
    const Mat3<T>& Rj = rot_[j];
    // the face normal n0 = +-e_axis turned by each block, averaged: R n0 is +- a column of R
    const T sign = field_.blocks[j].centre[f.axis] > field_.blocks[i].centre[f.axis] ? T(1) : T(-1);
    Vec3<T> n = sign * Ri.col(f.axis) + sign * Rj.col(f.axis);
    n.normalize();
    std::array<Vec3<T>, 4> at;
    std::array<Vec3<T>, 4> force;
    Vec3<T> centre = Vec3<T>::Zero(), total = Vec3<T>::Zero();
    const T share = f.area / T(4);  // each point's share of the face [m^2]
    const T cap = mat_.compressive * f.area / T(4); // C_x on that share [N]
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
      CohesiveBondResult<T> r = law.update(st, Vec3<T>(dtn, T(0), dn - closure), share);
      if (r.status != Status::ok) continue; // non-finite pose: no force, state kept
      if (opt_.crushing && r.force[2] < -cap) { // the bulk yields in compression at C_x (perfectly plastic)
        const T elastic = -cap / (law.compression_stiffness() * share); // (k A)/4 == k (A/4): a power of 2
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

} // namespace icefrac::rubble
