#pragma once
// The bonds between blocks: 2 x 2 points per face, each a mixed-mode TSLC cohesive point (seed
// 001 eq 8-11) whose normal compression is capped by the bulk crushing strength C_x (eq 6-7);
// a bond is deleted when intfail of its points have failed or a block it holds is crushed through.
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
  bonds_.compute(p_, [&](std::size_t, const scene::Pair& pr, BondState<T>& s) {
    scene::PairForce<T> out;
    const BondGeometry<T>& g = geometry_[std::size_t(s.face)];
    const BondLaw<T>& law = laws_[g.law];
    const std::size_t i = std::size_t(pr.i), j = std::size_t(pr.j);
    s.dissipated = T(0);
    s.work = T(0);
    s.crushed = T(0);
    if (eroded_[i] | eroded_[j] | loose_[i] | loose_[j]) { // a block crushed away or loose takes its bonds with it
      out.keep = false;
      return out;
    }
    const Mat3<T>& Ri = rot_[i];
    const Mat3<T>& Rj = rot_[j];
    // the face normal n0 = +-e_axis turned by each block, averaged: R n0 is +- a column of R
    Vec3<T> n = g.sign * Ri.col(g.axis) + g.sign * Rj.col(g.axis);
    n.normalize();
    // point q on block i is x_i + R_i mid_i + su qu R_i e_u + sv qv R_i e_v (and so on j): the
    // separation j - i of point q is d0 + su du + sv dv, its position c + su mu + sv mv
    const Vec3<T> ci = Ri * g.mid_i, cj = Rj * g.mid_j;
    const Vec3<T> ui = g.qu * Ri.col(g.u), uj = g.qu * Rj.col(g.u);
    const Vec3<T> vi = g.qv * Ri.col(g.v), vj = g.qv * Rj.col(g.v);
    const Vec3<T> d0 = (p_.position[j] - p_.position[i]) + (cj - ci); // the centre distance first: no cancellation on coordinates
    const Vec3<T> du = uj - ui, dv = vj - vi;
    int failed = 0;
    // point q at separation d: its force on i (j feels the opposite), zero when it has failed
    const auto point = [&](int q, const Vec3<T>& d) -> Vec3<T> {
      CohesiveState<T>& st = s.point[std::size_t(q)];
      if (st.failed) {
        ++failed;
        return Vec3<T>::Zero();
      }
      const T dn = d.dot(n);
      const Vec3<T> dt = d - dn * n;
      const T dtn = dt.norm();
      T& closure = s.closure[std::size_t(q)];
      // the law per unit area; the point's force is its share of the face times the traction
      const CohesiveResult<T> r = law.update(st, Vec3<T>(dtn, T(0), dn - closure));
      if (r.status != Status::ok) return Vec3<T>::Zero(); // non-finite pose: no force, state kept
      T fs = g.share * r.traction[0], fn = g.share * r.traction[2];
      const T dissipated = g.share * r.dissipated;
      if (!(std::isfinite(fs) && std::isfinite(fn) && std::isfinite(dissipated))) return Vec3<T>::Zero(); // overflowed: as above
      if (opt_.crushing && fn < -g.cap) { // the bulk yields in compression at C_x (perfectly plastic)
        const T elastic = -g.cap / (law.compression_stiffness() * g.share); // (k A)/4 == k (A/4): a power of 2
        const T next = dn - elastic;
        s.crushed += g.cap * (closure - next); // closure only grows more negative here
        closure = next;
        fn = -g.cap;
      }
      const T ft = dtn > T(0) ? fs / dtn : T(0);
      const Vec3<T> F = ft * dt + fn * n;
      s.dissipated += dissipated;
      // work into the bond on this step's separation increment (trapezoidal rule)
      s.work += (F + s.last_force[std::size_t(q)]).dot(d - s.last[std::size_t(q)]) / T(2);
      s.last[std::size_t(q)] = d;
      s.last_force[std::size_t(q)] = F;
      st = r.state;
      if (st.failed) ++failed;
      return F;
    };
    const Vec3<T> dm = d0 - du, dp = d0 + du; // su = -1, +1
    const Vec3<T> F0 = point(0, dm - dv), F1 = point(1, dm + dv), F2 = point(2, dp - dv), F3 = point(3, dp + dv);
    const Vec3<T> total = (F0 + F1) + (F2 + F3);
    const Vec3<T> fu = (F2 + F3) - (F0 + F1), fv = (F1 + F3) - (F0 + F2); // sum su F, sum sv F
    out.force = total;
    out.point = (p_.position[i] + ci + p_.position[j] + cj) / T(2);
    // about that centre: sum (su mu + sv mv) x F_q, mu = (ui + uj)/2, mv = (vi + vj)/2
    out.moment = ((ui + uj) / T(2)).cross(fu) + ((vi + vj) / T(2)).cross(fv);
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
