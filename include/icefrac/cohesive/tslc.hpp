#pragma once
// Normalized traction-separation load curves (TSLC) of seed 001 Fig 6b / *MAT_186: t(lambda) on
// lambda in [0, 1] [-], rising to a peak of 1, with t(1) = 0. A curve knows its exact area
// A_TSLC (seed 001 eq 8 divides the fracture energy by it) and its running integral, which the
// cohesive law needs to report the energy dissipated in a step.
//
// Every curve here has a secant t(lambda)/lambda that never increases: unloading along the
// secant to the origin then never gives back more energy than was put in (damage cannot heal).
#include "icefrac/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace icefrac {

/// What the cohesive law needs of a normalized curve, in its scalar type C::scalar_type (as
/// every concept reads it). All members are pure functions of lambda [-]; lambda outside [0, 1]
/// is clamped (t = 0 beyond failure). The curve is normalized to its peak: t(onset()) = 1, the
/// peak traction being the interface's strength T (or S), so t never exceeds 1 (CohesiveLaw
/// checks t(onset()) = 1 when it is built).
template <class C>
concept TractionSeparation = requires(const C c, typename C::scalar_type lambda) {
  typename C::scalar_type;
  { c.value(lambda) } noexcept -> std::convertible_to<typename C::scalar_type>;    ///< t(lambda) [-], <= 1
  { c.integral(lambda) } noexcept -> std::convertible_to<typename C::scalar_type>; ///< int_0^lambda t [-]
  { c.area() } noexcept -> std::convertible_to<typename C::scalar_type>;           ///< A_TSLC = integral(1) [-]
  { c.initial_slope() } noexcept -> std::convertible_to<typename C::scalar_type>;  ///< dt/dlambda at 0 [-], > 0
  { c.onset() } noexcept -> std::convertible_to<typename C::scalar_type>;          ///< lambda_1: first lambda with t = 1 [-]
};

/// Optional, for exact energy bookkeeping: D(b) - D(a) for 0 <= a <= b <= 1, where
/// D(l) = int_0^l t - l t(l)/2 is the part of the work that secant unloading does not return.
/// On a linear piece t = y_k + m (l - x_k), D' = (y_k - m x_k)/2 is constant (zero on a rise
/// through the origin), so the built-in curves give it without the cancellation of D(b) - D(a).
/// The cohesive law falls back to the difference for curves without it.
template <class C>
concept HasDissipationBetween = requires(const C c, typename C::scalar_type a, typename C::scalar_type b) {
  { c.dissipation_between(a, b) } noexcept -> std::convertible_to<typename C::scalar_type>;
};

/// Optional, for speed: the curve is the line t = initial_slope() lambda on [0, rise_end()]. There
/// the secant is initial_slope() and nothing is dissipated (D' = 0 on a line through the origin),
/// so the cohesive law skips the curve below it: most bonds of a scene never leave the rise.
template <class C>
concept HasLinearRise = requires(const C c) {
  { c.rise_end() } noexcept -> std::convertible_to<typename C::scalar_type>;
};

namespace detail {
template <class T> constexpr T clamp01(T x) noexcept { return x < T(0) ? T(0) : (x > T(1) ? T(1) : x); }
/// length of [a, b] inside [lo, hi]
template <class T> constexpr T overlap(T a, T b, T lo, T hi) noexcept {
  const T l = a > lo ? a : lo, h = b < hi ? b : hi;
  return h > l ? h - l : T(0);
}
} // namespace detail

