// testing::check_cohesive_curve on every built-in traction-separation curve (bilinear,
// trapezoidal, exponential, tabulated), and on curves broken on purpose: a height, an initial
// slope, an area that are off by one percent, an onset that is not the first peak and a jump
// must each be caught.
#include "support.hpp"

#include <icefrac/cohesive/tslc.hpp>
#include <icefrac/testing/check_cohesive_curve.hpp>

#include <string>

namespace check_curve_test {
using namespace icefrac;

template <class C> void require_passes(const C& c) {
  const auto r = testing::check_cohesive_curve(c);
  INFO(r.text());
  CHECK(r.ok());
  CHECK(r.checks > 2000);               // the grid and the samples, each checked several ways
  CHECK(r.skipped < r.checks / 100 + 20); // kinks of a piecewise curve are few
}

/// C at 1.01 times its height: not normalised to its peak (CohesiveLaw refuses it).
template <class C> struct Taller : C {
  explicit Taller(const C& c) : C(c) {}
  using T = typename C::scalar_type;
  T value(T l) const noexcept { return T(1.01) * C::value(l); }
  T integral(T l) const noexcept { return T(1.01) * C::integral(l); }
  T area() const noexcept { return T(1.01) * C::area(); }
  T initial_slope() const noexcept { return T(1.01) * C::initial_slope(); }
};

/// C with t'(0) 1 percent off.
template <class C> struct WrongSlope : C {
  explicit WrongSlope(const C& c) : C(c) {}
  using T = typename C::scalar_type;
  T initial_slope() const noexcept { return T(1.01) * C::initial_slope(); }
};

/// C with A_TSLC 1 percent off (what seed 001 eq 8 divides the fracture energy by).
template <class C> struct WrongArea : C {
  explicit WrongArea(const C& c) : C(c) {}
  using T = typename C::scalar_type;
  T area() const noexcept { return T(1.01) * C::area(); }
};

/// A trapezoid that names the plateau's end as its onset: t = 1 there, but not first.
template <class T> struct LateOnset : TrapezoidalTslc<T> {
  LateOnset() : TrapezoidalTslc<T>(T(0.1), T(0.6)) {}
  T onset() const noexcept { return T(0.6); }
};

/// A bilinear curve whose tail drops to zero at lambda = 0.9 (its integral still the smooth one).
template <class T> struct CutTail : BilinearTslc<T> {
  explicit CutTail(const BilinearTslc<T>& c) : BilinearTslc<T>(c) {}
  T value(T l) const noexcept { return l >= T(0.9) ? T(0) : BilinearTslc<T>::value(l); }
};

bool mentions(const testing::CheckReport& r, const std::string& what) {
  for (const auto& f : r.failures)
    if (f.find(what) != std::string::npos) return true;
  return false;
}

TEMPLATE_TEST_CASE("every built-in traction-separation curve passes check_cohesive_curve", "[cohesive][testing]", float, double) {
  using T = TestType;
  require_passes(BilinearTslc<T>(T(0.2)));
  require_passes(BilinearTslc<T>(T(0.005)));
  require_passes(TrapezoidalTslc<T>(T(0.1), T(0.6)));
  require_passes(TrapezoidalTslc<T>(T(0.3), T(0.3))); // no plateau
  require_passes(ExponentialTslc<T>(T(0.1), T(5)));
  require_passes(ExponentialTslc<T>(T(0.2), T(0.01))); // nearly bilinear: the series branch
  require_passes(ExponentialTslc<T>::with_area(T(0.05), T(0.2)));
  require_passes(TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(0.26827))); // seed 001 Table 9
  require_passes(TabulatedTslc<T>({T(0), T(0.1), T(0.3), T(0.5), T(1)}, {T(0), T(1), T(1), T(0.4), T(0)}));
}

TEMPLATE_TEST_CASE("check_cohesive_curve catches a wrong height, slope, area, onset or a jump", "[cohesive][testing]", float, double) {
  using T = TestType;
  const BilinearTslc<T> bilinear(T(0.2));
  const auto h = testing::check_cohesive_curve(Taller(bilinear));
  CHECK_FALSE(h.ok());
  CHECK(mentions(h, "t(onset()) against 1 (the curve is normalised to its peak)"));
  CHECK(mentions(h, "t not in [0, 1]"));
  const auto s = testing::check_cohesive_curve(WrongSlope(ExponentialTslc<T>(T(0.1), T(5))));
  CHECK_FALSE(s.ok());
  CHECK(mentions(s, "initial_slope() against differences at 0"));
  const auto a = testing::check_cohesive_curve(WrongArea(TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(0.26827))));
  CHECK_FALSE(a.ok());
  CHECK(mentions(a, "integral(1) against area()"));
  CHECK(mentions(a, "area() against quadrature of value() over [0, 1]"));
  const auto o = testing::check_cohesive_curve(LateOnset<T>());
  CHECK_FALSE(o.ok());
  CHECK(mentions(o, "t reaches 1 before onset() (the first lambda with t = 1)"));
  const auto j = testing::check_cohesive_curve(CutTail<T>(bilinear));
  CHECK_FALSE(j.ok());
  CHECK(mentions(j, "t not continuous"));
  CHECK(mentions(j, "integral() against quadrature of value()"));
  CHECK(j.text().find("failed") != std::string::npos);
}

} // namespace check_curve_test
