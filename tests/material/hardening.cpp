// Hardening and softening through the contract (SofteningMohrCoulomb, concepts/material.hpp):
// the closed-form uniaxial softening response for the rate-independent and the Perzyna return,
// the consistent tangent against central differences, forward Euler's convergence to it, plane
// stress, and the curves' parameter checks.
#include "support.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/material/plane_stress.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/softening_mohr_coulomb.hpp>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

using namespace icefrac;
using icefrac::test::eps;

namespace {

template <class T> IsotropicElastic<T> ice() { return IsotropicElastic<T>::from_young_poisson(T(9e9), T(0.3)); }

template <class T> LinearHardening<T> linear_curve() { return {T(1e6), T(-5e7), T(2e5)}; }
template <class T> ExponentialHardening<T> exponential_curve() { return {T(1e6), T(3e5), T(2e-3)}; }
template <class T> TabulatedHardening<T> tabulated_curve() {
  return {{T(0), T(1e6)}, {T(1e-3), T(1.2e6)}, {T(3e-3), T(5e5)}, {T(6e-3), T(3e5)}};
}

/// Uniaxial compression along z past the peak, in closed form. On the triaxial-compression edge
/// (sigma_1 = sigma_2 = 0 > sigma_3) both planes flow alike, lambda each:
///   d eps_p = lambda ((1 + sin psi)/2, (1 + sin psi)/2, -(1 - sin psi)),  kappa = rho lambda,
///   rho = sqrt(2/3) |((1 + sin psi)/2, (1 + sin psi)/2, -(1 - sin psi))|,
///   f = -(1 - sin phi)/2 sigma_3 - c(kappa) cos phi = overstress,  Phi(overstress) = eta 2 dlambda,
/// so sigma_3 = -2 (c(kappa) cos phi + overstress) / (1 - sin phi) and the strain follows from
/// D^-1 sigma + eps_p. Backward Euler is exact on this path (its flow direction is constant and
/// kappa is evaluated at the step's end), so the update must reproduce it to rounding.
template <class T, class Curve> struct UniaxialSoftening {
  Curve curve;
  T phi, psi, E, nu;
  T rho() const {
    const T a = (T(1) + std::sin(psi)) / T(2), b = T(1) - std::sin(psi);
    return std::sqrt(T(2) / T(3) * (T(2) * a * a + b * b));
  }
  /// sigma_3 at total multiplier lam with overstress `over` [Pa].
  T sigma3(T lam, T over) const { return -T(2) * (curve.value(rho() * lam) * std::cos(phi) + over) / (T(1) - std::sin(phi)); }
  Sym6<T> strain(T lam, T over) const {
    const T s3 = sigma3(lam, over);
    const T lat = -nu * s3 / E + lam * (T(1) + std::sin(psi)) / T(2);
    return test::diag(lat, lat, s3 / E - lam * (T(1) - std::sin(psi)));
  }
};

/// Drives the path in `steps` equal multiplier steps after an elastic step to the peak, and
/// returns the largest errors in sigma_3 (relative to the peak) and kappa (relative to its end).
template <class M, class U, class T>
std::pair<T, T> drive_uniaxial(const M& m, const U& u, int steps, T lam_end, T eta, T dt, T& last_sigma3) {
  typename M::State s;
  Sym6<T> prev = Sym6<T>::Zero();
  const T peak = std::abs(u.sigma3(T(0), T(0)));
  T err_s = 0, err_k = 0;
  for (int k = 0; k <= steps; ++k) {
    const T lam = lam_end * T(k) / T(steps);
    const T over = k == 0 ? T(0) : eta * T(2) * (lam_end / T(steps));
    const Sym6<T> eps_k = u.strain(lam, over);
    const auto r = m.update(s, Sym6<T>(eps_k - prev), dt);
    REQUIRE(succeeded(r.status));
    const T s3 = u.sigma3(lam, over);
    err_s = std::max(err_s, (r.state.stress - test::diag(T(0), T(0), s3)).cwiseAbs().maxCoeff() / peak);
    err_k = std::max(err_k, std::abs(r.state.internal[0] - u.rho() * lam) / (u.rho() * lam_end));
    s = r.state;
    prev = eps_k;
    last_sigma3 = r.state.stress[2];
  }
  return {err_s, err_k};
}

} // namespace

