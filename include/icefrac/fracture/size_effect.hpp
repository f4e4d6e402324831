#pragma once
// Size-dependent tensile strength, the limit to fragmentation of seed 000 ("the tensile
// strength of most geomaterials will increase as the size decreases"): a policy slot
// (TensileSizeLaw) with three laws, and SizeDependentStrength, which adds the minimum fragment
// size below which an element never splits.
//
// Every law is non-increasing in the size d and finite for every d >= 0: a law that diverges
// at d -> 0 (the power law) is held at its value at a cap size. NaN or negative sizes are not
// sizes: the laws map them to their d -> 0 value (finite), and SizeDependentStrength reports
// Status::non_finite_input for NaN/Inf and never lets such an element split.
#include "icefrac/core/range.hpp"
#include "icefrac/core/status.hpp"

#include <cmath>
#include <concepts>

namespace icefrac {

/// A tensile size law: `strength(d)` [Pa] for a size d [m], non-increasing in d, finite for d >= 0.
template <class L>
concept TensileSizeLaw = requires(const L& law, typename L::scalar_type d) {
  typename L::scalar_type;
  { law.strength(d) } noexcept -> std::same_as<typename L::scalar_type>;
};

/// No size effect: sigma_T(d) = sigma_T.
template <class T> class ConstantStrength {
public:
  using scalar_type = T;
  /// sigma_T [Pa] in [1e-3, 1e11] Pa (core/range.hpp).
  static ConstantStrength make(T sigma_T) {
    range::strength("sigma_T", sigma_T);
    return ConstantStrength(sigma_T);
  }
  T strength(T) const noexcept { return sigma_T_; }

private:
  explicit ConstantStrength(T s) : sigma_T_(s) {}
  T sigma_T_; ///< [Pa]
};

/// Power law sigma_T(d) = sigma_ref (d / d_ref)^(-m), held at its value at d_cap for d < d_cap
/// (it diverges at d -> 0 for m > 0).
template <class T> class PowerLawStrength {
public:
  using scalar_type = T;
  /// sigma_ref [Pa] strength in [1e-3, 1e11] Pa at d_ref [m] in [1e-9, 1e7] m; m [-] exponent in
  /// [0, 10] (0: no size effect; ice's measured ones are below 1); d_cap [m] in [1e-9, 1e7] m size
  /// below which the strength stops growing.
  static PowerLawStrength make(T sigma_ref, T d_ref, T m, T d_cap) {
    range::strength("sigma_ref", sigma_ref);
    range::length("d_ref", d_ref);
    check::closed("m", m, T(0), T(10), "[0, 10]");
    range::length("d_cap", d_cap);
    const PowerLawStrength law(sigma_ref, d_ref, m, d_cap);
    // the largest strength the law gives is a strength too (core/range.hpp)
    const T top = law.strength(d_cap);
    check::require(top >= T(1e-3) && top <= T(1e11), "d_cap", d_cap,
                   "sizes where sigma_ref (d_cap/d_ref)^-m is in [1e-3, 1e11] Pa");
    return law;
  }
  T strength(T d) const noexcept {
    const T size = d > d_cap_ ? d : d_cap_; // NaN and d <= d_cap: the cap
    return sigma_ref_ * std::pow(size / d_ref_, -m_);
  }
  T cap_strength() const noexcept { return strength(d_cap_); } ///< the largest value [Pa]

private:
  PowerLawStrength(T s, T dr, T m, T dc) : sigma_ref_(s), d_ref_(dr), m_(m), d_cap_(dc) {}
  T sigma_ref_; ///< [Pa]
  T d_ref_;     ///< [m]
  T m_;         ///< [-]
  T d_cap_;     ///< [m]
};

/// Bazant's size effect law sigma_T(d) = sigma_ref (1 + d / d_0)^(-1/2): finite at d = 0
/// (sigma_ref, the small-size limit), so no cap is needed.
template <class T> class BazantStrength {
public:
  using scalar_type = T;
  /// sigma_ref [Pa] strength at d -> 0 in [1e-3, 1e11] Pa; d_0 [m] transitional size in
  /// [1e-9, 1e7] m (core/range.hpp).
  static BazantStrength make(T sigma_ref, T d_0) {
    range::strength("sigma_ref", sigma_ref);
    range::length("d_0", d_0);
    return BazantStrength(sigma_ref, d_0);
  }
  T strength(T d) const noexcept {
    const T size = d > T(0) ? d : T(0); // NaN and d <= 0: the d -> 0 limit
    return sigma_ref_ / std::sqrt(T(1) + size / d_0_);
  }

private:
  BazantStrength(T s, T d0) : sigma_ref_(s), d_0_(d0) {}
  T sigma_ref_; ///< [Pa]
  T d_0_;       ///< [m]
};

template <class T> struct SizeStrength {
  T tensile_strength; ///< sigma_T(d) [Pa], finite
  bool may_split;     ///< false below the minimum fragment size (and for a NaN size)
  Status status;
};

/// A size law plus the minimum fragment size d_min: an element smaller than d_min never splits
/// (seed 000's limit to fragmentation, for computational and physical reasons).
template <TensileSizeLaw Law> class SizeDependentStrength {
public:
  using scalar_type = typename Law::scalar_type;
  using T = scalar_type;

  /// d_min [m] minimum fragment size in [0, 1e7] m.
  static SizeDependentStrength make(Law law, T d_min) {
    check::closed("d_min", d_min, T(0), T(1e7), "[0, 1e7] m");
    return SizeDependentStrength(law, d_min);
  }

  /// For an element of size d [m] (a diameter, or the caller's measure of it).
  SizeStrength<T> evaluate(T d) const noexcept {
    if (!std::isfinite(d)) return {law_.strength(d_min_), false, Status::non_finite_input};
    const bool may_split = d >= d_min_;
    return {law_.strength(may_split ? d : d_min_), may_split, Status::ok};
  }
  T strength(T d) const noexcept { return evaluate(d).tensile_strength; }
  T min_fragment_size() const noexcept { return d_min_; }
  const Law& law() const noexcept { return law_; }

private:
  SizeDependentStrength(Law law, T d_min) : law_(law), d_min_(d_min) {}
  Law law_;
  T d_min_; ///< [m]
};

} // namespace icefrac
