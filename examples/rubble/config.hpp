#pragma once
// icefrac-rubble's options: what the command line sets, the three presets that fill what it
// leaves unset, and the check of the --event / --sim pair.
#include "scene_data.hpp"

#include <scene/budget.hpp>
#include <scene/cli.hpp>
#include <scene/input_error.hpp>
#include <scene/snapshots.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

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
  double dt_safety = 0.8;
  double scatter = -1;       ///< < 0: 0, or ensemble_scatter with --ensemble
  unsigned long long seed = 1;
  int ensemble = 0;          ///< > 0: that many runs, seeds seed .. seed + ensemble - 1
  int intfail = 4;
  std::string bond_curve = "exponential";
  bool no_structure = false;
  bool no_pile_up = false;
  double crush_cycle = 0;    ///< [m]; 0: a flat C_x
  double crush_residual = 0; ///< [-] of a cycle's peak after its drop
  double thickness_cov = 0;  ///< [-]; 0: every column h
  double thickness_length = 2; ///< [m]
  int threads = 0;
  std::string out = "runs/rubble";
  double snapshot_interval = -1; ///< [s] simulated; 0: none; < 0: --duration / 10
  bool quiet = false;
};

/// The bond strength scatter of an ensemble unless --scatter sets one: the factor is uniform in
/// [0.9, 1.1] (std 5.8 %), so the mean strength stays the paper's while each seed draws its own
/// weakest faces, which is what moves the first crack of the intact sheet.
inline constexpr double ensemble_scatter = 0.1;

/// Fills the preset's values into every option the user left unset. Every preset uses the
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
  } else if (c.preset == "window") { // the paper's 60 s over the default's fine zone stretched along the whole path
    if (c.coarsening < 0) c.coarsening = 8;
    if (c.duration < 0) c.duration = paper_simulated_time;
    if (c.mass_scaling < 0) c.mass_scaling = 4;
    if (c.fine_half_width < 0) c.fine_half_width = lighthouse_diameter / 2 + 1.5;
    if (c.fine_depth < 0) c.fine_depth = ev.drift_speed * c.duration + 2;
  } else { // default: a fine zone 1.5 m wider than the structure on each side and 2 m deeper
    // than the penetration, coarse blocks of 1.6 m, 4 s, mass scaling 4
    if (c.coarsening < 0) c.coarsening = 8;
    if (c.duration < 0) c.duration = 4;
    if (c.mass_scaling < 0) c.mass_scaling = 4;
    if (c.fine_half_width < 0) c.fine_half_width = lighthouse_diameter / 2 + 1.5;
    if (c.fine_depth < 0) c.fine_depth = ev.drift_speed * c.duration + 2;
  }
  if (c.sim.empty()) c.sim = std::string(default_simulation(c.event));
  if (c.scatter < 0) c.scatter = c.ensemble > 0 ? ensemble_scatter : 0;
}

