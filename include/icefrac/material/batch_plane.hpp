#pragma once
// update_batch's plastic lanes that return to the main Mohr-Coulomb plane alone, to one of its
// edges (the main plane with its triaxial-compression or triaxial-extension neighbour) or, where
// the main plane's return crosses the tension cap, to the sigma_1 cap alone: ImplicitReturn's
// sequence for them in SIMD lanes, bit for bit. principal() with directions
// (core/principal_lanes.hpp); the regions of return_to_mohr_coulomb up to the second set tried
// (the planes of mohr_coulomb_planes, try_plane_set's one-plane solve and, where it fails,
// next_region's edge with small_solve's two-plane pivoting, elimination and back substitution, or
// the cap's one-plane solve, each with the closed-form overstress of Phi = F and the set's tests);
// the rebuild from_principal, the plastic strain, the dissipation and Material's output check. A
// lane is taken only where the scalar update would take exactly this path: the main plane
// violated beyond the tolerance, every overstress equation satisfied without a Newton step, the
// set accepted, every output finite; the others (the apex, the cap with a plane, three planes,
// principal()'s rare branches) are left to the scalar update. A lane taken never meets
// ImplicitReturn's cheaper elastic exits: with F(trial) at least f_0 > tol_f = 256 eps
// max(|sigma_i|, offsets), the cone's upper bound, >= F up to a few eps of the same scale where
// its J2 neither underflows nor overflows (the lanes where it might are left out), is positive too.
#include "icefrac/core/principal_lanes.hpp"
#include "icefrac/elastic/isotropic.hpp"
#include "icefrac/viscoplastic/mohr_coulomb_return.hpp"
#include "icefrac/viscoplastic/perzyna.hpp"
#include "icefrac/viscoplastic/small_solve.hpp"

#include <experimental/simd>

#include <cmath>
#include <limits>
#include <type_traits>

namespace icefrac::detail {

/// Flow laws whose overstress equation has the closed form solve_overstress starts from.
template <class Inelastic> inline constexpr bool linear_overstress = Inelastic::rate_independent;
template <class Y, class T> inline constexpr bool linear_overstress<Perzyna<Y, LinearOverstress<T>>> = true;

/// try_plane_set's two-plane solve of the main plane 0 and its neighbour `other` (1: the
/// triaxial-compression edge, 2: the triaxial-extension edge), fixed for the batch: A and the
/// unit column of B do not depend on the trial, so small_solve runs on them here, and the lanes
/// repeat its operations on the column of f (the same pivot, the same elimination, the same
/// back substitution).
template <class T> struct EdgeSolve {
  int other = 1;
  bool usable = false;      ///< small_solve passes its pivot tests and w > 0
  bool swap = false;        ///< rows exchanged by the pivoting of column 0
  bool eliminate = false;   ///< the multiplier of row 1 is not zero (small_solve skips the row then)
  T f = 0;                  ///< that multiplier
  T U00 = 1, U01 = 0, U11 = 1; ///< the eliminated block
  T x1[2]{};                ///< the solved unit column: lambda = x0 - phi x1
  T w = 0, growth = 1;      ///< sum of x1; the largest entry over the smallest pivot
  T Dg[2][3]{};             ///< D g of plane 0 and of `other`
  template <class Planes> EdgeSolve(const Planes& s, int other_) noexcept : other(other_) {
    const int idx[2] = {0, other};
    Eigen::Matrix<T, 4, 4> A;
    Eigen::Matrix<T, 4, 2> B;
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) A(r, c) = s.dot(idx[r], s.D_flow(idx[c]));
      B(r, 0) = T(0);
      B(r, 1) = T(1);
      for (int i = 0; i < 3; ++i) Dg[r][i] = s.D_flow(idx[r])[i];
    }
    Eigen::Matrix<T, 4, 4> Aw = A;
    T g = T(1);
    usable = small_solve<T, 4, 2>(Aw, B, 2, 2, &g);
    growth = g;
    x1[0] = B(0, 1);
    x1[1] = B(1, 1);
    T sum = 0;
    for (int r = 0; r < 2; ++r) sum += B(r, 1);
    w = sum;
    // small_solve's pivoting and elimination of column 0, as it ran above
    swap = std::abs(A(1, 0)) > std::abs(A(0, 0));
    const int p = swap ? 1 : 0, q = 1 - p;
    const T inv = T(1) / A(p, 0);
    f = A(q, 0) * inv;
    eliminate = f != T(0);
    U00 = A(p, 0);
    U01 = A(p, 1);
    U11 = eliminate ? A(q, 1) - f * A(p, 1) : A(q, 1);
    auto same = [](T x, T y) { return x == y && std::signbit(x) == std::signbit(y); };
    usable = usable && w > T(0) && same(Aw(0, 0), U00) && same(Aw(0, 1), U01) && same(Aw(1, 1), U11);
  }
  /// the multipliers' f-parts x0 (column 0 of B after small_solve) from f_0 and f_other
  template <class V> [[gnu::always_inline]] void solve(const V& f0, const V& fo, V& x0, V& x1_) const noexcept {
    V b0 = swap ? fo : f0, b1 = swap ? f0 : fo;
    if (eliminate) b1 -= V(f) * b0;
    b1 = b1 / V(U11);
    b0 = (b0 - V(U01) * b1) / V(U00);
    x0 = b0;
    x1_ = b1;
  }
};

