#pragma once
// Backward-Euler return in principal stress space (isotropic elasticity, isotropic surfaces: the
// returned stress shares the trial eigenvectors). The yield surface is F = max_i f_i over a few
// surfaces (the sharp Mohr-Coulomb planes near the sorted sextant, the Rankine planes, or one
// smooth rounded surface); Perzyna backward Euler with F = max is
//   sigma = sigma_tr - sum_{i in S} lambda_i D g_i,  f_i(sigma) = phi for i in S,
//   Phi(phi) = sum_i lambda_i / (gamma dt),          f_j(sigma) <= phi for j not in S,
// over the active set S (seed 000 eq 2-3 integrated implicitly). The rate-independent return
// (1/(gamma dt) = 0) is the same system with phi = 0 (Koiter's rule at edges and the apex).
// For planes the system is linear: per active set one k x k solve plus a scalar equation in phi
// (closed form for Phi = F), i.e. the closed-form plane/edge/apex return of Clausen, Damkilde and
// Andersen (2006); the active set is the first KKT-consistent one in a fixed enumeration (the
// brute-force oracle of docs/derivations.md, "Active sets", ordered so the common cases come first).
// A smooth surface (Abbo-Sloan) adds a Newton iteration per active set, started from the
// converged point of the largest subset already tried, each step solved by the Schur complement
// of its 3x3 stress block.
#include "icefrac/concepts/material.hpp"
#include "icefrac/concepts/state.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>

namespace icefrac::detail {

/// Surfaces active at once: 3 principal stresses and the overstress fix a point, so a fifth
/// active surface adds no unknown; the active-set solves below are sized for this many.
inline constexpr int max_active_surfaces = 4;
/// Surfaces of a return to planes alone: a bit mask per active set, and a table of the sets
/// tried (all of 1..4 members) built at compile time.
inline constexpr int max_plane_return_surfaces = 16;
/// Surfaces (the smooth part and the planes) of the smooth return: it keeps a warm start per
/// active set, 2^surfaces of them on the stack (about 22 kB in double at this limit).
inline constexpr int max_smooth_return_surfaces = 8;

template <class T> struct PrincipalReturn {
  Vec3<T> stress = Vec3<T>::Zero(); ///< returned principal stresses [Pa]
  Mat3<T> Q = Mat3<T>::Identity();  ///< d sigma_p / d sigma_tr_p [-]
  T overstress = T(0);              ///< phi = F at the returned stress [Pa]
  UpdateWork work{};                ///< active sets tried, Newton iterations (smooth part, overstress)
  unsigned active = 0;              ///< bit mask of the active surfaces
  Status status = Status::ok;
};

/// What a hardening surface's return needs beside Q: d sigma_p / dq at fixed trial, from
/// part_derivatives(p) = d f_part / dq at the returned point (the parts in the return's order).
/// Differentiating the active-set equations f_i(sigma, q) = phi, Phi(phi) = eta Lambda at the
/// converged point gives the same matrices as Q, with df/dq as the right-hand side.
template <class T, int N, class PartDerivatives> struct StressSensitivity {
  PartDerivatives part_derivatives;                                   ///< p -> d f_part / dq
  Eigen::Matrix<T, 3, N> stress_by_internal = Eigen::Matrix<T, 3, N>::Zero(); ///< d sigma_p / dq [Pa per unit q]
};
/// No sensitivity asked (a surface without internal variables).
struct NoSensitivity {};

/// Gaussian elimination with partial pivoting on the leading n x n block, rhs columns in place.
/// Returns false when a pivot is below tol times the largest entry (singular active set);
/// `growth`, if given, is raised to the largest entry over the smallest pivot.
template <class T, int N, int C>
bool small_solve(Eigen::Matrix<T, N, N>& A, Eigen::Matrix<T, N, C>& B, int n, int ncols, T* growth = nullptr) noexcept {
  T amax = T(0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) amax = std::max(amax, std::abs(A(i, j)));
  const T tol = amax * T(64) * std::numeric_limits<T>::epsilon();
  if (!(amax > T(0))) return false;
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(A(r, c)) > std::abs(A(p, c))) p = r;
    if (!(std::abs(A(p, c)) > tol)) return false;
    if (growth) *growth = std::max(*growth, amax / std::abs(A(p, c)));
    if (p != c) {
      for (int j = 0; j < n; ++j) std::swap(A(c, j), A(p, j));
      for (int j = 0; j < ncols; ++j) std::swap(B(c, j), B(p, j));
    }
    const T inv = T(1) / A(c, c);
    for (int r = c + 1; r < n; ++r) {
      const T f = A(r, c) * inv;
      if (f == T(0)) continue;
      for (int j = c; j < n; ++j) A(r, j) -= f * A(c, j);
      for (int j = 0; j < ncols; ++j) B(r, j) -= f * B(c, j);
    }
  }
  for (int c = n - 1; c >= 0; --c) {
    for (int j = 0; j < ncols; ++j) {
      T s = B(c, j);
      for (int k = c + 1; k < n; ++k) s -= A(c, k) * B(k, j);
      B(c, j) = s / A(c, c);
    }
  }
  return true;
}

