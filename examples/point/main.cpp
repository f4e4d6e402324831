// icefrac-point: one material point driven along a loading path, as MFront's MTest drives a
// behaviour (include/icefrac/material/point_driver.hpp). The path file (README.md here) names
// the material and the stages; each of the six components is strain- or stress-controlled.
//   icefrac-point                                     # the embedded default: a triaxial test
//   icefrac-point examples/point/relaxation.json --out runs/relaxation
//   icefrac-point --print-default > my_path.json      # a template to edit
#include "checks.hpp"
#include "path_file.hpp"

#include <icefrac/core/invariants.hpp>
#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/softening_mohr_coulomb.hpp>
#include <icefrac/yield/tension_cutoff.hpp>
#include <scene/output.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>

using namespace icefrac;
using namespace icefrac::point;
namespace fs = std::filesystem;

namespace {

// Triaxial compression of ice on the rounded Mohr-Coulomb surface with a tension cut-off: 1 MPa
// confinement, then 2e-3 axial strain at 1e-3 1/s; the axial peak is 4.53 MPa, below the sharp
// surface's sigma_c + 3 p = 4.73 MPa because the rounding lies inside it at the +30 deg corner.
constexpr const char* default_path = R"json({
  "name": "triaxial compression, 1 MPa confinement (default)",
  "material": {"model": "mohr_coulomb", "E": 9.5e9, "nu": 0.3, "c": 0.5e6, "phi_deg": 30,
               "corners": "rounded", "transition_deg": 25, "apex": 0.05e6, "sigma_T": 0.7e6,
               "gamma_per_Pa_s": 1e-5},
  "stages": [
    {"end_time": 1, "steps": 10, "stress": {"xx": -1e6, "yy": -1e6, "zz": -1e6}},
    {"end_time": 3, "steps": 200, "strain": {"zz": -2e-3, "yz": 0, "zx": 0, "xy": 0},
     "stress": {"xx": -1e6, "yy": -1e6}}
  ],
  "plot": {"x": "eps_zz", "y": "sigma_zz_pa"}
})json";

/// history.csv's columns; `kappa`, the hardening surface's internal variable, when the material hardens.
std::vector<std::string> history_columns(bool hardens) {
  std::vector<std::string> c{"step", "stage", "time_s"};
  for (const char* n : component_names) c.push_back(std::string("eps_") + n);
  for (const char* n : component_names) c.push_back(std::string("sigma_") + n + "_pa");
  for (const char* n : {"p_pa", "q_pa", "lode_deg", "eq_plastic_strain", "newton_iterations", "active_sets", "material_newton_iterations", "substeps", "status"})
    c.push_back(n);
  // appended after the columns of earlier versions (whose numbers stay): the internal variables
  for (const char* n : component_names) c.push_back(std::string("eps_p_") + n);
  c.push_back("dissipation_j_m3");
  if (hardens) c.push_back("kappa");
  return c;
}

/// path.png by gnuplot (path.gp beside it: `cd <out> && gnuplot path.gp` redraws it); path.svg
/// when gnuplot is missing or fails.
fs::path plot(const fs::path& dir, int px, int py, const std::string& title, const std::string& xlabel, const std::string& ylabel,
              double sx, double sy) {
  return scene::plot_csv(dir / "history.csv", px, py, dir / "path", title, xlabel, ylabel, sx, sy);
}

int column_of(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return int(k) + 1;
  return 0;
}

