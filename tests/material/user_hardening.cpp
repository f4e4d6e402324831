// A softening surface written outside the library (softening_drucker_prager.hpp) through every
// integrator, plane stress and the point driver, each against the cone's closed form: along the
// radial return n : D : n = G + 9 K alpha^2 = H_e and kappa grows by rho dl, rho = sqrt(2/3) |n|
// = sqrt(2/3 (3 alpha^2 + 1/2)), so F falls by (H_e + H rho) per unit multiplier.
#include "material/softening_drucker_prager.hpp"
#include "support.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/material/plane_stress.hpp>
#include <icefrac/material/point_driver.hpp>
#include <icefrac/testing/check_yield_surface.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>

#include <cmath>

namespace user_hardening_test {
using icefrac::test::eps;

/// The radial return of Drucker-Prager from sigma_tr with multiplier dl: D n = 3 K alpha 1 + G s/q.
template <class T> Sym6<T> radial_return(const Sym6<T>& trial, T dl, T K, T G, T alpha) {
  return trial - dl * (T(3) * K * alpha * identity2<T>() + (G / std::sqrt(J2(trial))) * deviator(trial));
}

template <class T> void check_user_hardening() {
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33));
  const T K = el.bulk(), G = el.shear();
  const SofteningDruckerPrager<T> dp{T(0.1), T(1e6), T(-2e8)};
  const T He = G + T(9) * K * dp.alpha * dp.alpha;
  const T rho = std::sqrt(T(2) / T(3) * (T(3) * dp.alpha * dp.alpha + T(0.5)));
  const T Ht = He + dp.H * rho; // softening lowers the return's modulus
  using State = MaterialState<T, 1>;
  State s0;
  s0.stress = test::diag(T(3e6), T(0), T(0));
  s0.stress[5] = T(0.4e6);
  s0.internal[0] = T(1e-3); // already softened: k = 0.8 MPa
  const T F0 = dp.at(s0.internal).value(s0.stress), scale = s0.stress.norm();
  // the Newton returns stop at residuals of 256 eps of the stress scale (smooth_return.hpp)
  const T tol = T(2048) * eps<T> * scale;
  INFO(sizeof(T));

  // implicit, rate-independent: F0 - (H_e + H rho) dl = 0
  const Material ri(el, RateIndependent(dp));
  const auto r1 = ri.update(s0, Sym6<T>::Zero(), T(1));
  REQUIRE(r1.status == Status::ok);
  CHECK((r1.state.stress - radial_return(s0.stress, F0 / Ht, K, G, dp.alpha)).norm() <= tol);
  CHECK(std::abs(r1.state.internal[0] - (s0.internal[0] + rho * F0 / Ht)) <= T(64) * eps<T> * s0.internal[0]);
  // kappa is the equivalent plastic strain the integrator also accumulates
  CHECK(std::abs(r1.state.internal[0] - s0.internal[0] - r1.state.equivalent_plastic_strain) <=
        T(64) * eps<T> * r1.state.equivalent_plastic_strain);

  // implicit Perzyna, Phi = F: F = eta dl, dl = F0 / (H_e + H rho + 1/(gamma dt))
  const T gamma = T(1e-9), dt = T(0.5);
  const auto r2 = Material(el, Perzyna(dp, gamma)).update(s0, Sym6<T>::Zero(), dt);
  REQUIRE(r2.status == Status::ok);
  CHECK((r2.state.stress - radial_return(s0.stress, F0 / (Ht + T(1) / (gamma * dt)), K, G, dp.alpha)).norm() <= tol);

  // explicit Euler: each sub-step h scales F by (1 - h gamma (H_e + H rho)) exactly (k is linear
  // in kappa and F along the radial path), and the critical step is 1/(gamma (H_e + H rho))
  const int n = 8;
  const Material fe(el, Perzyna(dp, gamma), ExplicitEuler{n, n});
  CHECK(ExplicitEuler::critical_step(el, fe.inelastic(), s0.stress, s0.internal) ==
        Approx(T(1) / (gamma * Ht)).epsilon(64 * eps<T>));
  const auto r3 = fe.update(s0, Sym6<T>::Zero(), T(1));
  REQUIRE(r3.status == Status::ok);
  const T Fn = F0 * std::pow(T(1) - gamma * Ht / T(n), T(n));
  CHECK(dp.at(r3.state.internal).value(r3.state.stress) == Approx(Fn).margin(T(64 * n) * eps<T> * scale));
  CHECK((r3.state.stress - radial_return(s0.stress, (F0 - Fn) / Ht, K, G, dp.alpha)).norm() <= T(64 * n) * eps<T> * scale);

  // plane stress, biaxial compression in steps: sigma_zz = 0 held, on the softened cone at the end
  const PlaneStress ps(Material(el, RateIndependent(dp)));
  State s;
  for (int k = 0; k < 10; ++k) {
    const auto r = ps.update(s, test::diag(T(-2e-4), T(-1e-4), T(0)), T(1));
    REQUIRE(succeeded(r.status));
    CHECK(r.state.stress[2] == T(0));
    s = r.state;
  }
  CHECK(s.internal[0] > T(0));
  CHECK(std::abs(dp.at(s.internal).value(s.stress)) <= tol);

  // the point driver: uniaxial compression by mixed control past the peak; every point on the
  // cone at its own kappa once it flows, and the cohesion lower at the end than at the peak
  const PathStage<T> stage{T(1), 40, {Control::strain, Control::stress, Control::stress, Control::stress, Control::stress,
                                       Control::stress},
                           test::diag(T(-2e-3), T(0), T(0))};
  const auto h = run_path(Material(el, RateIndependent(dp)), LoadingPath<T>({stage}));
  REQUIRE(h.outcome.failed_step == -1);
  for (const auto& p : h.points)
    if (p.state.internal[0] > T(0)) CHECK(std::abs(dp.at(p.state.internal).value(p.state.stress)) <= tol);
  CHECK(h.points.back().state.internal[0] > T(1e-4));
}

TEST_CASE("a user's softening surface runs through every integrator, plane stress and the point driver",
          "[material][extending][hardening]") {
  check_user_hardening<double>();
  check_user_hardening<float>();
}

TEMPLATE_TEST_CASE("the user's softening cone at fixed kappa passes check_yield_surface", "[material][extending][testing]",
                   float, double) {
  using T = TestType;
  const SofteningDruckerPrager<T> dp{T(0.1), T(1e6), T(-2e8)};
  const auto report = testing::check_yield_surface(dp.at(InternalVariables<T, 1>::Constant(T(1e-3))), T(1e6));
  INFO(report.text());
  CHECK(report.ok());
}

} // namespace user_hardening_test
