// Fuzzing finding kept as a test (tests/fuzz/corpus/cohesive/regression-1): separations near the
// smallest double. The direction of (delta_I, delta_II) was found by multiplying with 1/m, which
// overflows for a subnormal m; the traction then came back NaN with Status::ok.
#include "support.hpp"

#include <icefrac/cohesive/cohesive_law.hpp>
#include <icefrac/cohesive/tslc.hpp>

#include <limits>

using namespace icefrac;

TEMPLATE_TEST_CASE("cohesive: a subnormal separation gives the linear elastic traction, finite", "[cohesive][extremes]", float,
                   double) {
  using T = TestType;
  const CohesiveParameters<T> p{T(1e6), T(5e5), T(10), T(20)};
  const CohesiveLaw<T, BilinearTslc<T>> law(p, BilinearTslc<T>(T(0.1)));
  const T tiny = std::numeric_limits<T>::denorm_min();
  // pure modes: on the initial slope t = E_N d (mode I) or E_T d (mode II). The secant
  // t(lambda)/lambda is evaluated at a subnormal lambda_max, which keeps only the bits above
  // denorm_min (about 20 of float's 24 here): 1e-3 relative covers that, 4 min the products' rounding
  for (const Vec3<T>& d : {Vec3<T>(0, 0, T(64) * tiny), Vec3<T>(T(16) * tiny, 0, 0)}) {
    const auto r = law.update(CohesiveState<T>{}, d);
    REQUIRE(r.status == Status::ok);
    const T tN = law.normal_stiffness() * d[2], tT = law.shear_stiffness() * d[0];
    CHECK(std::abs(r.traction[2] - tN) <= T(1e-3) * std::abs(tN) + T(4) * std::numeric_limits<T>::min());
    CHECK(std::abs(r.traction[0] - tT) <= T(1e-3) * std::abs(tT) + T(4) * std::numeric_limits<T>::min());
    CHECK(r.state.lambda_max < T(1e-30));
  }
  // mixed mode: the law is linear below the onset, so the traction of a subnormal separation is
  // that of the same separation scaled into the normal range, scaled back (same 1e-3 budget)
  const Vec3<T> d(tiny, tiny, tiny);
  const T up = std::ldexp(T(1), std::numeric_limits<T>::digits + 8);
  const auto r = law.update(CohesiveState<T>{}, d);
  const auto ref = law.update(CohesiveState<T>{}, Vec3<T>(d * up));
  REQUIRE(r.status == Status::ok);
  REQUIRE(ref.status == Status::ok);
  for (int k = 0; k < 3; ++k)
    CHECK(std::abs(r.traction[k] * up - ref.traction[k]) <= T(1e-3) * std::abs(ref.traction[k]) + T(4) * std::numeric_limits<T>::min() * up);
}
