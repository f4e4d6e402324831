#pragma once
// One icefrac-rubble run: the scene from the options, the step loop with the panel sampling at
// the measured event's rate (window means, as the measured panels were sampled), VTK
// snapshots, the history and the statistics of the record, judged as the measurement is: over
// the steady window after embedment, with confidence intervals and the expected maximum over
// the measured record's duration.
#include "config.hpp"
#include "simulation.hpp"
#include "snapshot.hpp"

#include <icefrac/measure/extremes.hpp>
#include <icefrac/measure/record_statistics.hpp>
#include <icefrac/measure/statistics.hpp>

#include <scene/output.hpp>
#include <scene/parallel.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace icefrac::rubble {

using Stats = WindowStatistics<double>; ///< peak, mean, population std of a history

/// The statistics of a whole history x sampled at t.
inline Stats statistics(const std::vector<double>& t, const std::vector<double>& x) {
  return x.empty() ? Stats{} : window_statistics<double>(t, x, t.front(), t.back());
}

/// When the load can first be steady [s]: the rubble reaches the whole instrumented arc (panels
/// 1-9, 162 degrees) once the structure has entered it by about one radius, D/2 = 3.75 m, at
/// the drift speed V: (D/2)/V, 15 s in event 1, 25 s in event 2.
inline double embedment_time(const Event& ev) { return 0.5 * lighthouse_diameter / ev.drift_speed; }

/// The shortest window judged [s]: about six crushing cycles of a 0.2 m block at 0.25 m/s
/// (0.8 s each), three at 0.15 m/s; a shorter one says little about steadiness.
inline constexpr double min_window = 5;
/// Blocks for the maxima: 10 autocorrelation times, i.e. 5 independent samples, so that
/// neighbouring maxima are nearly independent; at least 8 of them for the Gumbel fit.
inline constexpr double block_taus = 10;
inline constexpr std::size_t min_blocks = 8;

/// A part's share of the panels' total, its CoV and max/mean; empty when a mean is negative or
/// all are 0 (no share is defined then).
using Shares = std::optional<std::array<LoadShare, panel_count>>;

/// The shares of panels 1-9 from their means, standard deviations and maxima (any one unit).
inline Shares panel_shares(const std::array<double, panel_count>& mean, const std::array<double, panel_count>& stdev,
                           const std::array<double, panel_count>& max) {
  double sum = 0;
  for (double m : mean) {
    if (!(m >= 0)) return std::nullopt;
    sum += m;
  }
  if (!(sum > 0)) return std::nullopt;
  const std::vector<LoadShare> s = load_shares<double>(mean, stdev, max);
  std::array<LoadShare, panel_count> a{};
  std::copy(s.begin(), s.end(), a.begin());
  return a;
}

/// The record over its steady window after embedment (icefrac/measure/record_statistics.hpp).
struct WindowFigures {
  double embedment = 0;  ///< [s] the window's lower bound, embedment_time()
  SteadyWindow window;   ///< reached false: the record ends before embedment_time() + min_window
  RecordStatistics force; ///< of P_t [MN] over the window
  std::optional<ExtremeEstimate> extreme; ///< P_t's expected maximum over the measured duration [MN]; none: too few blocks
  std::size_t block = 0; ///< [samples] the blocks' length (block_taus autocorrelation times)
  std::array<Stats, panel_count> line_load{}; ///< [kN/m] over the window
  Shares shares;         ///< of the panels over the window
};

/// What one run produced (also what the tests read).
struct Outcome {
  double rate = 0;                                 ///< [Hz] the sampling rate: the measured event's
  std::vector<double> time;                        ///< [s], sample ends
  std::vector<std::array<double, panel_count>> panel; ///< [N], window means
  std::vector<double> px, py, pt;                  ///< [N]
  Stats total;                                     ///< of P_t [MN]
  Stats second_half;                               ///< of P_t [MN] over the record's second half, after the load has built up
  double second_half_from = 0;                     ///< [s] where that half starts: half the last sample's time
  std::array<Stats, panel_count> line_load{};      ///< [kN/m]
  Shares shares;                                   ///< of the panels over the whole record
  WindowFigures window;                            ///< over the steady window after embedment
  std::size_t blocks = 0, fine_blocks = 0, bonds = 0, bonds_left = 0, eroded = 0, piled = 0;
  double dt = 0, simulated = 0, wall = 0, dissipated = 0;
  double step_wall = 0; ///< [s] of the step loop alone (no build, no writing after it)
  double mean_drift_speed = 0; ///< of the free blocks at the end [m/s]
  double crushed = 0; ///< crushing dissipation, bonds and structure [J]
  long steps = 0, total_steps = 0; ///< reached and requested
  long vtk_files = 0;
  bool interrupted = false;
  std::string failed; ///< non-empty: the state turned non-finite ("non-finite state at step N")
};

