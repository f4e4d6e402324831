#pragma once
// icefrac-point as a test tool (README.md here, "Checks" and "Tangent check"): the path file's
// reference checks evaluated on the run's rows, and the consistent tangent held against central
// finite differences of the update.
#include "path_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace icefrac::point {

/// Rows of numbers under named columns (history.csv in memory, or a reference CSV).
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<T>> rows;
  int index(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : int(it - names.begin());
  }
};

/// A reference CSV: a header of column names, then numbers; every mistake at once, file:line.
inline Table read_reference(const std::filesystem::path& file, const CheckSpec& c, const std::string& label) {
  std::ifstream in(file);
  if (!in) throw PathFileError(label + ": " + c.where + ".reference: cannot read " + file.string());
  Table t;
  std::string line, cell, errors;
  std::getline(in, line);
  for (std::stringstream ss(line); std::getline(ss, cell, ',');) t.names.push_back(cell);
  const auto err = [&](int at, const std::string& m) { errors += (errors.empty() ? "" : "\n") + file.string() + ":" + std::to_string(at) + ": " + m; };
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<T> row;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const T v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(v)) err(n, "column " + std::to_string(row.size() + 1) + ": \"" + cell + "\" is not a finite number");
      row.push_back(v);
    }
    if (row.size() != t.names.size()) err(n, std::to_string(row.size()) + " values under " + std::to_string(t.names.size()) + " columns");
    t.rows.push_back(row);
  }
  if (t.rows.empty()) err(1, "no rows");
  const bool by_step = c.match == "step" || (c.match == "auto" && t.index("step") >= 0);
  if (by_step && t.index("step") < 0) err(1, "no step column (" + c.where + ".match is \"step\")");
  if (!by_step && t.index("time_s") < 0) err(1, "neither a step nor a time_s column to match the rows by");
  for (const auto& col : c.columns)
    if (t.index(col) < 0) err(1, "no column \"" + col + "\" (" + c.where + ".columns)");
  if (!errors.empty()) throw PathFileError(errors);
  return t;
}

/// The worst point of a check: where |value - reference| used most of its tolerance.
struct Worst {
  std::string column;
  int step = -1;                                   ///< the row, or the row after the time interpolated at
  T time = std::numeric_limits<T>::quiet_NaN();    ///< [s]
  T value = 0, reference = 0, difference = 0, tolerance = 0;
  T ratio = -1;                                    ///< difference / tolerance
  bool interpolated = false;
};

struct CheckResult {
  const CheckSpec* spec = nullptr;
  bool passed = true;
  int compared = 0;
  Worst worst;
  std::string note; ///< why nothing could be compared (a time the run did not reach)
};

/// Evaluates the checks on the history (one row per step, step 0 first) of a run of `material`.
class CheckRunner {
public:
  CheckRunner(const Table& history, std::map<const CheckSpec*, Table> references, const MaterialSpec& material)
      : h_(history), refs_(std::move(references)), m_(material) {}

  CheckResult run(const CheckSpec& c) const {
    CheckResult r;
    r.spec = &c;
    if (!c.softening.empty()) {
      softening(r, c);
    } else if (!c.from_file) {
      if (c.at_step) compare(r, c, c.column, *c.at_step, std::nullopt, c.value);
      else compare(r, c, c.column, -1, c.at_time, c.value);
    } else {
      const Table& ref = refs_.at(&c);
      const int is = ref.index("step"), it = ref.index("time_s");
      const bool by_step = c.match == "step" || (c.match == "auto" && is >= 0);
      for (const auto& row : ref.rows)
        for (const auto& col : c.columns) {
          const T want = row[std::size_t(ref.index(col))];
          if (by_step) compare(r, c, col, int(std::lround(row[std::size_t(is)])), std::nullopt, want);
          else compare(r, c, col, -1, row[std::size_t(it)], want);
        }
    }
    return r;
  }

private:
  const Table& h_;
  std::map<const CheckSpec*, Table> refs_;
  const MaterialSpec& m_;

