// Normalized traction-separation curves: shape, exact areas, running integrals, validation.
#include "support.hpp"

#include <icefrac/cohesive/tslc.hpp>

#include <vector>

using namespace icefrac;
using icefrac::test::eps;

namespace {

/// Composite Simpson's rule on n (even) panels: an independent check of integral().
template <class T, class F> double simpson(const F& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = double(f(T(a))) + double(f(T(b)));
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * double(f(T(a + i * h)));
  return s * h / 3.0;
}

/// Shape properties every curve must have: t(0) = 0, t(1) = 0, peak exactly 1 at the onset,
/// t >= 0 and <= 1, clamped outside [0, 1], integral' = t, non-increasing secant.
/// `kinks` are the lambdas where t' jumps (the central difference is skipped near them) and
/// `curvature` bounds |t''| elsewhere (0 for piecewise-linear curves).
template <class T, class C> void check_shape(const C& c, std::vector<T> kinks, double curvature = 0) {
  CHECK(c.value(T(0)) == T(0));
  CHECK(c.value(T(1)) == Approx(0).margin(4 * eps<T>));
  CHECK(c.value(c.onset()) == Approx(1).epsilon(8 * eps<T>));
  CHECK(c.value(T(-0.5)) == T(0));
  CHECK(c.value(T(3)) == c.value(T(1)));
  CHECK(c.integral(T(2)) == c.area());
  CHECK(c.integral(T(1)) == Approx(c.area()).epsilon(4 * eps<T>));
  CHECK(c.initial_slope() == Approx(c.value(c.onset() / 1000) / (c.onset() / 1000)).epsilon(64 * eps<T>));
  kinks.push_back(c.onset());
  T prev_secant = c.initial_slope();
  bool shape_ok = true, secant_ok = true, derivative_ok = true;
  // central difference of the running integral: truncation h^2 |t''| / 6, rounding ~ eps / h
  const double h = std::is_same_v<T, float> ? 1e-3 : 1e-5;
  const double fd_tol = 8 * double(eps<T>) / h + h * h * curvature / 6 + 8 * double(eps<T>);
  for (int i = 1; i < 2000; ++i) {
    const T x = T(i) / T(2000);
    const T t = c.value(x);
    shape_ok = shape_ok && t >= T(0) && t <= T(1) + 4 * eps<T>;
    const T secant = t / x;
    secant_ok = secant_ok && secant <= prev_secant * (1 + 64 * eps<T>);
    prev_secant = secant;
    bool near_kink = double(x) - h <= 0 || double(x) + h >= 1;
    for (T k : kinks) near_kink = near_kink || std::abs(double(x) - double(k)) < 2 * h;
    if (!near_kink) {
      const double fd = (double(c.integral(T(double(x) + h))) - double(c.integral(T(double(x) - h)))) / (2 * h);
      if (std::abs(fd - double(t)) > fd_tol) derivative_ok = false;
    }
  }
  CHECK(shape_ok);
  CHECK(secant_ok);
  CHECK(derivative_ok);
}

} // namespace

TEMPLATE_TEST_CASE("bilinear curve: area 1/2, peak at lambda_1", "[cohesive][tslc]", float, double) {
  using T = TestType;
  for (T l1 : {T(0.001), T(0.005), T(0.2), T(0.5), T(0.9)}) {
    const BilinearTslc<T> c(l1);
    check_shape<T>(c, {});
    CHECK(c.area() == T(0.5));
    // Simpson is exact on each linear piece if a node sits on the kink: split at lambda_1
    const double num = simpson<T>([&](T x) { return c.value(x); }, 0.0, double(l1), 2) +
                       simpson<T>([&](T x) { return c.value(x); }, double(l1), 1.0, 2);
    CHECK(num == Approx(0.5).epsilon(8 * eps<T>));
    CHECK(c.value(l1 + (1 - l1) / 2) == Approx(0.5).epsilon(8 * eps<T>));
  }
}

TEMPLATE_TEST_CASE("trapezoidal curve: area (1 + lambda_2 - lambda_1)/2", "[cohesive][tslc]", float, double) {
  using T = TestType;
  for (auto [l1, l2] : {std::pair{T(0.005), T(0.005)}, std::pair{T(0.01), T(0.6)}, std::pair{T(0.3), T(0.7)}}) {
    const TrapezoidalTslc<T> c(l1, l2);
    check_shape<T>(c, {l2});
    CHECK(c.area() == Approx((1 + l2 - l1) / 2).epsilon(4 * eps<T>));
    CHECK(c.value((l1 + l2) / 2) == T(1));
    CHECK(c.integral(l2) == Approx(l1 / 2 + (l2 - l1)).epsilon(8 * eps<T>));
    // lambda_2 = lambda_1 is the bilinear curve
    if (l1 == l2) {
      const BilinearTslc<T> b(l1);
      for (T x : {T(0.001), T(0.1), T(0.5), T(0.99)}) CHECK(c.value(x) == Approx(b.value(x)).epsilon(4 * eps<T>));
    }
  }
}

