// icefrac-floe: seed 000's ice floe (10 m diameter, 1 m thick, 0.2 m/s) against a rigid
// structure, with fragmenting elastic-viscoplastic discrete elements. Writes a run folder:
// summary.json, history.csv, vtk/ snapshots and the force history with and without
// fragmentation (force.png through gnuplot, or force.svg). --help lists the options (README.md).
#include "driver.hpp"

int main(int argc, char** argv) {
  icefrac::scene::short_waits_by_default(argv);
  return icefrac::floe::run_cli(argc, argv);
}