/// Calls f with the composed material the spec names: elastic, or Mohr-Coulomb (sharp or
/// Abbo-Sloan rounded), with or without the Rankine cut-off, rate-independent or Perzyna (Phi = F
/// or the normalized power law), by ImplicitReturn or ExplicitEuler (Perzyna only); or the sharp
/// softening Mohr-Coulomb with one of the three curves, rate-independent or Perzyna with Phi = F.
/// Every composition here is compiled: path_file.hpp refuses the rest, which are left out.
template <class F> int with_material(const MaterialSpec& m, F&& f) {
  const auto el = IsotropicElastic<T>::from_young_poisson(m.young, m.poisson);
  if (m.model == "elastic") return f(Material(el));
  auto with_scheme = [&](const auto& inelastic) {
    using I = std::decay_t<decltype(inelastic)>;
    if constexpr (!I::rate_independent)
      if (m.explicit_euler) return f(Material(el, inelastic, ExplicitEuler{m.substeps, m.max_substeps}));
    return f(Material(el, inelastic, ImplicitReturn{}));
  };
  auto flow_on = [&](const auto& surface) {
    if (m.rate_independent) return with_scheme(RateIndependent(surface));
    if constexpr (!hardening_traits<std::decay_t<decltype(surface)>>::hardens) // (refused with hardening: 6 fewer)
      if (m.power_law) return with_scheme(Perzyna(surface, m.gamma, NormalizedPowerLaw<T>(m.F0, m.exponent)));
    return with_scheme(Perzyna(surface, m.gamma));
  };
  if (m.hardening)
    return std::visit([&](const auto& c) { return flow_on(SofteningMohrCoulomb<T, std::decay_t<decltype(c)>>(c, deg(m.phi_deg), deg(m.psi_deg))); },
                      *m.hardening);
  auto cutoff_on = [&](const auto& surface) {
    if (m.sigma_T) return flow_on(WithTensionCutoff(surface, *m.sigma_T));
    return flow_on(surface);
  };
  const Rounding<T> r{deg(m.transition_deg), m.apex};
  if (m.rounded) return cutoff_on(MohrCoulomb<T, AbboSloan>(m.cohesion, deg(m.phi_deg), deg(m.psi_deg), r));
  return cutoff_on(MohrCoulomb<T>(m.cohesion, deg(m.phi_deg), deg(m.psi_deg)));
}

/// Prints every line of an error message as "icefrac-point: error: <line>".
void print_error(const std::string& what) {
  std::size_t b = 0;
  while (b <= what.size()) {
    const auto e = std::min(what.find('\n', b), what.size());
    std::fprintf(stderr, "icefrac-point: error: %s\n", what.substr(b, e - b).c_str());
    b = e + 1;
  }
}

/// Mandel to tensor components (shears divided by sqrt 2): what history.csv and the path file speak.
Sym6<T> tensor_components(const Sym6<T>& m) {
  Sym6<T> v = m;
  v.tail<3>() *= inv_sqrt2<T>;
  return v;
}

struct Extremes {
  Sym6<T> lo = Sym6<T>::Constant(std::numeric_limits<T>::infinity()), hi = -lo;
  T q_max = 0, p_at_q_max = 0;
  int newton_max = 0;
  long newton_total = 0;
};


/// What a run leaves for its outputs, whatever the material: history.csv's rows (the status
/// column apart), the extremes, the tangent check and the outcome. Only drive_point depends on
/// the material's type: each composition with_material builds compiles the stepping, not the output.
struct Run {
  Table history;
  std::vector<std::string_view> status; ///< the status column
  std::vector<TangentStage> tangent;    ///< per stage, with --check-tangent
  Extremes x;
  bool ok = true;                       ///< the path ran to its end
  std::string outcome, message;         ///< its Status, and describe()'s sentence
  int failed_step = -1, steps_total = 0;
  double wall = 0; ///< [s]
};

struct Options {
  std::string path_file, out;
  bool quiet = false, tangent = false;
  double perturb_tangent = 0;
  int px = 0, py = 0; ///< the plot's columns
};