  /// Uniaxial compression along an axis past the peak of a softening Mohr-Coulomb (the other
  /// normal stresses held at 0). The stress sits on the triaxial-compression edge, sigma_1 =
  /// sigma_2 = 0 > sigma_3 the axial stress, where both planes flow alike, lambda each:
  ///   d eps_p = lambda ((1 + sin psi)/2, (1 + sin psi)/2, -(1 - sin psi)),   kappa = rho lambda,
  ///   rho = sqrt(2/3) |((1 + sin psi)/2, (1 + sin psi)/2, -(1 - sin psi))|,
  /// and -(1 - sin phi)/2 sigma_3 - c(kappa) cos phi = F, the overstress: 0 rate-independent;
  /// for Perzyna with Phi = F by backward Euler, F = 2 d lambda / (gamma dt) over the step, both
  /// planes' multipliers. So at every row that has flowed (kappa > 0) two closed forms hold:
  /// sigma_3 = -2 (c(kappa) cos(phi) + F) / (1 - sin(phi)) at the row's kappa (the curve and the
  /// surface), and kappa = rho |eps_p,axial| / (1 - sin psi) (kappa's evolution against the flow
  /// direction); both are compared. Backward Euler is exact on this path (the flow direction is
  /// constant, kappa taken at the step's end): only rounding separates them.
  void softening(CheckResult& r, const CheckSpec& c) const {
    const T sin_phi = std::sin(deg(m_.phi_deg)), cos_phi = std::cos(deg(m_.phi_deg)), sin_psi = std::sin(deg(m_.psi_deg));
    const T a = (1 + sin_psi) / 2, b = 1 - sin_psi, rho = std::sqrt(T(2) / 3 * (2 * a * a + b * b));
    const int kk = h_.index("kappa"), ke = h_.index("eps_p_" + c.softening), kt = h_.index("time_s");
    for (std::size_t n = 0; n < h_.rows.size(); ++n) {
      const T kappa = h_.rows[n][std::size_t(kk)];
      if (!(kappa > 0)) continue;
      const T cohesion = std::visit([&](const auto& curve) { return curve.value(kappa); }, *m_.hardening);
      T F = 0;
      if (!m_.rate_independent && n > 0) {
        const T dt = h_.rows[n][std::size_t(kt)] - h_.rows[n - 1][std::size_t(kt)];
        F = dt > 0 ? 2 * (kappa - h_.rows[n - 1][std::size_t(kk)]) / (rho * m_.gamma * dt) : T(0);
      }
      compare(r, c, "sigma_" + c.softening + "_pa", int(n), std::nullopt, -2 * (cohesion * cos_phi + F) / (1 - sin_phi));
      compare(r, c, "kappa", int(n), std::nullopt, rho * std::abs(h_.rows[n][std::size_t(ke)]) / b);
    }
    if (r.compared == 0) unreached(r, "no row flowed (kappa is 0 at every step)");
  }

  /// The history's value of `col` at a step, or at a time: the last row at that time if there is
  /// one (a stage of zero duration repeats its start time), else linear between the rows around it.
  void compare(CheckResult& r, const CheckSpec& c, const std::string& col, int step, std::optional<T> time, T want) const {
    const int k = h_.index(col), kt = h_.index("time_s");
    Worst w;
    w.column = col;
    if (time) {
      w.time = *time;
      const auto after = std::lower_bound(h_.rows.begin(), h_.rows.end(), *time, [&](const auto& row, T t) { return row[std::size_t(kt)] < t; });
      if (after == h_.rows.end()) return unreached(r, "time " + std::to_string(*time) + " s is past the last row");
      std::size_t n = std::size_t(after - h_.rows.begin());
      if ((*after)[std::size_t(kt)] == *time) {
        while (n + 1 < h_.rows.size() && h_.rows[n + 1][std::size_t(kt)] == *time) ++n;
        w.value = h_.rows[n][std::size_t(k)];
      } else {
        const auto& a = h_.rows[n - 1];
        const auto& b = h_.rows[n];
        const T f = (*time - a[std::size_t(kt)]) / (b[std::size_t(kt)] - a[std::size_t(kt)]);
        w.value = a[std::size_t(k)] + (b[std::size_t(k)] - a[std::size_t(k)]) * f;
        w.interpolated = true;
      }
      w.step = int(n);
    } else {
      if (step < 0 || std::size_t(step) >= h_.rows.size()) return unreached(r, "step " + std::to_string(step) + " was not reached");
      w.step = step;
      w.time = h_.rows[std::size_t(step)][std::size_t(kt)];
      w.value = h_.rows[std::size_t(step)][std::size_t(k)];
    }
    w.reference = want;
    w.difference = std::abs(w.value - want);
    w.tolerance = c.tolerance + c.relative_tolerance * std::abs(want);
    w.ratio = w.difference == 0 ? T(0) : w.difference / w.tolerance; // NaN or Inf fail below
    ++r.compared;
    if (!(w.ratio <= 1)) r.passed = false;
    if (!(w.ratio <= r.worst.ratio)) r.worst = w;
  }
  static void unreached(CheckResult& r, const std::string& why) {
    r.passed = false;
    if (r.note.empty()) r.note = why;
  }
};

