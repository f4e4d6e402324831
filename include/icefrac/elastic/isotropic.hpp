#pragma once
// Isotropic linear elasticity in rate form, seed 000 eq 1:
//   d(eps)/dt = d(sigma')/dt / (2G) + d(sigma_kk)/dt / (9K) delta.
#include "icefrac/core/range.hpp"
#include "icefrac/core/tensor.hpp"

namespace icefrac {

template <class T> class IsotropicElastic {
public:
  using scalar_type = T;

  /// K [Pa] bulk modulus, G [Pa] shear modulus, both in [1e2, 1e15] Pa, and the E they give in
  /// [1e3, 1e12] Pa (core/range.hpp).
  static IsotropicElastic from_bulk_shear(T K, T G) {
    range::derived_modulus("K", K);
    range::derived_modulus("G", G);
    range::modulus("E (from K and G)", T(9) * K * G / (T(3) * K + G));
    return IsotropicElastic(K, G);
  }

  /// E [Pa] Young's modulus in [1e3, 1e12] Pa, nu [-] Poisson's ratio in (-1, 0.5); the derived
  /// K and G must lie in [1e2, 1e15] Pa (nu near -1 or 0.5 sends one of them to 0 or inf).
  static IsotropicElastic from_young_poisson(T E, T nu) {
    range::modulus("E", E);
    range::poisson("nu", nu);
    const T K = E / (T(3) * (T(1) - T(2) * nu)), G = E / (T(2) * (T(1) + nu));
    range::derived_modulus("K (from E and nu)", K);
    range::derived_modulus("G (from E and nu)", G);
    return IsotropicElastic(K, G);
  }

  T bulk() const noexcept { return K_; }  ///< K [Pa]
  T shear() const noexcept { return G_; } ///< G [Pa]
  T young() const noexcept { return T(9) * K_ * G_ / (T(3) * K_ + G_); }
  T poisson() const noexcept { return (T(3) * K_ - T(2) * G_) / (T(2) * (T(3) * K_ + G_)); }
  T lame_lambda() const noexcept { return K_ - T(2) * G_ / T(3); }
  /// P-wave modulus K + 4G/3 [Pa]: sets the critical time step of an explicit scheme.
  T p_wave() const noexcept { return K_ + T(4) * G_ / T(3); }

  /// sigma_dot = K tr(eps_dot) 1 + 2G dev(eps_dot): seed 000 eq 1 solved for the stress rate.
  Sym6<T> stress_rate(const Sym6<T>& strain_rate) const noexcept {
    const T tr = trace(strain_rate);
    Sym6<T> r = (T(2) * G_) * strain_rate;
    r.template head<3>().array() += (K_ - T(2) * G_ / T(3)) * tr;
    return r;
  }

  /// eps_dot = dev(sigma_dot)/(2G) + tr(sigma_dot)/(9K) 1: seed 000 eq 1 as printed.
  Sym6<T> strain_rate(const Sym6<T>& stress_rate) const noexcept {
    const T tr = trace(stress_rate);
    Sym6<T> r = stress_rate / (T(2) * G_);
    r.template head<3>().array() += tr * (T(1) / (T(9) * K_) - T(1) / (T(6) * G_));
    return r;
  }

  /// The same law over a step: the rate law is linear, so increments map like rates.
  Sym6<T> stress_increment(const Sym6<T>& strain_increment) const noexcept { return stress_rate(strain_increment); }

  /// D = 3K P_vol + 2G P_dev in Mandel form. Its three distinct entries are formed as that sum
  /// forms them, 3K v + 2G (1 - v) and 3K v + 2G (-v) with v = 1/3 rounded, 2G on the shear
  /// diagonal (3K 0 + 2G 1), so the bits are the projectors' without building them.
  Mat6<T> stiffness() const noexcept {
    const T v = T(1) / T(3), k3 = T(3) * K_, g2 = T(2) * G_;
    const T on = k3 * v + g2 * (T(1) - v), off = k3 * v + g2 * (-v);
    // every entry in one initializer: zeroing first and then copying the 288 bytes to the
    // caller's matrix became two microcoded string operations (rep stos, rep movs) per elastic
    // step with tangent
    const T z(0);
    Mat6<T> D;
    D << on, off, off, z, z, z, //
        off, on, off, z, z, z,  //
        off, off, on, z, z, z,  //
        z, z, z, g2, z, z,      //
        z, z, z, z, g2, z,      //
        z, z, z, z, z, g2;
    return D;
  }

  /// D^-1 = P_vol/(3K) + P_dev/(2G).
  Mat6<T> compliance() const noexcept {
    return volumetric_projector<T>() / (T(3) * K_) + deviatoric_projector<T>() / (T(2) * G_);
  }

  /// Elastic energy density sigma : D^-1 : sigma / 2 [J/m^3].
  T energy_density(const Sym6<T>& stress) const noexcept { return stress.dot(strain_rate(stress)) / T(2); }

private:
  IsotropicElastic(T K, T G) : K_(K), G_(G) {}
  T K_; ///< [Pa]
  T G_; ///< [Pa]
};

} // namespace icefrac
