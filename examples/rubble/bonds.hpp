#pragma once
// The bonds between blocks: 2 x 2 points per face, each a mixed-mode TSLC cohesive point (seed
// 001 eq 8-11) whose normal compression is capped by the bulk crushing strength C_x (eq 6-7);
// a bond is deleted when intfail of its points have failed or a block it holds is crushed through.
#include "simulation.hpp"

#include <atomic>

// The lane pass inlined whole (its helpers are lambdas); with GCC on the baseline x86-64 also
// as an AVX2 clone that the loader picks where the processor has it: the same IEEE operations in
// VEX form (no FMA: the same bits), with fewer register copies (clang cannot clone a flattened
// function)
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__)
#define ICEFRAC_RUBBLE_LANES [[gnu::flatten, gnu::target_clones("avx2", "default")]]
#else
#define ICEFRAC_RUBBLE_LANES [[gnu::flatten]]
#endif

namespace icefrac::rubble {

/// Each block's rotation matrix, once per step (parallel over blocks): the bonds read it twice
/// per bond, the footprint and the water forces once per block.
template <class T> void Rubble<T>::rotations() {
  rot_.resize(p_.size());
  scene::parallel_for(std::ptrdiff_t(p_.size()), [&](std::ptrdiff_t q) {
    rot_[std::size_t(q)] = p_.orientation[std::size_t(q)].toRotationMatrix();
  });
}

/// A bond's 4 points at once, as the coefficients of an Eigen array (su = -1, -1, +1, +1 and sv = -1, +1, -1, +1,
/// as point()), while all are intact, none is damaged further (each on the TSLC's linear rise or
/// inside its lambda_max: CohesiveLaw::update_secant) and all are below the crushing cap: what
/// the bonds of a sheet at rest do, and most bonds of a cracked one. The same law, forces and sums
/// as the point-by-point path, bit for bit in double. Returns false, changing nothing, for any other
/// bond (and with the work book, which needs each point's force).
template <class T>
bool Rubble<T>::points_at_once(BondState<T>& s, const BondGeometry<T>& g, const BondLaw<T>& law,
                              const std::array<Vec3<T>, 3>& frame, const std::array<Vec3<T>, 3>& offsets, Vec3<T>& total,
                              Vec3<T>& fu, Vec3<T>& fv) const noexcept {
  using V = Eigen::Array<T, 4, 1>;
  if (opt_.work_book) return false;
  for (const CohesiveState<T>& st : s.point)
    if (st.failed) return false;
  const auto& [n, t1, t2] = frame;
  const auto& [d0, du, dv] = offsets;
  const V su(T(-1), T(-1), T(1), T(1)), sv(T(-1), T(1), T(-1), T(1));
  std::array<V, 3> d; // point separations, by component
  for (int c = 0; c < 3; ++c) d[std::size_t(c)] = (V::Constant(d0[c]) + su * du[c]) + sv * dv[c];
  const auto dot = [&](const Vec3<T>& e) -> V { return (d[0] * e[0] + d[1] * e[1]) + d[2] * e[2]; };
  V lmax;
  for (int l = 0; l < 4; ++l) lmax[l] = s.point[std::size_t(l)].lambda_max;
  std::array<V, 3> traction;
  const V secant = Eigen::Map<const V>(s.secant.data());
  if (!law.update_secant(lmax, secant, {dot(t1), dot(t2), V(dot(n) - Eigen::Map<const V>(s.closure.data()))}, traction))
    return false;
  const V fn = g.share * traction[2];
  if (opt_.crushing && (fn < -g.cap).any()) return false;
  const V fs1 = g.share * traction[0], fs2 = g.share * traction[1];
  for (int c = 0; c < 3; ++c) { // the point-by-point path's sums (bond_forces)
    const V F = (fs1 * t1[c] + fs2 * t2[c]) + fn * n[c];
    total[c] = (F[0] + F[1]) + (F[2] + F[3]);
    fu[c] = (F[2] + F[3]) - (F[0] + F[1]);
    fv[c] = (F[1] + F[3]) - (F[0] + F[2]);
  }
  for (int l = 0; l < 4; ++l) s.point[std::size_t(l)].lambda_max = lmax[l];
  return true;
}

/// The bonds k0, ..., k0 + n - 1 (n <= lane_width) side by side in SIMD lanes, one bond a lane:
/// the frame, the points' separations, the TSLC law on each point (cohesive_secant_lanes) and the
/// sums, with the operations of bond_forces' bond-by-bond path and points_at_once in their order,
/// so a bond gets the same bits whichever pass takes it. The bonds it takes are those
/// points_at_once takes (all 4 points intact, none damaged further, below the crushing cap), of
/// blocks neither crushed away nor loose; it returns them (bit l for k0 + l), and the others go
/// bond by bond. A lane it does not take may compute anything: its results are dropped.
template <class T>
ICEFRAC_RUBBLE_LANES unsigned Rubble<T>::bond_lanes(std::size_t k0, std::size_t count, BondRecord* out) noexcept {
  constexpr int W = lane_width;
  using V = Lanes<T, W>;
  using L3 = LaneVec3<T, W>;
  std::size_t k[W];
  unsigned want = 0;
  for (int l = 0; l < W; ++l) {
    k[l] = k0 + (std::size_t(l) < count ? std::size_t(l) : 0);
    if (std::size_t(l) >= count || !bonds_.alive[k[l]]) continue;
    const std::size_t i = std::size_t(bonds_.pair[k[l]].i), j = std::size_t(bonds_.pair[k[l]].j);
    if (eroded_[i] | eroded_[j] | loose_[i] | loose_[j]) continue;
    bool failed = false;
    for (const CohesiveState<T>& st : bonds_.state[k[l]].point) failed |= st.failed;
    if (!failed) want |= 1u << l;
  }
  if (want == 0) return 0;
  const BondGeometry<T>* g[W];
  const Mat3<T>* Ri[W];
  const Mat3<T>* Rj[W];
  const Vec3<T>* xi[W];
  const Vec3<T>* xj[W];
  for (int l = 0; l < W; ++l) {
    g[l] = &geometry_[std::size_t(bonds_.state[k[l]].face)];
    const scene::Pair& pr = bonds_.pair[k[l]];
    Ri[l] = &rot_[std::size_t(pr.i)];
    Rj[l] = &rot_[std::size_t(pr.j)];
    xi[l] = &p_.position[std::size_t(pr.i)];
    xj[l] = &p_.position[std::size_t(pr.j)];
  }
  const auto lanes = [&](auto f) __attribute__((always_inline)) { return V([&](auto l) { return f(int(l)); }); };
  // column a of each lane's R (a: the lane's g->axis, u or v)
  const auto column = [&](const Mat3<T>* const* R, const int* a) __attribute__((always_inline)) {
    return L3::gather([&](int l) -> const T* { return R[l]->data() + 3 * a[l]; });
  };
  // R mid in Eigen's order for a Mat3 times a Vec3: the rows a packet takes summed (a + b) + c,
  // the others (the scalar tail) a + (b + c)
  const auto turn = [&](const Mat3<T>* const* R, const L3& mid) __attribute__((always_inline)) {
    const auto term = [&](int c, int m, const V& x) __attribute__((always_inline)) { return lanes([&](int l) { return (*R[l])(c, m); }) * x; };
    const auto row = [&](int c) __attribute__((always_inline)) {
      const V a = term(c, 0, mid.x), b = term(c, 1, mid.y), e = term(c, 2, mid.z);
      return icefrac::detail::eigen_sum3_first_two<T>() && c < 2 ? V((a + b) + e) : V(a + (b + e));
    };
    return L3{row(0), row(1), row(2)};
  };
  int axis[W], ua[W], va[W];
  for (int l = 0; l < W; ++l) {
    axis[l] = g[l]->axis;
    ua[l] = g[l]->u;
    va[l] = g[l]->v;
  }
  // the bond frame (bond_forces)
  const V sign = lanes([&](int l) { return g[l]->sign; });
  const L3 Riu = column(Ri, ua), Rju = column(Rj, ua);
  const L3 nn = sign * column(Ri, axis) + sign * column(Rj, axis);
  const L3 n = nn * V(V(T(1)) / stdx::sqrt(nn.squared_norm()));
  L3 t1 = Riu + Rju;
  t1 -= t1.dot(n) * n;
  t1 = t1 * V(V(T(1)) / stdx::sqrt(t1.squared_norm()));
  const L3 t2 = n.cross(t1);
  const L3 ci = turn(Ri, L3::gather([&](int l) -> const Vec3<T>& { return g[l]->mid_i; }));
  const L3 cj = turn(Rj, L3::gather([&](int l) -> const Vec3<T>& { return g[l]->mid_j; }));
  const V qu = lanes([&](int l) { return g[l]->qu; }), qv = lanes([&](int l) { return g[l]->qv; });
  const L3 ui = qu * Riu, uj = qu * Rju;
  const L3 vi = qv * column(Ri, va), vj = qv * column(Rj, va);
  const L3 pi = L3::gather([&](int l) -> const Vec3<T>& { return *xi[l]; });
  const L3 pj = L3::gather([&](int l) -> const Vec3<T>& { return *xj[l]; });
  const L3 d0 = (pj - pi) + (cj - ci), du = uj - ui, dv = vj - vi;
  // the 4 points (points_at_once): su = -1, -1, +1, +1 and sv = -1, +1, -1, +1
  const CohesiveLaneLaw<T, W> law =
      CohesiveLaneLaw<T, W>::gather([&](int l) -> const CohesiveLaneConstants<T>& { return lane_laws_[g[l]->law]; });
  const V share = lanes([&](int l) { return g[l]->share; }), cap = lanes([&](int l) { return -g[l]->cap; });
  const auto dot = [](const L3& d, const L3& e) { return V((d.x * e.x + d.y * e.y) + d.z * e.z); };
  const L3 dm = d0 - du, dp = d0 + du;
  L3 F[4];
  V lmax[4];
  auto done = V(T(0)) == V(T(0));
#pragma GCC unroll 4
  for (int q = 0; q < 4; ++q) {
    const L3& e = q & 2 ? dp : dm;
    const L3 d = q & 1 ? e + dv : e - dv;
    const V closure = lanes([&](int l) { return bonds_.state[k[l]].closure[std::size_t(q)]; });
    const V lambda_max = lanes([&](int l) { return bonds_.state[k[l]].point[std::size_t(q)].lambda_max; });
    const V secant = lanes([&](int l) { return bonds_.state[k[l]].secant[std::size_t(q)]; });
    std::array<V, 3> traction;
    done = done && cohesive_secant_lanes<T, W>(law, lambda_max, secant, {dot(d, t1), dot(d, t2), V(dot(d, n) - closure)}, traction, lmax[q]);
    const V fn = share * traction[2];
    if (opt_.crushing) done = done && !(fn < cap);
    const V fs1 = share * traction[0], fs2 = share * traction[1];
    F[q] = (fs1 * t1 + fs2 * t2) + fn * n;
  }
  unsigned took = 0;
  for (int l = 0; l < W; ++l)
    if (((want >> l) & 1u) && done[l]) took |= 1u << l;
  if (took == 0) return 0;
  const L3 total = (F[0] + F[1]) + (F[2] + F[3]);
  const L3 fu = (F[2] + F[3]) - (F[0] + F[1]);
  const L3 fv = (F[1] + F[3]) - (F[0] + F[2]);
  const V half(T(0.5)); // x / 2 == x * 0.5: both the correctly rounded half
  const L3 point = (((pi + ci) + pj) + cj) * half;
  const L3 moment = ((ui + uj) * half).cross(fu) + ((vi + vj) * half).cross(fv);
  // the torques on i and j (Interactions::store)
  const L3 torque_i = (point - pi).cross(total) + moment;
  const L3 torque_j = (point - pj).cross(L3{-total.x, -total.y, -total.z}) - moment;
  for (int l = 0; l < W; ++l) {
    if (!((took >> l) & 1u)) continue;
    BondState<T>& s = bonds_.state[k[l]];
    s.dissipated = T(0);
    s.crushed = T(0);
    s.lanes = true;
    s.across = true;
    for (int q = 0; q < 4; ++q) s.point[std::size_t(q)].lambda_max = lmax[q][l];
    out[l].force = total.lane(l);
    out[l].torque[0] = torque_i.lane(l);
    out[l].torque[1] = torque_j.lane(l);
  }
  return took;
}

/// Each bond's 4 points through the mixed-mode TSLC law (parallel over bonds), the compression
/// cap C_x on each point's share of the face, the work and dissipation books, then the sums.
template <class T> void Rubble<T>::bond_forces() {
  // with the lane pass a bond comes here only when points_at_once would refuse it as well
  const bool grouped = opt_.bond_lanes && !opt_.work_book && !lane_laws_.empty();
  // whether any bond dissipated or crushed on this step: the lane pass never does, and the sums
  // below add only zeros without one (x + 0 == x for the sums' x >= +0), so they are skipped
  std::atomic<bool> books{false};
  const auto one = [&](std::size_t, const scene::Pair& pr, BondState<T>& s) {
    scene::PairForce<T> out;
    const BondGeometry<T>& g = geometry_[std::size_t(s.face)];
    const BondLaw<T>& law = laws_[g.law];
    const std::size_t i = std::size_t(pr.i), j = std::size_t(pr.j);
    s.dissipated = T(0);
    s.crushed = T(0);
    s.across = false;
    if (opt_.work_book) s.work = T(0);
    if (eroded_[i] | eroded_[j] | loose_[i] | loose_[j]) { // a block crushed away or loose takes its bonds with it
      out.keep = false;
      return out;
    }
    const Mat3<T>& Ri = rot_[i];
    const Mat3<T>& Rj = rot_[j];
    // the bond frame: the face normal n0 = +-e_axis turned by each block, averaged (R n0 is +- a
    // column of R), and two tangents from the blocks' u axes made orthogonal to it, so that a
    // point's separation has its normal and shear parts without a square root or a division
    Vec3<T> n = g.sign * Ri.col(g.axis) + g.sign * Rj.col(g.axis);
    n *= T(1) / n.norm();
    Vec3<T> t1 = Ri.col(g.u) + Rj.col(g.u);
    t1 -= t1.dot(n) * n;
    t1 *= T(1) / t1.norm();
    const Vec3<T> t2 = n.cross(t1);
    // point q on block i is x_i + R_i mid_i + su qu R_i e_u + sv qv R_i e_v (and so on j): the
    // separation j - i of point q is d0 + su du + sv dv, its position c + su mu + sv mv
    const Vec3<T> ci = Ri * g.mid_i, cj = Rj * g.mid_j;
    const Vec3<T> ui = g.qu * Ri.col(g.u), uj = g.qu * Rj.col(g.u);
    const Vec3<T> vi = g.qv * Ri.col(g.v), vj = g.qv * Rj.col(g.v);
    const Vec3<T> d0 = (p_.position[j] - p_.position[i]) + (cj - ci); // the centre distance first: no cancellation on coordinates
    const Vec3<T> du = uj - ui, dv = vj - vi;
    // sum F_q, sum su F_q, sum sv F_q over the points: the force and what the moment needs
    Vec3<T> total, fu, fv;
    int failed = 0;
    s.lanes = !grouped && points_at_once(s, g, law, {n, t1, t2}, {d0, du, dv}, total, fu, fv);
    if (!s.lanes) {
      // point q at separation d: its force on i (j feels the opposite), zero when it has failed
      const auto point = [&](int q, const Vec3<T>& d) -> Vec3<T> {
        CohesiveState<T>& st = s.point[std::size_t(q)];
        if (st.failed) {
          ++failed;
          return Vec3<T>::Zero();
        }
        const T dn = d.dot(n);
        T& closure = s.closure[std::size_t(q)];
        // the law per unit area in the bond frame; the point's force is its share of the face times the traction
        const CohesiveResult<T> r = law.update(st, Vec3<T>(d.dot(t1), d.dot(t2), dn - closure));
        if (r.status != Status::ok) return Vec3<T>::Zero(); // non-finite pose: no force, state kept
        T fn = g.share * r.traction[2];
        const T dissipated = g.share * r.dissipated;
        if (!(std::isfinite(fn) && std::isfinite(dissipated))) return Vec3<T>::Zero(); // overflowed: as above
        if (opt_.crushing && fn < -g.cap) { // the bulk yields in compression at C_x (perfectly plastic)
          const T elastic = -g.cap / (law.compression_stiffness() * g.share); // (k A)/4 == k (A/4): a power of 2
          const T next = dn - elastic;
          s.crushed += g.cap * (closure - next); // closure only grows more negative here
          closure = next;
          fn = -g.cap;
        }
        const Vec3<T> F = (g.share * r.traction[0]) * t1 + (g.share * r.traction[1]) * t2 + fn * n;
        s.dissipated += dissipated;
        if (opt_.work_book) { // work into the bond on this step's separation increment (trapezoidal rule)
          s.work += (F + s.last_force[std::size_t(q)]).dot(d - s.last[std::size_t(q)]) / T(2);
          s.last[std::size_t(q)] = d;
          s.last_force[std::size_t(q)] = F;
        }
        if (r.state.lambda_max != st.lambda_max) s.secant[std::size_t(q)] = law.secant(r.state.lambda_max);
        st = r.state;
        if (st.failed) ++failed;
        return F;
      };
      const Vec3<T> dm = d0 - du, dp = d0 + du; // su = -1, +1
      const Vec3<T> F0 = point(0, dm - dv), F1 = point(1, dm + dv), F2 = point(2, dp - dv), F3 = point(3, dp + dv);
      total = (F0 + F1) + (F2 + F3);
      fu = (F2 + F3) - (F0 + F1);
      fv = (F1 + F3) - (F0 + F2);
      if (s.dissipated != T(0) || s.crushed != T(0)) books.store(true, std::memory_order_relaxed);
    }
    out.force = total;
    out.point = (p_.position[i] + ci + p_.position[j] + cj) / T(2);
    // about that centre: sum (su mu + sv mv) x F_q, mu = (ui + uj)/2, mv = (vi + vj)/2
    out.moment = ((ui + uj) / T(2)).cross(fu) + ((vi + vj) / T(2)).cross(fv);
    out.keep = failed < opt_.intfail;
    return out;
  };
  if (grouped)
    bonds_.template compute_grouped<lane_width>(
        p_, [&](std::size_t k0, std::size_t n, BondRecord* out) { return bond_lanes(k0, n, out); }, one);
  else
    bonds_.compute(p_, one);
  if (books.load(std::memory_order_relaxed) || opt_.work_book) {
    T dsum = 0, wsum = 0, csum = 0;
    for (std::size_t k = 0; k < bonds_.size(); ++k) {
      dsum += bonds_.state[k].dissipated;
      if (opt_.work_book) wsum += bonds_.state[k].work;
      csum += bonds_.state[k].crushed;
    }
    bond_dissipated_ += dsum;
    bond_work_ += wsum;
    crush_dissipated_ += csum;
  }
  bonds_.apply(p_);
}

} // namespace icefrac::rubble