TEMPLATE_TEST_CASE("softening Mohr-Coulomb follows the closed-form uniaxial softening curve", "[material][hardening]",
                   float, double) {
  using T = TestType;
  const T phi = deg(T(30)), psi = deg(T(10));
  const auto el = ice<T>();
  // each step's return and eigen-solve round to a few hundred eps of the stress, and the path's
  // error does not grow (every step returns to the exact curve): 1e4 eps bounds both scalars
  const T tol = T(1e4) * eps<T>;
  auto check = [&](auto curve, const char* name) {
    INFO(name);
    using C = decltype(curve);
    const SofteningMohrCoulomb<T, C> y(curve, phi, psi);
    const UniaxialSoftening<T, C> u{curve, phi, psi, T(9e9), T(0.3)};
    const T lam_end = T(8e-3);
    T s3_ri = 0, s3_pz = 0;
    const auto [es, ek] = drive_uniaxial(Material(el, RateIndependent(y)), u, 80, lam_end, T(0), T(1), s3_ri);
    CHECK(es <= tol);
    CHECK(ek <= tol);
    // Perzyna, Phi = F: eta = 1/(gamma dt) = 1e9 Pa gives an overstress of 2e5 Pa a step
    const T gamma = T(1e-9), dt = T(1);
    const auto [ps, pk] = drive_uniaxial(Material(el, Perzyna(y, gamma)), u, 80, lam_end, T(1) / (gamma * dt), dt, s3_pz);
    CHECK(ps <= tol);
    CHECK(pk <= tol);
    // the curve was followed past its peak: the end stress is the curve's, not the initial strength
    CHECK(std::abs(s3_ri - u.sigma3(lam_end, T(0))) <= tol * std::abs(u.sigma3(T(0), T(0))));
    CHECK(std::abs(curve.value(u.rho() * lam_end) - curve.value(T(0))) > T(0.1) * curve.value(T(0)));
  };
  check(linear_curve<T>(), "linear");
  check(exponential_curve<T>(), "exponential");
  check(tabulated_curve<T>(), "tabulated");
}

TEST_CASE("the hardening return's tangent matches central differences and includes the path through kappa",
          "[material][hardening][tangent]") {
  using T = double;
  const auto el = ice<T>();
  const SofteningMohrCoulomb<T, ExponentialHardening<T>> y(exponential_curve<T>(), deg(T(30)), deg(T(10)));
  const Material ri(el, RateIndependent(y));
  const Material pz(el, Perzyna(y, T(1e-9)));
  const Material frozen_ri(el, RateIndependent(y.initial())); // the same return with kappa held
  std::mt19937_64 rng(11);
  auto check = [&](const auto& m, T dt, const char* name) {
    INFO(name);
    int plastic = 0;
    for (int trial = 0; trial < 40; ++trial) {
      // a softened state on the compression side, then a random increment from it
      typename std::decay_t<decltype(m)>::State s;
      s.internal[0] = T(1e-3) * T(trial % 5);
      s.stress = test::diag(T(-1e6), T(-2e6), T(-3.5e6)) * (y.at(s.internal).cohesion() / T(1e6));
      const Sym6<T> de = test::random_sym6<T>(rng, T(4e-4)) + test::diag(T(0), T(0), T(-4e-4));
      const auto r = m.update_with_tangent(s, de, dt);
      REQUIRE(succeeded(r.status));
      if (!r.plastic) continue;
      ++plastic;
      // step h = cbrt(eps) |de|: truncation h^2 and rounding eps/h balance at eps^(2/3) ~ 4e-11
      // relative; kinks of the active set within the step are avoided by the smooth trials
      const T h = std::cbrt(eps<T>) * de.norm();
      Mat6<T> fd;
      for (int j = 0; j < 6; ++j) {
        Sym6<T> e = Sym6<T>::Zero();
        e[j] = h;
        fd.col(j) = (m.update(s, Sym6<T>(de + e), dt).state.stress - m.update(s, Sym6<T>(de - e), dt).state.stress) / (T(2) * h);
      }
      const T scale = el.stiffness().cwiseAbs().maxCoeff();
      CHECK((r.tangent - fd).cwiseAbs().maxCoeff() <= T(1e-6) * scale);
    }
    CHECK(plastic >= 20);
  };
  check(ri, T(1), "rate-independent");
  check(pz, T(1), "Perzyna");
  // the path through kappa matters: the tangent with kappa held differs by more than that tolerance
  typename decltype(ri)::State s;
  s.stress = test::diag(T(-1e6), T(-2e6), T(-3.5e6));
  const Sym6<T> de = test::diag(T(4e-4), T(0), T(-8e-4));
  MaterialState<T> s0;
  s0.stress = s.stress;
  const auto a = ri.update_with_tangent(s, de, T(1));
  const auto b = frozen_ri.update_with_tangent(s0, de, T(1));
  REQUIRE(a.plastic);
  CHECK((a.tangent - b.tangent).cwiseAbs().maxCoeff() > T(1e-3) * el.stiffness().cwiseAbs().maxCoeff());
}

