#pragma once
// The normal slot of a contact: the NormalModel concept, the pair-geometry helpers (effective
// radius, modulus and mass) and the linear spring, the simple alternative to Hertz.
#include "icefrac/core/range.hpp"
#include "icefrac/core/status.hpp"

#include <cmath>
#include <concepts>

namespace icefrac {

/// What a normal model returns for an overlap.
template <class T> struct NormalResponse {
  T force = T(0);     ///< elastic repulsion F_n [N] >= 0
  T stiffness = T(0); ///< dF_n/d(delta) [N/m] >= 0, sets the damping and the tangential spring
  T energy = T(0);    ///< stored elastic energy, the integral of F_n over the overlap [J]
  Status status = Status::ok;
};

/// A normal model: `response(delta, R*)` for an overlap delta [m] and effective radius R* [m],
/// with zero force for delta <= 0.
template <class N>
concept NormalModel = requires(const N& model, typename N::scalar_type x) {
  typename N::scalar_type;
  { model.response(x, x) } noexcept -> std::same_as<NormalResponse<typename N::scalar_type>>;
};

/// R* = 1 / (1/R1 + 1/R2) [m]. A wall is R2 = +inf (R* = R1); a zero radius gives R* = 0.
template <class T> T effective_radius(T R1, T R2) noexcept { return T(1) / (T(1) / R1 + T(1) / R2); }

/// E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2) [Pa]. A rigid body is E2 = +inf.
template <class T> T effective_modulus(T E1, T nu1, T E2, T nu2) noexcept {
  return T(1) / ((T(1) - nu1 * nu1) / E1 + (T(1) - nu2 * nu2) / E2);
}

/// m* = m1 m2 / (m1 + m2) [kg]. A fixed body (wall, structure) is m2 = +inf.
template <class T> T effective_mass(T m1, T m2) noexcept { return T(1) / (T(1) / m1 + T(1) / m2); }

/// F_n = k_n delta: a linear spring [N/m], the radius is ignored.
template <class T> class LinearNormal {
public:
  using scalar_type = T;
  /// k_n [N/m] in [1e-6, 1e19] N/m (core/range.hpp).
  static LinearNormal make(T k_n) {
    range::stiffness("k_n", k_n);
    return LinearNormal(k_n);
  }
  /// delta <= 0: no contact. An energy the scalar cannot hold: zero response, Status::out_of_range.
  NormalResponse<T> response(T delta, T /*R*/) const noexcept {
    if (!(delta > T(0))) return {};
    const T energy = k_ * delta * delta / T(2);
    if (!std::isfinite(energy)) return {T(0), T(0), T(0), Status::out_of_range};
    return {k_ * delta, k_, energy, Status::ok};
  }
  T stiffness() const noexcept { return k_; }

private:
  explicit LinearNormal(T k) : k_(k) {}
  T k_; ///< [N/m]
};

} // namespace icefrac
