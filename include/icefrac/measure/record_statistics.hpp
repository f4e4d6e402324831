#pragma once
// The statistics of a correlated, uniformly sampled record judged as a measurement is: how many
// independent samples it holds (the integrated autocorrelation time), the 95 % confidence
// intervals of its mean and standard deviation that follow, where its steady part starts, and
// how a total is shared among its parts (load share, coefficient of variation, max/mean).
//
// Post-processing, not a hot update: functions allocate, accumulate in double whatever T is,
// and throw ParameterError on bad input (too few samples, NaN, mismatched lengths).
// docs/derivations.md ("Statistics of a correlated record") gives the reasoning in prose.
#include "icefrac/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace icefrac {

namespace detail {
inline constexpr double normal_975 = 1.959963984540054; ///< the standard normal's 97.5 % quantile

template <class T> void check_record(std::span<const T> x, std::size_t min_count) {
  check::require(x.size() >= min_count, "x.size()", double(x.size()), min_count == 2 ? "[2, inf) samples" : "[1, inf) samples");
  for (std::size_t k = 0; k < x.size(); ++k)
    check::require(std::isfinite(x[k]), ("x[" + std::to_string(k) + "]").c_str(), x[k], "finite");
}
} // namespace detail

// ---- quantiles (mechanics-free numerics, fixed at the 95 % two-sided level) ----

/// Student t's 97.5 % quantile for nu >= 1 degrees of freedom (real nu). nu >= 3: the
/// Cornish-Fisher expansion in 1/nu to the fourth order (Abramowitz and Stegun 26.7.5), 1.2e-3
/// low at nu = 3, 4e-6 at 10, below 1e-7 from 30 on. Below 3 the expansion is poor (11 % low at
/// nu = 1), so nu is rounded down to 1 or 2, whose quantiles have closed forms: the interval is
/// then a little wider than exact, never narrower.
inline double student_t_975(double nu) {
  check::require(std::isfinite(nu) && nu >= 1, "nu", nu, "[1, inf) degrees of freedom");
  if (nu < 2) return std::tan(0.475 * std::numbers::pi);            // Cauchy: tan(pi (p - 1/2))
  if (nu < 3) return (2 * 0.975 - 1) / std::sqrt(2 * 0.975 * 0.025); // (2p - 1)/sqrt(2 p (1 - p))
  const double z = detail::normal_975, z2 = z * z;
  const double g1 = (z2 + 1) * z / 4;
  const double g2 = ((5 * z2 + 16) * z2 + 3) * z / 96;
  const double g3 = (((3 * z2 + 19) * z2 + 17) * z2 - 15) * z / 384;
  const double g4 = ((((79 * z2 + 776) * z2 + 1482) * z2 - 1920) * z2 - 945) * z / 92160;
  return z + (g1 + (g2 + (g3 + g4 / nu) / nu) / nu) / nu;
}

/// The 2.5 % and 97.5 % quantiles of chi-square with nu > 0 degrees of freedom.
struct ChiSquareQuantiles {
  double lower = 0, upper = 0;
};

/// Wilson-Hilferty: (chi2/nu)^(1/3) is nearly normal with mean 1 - 2/(9 nu) and variance
/// 2/(9 nu). The upper quantile is within 0.6 % of exact from nu = 2 on (0.01 % from 10); the
/// lower one is low for small nu (48 % at 2, 4 % at 5, 0.7 % at 10) and clamped at 0 where the
/// cube goes negative (nu below about 1.2). A low lower quantile widens the upper end of a
/// standard deviation's interval: conservative.
inline ChiSquareQuantiles chi_square_95(double nu) {
  check::require(std::isfinite(nu) && nu > 0, "nu", nu, "(0, inf) degrees of freedom");
  const double a = 2 / (9 * nu);
  const auto q = [&](double z) {
    const double c = std::max(0.0, 1 - a + z * std::sqrt(a));
    return nu * c * c * c;
  };
  return {q(-detail::normal_975), q(detail::normal_975)};
}

// ---- the autocorrelation time and what it implies ----

/// Sokal's integrated autocorrelation time, tau = 1/2 + sum_{k=1}^{M} rho(k), in samples, so
/// that the variance of the mean of N samples is 2 tau sigma^2 / N (an AR(1) series
/// x_k = phi x_{k-1} + e_k has tau = (1 + phi)/(2 (1 - phi))).
struct AutocorrelationTime {
  double tau = 0.5;         ///< [samples]; 1/2 for uncorrelated samples
  std::size_t window = 0;   ///< M, the last lag summed
  bool window_found = true; ///< M >= c tau(M) was reached before M hit N/2 (else tau is too short a record's guess)
};

