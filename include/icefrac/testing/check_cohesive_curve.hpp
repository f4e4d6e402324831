#pragma once
// A traction-separation curve checked against its own contract (TractionSeparation,
// cohesive/tslc.hpp) in one call, with no test framework: check_cohesive_curve(c) returns a
// report (testing/check_report.hpp) whose failures any framework can assert on.
//
// On a grid over [0, 1] (finer below the onset) and at random lambda it checks
//   - the normalisation: t(onset()) = 1 to 16 eps (what CohesiveLaw requires when it is built),
//     t < 1 before the onset (the first lambda with t = 1; from cbrt(eps) onset before it, so
//     that a smooth peak's rounding to 1 counts as the peak), 0 <= t <= 1 everywhere;
//   - the ends: t(0) = 0; t = 0 at lambda = 1 and beyond; lambda < 0 counts as 0 (t and
//     integral 0), lambda > 1 as 1 (integral = area);
//   - continuity: every grid cell is bisected towards its largest change down to the spacing of
//     the scalar type, where a continuous curve changes by no more than the tolerance;
//   - initial_slope() against one-sided differences t(h)/h and t(2h)/(2h) at 0 (Richardson);
//   - integral' = value: central differences of integral() at random lambda (skipped at a kink);
//   - area() = integral(1), and integral() and area() against adaptive Gauss quadrature of
//     value() (in double, or the wider type);
//   - the secant t/lambda never increases and starts at most at initial_slope(): the cohesive
//     law unloads along it, and a rising secant would give back more energy than was put in;
//   - dissipation_between(a, b), where the curve has it, against D(b) - D(a) with
//     D = integral - lambda t / 2, and >= 0;
//   - finite value and integral at extreme lambda (tiny, huge, infinite, either sign).
// The contract does not ask t to fall monotonically after the onset (a tabulated curve may rise
// again below its secant), so that is not checked.
// Tolerances: 64 eps^(2/3), the rounding error of a difference at h = cbrt(eps) (t is of order 1);
// exact relations of the contract (t(onset) = 1, area() = integral(1), the ends) to 16 eps.
#include "icefrac/cohesive/tslc.hpp"
#include "icefrac/testing/check_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

