// Normal contact: Hertz sphere-sphere and sphere-wall against the closed form
// F = 4/3 E* sqrt(R*) delta^1.5, stiffness and energy against finite differences and
// quadrature, the line contact and the linear spring, pair-geometry helpers, extremes
// (zero and negative overlap, zero radius) and bad parameters.
#include "support.hpp"

#include <icefrac/contact/hertz.hpp>
#include <icefrac/core/angle.hpp>

using namespace icefrac;
using icefrac::test::eps;

static_assert(NormalModel<HertzNormal<double>>);
static_assert(NormalModel<HertzLineNormal<float>>);
static_assert(NormalModel<LinearNormal<double>>);

TEMPLATE_TEST_CASE("Hertz sphere contact by hand and against the closed form", "[hertz]", float, double) {
  using T = TestType;
  // E* = 1 GPa, R* = 0.25 m (sqrt = 0.5), delta = 1e-4 m (delta^1.5 = 1e-6): F = 4/3 * 500 N
  const auto h = HertzNormal<T>::make(T(1e9));
  auto r = h.response(T(1e-4), T(0.25));
  CHECK(r.status == Status::ok);
  CHECK(r.force == Approx(T(2000) / T(3)).epsilon(8 * eps<T>));
  CHECK(r.stiffness == Approx(T(2e9) * std::sqrt(T(0.25e-4))).epsilon(8 * eps<T>)); // 2 E* sqrt(R delta) = 1e7 N/m
  // over the range of ice contacts
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const double E = std::pow(10.0, 7 + 4 * u(rng)), R = std::pow(10.0, -4 + 5 * u(rng)), d = R * std::pow(10.0, -8 + 7 * u(rng));
    const auto hk = HertzNormal<T>::make(T(E));
    r = hk.response(T(d), T(R));
    const double closed = 4.0 / 3.0 * E * std::sqrt(R) * std::pow(d, 1.5);
    CHECK(double(r.force) == Approx(closed).epsilon(16 * double(eps<T>)));
    // dF/d(delta) against a central difference in double (truncation (h/delta)^2 ~ 1e-8)
    const double step = d * 1e-4;
    const double fd = 4.0 / 3.0 * E * std::sqrt(R) * (std::pow(d + step, 1.5) - std::pow(d - step, 1.5)) / (2 * step);
    CHECK(double(r.stiffness) == Approx(fd).epsilon(1e-7 + 16 * double(eps<T>)));
    // energy = integral of F: Simpson on [0, delta] of t^1.5 is exact to ~1e-6 with 2000 panels
    const int n = 2000;
    double integral = 0;
    for (int i = 0; i <= n; ++i) {
      const double t = d * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      integral += w * 4.0 / 3.0 * E * std::sqrt(R) * std::pow(t, 1.5);
    }
    integral *= d / n / 3;
    CHECK(double(r.energy) == Approx(integral).epsilon(1e-6 + 16 * double(eps<T>)));
  }
}

TEMPLATE_TEST_CASE("pair geometry: effective radius, modulus, mass - the wall as a limit", "[hertz]", float, double) {
  using T = TestType;
  const T inf = std::numeric_limits<T>::infinity();
  CHECK(effective_radius(T(1), T(1)) == Approx(T(0.5)).epsilon(4 * eps<T>));
  CHECK(effective_radius(T(2), T(3)) == Approx(T(6) / T(5)).epsilon(4 * eps<T>));
  CHECK(effective_radius(T(0.3), inf) == T(0.3)); // sphere-wall
  CHECK(effective_radius(T(0), T(1)) == T(0));   // zero radius, no NaN
  CHECK(effective_radius(T(0), T(0)) == T(0));
  CHECK(effective_radius(T(0.3), T(1e30)) == Approx(T(0.3)).epsilon(4 * eps<T>)); // wall is the limit
  // same material: E* = E / (2 (1 - nu^2)); against a rigid wall E / (1 - nu^2)
  CHECK(effective_modulus(T(9e9), T(0.3), T(9e9), T(0.3)) == Approx(T(9e9) / (2 * T(0.91))).epsilon(8 * eps<T>));
  CHECK(effective_modulus(T(9e9), T(0.3), inf, T(0.3)) == Approx(T(9e9) / T(0.91)).epsilon(8 * eps<T>));
  CHECK(effective_mass(T(2), T(2)) == Approx(T(1)).epsilon(4 * eps<T>));
  CHECK(effective_mass(T(2), inf) == T(2));
  // sphere-wall Hertz = sphere-sphere with R2 -> inf
  const auto wall = HertzNormal<T>::from_materials(T(9e9), T(0.3), inf, T(0.25));
  CHECK(wall.effective_modulus() == Approx(T(9e9) / T(0.91)).epsilon(8 * eps<T>));
  CHECK(wall.response(T(1e-3), effective_radius(T(0.5), inf)).force ==
        Approx(wall.response(T(1e-3), effective_radius(T(0.5), T(1e20))).force).epsilon(8 * eps<T>));
  // Mindlin's ratio
  CHECK(mindlin_stiffness_ratio(T(0)) == T(1));
  CHECK(mindlin_stiffness_ratio(T(0.5)) == Approx(T(2) / T(3)).epsilon(4 * eps<T>));
}

