// Homogeneity of the periodic packing cell: the number of centres in a window scatters as little
// as in Yade's compacted cells (figures in tests/data/yade/packing_stats.json, from
// bench/yade_packing_stats.sh). A cell grown from independent random positions scatters more,
// and its hyperboloids fail in tension 7-10 % below those cut from Yade's cells (README,
// cylinder packing paragraph): the start from a non-overlapping cloud is what closes that.
#include "support.hpp"

#include <scene/packing.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

using namespace icefrac;
using namespace icefrac::scene;

namespace {

nlohmann::json yade_cell_figures() {
  std::ifstream in(std::string(ICEFRAC_TEST_DATA_DIR) + "/yade/packing_stats.json");
  REQUIRE(in);
  return nlohmann::json::parse(in);
}

} // namespace

TEMPLATE_TEST_CASE("number dispersion: 0 on a lattice, 1 on independent positions", "[scene][packing]", float, double) {
  using T = TestType;
  PeriodicBox<T> box;
  box.size = Vec3<T>(T(1), T(1), T(2));
  // a 10 x 10 x 20 lattice, two points a box side in every partition: every box holds 8
  std::vector<Sphere<T>> lattice;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 20; ++k)
        lattice.push_back({Vec3<T>(T(0.025 + 0.1 * i), T(0.025 + 0.1 * j), T(0.025 + 0.1 * k)), T(0.01)});
  CHECK(number_dispersion(lattice, box, T(0.2)) == 0.0); // integer counts, all alike
  // independent uniform positions: multinomial counts over B boxes, E[var / mean] = 1 - 1/B;
  // one partition of B = 1000 boxes scatters by sqrt(2 / B) = 0.045 (the 8 shifted partitions
  // are correlated, so no better): 0.15 is 3.3 of those, with a fixed seed
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Sphere<T>> poisson(40000);
  for (auto& q : poisson) q = {Vec3<T>(T(u(rng)), T(u(rng)), T(2 * u(rng))), T(0.01)};
  CHECK(number_dispersion(poisson, box, T(0.1)) == Approx(1 - 1.0 / 2000).margin(0.15));
  CHECK_THROWS_AS(number_dispersion(poisson, box, T(0)), ParameterError);
}

TEMPLATE_TEST_CASE("random cloud: no overlaps at Yade's cloud fraction, reproducibly", "[scene][packing]", float, double) {
  using T = TestType;
  PeriodicBox<T> box;
  box.size = Vec3<T>(T(0.02), T(0.02), T(0.04));
  const T r0 = T(1e-3), sphere = T(4.0 / 3.0 * std::numbers::pi) * r0 * r0 * r0;
  const auto n = std::size_t(std::lround(double(T(yade_cloud_fraction) * box.size.prod() / sphere)));
  const std::vector<T> r(n, r0);
  std::mt19937_64 a(9), b(9);
  const auto x = random_cloud(box, r, a);
  CHECK(x == random_cloud(box, r, b));
  std::vector<Sphere<T>> s;
  for (std::size_t p = 0; p < n; ++p) {
    for (int k = 0; k < 3; ++k) {
      CHECK(x[p][k] >= box.lo[k]);
      CHECK(x[p][k] < box.lo[k] + box.size[k]);
    }
    s.push_back({x[p], r0});
  }
  // every pair apart by at least the sum of radii (minimum image), up to rounding of the distance
  for (const Pair& pr : find_pairs(x, r, T(1), T(0), &box))
    CHECK(box.shortest(x[std::size_t(pr.i)], x[std::size_t(pr.j)]).norm() >= 2 * r0 * (1 - 8 * test::eps<T>));
  // far from random sequential addition's jamming (0.38), so no sphere needed its last try: the
  // cloud is already more uniform than independent positions (dispersion 1)
  CHECK(number_dispersion(s, box, T(4) * r0) < 0.6);
}

// double only: statistical (cells of 2000 spheres), each about 0.4 s in Release
TEST_CASE("the packing cell is as homogeneous as Yade's compacted cells", "[scene][packing][yade]") {
  const auto data = yade_cell_figures();
  const auto shape_name = GENERATE(as<std::string>{}, "hyperboloid", "cylinder");
  const auto& y = data.at("shapes").at(shape_name);
  const double length = y.at("length_m"), end_radius = y.at("end_radius_m"), neck = y.at("neck_ratio");
  const double radius = y.at("radius_m");
  const auto shape = shape_name == "hyperboloid" ? Shape<double>::hyperboloid(length, end_radius, neck * end_radius)
                                                 : Shape<double>::cylinder(2 * end_radius, length);
  PeriodicBox<double> cell;
  cell.size = packing_cell(shape, radius, 0.0, int(y.at("spheres_in_cell")), yade_cell_fraction<double>);
  const int ours_n = 3;
  std::vector<std::vector<Sphere<double>>> cells;
  for (int seed = 1; seed <= ours_n; ++seed)
    cells.push_back(random_dense_packing(cell, radius, 0.0, std::uint64_t(seed), yade_cell_fraction<double>));
  for (const char* key : {"cell_dispersion_2d", "cell_dispersion_3d"}) {
    const double window = std::string(key) == "cell_dispersion_2d" ? 4 * radius : 6 * radius;
    std::vector<double> ours;
    for (const auto& c : cells) ours.push_back(number_dispersion(c, cell, window));
    double mean = 0, var = 0;
    for (double v : ours) mean += v / ours_n;
    for (double v : ours) var += (v - mean) * (v - mean) / (ours_n - 1);
    const double ymean = y.at("mean").at(key), ysd = y.at("std").at(key), yruns = double(y.at("runs").size());
    const double se = std::sqrt(ysd * ysd / yruns + var / ours_n);
    INFO(shape_name << " " << key << ": ours " << mean << " +- " << std::sqrt(var) << ", Yade " << ymean << " +- " << ysd);
    if (std::string(key) == "cell_dispersion_3d") {
      // 3 diameters, the scale of the weak sections across a 40 mm neck: the two means differ by
      // less than 2.5 standard errors of their difference, each side's scatter from its own seeds
      // (Yade's 5 cells, our 3; the statistic scatters cell to cell by 3-10 %, far above
      // rounding). Independent starting positions gave +35 % and +47 % (README).
      CHECK(std::abs(mean - ymean) <= 2.5 * se);
    } else {
      // 2 diameters: a residual remains on the cubic cylinder cell (+6.5 %, 3 of these standard
      // errors; +1 % on the hyperboloid's), the frictional compaction's finer ordering that a
      // frictionless growth does not make; 10 % still tells this generator from independent
      // starting positions (+18 % and +20 %)
      CHECK(std::abs(mean - ymean) <= 0.10 * ymean);
    }
  }
}
