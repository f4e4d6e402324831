// Peak / mean / std over a window, and resampling to a fixed rate.
#include "support.hpp"

#include <icefrac/core/angle.hpp>
#include <icefrac/measure/statistics.hpp>

#include <string>
#include <vector>

using namespace icefrac;
using icefrac::test::eps;

TEMPLATE_TEST_CASE("window statistics of a sine: peak, mean, std by hand", "[measure][statistics]", float, double) {
  using T = TestType;
  // x = m + a sin(2 pi f t) sampled at 1 kHz over whole periods: mean m, std a/sqrt(2), peak m + a
  const double m = 0.2e6, a = 0.07e6, f = 0.5;
  std::vector<T> t, x;
  for (int k = 0; k <= 120000; ++k) {
    t.push_back(T(k * 1e-3));
    x.push_back(T(m + a * std::sin(2 * pi<double> * f * k * 1e-3)));
  }
  // window [10, 110) s minus the last sample: 100 whole periods of 2 s, 100000 samples
  const auto s = window_statistics<T>(t, x, T(10), T(110 - 0.5e-3));
  CHECK(s.status == Status::ok);
  CHECK(s.count == 100000u);
  // float: the times themselves carry ~1e-5 relative rounding at t ~ 100 s
  const double tol = std::is_same_v<T, float> ? 1e-5 : 1e-10;
  CHECK(double(s.mean) == Approx(m).epsilon(tol));
  CHECK(double(s.stdev) == Approx(a / std::sqrt(2.0)).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-9));
  CHECK(double(s.stdev_sample) == Approx(double(s.stdev) * std::sqrt(1e5 / (1e5 - 1))).epsilon(tol));
  CHECK(double(s.peak) == Approx(m + a).epsilon(tol));
  CHECK(std::fmod(double(s.peak_time) - 0.5, 2.0) == Approx(0).margin(2e-3)); // a crest: t = 0.5 + 2k s
}

TEMPLATE_TEST_CASE("window statistics: a window holds exactly its samples, a huge offset does not swamp the variance",
                   "[measure][statistics]", float, double) {
  using T = TestType;
  const std::vector<T> t{T(0), T(1), T(2), T(3), T(4)}, x{T(5), T(1), T(3), T(9), T(2)};
  const auto s = window_statistics<T>(t, x, T(1), T(3));
  CHECK(s.count == 3u);
  CHECK(s.mean == Approx(13.0 / 3).epsilon(4 * eps<T>));
  CHECK(s.peak == T(9));
  CHECK(s.peak_time == T(3));
  const double var = ((1 - 13.0 / 3) * (1 - 13.0 / 3) + (3 - 13.0 / 3) * (3 - 13.0 / 3) + (9 - 13.0 / 3) * (9 - 13.0 / 3)) / 3;
  CHECK(double(s.stdev) == Approx(std::sqrt(var)).epsilon(8 * eps<T>));
  // +1e6 on every value (float: spacing 0.06 at 1e6): the std is unchanged to that spacing
  std::vector<T> y;
  for (T v : x) y.push_back(v + T(1e6));
  const auto o = window_statistics<T>(t, y, T(1), T(3));
  CHECK(double(o.stdev) == Approx(std::sqrt(var)).epsilon(std::is_same_v<T, float> ? 2e-2 : 1e-9));
  // empty window, NaN in the window, NaN outside it
  CHECK(window_statistics<T>(t, x, T(10), T(20)).status == Status::degenerate);
  std::vector<T> z = x;
  z[2] = std::numeric_limits<T>::quiet_NaN();
  CHECK(window_statistics<T>(t, z, T(0), T(4)).status == Status::non_finite_input);
  CHECK(window_statistics<T>(t, z, T(3), T(4)).status == Status::ok);
}

TEMPLATE_TEST_CASE("resampling to 50 Hz: linear is exact on a line, box mean on a line too", "[measure][statistics]",
                   float, double) {
  using T = TestType;
  // an irregularly sampled line x = 3 + 2 t
  std::vector<T> t, x;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0001, 0.003);
  for (double s = 0; s < 2.0; s += u(rng)) {
    t.push_back(T(s));
    x.push_back(T(3 + 2 * s));
  }
  const T t1 = T(1.9);
  const auto times = resample_times(T(50), T(0.1), t1);
  CHECK(times.size() == 91u); // 0.10, 0.12, ..., 1.90
  for (auto method : {Resampling::linear, Resampling::box_mean}) {
    const auto y = resample<T>(t, x, T(50), T(0.1), t1, method);
    REQUIRE(y.size() == times.size());
    // the box mean differences a running integral (~10 over the record) across one 20 ms box:
    // its rounding is ~ eps_double * 10 / 0.02 relative to values ~5
    for (size_t k = 0; k < y.size(); ++k) CHECK(y[k] == Approx(3 + 2 * times[k]).epsilon(64 * eps<T> + 1e-12));
  }
}

TEMPLATE_TEST_CASE("resampling: box mean removes a tone at the output rate, linear aliases it", "[measure][statistics]",
                   float, double) {
  using T = TestType;
  // 1 kHz record of 1 + sin(2 pi 50 t): at 50 Hz a point sampler sees a constant (aliased to DC,
  // here 1 + sin(phase)); the 20 ms box mean of a whole period is exactly the mean 1
  std::vector<T> t, x;
  for (int k = 0; k <= 4000; ++k) {
    t.push_back(T(k * 1e-3));
    x.push_back(T(1 + std::sin(2 * pi<double> * 50 * k * 1e-3 + 0.7)));
  }
  const auto lin = resample<T>(t, x, T(50), T(0.5), T(3.5), Resampling::linear);
  const auto box = resample<T>(t, x, T(50), T(0.5), T(3.5), Resampling::box_mean);
  for (size_t k = 0; k < lin.size(); ++k) {
    CHECK(double(lin[k]) == Approx(1 + std::sin(0.7)).epsilon(1e-3));
    // the trapezoid rule on 20 samples of one period of a sine is exact up to rounding
    CHECK(double(box[k]) == Approx(1).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-9));
  }
}

TEMPLATE_TEST_CASE("resampling rejects bad input naming it", "[measure][statistics][errors]", float, double) {
  using T = TestType;
  auto name_of = [](auto&& make) { return test::parameter_named_by(make); };
  const std::vector<T> t{T(0), T(1), T(2)}, x{T(1), T(2), T(3)}, bad_t{T(0), T(2), T(1)}, short_x{T(1)};
  std::vector<T> nan_x = x;
  nan_x[1] = std::numeric_limits<T>::quiet_NaN();
  CHECK(name_of([&] { resample<T>(t, x, T(0), T(0), T(1)); }) == "rate");
  CHECK(name_of([&] { resample<T>(t, x, T(50), T(1), T(0)); }) == "t1");
  CHECK(name_of([&] { resample<T>(bad_t, x, T(50), T(0), T(1)); }) == "t[2]");
  CHECK(name_of([&] { resample<T>(t, short_x, T(50), T(0), T(1)); }) == "x.size()");
  CHECK(name_of([&] { resample<T>(t, nan_x, T(50), T(0), T(1)); }) == "x[1]");
  CHECK(name_of([&] { resample<T>(t, x, T(50), T(0), T(1)); }) == "no error");
  // outside the record the end values are held
  const auto y = resample<T>(t, x, T(1), T(-1), T(3));
  CHECK(y.front() == T(1));
  CHECK(y.back() == T(3));
}