TEMPLATE_TEST_CASE("forward Euler with hardening converges to backward Euler at first order", "[material][hardening]",
                   float, double) {
  using T = TestType;
  const auto el = ice<T>();
  const SofteningMohrCoulomb<T, LinearHardening<T>> y(linear_curve<T>(), deg(T(30)), deg(T(10)));
  // a slow fluidity (gamma dt small against 1/(n:D:g)) so that both schemes resolve the flow
  const T gamma = T(2e-11), dt = T(1);
  typename Material<IsotropicElastic<T>, Perzyna<decltype(y)>, ImplicitReturn>::State s;
  s.stress = test::diag(T(0), T(0), T(-3.4e6));
  const Sym6<T> de = test::diag(T(1e-4), T(1e-4), T(-5e-4));
  // the exact flow: ExplicitEuler at many sub-steps; each halving of the sub-step halves the error
  const auto ref = Material(el, Perzyna(y, gamma), ExplicitEuler{4096}).update(s, de, dt);
  T prev = 0;
  for (int n : {16, 32, 64}) {
    const auto r = Material(el, Perzyna(y, gamma), ExplicitEuler{n}).update(s, de, dt);
    REQUIRE(succeeded(r.status));
    const T err = std::abs(r.state.internal[0] - ref.state.internal[0]);
    if (n > 16) CHECK(std::abs(err / prev - T(0.5)) <= T(0.1));
    prev = err;
  }
  // and backward Euler converges to it at first order too, in m steps of dt/m
  prev = 0;
  for (int m : {8, 16, 32}) {
    auto st = s;
    const Material be(el, Perzyna(y, gamma));
    for (int k = 0; k < m; ++k) st = be.update(st, Sym6<T>(de / T(m)), dt / T(m)).state;
    const T err = std::abs(st.internal[0] - ref.state.internal[0]);
    if (m > 8) CHECK(std::abs(err / prev - T(0.5)) <= T(0.1));
    prev = err;
  }
  CHECK(ref.state.internal[0] > T(0));
}