/// The adjugate of the leading 3x3 block of A, by cofactors (A^-1 = adj / det when det is not
/// small against the block's scale; the callers test that and fall back to pivoting).
template <class M> Mat3<typename M::Scalar> adjugate3(const M& A) noexcept {
  Mat3<typename M::Scalar> Ai;
  Ai(0, 0) = A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1);
  Ai(0, 1) = A(0, 2) * A(2, 1) - A(0, 1) * A(2, 2);
  Ai(0, 2) = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1);
  Ai(1, 0) = A(1, 2) * A(2, 0) - A(1, 0) * A(2, 2);
  Ai(1, 1) = A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0);
  Ai(1, 2) = A(0, 2) * A(1, 0) - A(0, 0) * A(1, 2);
  Ai(2, 0) = A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0);
  Ai(2, 1) = A(0, 1) * A(2, 0) - A(0, 0) * A(2, 1);
  Ai(2, 2) = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  return Ai;
}

/// The active-set Newton system [A B; C E] x = rhs (A the 3x3 stress block, E the k x k multiplier
/// block, m = 3 + k rows) by its Schur complement: A^-1 from cofactors, then the k x k system
/// S = E - C A^-1 B. A = I + mu D Hg / 2G is well conditioned at any sensible multiplier; where
/// it is not (|det A| below 1e-4 of its scale), the whole system goes to small_solve's pivoting.
/// A few hundred instructions less per Newton step than elimination on the full system.
template <class T, int N, int C>
bool active_set_solve(const Eigen::Matrix<T, N, N>& J, Eigen::Matrix<T, N, C>& X, int m, int ncols) noexcept {
  const int k = m - 3;
  Mat3<T> Ai = adjugate3(J);
  const T det = J(0, 0) * Ai(0, 0) + J(0, 1) * Ai(1, 0) + J(0, 2) * Ai(2, 0);
  const T amax = J.template topLeftCorner<3, 3>().cwiseAbs().maxCoeff();
  if (k < 1 || k > 4 || !(std::abs(det) > T(1e-4) * amax * amax * amax)) {
    Eigen::Matrix<T, N, N> Jw = J;
    return small_solve<T, N, C>(Jw, X, m, ncols);
  }
  Ai /= det;
  Eigen::Matrix<T, 3, 4> Z; // A^-1 B
  for (int c = 0; c < k; ++c) Z.col(c) = Ai * J.template block<3, 1>(0, 3 + c);
  Eigen::Matrix<T, 4, 4> S;
  Eigen::Matrix<T, 4, C> R;
  Eigen::Matrix<T, 3, C> Y; // A^-1 rhs_top
  for (int j = 0; j < ncols; ++j) Y.col(j) = Ai * X.template block<3, 1>(0, j);
  for (int r = 0; r < k; ++r) {
    const Eigen::Matrix<T, 1, 3> Cr = J.template block<1, 3>(3 + r, 0);
    for (int c = 0; c < k; ++c) S(r, c) = J(3 + r, 3 + c) - Cr.dot(Z.col(c).transpose());
    for (int j = 0; j < ncols; ++j) R(r, j) = X(3 + r, j) - Cr.dot(Y.col(j).transpose());
  }
  if (k == 1) { // a scalar Schur complement (one active surface): no elimination
    if (!(std::abs(S(0, 0)) > T(0))) { // small_solve's test for n = 1
      Eigen::Matrix<T, N, N> Jw = J;
      return small_solve<T, N, C>(Jw, X, m, ncols);
    }
    for (int j = 0; j < ncols; ++j) R(0, j) /= S(0, 0);
  } else if (!small_solve<T, 4, C>(S, R, k, ncols)) {
    Eigen::Matrix<T, N, N> Jw = J;
    return small_solve<T, N, C>(Jw, X, m, ncols);
  }
  for (int j = 0; j < ncols; ++j) {
    Vec3<T> top = Y.col(j);
    for (int c = 0; c < k; ++c) {
      top -= Z.col(c) * R(c, j);
      X(3 + c, j) = R(c, j);
    }
    X.template block<3, 1>(0, j) = top;
  }
  return true;
}