/// Linear rise to (lambda_1, 1), linear softening to (1, 0). A_TSLC = 1/2.
template <class T> class BilinearTslc {
public:
  using scalar_type = T;
  /// lambda_1 [-] in (0, 1): normalized separation at the peak (sets the penalty stiffness).
  explicit BilinearTslc(T lambda_1) : l1_(lambda_1) { check::open("lambda_1", lambda_1, T(0), T(1), "(0, 1)"); }

  T value(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    return x <= l1_ ? x / l1_ : (T(1) - x) / (T(1) - l1_);
  }
  T integral(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    if (x <= l1_) return x * x / (T(2) * l1_);
    const T r = T(1) - x; // what is left of the softening triangle
    return T(0.5) - r * r / (T(2) * (T(1) - l1_));
  }
  T area() const noexcept { return T(0.5); }
  T initial_slope() const noexcept { return T(1) / l1_; }
  T onset() const noexcept { return l1_; }
  T rise_end() const noexcept { return l1_; }
  /// the rise dissipates nothing; the softening line has intercept 1/(1 - lambda_1)
  T dissipation_between(T a, T b) const noexcept {
    return detail::overlap(a, b, l1_, T(1)) / (T(2) * (T(1) - l1_));
  }

private:
  T l1_;
};

/// Trapezoid (0,0) -> (lambda_1, 1) -> (lambda_2, 1) -> (1, 0): the trilinear curve of
/// seed 001 Fig 6b (a plateau for ductile separation). A_TSLC = (1 + lambda_2 - lambda_1)/2.
template <class T> class TrapezoidalTslc {
public:
  using scalar_type = T;
  /// 0 < lambda_1 [-] <= lambda_2 [-] < 1.
  TrapezoidalTslc(T lambda_1, T lambda_2) : l1_(lambda_1), l2_(lambda_2) {
    check::open("lambda_1", lambda_1, T(0), T(1), "(0, 1)");
    check::require(std::isfinite(lambda_2) && lambda_2 >= lambda_1 && lambda_2 < T(1), "lambda_2", lambda_2,
                   "[lambda_1, 1)");
  }

  T value(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    if (x <= l1_) return x / l1_;
    if (x <= l2_) return T(1);
    return (T(1) - x) / (T(1) - l2_);
  }
  T integral(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    if (x <= l1_) return x * x / (T(2) * l1_);
    if (x <= l2_) return l1_ / T(2) + (x - l1_);
    const T r = T(1) - x;
    return area() - r * r / (T(2) * (T(1) - l2_));
  }
  T area() const noexcept { return (T(1) + l2_ - l1_) / T(2); }
  T initial_slope() const noexcept { return T(1) / l1_; }
  T onset() const noexcept { return l1_; }
  T rise_end() const noexcept { return l1_; }
  /// rise: 0; plateau: 1/2 per unit lambda; softening line: intercept 1/(1 - lambda_2)
  T dissipation_between(T a, T b) const noexcept {
    return detail::overlap(a, b, l1_, l2_) / T(2) + detail::overlap(a, b, l2_, T(1)) / (T(2) * (T(1) - l2_));
  }

private:
  T l1_, l2_;
};

