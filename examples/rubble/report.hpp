#pragma once
// icefrac-rubble's run folder after the run: summary.json (icefrac against the measured event
// and the paper's simulation), the pictures (P_t over time with the steady window, the panel
// line loads against the measured ones, with their table panels.csv) and the comparison table
// it prints. Absolute levels are compared with Tables 2-3 and 10-11 as printed; the panels'
// shares, CoV and max/mean beside them, because Tables 2-3 and 10-11 cannot describe one
// record (docs/validation.md, "The rubble").
#include "run.hpp"

#include <scene/output.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace icefrac::rubble {

/// A number, or null where it is not finite (an unbounded interval's end, an undefined CoV):
/// JSON has neither infinity nor NaN.
inline nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

inline nlohmann::json to_json(const Interval& i) { return {number_or_null(i.lower), number_or_null(i.upper)}; }

inline nlohmann::json to_json(const LoadShare& s) {
  return {{"share", number_or_null(s.share)}, {"cov", number_or_null(s.cov)}, {"max_over_mean", number_or_null(s.max_over_mean)}};
}

/// The measured panels' shares, CoV and max/mean: Table 2 (event 1) or 3 (event 2).
inline Shares measured_shares(int event_number) {
  const PanelLineLoads& mp = measured_panels[std::size_t(event_number - 1)];
  return panel_shares(mp.mean, mp.std, mp.max);
}

/// summary.json's "window": the steady window after embedment and P_t over it, or why there is none.
inline nlohmann::json window_json(const Config& c, const Outcome& o) {
  const Event& ev = event(c.event);
  const WindowFigures& w = o.window;
  char bound[200];
  std::snprintf(bound, sizeof bound, "embedment: the structure has entered the rubble by D/2 = %g m at V = %g m/s, (D/2)/V",
                lighthouse_diameter / 2, ev.drift_speed);
  nlohmann::json j{{"reached", w.window.reached}, {"lower_bound_s", w.embedment}, {"lower_bound", bound},
                   {"min_window_s", min_window}};
  if (!w.window.reached) {
    const double end = o.time.empty() ? 0.0 : o.time.back();
    char why[200];
    std::snprintf(why, sizeof why, "the record ends at %g s, before the lower bound %g s plus the shortest window judged, %g s",
                  end, w.embedment, min_window);
    j["record_end_s"] = end;
    j["why"] = why;
    return j;
  }
  const RecordStatistics& f = w.force;
  j["start_s"] = w.window.start;
  j["end_s"] = w.window.end;
  j["samples"] = w.window.count;
  j["detection"] = "from the first sample at or after the lower bound to the record's end, its start moved on by "
                   "tenths of the span after the bound while the means of its halves differ by more than their 95 % "
                   "interval (both halves with the later half's std and autocorrelation time)";
  j["steps_moved"] = w.window.steps;
  j["steady"] = w.window.steady;
  j["halves_mean_difference_mn"] = w.window.halves_difference;
  j["halves_tolerance_mn"] = w.window.halves_tolerance;
  j["mean_force_mn"] = f.mean;
  j["mean_ci95_mn"] = to_json(f.mean_ci);
  j["std_force_mn"] = f.stdev;
  j["std_ci95_mn"] = to_json(f.stdev_ci);
  j["std"] = "sample standard deviation (N - 1); intervals from N_eff (null: unbounded)";
  j["tau_s"] = f.tau;
  j["tau_window_found"] = f.autocorrelation.window_found;
  j["effective_samples"] = f.effective_samples;
  j["peak_force_mn"] = f.peak;
  j["peak_time_s"] = o.time[w.window.first + f.peak_index];
  nlohmann::json x{{"duration_s", ev.duration}, {"block_s", double(w.block) / o.rate}};
  if (w.extreme) {
    x["force_mn"] = w.extreme->expected_maximum;
    x["blocks"] = w.extreme->blocks;
    x["gumbel_location_mn"] = w.extreme->block_law.location;
    x["gumbel_scale_mn"] = w.extreme->block_law.scale;
    x["fit"] = "Gumbel by probability-weighted moments of the block maxima, carried to the duration: "
               "mu + beta (ln(duration / block) + gamma)";
  } else {
    char why[160];
    std::snprintf(why, sizeof why, "fewer than %zu blocks of %g autocorrelation times in the window", min_blocks, block_taus);
    x["force_mn"] = nullptr;
    x["why"] = why;
  }
  j["expected_max"] = x;
  return j;
}