/// Sokal's automatic window: the sum runs to the first lag M with M >= c tau(M). Chosen over
/// Geyer's initial positive sequence because a force record is not a reversible Markov chain:
/// a crushing cycle makes rho oscillate, and Geyer's sum stops at its first negative pair; and
/// because its statistical error is known, var(tau) ~ 2 (2M + 1) tau^2 / N (Madras and Sokal),
/// which the tests take as their tolerance. c = 5 leaves a truncation bias of about e^-5 of tau
/// for an exponential decay. rho(k) = C(k)/C(0) with C(k) = (1/N) sum (x_i - m)(x_{i+k} - m),
/// the usual biased estimator (positive definite). A constant record has tau = 1/2.
template <class T> AutocorrelationTime integrated_autocorrelation_time(std::span<const T> x, double c = 5) {
  detail::check_record(x, 2);
  check::positive("c", c, "(0, inf) autocorrelation times");
  const std::size_t n = x.size();
  double mean = 0;
  for (T v : x) mean += double(v);
  mean /= double(n);
  std::vector<double> d(n);
  for (std::size_t k = 0; k < n; ++k) d[k] = double(x[k]) - mean;
  double c0 = 0;
  for (double v : d) c0 += v * v;
  AutocorrelationTime r;
  if (!(c0 > 0)) return r;
  r.window_found = false;
  for (std::size_t m = 1; m <= n / 2; ++m) {
    double cm = 0;
    for (std::size_t k = 0; k + m < n; ++k) cm += d[k] * d[k + m];
    r.tau += cm / c0;
    r.window = m;
    if (double(m) >= c * r.tau) {
      r.window_found = true;
      break;
    }
  }
  return r;
}

/// The effective number of independent samples of N samples with autocorrelation time tau [in
/// samples]: N_eff = T / (2 tau) with T = N h the span and tau in seconds, i.e. N / (2 tau),
/// capped at N (an anticorrelated record, tau < 1/2, is worth no more samples than it has).
inline double effective_sample_count(std::size_t n, double tau) {
  check::require(std::isfinite(tau), "tau", tau, "finite samples");
  return tau <= 0.5 ? double(n) : double(n) / (2 * tau);
}

/// A closed interval; an unbounded end is +-infinity.
struct Interval {
  double lower = 0, upper = 0;
  bool contains(double v) const noexcept { return v >= lower && v <= upper; }
};

/// Mean and standard deviation of a record with their 95 % confidence intervals.
struct RecordStatistics {
  std::size_t count = 0;
  double mean = 0;
  double stdev = 0;            ///< sample standard deviation (1/(N - 1))
  double peak = 0;             ///< largest sample
  std::size_t peak_index = 0;  ///< its index (first occurrence)
  AutocorrelationTime autocorrelation;
  double tau = 0;              ///< [s] autocorrelation.tau / rate
  double effective_samples = 0; ///< N_eff
  Interval mean_ci;            ///< mean +- t_{0.975, N_eff - 1} s / sqrt(N_eff); unbounded for N_eff < 2
  Interval stdev_ci;           ///< s sqrt(nu / chi2_{0.975, nu}) .. s sqrt(nu / chi2_{0.025, nu}), nu = N_eff - 1
};

/// The statistics of a record x sampled uniformly at rate [Hz]. The standard deviation's
/// interval takes the mean's N_eff: the variance decorrelates faster (its N_eff holds
/// sum rho^2 where the mean's holds sum rho), so the interval is somewhat wide, not narrow.
template <class T> RecordStatistics record_statistics(std::span<const T> x, double rate, double c = 5) {
  check::positive("rate", rate, "(0, inf) Hz");
  detail::check_record(x, 2);
  RecordStatistics r;
  r.count = x.size();
  double mean = 0, m2 = 0; // Welford, as window_statistics
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double v = double(x[k]), dv = v - mean;
    mean += dv / double(k + 1);
    m2 += dv * (v - mean);
    if (k == 0 || v > r.peak) {
      r.peak = v;
      r.peak_index = k;
    }
  }
  r.mean = mean;
  r.stdev = std::sqrt(m2 / double(r.count - 1));
  r.autocorrelation = integrated_autocorrelation_time(x, c);
  r.tau = r.autocorrelation.tau / rate;
  r.effective_samples = effective_sample_count(r.count, r.autocorrelation.tau);
  const double inf = std::numeric_limits<double>::infinity();
  const double nu = r.effective_samples - 1;
  if (nu >= 1) {
    const double half = student_t_975(nu) * r.stdev / std::sqrt(r.effective_samples);
    r.mean_ci = {mean - half, mean + half};
    const ChiSquareQuantiles q = chi_square_95(nu);
    r.stdev_ci = {r.stdev * std::sqrt(nu / q.upper), q.lower > 0 ? r.stdev * std::sqrt(nu / q.lower) : inf};
  } else {
    r.mean_ci = {-inf, inf};
    r.stdev_ci = {0, inf};
  }
  return r;
}

// ---- the steady window ----

/// Where a record's steady part lies, and whether it is steady.
struct SteadyWindow {
  bool reached = false;     ///< the record holds at least min_samples from the lower bound on
  std::size_t first = 0;    ///< index of the window's first sample
  std::size_t count = 0;    ///< its samples: first .. first + count - 1, the record's end
  double start = 0, end = 0; ///< [s] the times of its first and last samples
  bool steady = false;      ///< its two halves' means agree: |m2 - m1| <= halves_tolerance
  double halves_difference = 0; ///< m2 - m1, later half's mean minus the earlier one's
  double halves_tolerance = 0;  ///< 1.96 s2 sqrt(1/N_eff1 + 1/N_eff2), s2 and tau of the later half
  int steps = 0;            ///< how many tenths of the span after the bound the start moved
};