TEMPLATE_TEST_CASE("exponential-type curve: closed-form area equals the quadrature, small k is bilinear",
                   "[cohesive][tslc]", float, double) {
  using T = TestType;
  for (T l1 : {T(0.005), T(0.1)})
    for (T k : {T(1e-4), T(1), T(5), T(30)}) {
      const ExponentialTslc<T> c(l1, k);
      const double kk = double(k), curv = kk * kk / ((1 - double(l1)) * (1 - double(l1)) * -std::expm1(-kk));
      check_shape<T>(c, {}, curv);
      // Simpson on the smooth softening branch: error ~ k^4 h^4 / 180; 4000 panels
      const double num = simpson<T>([&](T x) { return c.value(x); }, 0.0, double(l1), 2) +
                         simpson<T>([&](T x) { return c.value(x); }, double(l1), 1.0, 4000);
      const T tol = std::is_same_v<T, float> ? T(2e-6) : T(1e-10);
      CHECK(double(c.area()) == Approx(num).epsilon(tol));
      // the printed closed form cancels like eps/k for small k: evaluate it in long double
      const long double K = k, ek = std::exp(-K), q = -std::expm1(-K);
      const long double closed = (long double)l1 / 2 + (1 - (long double)l1) * ((q / K) - ek) / q;
      CHECK(double(c.area()) == Approx(double(closed)).epsilon(64 * eps<T>));
    }
  // k -> 0: (exp(-ks) - exp(-k))/(1 - exp(-k)) -> 1 - s, the linear softening, error O(k)
  const ExponentialTslc<T> e(T(0.05), T(1e-4));
  const BilinearTslc<T> b(T(0.05));
  CHECK(e.area() == Approx(b.area()).epsilon(1e-4));
  CHECK(e.value(T(0.5)) == Approx(b.value(T(0.5))).epsilon(1e-4));
  // a large k puts most of the softening area near the peak: the area falls towards lambda_1/2
  CHECK(ExponentialTslc<T>(T(0.05), T(30)).area() < ExponentialTslc<T>(T(0.05), T(5)).area());
  CHECK(ExponentialTslc<T>(T(0.05), T(5)).area() < b.area());
}

TEMPLATE_TEST_CASE("tabulated curve: interpolation, exact area, agreement with the analytic shapes",
                   "[cohesive][tslc]", float, double) {
  using T = TestType;
  // the trapezoid as a table
  const TabulatedTslc<T> tab({T(0), T(0.01), T(0.6), T(1)}, {T(0), T(1), T(1), T(0)});
  const TrapezoidalTslc<T> trap(T(0.01), T(0.6));
  check_shape<T>(tab, std::vector<T>(tab.lambdas().begin(), tab.lambdas().end()));
  CHECK(tab.area() == Approx(trap.area()).epsilon(4 * eps<T>));
  CHECK(tab.onset() == T(0.01));
  CHECK(tab.size() == 4u);
  for (int i = 0; i <= 1000; ++i) {
    const T x = T(i) / T(1000);
    CHECK(tab.value(x) == Approx(trap.value(x)).margin(8 * eps<T>));
    CHECK(tab.integral(x) == Approx(trap.integral(x)).margin(8 * eps<T>));
  }
  // a long-tailed curve with a pre-peak knee: area by hand, trapezoid rule over the points
  const TabulatedTslc<T> tail({T(0), T(0.002), T(0.005), T(0.1), T(0.4), T(1)}, {T(0), T(0.6), T(1), T(0.5), T(0.15), T(0)});
  check_shape<T>(tail, std::vector<T>(tail.lambdas().begin(), tail.lambdas().end()));
  const double area = 0.002 * 0.6 / 2 + 0.003 * 1.6 / 2 + 0.095 * 1.5 / 2 + 0.3 * 0.65 / 2 + 0.6 * 0.15 / 2;
  CHECK(double(tail.area()) == Approx(area).epsilon(16 * eps<T>));
  CHECK(tail.onset() == T(0.005));
  CHECK(tail.value(T(0.25)) == Approx(0.325).epsilon(16 * eps<T>));
  // the exponential curve sampled at many points converges to its own area, O(h^2)
  const ExponentialTslc<T> e(T(0.02), T(4));
  std::vector<T> xs{T(0)}, ys{T(0)};
  for (int i = 0; i <= 200; ++i) {
    const T x = T(0.02) + T(0.98) * T(i) / T(200);
    xs.push_back(i == 200 ? T(1) : x);
    ys.push_back(i == 200 ? T(0) : e.value(x));
  }
  const TabulatedTslc<T> sampled(xs, ys);
  // trapezoid error (b-a) h^2 max|t''| / 12 with t'' <= k^2/(1-l1)^2/(1-e^-k): ~ 4e-5
  CHECK(sampled.area() == Approx(e.area()).epsilon(1e-4));
  // a peak within 1e-6 of 1 is rescaled to exactly 1
  const TabulatedTslc<T> near({T(0), T(0.1), T(1)}, {T(0), T(1) - T(5e-7), T(0)});
  CHECK(near.value(T(0.1)) == T(1));
}

