// Exits 0 only if the installed testing/ headers compile from the package (the umbrella header
// leaves them out) and one of them runs: every checker is exercised in the test modules and in
// docs/extending.md, so this one instantiates only the cheapest to compile.
#include <icefrac/cohesive/tslc.hpp>
#include <icefrac/testing/check_cohesive_curve.hpp>
#include <icefrac/testing/check_elastic_law.hpp>
#include <icefrac/testing/check_yield_surface.hpp>

#include <cstdio>

int main() {
  const auto r = icefrac::testing::check_cohesive_curve(icefrac::BilinearTslc<double>(0.2));
  std::printf("check_cohesive_curve(BilinearTslc(0.2)): %s\n", r.text().c_str());
  return r.ok() ? 0 : 1;
}