/// The options of icefrac-rubble, bound to c, by group; every one shows its unit and default.
inline void add_options(CLI::App& app, Config& c) {
  using scene::in_range;
  // the scene
  app.add_option("--event", c.event, "sub-load event of seed 001 Table 1: 1 (0603_0600) or 2 (2103_0900)")
      ->check(CLI::IsMember({1, 2}))->capture_default_str();
  app.add_option("--sim", c.sim, "parameter set of seed 001 Table 7 (1-1..1-6) or Table 8 (2-1..2-7)")
      ->check(scene::non_empty)->default_str("1-1 (2-1 with --event 2)");
  app.add_option("--preset", c.preset,
                 "default (200 mm blocks in a fine zone 1.5 m wider than the structure on each side, 4 s, mass "
                 "scaling 4), window (the same fine zone along the structure's whole 60 s path, 60 s, mass scaling 4) "
                 "or paper (200 mm blocks in a 22.5 m wide fine zone, 60 s, no mass scaling)")
      ->check(CLI::IsMember({"default", "window", "paper"}))->capture_default_str();
  app.add_option("--duration", c.duration, "simulated time [s] (at most 3600: 50 Hz history rows stay below 200000)")
      ->check(in_range(1e-3, 3600))->default_str("4 (60 with --preset window or paper)");
  app.add_option("--block", c.block, "plan size of the fine blocks [m]")->check(in_range(0.01, 50))->default_str("0.2");
  app.add_option("--layers", c.layers, "fine blocks over the thickness [-]")->check(CLI::Range(1, 64))->default_str("thickness / element z: 4");
  app.add_option("--coarsening", c.coarsening, "coarse blocks are this many fine blocks wide [-]")->check(CLI::Range(1, 16))->default_str("8 (4 with --preset paper)");
  app.add_option("--fine-half-width", c.fine_half_width, "fine zone |x| <= this [m]")->check(in_range(0, 1e4))->default_str("D / 2 + 1.5 (1.5 D with --preset paper)");
  app.add_option("--fine-depth", c.fine_depth, "fine zone depth behind the front [m]")->check(in_range(0, 1e4))->default_str("drift speed x duration + 2 (+ 2 D with --preset paper)");
  app.add_option("--width", c.width, "field width across the drift [m] (5 D)")->check(in_range(0.1, 1e4))->capture_default_str();
  app.add_option("--length", c.length, "field length along the drift [m] (6 D)")->check(in_range(0.1, 1e4))->capture_default_str();
  app.add_option("--thickness-cov", c.thickness_cov,
                 "std / mean of the fine columns' thickness, a Gaussian random field over the plan (with --seed) [-]; 0: "
                 "the event's h everywhere")
      ->check(in_range(0, 0.3))->capture_default_str();
  app.add_option("--thickness-length", c.thickness_length, "correlation length of that field [m]")
      ->check(in_range(1e-3, 1e4))->capture_default_str();
  app.add_flag("--no-structure", c.no_structure, "remove the lighthouse (the field drifts freely)");
  app.add_flag("--no-pile-up", c.no_pile_up, "erode blocks crushed through at the wall instead of piling their ice up beside it");
  app.add_option("--crush-cycle", c.crush_cycle,
                 "depth a block crushes per load-drop cycle against the lighthouse [m]: the pressure ramps to its peak over "
                 "30 % of it, the flakes leave the rest at no load, the mean is C_x; 0: a flat C_x")
      ->check(in_range(0, 10))->capture_default_str();
  app.add_option("--crush-residual", c.crush_residual,
                 "with --crush-cycle: the pressure left after a cycle's drop, as a fraction of its peak [-] (the peak "
                 "then falls to C_x / (0.15 + 0.7 x this)); 0: the flakes leave no load")
      ->check(in_range(0, 1))->capture_default_str();
  // bonds and scatter
  app.add_option("--intfail", c.intfail, "failed points (of 4) that delete a bond [-]")->check(CLI::Range(1, 4))->capture_default_str();
  app.add_option("--bond-curve", c.bond_curve,
                 "the bonds' normalized load curve: exponential (a linear rise and an exponential tail) or knee (the "
                 "paper's tabulated form, a knee at lambda = 0.1), both of area A_TSLC = 0.2683 and in series with the bulk")
      ->check(CLI::IsMember({"knee", "exponential"}))->capture_default_str();
  app.add_option("--scatter", c.scatter, "bond strengths scaled by U[1-s, 1+s] [-]")->check(in_range(0, 0.99))->default_str("0 (0.1 with --ensemble)");
  app.add_option("--seed", c.seed, "random seed of the scatter and the thickness field [-] (with --ensemble: the first member's)")
      ->check(scene::non_negative_integer)->capture_default_str();
  app.add_option("--ensemble", c.ensemble,
                 "run this many seeds (--seed, --seed + 1, ...) of the bond strength scatter (default 0.1 with this "
                 "option) and write their mean and std to summary.json, each run to seed_<seed>/ [-]")
      ->check(CLI::Range(1, 1000))->default_str("0: one run");
  // integration
  app.add_option("--mass-scaling", c.mass_scaling, "inertial / physical mass [-] (>= 1)")->check(in_range(1, 1e6))->default_str("4 (1 with --preset paper)");
  app.add_option("--dt-safety", c.dt_safety, "fraction of the stable time step [-]")->check(in_range(1e-3, 0.99))->capture_default_str();
  app.add_option("--threads", c.threads, "OpenMP threads [-] (0: the default)")->check(CLI::Range(0, 1024))->capture_default_str();
  // output
  app.add_option("--out", c.out, "run folder")->check(scene::non_empty)->capture_default_str();
  scene::add_snapshot_option(app, c.snapshot_interval, "--duration / 10");
  app.add_flag("--quiet", c.quiet, "no progress line");
}

/// c.sim resolved to its canonical name; InputError when it is unknown or of the other event.
inline void check_simulation(Config& c) {
  const auto sim = find_simulation(c.sim);
  if (!sim) throw scene::InputError("--sim " + c.sim + " is not in seed 001 Table 7 (1-1..1-6) or Table 8 (2-1..2-7)");
  if (sim->event != c.event)
    throw scene::InputError("--sim " + c.sim + " belongs to event " + std::to_string(sim->event) + ", not to --event " +
                            std::to_string(c.event));
  c.sim = std::string(sim->name);
}

/// InputError when --crush-residual is given without the cycles it shapes.
inline void check_crushing(const CLI::App& app, const Config& c) {
  if (c.crush_residual > 0 && !(c.crush_cycle > 0))
    throw scene::InputError("--crush-residual " + app.get_option("--crush-residual")->results().back() +
                            " needs --crush-cycle > 0 (a flat C_x has no drop)");
}

/// The snapshot interval: --duration / 10 when not given; InputError when a given one would
/// write more than scene::max_vtk_files files.
inline void resolve_snapshots(const CLI::App& app, Config& c) {
  if (c.snapshot_interval < 0) c.snapshot_interval = c.duration / 10;
  scene::check_snapshot_interval(app, c.snapshot_interval, c.duration, "--duration");
}

} // namespace icefrac::rubble