/// Drives the material along the path file's stages from its initial stress (and that stress's
/// elastic strain), one history row per step; with --check-tangent, the tangent at every step.
template <class M> Run drive_point(const M& mat, const PathFile& p, const std::vector<std::string>& columns, const Options& o) {
  constexpr bool hardens = M::State::internal_count > 0; // kappa, SofteningMohrCoulomb's one internal variable
  static_assert(M::State::internal_count <= 1, "history.csv has one internal-variable column, kappa");
  const LoadingPath<T> path(p.stages);
  typename M::State s0;
  s0.stress = p.initial_stress;
  const Sym6<T> e0 = mat.elastic().strain_rate(s0.stress); // the initial stress's elastic strain
  Run run;
  run.history.names = columns;
  run.tangent.resize(p.stages.size());
  run.steps_total = path.total_steps();
  auto& x = run.x;
  // the dissipation, sum over steps of the trapezoid (sigma_n + sigma_n+1)/2 : (eps_p,n+1 - eps_p,n) [J/m^3]
  T dissipation = 0;
  Sym6<T> sig_prev = s0.stress, ep_prev = s0.plastic_strain;
  typename M::State state_prev = s0;
  Sym6<T> strain_prev = e0;
  T time_prev = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto outcome = drive(mat, path, s0, e0, [&](const auto& r) {
    const Sym6<T> eps = tensor_components(r.strain), sig = tensor_components(r.state.stress);
    const auto inv = invariants(r.state.stress);
    const T q = std::sqrt(T(3) * inv.J2);
    dissipation += T(0.5) * (sig_prev + r.state.stress).dot(r.state.plastic_strain - ep_prev); // Mandel: the tensor contraction
    sig_prev = r.state.stress;
    ep_prev = r.state.plastic_strain;
    const Sym6<T> ep = tensor_components(r.state.plastic_strain);
    std::vector<T> row{T(r.step), T(r.stage + 1), r.time};
    for (int i = 0; i < 6; ++i) row.push_back(eps[i]);
    for (int i = 0; i < 6; ++i) row.push_back(sig[i]);
    for (T v : {inv.I1 / 3, q, to_deg(inv.lode), r.state.equivalent_plastic_strain, T(r.newton_iterations),
                T(r.material_work.active_sets), T(r.material_work.newton_iterations), T(r.material_work.substeps),
                std::numeric_limits<T>::quiet_NaN()})
      row.push_back(v);
    for (int i = 0; i < 6; ++i) row.push_back(ep[i]);
    row.push_back(dissipation);
    if constexpr (hardens) row.push_back(r.state.internal[0]);
    run.history.rows.push_back(std::move(row));
    run.status.push_back(to_string(r.status));
    if (o.tangent && r.step > 0)
      check_tangent(mat, state_prev, r.strain - strain_prev, r.time - time_prev, o.perturb_tangent, r.step,
                    run.tangent[std::size_t(r.stage)]);
    state_prev = r.state;
    strain_prev = r.strain;
    time_prev = r.time;
    x.lo = x.lo.cwiseMin(sig);
    x.hi = x.hi.cwiseMax(sig);
    if (q > x.q_max) x.q_max = q, x.p_at_q_max = inv.I1 / 3;
    x.newton_max = std::max(x.newton_max, r.newton_iterations);
    x.newton_total += r.newton_iterations;
  });
  run.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.ok = succeeded(outcome.status);
  run.outcome = to_string(outcome.status);
  run.message = describe(outcome);
  run.failed_step = outcome.failed_step;
  return run;
}

/// history.csv: the columns up to status at 10 digits; the internal variables after it (plastic
/// strain, dissipation, kappa) at 17, the round trip of a double: icefrac-point-check recomputes
/// the dissipation increments from them.
void write_history(const fs::path& file, const Run& run) {
  std::ofstream csv(file);
  if (!csv) throw std::runtime_error("cannot write " + file.string());
  const auto& h = run.history;
  for (std::size_t k = 0; k < h.names.size(); ++k) csv << (k ? "," : "") << h.names[k];
  csv << '\n';
  const std::size_t status = std::size_t(h.index("status"));
  for (std::size_t n = 0; n < h.rows.size(); ++n) {
    for (std::size_t k = 0; k < h.rows[n].size(); ++k) {
      if (k) csv << ',';
      if (k == status) csv << run.status[n];
      else csv << std::setprecision(k < status ? 10 : 17) << h.rows[n][k];
    }
    csv << '\n';
  }
}