/// What the lanes need of the plane set, fixed for the batch: the main plane's entries and its
/// D g, the cap's offset, the one-plane solve's pivot and D's magnitude, the two edge solves, the
/// elastic compliance.
template <class V, int n> struct PlaneLanes {
  using T = typename V::value_type;
  T a = 0, b = 0, k = 0, cut = 0, A00 = 0, B01 = 0, D_max = 1, Dg0[3]{}, two_G = 1, vol = 0;
  bool usable = false; ///< the one-plane solve passes its pivot test and w > 0
  EdgeSolve<T> edge[2]; ///< the main plane with plane 1 (mask 3), with plane 2 (mask 5)
  T cap_A = 1, cap_B01 = 0, cap_Dg[3]{}; ///< the sigma_1 cap's one-plane solve (plane 3, mask 8)
  bool cap_usable = false;
  template <class Y>
  PlaneLanes(const Y& y, const IsotropicElastic<T>& el) noexcept : PlaneLanes(y, el, principal_stiffness(el.bulk(), el.shear())) {}

private:
  template <class Y>
  PlaneLanes(const Y& y, const IsotropicElastic<T>& el, const Mat3<T>& De) noexcept
      : PlaneLanes(mohr_coulomb_planes(y, Vec3<T>(Vec3<T>::Zero()), De), el, De) {} // the trial-free parts
  PlaneLanes(const MohrCoulombPlanes<T, n>& s, const IsotropicElastic<T>& el, const Mat3<T>& De) noexcept
      : edge{EdgeSolve<T>(s, 1), EdgeSolve<T>(s, 2)} {
    a = s.a;
    b = s.b;
    k = s.k;
    if constexpr (n > 3) cut = s.cut;
    for (int i = 0; i < 3; ++i) Dg0[i] = s.D_flow(0)[i];
    A00 = s.dot(0, s.D_flow(0)); // try_plane_set's A(0, 0)
    B01 = T(1) / A00;
    D_max = De.cwiseAbs().maxCoeff();
    usable = std::abs(A00) > T(64) * std::numeric_limits<T>::epsilon() * std::abs(A00) && B01 > T(0);
    if constexpr (n > 3) {
      cap_A = s.dot(3, s.D_flow(3));
      cap_B01 = T(1) / cap_A;
      for (int i = 0; i < 3; ++i) cap_Dg[i] = s.D_flow(3)[i];
      cap_usable = std::abs(cap_A) > T(64) * std::numeric_limits<T>::epsilon() * std::abs(cap_A) && cap_B01 > T(0);
    }
    two_G = T(2) * el.shear(); // IsotropicElastic::strain_rate's divisor and volumetric factor
    vol = T(1) / (T(9) * el.bulk()) - T(1) / (T(6) * el.shear());
  }
};

