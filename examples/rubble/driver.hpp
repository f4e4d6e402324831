#pragma once
// icefrac-rubble: the whole program is run_cli() (main() only calls it), so tests drive it
// directly. The jobs have a file each: config.hpp (options and presets), run.hpp (the run loop,
// sampling at the measured rate, statistics), report.hpp (summary.json, pictures, the comparison table).
#include "config.hpp"
#include "ensemble.hpp"
#include "report.hpp"
#include "run.hpp"

#include <scene/cli.hpp>

#include <iostream>
#include <stdexcept>

namespace icefrac::rubble {

/// --ensemble N: the members, then the ensemble's summary.json, pictures and table.
inline scene::ExitCode run_ensemble_cli(const Config& c) {
  const std::vector<Outcome> members = run_ensemble(c, c.ensemble);
  const EnsembleStatistics e = ensemble_statistics(members);
  write_ensemble_summary(c, members, e);
  write_ensemble_pictures(c, e);
  std::cout << "icefrac-rubble: event " << event(c.event).id << ", sim " << c.sim << ", " << members.size()
            << " seeds from " << c.seed << " (scatter " << c.scatter << "), run folder " << c.out << "\n\n"
            << ensemble_table(c, e, members.size());
  return scene::interrupt_requested() ? scene::ExitCode(scene::interrupt_exit_code()) : scene::exit_done;
}

/// The program: exit 0 on success, 2 on a bad option (one line naming it), 1 on a failed run
/// (a failed write, a non-finite state: summary.json says at which step), 130 / 143 when
/// interrupted by SIGINT / SIGTERM (scene/cli.hpp).
inline int run_cli(int argc, const char* const* argv) {
  Config c;
  CLI::App app{"icefrac-rubble: an ice rubble field drifting into the Norstromsgrund lighthouse (seed 001)"};
  add_options(app, c);
  return scene::run_cli(app, argc, argv, [&] {
    apply_preset(c);
    check_simulation(c);
    check_crushing(app, c);
    resolve_snapshots(app, c);
    if (c.ensemble > 0) return int(run_ensemble_cli(c));
    const Outcome o = run<double>(c, true);
    write_summary<double>(c, o);
    if (!o.failed.empty()) throw std::runtime_error(o.failed + "; " + c.out + " holds the samples before it");
    write_pictures(c, o);
    std::cout << "icefrac-rubble: event " << event(c.event).id << ", sim " << c.sim << ", " << o.blocks << " blocks ("
              << o.fine_blocks << " fine), " << o.bonds << " bonds (" << o.bonds_left << " left), " << o.simulated
              << " s simulated in " << o.wall << " s, run folder " << c.out << "\n\n"
              << comparison_table(c, o);
    return o.interrupted ? scene::interrupt_exit_code() : scene::exit_done;
  });
}

} // namespace icefrac::rubble