namespace icefrac::testing {

struct CurveCheckOptions {
  int grid = 1000;        ///< grid cells on [0, 1] (and a tenth of that below the onset)
  int samples = 200;      ///< random lambda for the derivative and dissipation checks
  std::uint64_t seed = 1; ///< of the generator: a run is reproducible
  double tolerance = 64;  ///< the tolerance is this times eps^(2/3)
};

namespace detail {

/// Adaptive Gauss-Legendre (5 points) of f over [a, b]: a panel is split until its two halves
/// agree with it to tol per unit length, or the split reaches the spacing of the numbers (a
/// kink, a jump).
template <class W, class F> W adaptive_gauss(F&& f, W a, W b, W tol, int depth = 0) {
  auto gauss = [&](W lo, W hi) {
    static constexpr double x[5] = {0.0, 0.5384693101056830910, -0.5384693101056830910, 0.9061798459386639928,
                                    -0.9061798459386639928};
    static constexpr double w[5] = {0.5688888888888888889, 0.4786286704993664680, 0.4786286704993664680,
                                    0.2369268850561890875, 0.2369268850561890875};
    const W c = (lo + hi) / 2, r = (hi - lo) / 2;
    W s = 0;
    for (int i = 0; i < 5; ++i) s += W(w[i]) * W(f(c + r * W(x[i])));
    return s * r;
  };
  const W m = (a + b) / 2, whole = gauss(a, b), halves = gauss(a, m) + gauss(m, b);
  if (std::abs(halves - whole) <= tol * (b - a) || depth >= 60 || !(m > a && m < b)) return halves;
  return adaptive_gauss(f, a, m, tol, depth + 1) + adaptive_gauss(f, m, b, tol, depth + 1);
}

} // namespace detail

/// Checks c against the TractionSeparation contract (and dissipation_between where c has it).
template <TractionSeparation C> CheckReport check_cohesive_curve(const C& curve, CurveCheckOptions opt = {}) {
  using T = typename C::scalar_type;
  using W = std::conditional_t<(sizeof(T) > sizeof(double)), T, double>; // the quadrature's type
  constexpr T eps = std::numeric_limits<T>::epsilon();
  const T exact = T(16) * eps;
  CheckReport report;
  detail::Checker<T> c(report, T(1), opt.tolerance);
  const T tol = c.tol();
  std::mt19937_64 gen(opt.seed);
  std::uniform_real_distribution<double> u(0, 1);
  auto t = [&](T l) { return T(curve.value(l)); };
  auto I = [&](T l) { return T(curve.integral(l)); };
  auto at = [](T l) { return "lambda = " + detail::describe(l); };

  // the numbers the curve states about itself
  const T onset = T(curve.onset()), area = T(curve.area()), slope = T(curve.initial_slope());
  const std::string self = "the curve";
  c.require(std::isfinite(onset) && onset > T(0) && onset < T(1), "onset() not in (0, 1)", self);
  c.require(std::isfinite(area) && area > T(0) && area < T(1), "area() not in (0, 1)", self);
  c.require(std::isfinite(slope) && slope > T(0), "initial_slope() not positive and finite", self);
  const bool usable = std::isfinite(onset) && onset > T(0) && onset < T(1);
  const T l1 = usable ? onset : T(0.5); // where the onset is not usable, its failure is reported above

  // the normalisation and the ends
  c.within(t(l1), T(1), exact, "t(onset()) against 1 (the curve is normalised to its peak)", at(l1));
  c.within(t(T(0)), T(0), exact, "t(0) against 0", at(T(0)));
  c.within(I(T(0)), T(0), exact, "integral(0) against 0", at(T(0)));
  c.within(I(T(1)), area, exact * area, "integral(1) against area()", at(T(1)));
  for (const T l : {T(1), T(1) + eps, T(1.5), T(2), T(1e3), std::numeric_limits<T>::max(), std::numeric_limits<T>::infinity()}) {
    c.within(t(l), T(0), exact, "t not 0 at or beyond lambda = 1 (final separation)", at(l));
    c.within(I(l), area, exact * area, "integral beyond lambda = 1 against area()", at(l));
  }
  for (const T l : {-std::numeric_limits<T>::denorm_min(), -eps, T(-0.5), T(-1e3), -std::numeric_limits<T>::max(),
                    -std::numeric_limits<T>::infinity()}) {
    c.within(t(l), T(0), exact, "t not 0 below lambda = 0", at(l));
    c.within(I(l), T(0), exact, "integral not 0 below lambda = 0", at(l));
  }

  // the grid: uniform on [0, 1], and a tenth as many points below the onset (it may be small)
  std::vector<T> grid;
  for (int i = 0; i <= opt.grid; ++i) grid.push_back(T(i) / T(opt.grid));
  const int below = std::max(10, opt.grid / 10);
  for (int i = 1; i < below; ++i) grid.push_back(l1 * T(i) / T(below));
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  T secant_before = slope; // the secant starts at t'(0)
  W quad = 0;              // quadrature of t from 0 to the grid point
  const W qtol = W(1e-3) * W(tol); // far below the tolerance the quadrature is compared with
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const T l = grid[i], v = t(l);
    c.require(std::isfinite(v) && v >= T(0) && v <= T(1) + exact, "t not in [0, 1]", at(l));
    // a smooth peak is 1 - O(d^2) at a distance d before it: at d >= cbrt(eps) onset that is
    // still below 1 in the scalar type
    if (l < l1 * (T(1) - std::cbrt(eps))) c.require(v < T(1), "t reaches 1 before onset() (the first lambda with t = 1)", at(l));
    if (l > T(0)) {
      const T secant = v / l;
      c.require(secant <= secant_before * (T(1) + exact) + exact, "secant t/lambda increases (or exceeds initial_slope())", at(l));
      secant_before = secant;
    }
    if (i > 0) {
      const T a = grid[i - 1];
      quad += detail::adaptive_gauss([&](W x) { return t(T(x)); }, W(a), W(l), qtol);
      c.near(I(l), T(quad), T(1), "integral() against quadrature of value()", at(l));
      // continuity: follow the largest change of the cell down to the spacing of T, where a
      // continuous curve of slope s moves by s ulp, far below the tolerance for any real curve
      T lo = a, hi = l;
      while (true) {
        const T m = lo + (hi - lo) / T(2);
        if (!(m > lo && m < hi)) break;
        if (std::abs(t(m) - t(lo)) >= std::abs(t(hi) - t(m))) hi = m;
        else lo = m;
      }
      c.near(t(hi), t(lo), T(1), "t not continuous (a jump between neighbouring numbers)", at(lo));
    }
  }
  c.near(area, T(quad), T(1), "area() against quadrature of value() over [0, 1]", self);