/// solve_overstress for Phi = F without a Newton step: the closed form and the lanes where its
/// residual is within tol (the others take Newton steps in the scalar update); eta = 0 (rate
/// independent) gives 0.
template <class V>
[[gnu::always_inline]] inline V closed_overstress(const V& eta, const V& u, const V& w, const V& tol,
                                                  typename V::mask_type& take) noexcept {
  using T = typename V::value_type;
  const typename V::mask_type rate_independent = eta == V(T(0));
  V phi = eta * u / (V(T(1)) + eta * w);
  const V h = phi - eta * (u - w * phi);
  take = take && (rate_independent || stdx::abs(h) <= tol);
  const V hi = u / w;
  stdx::where(hi < phi, phi) = hi; // std::clamp(phi, 0, hi)
  stdx::where(phi < V(T(0)), phi) = V(T(0));
  stdx::where(rate_independent, phi) = V(T(0));
  return phi;
}

/// How many active sets the scalar return tries at each lane: the guessed region (region_guess)
/// first where it is not the main plane, then, where the guess was not the set returned to, the
/// walk: the main plane, and an edge or the cap after it (`second`).
template <class Mask> struct LaneSets {
  Mask second{false}, guess_first{false}, guess_hit{false};
  int tried(int l) const noexcept { return guess_hit[l] ? 1 : int(guess_first[l]) + (second[l] ? 2 : 1); }
};

