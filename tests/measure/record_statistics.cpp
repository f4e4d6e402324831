// The statistics of a correlated record: quantiles against their tables, the autocorrelation
// time of AR(1) series, the coverage of the confidence intervals, the steady window, the shares.
#include "support.hpp"

#include <icefrac/measure/record_statistics.hpp>

#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

using namespace icefrac;
using icefrac::test::ar1_series;
using icefrac::test::require_parameter_error;
using icefrac::test::standard_normal;

TEST_CASE("t and chi-square quantiles against their tables, as accurate as their header says", "[measure][record]") {
  // t_{0.975}: nu = 1 and 2 are closed forms (exact to rounding); from nu = 3 the Cornish-Fisher
  // expansion, whose error the header states: 1.2e-3 at 3, 4e-6 at 10, 1e-7 from 30 (table
  // values to 10 digits)
  CHECK(student_t_975(1) == Approx(12.70620474).epsilon(1e-9));
  CHECK(student_t_975(1.9) == student_t_975(1)); // rounded down: wider, never narrower
  CHECK(student_t_975(2) == Approx(4.302652730).epsilon(1e-9));
  CHECK(student_t_975(3) == Approx(3.182446305).epsilon(1.3e-3));
  CHECK(student_t_975(3) < 3.182446305); // the expansion is low there: the stated direction
  CHECK(student_t_975(10) == Approx(2.228138852).epsilon(5e-6));
  CHECK(student_t_975(30) == Approx(2.042272456).epsilon(1e-7));
  CHECK(student_t_975(1e6) == Approx(1.959963985).epsilon(2e-6)); // the normal limit, plus g1/nu
  // chi-square 2.5 % / 97.5 %: the upper within 0.6 % from nu = 2 (0.01 % from 10); the lower
  // low for small nu (the header's figures), so the std's upper end is wide, not narrow
  const double lower[][2] = {{2, 0.05063562}, {5, 0.8312116}, {10, 3.246973}, {30, 16.79077}, {100, 74.22193}};
  const double upper[][2] = {{2, 7.377759}, {5, 12.83250}, {10, 20.48318}, {30, 46.97924}, {100, 129.5612}};
  for (const auto& r : lower) {
    CHECK(chi_square_95(r[0]).lower <= r[1]);
    if (r[0] >= 10) CHECK(chi_square_95(r[0]).lower == Approx(r[1]).epsilon(7.5e-3));
  }
  for (const auto& r : upper) CHECK(chi_square_95(r[0]).upper == Approx(r[1]).epsilon(r[0] >= 10 ? 1e-4 : 6e-3));
  CHECK(chi_square_95(1).lower == 0); // the cube went negative: clamped, the std's interval unbounded above
  require_parameter_error([] { student_t_975(0.5); }, "nu");
  require_parameter_error([] { chi_square_95(0); }, "nu");
}

TEST_CASE("AR(1): tau = (1 + phi)/(2 (1 - phi)) recovered within the estimator's own error", "[measure][record]") {
  std::mt19937_64 rng(20);
  const std::size_t n = 200000;
  for (double phi : {0.0, 0.5, 0.9}) {
    const std::vector<double> x = ar1_series(rng, phi, n);
    const AutocorrelationTime a = integrated_autocorrelation_time<double>(x);
    const double tau = (1 + phi) / (2 * (1 - phi));
    CHECK(a.window_found);
    CHECK(double(a.window) >= 5 * a.tau); // the automatic window's condition
    // Madras-Sokal: the estimate's standard deviation is sqrt(2 (2M + 1)/N) tau; the sum stops
    // at M, missing phi^(M+1)/(1 - phi) of the tail (0.5 % of tau at phi = 0.9); the 1/N
    // estimator's bias (M/N, tau/N) is below 1e-3 of that. Four standard deviations plus the tail.
    const double sd = std::sqrt(2.0 * double(2 * a.window + 1) / double(n)) * tau;
    const double tail = std::pow(phi, double(a.window + 1)) / (1 - phi);
    CHECK(std::abs(a.tau - tau) <= 4 * sd + tail);
    // N_eff = N / (2 tau): the AR(1)'s variance of the mean is 2 tau sigma^2 / N
    CHECK(effective_sample_count(n, a.tau) == Approx(double(n) / (2 * std::max(a.tau, 0.5))).epsilon(1e-15));
  }
  // a record in float gives the tau of the same values in double
  const std::vector<double> x = ar1_series(rng, 0.5, 4000);
  const std::vector<float> xf(x.begin(), x.end());
  CHECK(integrated_autocorrelation_time<float>(xf).tau ==
        Approx(integrated_autocorrelation_time<double>(std::vector<double>(xf.begin(), xf.end())).tau).epsilon(1e-12));
  // anticorrelated: tau < 1/2, N_eff capped at N; a constant record: tau = 1/2
  const std::vector<double> alternating = ar1_series(rng, -0.8, 4000);
  CHECK(integrated_autocorrelation_time<double>(alternating).tau < 0.5);
  CHECK(effective_sample_count(4000, integrated_autocorrelation_time<double>(alternating).tau) == 4000);
  const std::vector<double> flat(10, 3.0);
  CHECK(integrated_autocorrelation_time<double>(flat).tau == 0.5);
}

