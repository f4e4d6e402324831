#pragma once
// The small dense solves of the principal-space returns: pivoted elimination on a leading block,
// the 3x3 adjugate, and the active-set Newton system by the Schur complement of its stress block.
#include "icefrac/core/tensor.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace icefrac::detail {

/// Gaussian elimination with partial pivoting on the leading n x n block, rhs columns in place.
/// Returns false when a pivot is below tol times the largest entry (singular active set);
/// `growth`, if given, is raised to the largest entry over the smallest pivot. Always inlined,
/// for the callers whose n and ncols are constants (the loops then unroll); small_solve below
/// is the same elimination as a call.
template <class T, int N, int C>
[[gnu::always_inline]] inline bool small_solve_inline(Eigen::Matrix<T, N, N>& A, Eigen::Matrix<T, N, C>& B, int n, int ncols,
                                                      T* growth = nullptr) noexcept {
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

/// small_solve_inline as a call (the sizes known at run time).
template <class T, int N, int C>
bool small_solve(Eigen::Matrix<T, N, N>& A, Eigen::Matrix<T, N, C>& B, int n, int ncols, T* growth = nullptr) noexcept {
  return small_solve_inline<T, N, C>(A, B, n, ncols, growth);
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


} // namespace icefrac::detail