/// Linear rise to (lambda_1, 1), then exponential-type softening that still ends at t(1) = 0:
///   t = (exp(-k s) - exp(-k)) / (1 - exp(-k)),  s = (lambda - lambda_1)/(1 - lambda_1).
/// k -> 0 is the bilinear curve; a large k is a brittle drop with a long low tail.
/// A_TSLC = lambda_1/2 + (1 - lambda_1) [(1 - exp(-k))/k - exp(-k)] / (1 - exp(-k)).
template <class T> class ExponentialTslc {
public:
  using scalar_type = T;
  /// lambda_1 [-] in (0, 1); k [-] decay rate of the softening branch, in (0, 700] and with
  /// exp(-k) a normal number of T (float: k <= 87): a zero exp(-k) times an infinite
  /// expm1(k (1 - s)) made the curve and its area NaN (a fuzzing finding in float, k = 471).
  ExponentialTslc(T lambda_1, T k) : l1_(lambda_1), k_(k) {
    check::open("lambda_1", lambda_1, T(0), T(1), "(0, 1)");
    check::require(std::isfinite(k) && k > T(0) && k <= T(700) && std::exp(-k) >= std::numeric_limits<T>::min(), "k", k,
                   sizeof(T) >= sizeof(double) ? "(0, 700]" : "(0, 87] (exp(-k) must be a normal float)");
    q_ = -std::expm1(-k);  // 1 - exp(-k), accurate for small k
    ek_ = std::exp(-k);
    area_ = soft_integral(T(1)) * (T(1) - l1_) + l1_ / T(2);
  }

  T value(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    if (x <= l1_) return x / l1_;
    const T s = (x - l1_) / (T(1) - l1_);
    // exp(-k s) - exp(-k) = exp(-k) expm1(k (1 - s)): no cancellation near s = 1
    return ek_ * std::expm1(k_ * (T(1) - s)) / q_;
  }
  T integral(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    if (x <= l1_) return x * x / (T(2) * l1_);
    return l1_ / T(2) + (T(1) - l1_) * soft_integral((x - l1_) / (T(1) - l1_));
  }
  /// The curve of onset lambda_1 [-] in (0, 1) whose area is A [-] in (lambda_1/2, 1/2) (the
  /// A_TSLC a G and a delta^F fix, seed 001 eq 8): the decay rate by bisection on log k, the area
  /// falling monotonically with k; in double whatever T, so float curves get the nearest k too.
  static ExponentialTslc with_area(T lambda_1, T area) {
    check::open("lambda_1", lambda_1, T(0), T(1), "(0, 1)");
    check::require(std::isfinite(area) && area > lambda_1 / T(2) && area < T(0.5), "A_TSLC", area,
                   "(lambda_1/2, 1/2): an exponential tail cannot give it");
    double lo = std::log(1e-6), hi = std::log(700.0);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (double(ExponentialTslc<double>(double(lambda_1), std::exp(mid)).area()) > double(area)) lo = mid;
      else hi = mid;
    }
    return ExponentialTslc(lambda_1, T(std::exp(0.5 * (lo + hi))));
  }

  T area() const noexcept { return area_; }
  T initial_slope() const noexcept { return T(1) / l1_; }
  T onset() const noexcept { return l1_; }
  T rise_end() const noexcept { return l1_; }
  T decay() const noexcept { return k_; }
  /// rise: 0; on the exponential branch the difference of D (no linear piece to exploit)
  T dissipation_between(T a, T b) const noexcept {
    const T lo = detail::clamp01(a > l1_ ? a : l1_), hi = detail::clamp01(b);
    if (!(hi > lo)) return T(0);
    const T d = (integral(hi) - integral(lo)) - (hi * value(hi) - lo * value(lo)) / T(2);
    return d > T(0) ? d : T(0);
  }

private:
  // int_0^s (exp(-k u) - exp(-k)) / (1 - exp(-k)) du = exp(-k)/q int_0^s expm1(k (1 - u)) du.
  // The closed form (expm1(k) - expm1(k (1-s)))/k - s cancels for small k: use the series there.
  T soft_integral(T s) const noexcept {
    const T r = T(1) - s;
    T F;
    if (k_ >= T(0.5)) {
      F = (std::expm1(k_) - std::expm1(k_ * r)) / k_ - s;
    } else { // sum_n k^n/(n+1)! (1 - r^(n+1)); k < 0.5 so 14 terms reach 1e-17
      F = T(0);
      T kn = T(1), fact = T(1), rp = r;
      for (int n = 1; n <= 14; ++n) {
        kn *= k_;
        fact *= T(n + 1);
        rp *= r;
        F += kn / fact * (T(1) - rp);
      }
    }
    return ek_ * F / q_;
  }
  T l1_, k_, q_{}, ek_{}, area_{};
};