/// Refuses a field that would not fit in memory (InputError): fine blocks over the fine zone,
/// coarse ones over the whole field, about 4 kB a block with its bonds and contacts.
inline void check_field_memory(const Config& c) {
  const double fine = std::min(2 * c.fine_half_width, c.width) * std::min(c.fine_depth, c.length) / (c.block * c.block) * c.layers;
  const double coarse = c.width * c.length / std::pow(c.block * c.coarsening, 2);
  scene::check_memory(4000 * (fine + coarse), "a field of about " + std::to_string(std::llround(fine + coarse)) +
                                                  " blocks (--block, --width, --length, --fine-half-width, --fine-depth)");
}

/// The scene the options describe (throws ParameterError on a bad one).
template <class T> Rubble<T> make_scene(const Config& c) {
  check_field_memory(c);
  const Event& ev = event(c.event);
  FieldSpec<T> spec;
  spec.width = T(c.width);
  spec.length = T(c.length);
  spec.thickness = T(ev.thickness);
  spec.block = T(c.block);
  spec.layers = c.layers;
  spec.coarsening = c.coarsening;
  spec.fine_half_width = T(c.fine_half_width);
  spec.fine_depth = T(c.fine_depth);
  spec.thickness_cov = T(c.thickness_cov);
  spec.thickness_length = T(c.thickness_length);
  spec.seed = c.seed;
  RunOptions<T> opt;
  opt.drift_speed = T(ev.drift_speed);
  opt.mass_scaling = T(c.mass_scaling);
  opt.dt_safety = T(c.dt_safety);
  opt.structure = !c.no_structure;
  opt.pile_up = !c.no_pile_up;
  opt.crush_cycle = T(c.crush_cycle);
  opt.crush_residual = T(c.crush_residual);
  opt.intfail = c.intfail;
  opt.scatter = T(c.scatter);
  opt.seed = c.seed;
  RubbleMaterial<T> mat = RubbleMaterial<T>::from(*find_simulation(c.sim));
  mat.knee = c.bond_curve == "knee";
  return Rubble<T>(make_field(spec), mat, opt);
}

/// The panel forces as window means at `rate` [Hz] and their resultants P_x, P_y, P_t (eq 1-5).
template <class T> class PanelSampler {
public:
  PanelSampler(T theta, double dt, double rate)
      : theta_(theta), layout_(panel_layout(theta)), dt_(dt), window_(1 / rate), next_(window_) {}
  /// This step's panel forces, at the step's end `time` [s]; the window closes at its end or on
  /// the last step, and its means go to o. Returns true when it closed.
  bool add(const std::array<T, panel_count>& pf, double time, bool last, Outcome& o) {
    for (int i = 0; i < panel_count; ++i) acc_[std::size_t(i)] += double(pf[std::size_t(i)]) * dt_;
    acc_time_ += dt_;
    if (!(time >= next_ - 1e-9 || last)) return false;
    std::array<double, panel_count> mean{};
    std::array<T, panel_count> meanT{};
    for (int i = 0; i < panel_count; ++i) {
      mean[std::size_t(i)] = acc_[std::size_t(i)] / acc_time_;
      meanT[std::size_t(i)] = T(mean[std::size_t(i)]);
    }
    const PanelResultant<T> g = layout_.resolve(std::span<const T>(meanT), theta_, T(0));
    o.time.push_back(time);
    o.panel.push_back(mean);
    o.px.push_back(double(g.Px));
    o.py.push_back(double(g.Py));
    o.pt.push_back(double(g.Pt));
    acc_.fill(0);
    acc_time_ = 0;
    next_ += window_;
    return true;
  }

private:
  T theta_;
  PanelLayout<T> layout_;
  double dt_, window_, next_, acc_time_ = 0;
  std::array<double, panel_count> acc_{};
};

