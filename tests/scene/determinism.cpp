// The same scene on 1 and 2 threads gives bit-identical particles and plate reactions, with one
// parallel region a loop and with one a step (the drivers' fused pass over the particles).
#include "linear_spring.hpp"
#include "support.hpp"

#include <scene/integrator.hpp>
#include <scene/interactions.hpp>
#include <scene/packing.hpp>
#include <scene/plates.hpp>

#include <limits>
#include <random>

using namespace icefrac;
using namespace icefrac::scene;

namespace {
template <class T> struct Run {
  std::vector<Vec3<T>> x, w;
  std::vector<T> reaction;
};

// fused: one parallel_region a step, the interactions then each particle's sum, plate pushes
// and leapfrog in one pass (the cylinder driver's step); else the kit's separate loops
template <class T> Run<T> compress(int threads, bool fused = false) {
  set_threads(threads);
  const auto saved = parallel_threshold;
  parallel_threshold = 8; // force the parallel paths on this small scene
  const auto shape = Shape<T>::cylinder(T(0.012), T(0.012));
  const auto spheres = fill_shape(shape, T(1e-3), T(0.1), 7, 200);
  Particles<T> p = to_particles(spheres, T(2000));
  Interactions<T, test::ShearSpring<T>> bonds;
  for (const Pair& pr : bond_pairs(spheres, T(1.5)))
    bonds.add(pr, {(p.position[std::size_t(pr.j)] - p.position[std::size_t(pr.i)]).norm()});
  T top = 0;
  for (std::size_t q = 0; q < p.size(); ++q) top = std::max(top, p.position[q][2] + p.radius[q]);
  Plate<T> bottom(2, T(1), T(0)), lid(2, T(-1), top, T(-0.05));
  const auto wall = WallContact<T>::make(T(1e8), T(0.5), T(0.3));
  const test::LinearShearSpring<T> law{T(2e5), T(1e5)};
  const auto nw = Newton<T>::make(T(0.4));
  Run<T> out;
  const T dt = T(2e-7);
  for (int n = 0; n < 300; ++n) {
    if (fused) {
      bonds.prepare(p.size());
      bottom.prepare(p.size());
      lid.prepare(p.size());
      parallel_region(std::ptrdiff_t(bonds.size()), [&] {
        bonds.compute_spheres_in_team(p, dt, law);
        team_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t q) {
          bonds.sum(std::size_t(q), p.force[std::size_t(q)], p.torque[std::size_t(q)]);
          bottom.push(p, dt, wall, std::size_t(q));
          lid.push(p, dt, wall, std::size_t(q));
          integrate(p, nw, dt, std::size_t(q));
        });
      });
      bottom.sum_reaction();
      lid.sum_reaction();
    } else {
      reset_forces(p);
      bonds.compute_spheres(p, dt, law);
      bonds.apply(p);
      bottom.apply(p, dt, wall);
      lid.apply(p, dt, wall);
      leapfrog(p, nw, dt);
    }
    lid.move(dt);
    out.reaction.push_back(lid.reaction);
  }
  out.x = p.position;
  out.w = p.angular_velocity;
  parallel_threshold = saved;
  return out;
}
} // namespace

TEMPLATE_TEST_CASE("a compressed bonded specimen is bit-identical on 1 and 2 threads", "[scene][determinism]", float, double) {
  using T = TestType;
  const Run<T> one = compress<T>(1), two = compress<T>(2);
  REQUIRE(one.x.size() > 50);
  CHECK(one.x == two.x); // exact: every sum has a fixed order
  CHECK(one.w == two.w);
  CHECK(one.reaction == two.reaction);
  CHECK(one.reaction.back() > T(0)); // the lid did press on the specimen
  const Run<T> again = compress<T>(2);
  CHECK(again.x == two.x);
}

// The fused step does the same operations per particle in the same order (a sum assigned from
// zero is the sum added to a reset force: 0 + f == f), so it is bit-identical to the separate
// loops, on any thread count.
TEMPLATE_TEST_CASE("one parallel region a step gives the separate loops' results bit for bit", "[scene][determinism]", float, double) {
  using T = TestType;
  const Run<T> loops = compress<T>(1), one = compress<T>(1, true), two = compress<T>(2, true);
  REQUIRE(one.x.size() > 50);
  CHECK(one.x == loops.x);
  CHECK(one.w == loops.w);
  CHECK(one.reaction == loops.reaction);
  CHECK(two.x == one.x);
  CHECK(two.w == one.w);
  CHECK(two.reaction == one.reaction);
}

TEMPLATE_TEST_CASE("parallel_max is the serial fold of std::max from 0 on 1 and 2 threads, NaNs left out", "[scene][determinism]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<T> v(10000);
  for (auto& x : v) x = T(u(rng) * u(rng));
  v[17] = std::numeric_limits<T>::quiet_NaN(); // where a serial fold keeps its running maximum
  v[9000] = std::numeric_limits<T>::quiet_NaN();
  const auto saved = parallel_threshold;
  parallel_threshold = 8;
  for (const std::size_t top : {std::size_t(3), std::size_t(5000), std::size_t(9999)}) { // the largest in either thread's half
    v[top] = T(2);
    T serial = T(0);
    for (const T x : v) serial = std::max(serial, x);
    REQUIRE(serial == T(2));
    for (int threads : {1, 2}) {
      set_threads(threads);
      CHECK(parallel_max<T>(std::ptrdiff_t(v.size()), [&](std::ptrdiff_t k) { return v[std::size_t(k)]; }) == serial);
    }
    v[top] = T(0.5);
  }
  set_threads(2);
  CHECK(parallel_max<T>(std::ptrdiff_t(v.size()), [](std::ptrdiff_t) { return T(-1); }) == T(0)); // none above 0
  parallel_threshold = saved;
}
