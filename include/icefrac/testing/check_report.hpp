#pragma once
// What the testing/ checkers share: the report they return (counts and failure lines that any
// test framework can assert on, REQUIRE(r.ok()) with r.text() as the message) and the comparison
// helper that fills it, with central differences at h and 2h that also tell a kink from a slope.
#include "icefrac/core/tensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace icefrac::testing {

/// What a check_* call found.
struct CheckReport {
  int checks = 0;                    ///< comparisons made
  int skipped = 0;                   ///< difference checks skipped at a kink within the step
  int failed = 0;                    ///< comparisons that failed
  std::vector<std::string> failures; ///< one line per failed comparison (the first few of each kind)

  bool ok() const noexcept { return failed == 0; }
  /// The counts, then every failure listed on its own line.
  std::string text() const {
    std::ostringstream o;
    o << checks << " checks, " << skipped << " skipped at kinks, " << failed << " failed";
    for (const auto& f : failures) o << "\n  " << f;
    return o.str();
  }
};

namespace detail {

template <class T> std::string describe(T x) {
  std::ostringstream o;
  o.precision(std::numeric_limits<T>::max_digits10);
  o << x;
  return o.str();
}

template <class T> std::string describe(const Sym6<T>& s) {
  std::ostringstream o;
  o.precision(std::numeric_limits<T>::max_digits10);
  o << "(";
  for (int i = 0; i < 6; ++i) o << (i ? ", " : "") << s[i];
  o << ")";
  return o.str();
}

/// A uniformly random rotation (a normalised Gaussian quaternion).
template <class T, class G> Mat3<T> random_rotation(G& gen) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaternion<T> q(T(n(gen)), T(n(gen)), T(n(gen)), T(n(gen)));
  q.normalize();
  return q.toRotationMatrix();
}

template <class T> Sym6<T> rotate(const Sym6<T>& s, const Mat3<T>& R) { return from_matrix<T>(R * to_matrix(s) * R.transpose()); }

template <class T> class Checker {
public:
  /// scale: the input size that sets the step and the absolute part of the tolerances; the
  /// difference tolerance is factor eps^(2/3), the rounding error of a difference at h = cbrt(eps) S.
  Checker(CheckReport& report, T scale, double factor)
      : report_(report), scale_(scale), tol_(T(factor) * std::pow(std::numeric_limits<T>::epsilon(), T(2) / T(3))) {}

  T tol() const noexcept { return tol_; }
  /// The input size that sets the step and the absolute part of the tolerances.
  template <class V> T size(const V& s) const noexcept { return std::max(scale_, T(s.cwiseAbs().maxCoeff())); }
  /// The central-difference step at an input of size S: cbrt(eps) S.
  T step(T S) const noexcept { return std::cbrt(std::numeric_limits<T>::epsilon()) * S; }

  /// |got - want| <= tol * bound (the difference tolerance); else a failure line.
  template <class S> bool near(T got, T want, T bound, const char* what, const S& where, int index = -1) {
    return within(got, want, tol_ * bound, what, where, index);
  }
  /// |got - want| <= tolerance (absolute); else a failure line naming what, where and by how much.
  template <class S> bool within(T got, T want, T tolerance, const char* what, const S& where, int index = -1) {
    ++report_.checks;
    if (std::abs(got - want) <= tolerance) return true; // false for a NaN
    fail(what, where, index, got, want, tolerance);
    return false;
  }
  template <class S> void require(bool ok, const char* what, const S& where) {
    ++report_.checks;
    if (!ok) fail(what, where, -1, T(0), T(0), T(-1));
  }
  void skip() noexcept { ++report_.skipped; }

  /// Central differences of f (a scalar or a vector) at x along each coordinate, at h and 2h
  /// combined so that the h^2 error cancels, into `d` (column k = derivative along k); false
  /// where the two disagree by more than the tolerance times max(|difference|, floor): a kink
  /// (or a curvature radius below the step) within 2h.
  template <class X, class F, class Out> bool differences(const X& x, F&& f, Out& d, T size, T floor) {
    const T h = step(size);
    bool smooth = true;
    for (int k = 0; k < x.size(); ++k) {
      X xp = x, xm = x, xp2 = x, xm2 = x;
      xp[k] += h;
      xm[k] -= h;
      xp2[k] += 2 * h;
      xm2[k] -= 2 * h;
      const auto d1 = ((f(xp) - f(xm)) / (2 * h)).eval();
      const auto d2 = ((f(xp2) - f(xm2)) / (4 * h)).eval();
      const T mag = std::max(T(d1.cwiseAbs().maxCoeff()), floor);
      if (!((d1 - d2).cwiseAbs().maxCoeff() <= tol_ * mag)) smooth = false;
      d.col(k) = (T(4) * d1 - d2) / T(3); // Richardson: the h^2 terms cancel
    }
    return smooth;
  }

private:
  template <class S> void fail(const char* what, const S& where, int index, T got, T want, T bound) {
    ++report_.failed;
    constexpr int per_kind = 3; // the first few of a kind say enough
    int& n = counts_[what];
    if (++n > per_kind) {
      if (n == per_kind + 1) report_.failures.push_back(std::string(what) + ": more failures not listed");
      return;
    }
    std::ostringstream o;
    o.precision(std::numeric_limits<T>::max_digits10);
    o << what << " at " << where;
    if (index >= 0) o << ", entry " << index;
    if (bound >= T(0)) o << ": got " << got << ", expected " << want << " (tolerance " << bound << ")";
    report_.failures.push_back(o.str());
  }

  CheckReport& report_;
  T scale_, tol_;
  std::map<std::string, int> counts_;
};

} // namespace detail
} // namespace icefrac::testing
