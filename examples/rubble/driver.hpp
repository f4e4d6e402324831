#pragma once
// icefrac-rubble: options, the run loop, the run folder and the comparison with the measured
// events. run_cli() is the whole program (main() only calls it), so tests drive it directly.
#include "simulation.hpp"

#include <icefrac/measure/statistics.hpp>

#include <scene/output.hpp>
#include <scene/parallel.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace icefrac::rubble {

/// Everything the command line sets.
struct Config {
  int event = 1;
  std::string sim;           ///< empty: 1-1 or 2-1
  std::string preset = "default";
  double duration = -1;      ///< [s]; < 0: the preset's
  double block = -1;         ///< [m]; < 0: the preset's
  int layers = -1;
  int coarsening = -1;
  double fine_half_width = -1; ///< [m]
  double fine_depth = -1;      ///< [m]
  double width = 5 * lighthouse_diameter;  ///< [m]
  double length = 6 * lighthouse_diameter; ///< [m]
  double mass_scaling = -1;
  double dt_safety = 0.5;
  double scatter = 0;
  unsigned long long seed = 1;
  int intfail = 4;
  bool no_structure = false;
  int threads = 0;
  std::string out = "runs/rubble";
  double vtk_interval = -1; ///< [s]; 0: none; < 0: about 10 snapshots
  bool quiet = false;
};

using Stats = WindowStatistics<double>; ///< peak, mean, population std of a history

/// The statistics of a whole history x sampled at t.
inline Stats statistics(const std::vector<double>& t, const std::vector<double>& x) {
  return x.empty() ? Stats{} : window_statistics<double>(t, x, t.front(), t.back());
}

/// What one run produced (also what the tests read).
struct Outcome {
  std::vector<double> time;                        ///< [s], 50 Hz sample ends
  std::vector<std::array<double, panel_count>> panel; ///< [N], window means
  std::vector<double> px, py, pt;                  ///< [N]
  Stats total;                                     ///< of P_t [MN]
  std::array<Stats, panel_count> line_load{};      ///< [kN/m]
  std::size_t blocks = 0, fine_blocks = 0, bonds = 0, bonds_left = 0, eroded = 0;
  double dt = 0, simulated = 0, wall = 0, dissipated = 0;
  double mean_drift_speed = 0; ///< of the free blocks at the end [m/s]
  long steps = 0;
};

/// Fills the preset's values into every option the user left unset. Both presets use the
/// paper's fine blocks (200 mm in plan, n_z = h / element_z layers: section 4) where the
/// structure meets the field, because the field fails at the peak load only when the blocks
/// resolve the crack pattern (README, the trade); they differ in the size of the fine zone, the
/// simulated time and the mass scaling.
inline void apply_preset(Config& c) {
  const Event& ev = event(c.event);
  if (c.block < 0) c.block = paper_block_size;
  if (c.layers < 0) c.layers = int(std::lround(ev.thickness / ev.element_z));
  if (c.preset == "paper") { // seed 001 sections 4-5: the cohesive part wide and deep, 60 s
    if (c.coarsening < 0) c.coarsening = 4;
    if (c.duration < 0) c.duration = paper_simulated_time;
    if (c.mass_scaling < 0) c.mass_scaling = 1;
    if (c.fine_half_width < 0) c.fine_half_width = 1.5 * lighthouse_diameter;
    if (c.fine_depth < 0) c.fine_depth = ev.drift_speed * c.duration + 2 * lighthouse_diameter;
  } else { // default: a fine zone 1.5 m wider than the structure on each side and 2 m deeper
    // than the penetration, coarse blocks of 1.6 m, 4 s, mass scaling 4
    if (c.coarsening < 0) c.coarsening = 8;
    if (c.duration < 0) c.duration = 4;
    if (c.mass_scaling < 0) c.mass_scaling = 4;
    if (c.fine_half_width < 0) c.fine_half_width = lighthouse_diameter / 2 + 1.5;
    if (c.fine_depth < 0) c.fine_depth = ev.drift_speed * c.duration + 2;
  }
  if (c.sim.empty()) c.sim = std::string(default_simulation(c.event));
}

