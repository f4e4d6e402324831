// Size-dependent tensile strength: hand-computed values, monotone growth as size shrinks, a
// finite d -> 0 limit, the minimum fragment size, a user's own law, and bad parameters.
#include "support.hpp"

#include <icefrac/fracture/size_effect.hpp>

#include <vector>

using namespace icefrac;
using icefrac::test::eps;

namespace {
template <class T> std::vector<T> log_sizes() { // 1e-12 m .. 1e6 m, and 0
  std::vector<T> d{T(0)};
  for (int k = -120; k <= 60; ++k) d.push_back(T(std::pow(10.0, k / 10.0)));
  return d;
}
template <class Law> void check_monotone_and_finite(const Law& law) {
  using T = typename Law::scalar_type;
  T previous = law.strength(T(0));
  CHECK(std::isfinite(previous));
  for (T d : log_sizes<T>()) {
    const T s = law.strength(d);
    CHECK(std::isfinite(s));
    CHECK(s > T(0));
    CHECK(s <= previous); // larger pieces are never stronger
    previous = s;
  }
}
/// A user's own law, to show what the concept asks for: a linear drop to a floor.
template <class T> struct LinearDrop {
  using scalar_type = T;
  T s0, slope, floor;
  T strength(T d) const noexcept { return std::max(floor, s0 - slope * (d > T(0) ? d : T(0))); }
};
} // namespace

static_assert(TensileSizeLaw<ConstantStrength<double>>);
static_assert(TensileSizeLaw<PowerLawStrength<float>>);
static_assert(TensileSizeLaw<BazantStrength<double>>);
static_assert(TensileSizeLaw<LinearDrop<double>>);
static_assert(!TensileSizeLaw<double>);

TEMPLATE_TEST_CASE("size laws by hand", "[size_effect]", float, double) {
  using T = TestType;
  const T tol = 8 * eps<T>;
  const auto c = ConstantStrength<T>::make(T(0.8e6));
  CHECK(c.strength(T(1e-3)) == T(0.8e6));
  CHECK(c.strength(T(1e3)) == T(0.8e6));
  // (0.25)^(-1/2) = 2; (4)^(-1/2) = 1/2
  const auto p = PowerLawStrength<T>::make(T(1e6), T(1), T(0.5), T(1e-3));
  CHECK(p.strength(T(0.25)) == Approx(T(2e6)).epsilon(tol));
  CHECK(p.strength(T(4)) == Approx(T(0.5e6)).epsilon(tol));
  CHECK(p.strength(T(1)) == Approx(T(1e6)).epsilon(tol));
  // below the cap the strength is held at (1e-3)^(-1/2) = 31.62...
  CHECK(p.cap_strength() == Approx(T(1e6) / std::sqrt(T(1e-3))).epsilon(tol));
  CHECK(p.strength(T(1e-9)) == p.cap_strength());
  CHECK(p.strength(T(0)) == p.cap_strength());
  CHECK(p.strength(T(-1)) == p.cap_strength());
  CHECK(p.strength(std::numeric_limits<T>::quiet_NaN()) == p.cap_strength());
  // m = 0 is the constant law
  CHECK(PowerLawStrength<T>::make(T(1e6), T(1), T(0), T(1e-3)).strength(T(123)) == T(1e6));
  // Bazant: d = 3 d_0 gives (1 + 3)^(-1/2) = 1/2; d = 0 gives sigma_ref
  const auto b = BazantStrength<T>::make(T(1e6), T(0.1));
  CHECK(b.strength(T(0.3)) == Approx(T(0.5e6)).epsilon(tol));
  CHECK(b.strength(T(0)) == T(1e6));
  CHECK(b.strength(T(-5)) == T(1e6));
  // large sizes: the asymptote sigma_ref sqrt(d_0 / d)
  CHECK(b.strength(T(1e5)) == Approx(T(1e6) * std::sqrt(T(0.1) / T(1e5))).epsilon(T(1e-5)));
}