/// summary.json in c.out.
template <class T> void write_summary(const Config& c, const Outcome& o) {
  const auto sim = find_simulation(c.sim);
  const Event& ev = event(c.event);
  const RubbleMaterial<T> mat = RubbleMaterial<T>::from(*sim);
  const std::filesystem::path dir(c.out);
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
  j["piled_blocks"] = o.piled;
  j["block_size_m"] = c.block;
  j["layers"] = c.layers;
  j["coarsening"] = c.coarsening;
  j["mass_scaling"] = c.mass_scaling;
  j["scatter"] = c.scatter;
  j["seed"] = c.seed;
  j["dt_s"] = o.dt;
  j["steps"] = o.steps;
  j["simulated_time_s"] = o.simulated;
  j["interrupted"] = o.interrupted;
  if (!o.failed.empty()) j["failed"] = o.failed;
  j["requested"] = {{"simulated_time_s", c.duration}, {"steps", o.total_steps}};
  j["reached"] = {{"simulated_time_s", o.simulated}, {"steps", o.steps}};
  j["vtk_files"] = o.vtk_files;
  j["sampling_rate_hz"] = o.rate;
  j["peak_force_mn"] = o.total.peak;
  j["mean_force_mn"] = o.total.mean;
  j["std_force_mn"] = o.total.stdev;
  j["second_half"] = {{"from_s", o.second_half_from},
                      {"peak_force_mn", o.second_half.peak},
                      {"mean_force_mn", o.second_half.mean},
                      {"std_force_mn", o.second_half.stdev}};
  j["whole"] = {{"from_s", o.time.empty() ? 0.0 : o.time.front()},
                {"to_s", o.time.empty() ? 0.0 : o.time.back()},
                {"peak_force_mn", o.total.peak},
                {"peak_time_s", o.total.peak_time},
                {"mean_force_mn", o.total.mean},
                {"std_force_mn", o.total.stdev},
                {"std", "population standard deviation (N), as the paper's CEM figures are over its whole record"}};
  j["window"] = window_json(c, o);
  j["measured"] = {{"peak_force_mn", meas.peak_mn}, {"mean_force_mn", meas.mean_mn}, {"std_force_mn", meas.std_mn},
                   {"source", c.event == 1 ? "seed 001 Table 10" : "seed 001 Table 11"},
                   {"duration_s", ev.duration},
                   {"sampling_rate_hz", ev.measured_rate}};
  j["paper_simulation"] = {{"peak_force_mn", sim->paper_peak_mn}, {"mean_force_mn", sim->paper_mean_mn},
                           {"std_force_mn", sim->paper_std_mn}, {"sampling_rate_hz", paper_sampling_rate}};
  // share = the panel's mean over the sum of panels 1-9's, CoV = std/mean, max/mean; null where
  // undefined (a panel without load, or a record with none)
  const Shares measured = measured_shares(c.event);
  const auto share_json = [](const Shares& s, std::size_t i) { return s ? to_json((*s)[i]) : nlohmann::json(nullptr); };
  nlohmann::json panels = nlohmann::json::array();
  for (int i = 0; i < panel_count; ++i) {
    const auto k = std::size_t(i);
    const Stats& s = o.line_load[k];
    nlohmann::json p{{"panel", i + 1},
                     {"mean_kn_per_m", s.mean},
                     {"max_kn_per_m", s.peak},
                     {"std_kn_per_m", s.stdev},
                     {"measured_mean_kn_per_m", mp.mean[k]},
                     {"measured_max_kn_per_m", mp.max[k]},
                     {"measured_std_kn_per_m", mp.std[k]},
                     {"whole", share_json(o.shares, k)},
                     {"measured", share_json(measured, k)}};
    if (o.window.window.reached) {
      const Stats& ws = o.window.line_load[k];
      p["window"] = share_json(o.window.shares, k);
      if (!p["window"].is_null()) {
        p["window"]["mean_kn_per_m"] = ws.mean;
        p["window"]["max_kn_per_m"] = ws.peak;
        p["window"]["std_kn_per_m"] = ws.stdev;
      }
    }
    panels.push_back(p);
  }
  j["panels"] = panels;
  j["panel_shares_source"] = std::string("measured: seed 001 Table ") + (c.event == 1 ? "2" : "3") +
                             "; share = mean / sum of panels 1-9's means, cov = std / mean, max_over_mean = max / mean";
  j["material"] = {{"E_r_pa", double(mat.modulus)},
                   {"T_x_pa", double(mat.tensile)},
                   {"tau_pa", double(mat.shear)},
                   {"C_x_pa", double(mat.compressive)},
                   {"G_I_j_per_m2", double(mat.G_I)},
                   {"G_II_j_per_m2", double(mat.G_II)},
                   {"delta_I_F_m", double(mat.delta_I_F())},
                   {"lambda1_paper", double(mat.lambda_1)},
                   {"lambda1_bond_fine", double(mat.bond_onset(T(c.block)))},
                   {"bond_curve", c.bond_curve},
                   {"crush_cycle_m", c.crush_cycle},
                   {"crush_residual", c.crush_residual},
                   {"thickness_cov", c.thickness_cov},
                   {"thickness_length_m", c.thickness_length},
                   {"mass_damping_per_s", double(mat.mass_damping)}};
  j["bond_dissipation_j"] = o.dissipated;
  j["crushing_dissipation_j"] = o.crushed;
  j["threads"] = scene::threads();
  j["omp_wait_policy"] = scene::wait_policy();
  j["wall_time_s"] = o.wall;
  // the step loop's wall time per block and step (sampling and VTK snapshots included)
  j["ns_per_block_step"] = o.steps > 0 && o.blocks > 0 ? 1e9 * o.step_wall / (double(o.steps) * double(o.blocks)) : 0.0;
  scene::write_file_atomic(dir / "summary.json", j.dump(2) + '\n');
}

