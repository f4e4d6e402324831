// A yield surface written outside the library (Drucker-Prager, F = alpha I1 + sqrt(J2) - k)
// runs through Material, WithTensionCutoff, PlaneStress, the implicit return and the explicit
// integrator with no edit to include/: the contract of concepts/material.hpp is all it meets.
// Each path is checked against the surface's closed form (docs/extending.md derives them).
#include "support.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/material/plane_stress.hpp>
#include <icefrac/testing/check_yield_surface.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

#include <cmath>
#include <limits>

namespace user_surface_test {
using namespace icefrac;

// --8<-- [start:surface] (docs/extending.md shows this block)
/// Drucker-Prager, associated: F = alpha I1 + sqrt(J2) - k [Pa]; alpha [-], k [Pa].
template <class T> struct DruckerPrager {
  using scalar_type = T;
  static constexpr int plane_count = 0;         // no planes in principal space
  static constexpr bool has_smooth_part = true; // one smooth part: smooth_yield
  T alpha, k;

  // F, dF, d2F where `one` is the unit tensor and P the deviatoric projector of the basis
  template <class V, class M> auto derivatives(const V& x, const V& one, const M& P) const noexcept {
    const V s = P * x;
    const T q = std::sqrt(s.squaredNorm() / T(2));   // sqrt(J2)
    const T h = q > T(0) ? T(1) / (T(2) * q) : T(0); // d sqrt(J2) / d J2
    const V n = h * s;                                // |n| = 1/sqrt2: h^3 s s^T as 2h n n^T cannot overflow
    struct { T value; V gradient; M hessian; } d{alpha * one.dot(x) + q - k, alpha * one + n,
                                                 h * P - (T(2) * h) * n * n.transpose()};
    return d;
  }
  auto mandel(const Sym6<T>& s) const noexcept { return derivatives(s, identity2<T>(), deviatoric_projector<T>()); }

  T value(const Sym6<T>& s) const noexcept { return alpha * trace(s) + std::sqrt(J2(s)) - k; }
  ValueGradient<T> value_gradient(const Sym6<T>& s) const noexcept {
    const auto d = mandel(s);
    return {d.value, d.gradient};
  }
  ValueGradientHessian<T> value_gradient_hessian(const Sym6<T>& s) const noexcept {
    const auto d = mandel(s);
    return {d.value, d.gradient, d.hessian};
  }
  PrincipalDerivatives<T> smooth_yield(const Vec3<T>& p) const noexcept {
    const Mat3<T> P = Mat3<T>::Identity() - Mat3<T>::Constant(T(1) / T(3));
    const auto d = derivatives(p, Vec3<T>::Ones().eval(), P);
    return {d.value, d.gradient, d.hessian};
  }
  // the cone's tip, F(p 1) = 3 alpha p - k = 0 [Pa] (+inf for alpha = 0, a cylinder)
  T apex_mean_stress() const noexcept { return alpha > T(0) ? k / (T(3) * alpha) : std::numeric_limits<T>::infinity(); }
};
// --8<-- [end:surface]

static_assert(PrincipalYieldSurface<DruckerPrager<double>>);

template <class T> Sym6<T> diag3(T a, T b, T c) {
  Sym6<T> m = Sym6<T>::Zero();
  m << a, b, c, T(0), T(0), T(0);
  return m;
}

/// The radial return of Drucker-Prager from sigma_tr with multiplier dl: D g = 3 K alpha 1 + G s/q.
template <class T> Sym6<T> radial_return(const Sym6<T>& trial, T dl, T K, T G, T alpha) {
  const Sym6<T> s = deviator(trial);
  const T q = std::sqrt(J2(trial));
  return trial - dl * (T(3) * K * alpha * identity2<T>() + (G / q) * s);
}

template <class T> void check_user_surface() {
  using icefrac::test::eps;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33));
  const T K = el.bulk(), G = el.shear();
  const DruckerPrager<T> dp{T(0.1), T(1e6)};
  const T H = G + T(9) * K * dp.alpha * dp.alpha; // n : D : n, constant along the radial path
  MaterialState<T> s0;
  s0.stress = diag3<T>(T(3e6), T(0), T(0)); // F0 = 0.3 + sqrt(3) - 1 MPa > 0, far from the apex
  s0.stress[5] = T(0.4e6);
  const T F0 = dp.value(s0.stress), scale = s0.stress.norm();
  // the Newton return stops at residuals of 256 eps times the stress scale (smooth_return.hpp)
  const T tol = T(2048) * eps<T> * scale;

  // implicit, rate-independent: dl = F0 / H from F(sigma_tr - dl D n) = F0 - H dl = 0
  const Material ri(el, RateIndependent(dp));
  const auto r1 = ri.update(s0, Sym6<T>::Zero(), T(1));
  REQUIRE(r1.status == Status::ok);
  CHECK((r1.state.stress - radial_return(s0.stress, F0 / H, K, G, dp.alpha)).norm() <= tol);

  // implicit Perzyna with Phi = F: F = eta dl, so dl = F0 / (H + 1/(gamma dt))
  const T gamma = T(1e-9), dt = T(0.5);
  const Material pz(el, Perzyna(dp, gamma));
  const auto r2 = pz.update(s0, Sym6<T>::Zero(), dt);
  REQUIRE(r2.status == Status::ok);
  CHECK((r2.state.stress - radial_return(s0.stress, F0 / (H + T(1) / (gamma * dt)), K, G, dp.alpha)).norm() <= tol);

  // explicit Euler relaxation: each sub-step h scales F by (1 - h gamma H) exactly (F is linear
  // along the radial path), and the critical step is 1/(gamma H)
  const int n = 8;
  const Material fe(el, Perzyna(dp, gamma), ExplicitEuler{n, n});
  CHECK(ExplicitEuler::critical_step(el, fe.inelastic(), s0.stress) == Approx(T(1) / (gamma * H)).epsilon(64 * eps<T>));
  const auto r3 = fe.update(s0, Sym6<T>::Zero(), T(1));
  REQUIRE(r3.status == Status::ok);
  CHECK(r3.work.substeps == n);
  const T Fn = F0 * std::pow(T(1) - gamma * H / T(n), T(n));
  CHECK(dp.value(r3.state.stress) == Approx(Fn).margin(T(64 * n) * eps<T> * scale));
  CHECK((r3.state.stress - radial_return(s0.stress, (F0 - Fn) / H, K, G, dp.alpha)).norm() <= T(64 * n) * eps<T> * scale);

  // with the Rankine cap: uniaxial strain whose trial passes sigma_T in xx only returns to the cap
  // plane, sigma_xx = sigma_T, sigma_yy = sigma_zz = (K - 2G/3)(e - dl), dl = (sigma_xx_tr - sigma_T)/(K + 4G/3)
  const T sT = T(0.5e6), e = T(0.6e-4);
  const Material cap(el, RateIndependent(WithTensionCutoff(dp, sT)));
  Sym6<T> de = Sym6<T>::Zero();
  de[0] = e;
  const auto r4 = cap.update(MaterialState<T>{}, de, T(1));
  REQUIRE(r4.status == Status::ok);
  const T dl = ((K + T(4) * G / T(3)) * e - sT) / (K + T(4) * G / T(3));
  const T lateral = (K - T(2) * G / T(3)) * (e - dl);
  CHECK((r4.state.stress - diag3<T>(sT, lateral, lateral)).norm() <= T(256) * eps<T> * sT);
  CHECK(dp.value(r4.state.stress) < T(0)); // the cone is not active
  // the cap is checked against the cone's tip, p = k/(3 alpha), where F vanishes on the axis
  const T tip = dp.k / (T(3) * dp.alpha);
  CHECK(dp.value(tip * identity2<T>()) == Approx(0).margin(16 * eps<T> * dp.k));
  CHECK_NOTHROW(WithTensionCutoff(dp, T(0.99) * tip));
  CHECK_THROWS_AS(WithTensionCutoff(dp, tip), ParameterError);

  // plane stress, equal biaxial compression: sigma_xx = sigma_yy = sigma, sigma_zz = 0 on the
  // cone, 2 alpha sigma - sigma/sqrt(3) = k, i.e. sigma = -k / (1/sqrt(3) - 2 alpha)
  const PlaneStress ps(Material(el, RateIndependent(dp)));
  Sym6<T> biaxial = Sym6<T>::Zero();
  biaxial[0] = biaxial[1] = T(-1e-3);
  const auto r5 = ps.update(MaterialState<T>{}, biaxial, T(1));
  REQUIRE(r5.status == Status::ok);
  const T sigma = -dp.k / (T(1) / std::sqrt(T(3)) - T(2) * dp.alpha);
  CHECK((r5.state.stress - diag3<T>(sigma, sigma, T(0))).norm() <= tol);
}

TEMPLATE_TEST_CASE("the user's surface passes check_yield_surface", "[material][extending][testing]", float, double) {
  using T = TestType;
  const auto report = testing::check_yield_surface(DruckerPrager<T>{T(0.1), T(1e6)}, T(1e6)); // stress scale [Pa]
  INFO(report.text());
  CHECK(report.ok());
}

TEST_CASE("user-defined yield surface", "[material][extending]") {
  check_user_surface<double>();
  check_user_surface<float>();
}

} // namespace user_surface_test
