#pragma once
// Hertzian normal contact: spheres (sphere-sphere, sphere-wall with R2 = inf) and the 2D line
// contact of discs or cylinders of length L. Seed 000 derives its fragment contact stiffness
// from Hertzian models.
#include "icefrac/contact/normal.hpp"

#include <numbers>

namespace icefrac {

/// Sphere contact: F = 4/3 E* sqrt(R*) delta^(3/2), k = dF/d(delta) = 2 E* sqrt(R* delta),
/// energy = 8/15 E* sqrt(R*) delta^(5/2) (Hertz; Johnson, Contact Mechanics, 1985, ch. 4).
template <class T> class HertzNormal {
public:
  using scalar_type = T;

  /// E_star [Pa] effective modulus (see effective_modulus) in [1e2, 1e15] Pa, the range of a
  /// derived modulus (core/range.hpp): two bodies of E = 1e3 Pa give E* near 5e2 Pa.
  static HertzNormal make(T E_star) {
    range::derived_modulus("E_star", E_star);
    return HertzNormal(E_star);
  }
  /// E [Pa] in [1e3, 1e12] Pa and nu [-] in (-1, 0.5] of each body; E2 = +inf for a rigid wall.
  /// The E* they give must lie in [1e2, 1e15] Pa (make).
  static HertzNormal from_materials(T E1, T nu1, T E2, T nu2) {
    range::modulus("E1", E1);
    check::require(std::isinf(E2) ? E2 > T(0) : E2 >= T(1e3) && E2 <= T(1e12), "E2", E2,
                   "[1e3, 1e12] Pa or +inf (a rigid wall)");
    check::require(nu1 > T(-1) && nu1 <= T(0.5), "nu1", nu1, "(-1, 0.5]");
    check::require(nu2 > T(-1) && nu2 <= T(0.5), "nu2", nu2, "(-1, 0.5]");
    return make(icefrac::effective_modulus(E1, nu1, E2, nu2));
  }

  /// delta [m] overlap, R* [m] effective radius. delta <= 0: no contact (zero, ok).
  /// R* <= 0 or NaN with delta > 0: zero response, Status::degenerate. A force or energy the
  /// scalar cannot hold (an overlap and radius far beyond any contact's): zero response,
  /// Status::out_of_range.
  NormalResponse<T> response(T delta, T R) const noexcept {
    if (!(delta > T(0))) return {};
    if (!(R > T(0))) return {T(0), T(0), T(0), Status::degenerate};
    const T a = std::sqrt(R * delta); // contact radius [m]; an overflow here ends as an infinite energy
    const T F = T(4) / T(3) * E_ * a * delta;
    const T energy = T(2) / T(5) * F * delta;
    if (!std::isfinite(energy)) return {T(0), T(0), T(0), Status::out_of_range}; // energy >= F delta / 3
    return {F, T(2) * E_ * a, energy, Status::ok};
  }
  T effective_modulus() const noexcept { return E_; }

private:
  explicit HertzNormal(T E) : E_(E) {}
  T E_; ///< E* [Pa]
};

/// Line contact of two parallel cylinders (2D discs of thickness L): the Hertz half-width
/// b^2 = 4 F R* / (pi L E*) (Johnson 1985, ch. 4) with the geometric approach delta = b^2 / R*
/// gives F = pi/4 E* L delta, linear and independent of R*. The exact 2D approach also has a
/// logarithmic term (it depends on the bodies' size), neglected here as in 2D DEM practice.
template <class T> class HertzLineNormal {
public:
  using scalar_type = T;
  /// E_star [Pa] effective modulus in [1e2, 1e15] Pa; length [m] of the line (the floe thickness
  /// in 2D) in [1e-9, 1e7] m (core/range.hpp).
  static HertzLineNormal make(T E_star, T length) {
    range::derived_modulus("E_star", E_star);
    range::length("length", length);
    return HertzLineNormal(E_star, length);
  }
  /// delta <= 0: no contact. An energy the scalar cannot hold: zero response, Status::out_of_range.
  NormalResponse<T> response(T delta, T /*R*/) const noexcept {
    if (!(delta > T(0))) return {};
    const T energy = k_ * delta * delta / T(2);
    if (!std::isfinite(energy)) return {T(0), T(0), T(0), Status::out_of_range};
    return {k_ * delta, k_, energy, Status::ok};
  }
  T stiffness() const noexcept { return k_; } ///< pi/4 E* L [N/m]

private:
  HertzLineNormal(T E, T L) : k_(std::numbers::pi_v<T> / T(4) * E * L) {}
  T k_; ///< [N/m]
};

/// Mindlin's k_t / k_n = 2 (1 - nu) / (2 - nu) for two bodies of the same material [-], the
/// stiffness_ratio of CoulombFriction for a Hertz-Mindlin contact.
template <class T> T mindlin_stiffness_ratio(T nu) noexcept { return T(2) * (T(1) - nu) / (T(2) - nu); }

} // namespace icefrac
