#pragma once
// icefrac-point's path file: a JSON object naming a material and a loading path (README.md in
// this folder documents every key). Reading it checks every key and value and reports every
// mistake at once, one line each, as `file:line: key: message` (`path.json:7: stages[2].strain.zz:
// must be a finite number, got 1e400`); array elements are counted from 1, as history.csv counts
// stages. nlohmann_json gives a position only for a syntax error, so a small scanner of the text
// (line_scan) records the line of every key and array element; it also catches the number
// literals nlohmann refuses or cannot hold (NaN, Infinity, 1e400), which it reports at their key
// and hands to nlohmann as null so that the rest of the file is still checked.
#include <icefrac/core/angle.hpp>
#include <icefrac/material/point_driver.hpp>
#include <icefrac/yield/hardening_curve.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace icefrac::point {

using T = double;

/// Every mistake of a file, one line each ("file:line: key: message").
struct PathFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Physical ranges of the path's values (README.md, "Ranges"): a small-strain point never sees a
/// total strain beyond 1, ice no stress beyond 10 GPa (its own Young's modulus; its strengths are
/// MPa), and 1e9 s is 32 years of loading.
inline constexpr T max_strain = 1, max_stress = 1e10, max_time = 1e9;

/// The cohesion's curve against kappa, the equivalent plastic strain (README.md, "Hardening").
using HardeningSpec = std::variant<LinearHardening<T>, ExponentialHardening<T>, TabulatedHardening<T>>;

/// TabulatedHardening's capacity: the most points a table may have.
inline constexpr std::size_t max_table_points = 16;

/// The material a path file asks for: every composition the library offers built-in.
struct MaterialSpec {
  std::string model = "elastic"; ///< "elastic" or "mohr_coulomb"
  T young = 9.5e9;               ///< E [Pa]
  T poisson = 0.3;               ///< nu [-]
  T cohesion = 0.5e6;            ///< c [Pa]
  T phi_deg = 30, psi_deg = 30;  ///< friction and dilation angles [deg]
  bool rounded = false;          ///< Abbo-Sloan corners and hyperbolic apex
  T transition_deg = 25;         ///< theta_T [deg] of the rounding
  T apex = 0;                    ///< hyperbolic apex rounding a [Pa]
  std::optional<T> sigma_T;      ///< tension cut-off [Pa]; none if absent
  bool rate_independent = false; ///< RateIndependent<Y> instead of Perzyna<Y, Flow>
  T gamma = 1e-6;                ///< Perzyna fluidity [1/(Pa s)], the unit of the API and the UMAT PROPS
  bool power_law = false;        ///< NormalizedPowerLaw Phi = F0 (F/F0)^N instead of Phi = F
  T F0 = 1e6, exponent = 1;      ///< its reference overstress [Pa] and exponent N [-]
  bool explicit_euler = false;   ///< ExplicitEuler instead of ImplicitReturn
  int substeps = 1, max_substeps = 100000; ///< ExplicitEuler's
  /// SofteningMohrCoulomb's cohesion c(kappa) (sharp corners, no cut-off, Phi = F); none if absent
  std::optional<HardeningSpec> hardening;
};

/// One reference check (README.md, "Checks"): a value at a step or a time, or the columns of a
/// reference CSV; it passes where |value - reference| <= tolerance + relative_tolerance |reference|
/// at every point compared.
struct CheckSpec {
  std::string where;                 ///< "checks[2]", for the messages
  bool from_file = false;            ///< a reference CSV, not one value
  std::string softening;             ///< softening check: the compression axis ("zz"), else empty
  std::optional<int> at_step;        ///< point check: at this step ...
  std::optional<T> at_time;          ///< ... or at this time [s], interpolated linearly between rows
  std::string column;                ///< point check: the history.csv column
  T value = 0;                       ///< point check: the expected value
  std::string reference;             ///< reference CSV, relative to the path file's folder
  std::vector<std::string> columns;  ///< its columns compared
  std::string match = "auto";        ///< "step", "time", or "auto": step if the CSV has a step column
  T tolerance = 0, relative_tolerance = 0;
};

