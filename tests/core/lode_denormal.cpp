// Fuzzing finding kept as a test (issue 18): a deviator made only of denormals (tiny shears on no
// mean stress). Scaling it by 1/(largest entry) overflowed 1/scale to inf, so J2 and J3 of the
// scaled deviator came out inf and NaN and the Lode angle NaN, outside [-pi/6, pi/6]. The entries
// are now divided by the scale when its reciprocal would overflow.
#include "support.hpp"

#include <icefrac/core/invariants.hpp>

#include <limits>

using namespace icefrac;

TEMPLATE_TEST_CASE("Lode angle and invariants of a deviator of denormals", "[core][extremes]", float, double) {
  using T = TestType;
  const T d = std::numeric_limits<T>::denorm_min();
  const T pi6 = std::acos(T(-1)) / T(6);
  SECTION("pure shear: theta = 0") {
    Sym6<T> m = Sym6<T>::Zero();
    m[5] = T(4) * d;
    const T theta = lode_angle(m);
    REQUIRE(std::isfinite(theta));
    // sin 3 theta = 0 exactly for a pure shear: J3 = 0 in any scaling
    CHECK(theta == T(0));
    CHECK(principal_values(m).allFinite());
  }
  SECTION("uniaxial tension of a denormal: theta = -pi/6 (triaxial extension)") {
    Sym6<T> m = Sym6<T>::Zero();
    m[0] = T(3) * d;
    const T theta = lode_angle(m);
    REQUIRE(std::isfinite(theta));
    // the deviator (2d, -d, -d) is exact in denormals; asin's infinite slope at the corner turns
    // an eps in sin 3 theta into sqrt(eps) in theta: 3e-4 in float
    CHECK(std::abs(theta + pi6) <= T(1e-3));
    CHECK(std::abs(theta) <= pi6 * (T(1) + T(4) * test::eps<T>));
    const Invariants<T> inv = invariants(m);
    CHECK(std::isfinite(inv.lode));
  }
}