/// All masks of n bits with 1..max_active_surfaces members, by size, then value.
template <int n> constexpr auto active_set_order() noexcept {
  constexpr int count = [] {
    int c = 0;
    for (unsigned m = 1; m < (1u << n); ++m)
      if (std::popcount(m) <= max_active_surfaces) ++c;
    return c;
  }();
  std::array<unsigned, count> out{};
  int k = 0;
  for (int size = 1; size <= max_active_surfaces; ++size)
    for (unsigned m = 1; m < (1u << n); ++m)
      if (std::popcount(m) == size) out[k++] = m;
  return out;
}

/// The bit mask of the surfaces violated at the trial point (f_i > tol_f).
template <class Values, class T> constexpr unsigned violated_mask(const Values& f, T tol_f, int n) noexcept {
  unsigned v = 0u;
  for (int i = 0; i < n; ++i)
    if (f[i] > tol_f) v |= 1u << i;
  return v;
}

/// Which pass tries an active set: first the sets whose surfaces all are violated at the trial
/// point, then those with at least one violated and one not.
constexpr bool tried_in_pass(unsigned mask, unsigned violated, int pass) noexcept {
  const bool all_violated = (mask & ~violated) == 0u, any_violated = (mask & violated) != 0u;
  return pass == 0 ? all_violated : (any_violated && !all_violated);
}

/// D in principal space: (K - 2G/3) 1 1^T + 2G I.
template <class T> Mat3<T> principal_stiffness(T K, T G) noexcept {
  Mat3<T> D = Mat3<T>::Constant(K - T(2) * G / T(3));
  D.diagonal().array() += T(2) * G;
  return D;
}

/// The scalar equation Phi(phi) = eta (u - w phi) for the overstress phi of a linear active set
/// (Lambda = u - w phi is the multiplier sum); closed form for Phi = F, else safeguarded Newton.
template <class T, class Inelastic> T solve_overstress(const Inelastic& inel, T eta, T u, T w, T tol, int& iters) noexcept {
  if (eta == T(0)) return T(0);
  T phi = eta * u / (T(1) + eta * w); // exact for Phi = F
  const T hi = u / w;
  T lo = T(0), up = hi;
  for (int it = 0; it < 60; ++it) {
    const T h = inel.overstress(phi) - eta * (u - w * phi);
    if (std::abs(h) <= tol) break;
    ++iters;
    if (h > T(0)) up = phi; else lo = phi;
    const T d = inel.overstress_derivative(phi) + eta * w;
    T next = phi - h / d;
    if (!(next > lo && next < up)) next = (lo + up) / T(2);
    phi = next;
  }
  return std::clamp(phi, T(0), hi);
}

