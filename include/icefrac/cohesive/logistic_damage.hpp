#pragma once
// Logistic damage of the cohesive elements, seed 001 eq 12-13, and its element-length
// regularization as a separate policy.
//
//   t^d = (1 - d) t                                                      seed 001 eq 12
//   d   = (d_max/D) [ (1 + D) / (1 + D exp(-C (t - T))) - 1 ]            seed 001 eq 13
// The print omits the "- 1": without it d(T) = d_max/D instead of 0 and d -> d_max (1 + D)/D,
// neither of which is what the text describes (d grows from zero to d_max = 0.99). With it,
// d = 0 at the threshold T and d -> d_max as t -> inf; for D = 1 it is d_max tanh(C (t - T)/2).
// Below the threshold there is no damage, and damage never heals (d = max over the history).
//
// Regularization (seed 001 section 3.1: "maintaining constant fracture energy regardless of the
// element size ... by including the equivalent element length L_eqv, the cube root of the
// element volume"). If the nominal traction is t = E delta / L_eqv (the element's strain), the
// exponent C (t - T) = C E (delta - delta_T) / L_eqv: scaling C with L_eqv/L_ref makes damage a
// function of the opening beyond onset alone, the same for every element size, and with it the
// softening energy per unit crack area (crack-band argument).
#include "icefrac/core/range.hpp"
#include "icefrac/core/status.hpp"

#include <cmath>
#include <concepts>
#include <limits>

namespace icefrac {

template <class T> struct LogisticDamageState {
  T damage = T(0); ///< d [-] in [0, d_max], the largest damage reached
};

template <class T> struct LogisticDamageResult {
  LogisticDamageState<T> state;
  T traction = T(0); ///< damaged traction t^d = (1 - d) t [Pa]
  Status status = Status::ok;
};

template <class T> class LogisticDamage {
public:
  using scalar_type = T;

  /// threshold T [Pa] >= 0 (damage onset, e.g. T_x of seed 001 eq 7), rate C [1/Pa] > 0,
  /// softening D [-] > 0 (seed 001: 1), d_max [-] in (0, 1] (seed 001: 0.99).
  LogisticDamage(T threshold, T rate, T softening = T(1), T d_max = T(0.99))
      : T_(threshold), C_(rate), D_(softening), dmax_(d_max) {
    range::strength_or_zero("T", threshold);
    check::positive("C", rate, "(0, inf) 1/Pa");
    check::positive("D", softening, "(0, inf)");
    check::require(std::isfinite(d_max) && d_max > T(0) && d_max <= T(1), "d_max", d_max, "(0, 1]");
  }

  T threshold() const noexcept { return T_; } ///< [Pa]
  T rate() const noexcept { return C_; }      ///< [1/Pa]
  T softening() const noexcept { return D_; } ///< [-]
  T d_max() const noexcept { return dmax_; }  ///< [-]

  /// d(t) [-] for a nominal traction t [Pa]: seed 001 eq 13 with the "- 1" restored; 0 for t <= T.
  T damage(T t) const noexcept { // seed 001 eq 13 (corrected)
    if (!(t > T_)) return T(0);
    const T e = std::exp(-C_ * (t - T_));
    // (1 + D)/(1 + D e) - 1 = D (1 - e)/(1 + D e): no cancellation near the threshold
    return dmax_ * (-std::expm1(-C_ * (t - T_))) / (T(1) + D_ * e);
  }

  /// The inverse: the nominal traction [Pa] at which damage d [-] in [0, d_max) is reached
  /// (T for d <= 0, +inf for d >= d_max).
  T traction_at(T d) const noexcept {
    if (!(d > T(0))) return T_;
    if (d >= dmax_) return std::numeric_limits<T>::infinity();
    // d/d_max = (1 - e)/(1 + D e)  =>  e = (1 - r)/(1 + D r)
    const T r = d / dmax_;
    return T_ - std::log((T(1) - r) / (T(1) + D_ * r)) / C_;
  }

  /// dd/dt [1/Pa] = d_max (1 + D) C e / (1 + D e)^2, e = exp(-C (t - T)); 0 below the threshold.
  T derivative(T t) const noexcept {
    if (!(t > T_)) return T(0);
    const T e = std::exp(-C_ * (t - T_));
    const T q = T(1) + D_ * e;
    return dmax_ * (T(1) + D_) * C_ * e / (q * q);
  }

  /// One step with the nominal traction t [Pa] (>= 0 in tension): damage grows to d(t) if that
  /// is more than before, and the damaged traction is (1 - d) t, seed 001 eq 12.
  LogisticDamageResult<T> update(const LogisticDamageState<T>& s, T t) const noexcept { // seed 001 eq 12
    if (!std::isfinite(t) || !std::isfinite(s.damage)) return {s, T(0), Status::non_finite_input};
    if (!(s.damage >= T(0) && s.damage <= T(1))) return {s, T(0), Status::out_of_range}; // not a damage
    const T d_new = damage(t);
    const T d = d_new > s.damage ? d_new : s.damage;
    return {{d}, (T(1) - d) * t, Status::ok};
  }

private:
  T T_, C_, D_, dmax_;
};

/// A length-regularization policy turns the reference rate C [1/Pa] into the rate for an element
/// of equivalent length L_eqv [m].
template <class R, class T>
concept LengthRegularization = requires(const R r, T rate, T length) {
  { r.rate(rate, length) } noexcept -> std::convertible_to<T>;
};

/// No regularization: the same C for every element (the softening then scales with the mesh).
struct NoRegularization {
  template <class T> T rate(T C, T) const noexcept { return C; }
};

/// Crack-band scaling C(L_eqv) = C L_eqv / L_ref: the damage as a function of the opening beyond
/// onset, and so the softening energy per unit crack area, is the same for every element size
/// when the nominal traction is E delta / L_eqv.
template <class T> class CrackBandRegularization {
public:
  /// reference_length L_ref [m] > 0: the element length the rate C was calibrated on.
  explicit CrackBandRegularization(T reference_length) : L_ref_(reference_length) {
    range::length("L_ref", reference_length);
  }
  T reference_length() const noexcept { return L_ref_; }
  T rate(T C, T L_eqv) const noexcept { return C * L_eqv / L_ref_; }

private:
  T L_ref_;
};

/// L_eqv = V^(1/3) [m]: the equivalent length of an element of volume V [m^3] > 0 (seed 001 section 3.1).
template <class T> T equivalent_length(T volume) {
  check::closed("volume", volume, T(1e-27), T(1e21), "[1e-27, 1e21] m^3 (a cube of [1e-9, 1e7] m)");
  return std::cbrt(volume);
}

/// The law of one element of equivalent length L_eqv [m] > 0 under a regularization policy
/// (computed once per element, not per step).
template <class T, LengthRegularization<T> R>
LogisticDamage<T> regularized(const LogisticDamage<T>& law, const R& policy, T L_eqv) {
  range::length("L_eqv", L_eqv);
  return LogisticDamage<T>(law.threshold(), policy.rate(law.rate(), L_eqv), law.softening(), law.d_max());
}

} // namespace icefrac
