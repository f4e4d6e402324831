// SortedBonds sums each particle's bonds in the bond loop, in the order Interactions::sum adds
// the stored forces: bit-identical to Interactions + sum() for any partition and thread count,
// with cross bonds between the parts and bonds that end on the way.
#include "support.hpp"

#include <scene/integrator.hpp>
#include <scene/interactions.hpp>
#include <scene/ordering.hpp>
#include <scene/packing.hpp>
#include <scene/sorted_bonds.hpp>

#include <random>

using namespace icefrac;
using namespace icefrac::scene;

namespace sorted_bonds_test { // the module is one unity build: names of its own
template <class T> struct Spring {
  T rest;
  Vec3<T> shear = Vec3<T>::Zero();
};

// a central spring with a shear part (torques not zero) that ends bond k at step 40 when k % 7 == 3
template <class T> auto spring(T kn, T ks, const int& step) {
  return [=, &step](std::size_t k, const SphereContact<T>& g, Spring<T>& s) {
    s.shear = g.rotate(s.shear) + g.shear_increment;
    SphereForce<T> f;
    f.force = kn * (g.distance - s.rest) * g.normal + ks * s.shear;
    if (step == 40 && k % 7 == 3) {
      f.force.setZero();
      f.keep = false;
    }
    return f;
  };
}

template <class T> struct Run {
  std::vector<Vec3<T>> x, w;
};

// sorted: SortedBonds cut into `parts` parts; else Interactions with its incidence sums
template <class T> Run<T> run(int threads, bool sorted, int parts) {
  set_threads(threads);
  const auto saved = parallel_threshold;
  parallel_threshold = 8; // the parallel paths on this small scene
  const auto spheres = along_curve(fill_shape(Shape<T>::cylinder(T(0.012), T(0.012)), T(1e-3), T(0.1), 7, 200));
  Particles<T> p = to_particles(spheres, T(2000));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t q = 0; q < p.size(); ++q) {
    p.velocity[q] = Vec3<T>(T(0.01 * u(rng)), T(0.01 * u(rng)), T(0.01 * u(rng)));
    p.angular_velocity[q] = Vec3<T>(T(10 * u(rng)), T(10 * u(rng)), T(10 * u(rng)));
  }
  Interactions<T, Spring<T>> list;
  SortedBonds<T, Spring<T>> bonds;
  for (const Pair& pr : bond_pairs(spheres, T(1.5))) {
    const Spring<T> s{(p.position[std::size_t(pr.j)] - p.position[std::size_t(pr.i)]).norm() * T(0.999)};
    if (sorted) bonds.add(pr, s);
    else list.add(pr, s);
  }
  const auto nw = Newton<T>::make(T(0.4));
  const T dt = T(2e-7);
  int step = 0;
  const auto law = spring<T>(T(2e5), T(1e5), step);
  for (step = 0; step < 120; ++step) {
    if (step == 60) { // the ended bonds go
      bonds.compact();
      list.compact();
    }
    if (sorted) bonds.prepare(p.size(), parts);
    else list.prepare(p.size());
    parallel_region(std::ptrdiff_t(p.size()), [&] {
      if (sorted) bonds.compute_in_team(p, dt, law);
      else list.compute_spheres_in_team(p, dt, law);
      team_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t qq) {
        const std::size_t q = std::size_t(qq);
        if (sorted) bonds.add_cross(q, p.force[q], p.torque[q]);
        else list.sum(q, p.force[q], p.torque[q]);
        integrate(p, nw, dt, q);
      });
    });
  }
  parallel_threshold = saved;
  return {p.position, p.angular_velocity};
}
} // namespace sorted_bonds_test

TEMPLATE_TEST_CASE("bonds summed in the bond loop give the incidence sums bit for bit", "[scene][determinism]", float, double) {
  using T = TestType;
  const sorted_bonds_test::Run<T> ref = sorted_bonds_test::run<T>(1, false, 1);
  REQUIRE(ref.x.size() > 50);
  for (int threads : {1, 2})
    for (int parts : {1, 2, 3}) {
      const sorted_bonds_test::Run<T> r = sorted_bonds_test::run<T>(threads, true, parts);
      INFO("threads " << threads << ", parts " << parts);
      CHECK(r.x == ref.x);
      CHECK(r.w == ref.w);
    }
}

TEST_CASE("bonds out of (i, j) order are refused", "[scene]") {
  SortedBonds<double, int> bonds;
  bonds.add({0, 2}, 0);
  CHECK_THROWS_AS(bonds.add({0, 1}, 0), ParameterError);
  CHECK_THROWS_AS(bonds.add({3, 3}, 0), ParameterError);
  bonds.add({1, 2}, 0);
  CHECK(bonds.size() == 2);
}
