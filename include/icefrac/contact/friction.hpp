#pragma once
// Friction coefficient laws for the Coulomb slot (contact/coulomb.hpp): the velocity-dependent
// decay of seed 001 eq 21 (LS-DYNA's static/dynamic/decay form) with the paper's coefficient
// sets as named constants, and a constant coefficient.
#include "icefrac/core/range.hpp"

#include <cmath>
#include <concepts>
#include <optional>

namespace icefrac {

/// A friction law: `mu(v)` [-] for a slip speed v [m/s] (the magnitude of the relative
/// tangential velocity; the sign is ignored), finite and >= 0 for every finite or infinite v.
template <class L>
concept FrictionLaw = requires(const L& law, typename L::scalar_type v) {
  typename L::scalar_type;
  { law.mu(v) } noexcept -> std::same_as<typename L::scalar_type>;
};

/// The three coefficients of seed 001 eq 21.
template <class T> struct FrictionCoefficients {
  T mu_static;  ///< mu_S [-]
  T mu_dynamic; ///< mu_D [-]
  T decay;      ///< D_c [s/m] (printed "[-]" in seed 001 Tables 7-8; it multiplies a speed in eq 21)
};

/// Seed 001 Table 6 (ice to ice) and section 4.2 (ice to lighthouse).
namespace friction_sets {
template <class T> inline constexpr FrictionCoefficients<T> ice_ice_set1{T(0.56), T(0.06), T(10.4)};
template <class T> inline constexpr FrictionCoefficients<T> ice_ice_set2{T(0.56), T(0.06), T(6.61)};
template <class T> inline constexpr FrictionCoefficients<T> ice_ice_set3{T(0.56), T(0.06), T(2)};
template <class T> inline constexpr FrictionCoefficients<T> ice_structure{T(0.1), T(0.05), T(0.02)};
} // namespace friction_sets

/// mu = mu_D + (mu_S - mu_D) exp(-D_c |v|): seed 001 eq 21. mu(0) = mu_S, mu(inf) = mu_D,
/// monotone in |v|, always between mu_D and mu_S (mu_S < mu_D, velocity strengthening, is
/// allowed and keeps the same bounds).
template <class T> class FrictionDecay {
public:
  using scalar_type = T;

  /// mu_S [-], mu_D [-] in [0, 100] (core/range.hpp); D_c [s/m] in [0, 1e9] (0: constant mu_S;
  /// 1e9 s/m decays over 1 nm/s, below any slip speed a DEM step resolves).
  static FrictionDecay make(T mu_S, T mu_D, T D_c) {
    range::friction("mu_S", mu_S);
    range::friction("mu_D", mu_D);
    check::closed("D_c", D_c, T(0), T(1e9), "[0, 1e9] s/m");
    return FrictionDecay(mu_S, mu_D, D_c);
  }
  static FrictionDecay make(const FrictionCoefficients<T>& c) { return make(c.mu_static, c.mu_dynamic, c.decay); }

  T mu(T v) const noexcept { // seed 001 eq 21
    const T speed = std::abs(v);
    if (!(speed == speed)) return mu_D_ > mu_S_ ? mu_D_ : mu_S_; // NaN speed: the upper bound, finite
    return mu_D_ + (mu_S_ - mu_D_) * std::exp(-D_c_ * speed);
  }

  /// The slip speed [m/s] at which the law gives mu: the inverse of eq 21, |v| =
  /// -ln((mu - mu_D)/(mu_S - mu_D)) / D_c; +inf at mu_D; none outside [mu_D, mu_S] or when the
  /// law is constant (mu_S = mu_D or D_c = 0).
  std::optional<T> slip_speed(T mu) const noexcept {
    const T span = mu_S_ - mu_D_;
    if (span == T(0) || D_c_ == T(0)) return std::nullopt;
    const T x = (mu - mu_D_) / span;
    if (!(x >= T(0) && x <= T(1))) return std::nullopt;
    return -std::log(x) / D_c_;
  }

  T mu_static() const noexcept { return mu_S_; }  ///< [-]
  T mu_dynamic() const noexcept { return mu_D_; } ///< [-]
  T decay() const noexcept { return D_c_; }       ///< [s/m]

private:
  FrictionDecay(T s, T d, T c) : mu_S_(s), mu_D_(d), D_c_(c) {}
  T mu_S_; ///< [-]
  T mu_D_; ///< [-]
  T D_c_;  ///< [s/m]
};

/// A constant friction coefficient.
template <class T> class ConstantFriction {
public:
  using scalar_type = T;
  /// mu [-] in [0, 100] (core/range.hpp).
  static ConstantFriction make(T mu) {
    range::friction("mu", mu);
    return ConstantFriction(mu);
  }
  T mu(T) const noexcept { return mu_; }

private:
  explicit ConstantFriction(T mu) : mu_(mu) {}
  T mu_; ///< [-]
};

} // namespace icefrac