struct PathFile {
  std::string name;
  int material_line = 1; ///< the line of "material", for the library's own range errors
  std::vector<CheckSpec> checks;
  MaterialSpec material;
  Sym6<T> initial_stress = Sym6<T>::Zero(); ///< Mandel [Pa]
  std::vector<PathStage<T>> stages;
  std::string plot_x = "eps_zz", plot_y = "sigma_zz_pa"; ///< history.csv columns
  nlohmann::json source;                                 ///< the file as read, for summary.json
};

/// Tensor component names in Mandel order; shears are tensor components (eps_xy = gamma_xy / 2).
inline constexpr std::array<const char*, 6> component_names{"xx", "yy", "zz", "yz", "zx", "xy"};

namespace detail {

inline std::string join(const std::set<std::string>& s) {
  std::string list;
  for (const auto& a : s) list += (list.empty() ? "" : ", ") + a;
  return list;
}

/// The lines of a file's keys and array elements, named as the messages name them
/// ("material.E", "stages[2].strain.zz"), and its number literals that are not finite doubles.
struct LineScan {
  std::map<std::string, int> lines;
  struct Bad {
    std::string where, literal;
    int line;
    std::size_t begin, end; ///< byte span in the text
  };
  std::vector<Bad> bad_numbers;
};

/// A tolerant walk over JSON text: it stops quietly at a syntax error (nlohmann reports it).
class LineScanner {
public:
  explicit LineScanner(const std::string& text) : s_(text) {}
  LineScan run() {
    ws();
    value("");
    return std::move(out_);
  }

private:
  const std::string& s_;
  std::size_t i_ = 0;
  int line_ = 1;
  LineScan out_;
  bool ok_ = true;

  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) line_ += s_[i_++] == '\n';
  }
  std::string string() {
    std::string v;
    ++i_; // the opening quote
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\' && i_ + 1 < s_.size()) v += s_[i_++];
      if (s_[i_] == '\n') ++line_;
      v += s_[i_++];
    }
    if (i_ >= s_.size()) ok_ = false;
    ++i_;
    return v;
  }
  void value(const std::string& where) {
    if (!ok_ || i_ >= s_.size()) return void(ok_ = false);
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      ws();
      while (ok_ && i_ < s_.size() && s_[i_] != '}') {
        if (s_[i_] != '"') return void(ok_ = false);
        const int at = line_;
        const std::string key = string();
        const std::string child = where.empty() ? key : where + "." + key;
        out_.lines.emplace(child, at);
        ws();
        if (i_ >= s_.size() || s_[i_] != ':') return void(ok_ = false);
        ++i_;
        ws();
        value(child);
        ws();
        if (i_ < s_.size() && s_[i_] == ',') ++i_, ws();
      }
      ++i_;
    } else if (c == '[') {
      ++i_;
      ws();
      for (int k = 1; ok_ && i_ < s_.size() && s_[i_] != ']'; ++k) {
        const std::string child = where + "[" + std::to_string(k) + "]";
        out_.lines.emplace(child, line_);
        value(child);
        ws();
        if (i_ < s_.size() && s_[i_] == ',') ++i_, ws();
      }
      ++i_;
    } else if (c == '"') {
      string();
    } else {
      const std::size_t b = i_;
      while (i_ < s_.size() && std::string(",]} \t\r\n").find(s_[i_]) == std::string::npos) ++i_;
      const std::string tok = s_.substr(b, i_ - b);
      if (tok == "true" || tok == "false" || tok == "null") return;
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      const bool json_number = !tok.empty() && (std::isdigit(static_cast<unsigned char>(tok[0])) || tok[0] == '-');
      if (end == tok.c_str() + tok.size() && json_number && std::isfinite(v)) return;
      // NaN, Infinity, 1e400: a number that is not a finite double (anything else: nlohmann's syntax error)
      if (end == tok.c_str() + tok.size() || tok == "NaN" || tok == "-NaN" || tok == "Infinity" || tok == "-Infinity")
        out_.bad_numbers.push_back({where, tok, line_, b, i_});
      else
        ok_ = false;
    }
  }
};

/// Collects the errors of one file.
class Diagnostics {
public:
  Diagnostics(std::string label, LineScan scan) : label_(std::move(label)), scan_(std::move(scan)) {}