TEMPLATE_TEST_CASE("invalid curves are rejected naming the parameter or the point", "[cohesive][tslc]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  auto name_of = [](auto&& make) { return test::parameter_named_by(make); };
  CHECK(name_of([] { BilinearTslc<T>(T(0)); }) == "lambda_1");
  CHECK(name_of([] { BilinearTslc<T>(T(1)); }) == "lambda_1");
  CHECK(name_of([&] { BilinearTslc<T>{nan}; }) == "lambda_1");
  CHECK(name_of([] { TrapezoidalTslc<T>(T(0.5), T(0.4)); }) == "lambda_2");
  CHECK(name_of([] { TrapezoidalTslc<T>(T(0.1), T(1)); }) == "lambda_2");
  CHECK(name_of([] { ExponentialTslc<T>(T(0.1), T(0)); }) == "k");
  CHECK(name_of([] { ExponentialTslc<T>(T(0.1), T(-1)); }) == "k");
  CHECK(name_of([] { ExponentialTslc<T>(T(1.5), T(2)); }) == "lambda_1");
  using L = std::initializer_list<T>;
  auto tab = [&](L x, L t) { return name_of([&] { TabulatedTslc<T>(x, t); }); };
  CHECK(tab({0, 0.1, 1}, {0, 1, 0}) == "no error");
  CHECK(tab({0.01, 0.1, 1}, {0, 1, 0}) == "lambda[0]");                 // does not start at 0
  CHECK(tab({0, 0.1, 1}, {0.1, 1, 0}) == "t[0]");                       // does not start at t = 0
  CHECK(tab({0, 0.1, 0.9}, {0, 1, 0}) == "lambda[2]");                  // does not end at 1
  CHECK(tab({0, 0.1, 1}, {0, 1, 0.2}) == "t[2]");                       // does not end at t = 0
  CHECK(tab({0, 0.1, 0.5, 1}, {0, 1, -0.1, 0}) == "t[2]");              // negative
  CHECK(tab({0, 0.3, 0.2, 1}, {0, 1, 0.5, 0}) == "lambda[2]");          // lambda not increasing
  CHECK(tab({0, 0.3, 0.3, 1}, {0, 1, 0.5, 0}) == "lambda[2]");          // repeated lambda
  CHECK(tab({0, 0.1, 0.5, 1}, {0, 0.8, 0.4, 0}) == "t[1]");             // peak is not 1
  CHECK(tab({0, 0.1, 0.5, 1}, {0, 1, 1.2, 0}) == "t[2]");               // peak above 1
  CHECK(tab({0, 0.1, 0.2, 1}, {0, 0.1, 1, 0}) == "t[2]");               // secant stiffens
  CHECK(tab({0, 1}, {0, 0}) == "lambda.size()");                        // too few points
  CHECK(tab({0, 0.5, 1}, {0, 1}) == "t.size()");                        // sizes differ
  CHECK(tab({0, nan, 1}, {0, 1, 0}) == "lambda[1]");                    // NaN
  CHECK(tab({0, 0.5, 1}, {0, nan, 0}) == "t[1]");
  // the message names the point, its value and the valid range
  try {
    TabulatedTslc<T>({T(0), T(0.1), T(0.5), T(1)}, {T(0), T(1), T(-0.25), T(0)});
    FAIL("expected ParameterError");
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    CHECK(what.find("t[2]") != std::string::npos);
    CHECK(what.find("-0.25") != std::string::npos);
  }
}

