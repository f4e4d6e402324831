// icefrac-cylinder: seed 002's ice compression test (50 x 50 mm cylinder between rigid plates)
// and its hyperboloid specimen in tension and compression, with Yade's CPM bond law.
//   icefrac-cylinder                          # the default: compression of the cylinder
//   icefrac-cylinder --mode hyperboloid-tension --out runs/ht
//   icefrac-cylinder --packing yade.txt --mode hyperboloid-compression --loading ends
// Run with no arguments for the default test; --help lists the options (README.md).
#include "driver.hpp"

int main(int argc, char** argv) {
  icefrac::scene::short_waits_by_default(argv);
  return icefrac::cylinder::run_cli(argc, argv);
}