TEST_CASE("95 % intervals over 1000 AR(1) replicas: the mean's covers 95 %, the std's at least that", "[measure][record]") {
  // phi = 0.5 (tau = 1.5 samples), N = 1000, so N_eff ~ 333: the t and chi-square forms are near
  // their normal limits and the estimate of tau costs about 0.4 % coverage (its 9 % scatter in
  // the interval's width). The count of 1000 covering intervals is binomial: sd 0.69 %, 4 sd.
  std::mt19937_64 rng(21);
  const double phi = 0.5, sigma = 1 / std::sqrt(1 - phi * phi);
  const int replicas = 1000;
  int mean_covered = 0, std_covered = 0;
  for (int r = 0; r < replicas; ++r) {
    const std::vector<double> x = ar1_series(rng, phi, 1000);
    const RecordStatistics s = record_statistics<double>(x, 50.0);
    mean_covered += s.mean_ci.contains(0.0) ? 1 : 0;
    std_covered += s.stdev_ci.contains(sigma) ? 1 : 0;
  }
  const double binomial_sd = std::sqrt(0.95 * 0.05 / replicas);
  CHECK(std::abs(double(mean_covered) / replicas - 0.95) <= 4 * binomial_sd);
  // the std's interval takes the mean's N_eff (the variance's is 1.8x larger for this AR(1)):
  // wider than needed, so it covers at least 95 %
  CHECK(double(std_covered) / replicas >= 0.95 - 4 * binomial_sd);
}

TEST_CASE("record statistics: mean, sample std, peak, tau in seconds, the intervals' forms", "[measure][record]") {
  std::mt19937_64 rng(22);
  const std::vector<double> x = ar1_series(rng, 0.8, 3000);
  const double rate = 30;
  const RecordStatistics s = record_statistics<double>(x, rate);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  CHECK(s.count == x.size());
  CHECK(s.mean == Approx(mean).epsilon(1e-12).margin(1e-14));
  CHECK(s.stdev == Approx(std::sqrt(ss / double(x.size() - 1))).epsilon(1e-12));
  CHECK(s.peak == *std::max_element(x.begin(), x.end()));
  CHECK(x[s.peak_index] == s.peak);
  CHECK(s.tau == Approx(s.autocorrelation.tau / rate).epsilon(1e-15));
  CHECK(s.effective_samples == Approx(double(x.size()) / (2 * s.autocorrelation.tau)).epsilon(1e-15));
  const double nu = s.effective_samples - 1;
  CHECK(s.mean_ci.upper - s.mean == Approx(student_t_975(nu) * s.stdev / std::sqrt(s.effective_samples)).epsilon(1e-12));
  CHECK(s.mean - s.mean_ci.lower == Approx(s.mean_ci.upper - s.mean).epsilon(1e-12));
  CHECK(s.stdev_ci.lower == Approx(s.stdev * std::sqrt(nu / chi_square_95(nu).upper)).epsilon(1e-12));
  CHECK(s.stdev_ci.upper == Approx(s.stdev * std::sqrt(nu / chi_square_95(nu).lower)).epsilon(1e-12));
  require_parameter_error([&] { record_statistics<double>(x, 0.0); }, "rate");
  require_parameter_error([] { record_statistics<double>(std::vector<double>{1.0}, 1.0); }, "x.size()");
  const std::vector<double> bad{1.0, std::numeric_limits<double>::quiet_NaN(), 2.0};
  require_parameter_error([&] { record_statistics<double>(bad, 1.0); }, "x[1]");
}