  /// The line of `where`, or of its nearest enclosing key that the file has (a missing key: its object's).
  int line_of(std::string where) const {
    while (!where.empty()) {
      if (const auto it = scan_.lines.find(where); it != scan_.lines.end()) return it->second;
      const auto cut = where.find_last_of(".[");
      where = cut == std::string::npos ? std::string() : where.substr(0, cut);
    }
    return 1;
  }
  void error(const std::string& where, const std::string& message) {
    if (!reported_.insert(where).second) return; // one message per key (a bad literal is reported once)
    errors_.push_back(label_ + ":" + std::to_string(line_of(where)) + ": " + (where.empty() ? "(top level)" : where) + ": " + message);
  }
  void raw(const std::string& line) { errors_.push_back(line); }
  bool empty() const noexcept { return errors_.empty(); }
  void throw_if_any() const {
    if (errors_.empty()) return;
    std::string all;
    for (const auto& e : errors_) all += (all.empty() ? "" : "\n") + e;
    throw PathFileError(all);
  }

private:
  std::string label_;
  LineScan scan_;
  std::vector<std::string> errors_;
  std::set<std::string> reported_;
};

/// A number as written: the shortest %g form that reads back to the same double (-1e+10, 0.3).
inline std::string show(const nlohmann::json& j) {
  if (!j.is_number_float()) return j.dump();
  const T v = j.get<T>();
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

inline std::string at(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

inline bool object(Diagnostics& d, const nlohmann::json& j, const std::string& where, const std::set<std::string>& allowed) {
  if (!j.is_object()) {
    d.error(where, "expected an object, got " + j.dump());
    return false;
  }
  for (const auto& [k, v] : j.items())
    if (!allowed.count(k)) d.error(at(where, k), "unknown key (expected one of " + join(allowed) + ")");
  return true;
}

/// A finite number in [lo, hi] (the unit in `unit`), or nothing after an error.
inline std::optional<T> number(Diagnostics& d, const nlohmann::json& j, const std::string& where, T lo = -HUGE_VAL,
                               T hi = HUGE_VAL, const std::string& range = "") {
  if (!j.is_number()) {
    d.error(where, "must be a finite number, got " + j.dump());
    return std::nullopt;
  }
  const T v = j.get<T>();
  if (!(v >= lo && v <= hi)) {
    d.error(where, show(j) + " is out of range " + range);
    return std::nullopt;
  }
  return v;
}

inline void number_or(Diagnostics& d, const nlohmann::json& j, const char* key, const std::string& where, T& out,
                      T lo = -HUGE_VAL, T hi = HUGE_VAL, const std::string& range = "") {
  if (j.contains(key))
    if (const auto v = number(d, j.at(key), at(where, key), lo, hi, range)) out = *v;
}

inline std::optional<std::string> string(Diagnostics& d, const nlohmann::json& j, const std::string& where,
                                         const std::set<std::string>& choices = {}) {
  if (!j.is_string()) {
    d.error(where, "expected a string" + (choices.empty() ? "" : " (one of " + join(choices) + ")") + ", got " + j.dump());
    return std::nullopt;
  }
  const auto v = j.get<std::string>();
  if (!choices.empty() && !choices.count(v)) {
    d.error(where, "\"" + v + "\" is not one of " + join(choices));
    return std::nullopt;
  }
  return v;
}

inline int integer(Diagnostics& d, const nlohmann::json& j, const std::string& where, long lo, long hi, int fallback) {
  if (!j.is_number_integer() || j.get<long>() < lo || j.get<long>() > hi) {
    d.error(where, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
    return fallback;
  }
  return j.get<int>();
}

/// {"xx": v, "xy": v, ...} into Mandel slots (shears times sqrt 2); marks the slots it set.
inline void components(Diagnostics& d, const nlohmann::json& j, const std::string& where, Sym6<T>& out, std::array<bool, 6>& set,
                       T bound, const std::string& range) {
  if (!j.is_object()) return d.error(where, "expected an object of components xx yy zz yz zx xy, got " + j.dump());
  for (const auto& [k, v] : j.items()) {
    int slot = -1;
    for (int i = 0; i < 6; ++i)
      if (k == component_names[std::size_t(i)]) slot = i;
    if (slot < 0) {
      d.error(at(where, k), "unknown component (expected xx, yy, zz, yz, zx, xy)");
      continue;
    }
    if (set[std::size_t(slot)]) d.error(at(where, k), "component given twice (strain and stress)");
    set[std::size_t(slot)] = true;
    if (const auto x = number(d, v, at(where, k), -bound, bound, range)) out[slot] = *x * (slot >= 3 ? sqrt2<T> : T(1));
  }
}

/// material.hardening: the curve c(kappa), built here so that the kernels' own range checks
/// (ParameterError) are reported at the key they concern; the initial cohesion of "linear" and
/// "exponential" is material.c, a table's is its first point.
inline std::optional<HardeningSpec> hardening(Diagnostics& d, const nlohmann::json& j, const std::string& w, T cohesion) {
  const std::map<std::string, std::set<std::string>> keys{
      {"linear", {"modulus", "bound"}}, {"exponential", {"residual", "kappa_scale"}}, {"tabulated", {"points"}}};
  if (!object(d, j, w, {"curve", "modulus", "bound", "residual", "kappa_scale", "points"})) return std::nullopt;
  if (!j.contains("curve")) {
    d.error(at(w, "curve"), "missing (\"linear\", \"exponential\" or \"tabulated\")");
    return std::nullopt;
  }
  const auto curve = string(d, j.at("curve"), at(w, "curve"), {"linear", "exponential", "tabulated"});
  if (!curve) return std::nullopt;
  const std::string with = "with \"curve\": \"" + *curve + "\"";
  for (const auto& [k, v] : j.items())
    if (k != "curve" && !keys.at(*curve).count(k)) d.error(at(w, k), "not a parameter " + with + " (expected " + join(keys.at(*curve)) + ")");
  const auto required = [&](const char* k, const std::string& what) -> std::optional<T> {
    if (j.contains(k)) return number(d, j.at(k), at(w, k));
    d.error(at(w, k), "missing (" + what + ", required " + with + ")");
    return std::nullopt;
  };
  // the kernel's range check names its parameter: the initial cohesion is material.c
  const auto built = [&](auto make) -> std::optional<HardeningSpec> {
    try {
      return HardeningSpec(make());
    } catch (const ParameterError& e) {
      d.error(e.parameter() == "initial" ? std::string("material.c") : at(w, e.parameter()), e.what());
      return std::nullopt;
    }
  };
  if (*curve == "linear") {
    const auto modulus = required("modulus", "dc/dkappa [Pa]");
    std::optional<T> bound; // by default softening ends at c = 0, hardening has no cap
    if (modulus) bound = *modulus < 0 ? T(0) : std::numeric_limits<T>::infinity();
    if (j.contains("bound")) bound = number(d, j.at("bound"), at(w, "bound"));
    if (!modulus || !bound) return std::nullopt;
    return built([&] { return LinearHardening<T>(cohesion, *modulus, *bound); });
  }
  if (*curve == "exponential") {
    const auto residual = required("residual", "the residual cohesion [Pa]");
    const auto scale = required("kappa_scale", "the kappa over which 63 % of the change happens [-]");
    if (!residual || !scale) return std::nullopt;
    return built([&] { return ExponentialHardening<T>(cohesion, *residual, *scale); });
  }
  const std::string wp = at(w, "points");
  if (!j.contains("points")) {
    d.error(wp, "missing ([[kappa, c], ...], required " + with + ")");
    return std::nullopt;
  }
  const auto& pts = j.at("points");
  if (!pts.is_array() || pts.empty()) {
    d.error(wp, "expected a non-empty array of [kappa, c] points, got " + pts.dump());
    return std::nullopt;
  }
  if (pts.size() > max_table_points) {
    d.error(wp, std::to_string(pts.size()) + " points, at most " + std::to_string(max_table_points) + " (TabulatedHardening's capacity)");
    return std::nullopt;
  }
  std::vector<std::pair<T, T>> table;
  bool ok = true;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const std::string wk = wp + "[" + std::to_string(k + 1) + "]";
    const auto& q = pts[k];
    if (!q.is_array() || q.size() != 2) {
      d.error(wk, "expected a point [kappa, c] ([-], [Pa]), got " + q.dump());
      ok = false;
      continue;
    }
    const auto kappa = number(d, q[0], wk + "[1]"), c = number(d, q[1], wk + "[2]");
    if (!kappa || !c) {
      ok = false;
      continue;
    }
    // the table's good points so far and this one: the kernel's checks (first kappa 0, kappa
    // strictly increasing, c a strength) name this point if it breaks them
    auto longer = table;
    longer.emplace_back(*kappa, *c);
    try {
      (void)TabulatedHardening<T>(longer);
      table = std::move(longer);
    } catch (const ParameterError& e) {
      d.error(wk, e.what());
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return HardeningSpec(TabulatedHardening<T>(table));
}

inline MaterialSpec material(Diagnostics& d, const nlohmann::json& j) {
  MaterialSpec m;
  const std::string w = "material";
  const std::set<std::string> keys{"model", "E", "nu", "c", "phi_deg", "psi_deg", "corners", "transition_deg", "apex", "sigma_T",
                                   "flow", "gamma_per_Pa_s", "overstress", "F0", "exponent", "integrator", "substeps",
                                   "max_substeps", "hardening"};
  if (!j.is_object()) {
    d.error(w, "expected an object, got " + j.dump());
    return m;
  }
  if (j.contains("gamma_per_MPa_s"))
    d.error(at(w, "gamma_per_MPa_s"), "renamed gamma_per_Pa_s, in 1/(Pa s) like the API and the UMAT PROPS: "
                                      "gamma_per_Pa_s = 1e-6 * gamma_per_MPa_s (10 1/(MPa s) is 1e-5 1/(Pa s))");
  for (const auto& [k, v] : j.items())
    if (!keys.count(k) && k != "gamma_per_MPa_s") d.error(at(w, k), "unknown key (expected one of " + join(keys) + ")");
  if (!j.contains("model")) d.error(at(w, "model"), "missing (\"elastic\" or \"mohr_coulomb\")");
  else if (const auto s = string(d, j.at("model"), at(w, "model"), {"elastic", "mohr_coulomb"})) m.model = *s;
  number_or(d, j, "E", w, m.young);
  number_or(d, j, "nu", w, m.poisson);
  const auto only = [&](const char* key, bool allowed, const std::string& why) {
    if (j.contains(key) && !allowed) d.error(at(w, key), why);
  };
  if (m.model == "elastic") {
    for (const auto& k : keys)
      if (k != "model" && k != "E" && k != "nu") only(k.c_str(), false, "not a parameter of the elastic model");
    return m;
  }
  number_or(d, j, "c", w, m.cohesion);
  number_or(d, j, "phi_deg", w, m.phi_deg);
  m.psi_deg = m.phi_deg;
  number_or(d, j, "psi_deg", w, m.psi_deg);
  if (j.contains("corners"))
    if (const auto s = string(d, j.at("corners"), at(w, "corners"), {"sharp", "rounded"})) m.rounded = *s == "rounded";
  only("transition_deg", m.rounded, "only with \"corners\": \"rounded\"");
  only("apex", m.rounded, "only with \"corners\": \"rounded\"");
  number_or(d, j, "transition_deg", w, m.transition_deg);
  number_or(d, j, "apex", w, m.apex);
  if (j.contains("sigma_T"))
    if (const auto v = number(d, j.at("sigma_T"), at(w, "sigma_T"))) m.sigma_T = *v;
  if (j.contains("flow"))
    if (const auto s = string(d, j.at("flow"), at(w, "flow"), {"perzyna", "rate_independent"})) m.rate_independent = *s == "rate_independent";
  if (m.rate_independent) {
    for (const char* k : {"gamma_per_Pa_s", "overstress", "F0", "exponent"}) only(k, false, "not a parameter of \"flow\": \"rate_independent\"");
  } else if (!j.contains("gamma_per_Pa_s")) {
    if (!j.contains("gamma_per_MPa_s")) // (that one is reported above, with the conversion)
    d.error(at(w, "gamma_per_Pa_s"), "missing (Perzyna fluidity [1/(Pa s)], required with \"flow\": \"perzyna\")");
  } else {
    number_or(d, j, "gamma_per_Pa_s", w, m.gamma, 0, HUGE_VAL, "[0, inf) 1/(Pa s)");
  }
  if (j.contains("overstress"))
    if (const auto s = string(d, j.at("overstress"), at(w, "overstress"), {"linear", "power"})) m.power_law = *s == "power";
  only("F0", m.power_law, "only with \"overstress\": \"power\"");
  only("exponent", m.power_law, "only with \"overstress\": \"power\"");
  if (m.power_law)
    for (const char* k : {"F0", "exponent"})
      if (!j.contains(k)) d.error(at(w, k), "missing (required with \"overstress\": \"power\")");
  number_or(d, j, "F0", w, m.F0);
  number_or(d, j, "exponent", w, m.exponent);
  if (j.contains("integrator"))
    if (const auto s = string(d, j.at("integrator"), at(w, "integrator"), {"implicit", "explicit_euler"}))
      m.explicit_euler = *s == "explicit_euler";
  if (m.explicit_euler && m.rate_independent)
    d.error(at(w, "integrator"), "\"explicit_euler\" integrates Perzyna flow; the rate-independent limit needs \"implicit\"");
  only("substeps", m.explicit_euler, "only with \"integrator\": \"explicit_euler\"");
  only("max_substeps", m.explicit_euler, "only with \"integrator\": \"explicit_euler\"");
  if (j.contains("substeps")) m.substeps = integer(d, j.at("substeps"), at(w, "substeps"), 1, 10000000, m.substeps);
  if (j.contains("max_substeps")) m.max_substeps = integer(d, j.at("max_substeps"), at(w, "max_substeps"), 1, 100000000, m.max_substeps);
  if (m.explicit_euler && m.max_substeps < m.substeps) d.error(at(w, "max_substeps"), "below substeps");
  if (j.contains("hardening")) { // SofteningMohrCoulomb: the sharp pyramid, no cut-off, Phi = F
    const auto& h = j.at("hardening");
    if (h.is_object() && h.contains("curve") && h.at("curve") == "tabulated")
      only("c", false, "not with a tabulated \"hardening\": its first point [0, c] is the initial cohesion");
    if (m.rounded) d.error(at(w, "corners"), "\"rounded\" cannot harden: the softening Mohr-Coulomb is the sharp pyramid (\"sharp\")");
    only("sigma_T", false, "not with \"hardening\": the tension cut-off takes no hardening surface");
    if (m.power_law) d.error(at(w, "overstress"), "\"power\" not with \"hardening\", which flows with Phi = F (\"linear\")");
    m.hardening = hardening(d, h, at(w, "hardening"), m.cohesion);
  }
  return m;
}

inline bool numeric_column(const std::vector<std::string>& columns, const std::string& c) {
  return c != "status" && (columns.empty() || std::find(columns.begin(), columns.end(), c) != columns.end());
}

inline CheckSpec check_spec(Diagnostics& d, const nlohmann::json& j, const std::string& w, const PathFile& p,
                            const std::vector<std::string>& columns) {
  CheckSpec c;
  c.where = w;
  if (!object(d, j, w, {"at_step", "at_time", "column", "value", "reference", "columns", "match", "softening", "tolerance",
                        "relative_tolerance"}))
    return c;
  c.from_file = j.contains("reference");
  const auto not_here = [&](std::initializer_list<const char*> keys, const std::string& why) {
    for (const char* k : keys)
      if (j.contains(k)) d.error(at(w, k), why);
  };
  const auto column = [&](const nlohmann::json& v, const std::string& where) -> std::string {
    const auto s = string(d, v, where);
    if (s && !numeric_column(columns, *s)) d.error(where, "\"" + *s + "\" is not a numeric column of history.csv");
    return s.value_or("");
  };
  if (j.contains("softening")) {
    // every flowing row against the closed form of uniaxial softening (checks.hpp)
    not_here({"at_step", "at_time", "column", "value", "reference", "columns", "match"},
             "not a key of a softening check (\"softening\" is given)");
    not_here({"tolerance"}, "a softening check compares a stress [Pa] and kappa [-]: give relative_tolerance alone");
    if (!j.contains("relative_tolerance")) d.error(at(w, "relative_tolerance"), "missing (a softening check is relative)");
    if (const auto s = string(d, j.at("softening"), at(w, "softening"), {"xx", "yy", "zz"})) c.softening = *s;
    const auto& src = p.source; // the block as given: a mistake inside it is reported there
    const bool given = src.contains("material") && src.at("material").is_object() && src.at("material").contains("hardening");
    if (!given || p.material.explicit_euler)
      d.error(at(w, "softening"), "the closed form is backward Euler's softening: it needs material.hardening and "
                                  "material.integrator \"implicit\"");
  } else if (c.from_file) {
    not_here({"at_step", "at_time", "column", "value"}, "not a key of a reference check (\"reference\" is given)");
    if (const auto s = string(d, j.at("reference"), at(w, "reference"))) c.reference = *s;
    if (!j.contains("columns") || !j.at("columns").is_array() || j.at("columns").empty())
      d.error(at(w, "columns"), "expected a non-empty array of history.csv columns");
    else
      for (std::size_t k = 0; k < j.at("columns").size(); ++k)
        c.columns.push_back(column(j.at("columns")[k], at(w, "columns") + "[" + std::to_string(k + 1) + "]"));
    if (j.contains("match"))
      if (const auto s = string(d, j.at("match"), at(w, "match"), {"step", "time"})) c.match = *s;
  } else {
    not_here({"columns", "match"}, "only with \"reference\"");
    if (j.contains("at_step") == j.contains("at_time")) d.error(at(w, "at_step"), "give one of at_step, at_time (or a reference)");
    int total = 0;
    for (const auto& st : p.stages) total += st.steps;
    if (j.contains("at_step")) c.at_step = integer(d, j.at("at_step"), at(w, "at_step"), 0, total, 0);
    const T end = p.stages.empty() ? T(0) : p.stages.back().end_time;
    if (j.contains("at_time"))
      if (const auto v = number(d, j.at("at_time"), at(w, "at_time"), 0, end, "[0, the last stage's end_time]")) c.at_time = *v;
    if (!j.contains("column")) d.error(at(w, "column"), "missing (a history.csv column)");
    else c.column = column(j.at("column"), at(w, "column"));
    if (!j.contains("value")) d.error(at(w, "value"), "missing (the expected value)");
    else if (const auto v = number(d, j.at("value"), at(w, "value"))) c.value = *v;
  }
  if (!j.contains("tolerance") && !j.contains("relative_tolerance") && c.softening.empty())
    d.error(at(w, "tolerance"), "missing (give tolerance, relative_tolerance or both)");
  number_or(d, j, "tolerance", w, c.tolerance, 0, HUGE_VAL, "[0, inf)");
  number_or(d, j, "relative_tolerance", w, c.relative_tolerance, 0, HUGE_VAL, "[0, inf)");
  return c;
}

/// "file:3:47: syntax error ..." from nlohmann's "[json.exception.parse_error.101] parse error at line 3, column 47: syntax error ...".
inline std::string syntax_message(const std::string& label, const std::string& what) {
  const auto p = what.find("line ");
  const auto c = what.find(", column ", p);
  const auto colon = what.find(": ", c);
  if (p == std::string::npos || c == std::string::npos || colon == std::string::npos) return label + ": " + what;
  return label + ":" + what.substr(p + 5, c - p - 5) + ":" + what.substr(c + 9, colon - c - 9) + ": " + what.substr(colon + 2);
}

} // namespace detail

/// The material part alone (icefrac-point-check reads it from summary.json's copy of the input).
inline MaterialSpec material_spec(const nlohmann::json& j, const std::string& label = "summary.json") {
  detail::Diagnostics d(label, {});
  const MaterialSpec m = detail::material(d, j);
  d.throw_if_any();
  return m;
}

/// Reads a path file from its text; `label` (the file name) starts every error message.
/// `columns`, when given, are the names plot.x and plot.y may take (history.csv's).
inline PathFile parse_path(const std::string& text, const std::string& label, const std::vector<std::string>& columns = {}) {
  using namespace detail;
  PathFile p;
  LineScan scan = LineScanner(text).run();
  std::string cleaned = text; // the bad literals as null, from the back so that the spans hold
  for (auto it = scan.bad_numbers.rbegin(); it != scan.bad_numbers.rend(); ++it) cleaned.replace(it->begin, it->end - it->begin, "null");
  const auto bad = scan.bad_numbers;
  Diagnostics d(label, std::move(scan));
  for (const auto& b : bad) d.error(b.where, "must be a finite number, got " + b.literal);
  try {
    p.source = nlohmann::json::parse(cleaned);
  } catch (const nlohmann::json::exception& e) { // a syntax error: nlohmann names line and column
    d.raw(syntax_message(label, e.what()));
    d.throw_if_any();
  }
  const auto& j = p.source;
  if (!object(d, j, "", {"name", "material", "initial_stress", "stages", "plot", "checks"})) d.throw_if_any();
  if (j.contains("name"))
    if (const auto s = string(d, j.at("name"), "name")) p.name = *s;
  if (p.name.empty()) p.name = "path";
  if (!j.contains("material")) d.error("material", "missing");
  else p.material = material(d, j.at("material"));
  p.material_line = d.line_of("material");
  std::vector<std::string> cols = columns; // history.csv has its kappa column only when the material hardens
  if (!p.material.hardening) std::erase(cols, std::string("kappa"));
  const std::string stress_range = "[-1e10, 1e10] Pa", strain_range = "[-1, 1]";
  if (j.contains("initial_stress")) {
    std::array<bool, 6> set{};
    components(d, j.at("initial_stress"), "initial_stress", p.initial_stress, set, max_stress, stress_range);
  }
  if (!j.contains("stages") || !j.at("stages").is_array() || j.at("stages").empty()) {
    d.error("stages", "expected a non-empty array of stages");
  } else {
    T t = 0;
    for (std::size_t k = 0; k < j.at("stages").size(); ++k) {
      const auto& s = j.at("stages")[k];
      const std::string where = "stages[" + std::to_string(k + 1) + "]";
      PathStage<T> st;
      if (!object(d, s, where, {"end_time", "steps", "strain", "stress"})) continue;
      if (!s.contains("end_time")) d.error(at(where, "end_time"), "missing (time at the stage's end [s])");
      else if (const auto v = number(d, s.at("end_time"), at(where, "end_time"), 0, max_time, "[0, 1e9] s")) {
        st.end_time = *v;
        if (st.end_time < t) d.error(at(where, "end_time"), s.at("end_time").dump() + " is before the previous stage's end");
        t = std::max(t, st.end_time);
      }
      if (!s.contains("steps")) d.error(at(where, "steps"), "missing (an integer in [1, 10000000])");
      else st.steps = integer(d, s.at("steps"), at(where, "steps"), 1, 10000000, 1);
      // a component named under neither key is stress-free (held at zero stress)
      std::array<bool, 6> set{};
      st.control = all_stress;
      Sym6<T> strain = Sym6<T>::Zero(), stress = Sym6<T>::Zero();
      if (s.contains("strain")) components(d, s.at("strain"), at(where, "strain"), strain, set, max_strain, strain_range);
      for (int i = 0; i < 6; ++i)
        if (set[std::size_t(i)]) st.control[std::size_t(i)] = Control::strain;
      if (s.contains("stress")) components(d, s.at("stress"), at(where, "stress"), stress, set, max_stress, stress_range);
      for (int i = 0; i < 6; ++i) st.target[i] = st.control[std::size_t(i)] == Control::strain ? strain[i] : stress[i];
      p.stages.push_back(st);
    }
  }
  if (j.contains("plot") && object(d, j.at("plot"), "plot", {"x", "y"})) {
    if (j.at("plot").contains("x"))
      if (const auto s = string(d, j.at("plot").at("x"), "plot.x")) p.plot_x = *s;
    if (j.at("plot").contains("y"))
      if (const auto s = string(d, j.at("plot").at("y"), "plot.y")) p.plot_y = *s;
    if (!cols.empty())
      for (const auto& [key, name] : {std::pair{"plot.x", p.plot_x}, std::pair{"plot.y", p.plot_y}})
        if (std::find(cols.begin(), cols.end(), name) == cols.end())
          d.error(key, "\"" + name + "\" is not a column of history.csv");
  }
  if (j.contains("checks")) {
    if (!j.at("checks").is_array()) d.error("checks", "expected an array of checks");
    else
      for (std::size_t k = 0; k < j.at("checks").size(); ++k)
        p.checks.push_back(check_spec(d, j.at("checks")[k], "checks[" + std::to_string(k + 1) + "]", p, cols));
  }
  d.throw_if_any();
  return p;
}

inline PathFile read_path(const std::string& file, const std::vector<std::string>& columns = {}) {
  std::ifstream in(file);
  if (!in) throw PathFileError(file + ": cannot read");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_path(text, file, columns);
}

} // namespace icefrac::point