  // initial_slope: t(0) = 0, so d(h) = t(h)/h = t'(0) + t''(0) h/2 + ...; R(h) = 2 d(h) - d(2h)
  // cancels the h term, and R(h) and R(2h) disagree to O(h^2) unless there is a kink within 4h.
  // h = cbrt(eps) onset/4 keeps the points on the rise; t(0) = 0 exactly, so no cancellation.
  {
    const T h = std::cbrt(eps) * l1 / T(4);
    auto d = [&](T x) { return t(x) / x; };
    const T R1 = T(2) * d(h) - d(T(2) * h), R2 = T(2) * d(T(2) * h) - d(T(4) * h);
    if (std::abs(R1 - R2) <= tol * std::max(std::abs(R1), T(1))) {
      c.near(slope, R1, std::max(slope, T(1)), "initial_slope() against differences at 0", at(T(0)));
    } else {
      c.skip();
    }
  }

  // integral' = value, and the dissipation between two lambda, at random lambda
  const T h = c.step(T(1));
  for (int n = 0; n < opt.samples; ++n) {
    const T l = T(2) * h + (T(1) - T(4) * h) * T(u(gen));
    const Eigen::Matrix<T, 1, 1> x(l);
    Eigen::Matrix<T, 1, 1> d;
    if (c.differences(x, [&](const Eigen::Matrix<T, 1, 1>& y) { return Eigen::Matrix<T, 1, 1>(I(y[0])); }, d, T(1), T(1))) {
      c.near(d[0], t(l), T(1), "value() against central differences of integral()", at(l));
    } else {
      c.skip();
    }
    if constexpr (HasDissipationBetween<C>) {
      T a = T(u(gen)), b = T(u(gen));
      if (a > b) std::swap(a, b);
      auto D = [&](T y) { return I(y) - y * t(y) / T(2); };
      const T got = T(curve.dissipation_between(a, b));
      const std::string where = at(a) + " to " + detail::describe(b);
      c.require(got >= T(0), "dissipation_between(a, b) negative", where);
      c.near(got, D(b) - D(a), area, "dissipation_between(a, b) against D(b) - D(a), D = integral - lambda t / 2", where);
    }
  }

  // finite at the extremes of the scalar type
  using lim = std::numeric_limits<T>;
  for (const T m : {lim::denorm_min(), lim::min(), std::sqrt(lim::min()), std::sqrt(lim::max()), lim::max(), lim::infinity()})
    for (const T l : {m, -m}) c.require(std::isfinite(t(l)) && std::isfinite(I(l)), "value() or integral() not finite", at(l));
  for (const T l : {l1 * (T(1) - eps), l1 * (T(1) + eps), T(1) - eps / T(2)})
    c.require(std::isfinite(t(l)) && std::isfinite(I(l)), "value() or integral() not finite", at(l));
  return report;
}

} // namespace icefrac::testing