TEST_CASE("steady window: a ramp then a stationary level, a bound on the ramp moves on past it", "[measure][record]") {
  // 50 Hz over 40 s: a ramp 0 -> 10 over the first 10 s, then 10; both with AR(1) noise of
  // std ~1.15 (phi = 0.5). The ramp left in a window from s lowers its first half's mean by
  // (10 - s)^2 / (40 - s): 1.7 from a bound at 2 s, against a tolerance of ~0.2, so the window
  // moves on in steps of 3.8 s; at 5.8 s the bias is still 0.5, at 9.6 s it is nil. The start
  // must land past the first step and no later than one step past the ramp's end
  std::mt19937_64 rng(23);
  const double rate = 50;
  const std::size_t n = 2000;
  const std::vector<double> noise = ar1_series(rng, 0.5, n);
  std::vector<double> t(n), x(n), ramp_forever(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = double(k + 1) / rate;
    x[k] = std::min(t[k], 10.0) + noise[k];
    ramp_forever[k] = t[k] + noise[k];
  }
  const SteadyWindow w = steady_window<double>(t, x, rate, 2.0, 100);
  REQUIRE(w.reached);
  CHECK(w.steady);
  CHECK(w.steps >= 1);
  CHECK(w.start >= 2.0 + 3.8); // moved on: the window at the bound is not steady
  CHECK(w.start <= 10.0 + 3.9); // at most one step past the ramp
  CHECK(w.end == t.back());
  CHECK(w.first + w.count == n);
  CHECK(std::abs(w.halves_difference) <= w.halves_tolerance);
  // the window's mean is the level's, within its own 95 % interval (one draw: 4 half-widths)
  const RecordStatistics s = record_statistics<double>(std::span<const double>(x).subspan(w.first), rate);
  CHECK(std::abs(s.mean - 10.0) <= 2 * (s.mean_ci.upper - s.mean));
  // a bound past the ramp: the window starts at the bound's first sample, steady, not moved
  const SteadyWindow late = steady_window<double>(t, x, rate, 12.0, 100);
  CHECK(late.steady);
  CHECK(late.steps == 0);
  CHECK(late.start == Approx(12.0).margin(0.5 / rate));
  // a record that ramps to its end has no steady window: the one at the bound, marked so
  const SteadyWindow never = steady_window<double>(t, ramp_forever, rate, 2.0, 100);
  CHECK(never.reached);
  CHECK_FALSE(never.steady);
  CHECK(never.start == Approx(2.0).margin(0.5 / rate));
  CHECK(never.steps == 0);
  // a record that ends before the bound leaves at least min_samples: not reached
  CHECK_FALSE(steady_window<double>(t, x, rate, 39.0, 100).reached);
  CHECK_FALSE(steady_window<double>(t, x, rate, 50.0, 4).reached);
  require_parameter_error([&] { steady_window<double>(t, x, rate, 2.0, 3); }, "min_samples");
  std::vector<double> backwards = t;
  std::swap(backwards[3], backwards[4]);
  require_parameter_error([&] { steady_window<double>(backwards, x, rate, 2.0, 100); }, "t[4]");
}

TEST_CASE("load shares sum to 1, CoV and max/mean by hand, an unloaded part has none", "[measure][record]") {
  const std::vector<double> mean{1, 2, 3, 4, 0}, stdev{0.5, 1, 1.5, 0, 0}, max{2, 8, 3, 4, 0.5};
  const std::vector<LoadShare> s = load_shares<double>(mean, stdev, max);
  REQUIRE(s.size() == 5);
  double sum = 0;
  for (const LoadShare& p : s) sum += p.share;
  CHECK(sum == Approx(1).epsilon(4 * std::numeric_limits<double>::epsilon()));
  CHECK(s[1].share == 0.2);     // 2 / 10
  CHECK(s[1].cov == 0.5);       // 1 / 2
  CHECK(s[1].max_over_mean == 4); // 8 / 2
  CHECK(s[2].cov == 0.5);
  CHECK(s[2].max_over_mean == 1);
  CHECK(s[3].cov == 0);
  CHECK(s[4].share == 0);
  CHECK(std::isnan(s[4].cov));
  CHECK(std::isnan(s[4].max_over_mean));
  // scaling every part (kN/m to kN, a panel's width) changes none of them
  std::vector<double> m2, s2, x2;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    m2.push_back(1.21 * mean[i]);
    s2.push_back(1.21 * stdev[i]);
    x2.push_back(1.21 * max[i]);
  }
  const std::vector<LoadShare> scaled = load_shares<double>(m2, s2, x2);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(scaled[i].share == Approx(s[i].share).epsilon(1e-15));
    CHECK(scaled[i].cov == Approx(s[i].cov).epsilon(1e-15));
    CHECK(scaled[i].max_over_mean == Approx(s[i].max_over_mean).epsilon(1e-15));
  }
  const std::vector<double> zeros(5, 0.0), negative{1, -1, 0, 0, 0};
  require_parameter_error([&] { load_shares<double>(zeros, stdev, max); }, "sum of the means");
  require_parameter_error([&] { load_shares<double>(negative, stdev, max); }, "mean[1]");
  require_parameter_error([&] { load_shares<double>(mean, std::vector<double>{1.0}, max); }, "stdev.size()");
}