/// total_force.png / .svg (P_t over time; the steady window as a box at its mean, from
/// window.csv), panels.csv and panels.png / .svg (line loads).
inline void write_pictures(const Config& c, const Outcome& o) {
  const std::filesystem::path dir(c.out);
  const PanelLineLoads& mp = measured_panels[std::size_t(c.event - 1)];
  std::vector<scene::Series> force{{dir / "history.csv", 1, panel_count + 4, "P_t", 1, 1e-6}};
  const std::filesystem::path window_csv = dir / "window.csv";
  if (o.window.window.reached) {
    const SteadyWindow& w = o.window.window;
    const double mean = o.window.force.mean;
    scene::OutputFile file(window_csv);
    file.stream() << "time_s,force_mn\n" << w.start << ",0\n" << w.start << ',' << mean << '\n' << w.end << ',' << mean
                  << '\n' << w.end << ",0\n";
    file.close();
    force.push_back({window_csv, 1, 2, w.steady ? "steady window, its mean" : "window (not steady), its mean", 1, 1, false, true});
  } else {
    std::filesystem::remove(window_csv); // an earlier run's window is not this one's
  }
  scene::plot_csv(force, dir / "total_force", "P_t, event " + std::to_string(c.event) + ", sim " + c.sim, "time [s]",
                  "P_t [MN]");
  {
    scene::OutputFile file(dir / "panels.csv");
    std::ostream& pc = file.stream();
    pc << "panel,icefrac_mean_kn_per_m,icefrac_max_kn_per_m,icefrac_std_kn_per_m,measured_mean_kn_per_m,measured_max_kn_per_m,"
          "measured_std_kn_per_m\n";
    for (int i = 0; i < panel_count; ++i)
      pc << i + 1 << ',' << o.line_load[std::size_t(i)].mean << ',' << o.line_load[std::size_t(i)].peak << ','
         << o.line_load[std::size_t(i)].stdev << ',' << mp.mean[std::size_t(i)] << ',' << mp.max[std::size_t(i)] << ','
         << mp.std[std::size_t(i)] << '\n';
    file.close();
  }
  const auto pc = dir / "panels.csv";
  scene::plot_csv({{pc, 1, 2, "icefrac mean", 1, 1, true}, {pc, 1, 5, "measured mean", 1, 1, true},
                   {pc, 1, 3, "icefrac max", 1, 1, true, true}, {pc, 1, 6, "measured max", 1, 1, true, true},
                   {pc, 1, 4, "icefrac std"}, {pc, 1, 7, "measured std"}},
                  dir / "panels",
                  "panel line loads, event " + std::string(event(c.event).id) + " sim " + c.sim + " vs Table " +
                      std::to_string(c.event == 1 ? 2 : 3),
                  "panel", "line load [kN/m]");
}

