#pragma once
// Uniaxial strengths of a Mohr-Coulomb material from its cohesion c and friction angle phi,
// and the inverse (c, phi from the compressive and tensile strengths), for calibration.
// Strengths are positive magnitudes [Pa] whatever the sign convention of the stresses.
#include "icefrac/core/angle.hpp"
#include "icefrac/core/range.hpp"

#include <cmath>

namespace icefrac {

/// Unconfined compressive strength sigma_c = 2c (sqrt(tan^2 phi + 1) + tan phi) [Pa], in the
/// form printed by seed 000 eq 7; equal to 2c cos phi / (1 - sin phi) = 2c tan(pi/4 + phi/2).
/// c [Pa] cohesion, phi [rad] friction angle. No validation (see MohrCoulombStrength).
template <class T> T compressive_strength_tan_form(T c, T phi) noexcept { // seed 000 eq 7
  const T t = std::tan(phi);
  return T(2) * c * (std::sqrt(t * t + T(1)) + t);
}

/// C_x = 2c cos phi / (1 - sin phi) [Pa]: seed 001 eq 7.
template <class T> T compressive_strength(T c, T phi) noexcept { // seed 001 eq 7
  return T(2) * c * std::cos(phi) / (T(1) - std::sin(phi));
}

/// T_x = 2c cos phi / (1 + sin phi) [Pa]: seed 001 eq 7 (the Mohr-Coulomb tensile apex of the
/// uniaxial tension path, not a Rankine cut-off).
template <class T> T uniaxial_tensile_strength(T c, T phi) noexcept { // seed 001 eq 7
  return T(2) * c * std::cos(phi) / (T(1) + std::sin(phi));
}

/// tau = c [Pa]: seed 001 eq 7 (shear strength at zero normal stress).
template <class T> T shear_strength(T c) noexcept { return c; } // seed 001 eq 7

/// N_phi = tan^2(pi/4 + phi/2) = (1 + sin phi)/(1 - sin phi) [-]: the confinement slope of
/// seed 000 eq 6 (sigma_1 >= sigma_c + N_phi sigma_3, compression positive).
template <class T> T passive_coefficient(T phi) noexcept {
  const T s = std::sin(phi);
  return (T(1) + s) / (T(1) - s);
}

/// The three strengths of one Mohr-Coulomb material, validated and cached.
template <class T> class MohrCoulombStrength {
public:
  using scalar_type = T;

  /// c [Pa] cohesion in [1e-3, 1e11] Pa, phi [rad] friction angle in [0, pi/2) (core/range.hpp).
  static MohrCoulombStrength from_cohesion_friction(T c, T phi) {
    range::strength("c", c);
    range::friction_angle("phi", phi);
    return MohrCoulombStrength(c, phi);
  }

  /// The inverse of seed 001 eq 7: C_x T_x = 4c^2 and (C_x - T_x)/(C_x + T_x) = sin phi.
  /// compressive [Pa] in [1e-3, 1e11] Pa, tensile [Pa] in [1e-3, compressive].
  static MohrCoulombStrength from_compressive_tensile(T compressive, T tensile) {
    range::strength("compressive", compressive);
    range::strength("tensile", tensile);
    check::require(tensile <= compressive, "tensile", tensile, "[1e-3, compressive] Pa");
    const T c = std::sqrt(compressive * tensile) / T(2);
    const T phi = std::asin((compressive - tensile) / (compressive + tensile));
    return MohrCoulombStrength(c, phi);
  }

  T cohesion() const noexcept { return c_; }       ///< c [Pa]
  T friction_angle() const noexcept { return phi_; } ///< phi [rad]
  T compressive() const noexcept { return compressive_; } ///< C_x = sigma_c [Pa]
  T tensile() const noexcept { return tensile_; }         ///< T_x [Pa]
  T shear() const noexcept { return c_; }                 ///< tau [Pa]
  T passive() const noexcept { return compressive_ / tensile_; } ///< N_phi [-] = C_x / T_x

private:
  MohrCoulombStrength(T c, T phi)
      : c_(c), phi_(phi), compressive_(compressive_strength(c, phi)), tensile_(uniaxial_tensile_strength(c, phi)) {}
  T c_;           ///< [Pa]
  T phi_;         ///< [rad]
  T compressive_; ///< [Pa]
  T tensile_;     ///< [Pa]
};

} // namespace icefrac
