// Block maxima and the Gumbel law carried to a longer duration: a Gumbel sample's (mu, beta)
// recovered, the expected maximum of n blocks against simulation and the closed form, and
// iid normal samples against their exact expected maximum.
#include "support.hpp"

#include <icefrac/measure/extremes.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

using namespace icefrac;
using icefrac::test::require_parameter_error;
using icefrac::test::standard_normal;
using icefrac::test::unit_uniform;

namespace {
double gumbel_draw(std::mt19937_64& rng, double mu, double beta) { return mu - beta * std::log(-std::log(unit_uniform(rng))); }

// PWM standard errors of a Gumbel sample of m maxima (Hosking, Wallis and Wood 1985; checked
// against 4000 replicas when this test was written): sqrt(1.11/m) beta in mu, sqrt(0.80/m) beta in beta
double sd_location(double beta, double m) { return std::sqrt(1.1128 / m) * beta; }
double sd_scale(double beta, double m) { return std::sqrt(0.8046 / m) * beta; }
// of mu + beta (ln n + gamma): at most the sum of the two parts' (they are correlated)
double sd_expected_maximum(double beta, double m, double n) {
  return sd_location(beta, m) + (std::log(n) + std::numbers::egamma) * sd_scale(beta, m);
}
} // namespace

TEST_CASE("a Gumbel sample's (mu, beta) recovered, and the max of n draws is Gumbel(mu + beta ln n, beta)", "[measure][extremes]") {
  std::mt19937_64 rng(30);
  const double mu = 2, beta = 0.5;
  const std::size_t m = 4000;
  std::vector<double> x(m);
  for (double& v : x) v = gumbel_draw(rng, mu, beta);
  const Gumbel g = gumbel_fit(x);
  CHECK(std::abs(g.location - mu) <= 4 * sd_location(beta, double(m)));
  CHECK(std::abs(g.scale - beta) <= 4 * sd_scale(beta, double(m)));
  // 2000 groups of 30 draws: the mean of their maxima against mu + beta (ln 30 + gamma); the
  // maxima are Gumbel with sd pi beta / sqrt(6), so their mean is within 4 sd / sqrt(2000)
  const int groups = 2000, n = 30;
  double sum = 0;
  for (int k = 0; k < groups; ++k) {
    double top = -1e300;
    for (int i = 0; i < n; ++i) top = std::max(top, gumbel_draw(rng, mu, beta));
    sum += top;
  }
  const double closed = Gumbel{mu, beta}.expected_maximum(n);
  CHECK(closed == Approx(mu + beta * (std::log(30.0) + 0.5772156649015329)).epsilon(1e-15));
  CHECK(std::abs(sum / groups - closed) <= 4 * std::numbers::pi * beta / std::sqrt(6.0) / std::sqrt(double(groups)));
  // the fitted law carried to 30 draws: the closed form within the fit's error
  CHECK(std::abs(g.expected_maximum(n) - closed) <= 4 * sd_expected_maximum(beta, double(m), n));
}

TEST_CASE("the PWM fit's maximum of 2 draws is the sample's mean maximum over its pairs, for any sample", "[measure][extremes]") {
  // 2 b1 = (2 / (n (n - 1))) sum (i - 1) x_(i) is the mean of max(x_i, x_j) over all pairs, and
  // mu + beta (ln 2 + gamma) = b0 + beta ln 2 = 2 b1: distribution-free. Pairs of {4, 1, 3, 2}:
  // maxima 2, 3, 4, 3, 4, 4, mean 20/6
  const std::vector<double> x{4, 1, 3, 2};
  CHECK(gumbel_fit(x).expected_maximum(2) == Approx(20.0 / 6).epsilon(4 * std::numeric_limits<double>::epsilon()));
  CHECK(gumbel_fit(x).expected_maximum(1) == Approx(2.5).epsilon(4 * std::numeric_limits<double>::epsilon())); // b0, the mean
  const std::vector<double> same{3, 3, 3};
  CHECK(gumbel_fit(same).scale == 0);
  CHECK(gumbel_fit(same).expected_maximum(100) == 3);
}

