#pragma once
// The Rankine tension cut-off of seed 000 ("the yield behaviour in the tension range is truncated
// by a tension cut-off that introduces an additional parameter sigma_T"): F_T = sigma_1 - sigma_T,
// tension positive, and its composition with a shear surface, F = max(F_shear, F_T).
// Not to be confused with apex rounding (MFront's "tension cut-off parameter"), which is the
// Rounding::apex of the AbboSloan Mohr-Coulomb policy.
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/eigen_derivatives.hpp"
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/range.hpp"

#include <algorithm>

#include <cmath>

namespace icefrac {

/// sigma_1 <= sigma_T, associated flow.
template <class T> class TensionCutoff {
public:
  using scalar_type = T;
  /// sigma_T [Pa] tensile strength >= 0.
  explicit TensionCutoff(T sigma_T) : sigma_T_(sigma_T) { range::strength_or_zero("sigma_T", sigma_T); }

  T cutoff_stress() const noexcept { return sigma_T_; } ///< sigma_T [Pa]
  T value(const Sym6<T>& sigma) const noexcept { return principal_values(sigma)[0] - sigma_T_; }
  /// sigma_1 <= I1/3 + 2/sqrt3 sqrt(J2) (Lode form with sin(theta + 2pi/3) <= 1).
  T upper_bound(const Sym6<T>& sigma) const noexcept {
    return trace(sigma) / T(3) + T(2) / std::sqrt(T(3)) * std::sqrt(J2(sigma)) - sigma_T_;
  }
  ValueGradient<T> value_gradient(const Sym6<T>& sigma) const noexcept {
    const auto p = principal(sigma);
    return {p.values[0] - sigma_T_, eigenvalue_gradient(0, p)};
  }
  /// The Hessian of sigma_1 (spectral); undefined where sigma_1 = sigma_2 (the tied term is left out).
  ValueGradientHessian<T> value_gradient_hessian(const Sym6<T>& sigma) const noexcept {
    const auto p = principal(sigma);
    return {p.values[0] - sigma_T_, eigenvalue_gradient(0, p), eigenvalue_hessian(0, p)};
  }

private:
  T sigma_T_; ///< [Pa]
};

/// A shear surface Y (Mohr-Coulomb, or any PrincipalYieldSurface) capped by the Rankine plane
/// sigma_1 <= sigma_T: F = max(F_Y, sigma_1 - sigma_T). Valid only for sigma_T below Y's apex
/// mean stress (c cot(phi), less the apex rounding a), otherwise the cap would be outside the
/// surface (ParameterError). Y's optional members are read through yield_traits<Y>; its apex is
/// required (ApexSurface): a default would leave sigma_T unchecked.
template <class Y> class WithTensionCutoff {
  static_assert(PrincipalYieldSurface<Y>, "WithTensionCutoff: Y must model PrincipalYieldSurface (concepts/material.hpp)");
  static_assert(ApexSurface<Y>, "WithTensionCutoff: Y must state apex_mean_stress() [Pa], the mean stress of its apex "
                                "(+inf if it has none), so that sigma_T is checked against it (ApexSurface)");
  using traits = yield_traits<Y>;

public:
  using scalar_type = typename Y::scalar_type;
  using T = scalar_type;
  using shear_surface = Y;
  static constexpr int plane_count = Y::plane_count + 3;
  static constexpr bool has_smooth_part = Y::has_smooth_part;

  /// sigma_T [Pa] in [0, apex mean stress of Y).
  WithTensionCutoff(Y shear, T sigma_T) : shear_(shear), cap_(sigma_T) {
    check::require(sigma_T < shear.apex_mean_stress(), "sigma_T", sigma_T, "[0, c cot(phi)) Pa (below the apex)");
  }

  const Y& shear() const noexcept { return shear_; }
  const TensionCutoff<T>& cutoff() const noexcept { return cap_; }
  T cutoff_stress() const noexcept { return cap_.cutoff_stress(); } ///< sigma_T [Pa]
  bool associated() const noexcept { return traits::associated(shear_); }

  T value(const Sym6<T>& sigma) const noexcept {
    if constexpr (traits::has_principal_value) {
      const Vec3<T> p = principal_values(sigma); // one eigen-solve for both
      return std::max(shear_.principal_value(p), p[0] - cap_.cutoff_stress());
    } else {
      return std::max(shear_.value(sigma), cap_.value(sigma));
    }
  }
  T upper_bound(const Sym6<T>& sigma) const noexcept {
    return std::max(traits::upper_bound(shear_, sigma), cap_.upper_bound(sigma));
  }
  /// Gradient of the larger of the two (at a tie, of the shear surface).
  ValueGradient<T> value_gradient(const Sym6<T>& sigma) const noexcept {
    const auto a = shear_.value_gradient(sigma);
    const auto b = cap_.value_gradient(sigma);
    return b.value > a.value ? b : a;
  }
  ValueGradientHessian<T> value_gradient_hessian(const Sym6<T>& sigma) const noexcept {
    const auto a = shear_.value_gradient_hessian(sigma);
    const auto b = cap_.value_gradient_hessian(sigma);
    return b.value > a.value ? b : a;
  }
  Sym6<T> potential_gradient(const Sym6<T>& sigma) const noexcept {
    const T fs = shear_.value(sigma), ft = cap_.value(sigma);
    return ft > fs ? cap_.value_gradient(sigma).gradient : traits::potential_gradient(shear_, sigma);
  }
  ValueGradientHessian<T> potential_gradient_hessian(const Sym6<T>& sigma) const noexcept {
    const T fs = shear_.value(sigma), ft = cap_.value(sigma);
    return ft > fs ? cap_.value_gradient_hessian(sigma) : traits::potential_gradient_hessian(shear_, sigma);
  }

  /// Y's planes, then the Rankine planes sigma_1, sigma_2, sigma_3 <= sigma_T.
  PrincipalPlane<T> plane(int i) const noexcept {
    if (i < Y::plane_count) return traits::plane(shear_, i);
    const Vec3<T> e = Vec3<T>::Unit(i - Y::plane_count);
    return {e, e, cap_.cutoff_stress()};
  }
  /// Y's rule on its own planes; sigma_2 = sigma_T only with sigma_1, sigma_3 only with sigma_2.
  static constexpr bool plausible_active_set(unsigned mask) noexcept {
    constexpr int off = Y::plane_count + (Y::has_smooth_part ? 1 : 0); // index of the sigma_1 plane
    const unsigned own = mask & ((1u << off) - 1u);
    const unsigned cap = mask >> off;
    const bool shear_ok = traits::plausible_active_set(own);
    return shear_ok && (!(cap & 2u) || (cap & 1u)) && (!(cap & 4u) || (cap & 2u));
  }
  PrincipalDerivatives<T> smooth_yield(const Vec3<T>& p) const noexcept
    requires Y::has_smooth_part
  {
    return shear_.smooth_yield(p);
  }
  T smooth_yield_value(const Vec3<T>& p) const noexcept
    requires Y::has_smooth_part
  {
    return traits::smooth_yield_value(shear_, p);
  }
  PrincipalDerivatives<T> smooth_potential(const Vec3<T>& p) const noexcept
    requires Y::has_smooth_part
  {
    return traits::smooth_potential(shear_, p);
  }
  SmoothHyperbola<T> smooth_hyperbola(const Vec3<T>& p) const noexcept
    requires Y::has_smooth_part
  {
    return traits::smooth_hyperbola(shear_, p);
  }
  T apex_mean_stress() const noexcept { return cap_.cutoff_stress(); }

private:
  Y shear_;
  TensionCutoff<T> cap_;
};

} // namespace icefrac