/// d sigma_p / dq of a hydrostatic (apex) return p 1 on part `part`: sf dp + df/dq = d phi and
/// d phi = kappa d Lambda, dp = -K tr(g) d Lambda, so dp/dq = -(df/dq) / (sf + kappa / (K tr g)).
template <class Sens, class Inelastic, class T>
void apex_sensitivity(Sens& sens, const Inelastic& inel, const Vec3<T>& sig, T phi, T eta, T sf, T Ktg, int part) noexcept {
  T kappa = T(0);
  if (eta > T(0)) {
    const T d = inel.overstress_derivative(phi);
    kappa = d > T(0) ? eta / d : eta / std::numeric_limits<T>::epsilon();
  }
  const auto dp = (-sens.part_derivatives(sig).row(part) / (sf + kappa / Ktg)).eval();
  for (int a = 0; a < 3; ++a) sens.stress_by_internal.row(a) = dp;
}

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

/// The Newton system of return_to_smooth for the smooth surface alone, its most common active
/// set, kept in blocks: [A b; c d] (x, mu) with A = I + mu/2G D Hg, b = D g / 2G, c = Phi' n row,
/// d = -eta/2G row (the general loop's rows and scalings, so the same steps).
template <class T> struct SmoothAloneSystem {
  Mat3<T> A;
  Vec3<T> b, c;
  T d;
};

/// J dx = rhs for SmoothAloneSystem by the same scalar Schur complement as active_set_solve, and
/// its pivoted fallback when A is near singular or the complement is zero.
template <class T> bool smooth_alone_solve(const SmoothAloneSystem<T>& J, Eigen::Matrix<T, 4, 1>& x) noexcept {
  const Mat3<T>& A = J.A;
  Mat3<T> Ai = adjugate3(A);
  const T det = A(0, 0) * Ai(0, 0) + A(0, 1) * Ai(1, 0) + A(0, 2) * Ai(2, 0);
  const T amax = A.cwiseAbs().maxCoeff();
  T S = T(0);
  Vec3<T> z, y;
  if (std::abs(det) > T(1e-4) * amax * amax * amax) {
    Ai /= det;
    z = Ai * J.b;
    y = Ai * x.template head<3>();
    S = J.d - J.c.dot(z);
  }
  if (!(std::abs(S) > T(0))) { // near-singular A or a zero complement: pivoted elimination
    Eigen::Matrix<T, 4, 4> M;
    M << A, J.b, J.c.transpose(), J.d;
    return small_solve<T, 4, 1>(M, x, 4, 1);
  }
  const T dmu = (x[3] - J.c.dot(y)) / S;
  x.template head<3>() = y - z * dmu;
  x[3] = dmu;
  return true;
}

/// return_to_smooth's Newton (same steps, line search, stall and convergence tests) for the
/// smooth surface alone, on 4 unknowns instead of the general loop's 7x7 of runtime size.
/// sig and mu hold the start and, when it returns true, the converged point; J is the system there.
template <class Y, class Inelastic, class T>
bool smooth_alone_newton(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta, T tol_f,
                         Vec3<T>& sig, T& mu, T& f0_last, SmoothAloneSystem<T>& J, int& iterations) noexcept {
  using Vec4 = Eigen::Matrix<T, 4, 1>;
  const bool associated = yield_traits<Y>::associated(y);
  const T ls = De(0, 0) - De(0, 1);
  const T row = T(1) / (T(1) + eta / ls);
  auto system = [&](const Vec3<T>& sg, T m, Vec4& rr, SmoothAloneSystem<T>& JJ) {
    const auto F = y.smooth_yield(sg);
    Vec3<T> Dg;
    if (associated) {
      Dg = De * F.gradient;
      JJ.A = Mat3<T>::Identity() + (m / ls) * (De * F.hessian);
    } else {
      const auto G = yield_traits<Y>::smooth_potential(y, sg);
      Dg = De * G.gradient;
      JJ.A = Mat3<T>::Identity() + (m / ls) * (De * G.hessian);
    }
    JJ.b = Dg / ls;
    rr.template head<3>() = sg - trial + (m / ls) * Dg;
    const T f0 = F.value;
    rr[3] = ((f0 < T(0) ? f0 : inel.overstress(f0)) - eta * (m / ls)) * row;
    JJ.c = ((f0 < T(0) ? T(1) : inel.overstress_derivative(f0)) * row) * F.gradient;
    JJ.d = -(eta / ls) * row;
    f0_last = f0;
    return std::pair<T, T>(rr.squaredNorm(), rr.cwiseAbs().maxCoeff());
  };
  SmoothAloneSystem<T> Jn;
  Vec4 r, r_new;
  auto [merit, res] = system(sig, mu, r, J);
  int stalled = 0;
  for (int it = 0; it < 30; ++it) {
    ++iterations;
    if (res <= tol_f) return true;
    Vec4 dx = -r;
    if (!smooth_alone_solve(J, dx)) return false;
    T alpha = 1, mu_new = mu;
    Vec3<T> sig_new;
    std::pair<T, T> mr{};
    for (int backtrack = 0; backtrack < 12; ++backtrack) {
      sig_new = sig + alpha * dx.template head<3>();
      mu_new = mu + alpha * dx[3];
      mr = system(sig_new, mu_new, r_new, Jn);
      if (mr.first <= (T(1) - T(1e-4) * alpha) * merit || mr.second <= tol_f) break;
      alpha /= T(2);
    }
    stalled = alpha < T(1e-3) ? stalled + 1 : 0;
    if (stalled >= 3 || !all_finite(sig_new)) return false;
    sig = sig_new;
    mu = mu_new;
    r = r_new;
    J = Jn;
    merit = mr.first;
    res = mr.second;
  }
  return false;
}