/// The run folder's history.csv: time, the 9 panel forces, P_x, P_y, P_t [N].
inline std::unique_ptr<scene::CsvWriter> open_history(const std::filesystem::path& dir) {
  std::vector<std::string> cols{"time_s"};
  for (int i = 1; i <= panel_count; ++i) cols.push_back("panel" + std::to_string(i) + "_N");
  cols.insert(cols.end(), {"Px_N", "Py_N", "Pt_N"});
  return std::make_unique<scene::CsvWriter>(dir / "history.csv", cols);
}

/// The last sample of o as a history row.
inline std::vector<double> history_row(const Outcome& o) {
  std::vector<double> row{o.time.back()};
  row.insert(row.end(), o.panel.back().begin(), o.panel.back().end());
  row.insert(row.end(), {o.px.back(), o.py.back(), o.pt.back()});
  return row;
}

/// The statistics of o's record (o.time, o.panel, o.pt at o.rate) for event ev: over the whole
/// record and its second half, and over the steady window after embedment.
inline void record_figures(const Event& ev, Outcome& o) {
  std::vector<double> mn(o.pt.size());
  for (std::size_t k = 0; k < o.pt.size(); ++k) mn[k] = o.pt[k] * 1e-6;
  o.total = statistics(o.time, mn);
  // a measured event starts with load already on the structure (seed 001 section 5); a run
  // starts from first contact, so the first half of a short record is mostly that build-up
  if (!mn.empty()) {
    o.second_half_from = o.time.back() / 2;
    o.second_half = window_statistics<double>(o.time, mn, o.second_half_from, o.time.back());
  }
  std::array<std::vector<double>, panel_count> line;
  for (int i = 0; i < panel_count; ++i) {
    line[std::size_t(i)].resize(o.panel.size());
    for (std::size_t k = 0; k < o.panel.size(); ++k) line[std::size_t(i)][k] = o.panel[k][std::size_t(i)] / panel_width * 1e-3;
    o.line_load[std::size_t(i)] = statistics(o.time, line[std::size_t(i)]);
  }
  const auto shares_of = [](const std::array<Stats, panel_count>& s) {
    std::array<double, panel_count> mean{}, stdev{}, max{};
    for (std::size_t i = 0; i < s.size(); ++i) {
      mean[i] = s[i].mean;
      stdev[i] = s[i].stdev;
      max[i] = s[i].peak;
    }
    return panel_shares(mean, stdev, max);
  };
  o.shares = shares_of(o.line_load);

  WindowFigures& w = o.window;
  w.embedment = embedment_time(ev);
  if (mn.empty()) return;
  const auto min_samples = std::max<std::size_t>(4, std::size_t(std::ceil(min_window * o.rate)));
  w.window = steady_window<double>(o.time, mn, o.rate, w.embedment, min_samples);
  if (!w.window.reached) return;
  const std::span<const double> force = std::span<const double>(mn).subspan(w.window.first);
  w.force = record_statistics<double>(force, o.rate);
  w.block = std::max<std::size_t>(1, std::size_t(std::ceil(block_taus * w.force.autocorrelation.tau)));
  if (force.size() / w.block >= min_blocks && double(w.block) / o.rate <= ev.duration) w.extreme = expected_maximum<double>(force, o.rate, w.block, ev.duration);
  for (std::size_t i = 0; i < std::size_t(panel_count); ++i)
    w.line_load[i] = window_statistics<double>(o.time, line[i], w.window.start, w.window.end);
  w.shares = shares_of(w.line_load);
}

/// What the run ends with: counts, the drift of the free blocks, the statistics of the record.
template <class T> void close_outcome(const Rubble<T>& rubble, const Event& ev, Outcome& o) {
  o.steps = rubble.steps();
  o.simulated = double(rubble.time());
  o.bonds_left = rubble.bonds();
  o.dissipated = double(rubble.bond_dissipation());
  o.crushed = double(rubble.crushing_dissipation());
  o.eroded = rubble.eroded();
  o.piled = rubble.piled();
  double vs = 0;
  std::size_t nf = 0;
  for (std::size_t q = 0; q < rubble.particles().size(); ++q)
    if (rubble.particles().blocked[q] == 0) {
      vs += double(rubble.ground_velocity(q)[1]);
      ++nf;
    }
  o.mean_drift_speed = nf ? vs / double(nf) : 0;
  record_figures(ev, o);
}