/// Writes history.csv, summary.json and the plot of a run, holds it against the path file's
/// checks and the tangent tolerance, and returns the exit code.
int report(const Run& run, const PathFile& p, const Options& o, const std::map<const CheckSpec*, Table>& references) {
  const fs::path out(o.out);
  fs::create_directories(out);
  write_history(out / "history.csv", run);
  const auto& x = run.x;
  const auto& last = run.history.rows.back();
  const auto col = [&](const std::string& name) { return last[std::size_t(run.history.index(name))]; };
  const int steps_done = int(col("step"));
  nlohmann::json j;
  j["name"] = p.name;
  j["path_file"] = o.path_file.empty() ? "(default)" : o.path_file;
  j["status"] = run.outcome;
  j["message"] = run.message;
  j["failed_step"] = run.failed_step;
  j["steps_total"] = run.steps_total;
  j["steps_done"] = steps_done;
  j["end_time_s"] = col("time_s");
  for (int i = 0; i < 6; ++i) {
    const std::string n = component_names[std::size_t(i)];
    for (const std::string& c : {"eps_" + n, "sigma_" + n + "_pa", "eps_p_" + n}) j["final"][c] = col(c);
    j["sigma_min_pa"][n] = x.lo[i];
    j["sigma_max_pa"][n] = x.hi[i];
  }
  for (const char* c : {"eq_plastic_strain", "dissipation_j_m3", "kappa"})
    if (run.history.index(c) >= 0) j["final"][c] = col(c);
  j["q_max_pa"] = x.q_max;
  j["p_at_q_max_pa"] = x.p_at_q_max;
  j["newton_iterations_max"] = x.newton_max;
  j["newton_iterations_mean"] = steps_done > 0 ? double(x.newton_total) / steps_done : 0.0;
  j["wall_time_s"] = run.wall;
  // the path file's checks, and the tangent check
  bool checks_ok = true;
  const CheckRunner runner(run.history, references, p.material);
  j["checks"] = nlohmann::json::array();
  for (const auto& c : p.checks) {
    const CheckResult cr = runner.run(c);
    j["checks"].push_back(to_json(cr));
    if (!cr.passed) {
      checks_ok = false;
      std::fprintf(stderr, "icefrac-point: check failed: %s\n", describe(cr).c_str());
    }
  }
  if (o.tangent) {
    const T tol = tangent_tolerance<T>();
    auto& tj = j["tangent_check"];
    tj["step"] = "h = cbrt(eps) max(|d eps|_inf, |sigma|_inf / |C|_max), central differences";
    tj["tolerance"] = tol;
    tj["perturbation"] = o.perturb_tangent;
    tj["stages"] = nlohmann::json::array();
    bool ok = true;
    for (std::size_t k = 0; k < run.tangent.size(); ++k) {
      const auto& ts = run.tangent[k];
      const bool pass = ts.worst <= tol;
      tj["stages"].push_back({{"stage", k + 1}, {"steps_checked", ts.checked}, {"steps_at_a_kink", ts.kinks},
                              {"worst_relative_difference", ts.worst}, {"worst_step", ts.worst_step},
                              {"worst_entry", {component_names[std::size_t(ts.row)], component_names[std::size_t(ts.col)]}},
                              {"passed", pass}});
      if (!pass) {
        ok = false;
        std::fprintf(stderr, "icefrac-point: tangent check failed: stage %zu, step %d: |C_fd - C|/|C|_max = %.3g > %.3g at C(%s, %s)\n",
                     k + 1, ts.worst_step, ts.worst, tol, component_names[std::size_t(ts.row)], component_names[std::size_t(ts.col)]);
      }
    }
    tj["passed"] = ok;
    checks_ok = checks_ok && ok;
  }
  j["checks_passed"] = checks_ok;
  j["input"] = p.source;
  std::ofstream(out / "summary.json") << j.dump(2) << '\n';
  auto scale = [](const std::string& c) { return c.ends_with("_pa") ? 1e-6 : 1.0; };
  auto label = [](std::string c) { // gnuplot's enhanced text would take '_' for a subscript
    if (c.ends_with("_pa")) c = c.substr(0, c.size() - 3) + " [MPa]";
    std::replace(c.begin(), c.end(), '_', ' ');
    return c;
  };
  const auto picture = plot(out, o.px, o.py, "icefrac-point: " + p.name, label(p.plot_x), label(p.plot_y), scale(p.plot_x),
                            scale(p.plot_y));
  if (!o.quiet)
    std::printf("%s: %s, %d steps, q_max %.6g MPa, Newton max %d, %.3f s%s -> %s (%s)\n", p.name.c_str(),
                run.message.c_str(), steps_done, x.q_max * 1e-6, x.newton_max, run.wall,
                p.checks.empty() && !o.tangent ? "" : checks_ok ? ", checks passed" : ", CHECKS FAILED", o.out.c_str(),
                picture.filename().c_str());
  if (!run.ok) {
    std::fprintf(stderr, "icefrac-point: stopped at %s; history.csv holds the steps before it\n", run.message.c_str());
    return 1;
  }
  return checks_ok ? 0 : 3;
}

} // namespace