TEMPLATE_TEST_CASE("strength grows as size shrinks and stays finite at d -> 0", "[size_effect]", float, double) {
  using T = TestType;
  check_monotone_and_finite(ConstantStrength<T>::make(T(0.8e6)));
  check_monotone_and_finite(PowerLawStrength<T>::make(T(0.8e6), T(1), T(0.25), T(1e-6)));
  // cap at 1 cm: 0.8 MPa (1e-2)^-2 = 8 GPa; the old 1 mm cap gave 800 GPa, above any solid's strength
  check_monotone_and_finite(PowerLawStrength<T>::make(T(0.8e6), T(1), T(2), T(1e-2)));
  check_monotone_and_finite(BazantStrength<T>::make(T(0.8e6), T(0.5)));
  check_monotone_and_finite(LinearDrop<T>{T(1e6), T(1e3), T(1e5)});
}

TEMPLATE_TEST_CASE("the minimum fragment size stops splitting", "[size_effect]", float, double) {
  using T = TestType;
  const auto s = SizeDependentStrength<BazantStrength<T>>::make(BazantStrength<T>::make(T(1e6), T(1)), T(0.5));
  auto r = s.evaluate(T(3));
  CHECK(r.may_split);
  CHECK(r.status == Status::ok);
  CHECK(r.tensile_strength == Approx(T(0.5e6)).epsilon(8 * eps<T>));
  r = s.evaluate(T(0.5)); // at d_min it may still split
  CHECK(r.may_split);
  r = s.evaluate(T(0.1));
  CHECK_FALSE(r.may_split);
  CHECK(r.tensile_strength == s.law().strength(T(0.5))); // held at d_min
  CHECK(s.evaluate(T(0)).may_split == false);
  for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
    r = s.evaluate(bad);
    CHECK(r.status == Status::non_finite_input);
    CHECK_FALSE(r.may_split);
    CHECK(std::isfinite(r.tensile_strength));
  }
  // d_min = 0: every element may split, the law's own cap keeps the strength finite
  const auto p = SizeDependentStrength<PowerLawStrength<T>>::make(PowerLawStrength<T>::make(T(1e6), T(1), T(1), T(1e-4)), T(0));
  CHECK(p.evaluate(T(0)).may_split);
  CHECK(p.evaluate(T(0)).tensile_strength == Approx(T(1e10)).epsilon(16 * eps<T>));
}

TEMPLATE_TEST_CASE("bad size-law parameters name themselves", "[size_effect][errors]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  auto names = [](auto&& fn, const char* name) { test::require_parameter_error(fn, name); };
  names([&] { ConstantStrength<T>::make(T(0)); }, "sigma_T");
  names([&] { ConstantStrength<T>::make(nan); }, "sigma_T");
  names([&] { PowerLawStrength<T>::make(T(-1), T(1), T(0.5), T(1e-3)); }, "sigma_ref");
  names([&] { PowerLawStrength<T>::make(T(1), T(0), T(0.5), T(1e-3)); }, "d_ref");
  names([&] { PowerLawStrength<T>::make(T(1), T(1), T(-0.5), T(1e-3)); }, "m");
  names([&] { PowerLawStrength<T>::make(T(1), T(1), nan, T(1e-3)); }, "m");
  names([&] { PowerLawStrength<T>::make(T(1), T(1), inf, T(1e-3)); }, "m");
  names([&] { PowerLawStrength<T>::make(T(1), T(1), T(0.5), T(0)); }, "d_cap");
  names([&] { PowerLawStrength<T>::make(T(1e6), T(1), T(40), T(1e-3)); }, "m"); // beyond [0, 10]
  // 1e6 (1e-9)^-10 = 1e96 Pa: past the strength range (and float's max) at the cap
  names([&] { PowerLawStrength<T>::make(T(1e6), T(1), T(10), T(1e-9)); }, "d_cap");
  names([&] { BazantStrength<T>::make(T(1), T(-1)); }, "d_0");
  names([&] { BazantStrength<T>::make(inf, T(1)); }, "sigma_ref");
  names([&] { SizeDependentStrength<ConstantStrength<T>>::make(ConstantStrength<T>::make(T(1)), T(-1)); }, "d_min");
  names([&] { SizeDependentStrength<ConstantStrength<T>>::make(ConstantStrength<T>::make(T(1)), nan); }, "d_min");
}