TEMPLATE_TEST_CASE("line contact and the linear spring", "[hertz]", float, double) {
  using T = TestType;
  const auto line = HertzLineNormal<T>::make(T(5e9), T(1)); // floe thickness 1 m
  // F = pi/4 E* L delta, independent of the radius
  auto r = line.response(T(2e-4), T(5));
  CHECK(r.force == Approx(pi<T> / 4 * T(5e9) * T(2e-4)).epsilon(8 * eps<T>));
  CHECK(r.force == line.response(T(2e-4), T(0.01)).force);
  CHECK(r.stiffness == Approx(pi<T> / 4 * T(5e9)).epsilon(8 * eps<T>));
  CHECK(r.energy == Approx(r.force * T(2e-4) / 2).epsilon(8 * eps<T>));
  // the half-width it implies, b^2 = 4 F R / (pi L E*), equals the geometric sqrt(R delta)
  const T R = T(5), b2 = 4 * r.force * R / (pi<T> * T(1) * T(5e9));
  CHECK(b2 == Approx(R * T(2e-4)).epsilon(16 * eps<T>));
  const auto lin = LinearNormal<T>::make(T(3e7));
  r = lin.response(T(1e-3), T(0));
  CHECK(r.force == Approx(T(3e4)).epsilon(4 * eps<T>));
  CHECK(r.stiffness == T(3e7));
  CHECK(r.energy == Approx(T(15)).epsilon(4 * eps<T>));
}

TEMPLATE_TEST_CASE("normal models at zero and negative overlap, zero radius, NaN", "[hertz][extremes]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const auto h = HertzNormal<T>::make(T(1e9));
  const auto line = HertzLineNormal<T>::make(T(1e9), T(1));
  const auto lin = LinearNormal<T>::make(T(1e7));
  for (T d : {T(0), -T(0), T(-1e-3), -std::numeric_limits<T>::infinity(), nan}) {
    for (const auto& r : {h.response(d, T(0.5)), line.response(d, T(0.5)), lin.response(d, T(0.5))}) {
      CHECK(r.force == T(0));
      CHECK(r.stiffness == T(0));
      CHECK(r.energy == T(0));
      CHECK(r.status == Status::ok); // an open contact is a valid answer
    }
  }
  for (T R : {T(0), T(-1), nan}) {
    const auto r = h.response(T(1e-3), R);
    CHECK(r.status == Status::degenerate);
    CHECK(r.force == T(0));
  }
  // a tiny overlap stays finite and positive
  const auto tiny = h.response(std::numeric_limits<T>::min(), T(1));
  CHECK(std::isfinite(tiny.force));
  CHECK(tiny.force >= T(0));
}

TEMPLATE_TEST_CASE("bad normal-model parameters name themselves", "[hertz][errors]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  auto names = [](auto&& fn, const char* name) { test::require_parameter_error(fn, name); };
  names([&] { HertzNormal<T>::make(T(0)); }, "E_star");
  names([&] { HertzNormal<T>::make(inf); }, "E_star");
  // the physical range (core/range.hpp): a modulus of 1e286 Pa passed the old positivity check
  // and overflowed the force (a fuzzing finding, tests/fuzz/corpus/contact/regression-2)
  names([&] { HertzNormal<T>::make(T(1e30)); }, "E_star");
  names([&] { HertzNormal<T>::make(T(10)); }, "E_star");
  names([&] { HertzNormal<T>::from_materials(T(-1), T(0.3), T(1e9), T(0.3)); }, "E1");
  names([&] { HertzNormal<T>::from_materials(T(1e13), T(0.3), T(1e9), T(0.3)); }, "E1");
  names([&] { HertzNormal<T>::from_materials(T(1e9), T(0.3), nan, T(0.3)); }, "E2");
  names([&] { HertzNormal<T>::from_materials(T(1e9), T(0.3), T(1), T(0.3)); }, "E2");
  names([&] { HertzNormal<T>::from_materials(T(1e9), T(0.6), T(1e9), T(0.3)); }, "nu1");
  names([&] { HertzNormal<T>::from_materials(T(1e9), T(0.3), T(1e9), T(-1)); }, "nu2");
  CHECK(HertzNormal<T>::from_materials(T(1e9), T(0.3), inf, T(0.3)).effective_modulus() > T(1e9)); // a rigid wall
  names([&] { HertzLineNormal<T>::make(T(1e9), T(0)); }, "length");
  names([&] { HertzLineNormal<T>::make(nan, T(1)); }, "E_star");
  names([&] { LinearNormal<T>::make(T(-5)); }, "k_n");
  names([&] { LinearNormal<T>::make(T(1e25)); }, "k_n");
}

TEMPLATE_TEST_CASE("normal models refuse forces the scalar cannot hold", "[hertz][extremes]", float, double) {
  using T = TestType;
  // finite overlaps and radii far beyond any contact's: F = 4/3 E* sqrt(R delta) delta overflows,
  // so the response is zero with out_of_range, never an infinite force with ok
  const T big = std::numeric_limits<T>::max() / T(4);
  const auto h = HertzNormal<T>::make(T(1e9));
  const auto rh = h.response(big, big);
  CHECK(rh.status == Status::out_of_range);
  CHECK(rh.force == T(0));
  const auto rl = LinearNormal<T>::make(T(1e7)).response(big, T(1));
  CHECK(rl.status == Status::out_of_range);
  CHECK(rl.energy == T(0));
  const auto rline = HertzLineNormal<T>::make(T(1e9), T(1)).response(big, T(1));
  CHECK(rline.status == Status::out_of_range);
  // the largest overlap whose energy still fits is answered: sqrt(max / k) gives k delta^2 / 2 < max
  const T fits = std::sqrt(std::numeric_limits<T>::max() / T(1e7)) / T(2);
  CHECK(LinearNormal<T>::make(T(1e7)).response(fits, T(1)).status == Status::ok);
}
