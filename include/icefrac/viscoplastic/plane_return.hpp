#pragma once
// The return to a surface of planes (no smooth part) in principal space: per active set one
// k x k solve plus the scalar overstress equation (closed form for Phi = F), the closed-form
// plane/edge/apex return of Clausen, Damkilde and Andersen (2006); the active set is the first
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
#include <limits>
#include <type_traits>

namespace icefrac::detail {

/// Return to the planes of Y (no smooth part), trial principal stresses sorted.
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> return_to_planes(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                    bool want_Q, Sens* sens = nullptr) noexcept {
  constexpr bool sensitivity = !std::is_same_v<Sens, NoSensitivity>;
  constexpr int n = Y::plane_count;
  static_assert(n <= max_plane_return_surfaces,
                "ImplicitReturn: a surface of planes alone may have at most 16 planes (max_plane_return_surfaces)");
  std::array<Vec3<T>, n> a, Dg;
  std::array<T, n> f;
  T scale = trial.cwiseAbs().maxCoeff();
  for (int i = 0; i < n; ++i) {
    const auto p = yield_traits<Y>::plane(y, i);
    a[i] = p.normal;
    Dg[i] = De * p.flow;
    f[i] = p.normal.dot(trial) - p.offset;
    scale = std::max(scale, std::abs(p.offset));
  }
  const T tol_f = T(256) * std::numeric_limits<T>::epsilon() * scale;
  const T dmax = De.cwiseAbs().maxCoeff();
  const T tol_l = tol_f / dmax;
  PrincipalReturn<T> out;
  out.stress = trial;
  if (*std::max_element(f.begin(), f.end()) <= tol_f) return out; // on the surface to rounding: no flow
  static constexpr auto order = active_set_order<n>();
  const unsigned violated = violated_mask(f, tol_f, n);
  for (int pass = 0; pass < 2; ++pass) {
    for (const unsigned mask : order) {
      if (!tried_in_pass(mask, violated, pass)) continue;
      if (!yield_traits<Y>::plausible_active_set(mask)) continue;
      ++out.work.active_sets;
      int idx[max_active_surfaces], k = 0;
      for (int i = 0; i < n; ++i)
        if (mask & (1u << i)) idx[k++] = i;
      Eigen::Matrix<T, 4, 4> A;
      Eigen::Matrix<T, 4, 2> B;
      for (int r = 0; r < k; ++r) {
        for (int c = 0; c < k; ++c) A(r, c) = a[idx[r]].dot(Dg[idx[c]]);
        B(r, 0) = f[idx[r]];
        B(r, 1) = T(1);
      }
      const Eigen::Matrix<T, 4, 4> A_saved = A;
      T growth = T(1);
      if (!small_solve<T, 4, 2>(A, B, k, 2, &growth)) continue;
      T u = 0, w = 0;
      for (int r = 0; r < k; ++r) {
        u += B(r, 0);
        w += B(r, 1);
      }
      if (!(u > T(0)) || !(w > T(0))) continue;
      const T phi = solve_overstress(inel, eta, u, w, tol_f, out.work.newton_iterations);
      T lam[4];
      bool ok = true;
      Vec3<T> sig = trial;
      for (int r = 0; r < k; ++r) {
        lam[r] = B(r, 0) - phi * B(r, 1);
        if (lam[r] < -tol_l) ok = false;
        sig -= lam[r] * Dg[idx[r]];
      }
      // the planes describe the surface near the sorted sextant: the order must survive the return,
      // to the solve's rounding (nearly parallel planes, phi -> 90 deg, amplify it at their edges)
      const T tol_order = tol_f * growth;
      if (!ok || sig[0] < sig[1] - tol_order || sig[1] < sig[2] - tol_order) continue;
      for (int i = 0; i < n && ok; ++i)
        if (!(mask & (1u << i))) {
          const auto p = yield_traits<Y>::plane(y, i);
          if (p.normal.dot(sig) - p.offset > phi + tol_f) ok = false;
        }
      if (!ok) continue;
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
        Eigen::Matrix<T, 4, 4> M = A_saved;
        for (int r = 0; r < k; ++r)
          for (int c = 0; c < k; ++c) M(r, c) += kappa;
        if constexpr (sensitivity) { // M dlambda = df/dq, d sigma/dq = -sum Dg dlambda
          constexpr int nq = decltype(sens->stress_by_internal)::ColsAtCompileTime;
          const auto dfdq = sens->part_derivatives(sig);
          Eigen::Matrix<T, 4, 4> Mq = M;
          Eigen::Matrix<T, 4, nq> L;
          for (int r = 0; r < k; ++r) L.row(r) = dfdq.row(idx[r]);
          sens->stress_by_internal.setZero();
          if (small_solve<T, 4, nq>(Mq, L, k, nq))
            for (int r = 0; r < k; ++r) sens->stress_by_internal -= Dg[idx[r]] * L.row(r);
        }
        if (want_Q) {
          Eigen::Matrix<T, 4, 3> X;
          for (int r = 0; r < k; ++r) X.row(r) = a[idx[r]].transpose();
          if (small_solve<T, 4, 3>(M, X, k, 3)) {
            Mat3<T> Q = Mat3<T>::Identity();
            for (int r = 0; r < k; ++r) Q -= Dg[idx[r]] * X.row(r);
            out.Q = Q;
          }
        }
      }
      return out;
    }
  }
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