/// The window of a record (t, x) sampled uniformly at rate [Hz] that starts at the first sample
/// at or after lower_bound [s] (what the physics says: e.g. the time the load needs to build up)
/// and runs to the record's end, moved later while it is not steady. Steady: the means of its
/// two halves agree within the 95 % interval of their difference, both halves taken with the
/// later half's std and autocorrelation time. While they do not, the start moves on by a tenth of the span after the bound, as
/// long as the window keeps at least half that span; if no start is steady, the window is the
/// one at the bound, marked not steady. Not reached: fewer than min_samples (>= 4) samples at or
/// after the bound.
template <class T>
SteadyWindow steady_window(std::span<const T> t, std::span<const T> x, double rate, double lower_bound,
                           std::size_t min_samples) {
  check::positive("rate", rate, "(0, inf) Hz");
  check::finite("lower_bound", lower_bound);
  check::require(min_samples >= 4, "min_samples", double(min_samples), "[4, inf) samples (two halves of two)");
  check::require(t.size() == x.size(), "x.size()", double(x.size()), "equal to t.size()");
  detail::check_record(x, 1);
  for (std::size_t k = 0; k < t.size(); ++k)
    check::require(std::isfinite(t[k]) && (k == 0 || t[k] >= t[k - 1]), ("t[" + std::to_string(k) + "]").c_str(), t[k],
                   "finite and non-decreasing");
  SteadyWindow w;
  const std::size_t n = x.size();
  const auto bound = std::size_t(std::lower_bound(t.begin(), t.end(), T(lower_bound)) - t.begin());
  if (n - bound < min_samples) return w;
  w.reached = true;
  const auto judge = [&](std::size_t first, SteadyWindow& s) {
    const std::size_t half = (n - first) / 2;
    const std::span<const T> early = x.subspan(first, half);
    const RecordStatistics late = record_statistics(x.subspan(first + half), rate);
    double early_mean = 0;
    for (T v : early) early_mean += double(v);
    early_mean /= double(half);
    s.first = first;
    s.count = n - first;
    s.start = double(t[first]);
    s.end = double(t[n - 1]);
    s.halves_difference = late.mean - early_mean;
    // the later half's std and autocorrelation time stand for both halves: in a steady window
    // they are the same, and a transient in the first half then shows in its mean instead of
    // inflating a std and tau of its own (a trend looks like a long correlation)
    const double early_samples = effective_sample_count(half, late.autocorrelation.tau);
    s.halves_tolerance = detail::normal_975 * late.stdev * std::sqrt(1 / early_samples + 1 / late.effective_samples);
    s.steady = std::abs(s.halves_difference) <= s.halves_tolerance;
  };
  const std::size_t span = n - bound;
  const std::size_t step = std::max<std::size_t>(1, span / 10);
  judge(bound, w);
  for (int k = 1; !w.steady; ++k) {
    const std::size_t first = bound + std::size_t(k) * step;
    if (n - first < std::max(min_samples, (span + 1) / 2)) break;
    SteadyWindow later = w;
    judge(first, later);
    later.steps = k;
    if (later.steady) w = later;
  }
  return w;
}

// ---- how a total is shared among its parts ----

/// One part's share of the total and its variability, from its mean, std and max.
struct LoadShare {
  double share = 0;         ///< mean_i / sum of the means
  double cov = 0;           ///< coefficient of variation std_i / mean_i; NaN where mean_i = 0
  double max_over_mean = 0; ///< max_i / mean_i; NaN where mean_i = 0
};

/// The shares of parts with means >= 0 (not all 0), standard deviations >= 0 and maxima. The
/// shares sum to 1; CoV and max/mean do not depend on the unit or on the part's width, which is
/// why they compare records whose absolute levels disagree.
template <class T>
std::vector<LoadShare> load_shares(std::span<const T> mean, std::span<const T> stdev, std::span<const T> max) {
  check::require(!mean.empty(), "mean.size()", 0.0, "[1, inf) parts");
  check::require(stdev.size() == mean.size(), "stdev.size()", double(stdev.size()), "equal to mean.size()");
  check::require(max.size() == mean.size(), "max.size()", double(max.size()), "equal to mean.size()");
  double sum = 0;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    check::non_negative(("mean[" + std::to_string(i) + "]").c_str(), double(mean[i]));
    check::non_negative(("stdev[" + std::to_string(i) + "]").c_str(), double(stdev[i]));
    check::finite(("max[" + std::to_string(i) + "]").c_str(), double(max[i]));
    sum += double(mean[i]);
  }
  check::positive("sum of the means", sum);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<LoadShare> s(mean.size());
  for (std::size_t i = 0; i < mean.size(); ++i) {
    const double m = double(mean[i]);
    s[i] = {m / sum, m > 0 ? double(stdev[i]) / m : nan, m > 0 ? double(max[i]) / m : nan};
  }
  return s;
}

} // namespace icefrac