TEST_CASE("blocks of a Gumbel record at 50 Hz carried to 120 s: the exact max of 6000 draws", "[measure][extremes]") {
  // each sample Gumbel(mu, beta): a block of 25 is Gumbel(mu + beta ln 25, beta) exactly, and
  // 120 s at 50 Hz is 6000 draws, expected max mu + beta (ln 6000 + gamma). 4000 blocks.
  std::mt19937_64 rng(31);
  const double mu = 1, beta = 0.2, rate = 50;
  std::vector<double> x(100000);
  for (double& v : x) v = gumbel_draw(rng, mu, beta);
  const ExtremeEstimate e = expected_maximum<double>(x, rate, 25, 120.0);
  CHECK(e.blocks == 4000u);
  CHECK(e.block_duration == 0.5);
  CHECK(e.duration == 120.0);
  CHECK(std::abs(e.block_law.location - (mu + beta * std::log(25.0))) <= 4 * sd_location(beta, 4000));
  CHECK(std::abs(e.block_law.scale - beta) <= 4 * sd_scale(beta, 4000));
  const double exact = Gumbel{mu, beta}.expected_maximum(6000);
  CHECK(std::abs(e.expected_maximum - exact) <= 4 * sd_expected_maximum(beta, 4000, 240));
  // a partial last block is dropped, not counted as a whole one
  CHECK(block_maxima<double>(std::span<const double>(x).first(60), 25).size() == 2u);
  require_parameter_error([&] { expected_maximum<double>(std::span<const double>(x).first(40), rate, 25, 120.0); }, "x.size()");
  require_parameter_error([&] { expected_maximum<double>(x, rate, 25, 0.1); }, "duration");
  require_parameter_error([&] { expected_maximum<double>(x, rate, 0, 120.0); }, "block");
  require_parameter_error([] { gumbel_fit(std::vector<double>{1.0}); }, "maxima.size()");
}

TEST_CASE("iid normal samples: the Gumbel estimate of the max of 500 against its exact expectation", "[measure][extremes]") {
  // 100000 standard normals in blocks of 50 (2000 blocks) carried to 500 samples (n = 10).
  // Exact: E[max of m] = int x d(Phi^m), by the trapezoid rule on [-9, 9] (h = 1e-3: error far
  // below 1e-6). The Gumbel law is the normal maxima's limit, reached slowly from the light-
  // tailed side: the PWM Gumbel of the exact law of a block of 50 (its b0 and b1 by the same
  // quadrature) carries to a value above the exact one. So the estimate must lie within its
  // sampling error of that model value, and the model above the exact value, by little.
  const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  const auto integrate = [&](double m, int k) { // int x Phi^(m k) d(Phi^m) = E[X G^k], G = Phi^m
    double s = 0;
    const double h = 1e-3;
    for (int i = 0; i <= 18000; ++i) {
      const double x = -9 + i * h, density = m * std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi) * std::pow(Phi(x), m - 1);
      s += (i == 0 || i == 18000 ? 0.5 : 1.0) * h * x * std::pow(Phi(x), m * k) * density;
    }
    return s;
  };
  const double exact = integrate(500, 0);
  const double b0 = integrate(50, 0), b1 = integrate(50, 1);
  const double beta = (2 * b1 - b0) / std::numbers::ln2;
  const double model = b0 + beta * std::log(10.0); // mu + beta (ln 10 + gamma), mu = b0 - gamma beta
  CHECK(model > exact); // conservative
  CHECK(model < 1.03 * exact); // 2.3 % high at a block of 50 (the header's "conservative")

  std::mt19937_64 rng(32);
  std::vector<double> x(100000);
  for (double& v : x) v = standard_normal(rng);
  const ExtremeEstimate e = expected_maximum<double>(x, 1.0, 50, 500.0);
  REQUIRE(e.blocks == 2000u);
  CHECK(std::abs(e.expected_maximum - model) <= 4 * sd_expected_maximum(beta, 2000, 10));
  // so against the exact expectation: the model's bias plus the sampling error (the PWM errors
  // of a Gumbel sample, which normal block maxima nearly are)
  CHECK(std::abs(e.expected_maximum - exact) <= (model - exact) + 4 * sd_expected_maximum(beta, 2000, 10));
}