/// The default preset's record [s]: the README's figures are statistics over it.
inline constexpr double default_record = 4;

/// A line under the table when the run is shorter than the default record: its peak and
/// statistics are over the start of the load only, the table's measured ones over the
/// measured event's record and the README's over 4 s (empty otherwise).
inline std::string record_caveat(const Config& c, const Outcome& o) {
  if (!(o.simulated < default_record)) return {};
  char line[400];
  std::snprintf(line, sizeof line,
                "note: this run's peak %.3f MN is over %.3g s only; the measured figures (Table %d) are over the measured "
                "event's record, the README's icefrac figures over a %g s record: a shorter run sees the start of the load.\n",
                o.total.peak, o.simulated, c.event == 1 ? 10 : 11, default_record);
  return line;
}

/// The lines under the table on the steady window: one saying it was not reached, or P_t over it
/// with its intervals and the expected maximum over the measured duration, and the panels' shares.
inline std::string window_lines(const Config& c, const Outcome& o) {
  const Event& ev = event(c.event);
  const WindowFigures& w = o.window;
  char line[600];
  if (!w.window.reached) {
    std::snprintf(line, sizeof line,
                  "window: not reached: the record ends at %.3g s, before embedment at (D/2)/V = %g s plus a %g s window; "
                  "the figures above are over the whole record.\n",
                  o.time.empty() ? 0.0 : o.time.back(), w.embedment, min_window);
    return line;
  }
  const RecordStatistics& f = w.force;
  std::string s;
  char steady[120];
  if (w.window.steady) std::snprintf(steady, sizeof steady, "steady");
  else
    std::snprintf(steady, sizeof steady, "NOT steady: its halves' means differ by %.3f > %.3f MN", w.window.halves_difference,
                  w.window.halves_tolerance);
  std::snprintf(line, sizeof line,
                "window %.1f-%.1f s after embedment (%s): mean %.3f MN [%.3f, %.3f], std %.3f MN [%.3f, %.3f] (95 %%), "
                "tau %.2f s, N_eff %.0f\n",
                w.window.start, w.window.end, steady, f.mean, f.mean_ci.lower, f.mean_ci.upper, f.stdev, f.stdev_ci.lower,
                f.stdev_ci.upper, f.tau, f.effective_samples);
  s += line;
  if (w.extreme)
    std::snprintf(line, sizeof line,
                  "window peak %.3f MN; expected max over %g s %.3f MN (Gumbel of %.2f s block maxima) against the measured %.2f\n",
                  f.peak, ev.duration, w.extreme->expected_maximum, w.extreme->block_duration,
                  measured_force[std::size_t(c.event - 1)].peak_mn);
  else
    std::snprintf(line, sizeof line, "window peak %.3f MN; no expected max over %g s: fewer than %zu blocks of %g tau\n",
                  f.peak, ev.duration, min_blocks, block_taus);
  s += line;
  const Shares measured = measured_shares(c.event);
  if (w.shares && measured) {
    s += "panel shares over the window (measured, Table " + std::string(c.event == 1 ? "2" : "3") + "):";
    for (std::size_t i = 0; i < std::size_t(panel_count); ++i) {
      std::snprintf(line, sizeof line, " %zu: %.2f (%.2f)", i + 1, (*w.shares)[i].share, (*measured)[i].share);
      s += line;
    }
    s += '\n';
  }
  return s;
}

/// The comparison table: P_t statistics measured, the paper's simulation, icefrac.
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
  s << record_caveat(c, o) << window_lines(c, o);
  return s.str();
}

} // namespace icefrac::rubble
