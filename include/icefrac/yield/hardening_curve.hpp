#pragma once
// Strength against the equivalent plastic strain kappa = int sqrt(2/3 d eps_p : d eps_p): the
// HardeningCurve policies a hardening surface reads its cohesion from (SofteningMohrCoulomb),
// and the evolution of kappa itself. A modulus < 0 softens (the crushing of ice past its peak),
// > 0 hardens.
//   LinearHardening       c = c0 + H kappa, held at a bound once it reaches it
//   ExponentialHardening  c = c_r + (c0 - c_r) exp(-kappa / kappa_r)
//   TabulatedHardening    piecewise linear through (kappa_i, c_i), constant past the last point
//                         (a tabulated curve as FE codes take it, e.g. *MAT_MOHR_COULOMB tables)
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/error.hpp"
#include "icefrac/core/range.hpp"
#include "icefrac/core/tensor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <span>
#include <utility>

namespace icefrac {

/// c = c0 + H kappa until it reaches `bound`, then bound (a floor when softening, a cap when
/// hardening). c0 [Pa] in [0, 1e11], H [Pa] finite, bound [Pa] in [0, c0] for H < 0 and in
/// [c0, inf] for H >= 0.
template <class T> class LinearHardening {
public:
  using scalar_type = T;
  LinearHardening(T initial, T modulus, T bound) {
    range::strength_or_zero("initial", initial);
    check::finite("modulus", modulus);
    if (modulus < T(0)) check::closed("bound", bound, T(0), initial, "[0, initial] Pa when softening");
    else check::require(!(bound < initial), "bound", bound, "[initial, inf] Pa when hardening");
    c0_ = initial;
    h_ = modulus;
    bound_ = bound;
    kappa_bound_ = modulus != T(0) ? (bound - initial) / modulus : std::numeric_limits<T>::infinity();
  }
  T value(T kappa) const noexcept { return kappa < kappa_bound_ ? c0_ + h_ * kappa : bound_; }
  T derivative(T kappa) const noexcept { return kappa < kappa_bound_ ? h_ : T(0); }
  T initial() const noexcept { return c0_; }
  T modulus() const noexcept { return h_; }
  T bound() const noexcept { return bound_; }

private:
  T c0_ = 0, h_ = 0, bound_ = 0; // [Pa]
  T kappa_bound_ = 0;            // [-] where c reaches the bound
};

/// c = c_r + (c0 - c_r) exp(-kappa / kappa_r): c0 [Pa] and c_r [Pa] in [0, 1e11] (c_r < c0 softens),
/// kappa_r [-] > 0 the strain over which 63 % of the change happens.
template <class T> class ExponentialHardening {
public:
  using scalar_type = T;
  ExponentialHardening(T initial, T residual, T kappa_scale) {
    range::strength_or_zero("initial", initial);
    range::strength_or_zero("residual", residual);
    check::positive("kappa_scale", kappa_scale);
    c0_ = initial;
    cr_ = residual;
    inv_scale_ = T(1) / kappa_scale;
  }
  T value(T kappa) const noexcept { return cr_ + (c0_ - cr_) * std::exp(-kappa * inv_scale_); }
  T derivative(T kappa) const noexcept { return -(c0_ - cr_) * inv_scale_ * std::exp(-kappa * inv_scale_); }

private:
  T c0_ = 0, cr_ = 0; // [Pa]
  T inv_scale_ = 1;   // [-]
};

/// Piecewise linear through up to Capacity points (kappa_i [-], c_i [Pa]): kappa_0 = 0, kappa
/// strictly increasing, c_i in [0, 1e11]; c is c_last past the last point. The slope at a knot is
/// the one to its right (the direction kappa grows in).
template <class T, int Capacity = 16> class TabulatedHardening {
public:
  using scalar_type = T;
  TabulatedHardening(std::initializer_list<std::pair<T, T>> points)
      : TabulatedHardening(std::span<const std::pair<T, T>>(points.begin(), points.size())) {}
  /// The points from run-time data (a file, a deck).
  explicit TabulatedHardening(std::span<const std::pair<T, T>> points) {
    check::require(points.size() >= 1 && points.size() <= std::size_t(Capacity), "points", T(points.size()),
                   "[1, Capacity] points");
    int i = 0;
    for (const auto& [k, c] : points) {
      check::finite("kappa", k);
      if (i == 0) check::require(k == T(0), "kappa", k, "0 for the first point");
      else check::require(k > kappa_[i - 1], "kappa", k, "strictly increasing");
      range::strength_or_zero("c", c);
      kappa_[i] = k;
      c_[i] = c;
      ++i;
    }
    n_ = i;
  }
  T value(T kappa) const noexcept {
    const int i = segment(kappa);
    if (i + 1 >= n_) return c_[n_ - 1];
    return c_[i] + (c_[i + 1] - c_[i]) * (kappa - kappa_[i]) / (kappa_[i + 1] - kappa_[i]);
  }
  T derivative(T kappa) const noexcept {
    const int i = segment(kappa);
    if (i + 1 >= n_) return T(0);
    return (c_[i + 1] - c_[i]) / (kappa_[i + 1] - kappa_[i]);
  }
  int size() const noexcept { return n_; }

private:
  /// The last point at or below kappa (0 below the table).
  int segment(T kappa) const noexcept {
    int i = 0;
    while (i + 1 < n_ && !(kappa < kappa_[i + 1])) ++i;
    return i;
  }
  std::array<T, Capacity> kappa_{}, c_{};
  int n_ = 0;
};

/// The equivalent plastic strain's backward-Euler increment sqrt(2/3 d : d) for a plastic strain
/// increment d (Mandel), as InternalEvolution<T, 1> (its derivative 2/3 d / increment; 0 at d = 0,
/// the element of the subdifferential a Newton step can use).
template <class T> InternalEvolution<T, 1> equivalent_plastic_strain_increment(const Sym6<T>& d) noexcept {
  InternalEvolution<T, 1> e;
  const T inc = std::sqrt(T(2) / T(3) * d.squaredNorm());
  e.increment[0] = inc;
  e.by_strain = inc > T(0) ? (T(2) / T(3) / inc * d).transpose().eval() : Eigen::Matrix<T, 1, 6>::Zero().eval();
  e.by_internal.setZero();
  return e;
}

} // namespace icefrac
