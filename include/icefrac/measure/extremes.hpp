#pragma once
// The largest value a longer record would reach, from a shorter one: block maxima, a Gumbel fit
// by probability-weighted moments, and the Gumbel law carried to the longer duration.
//
// If the maxima of blocks of length b are Gumbel(mu, beta), F(x) = exp(-exp(-(x - mu)/beta)),
// then the maximum of n independent blocks has F^n = exp(-n exp(-(x - mu)/beta)), which is
// Gumbel(mu + beta ln n, beta): over a duration D = n b its expected value is
// mu + beta (ln n + gamma_Euler), its mode mu + beta ln n. n need not be whole.
//
// Blocks should be long against the autocorrelation time (measure/record_statistics.hpp), so that
// adjacent maxima are nearly independent, and hold many independent samples, so that their law
// is near its Gumbel limit. For Gaussian samples the limit is approached slowly from the light-
// tailed side and the extrapolation comes out high (tests/measure/extremes.cpp): conservative.
// Post-processing: allocates, throws ParameterError on bad input. docs/derivations.md
// ("Statistics of a correlated record") derives the scaling.
#include "icefrac/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace icefrac {

/// The maxima of the whole blocks of `block` samples from the start of x (a last, partial block
/// is dropped: its maximum is of fewer samples).
template <class T> std::vector<double> block_maxima(std::span<const T> x, std::size_t block) {
  check::require(block >= 1, "block", double(block), "[1, inf) samples");
  for (std::size_t k = 0; k < x.size(); ++k)
    check::require(std::isfinite(x[k]), ("x[" + std::to_string(k) + "]").c_str(), x[k], "finite");
  std::vector<double> m(x.size() / block);
  for (std::size_t b = 0; b < m.size(); ++b)
    m[b] = double(*std::max_element(x.begin() + std::ptrdiff_t(b * block), x.begin() + std::ptrdiff_t((b + 1) * block)));
  return m;
}

/// Gumbel(location mu, scale beta).
struct Gumbel {
  double location = 0; ///< mu, the mode
  double scale = 0;    ///< beta >= 0
  /// The expected maximum of n >= 1 independent draws: mu + beta (ln n + gamma_Euler).
  double expected_maximum(double n) const {
    check::require(std::isfinite(n) && n >= 1, "n", n, "[1, inf) draws");
    return location + scale * (std::log(n) + std::numbers::egamma);
  }
};

/// Gumbel fit to maxima (at least 2) by probability-weighted moments (Hosking, Wallis and Wood
/// 1985): b0 = the mean, b1 = (1/n) sum (i - 1)/(n - 1) x_(i) over the ascending order; beta =
/// (2 b1 - b0)/ln 2, mu = b0 - gamma beta. Chosen over the method of moments because it uses
/// the maxima linearly, not squared, so the largest few weigh less (for n blocks its standard
/// errors are sqrt(1.11/n) beta in mu and sqrt(0.80/n) beta in beta). A property the tests use:
/// 2 b1 is the unbiased estimate of E[max of 2 draws] of any law, and the fit's
/// expected_maximum(2) equals it.
inline Gumbel gumbel_fit(std::span<const double> maxima) {
  check::require(maxima.size() >= 2, "maxima.size()", double(maxima.size()), "[2, inf) maxima");
  std::vector<double> x(maxima.begin(), maxima.end());
  for (std::size_t k = 0; k < x.size(); ++k)
    check::require(std::isfinite(x[k]), ("maxima[" + std::to_string(k) + "]").c_str(), x[k], "finite");
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  double b0 = 0, b1 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    b0 += x[i];
    b1 += x[i] * double(i) / (n - 1);
  }
  b0 /= n;
  b1 /= n;
  const double beta = std::max(0.0, (2 * b1 - b0) / std::numbers::ln2); // >= 0 in exact arithmetic
  return {b0 - std::numbers::egamma * beta, beta};
}

/// The expected maximum over a longer duration, from a record.
struct ExtremeEstimate {
  Gumbel block_law;       ///< of the block maxima
  std::size_t blocks = 0; ///< whole blocks in the record
  double block_duration = 0; ///< [s] b
  double duration = 0;    ///< [s] D
  double expected_maximum = 0; ///< over D: mu + beta (ln(D/b) + gamma)
};

/// The expected maximum over `duration` [s] of a record x sampled uniformly at rate [Hz], from
/// the maxima of its blocks of `block` samples (at least 2 whole blocks, duration >= a block).
template <class T>
ExtremeEstimate expected_maximum(std::span<const T> x, double rate, std::size_t block, double duration) {
  check::positive("rate", rate, "(0, inf) Hz");
  const std::vector<double> m = block_maxima(x, block);
  check::require(m.size() >= 2, "x.size()", double(x.size()), "[2 block, inf) samples (two whole blocks)");
  ExtremeEstimate e;
  e.block_law = gumbel_fit(m);
  e.blocks = m.size();
  e.block_duration = double(block) / rate;
  check::require(std::isfinite(duration) && duration >= e.block_duration, "duration", duration, "[block / rate, inf) s");
  e.duration = duration;
  e.expected_maximum = e.block_law.expected_maximum(duration / e.block_duration);
  return e;
}

} // namespace icefrac