int main(int argc, char** argv) {
  std::string path_file, out = "runs/point";
  bool print_default = false, quiet = false, tangent = false;
  double perturb_tangent = 0;
  CLI::App app{"icefrac-point: one material point along a mixed strain/stress loading path (MTest-like)"};
  app.add_option("path", path_file, "path file (JSON, see examples/point/README.md); default: an embedded triaxial test");
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_flag("--print-default", print_default, "print the embedded default path file and exit");
  app.add_flag("--quiet", quiet, "no result line");
  app.add_flag("--check-tangent", tangent,
               "hold the material's consistent tangent against central differences of its update at every step (exit 3 past the tolerance)");
  app.add_option("--perturb-tangent", perturb_tangent,
                 "with --check-tangent: add this times |C|_max to C_xx,xx before comparing (the check's self-test: it must then fail)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "icefrac-point: error: %s\n", e.what());
    return 2;
  }
  if (print_default) {
    std::printf("%s\n", default_path);
    return 0;
  }
  PathFile p;
  std::vector<std::string> columns;
  int px = 0, py = 0;
  std::map<const CheckSpec*, Table> references;
  try {
    p = path_file.empty() ? parse_path(default_path, "(default path)", history_columns(true)) : read_path(path_file, history_columns(true));
    columns = history_columns(p.material.hardening.has_value());
    px = column_of(columns, p.plot_x);
    py = column_of(columns, p.plot_y);
    const fs::path folder = path_file.empty() ? fs::path(".") : fs::path(path_file).parent_path();
    for (const auto& c : p.checks)
      if (c.from_file) references.emplace(&c, read_reference(folder / c.reference, c, path_file));
  } catch (const std::exception& e) {
    print_error(e.what());
    return 2;
  }
  try {
    const Options o{path_file, out, quiet, tangent, perturb_tangent, px, py};
    return with_material(p.material, [&](const auto& mat) { return report(drive_point(mat, p, columns, o), p, o, references); });
  } catch (const ParameterError& e) { // a material parameter out of range: the input's fault
    std::fprintf(stderr, "icefrac-point: error: %s:%d: material: %s\n", path_file.empty() ? "(default path)" : path_file.c_str(),
                 p.material_line, e.what());
    return 2;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 2;
  }
}