TEMPLATE_TEST_CASE("plane stress carries the internal variables", "[material][hardening][plane_stress]", float, double) {
  using T = TestType;
  const SofteningMohrCoulomb<T, LinearHardening<T>> y(linear_curve<T>(), deg(T(30)), deg(T(10)));
  const PlaneStress ps(Material(ice<T>(), RateIndependent(y)));
  typename decltype(ps)::State s;
  T kappa = 0;
  for (int k = 0; k < 20; ++k) {
    const auto r = ps.update(s, test::diag(T(-2e-4), T(5e-5), T(0)), T(1));
    REQUIRE(succeeded(r.status));
    CHECK(r.state.stress[2] == T(0));
    CHECK(r.state.internal[0] >= kappa); // kappa never decreases
    kappa = r.state.internal[0];
    s = r.state;
  }
  CHECK(kappa > T(0));
  // the softened strength is the curve's at kappa: on the surface at the end
  CHECK(std::abs(y.at(s.internal).value(s.stress)) <= T(1e3) * eps<T> * s.stress.cwiseAbs().maxCoeff());
}

TEST_CASE("hardening curves refuse bad parameters by name", "[material][hardening][parameters]") {
  using T = double;
  CHECK_THROWS_WITH(LinearHardening<T>(1e6, -1e7, 2e6), Catch::Contains("bound"));
  CHECK_THROWS_WITH(LinearHardening<T>(1e6, 1e7, 5e5), Catch::Contains("bound"));
  CHECK_THROWS_WITH(LinearHardening<T>(-1, 1e7, 5e5), Catch::Contains("initial"));
  CHECK_THROWS_WITH(ExponentialHardening<T>(1e6, 3e5, 0), Catch::Contains("kappa_scale"));
  CHECK_THROWS_WITH(TabulatedHardening<T>({{1e-3, 1e6}}), Catch::Contains("kappa"));
  CHECK_THROWS_WITH(TabulatedHardening<T>({{0, 1e6}, {0, 2e6}}), Catch::Contains("strictly increasing"));
  CHECK_THROWS_WITH(TabulatedHardening<T>({{0, 1e6}, {1e-3, -1}}), Catch::Contains("c"));
  CHECK_THROWS_AS(LinearHardening<T>(1e6, std::nan(""), 0), ParameterError);
  // a table from run-time data (a file's points), and one longer than the capacity
  const std::vector<std::pair<T, T>> points{{0, 1e6}, {1e-3, 5e5}};
  CHECK(TabulatedHardening<T>(points).value(5e-4) == 7.5e5);
  const std::vector<std::pair<T, T>> many(17, {0, 1e6});
  CHECK_THROWS_WITH(TabulatedHardening<T>(many), Catch::Contains("points"));
}

TEMPLATE_TEST_CASE("hardening curves: values, slopes against differences, bounds", "[material][hardening]", float, double) {
  using T = TestType;
  const auto lin = linear_curve<T>();
  CHECK(lin.value(T(0)) == T(1e6));
  CHECK(lin.value(T(1)) == T(2e5)); // held at the floor
  CHECK(lin.derivative(T(1)) == T(0));
  const auto ex = exponential_curve<T>();
  const auto tab = tabulated_curve<T>();
  CHECK(tab.value(T(1e-3)) == T(1.2e6));
  CHECK(tab.value(T(1)) == T(3e5));
  // central differences off the knots: the curves are linear or exponential there, so the
  // difference's truncation is below its rounding, 2 eps c / h relative to the slope's scale
  for (T k : {T(1.3e-4), T(7.7e-4), T(2.1e-3), T(4.4e-3)}) {
    const T h = T(1e-5) * (std::is_same_v<T, float> ? T(10) : T(1));
    auto cd = [&](const auto& c) { return (c.value(k + h) - c.value(k - h)) / (T(2) * h); };
    CHECK(std::abs(cd(lin) - lin.derivative(k)) <= T(8) * eps<T> * T(1e6) / h);
    // the exponential's truncation h^2/6 |c'''| = h^2 / (6 kappa_r^2) |c'|, kappa_r = 2e-3
    CHECK(std::abs(cd(ex) - ex.derivative(k)) <= T(8) * eps<T> * T(1e6) / h + h * h / T(4e-6) * std::abs(ex.derivative(k)));
    CHECK(std::abs(cd(tab) - tab.derivative(k)) <= T(8) * eps<T> * T(1e6) / h);
  }
}