/// The run: builds the scene, steps it, samples the panels at 50 Hz (window means), writes the
/// run folder when `write` is set. Throws ParameterError / std::runtime_error on bad input.
template <class T> Outcome run(const Config& c, bool write) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto sim = find_simulation(c.sim);
  const Event& ev = event(c.event);
  const RubbleMaterial<T> mat = RubbleMaterial<T>::from(*sim);
  FieldSpec<T> spec;
  spec.width = T(c.width);
  spec.length = T(c.length);
  spec.thickness = T(ev.thickness);
  spec.block = T(c.block);
  spec.layers = c.layers;
  spec.coarsening = c.coarsening;
  spec.fine_half_width = T(c.fine_half_width);
  spec.fine_depth = T(c.fine_depth);
  RunOptions<T> opt;
  opt.drift_speed = T(ev.drift_speed);
  opt.mass_scaling = T(c.mass_scaling);
  opt.dt_safety = T(c.dt_safety);
  opt.structure = !c.no_structure;
  opt.intfail = c.intfail;
  opt.scatter = T(c.scatter);
  opt.seed = c.seed;
  if (c.threads > 0) scene::set_threads(c.threads);
  Rubble<T> rubble(make_field(spec), mat, opt);

  Outcome o;
  o.blocks = rubble.particles().size();
  for (const auto& b : rubble.field().blocks) o.fine_blocks += b.fine ? 1 : 0;
  o.bonds = rubble.initial_bonds();
  o.dt = double(rubble.dt());
  const long total_steps = long(std::ceil(c.duration / o.dt));

  namespace fs = std::filesystem;
  const fs::path dir(c.out);
  std::unique_ptr<scene::CsvWriter> csv;
  if (write) {
    fs::create_directories(dir / "vtk");
    std::vector<std::string> cols{"time_s"};
    for (int i = 1; i <= panel_count; ++i) cols.push_back("panel" + std::to_string(i) + "_N");
    cols.insert(cols.end(), {"Px_N", "Py_N", "Pt_N"});
    csv = std::make_unique<scene::CsvWriter>(dir / "history.csv", cols);
  }
  const double vtk_every = c.vtk_interval < 0 ? c.duration / 10 : c.vtk_interval;
  double next_vtk = 0;
  int vtk_count = 0;
  const auto snapshot = [&]() {
    if (!write || vtk_every <= 0) return;
    std::vector<double> fine, boundary;
    for (const auto& b : rubble.field().blocks) {
      fine.push_back(b.fine ? 1 : 0);
      boundary.push_back(b.boundary ? 1 : 0);
    }
    char name[32];
    std::snprintf(name, sizeof name, "rubble_%04d.vtk", vtk_count++);
    scene::write_vtk(dir / "vtk" / name, rubble.particles(),
                     {{"damage", rubble.broken_fraction()}, {"fine", fine}, {"boundary", boundary}});
  };

  scene::Progress progress("rubble " + c.sim, total_steps, !c.quiet);
  const double window = 1.0 / sampling_rate;
  const T theta = deg(T(ev.drift_direction_deg));
  const PanelLayout<T> layout = panel_layout(theta);
  double next_sample = window, acc_time = 0;
  std::array<double, panel_count> acc{};
  if (write) scene::catch_interrupt();
  for (long n = 0; n < total_steps; ++n) {
    if (double(rubble.time()) >= next_vtk - 1e-12 && vtk_every > 0) {
      snapshot();
      next_vtk += vtk_every;
    }
    rubble.step();
    const auto& pf = rubble.panel_forces();
    for (int i = 0; i < panel_count; ++i) acc[std::size_t(i)] += double(pf[std::size_t(i)]) * o.dt;
    acc_time += o.dt;
    if (double(rubble.time()) >= next_sample - 1e-9 || n + 1 == total_steps) {
      std::array<double, panel_count> mean{};
      std::array<T, panel_count> meanT{};
      for (int i = 0; i < panel_count; ++i) {
        mean[std::size_t(i)] = acc[std::size_t(i)] / acc_time;
        meanT[std::size_t(i)] = T(mean[std::size_t(i)]);
      }
      const PanelResultant<T> g = layout.resolve(std::span<const T>(meanT), theta, T(0));
      o.time.push_back(double(rubble.time()));
      o.panel.push_back(mean);
      o.px.push_back(double(g.Px));
      o.py.push_back(double(g.Py));
      o.pt.push_back(double(g.Pt));
      if (csv) {
        std::vector<double> row{double(rubble.time())};
        row.insert(row.end(), mean.begin(), mean.end());
        row.insert(row.end(), {double(g.Px), double(g.Py), double(g.Pt)});
        csv->row(row);
      }
      acc.fill(0);
      acc_time = 0;
      next_sample += window;
    }
    if (n % 200 == 0)
      progress.update(n, "Pt " + std::to_string(o.pt.empty() ? 0.0 : o.pt.back() * 1e-6).substr(0, 5) + " MN  bonds " +
                             std::to_string(rubble.bonds()));
    if (write && scene::interrupted()) break;
  }
  progress.finish();
  snapshot();
  o.steps = rubble.steps();
  o.simulated = double(rubble.time());
  o.bonds_left = rubble.bonds();
  o.dissipated = double(rubble.bond_dissipation());
  o.eroded = rubble.eroded();
  {
    double vs = 0;
    std::size_t nf = 0;
    for (std::size_t q = 0; q < rubble.particles().size(); ++q)
      if (rubble.particles().blocked[q] == 0) {
        vs += double(rubble.ground_velocity(q)[1]);
        ++nf;
      }
    o.mean_drift_speed = nf ? vs / double(nf) : 0;
  }
  std::vector<double> mn(o.pt.size());
  for (std::size_t k = 0; k < o.pt.size(); ++k) mn[k] = o.pt[k] * 1e-6;
  o.total = statistics(o.time, mn);
  for (int i = 0; i < panel_count; ++i) {
    std::vector<double> line(o.panel.size());
    for (std::size_t k = 0; k < o.panel.size(); ++k) line[k] = o.panel[k][std::size_t(i)] / panel_width * 1e-3;
    o.line_load[std::size_t(i)] = statistics(o.time, line);
  }
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (write) {
    const MeasuredForce& meas = measured_force[std::size_t(c.event - 1)];
    const PanelLineLoads& mp = measured_panels[std::size_t(c.event - 1)];
    nlohmann::json j;
    j["event"] = c.event;
    j["event_id"] = std::string(ev.id);
    j["sim"] = c.sim;
    j["preset"] = c.preset;
    j["scalar"] = "double"; // float cannot resolve the bond strains (tests/rubble, the drift test)
    j["blocks"] = o.blocks;
    j["fine_blocks"] = o.fine_blocks;
    j["bonds"] = o.bonds;
    j["bonds_remaining"] = o.bonds_left;
    j["eroded_blocks"] = o.eroded;
    j["block_size_m"] = c.block;
    j["layers"] = c.layers;
    j["coarsening"] = c.coarsening;
    j["mass_scaling"] = c.mass_scaling;
    j["dt_s"] = o.dt;
    j["steps"] = o.steps;
    j["simulated_time_s"] = o.simulated;
    j["peak_force_mn"] = o.total.peak;
    j["mean_force_mn"] = o.total.mean;
    j["std_force_mn"] = o.total.stdev;
    j["measured"] = {{"peak_force_mn", meas.peak_mn}, {"mean_force_mn", meas.mean_mn}, {"std_force_mn", meas.std_mn},
                     {"source", c.event == 1 ? "seed 001 Table 10" : "seed 001 Table 11"}};
    j["paper_simulation"] = {{"peak_force_mn", sim->paper_peak_mn}, {"mean_force_mn", sim->paper_mean_mn},
                             {"std_force_mn", sim->paper_std_mn}};
    nlohmann::json panels = nlohmann::json::array();
    for (int i = 0; i < panel_count; ++i) {
      const Stats& s = o.line_load[std::size_t(i)];
      panels.push_back({{"panel", i + 1},
                        {"mean_kn_per_m", s.mean},
                        {"max_kn_per_m", s.peak},
                        {"std_kn_per_m", s.stdev},
                        {"measured_mean_kn_per_m", mp.mean[std::size_t(i)]},
                        {"measured_max_kn_per_m", mp.max[std::size_t(i)]},
                        {"measured_std_kn_per_m", mp.std[std::size_t(i)]}});
    }
    j["panels"] = panels;
    j["material"] = {{"E_r_pa", double(mat.modulus)},
                     {"T_x_pa", double(mat.tensile)},
                     {"tau_pa", double(mat.shear)},
                     {"C_x_pa", double(mat.compressive)},
                     {"G_I_j_per_m2", double(mat.G_I)},
                     {"G_II_j_per_m2", double(mat.G_II)},
                     {"delta_I_F_m", double(mat.delta_I_F())},
                     {"lambda1_paper", double(mat.lambda_1)},
                     {"lambda1_bond_fine", double(mat.bond_onset(T(c.block)))},
                     {"mass_damping_per_s", double(mat.mass_damping)}};
    j["bond_dissipation_j"] = o.dissipated;
    j["crushing_dissipation_j"] = double(rubble.crushing_dissipation());
    j["threads"] = scene::threads();
    j["wall_time_s"] = o.wall;
    std::ofstream(dir / "summary.json") << j.dump(2) << '\n';
    // pictures
    csv.reset();
    scene::plot_csv(dir / "history.csv", 1, panel_count + 4, dir / "total_force",
                    "P_t, event " + std::to_string(c.event) + ", sim " + c.sim, "time [s]", "P_t [MN]", 1, 1e-6);
    {
      std::ofstream pc(dir / "panels.csv");
      pc << "panel,icefrac_mean,icefrac_max,icefrac_std,measured_mean,measured_max,measured_std\n";
      for (int i = 0; i < panel_count; ++i)
        pc << i + 1 << ',' << o.line_load[std::size_t(i)].mean << ',' << o.line_load[std::size_t(i)].peak << ','
           << o.line_load[std::size_t(i)].stdev << ',' << mp.mean[std::size_t(i)] << ',' << mp.max[std::size_t(i)] << ','
           << mp.std[std::size_t(i)] << '\n';
    }
    if (scene::have_program("gnuplot")) {
      std::ofstream gp(dir / "panels.gp");
      gp << "set terminal pngcairo noenhanced size 1000,500\nset output '" << (dir / "panels.png").string()
         << "'\nset datafile separator ','\nset xlabel 'panel'\nset ylabel 'line load [kN/m]'\n"
         << "set grid\nset key top left\nset xtics 1\nset multiplot layout 1,2\n"
         << "set title 'mean and std, event " << ev.id << " sim " << c.sim << " vs Table " << (c.event == 1 ? 2 : 3) << "'\n"
         << "plot '" << (dir / "panels.csv").string()
         << "' every ::1 using 1:2 with linespoints lw 2 title 'icefrac mean', '' every ::1 using 1:5 with linespoints lw 2 "
            "title 'measured mean', '' every ::1 using 1:4 with lines dt 2 title 'icefrac std', '' every ::1 using 1:7 with "
            "lines dt 2 title 'measured std'\n"
         << "set title 'max'\nplot '" << (dir / "panels.csv").string()
         << "' every ::1 using 1:3 with linespoints lw 2 title 'icefrac max', '' every ::1 using 1:6 with linespoints lw 2 "
            "title 'measured max'\nunset multiplot\n";
      gp.close();
      const std::string cmd = "gnuplot '" + (dir / "panels.gp").string() + "' 2>/dev/null";
      if (std::system(cmd.c_str()) != 0) std::cerr << "gnuplot failed for panels.png\n";
    } else {
      std::vector<double> x, y;
      for (int i = 0; i < panel_count; ++i) {
        x.push_back(i + 1);
        y.push_back(o.line_load[std::size_t(i)].mean);
      }
      scene::write_svg_plot(dir / "panels.svg", x, y, "icefrac mean panel line load (measured in panels.csv)", "panel",
                            "kN/m");
    }
  }
  return o;
}