/// "checks[1]: sigma_zz_pa at time 21 s (step 205): value -1.2e7, reference -1.3e7, |difference| 1e6 > tolerance 1e3".
inline std::string describe(const CheckResult& r) {
  const Worst& w = r.worst;
  char buf[512];
  if (r.compared == 0 || w.ratio < 0) return r.spec->where + ": " + r.note;
  std::snprintf(buf, sizeof buf, "%s: %s at time %.10g s (%s %d): value %.10g, reference %.10g, |difference| %.3g %s tolerance %.3g%s%s",
                r.spec->where.c_str(), w.column.c_str(), w.time, w.interpolated ? "interpolated up to step" : "step", w.step, w.value,
                w.reference, w.difference, w.ratio <= 1 ? "<=" : ">", w.tolerance, r.note.empty() ? "" : "; ", r.note.c_str());
  return buf;
}

inline nlohmann::json to_json(const CheckResult& r) {
  nlohmann::json j;
  j["check"] = r.spec->where;
  j["kind"] = !r.spec->softening.empty() ? "softening " + r.spec->softening
              : r.spec->from_file         ? "reference " + r.spec->reference
                                          : std::string(r.spec->at_step ? "at_step" : "at_time");
  j["passed"] = r.passed;
  j["points_compared"] = r.compared;
  if (!r.note.empty()) j["note"] = r.note;
  if (r.worst.ratio >= 0)
    j["worst"] = {{"column", r.worst.column}, {"step", r.worst.step}, {"time_s", r.worst.time}, {"value", r.worst.value},
                  {"reference", r.worst.reference}, {"difference", r.worst.difference}, {"tolerance", r.worst.tolerance},
                  {"interpolated", r.worst.interpolated}};
  return j;
}

/// --check-tangent: at every step, the material's tangent d sigma / d (strain increment) at the
/// accepted increment against central differences of its update from the step's start state,
///   C_fd e_j = (sigma(de + h e_j) - sigma(de - h e_j)) / (2 h).
/// The central difference errs by h^2 |sigma'''|/6 (truncation) plus eps |sigma| / h (rounding of
/// the stresses); with the strain scale s = max(|de|_inf, |sigma|_inf / |C|_max) over which the
/// update bends, h = cbrt(eps) s balances the two at eps^(2/3) |C| (3.7e-11 in double). The
/// material's own return is iterative for the rounded surface, stopping at 256 eps of the stress
/// scale: that noise, divided by h, is 256 eps^(2/3) |C|. The tolerance, 4096 eps^(2/3) = 1.5e-7
/// relative to |C|_max, sits above both by a factor 16 and far below a wrong tangent (a lost
/// plastic correction is of order 1). Steps where the +-h perturbations change whether the
/// update flows (the onset of yield, the end of it) straddle a kink of sigma(de), where no
/// derivative exists: they are counted, not compared.
struct TangentStage {
  int checked = 0, kinks = 0;
  T worst = 0;        ///< max |C_fd - C| / |C|_max over the steps checked
  int worst_step = -1;
  int row = 0, col = 0; ///< Mandel component of the worst entry
};

template <class S> S tangent_tolerance() { return S(4096) * std::cbrt(std::numeric_limits<S>::epsilon() * std::numeric_limits<S>::epsilon()); }

template <class M, class State>
void check_tangent(const M& mat, const State& start, const Sym6<T>& de, T dt, T perturbation, int step, TangentStage& out) {
  const auto base = mat.update_with_tangent(start, de, dt);
  Mat6<T> C = base.tangent;
  C(0, 0) += perturbation * C.cwiseAbs().maxCoeff(); // the self-test of this check (--perturb-tangent)
  const T cmax = std::max(base.tangent.cwiseAbs().maxCoeff(), std::numeric_limits<T>::min());
  const T s = std::max({de.template lpNorm<Eigen::Infinity>(), start.stress.template lpNorm<Eigen::Infinity>() / cmax,
                        base.state.stress.template lpNorm<Eigen::Infinity>() / cmax, std::numeric_limits<T>::min()});
  const T h = std::cbrt(std::numeric_limits<T>::epsilon()) * s;
  Mat6<T> fd;
  for (int j = 0; j < 6; ++j) {
    Sym6<T> up = de, down = de;
    up[j] += h;
    down[j] -= h;
    const auto rp = mat.update(start, up, dt), rm = mat.update(start, down, dt);
    if (!succeeded(rp.status) || !succeeded(rm.status) || rp.plastic != base.plastic || rm.plastic != base.plastic) {
      ++out.kinks;
      return;
    }
    fd.col(j) = (rp.state.stress - rm.state.stress) / (up[j] - down[j]);
  }
  ++out.checked;
  Eigen::Index i = 0, k = 0;
  const T rel = (fd - C).cwiseAbs().maxCoeff(&i, &k) / cmax;
  if (!(rel <= out.worst)) out.worst = rel, out.worst_step = step, out.row = int(i), out.col = int(k);
}

} // namespace icefrac::point
