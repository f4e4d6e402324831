// Fuzzing finding kept as a test (tests/fuzz/corpus/cohesive/regression-3): a shear strength of
// 1.76e264 Pa and a mixed-mode exponent XMU = -1.3e234 were accepted (both finite and of the right
// sign) and the update returned a non-finite traction with Status::ok. They are now refused where
// the law is built, by physical range (core/range.hpp, docs/conventions.md "Physical ranges").
#include "support.hpp"

#include <icefrac/cohesive/cohesive_law.hpp>
#include <icefrac/cohesive/tslc.hpp>

#include <type_traits>

using namespace icefrac;

TEMPLATE_TEST_CASE("cohesive: strengths, energies and mixed-mode exponents by physical range", "[cohesive][errors]", float,
                   double) {
  using T = TestType;
  const ExponentialTslc<T> curve(T(0.82), T(80)); // the finding had k = 360: too steep for float (below)
  using Law = CohesiveLaw<T, ExponentialTslc<T>, Mat186MixedMode<T>>;
  const CohesiveParameters<T> ok{T(9.7e6), T(5e6), T(2590), T(1812)};
  CHECK_NOTHROW(Law(ok, curve, Mat186MixedMode<T>(0, T(-1.5))));
  // the finding's strength (float cannot hold it: 1e38 there)
  const T huge = T(std::is_same_v<T, float> ? 1e38 : 1.76e264);
  test::require_parameter_error([&] { Law({T(9.7e6), huge, T(2590), T(1812)}, curve, Mat186MixedMode<T>(0, T(2))); }, "S");
  test::require_parameter_error([&] { Law({T(1e12), T(5e6), T(2590), T(1812)}, curve, Mat186MixedMode<T>(0, T(2))); }, "T");
  test::require_parameter_error([&] { Law({T(9.7e6), T(5e6), T(1e9), T(1812)}, curve, Mat186MixedMode<T>(0, T(2))); }, "G_I");
  test::require_parameter_error([&] { Law({T(9.7e6), T(5e6), T(2590), T(1e-9)}, curve, Mat186MixedMode<T>(0, T(2))); },
                                "G_II");
  // the finding's exponent; and the power law's and Benzeggagh-Kenane's own
  test::require_parameter_error([] { Mat186MixedMode<T>(0, T(-1.3e30)); }, "XMU");
  test::require_parameter_error([] { PowerLawMixedMode<T>(T(1e3)); }, "XMU");
  test::require_parameter_error([] { BenzeggaghKenane<T>(T(1e3)); }, "eta");
  // fuzzing finding (regression-5): a power-law exponent of 2.2e-16
  test::require_parameter_error([] { PowerLawMixedMode<T>(T(2.2e-16)); }, "XMU");
}

TEST_CASE("cohesive: an exponential curve whose exp(-k) underflows in float is refused", "[cohesive][errors]") {
  // fuzzing finding (tests/fuzz/corpus/cohesive/regression-4): k = 471 in float, where exp(-k) is 0
  // and the curve's area came out NaN; every update then returned NaN with Status::ok
  test::require_parameter_error([] { ExponentialTslc<float>(0.36f, 471.0f); }, "k");
  CHECK_NOTHROW(ExponentialTslc<double>(0.36, 471.0)); // exp(-471) = 1e-205 is a normal double
  const ExponentialTslc<float> steep(0.36f, 80.0f);     // the steepest float can hold: area finite
  CHECK(std::isfinite(steep.area()));
  CHECK(steep.area() > 0.36f / 2);
}

TEMPLATE_TEST_CASE("cohesive: a closing whose penalty traction overflows is refused, state kept", "[cohesive][extremes]", float,
                   double) {
  // fuzzing finding (regression-6): delta_3 = -2e306 m; the penalty (1 + STFSF) E_N delta_3 is -inf
  using T = TestType;
  const CohesiveLaw<T, BilinearTslc<T>> law({T(6.9e6), T(1e7), T(1662), T(8566)}, BilinearTslc<T>(T(0.001)));
  CohesiveState<T> s;
  s.lambda_max = T(0.5);
  const auto r = law.update(s, Vec3<T>(T(0), T(0), -std::numeric_limits<T>::max() / T(2)));
  CHECK(r.status == Status::out_of_range);
  CHECK(r.state.lambda_max == s.lambda_max);
  CHECK(r.traction == Vec3<T>::Zero());
  // a finite closing is answered: the penalty is linear, t_3 = (1 + STFSF) E_N delta_3
  const auto ok = law.update(s, Vec3<T>(T(0), T(0), T(-1e-6)));
  REQUIRE(ok.status == Status::ok);
  CHECK(ok.traction[2] == Approx(-law.compression_stiffness() * T(1e-6)).epsilon(4 * test::eps<T>));
}