/// A piecewise-linear curve through user points (lambda_k, t_k), as an LS-DYNA load curve.
/// Validated when built: at least 3 points, lambda_0 = 0 and t_0 = 0, lambda strictly
/// increasing, last lambda = 1 and last t = 0, every t >= 0, peak 1 (within 1e-6; the points are
/// then rescaled so the peak is exactly 1), and a secant t_k/lambda_k that never increases
/// (otherwise secant unloading would create energy). A wrong point gives a ParameterError
/// naming it ("t[3]", "lambda[2]").
template <class T> class TabulatedTslc {
public:
  using scalar_type = T;

  TabulatedTslc(std::span<const T> lambda, std::span<const T> t) : x_(lambda.begin(), lambda.end()), y_(t.begin(), t.end()) {
    validate();
  }
  TabulatedTslc(std::initializer_list<T> lambda, std::initializer_list<T> t)
      : TabulatedTslc(std::span<const T>(lambda.begin(), lambda.size()), std::span<const T>(t.begin(), t.size())) {}

  /// The long-tailed curve (0,0) (lambda_1,1) (lambda_2,q) (1,0) whose area is A [-]: the area
  /// lambda_1/2 + (lambda_2 - lambda_1)(1 + q)/2 + (1 - lambda_2) q/2 gives q = (2A - lambda_2)/(1 - lambda_1).
  /// 0 < lambda_1 < lambda_2 < 1, A in [lambda_2/2, (1 - lambda_1 + lambda_2)/2] (q in [0, 1]).
  /// Seed 001 Table 9's curve is knee_with_area(0.005, 0.1, 0.26827).
  static TabulatedTslc knee_with_area(T lambda_1, T lambda_2, T area) {
    check::open("lambda_1", lambda_1, T(0), T(1), "(0, 1)");
    check::open("lambda_2", lambda_2, lambda_1, T(1), "(lambda_1, 1)");
    check::closed("A_TSLC", area, lambda_2 / T(2), (T(1) - lambda_1 + lambda_2) / T(2),
                  "[lambda_2/2, (1 - lambda_1 + lambda_2)/2]");
    const T q = (T(2) * area - lambda_2) / (T(1) - lambda_1);
    return TabulatedTslc({T(0), lambda_1, lambda_2, T(1)}, {T(0), T(1), q, T(0)});
  }

  /// This interface curve in series with a linear elastic bulk that stretches by `bulk` [-]
  /// (normalized like lambda) at t = 1: each point (lambda_k, t_k) moves to (lambda_k + t_k bulk, t_k).
  /// Exact between the points too (both stretches are linear in t along a segment). The bulk
  /// gives back on unloading what it took, so the area, A_TSLC, is unchanged; the secant
  /// lambda_k/t_k + bulk keeps its order. A bulk so soft that a softening point moves past the
  /// peak's (bulk (1 - t_k) >= lambda_k - onset) gives the ParameterError of that point.
  TabulatedTslc in_series_with(T bulk) const {
    check::require(std::isfinite(bulk) && bulk >= T(0), "bulk", bulk, "[0, inf) of the normalized separation");
    std::vector<T> x(x_.size());
    for (std::size_t k = 0; k + 1 < x_.size(); ++k) x[k] = x_[k] + y_[k] * bulk;
    x.back() = T(1); // t = 0 there: no bulk stretch, and exactly 1 as the constructor requires
    return TabulatedTslc(std::span<const T>(x), std::span<const T>(y_));
  }

  /// t(lambda) by linear interpolation (binary search over the points: O(log n)).
  T value(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    const std::size_t k = segment(x);
    return y_[k] + slope_[k] * (x - x_[k]);
  }
  /// Exact integral of the polyline from 0 to lambda.
  T integral(T lambda) const noexcept {
    const T x = detail::clamp01(lambda);
    const std::size_t k = segment(x);
    const T h = x - x_[k];
    return cumulative_[k] + h * (y_[k] + slope_[k] * h / T(2));
  }
  T area() const noexcept { return cumulative_.back(); }
  T initial_slope() const noexcept { return slope_.front(); }
  T onset() const noexcept { return onset_; }
  T rise_end() const noexcept { return x_[1]; } ///< the first segment starts at (0, 0)
  /// sum over the segments [a, b] crosses of (y_k - m_k x_k)/2 times the length inside each
  T dissipation_between(T a, T b) const noexcept {
    const T lo = detail::clamp01(a), hi = detail::clamp01(b);
    if (!(hi > lo)) return T(0);
    T d = T(0);
    for (std::size_t k = segment(lo); k + 1 < x_.size() && x_[k] < hi; ++k)
      d += (y_[k] - slope_[k] * x_[k]) * detail::overlap(lo, hi, x_[k], x_[k + 1]) / T(2);
    return d > T(0) ? d : T(0);
  }
  std::size_t size() const noexcept { return x_.size(); }
  std::span<const T> lambdas() const noexcept { return x_; }
  std::span<const T> tractions() const noexcept { return y_; }

private:
  // index k of the segment [x_k, x_{k+1}] holding x (the last segment for x = 1)
  std::size_t segment(T x) const noexcept {
    const auto it = std::upper_bound(x_.begin() + 1, x_.end() - 1, x);
    return std::size_t(it - x_.begin()) - 1;
  }
  static std::string at(const char* what, std::size_t k) { return std::string(what) + "[" + std::to_string(k) + "]"; }
  void validate() {
    const std::size_t n = x_.size();
    check::require(n == y_.size(), "t.size()", T(y_.size()), "equal to lambda.size()");
    check::require(n >= 3, "lambda.size()", T(n), "[3, inf) points");
    for (std::size_t k = 0; k < n; ++k) {
      check::require(std::isfinite(x_[k]), at("lambda", k).c_str(), x_[k], "finite");
      check::require(std::isfinite(y_[k]) && y_[k] >= T(0), at("t", k).c_str(), y_[k], "[0, 1]");
      if (k > 0) check::require(x_[k] > x_[k - 1], at("lambda", k).c_str(), x_[k], "(lambda[k-1], 1]: strictly increasing");
    }
    check::require(x_[0] == T(0), "lambda[0]", x_[0], "{0}");
    check::require(y_[0] == T(0), "t[0]", y_[0], "{0}");
    check::require(x_[n - 1] == T(1), at("lambda", n - 1).c_str(), x_[n - 1], "{1}");
    check::require(y_[n - 1] == T(0), at("t", n - 1).c_str(), y_[n - 1], "{0}");
    const auto peak = std::max_element(y_.begin(), y_.end());
    check::require(std::abs(*peak - T(1)) <= T(1e-6), at("t", std::size_t(peak - y_.begin())).c_str(), *peak,
                   "peak of the curve must be 1 (within 1e-6)");
    const T peak_value = *peak;
    for (auto& y : y_) y /= peak_value;
    for (std::size_t k = 2; k < n; ++k) // secant t/lambda non-increasing (k = 1 sets the initial slope)
      check::require(y_[k] * x_[k - 1] <= y_[k - 1] * x_[k] * (T(1) + T(8) * std::numeric_limits<T>::epsilon()),
                     at("t", k).c_str(), y_[k], "t[k]/lambda[k] <= t[k-1]/lambda[k-1] (secant stiffness must not increase)");
    slope_.resize(n - 1);
    cumulative_.resize(n);
    cumulative_[0] = T(0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const T h = x_[k + 1] - x_[k];
      slope_[k] = (y_[k + 1] - y_[k]) / h;
      cumulative_[k + 1] = cumulative_[k] + h * (y_[k] + y_[k + 1]) / T(2);
    }
    onset_ = x_[std::size_t(std::find(y_.begin(), y_.end(), T(1)) - y_.begin())];
    check::require(slope_.front() > T(0), "t[1]", y_[1], "(0, 1]: the curve must rise from the origin");
  }

  std::vector<T> x_, y_, slope_, cumulative_;
  T onset_{};
};

static_assert(TractionSeparation<BilinearTslc<double>> && TractionSeparation<TrapezoidalTslc<float>> &&
              TractionSeparation<ExponentialTslc<double>> && TractionSeparation<TabulatedTslc<double>>);
static_assert(HasLinearRise<BilinearTslc<float>> && HasLinearRise<TrapezoidalTslc<double>> &&
              HasLinearRise<ExponentialTslc<double>> && HasLinearRise<TabulatedTslc<float>>);
static_assert(HasDissipationBetween<BilinearTslc<float>> && HasDissipationBetween<TrapezoidalTslc<double>> &&
              HasDissipationBetween<ExponentialTslc<double>> && HasDissipationBetween<TabulatedTslc<float>>);

} // namespace icefrac
