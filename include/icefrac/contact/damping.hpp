#pragma once
// Damping: viscous contact damping as a fraction of critical (seed 001 section 4.3: LS-DYNA's
// VDC, 20 percent in every simulation) and mass-weighted damping D = zeta 4 pi f_low
// (seed 001 eq 22) for the motion of free fragments.
#include "icefrac/core/range.hpp"

#include <cmath>
#include <concepts>
#include <numbers>

namespace icefrac {

/// A contact damping model: `force(v_n, k_n, m*)` [N] for the overlap rate v_n [m/s]
/// (> 0 approaching), the normal stiffness k_n [N/m] and the effective mass m* [kg].
template <class M>
concept ContactDamping = requires(const M& model, typename M::scalar_type x) {
  typename M::scalar_type;
  { model.force(x, x, x) } noexcept -> std::same_as<typename M::scalar_type>;
};

/// Seed 001 section 4.3: 20 % of critical.
template <class T> inline constexpr T seed001_contact_damping_ratio = T(0.2);

/// F_d = zeta c_crit v_n with c_crit = 2 sqrt(m* k_n), the critical damping of the contact's
/// mass-spring pair at its current stiffness.
template <class T> class ViscousDamping {
public:
  using scalar_type = T;
  /// zeta [-] fraction of critical damping in [0, 100] (core/range.hpp).
  static ViscousDamping make(T zeta = seed001_contact_damping_ratio<T>) {
    range::damping_ratio("zeta", zeta);
    return ViscousDamping(zeta);
  }
  T coefficient(T k_n, T m) const noexcept { return T(2) * zeta_ * std::sqrt(k_n * m); } ///< [N s/m]
  T force(T v_n, T k_n, T m) const noexcept {
    if (!(k_n > T(0) && m > T(0))) return T(0);
    return coefficient(k_n, m) * v_n;
  }
  T ratio() const noexcept { return zeta_; }

private:
  explicit ViscousDamping(T z) : zeta_(z) {}
  T zeta_; ///< [-]
};

/// No contact damping.
template <class T> class NoDamping {
public:
  using scalar_type = T;
  T force(T, T, T) const noexcept { return T(0); }
};

/// D = zeta 4 pi f_low [1/s]: seed 001 eq 22 (the mass-proportional Rayleigh coefficient
/// 2 zeta omega that gives the damping ratio zeta at omega = 2 pi f_low).
template <class T> T mass_damping_coefficient(T zeta, T f_low) noexcept { // seed 001 eq 22
  return zeta * T(4) * std::numbers::pi_v<T> * f_low;
}

/// Seed 001 section 4.3: zeta = 0.75 % (sub-load event 1, 0603_0600), 0.5 % (event 2,
/// 2103_0900), f_low = 2.5 Hz (the lighthouse's lowest eigenfrequency).
template <class T> inline constexpr T seed001_mass_damping_ratio_event1 = T(0.0075);
template <class T> inline constexpr T seed001_mass_damping_ratio_event2 = T(0.005);
template <class T> inline constexpr T seed001_f_low = T(2.5); ///< [Hz]

/// Mass-weighted damping of a body's motion: F = -D m v.
template <class T> class MassDamping {
public:
  using scalar_type = T;
  /// zeta [-] damping ratio in [0, 100]; f_low [Hz] lowest frequency in [1e-9, 1e12] Hz.
  static MassDamping make(T zeta, T f_low) {
    range::damping_ratio("zeta", zeta);
    range::frequency("f_low", f_low);
    return MassDamping(mass_damping_coefficient(zeta, f_low));
  }
  T coefficient() const noexcept { return D_; } ///< D [1/s]
  /// -D m v [N] for a mass m [kg] and velocity v [m/s] (any Eigen vector or scalar).
  template <class V> V force(T m, const V& v) const noexcept { return V(-D_ * m * v); }
  /// Dissipated power D m |v|^2 [W].
  template <class V> T power(T m, const V& v) const noexcept {
    if constexpr (std::floating_point<V>) return D_ * m * v * v;
    else return D_ * m * v.squaredNorm();
  }
  /// Exact free decay of a velocity over dt [s]: v(t + dt) = v(t) exp(-D dt), unconditionally stable.
  T velocity_factor(T dt) const noexcept { return std::exp(-D_ * dt); }

private:
  explicit MassDamping(T D) : D_(D) {}
  T D_; ///< [1/s]
};

} // namespace icefrac