/// The comparison table of the issue: P_t statistics measured, the paper's simulation, icefrac.
inline std::string comparison_table(const Config& c, const Outcome& o) {
  const auto sim = find_simulation(c.sim);
  const MeasuredForce& m = measured_force[std::size_t(c.event - 1)];
  std::ostringstream s;
  char line[160];
  std::snprintf(line, sizeof line, "| P_t [MN] | measured (Table %d) | paper sim %s | icefrac %s |\n", c.event == 1 ? 10 : 11,
                c.sim.c_str(), c.preset.c_str());
  s << line << "|---|---|---|---|\n";
  const auto row = [&](const char* what, double a, double b, double v) {
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f | %.3f |\n", what, a, b, v);
    s << line;
  };
  row("peak", m.peak_mn, sim->paper_peak_mn, o.total.peak);
  row("mean", m.mean_mn, sim->paper_mean_mn, o.total.mean);
  row("std", m.std_mn, sim->paper_std_mn, o.total.stdev);
  return s.str();
}

/// The program. Returns the exit status: 0 on success, 1 on a bad option or a failed run, each
/// with a message on stderr.
inline int run_cli(int argc, const char* const* argv) {
  Config c;
  CLI::App app{"icefrac-rubble: an ice rubble field drifting into the Norstromsgrund lighthouse (seed 001)"};
  app.add_option("--event", c.event, "sub-load event of seed 001 Table 1: 1 (0603_0600) or 2 (2103_0900)")
      ->check(CLI::IsMember({1, 2}));
  app.add_option("--sim", c.sim, "parameter set of seed 001 Table 7 (1-1..1-6) or Table 8 (2-1..2-7); default 1-1 / 2-1");
  app.add_option("--preset", c.preset,
                 "default (200 mm blocks in a fine zone 1.5 m wider than the structure on each side, 4 s, mass "
                 "scaling 4) or paper (200 mm blocks in a 22.5 m wide fine zone, 60 s, no mass scaling)")
      ->check(CLI::IsMember({"default", "paper"}));
  app.add_option("--duration", c.duration, "simulated time [s]")->check(CLI::Range(1e-6, 1e6));
  app.add_option("--block", c.block, "plan size of the fine blocks [m]")->check(CLI::Range(1e-6, 1e6));
  app.add_option("--layers", c.layers, "fine blocks over the thickness")->check(CLI::Range(1, 64));
  app.add_option("--coarsening", c.coarsening, "coarse blocks are this many fine blocks wide")->check(CLI::Range(1, 16));
  app.add_option("--fine-half-width", c.fine_half_width, "fine zone |x| <= this [m]")->check(CLI::Range(0.0, 1e6));
  app.add_option("--fine-depth", c.fine_depth, "fine zone depth behind the front [m]")->check(CLI::Range(0.0, 1e6));
  app.add_option("--width", c.width, "field width across the drift [m] (5D)")->check(CLI::Range(1e-6, 1e6));
  app.add_option("--length", c.length, "field length along the drift [m] (6D)")->check(CLI::Range(1e-6, 1e6));
  app.add_option("--mass-scaling", c.mass_scaling, "inertial / physical mass (>= 1)")->check(CLI::Range(1.0, 1e6));
  app.add_option("--dt-safety", c.dt_safety, "fraction of the stable time step")->check(CLI::Range(1e-3, 0.99));
  app.add_option("--scatter", c.scatter, "bond strengths scaled by U[1-s, 1+s]")->check(CLI::Range(0.0, 0.99));
  app.add_option("--seed", c.seed, "random seed of the scatter");
  app.add_option("--intfail", c.intfail, "failed points (of 4) that delete a bond")->check(CLI::Range(1, 4));
  app.add_flag("--no-structure", c.no_structure, "remove the lighthouse (the field drifts freely)");
  app.add_option("--threads", c.threads, "OpenMP threads (0: the default)")->check(CLI::Range(0.0, 1e6));
  app.add_option("--out", c.out, "run folder");
  app.add_option("--vtk-interval", c.vtk_interval, "simulated seconds between VTK snapshots (0: none)");
  app.add_flag("--quiet", c.quiet, "no progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "icefrac-rubble: " << e.what() << '\n';
    return 1;
  }
  try {
    apply_preset(c);
    const auto sim = find_simulation(c.sim);
    if (!sim) throw std::invalid_argument("--sim " + c.sim + " is not in seed 001 Table 7 (1-1..1-6) or Table 8 (2-1..2-7)");
    if (sim->event != c.event)
      throw std::invalid_argument("--sim " + c.sim + " belongs to event " + std::to_string(sim->event) + ", not to --event " +
                                  std::to_string(c.event));
    c.sim = std::string(sim->name);
    const Outcome o = run<double>(c, true);
    std::cout << "icefrac-rubble: event " << event(c.event).id << ", sim " << c.sim << ", " << o.blocks << " blocks ("
              << o.fine_blocks << " fine), " << o.bonds << " bonds (" << o.bonds_left << " left), " << o.simulated
              << " s simulated in " << o.wall << " s, run folder " << c.out << "\n\n"
              << comparison_table(c, o);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "icefrac-rubble: " << e.what() << '\n';
    return 1;
  }
}

} // namespace icefrac::rubble