TEMPLATE_TEST_CASE("dissipation between two lambdas: D(b) - D(a), zero on the rise, adds up to the area",
                   "[cohesive][tslc][energy]", float, double) {
  using T = TestType;
  auto check_curve = [](const auto& c, const char* name) {
    INFO(name);
    // D(l) = int_0^l t - l t(l)/2 by its definition, in double from the curve's own value/integral
    auto D = [&](double l) { return double(c.integral(T(l))) - l * double(c.value(T(l))) / 2; };
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 300; ++i) {
      double a = u(rng), b = u(rng);
      if (a > b) std::swap(a, b);
      const double got = double(c.dissipation_between(T(a), T(b)));
      // the difference D(b) - D(a) rounds like eps * D(1); the piecewise form does not
      CHECK(got == Approx(D(b) - D(a)).margin(64 * double(eps<T>)));
      const double m = 0.5 * (a + b);
      CHECK(got == Approx(double(c.dissipation_between(T(a), T(m))) + double(c.dissipation_between(T(m), T(b))))
                       .margin(16 * double(eps<T>)));
      CHECK(got >= 0);
    }
    CHECK(double(c.dissipation_between(T(0), T(1))) == Approx(double(c.area())).epsilon(64 * eps<T>));
    CHECK(c.dissipation_between(T(0.4), T(0.2)) == T(0)); // empty interval
  };
  check_curve(BilinearTslc<T>(T(0.05)), "bilinear");
  check_curve(TrapezoidalTslc<T>(T(0.05), T(0.5)), "trapezoidal");
  check_curve(ExponentialTslc<T>(T(0.05), T(3)), "exponential");
  check_curve(TabulatedTslc<T>({T(0), T(0.002), T(0.005), T(0.1), T(0.4), T(1)}, {T(0), T(0.6), T(1), T(0.5), T(0.15), T(0)}),
              "tabulated");
  // exactly zero on a linear rise through the origin
  CHECK(BilinearTslc<T>(T(0.3)).dissipation_between(T(0.01), T(0.29)) == T(0));
  CHECK(TabulatedTslc<T>({T(0), T(0.3), T(1)}, {T(0), T(1), T(0)}).dissipation_between(T(0.01), T(0.29)) == T(0));
  CHECK(ExponentialTslc<T>(T(0.3), T(2)).dissipation_between(T(0.01), T(0.29)) == T(0));
}

TEMPLATE_TEST_CASE("curves of a given area: knee_with_area and ExponentialTslc::with_area", "[tslc][area]", float, double) {
  using T = TestType;
  for (double A : {0.06, 0.26827, 0.4}) {
    // closed form q = (2A - lambda_2)/(1 - lambda_1): the area of the polyline is A to rounding
    const auto knee = TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(A));
    CHECK(knee.area() == Approx(T(A)).epsilon(16 * eps<T>));
    CHECK(knee.onset() == T(0.005));
    // bisection in double to its last bit; float loses only the rounding of k
    const auto expo = ExponentialTslc<T>::with_area(T(0.005), T(A));
    CHECK(expo.area() == Approx(T(A)).epsilon(256 * eps<T>));
  }
  test::require_parameter_error([] { TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(0.01)); }, "A_TSLC");
  test::require_parameter_error([] { ExponentialTslc<T>::with_area(T(0.005), T(0.6)); }, "A_TSLC");
}

TEMPLATE_TEST_CASE("a tabulated curve in series with an elastic bulk: points stretched by t bulk, the area kept",
                   "[tslc][area]", float, double) {
  using T = TestType;
  const auto knee = TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(0.26827));
  for (double b : {0.0, 0.0133, 0.107}) {
    const T bulk = T(b);
    const auto s = knee.in_series_with(bulk);
    REQUIRE(s.size() == knee.size());
    // lambda(t) = lambda_interface(t) + t bulk at every point and, both being linear in t along a
    // segment, between them: check at the midpoints of each interface segment
    for (std::size_t k = 0; k + 1 < knee.size(); ++k) {
      const T l = (knee.lambdas()[k] + knee.lambdas()[k + 1]) / T(2);
      const T t = knee.value(l);
      CHECK(s.value(l + t * bulk) == Approx(t).epsilon(64 * eps<T>).margin(64 * eps<T>));
    }
    CHECK(s.onset() == knee.onset() + bulk);
    CHECK(s.initial_slope() == Approx(T(1) / (T(0.005) + bulk)).epsilon(16 * eps<T>));
    // the bulk's elastic energy, int t d(t bulk), is zero over the whole path from t = 0 back to 0
    CHECK(s.area() == Approx(knee.area()).epsilon(16 * eps<T>));
  }
  CHECK(knee.in_series_with(T(0)).lambdas()[2] == knee.lambdas()[2]);
  test::require_parameter_error([&] { (void)knee.in_series_with(T(-1e-3)); }, "bulk");
  // q = 0.4387: the knee (0.1 + q bulk) falls behind the peak (0.005 + bulk) once bulk > 0.095/(1 - q)
  test::require_parameter_error([&] { (void)knee.in_series_with(T(0.2)); }, "lambda[2]");
}
