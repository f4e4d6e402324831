#pragma once
// A softening surface written outside the library against concepts/material.hpp alone: the
// Drucker-Prager cone F = alpha I1 + sqrt(J2) - k(kappa), k = k0 + H kappa, kappa the equivalent
// plastic strain. tests/material/user_hardening.cpp drives it through every integrator, plane
// stress and the point driver, tests/adapters/umat.cpp through the UMAT; docs/extending.md
// quotes the block between the markers.
#include <icefrac/concepts/material.hpp>
#include <icefrac/core/invariants.hpp>

#include <cmath>

namespace user_hardening_test {
using namespace icefrac;

// --8<-- [start:hardening]
/// Drucker-Prager, associated, with a cohesion k(kappa) = k0 + H kappa [Pa] that softens (H < 0).
template <class T> struct SofteningDruckerPrager {
  using scalar_type = T;
  static constexpr int internal_count = 1; // q[0] = kappa, the equivalent plastic strain
  using Q = InternalVariables<T, 1>;
  T alpha, k0, H; // [-], [Pa], [Pa]

  /// The perfectly plastic cone at fixed kappa: what the returns solve.
  struct Cone {
    using scalar_type = T;
    static constexpr int plane_count = 0;
    static constexpr bool has_smooth_part = true;
    T alpha, k;
    T value(const Sym6<T>& s) const noexcept { return alpha * trace(s) + std::sqrt(J2(s)) - k; }
    ValueGradient<T> value_gradient(const Sym6<T>& s) const noexcept {
      const auto d = value_gradient_hessian(s);
      return {d.value, d.gradient};
    }
    ValueGradientHessian<T> value_gradient_hessian(const Sym6<T>& s) const noexcept {
      const Sym6<T> dev = deviator(s);
      const T q = std::sqrt(J2(s)), h = q > T(0) ? T(1) / (T(2) * q) : T(0);
      const Sym6<T> n = h * dev;
      return {value(s), alpha * identity2<T>() + n, h * deviatoric_projector<T>() - (T(2) * h) * n * n.transpose()};
    }
    PrincipalDerivatives<T> smooth_yield(const Vec3<T>& p) const noexcept {
      const Vec3<T> dev = p - Vec3<T>::Constant(p.mean());
      const T q = std::sqrt(dev.squaredNorm() / T(2)), h = q > T(0) ? T(1) / (T(2) * q) : T(0);
      const Vec3<T> n = h * dev;
      const Mat3<T> P = Mat3<T>::Identity() - Mat3<T>::Constant(T(1) / T(3));
      return {alpha * p.sum() + q - k, Vec3<T>::Constant(alpha) + n, h * P - (T(2) * h) * n * n.transpose()};
    }
    T apex_mean_stress() const noexcept { return k / (T(3) * alpha); }
  };
  using frozen_type = Cone;

  Cone at(const Q& q) const noexcept { return {alpha, k0 + H * q[0]}; }
  /// kappa's increment sqrt(2/3 d : d) for a plastic strain increment d, and its derivatives
  InternalEvolution<T, 1> evolve(const Q&, const Sym6<T>& d) const noexcept {
    const T inc = std::sqrt(T(2) / T(3) * d.squaredNorm());
    InternalEvolution<T, 1> e;
    e.increment[0] = inc;
    e.by_strain = inc > T(0) ? Eigen::Matrix<T, 1, 6>((T(2) / T(3) / inc) * d.transpose()) : Eigen::Matrix<T, 1, 6>::Zero();
    e.by_internal.setZero();
    return e;
  }
  /// dF/dkappa = -H at every stress; the one smooth part moves alike
  Q value_derivative(const Sym6<T>&, const Q&) const noexcept { return Q::Constant(-H); }
  Eigen::Matrix<T, 1, 1> part_derivatives(const Vec3<T>&, const Q&) const noexcept { return Eigen::Matrix<T, 1, 1>::Constant(-H); }
};
// --8<-- [end:hardening]

static_assert(PrincipalHardeningSurface<SofteningDruckerPrager<double>>);

} // namespace user_hardening_test