/// The lanes of `take` that return to the main plane, to one of its edges or, after it, to the
/// sigma_1 cap, with their new stress, plastic strain, equivalent plastic strain and dissipation;
/// eta = 1/(gamma dt) per lane. `sets`, if given, receives what the scalar return tries there.
template <class V, int n>
typename V::mask_type plane_lanes(const PlaneLanes<V, n>& c, typename V::mask_type take, const V (&trial)[6], const V& eta,
                                  const V (&pe)[6], const V& eq, V (&stress)[6], V (&pe_out)[6], V& eq_out, V& diss,
                                  LaneSets<typename V::mask_type>* sets = nullptr) noexcept {
  using T = typename V::value_type;
  using Mask = typename V::mask_type;
  if (sets) *sets = {};
  { // the cone bound's J2 neither underflows nor overflows: then it is accurate to a few eps
    const V j2 = j2_of<V, T>(trial);
    take = take && j2 >= V(std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon()) &&
           j2 <= V(std::numeric_limits<T>::max());
  }
  PrincipalLanes<V> pr;
  take = take && principal_lanes(trial, pr);
  if (stdx::none_of(take)) return take;
  const V(&p)[3] = pr.values;
  const V a(c.a), b(c.b), k(c.k), cut(c.cut);
  // mohr_coulomb_planes: f_0 and the tolerances
  const V f0 = (a * p[0] + b * p[2]) - k;
  V scale = stdx::max(stdx::max(stdx::abs(p[0]), stdx::abs(p[1])), stdx::abs(p[2]));
  scale = stdx::max(scale, V(std::abs(c.k)));
  if constexpr (n > 3) scale = stdx::max(scale, V(std::abs(c.cut)));
  const V tol_f = V(T(256) * std::numeric_limits<T>::epsilon()) * scale;
  const V tol_l = tol_f / V(c.D_max);
  take = take && f0 > tol_f;
  // try_plane_set for the main plane: B = (f_0, 1) / A(0, 0), u and w their sums
  const V u = f0 / V(c.A00), w(c.B01);
  take = take && u > V(T(0));
  take = take && eta < V(std::numeric_limits<T>::infinity()); // gamma dt = 0: the scalar update's elastic step
  const V phi = closed_overstress(eta, u, w, tol_f, take);    // (take: the set solved, no Newton step)
  const V lam = u - phi * w;
  V sig[3];
  for (int i = 0; i < 3; ++i) sig[i] = p[i] - lam * V(c.Dg0[i]);
  const Mask above = sig[0] < sig[1] - tol_f, below = sig[1] < sig[2] - tol_f; // the sorted sextant
  const V limit = phi + tol_f;                                                // the planes outside the set
  V fs[n];
  fs[1] = (a * sig[1] + b * sig[2]) - k;
  fs[2] = (a * sig[0] + b * sig[1]) - k;
  if constexpr (n > 3)
    for (int i = 0; i < 3; ++i) fs[3 + i] = sig[i] - cut;
  Mask outside(false);
  for (int i = 1; i < n; ++i) outside = outside || fs[i] > limit;
  const Mask main_plane = take && !(lam < -tol_l) && !above && !below && !outside;
  // next_region after a failed main plane: above the sextant the compression edge, below it the
  // extension edge, inside it the plane violated most (an edge where that is plane 1 or 2); the
  // cap's return first where the trial violates the cap and the return too
  Mask two = take && !main_plane && !(above && below);
  Mask on_edge[2] = {Mask(false), Mask(false)}, on_cap(false);
  if (stdx::any_of(two)) {
    V worst = limit, worst_at(T(-1));
    for (int i = 1; i < n; ++i) {
      const Mask more = fs[i] > worst;
      stdx::where(more, worst) = fs[i];
      stdx::where(more, worst_at) = V(T(i));
    }
    const Mask inside = !above && !below;
    Mask to[2] = {above || (inside && worst_at == V(T(1))), below || (inside && worst_at == V(T(2)))};
    if constexpr (n > 3) two = two && !((p[0] - cut) > tol_f && fs[3] > limit);
    const V f_other[2] = {(a * p[1] + b * p[2]) - k, (a * p[0] + b * p[1]) - k};
    Mask accepted(false);
    for (int e = 0; e < 2; ++e) {
      on_edge[e] = Mask(false);
      const EdgeSolve<T>& es = c.edge[e];
      Mask go = two && to[e];
      if (!es.usable || stdx::none_of(go)) continue;
      V x0[2];
      es.solve(f0, f_other[e], x0[0], x0[1]);
      const V ue = (V(T(0)) + x0[0]) + x0[1], we(es.w);
      go = go && ue > V(T(0));
      const V phi_e = closed_overstress(eta, ue, we, tol_f, go);
      V se[3];
      for (int i = 0; i < 3; ++i) se[i] = p[i];
      for (int r = 0; r < 2; ++r) {
        const V lam_r = x0[r] - phi_e * V(es.x1[r]);
        go = go && !(lam_r < -tol_l);
        for (int i = 0; i < 3; ++i) se[i] -= lam_r * V(es.Dg[r][i]);
      }
      const V tol_order = tol_f * V(es.growth);
      go = go && !(se[0] < se[1] - tol_order) && !(se[1] < se[2] - tol_order);
      const V limit_e = phi_e + tol_f;
      const V f_third = e == 0 ? (a * se[0] + b * se[1]) - k : (a * se[1] + b * se[2]) - k; // plane 2, or plane 1
      go = go && !(f_third > limit_e);
      if constexpr (n > 3)
        for (int i = 0; i < 3; ++i) go = go && !((se[i] - cut) > limit_e);
      for (int i = 0; i < 3; ++i) stdx::where(go, sig[i]) = se[i];
      accepted = accepted || go;
      on_edge[e] = go;
    }
    two = accepted;
  }
  if constexpr (n > 3) { // the cap's return where the main plane's violates the cap and so does the trial
    Mask go = take && !main_plane && (p[0] - cut) > tol_f && fs[3] > limit;
    if (c.cap_usable && stdx::any_of(go)) {
      const V uc = (p[0] - cut) / V(c.cap_A), wc(c.cap_B01);
      go = go && uc > V(T(0));
      const V phi_c = closed_overstress(eta, uc, wc, tol_f, go);
      const V lam_c = uc - phi_c * wc;
      go = go && !(lam_c < -tol_l);
      V sc[3];
      for (int i = 0; i < 3; ++i) sc[i] = p[i] - lam_c * V(c.cap_Dg[i]);
      go = go && !(sc[0] < sc[1] - tol_f) && !(sc[1] < sc[2] - tol_f);
      const V limit_c = phi_c + tol_f;
      go = go && !(((a * sc[0] + b * sc[2]) - k) > limit_c) && !(((a * sc[1] + b * sc[2]) - k) > limit_c) &&
           !(((a * sc[0] + b * sc[1]) - k) > limit_c) && !((sc[1] - cut) > limit_c) && !((sc[2] - cut) > limit_c);
      for (int i = 0; i < 3; ++i) stdx::where(go, sig[i]) = sc[i];
      two = two || go;
      on_cap = go;
    }
  }
  take = main_plane || two;
  if (stdx::none_of(take)) return take;
  // ImplicitReturn: the rebuild, the plastic strain D^-1 (sigma_tr - sigma), the dissipation
  from_principal_lanes(sig, pr.dirs, stress);
  V finite(T(0));
  for (int q = 0; q < 6; ++q) finite += stress[q] * V(T(0));
  take = take && finite == V(T(0));
  V dep[6];
  for (int q = 0; q < 6; ++q) dep[q] = trial[q] - stress[q];
  const V tr = dep[0] + dep[1] + dep[2];
  for (int q = 0; q < 6; ++q) dep[q] = dep[q] / V(c.two_G);
  for (int q = 0; q < 3; ++q) dep[q] += tr * V(c.vol);
  V sq[6], prod[6];
  for (int q = 0; q < 6; ++q) {
    pe_out[q] = pe[q] + dep[q];
    sq[q] = dep[q] * dep[q];
    prod[q] = stress[q] * dep[q];
  }
  eq_out = eq + stdx::sqrt(V(T(2) / T(3)) * eigen_sum6<T>(sq));
  diss = eigen_sum6<T>(prod);
  // Material's output check: the sum of the new state, in its order
  const V sum = ((eigen_sum6<T>(stress) + eigen_sum6<T>(pe_out)) + eq_out) + diss;
  take = take && sum - sum == V(T(0));
  if (sets) { // region_guess's answer at these lanes: the main plane, an edge, the sigma_1 cap alone
    const V lam_g = f0 / (V(c.A00) + eta);
    V sg[3];
    for (int i = 0; i < 3; ++i) sg[i] = p[i] - lam_g * V(c.Dg0[i]);
    const Mask g_above = sg[0] < sg[1], g_below = sg[1] < sg[2];
    Mask g_cap(false), g_cap_alone(false);
    if constexpr (n > 3) {
      g_cap = (sg[0] - cut) > eta * lam_g;
      const V lam_c = (p[0] - cut) / (V(c.cap_A) + eta);
      V sc[3];
      for (int i = 0; i < 3; ++i) sc[i] = p[i] - lam_c * V(c.cap_Dg[i]);
      g_cap_alone = !(sc[0] < sc[1]) && !(((a * sc[0] + b * sc[2]) - k) > eta * lam_c);
    }
    const Mask g_main = !g_cap && !g_above && !g_below;
    sets->second = take && two;
    sets->guess_first = take && !g_main;
    sets->guess_hit = take && ((main_plane && g_main) || (on_edge[0] && !g_cap && g_above) ||
                               (on_edge[1] && !g_cap && !g_above && g_below) || (on_cap && g_cap && g_cap_alone));
  }
  return take;
}

} // namespace icefrac::detail