/// Return to a smooth surface (index 0) plus the planes of Y (indices 1..), Newton per active set.
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> return_to_smooth(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                    bool want_Q, Sens* sens = nullptr) noexcept {
  constexpr bool sensitivity = !std::is_same_v<Sens, NoSensitivity>;
  constexpr int np = Y::plane_count;
  constexpr int n = 1 + np;
  static_assert(n <= max_smooth_return_surfaces,
                "ImplicitReturn: a surface with a smooth part may have at most 7 planes besides it "
                "(max_smooth_return_surfaces: a warm start per active set, 2^(1 + plane_count), on the stack)");
  T scale = trial.cwiseAbs().maxCoeff();
  std::array<T, n> f_tr;
  f_tr[0] = yield_traits<Y>::smooth_yield_value(y, trial);
  for (int i = 0; i < np; ++i) {
    const auto p = yield_traits<Y>::plane(y, i);
    f_tr[1 + i] = p.normal.dot(trial) - p.offset;
    scale = std::max(scale, std::abs(p.offset));
  }
  scale = std::max(scale, std::abs(f_tr[0]));
  const T tol_f = T(256) * std::numeric_limits<T>::epsilon() * scale;
  const T tol_l = tol_f / De.cwiseAbs().maxCoeff();
  PrincipalReturn<T> out;
  out.stress = trial;
  if (*std::max_element(f_tr.begin(), f_tr.end()) <= tol_f) return out; // on the surface to rounding: no flow
  using MatN = Eigen::Matrix<T, 3 + n, 3 + n>;
  using VecN = Eigen::Matrix<T, 3 + n, 1>;

  const bool associated = yield_traits<Y>::associated(y);
  // values, normals, flows and flow Hessians of surface i at sigma
  auto eval = [&](int i, const Vec3<T>& s, T& fv, Vec3<T>& nv, Vec3<T>& gv, Mat3<T>& Hg) {
    if (i == 0) {
      const auto F = y.smooth_yield(s);
      fv = F.value;
      nv = F.gradient;
      if (associated) { // G = F + const: one evaluation
        gv = F.gradient;
        Hg = F.hessian;
      } else {
        const auto G = yield_traits<Y>::smooth_potential(y, s);
        gv = G.gradient;
        Hg = G.hessian;
      }
    } else {
      const auto p = yield_traits<Y>::plane(y, i - 1);
      fv = p.normal.dot(s) - p.offset;
      nv = p.normal;
      gv = p.flow;
      Hg.setZero();
    }
  };

  // Converged points of the active sets tried so far (even those that failed the KKT checks):
  // a larger set starts its Newton from the largest converged subset, not from the trial. Where
  // two surfaces are nearly parallel (the rounded cone at phi -> 90 deg against the cap), the
  // Newton from a trial far outside diverges, from a subset's return it is a small correction.
  static constexpr unsigned mask_count = 1u << n;
  std::array<Vec3<T>, mask_count> warm_sig;
  std::array<std::array<T, n>, mask_count> warm_lam; // by surface index, mu = lambda 2G
  std::array<bool, mask_count> warm{};
  static constexpr auto order = active_set_order<n>();
  const unsigned violated = violated_mask(f_tr, tol_f, n);
  for (int pass = 0; pass < 2; ++pass) {
    for (const unsigned mask : order) {
      if (!tried_in_pass(mask, violated, pass)) continue;
      if (!yield_traits<Y>::plausible_active_set(mask)) continue;
      ++out.work.active_sets;
      int idx[max_active_surfaces], k = 0;
      for (int i = 0; i < n; ++i)
        if (mask & (1u << i)) idx[k++] = i;
      const int m = 3 + k;
      Vec3<T> sig = trial;
      T lam[4] = {0, 0, 0, 0};
      {
        unsigned from = 0u;
        for (unsigned sub = (mask - 1u) & mask; sub != 0u; sub = (sub - 1u) & mask)
          if (warm[sub] && std::popcount(sub) > std::popcount(from)) from = sub;
        if (from != 0u) {
          sig = warm_sig[from];
          for (int c = 0; c < k; ++c) lam[c] = (from & (1u << idx[c])) ? warm_lam[from][idx[c]] : T(0);
        }
      }
      bool converged = false;
      MatN Jbuf[2]; // the Jacobian at the current point and at the line search's trial point
      int cur = 0;
      VecN r;
      // residual (and Jacobian) of the active-set system at (sig, mu); the unknown multipliers are
      // mu = lambda 2G [Pa], so that every column of the Jacobian is O(1)
      const T ls = De(0, 0) - De(0, 1);
      T f0_last = T(0); // f of the first active surface at the last point evaluated (the current one)
      auto system = [&](const Vec3<T>& sg, const T* lm, VecN& rr, MatN* JJ) {
        Vec3<T> rs = sg - trial;
        if (JJ) { // every entry of the leading m x m block is written below but the zero block
          JJ->template topLeftCorner<3, 3>().setIdentity();  // of the multipliers in rows 4.. (f_c - f_0 has no mu)
          for (int rw = 4; rw < m; ++rw)
            for (int cl = 3; cl < m; ++cl) (*JJ)(rw, cl) = T(0);
        }
        T f0 = 0, Lam = 0;
        Vec3<T> n0 = Vec3<T>::Zero();
        for (int c = 0; c < k && c < n; ++c) {
          T fv;
          Vec3<T> nv, gv;
          Mat3<T> Hg;
          eval(idx[c], sg, fv, nv, gv, Hg);
          const Vec3<T> Dg = De * gv;
          rs += (lm[c] / ls) * Dg;
          Lam += lm[c] / ls;
          if (JJ) {
            if (idx[c] == 0) JJ->template topLeftCorner<3, 3>() += (lm[c] / ls) * (De * Hg); // planes: Hg = 0
            JJ->template block<3, 1>(0, 3 + c) = Dg / ls;
          }
          if (c == 0) {
            f0 = fv;
            n0 = nv;
          } else {
            rr[3 + c] = fv - f0;
            if (JJ) JJ->template block<1, 3>(3 + c, 0) = (nv - n0).transpose();
          }
        }
        // first active surface: Phi(f0) = eta Lambda (Phi extended by F below 0 for Newton), the row
        // divided by 1 + eta/2G so that a tiny gamma dt (huge eta) leaves it O(1)
        const T row = T(1) / (T(1) + eta / ls);
        rr[3] = ((f0 < T(0) ? f0 : inel.overstress(f0)) - eta * Lam) * row;
        if (JJ) {
          const T dPhi = f0 < T(0) ? T(1) : inel.overstress_derivative(f0);
          JJ->template block<1, 3>(3, 0) = (dPhi * row) * n0.transpose();
          for (int c = 0; c < k; ++c) (*JJ)(3, 3 + c) = -(eta / ls) * row;
        }
        rr.template head<3>() = rs;
        f0_last = f0;
        T sq = 0, mx = 0;
        for (int i = 0; i < m; ++i) {
          sq += rr[i] * rr[i];
          mx = std::max(mx, std::abs(rr[i]));
        }
        return std::pair<T, T>(sq, mx);
      };
      if (mask == 1u) { // the smooth surface alone
        SmoothAloneSystem<T> Js;
        converged = smooth_alone_newton(y, inel, trial, De, eta, tol_f, sig, lam[0], f0_last, Js, out.work.newton_iterations);
        if (converged && (want_Q || sensitivity)) { // the general system at sig for Q below
          Jbuf[cur].template topLeftCorner<3, 3>() = Js.A;
          Jbuf[cur].template block<3, 1>(0, 3) = Js.b;
          Jbuf[cur].template block<1, 3>(3, 0) = Js.c.transpose();
          Jbuf[cur](3, 3) = Js.d;
        }
      }
      auto [merit, res] = mask == 1u ? std::pair<T, T>(T(0), T(0)) : system(sig, lam, r, &Jbuf[cur]);
      int stalled = 0;
      for (int it = 0; it < 30 && mask != 1u; ++it) {
        ++out.work.newton_iterations;
        if (res <= tol_f) {
          converged = true;
          break;
        }
        VecN dx = -r;
        if (!active_set_solve<T, 3 + n, 1>(Jbuf[cur], dx, m, 1)) break;
        // backtracking on |r|^2: the hyperbolic apex and the rounded corners curve strongly
        T alpha = 1;
        Vec3<T> sig_new;
        T lam_new[4] = {0, 0, 0, 0};
        VecN r_new;
        std::pair<T, T> mr{};
        for (int backtrack = 0; backtrack < 12; ++backtrack) {
          sig_new = sig + alpha * dx.template head<3>();
          for (int c = 0; c < k; ++c) lam_new[c] = lam[c] + alpha * dx[3 + c];
          mr = system(sig_new, lam_new, r_new, &Jbuf[1 - cur]);
          if (mr.first <= (T(1) - T(1e-4) * alpha) * merit || mr.second <= tol_f) break;
          alpha /= T(2);
        }
        // an active set without a solution stalls the line search: give it up early
        stalled = alpha < T(1e-3) ? stalled + 1 : 0;
        if (stalled >= 3 || !all_finite(sig_new)) break;
        sig = sig_new;
        for (int c = 0; c < k; ++c) lam[c] = lam_new[c];
        r = r_new;
        cur = 1 - cur;
        merit = mr.first;
        res = mr.second;
      }
      if (!converged) continue;
      warm[mask] = true;
      warm_sig[mask] = sig;
      for (int c = 0; c < k; ++c) warm_lam[mask][idx[c]] = lam[c];
      bool ok = sig[0] >= sig[1] - tol_f && sig[1] >= sig[2] - tol_f;
      for (int c = 0; c < k; ++c)
        if (lam[c] < -tol_l * ls) ok = false;
      const T phi = std::max(f0_last, T(0)); // the last system() call was at sig
      for (int i = 0; i < n && ok; ++i)
        if (!(mask & (1u << i))) {
          T fi;
          if (i == 0) {
            fi = yield_traits<Y>::smooth_yield_value(y, sig);
          } else {
            const auto p = yield_traits<Y>::plane(y, i - 1);
            fi = p.normal.dot(sig) - p.offset;
          }
          if (fi > phi + tol_f) ok = false;
        }
      if (!ok) continue;
      out.stress = sig;
      out.overstress = phi;
      out.active = mask;
      if (want_Q) {
        // d x / d sigma_tr = J^-1 [I; 0]: the top block is Q
        Eigen::Matrix<T, 3 + n, 3> X = Eigen::Matrix<T, 3 + n, 3>::Zero();
        X.template topRows<3>().setIdentity();
        if (active_set_solve<T, 3 + n, 3>(Jbuf[cur], X, m, 3)) out.Q = X.template topRows<3>();
      }
      if constexpr (sensitivity) {
        // d x / dq = -J^-1 dr/dq: the flow does not depend on q, so only the f rows have a term
        constexpr int nq = decltype(sens->stress_by_internal)::ColsAtCompileTime;
        const auto dfdq = sens->part_derivatives(sig);
        const T dPhi = f0_last < T(0) ? T(1) : inel.overstress_derivative(f0_last);
        Eigen::Matrix<T, 3 + n, nq> X = Eigen::Matrix<T, 3 + n, nq>::Zero();
        X.row(3) = -(dPhi / (T(1) + eta / ls)) * dfdq.row(idx[0]);
        for (int c = 1; c < k && c < n; ++c) X.row(3 + c) = dfdq.row(idx[0]) - dfdq.row(idx[c]);
        sens->stress_by_internal.setZero();
        if (active_set_solve<T, 3 + n, nq>(Jbuf[cur], X, m, nq)) sens->stress_by_internal = X.template topRows<3>();
      }
      return out;
    }
  }
  // The apex (a = 0 leaves the rounded cone a sharp tip that Newton cannot reach): a hydrostatic
  // return p = p_tr - K tr(g) Lambda with f(p, p, p) = phi, Phi(phi) = eta Lambda.
  {
    const auto F0 = y.smooth_yield(Vec3<T>::Zero());
    const T sf = F0.gradient.sum(), tg = yield_traits<Y>::smooth_potential(y, Vec3<T>::Zero()).gradient.sum();
    const T K = De.sum() / T(9);
    const T p_tr = trial.mean();
    if (sf > T(0) && tg > T(0)) {
      const T u = (p_tr + F0.value / sf) / (K * tg), w = T(1) / (sf * K * tg);
      if (u > T(0)) {
        const T phi = solve_overstress(inel, eta, u, w, tol_f, out.work.newton_iterations);
        const Vec3<T> sig = Vec3<T>::Constant((phi - F0.value) / sf);
        bool ok = true;
        for (int i = 0; i < np && ok; ++i) {
          const auto pl = yield_traits<Y>::plane(y, i);
          if (pl.normal.dot(sig) - pl.offset > phi + tol_f) ok = false;
        }
        if (ok) {
          out.stress = sig;
          out.overstress = phi;
          out.active = 1u;
          if (want_Q) {
            const T beta = eta > T(0) ? eta / (K * tg * sf * (inel.overstress_derivative(phi) + eta * w)) : T(0);
            out.Q = Mat3<T>::Constant(beta / T(3));
          }
          if constexpr (sensitivity) apex_sensitivity(*sens, inel, sig, phi, eta, sf, K * tg, 0);
          out.status = Status::ok;
          return out;
        }
      }
    }
  }
  // No strength at all on the hydrostatic axis (phi = 0 and c = 0 rounded to a line): the
  // deviator is removed, a documented fallback; the mean stress is lowered onto the planes (the
  // cap) where they cut the axis below it, if the surface is still a line there.
  {
    T p_fb = trial.mean();
    for (int i = 0; i < np; ++i) {
      const auto pl = yield_traits<Y>::plane(y, i);
      if (pl.normal.sum() > T(0)) p_fb = std::min(p_fb, pl.offset / pl.normal.sum());
    }
    const auto F0 = y.smooth_yield(Vec3<T>::Constant(p_fb));
    if (F0.value <= tol_f && (p_fb == trial.mean() || F0.value >= -tol_f)) {
      out.stress = Vec3<T>::Constant(p_fb);
      out.overstress = T(0);
      out.active = 1u;
      if (want_Q) out.Q = Mat3<T>::Constant(p_fb == trial.mean() ? T(1) / T(3) : T(0)); // on the cap: p fixed
      out.status = Status::degenerate;
      bool ok = true;
      for (int i = 0; i < np && ok; ++i) {
        const auto pl = yield_traits<Y>::plane(y, i);
        if (pl.normal.dot(out.stress) - pl.offset > tol_f) ok = false;
      }
      if (ok) return out;
    }
  }
  out.status = Status::not_converged;
  return out;
}

template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> principal_return(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                    bool want_Q, Sens* sens = nullptr) noexcept {
  if constexpr (Y::has_smooth_part)
    return return_to_smooth(y, inel, trial, De, eta, want_Q, sens);
  else
    return return_to_planes(y, inel, trial, De, eta, want_Q, sens);
}

} // namespace icefrac::detail