/// Builds the scene, steps it to c.duration and samples the panels at the event's measured rate
/// (seed 001 section 5: 50 Hz event 1, 30 Hz event 2); with `write`, history.csv
/// and vtk/ go to c.out (and Ctrl-C stops the run cleanly). Throws ParameterError /
/// std::runtime_error on bad input.
template <class T> Outcome run(const Config& c, bool write) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (c.threads > 0) scene::set_threads(c.threads);
  if (write) scene::catch_interrupt(); // the field build too honours Ctrl-C (at its first step)
  Rubble<T> rubble = make_scene<T>(c);
  const Event& ev = event(c.event);
  Outcome o;
  o.rate = ev.measured_rate;
  o.blocks = rubble.particles().size();
  for (const auto& b : rubble.field().blocks) o.fine_blocks += b.fine ? 1 : 0;
  o.bonds = rubble.initial_bonds();
  o.dt = double(rubble.dt());
  check::require(std::isfinite(o.dt) && o.dt > 0, "time step", o.dt, "(0, inf) s (from --block, --mass-scaling, --dt-safety)");
  const long total_steps = long(std::ceil(c.duration / o.dt));
  o.total_steps = total_steps;

  const std::filesystem::path dir(c.out);
  std::unique_ptr<scene::CsvWriter> csv;
  if (write) {
    scene::make_run_folder(dir, true);
    csv = open_history(dir);
  }
  const double vtk_every = c.snapshot_interval < 0 ? c.duration / 10 : c.snapshot_interval; // config.hpp resolves it
  double next_vtk = 0;
  std::unique_ptr<scene::vtk::Snapshots> series; // an earlier run's snapshots go when this one's start
  if (write && vtk_every > 0) series = std::make_unique<scene::vtk::Snapshots>(dir / "vtk");
  else if (write) scene::vtk::remove_snapshots(dir / "vtk"); // none this run: none of an earlier one either
  const auto snapshot = [&]() {
    if (!series || o.vtk_files >= scene::max_vtk_files) return; // config.hpp bounds the count
    ++o.vtk_files;
    write_snapshot(*series, rubble, !c.no_structure);
  };
  scene::Progress progress("rubble " + c.sim, !c.quiet);
  PanelSampler<T> sampler(deg(T(ev.drift_direction_deg)), o.dt, o.rate);
  const auto step_start = std::chrono::steady_clock::now();
  for (long n = 0; n < total_steps; ++n) {
    if (double(rubble.time()) >= next_vtk - 1e-12 && vtk_every > 0) {
      snapshot();
      next_vtk += vtk_every;
    }
    try {
      rubble.step();
    } catch (const scene::NonFiniteState&) { // the contact grid saw it before the sampler did
      o.failed = "non-finite state at step " + std::to_string(n + 1);
      break;
    }
    if (sampler.add(rubble.panel_forces(), double(rubble.time()), n + 1 == total_steps, o)) {
      // once a sample window: positions and the resultant finite, else stop before writing it
      bool finite = std::isfinite(o.pt.back());
      for (const auto& x : rubble.particles().position) finite = finite && x.allFinite();
      if (!finite) {
        o.failed = "non-finite state at step " + std::to_string(n + 1);
        break;
      }
      if (csv) csv->row(history_row(o));
    }
    if (n % 200 == 0)
      progress.update(double(rubble.time()) / c.duration, n,
                      "Pt " + std::to_string(o.pt.empty() ? 0.0 : o.pt.back() * 1e-6).substr(0, 5) + " MN  bonds " +
                          std::to_string(rubble.bonds()));
    if (write && scene::interrupt_requested()) {
      o.interrupted = true;
      break;
    }
  }
  o.step_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count();
  if (csv) csv->close();
  progress.finish(o.interrupted || !o.failed.empty() ? double(rubble.time()) / c.duration : 1.0, long(rubble.steps()),
                  double(rubble.time()));
  if (o.failed.empty()) snapshot();
  close_outcome(rubble, ev, o);
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return o;
}

} // namespace icefrac::rubble
