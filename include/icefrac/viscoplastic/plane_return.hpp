#pragma once
// The return to a surface of planes (no smooth part) in principal space: per active set one
// k x k solve plus the scalar overstress equation (closed form for Phi = F), the closed-form
// plane/edge/apex return of Clausen, Damkilde and Andersen (2006), solved and tested by
// try_active_set (which mohr_coulomb_return.hpp shares); the active set is the first
// KKT-consistent one in a fixed enumeration (the brute-force oracle of docs/derivations.md,
// "Active sets", ordered so the common cases come first), the hydrostatic apex where none is.
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/viscoplastic/active_sets.hpp"
#include "icefrac/viscoplastic/small_solve.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>

namespace icefrac::detail {

/// The planes at a trial point. try_active_set reads a plane set through dot, normal, D_flow and values
/// (mohr_coulomb_return.hpp's MohrCoulombPlanes is the other one).
template <class T, int n> struct PlaneSet {
  static constexpr int count = n;
  std::array<Vec3<T>, n> a, Dg; // normals, D times flows
  std::array<T, n> f, offset;    // f at the trial, offsets [Pa]
  T tol_f, tol_l;                // tolerances on f [Pa] and on the multipliers
  T dot(int i, const Vec3<T>& v) const noexcept { return a[i].dot(v); } ///< normal i . v
  const Vec3<T>& normal(int i) const noexcept { return a[i]; }
  const Vec3<T>& D_flow(int i) const noexcept { return Dg[i]; } ///< D times flow i
  std::array<T, n> values(const Vec3<T>& sig) const noexcept { ///< every plane's f at sig
    std::array<T, n> fs;
    for (int i = 0; i < n; ++i) fs[i] = a[i].dot(sig) - offset[i];
    return fs;
  }
};

/// The planes of Y at a trial point, and the tolerances of the return to them.
template <class Y, class T> PlaneSet<T, Y::plane_count> plane_set(const Y& y, const Vec3<T>& trial, const Mat3<T>& De) noexcept {
  constexpr int n = Y::plane_count;
  PlaneSet<T, n> s;
  T scale = trial.cwiseAbs().maxCoeff();
  for (int i = 0; i < n; ++i) {
    const auto p = yield_traits<Y>::plane(y, i);
    s.a[i] = p.normal;
    s.Dg[i] = De * p.flow;
    s.f[i] = p.normal.dot(trial) - p.offset;
    s.offset[i] = p.offset;
    scale = std::max(scale, std::abs(p.offset));
  }
  s.tol_f = T(256) * std::numeric_limits<T>::epsilon() * scale;
  s.tol_l = s.tol_f / De.cwiseAbs().maxCoeff();
  return s;
}

/// What one active set's return says: accepted, or which tests failed (for the next region).
struct PlaneSetTest {
  bool solved = false, accepted = false;
  bool above = false, below = false; // sigma_2 > sigma_1, sigma_3 > sigma_2 beyond rounding
  unsigned outside = 0u;             // planes not in the set that the return violates
  int worst = -1;                    // the one it violates most
  int negative = -1;                 // the plane of the most negative multiplier, if one is
};

/// The return to the planes idx[0..K) (the members of `mask`) and its tests: the multipliers' signs,
/// the order sigma_1 >= sigma_2 >= sigma_3 (the planes describe the surface near the sorted
/// sextant), the planes outside the set; Q and d sigma/dq when it passes. K is fixed so that the
/// K x K solve and its loops unroll; small_solve's operations do not depend on the storage size.
template <int K, class Planes, class Members, class Inelastic, class T, class Sens = NoSensitivity>
PlaneSetTest try_active_set(const Planes& s, const Members& idx, unsigned mask, const Inelastic& inel, T eta,
                            const Vec3<T>& trial, bool want_Q, PrincipalReturn<T>& out, Sens* sens = nullptr) noexcept {
  constexpr bool sensitivity = !std::is_same_v<Sens, NoSensitivity>;
  constexpr int n = Planes::count;
  PlaneSetTest t;
  ++out.work.active_sets;
  std::array<Vec3<T>, K> Dg;
  for (int r = 0; r < K; ++r) Dg[r] = s.D_flow(idx[r]);
  Eigen::Matrix<T, K, K> A;
  Eigen::Matrix<T, K, 2> B;
  for (int r = 0; r < K; ++r) {
    for (int c = 0; c < K; ++c) A(r, c) = s.dot(idx[r], Dg[c]);
    B(r, 0) = s.f[idx[r]];
    B(r, 1) = T(1);
  }
  const Eigen::Matrix<T, K, K> A_saved = A;
  T growth = T(1);
  if constexpr (K == 1) { // small_solve's operations for one plane: no pivoting, no elimination
    if (!(std::abs(A(0, 0)) > T(64) * std::numeric_limits<T>::epsilon() * std::abs(A(0, 0)))) return t;
    B(0, 0) = B(0, 0) / A(0, 0);
    B(0, 1) = B(0, 1) / A(0, 0);
  } else if (!small_solve_inline<T, K, 2>(A, B, K, 2, &growth)) {
    return t;
  }
  T u = 0, w = 0;
  for (int r = 0; r < K; ++r) {
    u += B(r, 0);
    w += B(r, 1);
  }
  if (!(u > T(0)) || !(w > T(0))) return t;
  t.solved = true;
  const T phi = solve_overstress(inel, eta, u, w, s.tol_f, out.work.newton_iterations);
  bool ok = true;
  Vec3<T> sig = trial;
  T most_negative = -s.tol_l;
  for (int r = 0; r < K; ++r) {
    const T lam = B(r, 0) - phi * B(r, 1);
    if (lam < -s.tol_l) ok = false;
    if (lam < most_negative) {
      most_negative = lam;
      t.negative = idx[r];
    }
    sig -= lam * Dg[r];
  }
  // the order must survive the return to the solve's rounding (nearly parallel planes, phi -> 90
  // deg, amplify it at their edges)
  const T tol_order = s.tol_f * growth;
  t.above = sig[0] < sig[1] - tol_order;
  t.below = sig[1] < sig[2] - tol_order;
  const std::array<T, n> fs = s.values(sig);
  T worst = phi + s.tol_f;
  for (int i = 0; i < n; ++i) {
    if ((mask >> i) & 1u) continue;
    if (fs[i] > phi + s.tol_f) {
      t.outside |= 1u << i;
      if (fs[i] > worst) {
        worst = fs[i];
        t.worst = i;
      }
    }
  }
  if (!ok || t.above || t.below || t.outside) return t;
  t.accepted = true;
  out.stress = sig;
  out.overstress = phi;
  out.active = mask;
  if (want_Q || sensitivity) {
    // Q = I - Gm M^-1 As, M = A + kappa 1 1^T, kappa = d phi / d Lambda = eta / Phi'(phi)
    T kappa = T(0);
    if (eta > T(0)) {
      const T d = inel.overstress_derivative(phi);
      kappa = d > T(0) ? eta / d : eta / std::numeric_limits<T>::epsilon();
    }
    Eigen::Matrix<T, K, K> M;
    for (int r = 0; r < K; ++r)
      for (int c = 0; c < K; ++c) M(r, c) = A_saved(r, c) + kappa;
    if constexpr (sensitivity) { // M dlambda = df/dq, d sigma/dq = -sum Dg dlambda
      constexpr int nq = decltype(sens->stress_by_internal)::ColsAtCompileTime;
      const auto dfdq = sens->part_derivatives(sig);
      Eigen::Matrix<T, K, K> Mq = M;
      Eigen::Matrix<T, K, nq> L;
      for (int r = 0; r < K; ++r) L.row(r) = dfdq.row(idx[r]);
      sens->stress_by_internal.setZero();
      if (small_solve_inline<T, K, nq>(Mq, L, K, nq))
        for (int r = 0; r < K; ++r) sens->stress_by_internal -= Dg[r] * L.row(r);
    }
    if (want_Q) {
      Eigen::Matrix<T, K, 3> X;
      for (int r = 0; r < K; ++r) X.row(r) = s.normal(idx[r]).transpose();
      if (small_solve_inline<T, K, 3>(M, X, K, 3)) {
        Mat3<T> Q = Mat3<T>::Identity();
        for (int r = 0; r < K; ++r) Q -= Dg[r] * X.row(r);
        out.Q = Q;
      }
    }
  }
  return t;
}

/// try_active_set for a mask known only at run time (the enumeration, and the regions' rare sets).
template <class Planes, class Inelastic, class T, class Sens = NoSensitivity>
PlaneSetTest try_plane_set(const Planes& s, const Inelastic& inel, T eta, const Vec3<T>& trial, unsigned mask, bool want_Q,
                           PrincipalReturn<T>& out, Sens* sens = nullptr) noexcept {
  std::array<int, max_active_surfaces> idx{};
  int k = 0;
  for (unsigned m = mask; m != 0u && k < max_active_surfaces; m &= m - 1u) idx[k++] = std::countr_zero(m);
  auto first = [&]<int K>() {
    std::array<int, K> head;
    for (int r = 0; r < K; ++r) head[r] = idx[r];
    return try_active_set<K>(s, head, mask, inel, eta, trial, want_Q, out, sens);
  };
  switch (k) {
  case 1: return first.template operator()<1>();
  case 2: return first.template operator()<2>();
  case 3: return first.template operator()<3>();
  default: return first.template operator()<4>();
  }
}

/// Return to the planes of Y (no smooth part), trial principal stresses sorted.
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> return_to_planes(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                    bool want_Q, Sens* sens = nullptr) noexcept {
  constexpr bool sensitivity = !std::is_same_v<Sens, NoSensitivity>;
  constexpr int n = Y::plane_count;
  static_assert(n <= max_plane_return_surfaces,
                "ImplicitReturn: a surface of planes alone may have at most 16 planes (max_plane_return_surfaces)");
  const auto s = plane_set(y, trial, De);
  const T tol_f = s.tol_f;
  PrincipalReturn<T> out;
  out.stress = trial;
  if (*std::max_element(s.f.begin(), s.f.end()) <= tol_f) return out; // on the surface to rounding: no flow
  if (for_each_active_set<Y, n>(violated_mask(s.f, tol_f, n), [&](unsigned mask) {
        return try_plane_set(s, inel, eta, trial, mask, want_Q, out, sens).accepted;
      }))
    return out;
  // The apex: no active set of the sextant planes is consistent when the volumetric part of the
  // return dominates (non-associated flow, or a trial far beyond the apex): the return is
  // hydrostatic, p = p_tr - K tr(g) Lambda with f_0(p, p, p) = phi, Phi(phi) = eta Lambda.
  {
    const auto p0 = yield_traits<Y>::plane(y, 0);
    const T sf = p0.normal.sum(), tg = p0.flow.sum();
    const T K = De.sum() / T(9);
    const T p_tr = trial.mean();
    if (sf > T(0) && tg > T(0)) {
      const T u = (p_tr - p0.offset / sf) / (K * tg), w = T(1) / (sf * K * tg);
      if (u > T(0)) {
        const T phi = solve_overstress(inel, eta, u, w, tol_f, out.work.newton_iterations);
        const T p = (phi + p0.offset) / sf;
        const Vec3<T> sig = Vec3<T>::Constant(p);
        bool ok = true;
        for (int i = 0; i < n && ok; ++i) {
          const auto pl = yield_traits<Y>::plane(y, i);
          if (pl.normal.dot(sig) - pl.offset > phi + tol_f) ok = false;
        }
        if (ok) {
          out.stress = sig;
          out.overstress = phi;
          out.active = (1u << n) - 1u;
          if (want_Q) {
            const T beta = eta > T(0) ? eta / (K * tg * sf * (inel.overstress_derivative(phi) + eta * w)) : T(0);
            out.Q = Mat3<T>::Constant(beta / T(3));
          }
          if constexpr (sensitivity) apex_sensitivity(*sens, inel, sig, phi, eta, sf, K * tg, 0);
          return out;
        }
      }
    }
  }
  out.status = Status::degenerate;
  return out;
}

} // namespace icefrac::detail
