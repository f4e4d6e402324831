// fill_shape against Yade's randomDensePack on the same specimens: seed 002's 100 mm
// hyperboloid and the 50 x 50 mm cylinder, r = 1.5 mm, spheresInCell = 2000 (Yade's figures,
// several seeds, in tests/data/yade/packing_stats.json, from bench/yade_packing_stats.sh).
#include "support.hpp"

#include <scene/packing.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

using namespace icefrac;
using namespace icefrac::scene;

namespace {

struct YadeLikeStats {
  double particles = 0, solid_fraction = 0, particles_per_m3 = 0, bonds_per_particle = 0;
  double radius_mean = 0, radius_std = 0, radius_min = 0, radius_max = 0;
};

// the statistics bench/yade_packing_stats.py takes of a Yade packing, on one of ours
YadeLikeStats yade_like_stats(const std::vector<Sphere<double>>& s, const Shape<double>& shape, double factor) {
  YadeLikeStats st;
  const double n = double(s.size()), v = shape.volume();
  st.particles = n;
  st.solid_fraction = 1 - porosity(s, shape);
  st.particles_per_m3 = n / v;
  st.bonds_per_particle = double(bond_pairs(s, factor).size()) / n;
  st.radius_min = s.front().radius;
  st.radius_max = s.front().radius;
  double sum = 0, sum2 = 0;
  for (const auto& q : s) {
    sum += q.radius;
    st.radius_min = std::min(st.radius_min, q.radius);
    st.radius_max = std::max(st.radius_max, q.radius);
  }
  st.radius_mean = sum / n;
  for (const auto& q : s) sum2 += (q.radius - st.radius_mean) * (q.radius - st.radius_mean);
  st.radius_std = std::sqrt(sum2 / n);
  return st;
}

nlohmann::json yade_packing_stats() {
  std::ifstream in(std::string(ICEFRAC_TEST_DATA_DIR) + "/yade/packing_stats.json");
  REQUIRE(in);
  return nlohmann::json::parse(in);
}

} // namespace

// double only: the checks are statistical (2 % of a sample of ~5000 spheres), far above either
// scalar's rounding, and one packing of each specimen costs about 2 s in Release.
TEST_CASE("fill_shape reproduces Yade's randomDensePack statistics within 2 %", "[scene][packing][yade]") {
  const auto data = yade_packing_stats();
  const auto shape_name = GENERATE(as<std::string>{}, "hyperboloid", "cylinder");
  const auto& y = data.at("shapes").at(shape_name);
  const double length = y.at("length_m"), end_radius = y.at("end_radius_m"), neck = y.at("neck_ratio");
  const double radius = y.at("radius_m"), factor = y.at("interaction_factor");
  const auto shape = shape_name == "hyperboloid" ? Shape<double>::hyperboloid(length, end_radius, neck * end_radius)
                                                 : Shape<double>::cylinder(2 * end_radius, length);
  CHECK(shape.volume() == Approx(double(y.at("specimen_volume_m3"))).epsilon(1e-12)); // the same specimen
  const auto& mean = y.at("mean");
  const auto& sd = y.at("std");
  // Tolerance: 2 % is the goal. Yade's own packings scatter seed to seed by 1.0-2.2 % (relative
  // standard deviation of these statistics over its 5 seeds: its compaction stops at a cell
  // fraction of 0.545-0.569), so its mean is known to sigma / sqrt(5) <= 1 %, and one of our
  // packings scatters by about 0.6 %: 2 % is two standard errors of Yade's mean, the finest
  // comparison this data supports. Checked here, so that new data cannot make it meaningless.
  const double tol = 0.02, runs = double(y.at("runs").size());
  for (const char* key : {"particles", "solid_fraction", "porosity", "particles_per_m3", "bonds_per_particle"})
    CHECK(double(sd.at(key)) / std::sqrt(runs) / double(mean.at(key)) <= tol / 2);
  const auto ours = yade_like_stats(fill_shape(shape, radius, 0.0, 1, int(y.at("spheres_in_cell"))), shape, factor);
  INFO(shape_name << ": " << ours.particles << " particles, solid fraction " << ours.solid_fraction << ", bonds per particle "
                  << ours.bonds_per_particle);
  CHECK(ours.solid_fraction == Approx(double(mean.at("solid_fraction"))).epsilon(tol));
  CHECK(1 - ours.solid_fraction == Approx(double(mean.at("porosity"))).epsilon(tol));
  CHECK(ours.particles_per_m3 == Approx(double(mean.at("particles_per_m3"))).epsilon(tol));
  CHECK(ours.bonds_per_particle == Approx(double(mean.at("bonds_per_particle"))).epsilon(tol));
  // radius distribution: Yade's rRelFuzz = 0 gives one radius, so the spread is judged against
  // the mean radius (2 % of it), not relative to Yade's zero
  CHECK(ours.radius_mean == Approx(double(mean.at("radius_mean_m"))).epsilon(tol));
  CHECK(ours.radius_min == Approx(double(mean.at("radius_min_m"))).epsilon(tol));
  CHECK(ours.radius_max == Approx(double(mean.at("radius_max_m"))).epsilon(tol));
  CHECK(std::abs(ours.radius_std - double(mean.at("radius_std_m"))) <= tol * double(mean.at("radius_mean_m")));
}

TEST_CASE("the packing cell has the shape's proportions and Yade's sphere count", "[scene][packing]") {
  // Yade's randomDensePack keeps the predicate's bounding-box proportions (keepProportions) and
  // sizes the cell for spheresInCell spheres; our cell: the same count at the aimed fraction
  const auto h = Shape<double>::hyperboloid(0.1, 0.025, 0.02);
  const double r = 1.5e-3, fraction = yade_cell_fraction<double>;
  const Vec3<double> cell = packing_cell(h, r, 0.0, 2000, fraction);
  CHECK(cell[2] / cell[0] == Approx(2.0).epsilon(1e-12));
  CHECK(cell[1] == Approx(cell[0]).epsilon(1e-12));
  const double sphere = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  CHECK(fraction * cell.prod() / sphere == Approx(2000).epsilon(1e-9));
  // a tiny cell is held at 8 radii a side, as Yade's
  const Vec3<double> small = packing_cell(Shape<double>::cylinder(0.01, 0.01), r, 0.0, 50, fraction);
  CHECK(small.minCoeff() == Approx(8 * r).epsilon(1e-12));
}
