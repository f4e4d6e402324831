#pragma once
// update_batch's plastic lanes that return to the main Mohr-Coulomb plane alone, the most common
// plastic case: ImplicitReturn's sequence for them in SIMD lanes, bit for bit. principal() with
// directions (core/principal_lanes.hpp), the first region of return_to_mohr_coulomb (the plane
// set of mohr_coulomb_plane_set, try_plane_set's one-plane solve, the closed-form overstress of
// Phi = F and the set's tests), the rebuild from_principal, the plastic strain, the dissipation
// and Material's output check. A lane is taken only where the scalar update would take exactly
// this path: the main plane violated beyond the tolerance, the overstress equation satisfied
// without a Newton step, the set accepted, every output finite; the others (edges, apex, cap,
// near the sextant's edges, principal()'s rare branches) are left to the scalar update. A lane
// taken never meets ImplicitReturn's cheaper elastic exits: with F(trial) at least f_0 > tol_f =
// 256 eps max(|sigma_i|, offsets), the cone's upper bound, >= F up to a few eps of the same
// scale where its J2 neither underflows nor overflows (the lanes where it might are left out),
// is positive too.
#include "icefrac/core/principal_lanes.hpp"
#include "icefrac/elastic/isotropic.hpp"
#include "icefrac/viscoplastic/mohr_coulomb_return.hpp"
#include "icefrac/viscoplastic/perzyna.hpp"

#include <experimental/simd>

#include <cmath>
#include <limits>
#include <type_traits>

namespace icefrac::detail {

/// Flow laws whose overstress equation has the closed form solve_overstress starts from.
template <class Inelastic> inline constexpr bool linear_overstress = Inelastic::rate_independent;
template <class Y, class T> inline constexpr bool linear_overstress<Perzyna<Y, LinearOverstress<T>>> = true;

/// What the lanes need of the plane set, fixed for the batch: the main plane's entries and its
/// D g, the cap's offset, the one-plane solve's pivot and D's magnitude, the elastic compliance.
template <class V, int n> struct PlaneLanes {
  using T = typename V::value_type;
  T a = 0, b = 0, k = 0, cut = 0, A00 = 0, B01 = 0, D_max = 1, Dg0[3]{}, two_G = 1, vol = 0;
  bool usable = false; ///< the one-plane solve passes its pivot test and w > 0
  template <class Y> PlaneLanes(const Y& y, const IsotropicElastic<T>& el) noexcept {
    const Mat3<T> De = principal_stiffness(el.bulk(), el.shear());
    const auto s = mohr_coulomb_plane_set(y, Vec3<T>(Vec3<T>::Zero()), De); // the trial-free parts
    a = s.a[0][0];
    b = s.a[0][2];
    k = s.offset[0];
    if constexpr (n > 3) cut = s.offset[3];
    for (int i = 0; i < 3; ++i) Dg0[i] = s.Dg[0][i];
    A00 = s.a[0].dot(s.Dg[0]); // try_plane_set's A(0, 0)
    B01 = T(1) / A00;
    D_max = De.cwiseAbs().maxCoeff();
    usable = std::abs(A00) > T(64) * std::numeric_limits<T>::epsilon() * std::abs(A00) && B01 > T(0);
    two_G = T(2) * el.shear(); // IsotropicElastic::strain_rate's divisor and volumetric factor
    vol = T(1) / (T(9) * el.bulk()) - T(1) / (T(6) * el.shear());
  }
};

/// The lanes of `take` that return to the main plane, with their new stress, plastic strain,
/// equivalent plastic strain and dissipation; eta = 1/(gamma dt) per lane.
template <class V, int n>
typename V::mask_type plane_lanes(const PlaneLanes<V, n>& c, typename V::mask_type take, const V (&trial)[6], const V& eta,
                                  const V (&pe)[6], const V& eq, V (&stress)[6], V (&pe_out)[6], V& eq_out, V& diss) noexcept {
  using T = typename V::value_type;
  using Mask = typename V::mask_type;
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
  // mohr_coulomb_plane_set: f_0 and the tolerances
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
  // solve_overstress with Phi = F: the closed form, kept where its residual is within tol_f
  // (elsewhere the scalar update takes Newton steps)
  take = take && eta < V(std::numeric_limits<T>::infinity()); // gamma dt = 0: the scalar update's elastic step
  const Mask rate_independent = eta == V(T(0));
  V phi = eta * u / (V(T(1)) + eta * w);
  const V h = phi - eta * (u - w * phi);
  take = take && (rate_independent || stdx::abs(h) <= tol_f);
  const V hi = u / w;
  stdx::where(hi < phi, phi) = hi; // std::clamp(phi, 0, hi)
  stdx::where(phi < V(T(0)), phi) = V(T(0));
  stdx::where(rate_independent, phi) = V(T(0));
  const V lam = u - phi * w;
  take = take && !(lam < -tol_l);
  V sig[3];
  for (int i = 0; i < 3; ++i) sig[i] = p[i] - lam * V(c.Dg0[i]);
  take = take && !(sig[0] < sig[1] - tol_f) && !(sig[1] < sig[2] - tol_f); // the sorted sextant
  const V limit = phi + tol_f;                                            // the planes outside the set
  take = take && !(((a * sig[1] + b * sig[2]) - k) > limit) && !(((a * sig[0] + b * sig[1]) - k) > limit);
  if constexpr (n > 3)
    for (int i = 0; i < 3; ++i) take = take && !((sig[i] - cut) > limit);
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
  return take && sum - sum == V(T(0));
}

} // namespace icefrac::detail
