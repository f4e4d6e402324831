// icefrac-rubble: seed 001's ice rubble field against the Norstromsgrund lighthouse.
// Run with no arguments for the default scene (event 1, sim 1-1); --help lists the options.
#include "driver.hpp"

int main(int argc, char** argv) {
  icefrac::scene::short_waits_by_default(argv);
  return icefrac::rubble::run_cli(argc, argv);
}
