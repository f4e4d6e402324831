// SortedBonds sums each particle's bonds in the bond loop, in the order Interactions::sum adds
// the stored forces: bit-identical to Interactions + sum() for any partition and thread count,
// with cross bonds between the parts and bonds that end on the way; and so is its pass over W
// bonds at once in SIMD lanes (compute_lanes_in_team) with a lane law that matches the scalar one.
#include "support.hpp"

#include <scene/integrator.hpp>
#include <scene/interactions.hpp>
#include <scene/ordering.hpp>
#include <scene/packing.hpp>
#include <scene/sorted_bonds.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

using namespace icefrac;
using namespace icefrac::scene;

namespace sorted_bonds_test { // the module is one unity build: names of its own
template <class T> struct Spring {
  T rest;
  Vec3<T> shear = Vec3<T>::Zero();
};

// Spring's values kept by SortedBonds column by column (ColumnState): rest, then shear
template <class T> struct ColumnSpring {
  T rest;
  Vec3<T> shear = Vec3<T>::Zero();
  static constexpr int columns = 4;
  T column(int c) const { return c == 0 ? rest : shear[c - 1]; }
  void set_column(int c, T v) { (c == 0 ? rest : shear[c - 1]) = v; }
};
static_assert(ColumnState<ColumnSpring<double>, double> && !ColumnState<Spring<double>, double>);

// a central spring with a shear part (torques not zero) that ends bond k at step 40 when k % 7 == 3
template <class T> auto spring(T kn, T ks, const int& step) {
  return [=, &step](std::size_t k, const SphereContact<T>& g, auto& s) {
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

// spring() over W bonds at once: the same operations in the same order, lane by lane (LaneVec3
// does Eigen's), so each lane's bits are spring()'s; inactive lanes leave their bond alone
template <class T, int W> auto spring_lanes(T kn, T ks, const int& step) {
  return [=, &step](const std::uint32_t (&k)[W], const LaneMask<T, W>& active, const SphereContactLanes<T, W>& g, Spring<T>* s) {
    using V = Lanes<T, W>;
    using L3 = LaneVec3<T, W>;
    const L3 shear = g.rotate(L3::gather([&](int l) -> const Vec3<T>& { return s[k[l]].shear; })) + g.shear_increment;
    const V rest([&](auto l) { return s[k[l]].rest; });
    LaneMask<T, W> ends(false);
    for (int l = 0; l < W; ++l) {
      if (active[l]) s[k[l]].shear = shear.lane(l);
      ends[l] = step == 40 && k[l] % 7 == 3;
    }
    SphereForceLanes<T, W> f;
    f.force = select(ends, L3::zero(), (V(kn) * (g.distance - rest)) * g.normal + V(ks) * shear);
    f.keep = !ends;
    return f;
  };
}

// spring_lanes() on the columns: a run of W bonds in one vector access a column, the others
// lane by lane
template <class T, int W> auto spring_column_lanes(T kn, T ks, const int& step) {
  return [=, &step](const std::uint32_t (&k)[W], const LaneMask<T, W>& active, const SphereContactLanes<T, W>& g,
                    const ColumnLanes<T, ColumnSpring<T>, W>& s) {
    using V = Lanes<T, W>;
    using L3 = LaneVec3<T, W>;
    const L3 shear = g.rotate(s.load3(1)) + g.shear_increment;
    const V rest = s.load(0);
    const bool dense = s.dense(active);
    for (int c = 1; c < 4; ++c) {
      const V& v = c == 1 ? shear.x : c == 2 ? shear.y : shear.z;
      if (dense) s.store_all(c, v);
      else s.store(c, v, active);
    }
    LaneMask<T, W> ends(false);
    for (int l = 0; l < W; ++l) ends[l] = step == 40 && k[l] % 7 == 3;
    SphereForceLanes<T, W> f;
    f.force = select(ends, L3::zero(), (V(kn) * (g.distance - rest)) * g.normal + V(ks) * shear);
    f.keep = !ends;
    return f;
  };
}

template <class T> struct Run {
  std::vector<Vec3<T>> x, w;
  std::size_t ended = 0;          // bonds the law ended
  std::vector<Vec3<T>> shear;     // each bond's spring state at the end, in k order
};

// the same bits (memcmp: -0 against +0 counts)
template <class T> bool same_bits(const std::vector<Vec3<T>>& a, const std::vector<Vec3<T>>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3<T>)) == 0;
}

/// A lane run against the reference (the scalar pass on one part): bonds ended, positions, spins
/// and shear states, every bit.
template <class T> void check_same_run(const Run<T>& r, const Run<T>& ref, int w, int threads, int parts) {
  INFO("W = " << w << ", threads " << threads << ", parts " << parts);
  CHECK(r.ended == ref.ended);
  CHECK(same_bits(r.x, ref.x));
  CHECK(same_bits(r.w, ref.w));
  CHECK(same_bits(r.shear, ref.shear));
}

// sorted: SortedBonds cut into `parts` parts (a particle weighing particle_cost bonds), its
// bonds in lanes of W when W > 0, its particles integrated part by part (team_particles), or
// each as soon as its sums are complete when `finish` (compute_*and_finish_in_team); else
// Interactions with its incidence sums; `steps` > 60 (bonds end at step 40, go at step 60);
// the bonds' states column by column (ColumnSpring) when `Columns`
template <class T, int W = 0, bool Columns = false>
Run<T> run(int threads, bool sorted, int parts, int steps = 120, double particle_cost = 0, bool finish = false) {
  using State = std::conditional_t<Columns, ColumnSpring<T>, Spring<T>>;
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
  SortedBonds<T, State> bonds;
  for (const Pair& pr : bond_pairs(spheres, T(1.5))) {
    const T rest = (p.position[std::size_t(pr.j)] - p.position[std::size_t(pr.i)]).norm() * T(0.999);
    if (sorted) bonds.add(pr, State{rest});
    else list.add(pr, Spring<T>{rest});
  }
  const auto nw = Newton<T>::make(T(0.4));
  const T dt = T(2e-7);
  int step = 0;
  const auto law = spring<T>(T(2e5), T(1e5), step);
  const auto lane_law = [&] {
    if constexpr (Columns) return spring_column_lanes<T, std::max(W, 1)>(T(2e5), T(1e5), step);
    else return spring_lanes<T, std::max(W, 1)>(T(2e5), T(1e5), step);
  }();
  const std::size_t made = sorted ? bonds.size() : list.size();
  for (step = 0; step < steps; ++step) {
    if (step == 60) { // the ended bonds go
      bonds.compact();
      list.compact();
    }
    if (sorted) bonds.prepare(p.size(), parts, particle_cost);
    else list.prepare(p.size());
    const auto finish_particle = [&](std::size_t q) {
      bonds.add_cross(q, p.force[q], p.torque[q]);
      integrate(p, nw, dt, q);
    };
    parallel_region(std::ptrdiff_t(p.size()), [&] {
      if (finish) {
        if constexpr (W > 0) bonds.template compute_lanes_and_finish_in_team<W>(p, dt, lane_law, finish_particle);
        else bonds.compute_and_finish_in_team(p, dt, law, finish_particle);
        return;
      }
      if constexpr (W > 0) bonds.template compute_lanes_in_team<W>(p, dt, lane_law);
      else if (sorted) bonds.compute_in_team(p, dt, law);
      else list.compute_spheres_in_team(p, dt, law);
      if (sorted) {
        bonds.team_particles(finish_particle);
      } else {
        team_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t qq) {
          const std::size_t q = std::size_t(qq);
          list.sum(q, p.force[q], p.torque[q]);
          integrate(p, nw, dt, q);
        });
      }
    });
  }
  parallel_threshold = saved;
  std::vector<Vec3<T>> shear;
  if (sorted)
    for (const State& b : bonds.states()) shear.push_back(b.shear);
  else
    for (const Spring<T>& b : list.state) shear.push_back(b.shear);
  return {p.position, p.angular_velocity, made - (sorted ? bonds.size() : list.size()), shear};
}
} // namespace sorted_bonds_test

TEMPLATE_TEST_CASE("bonds summed in the bond loop give the incidence sums bit for bit", "[scene][determinism]", float, double) {
  using T = TestType;
  const sorted_bonds_test::Run<T> ref = sorted_bonds_test::run<T>(1, false, 1);
  REQUIRE(ref.x.size() > 50);
  for (int threads : {1, 2})
    for (int parts : {1, 2, 3})
      for (double cost : {0.0, 1.25}) // the cuts move with the particles' weight, the bits do not
        for (bool finish : {false, true}) { // nor do they when each particle moves once its sums are done
          const sorted_bonds_test::Run<T> r = sorted_bonds_test::run<T>(threads, true, parts, 120, cost, finish);
          INFO("threads " << threads << ", parts " << parts << ", particle cost " << cost << ", finish " << finish);
          CHECK(r.x == ref.x);
          CHECK(r.w == ref.w);
          CHECK(r.shear == ref.shear); // the cross bonds' states too, from their part's copy
        }
}

TEST_CASE("the parts share the bonds by j and the weighted particles evenly", "[scene]") {
  const auto spheres = along_curve(fill_shape(Shape<double>::cylinder(0.012, 0.012), 1e-3, 0.1, 7, 200));
  SortedBonds<double, int> bonds;
  for (const Pair& pr : bond_pairs(spheres, 1.5)) bonds.add(pr, 0);
  const std::size_t n = spheres.size();
  REQUIRE(n > 50);
  std::vector<std::size_t> as_j(n, 0); // each particle's bonds as j: the bonds its part computes
  std::size_t most = 0;
  for (const Pair& pr : bonds.pair) most = std::max(most, ++as_j[std::size_t(pr.j)]);
  for (double cost : {0.0, 1.25, 1e3})
    for (int parts : {1, 2, 3}) {
      INFO("particle cost " << cost << ", parts " << parts);
      bonds.prepare(n, parts, cost);
      const double total = double(bonds.size()) + cost * double(n), share = total / parts;
      REQUIRE(bonds.cut(0) == 0);
      REQUIRE(bonds.cut(parts) == int(n));
      for (int t = 0; t < parts; ++t) {
        REQUIRE(bonds.cut(t) <= bonds.cut(t + 1));
        double c = cost * double(bonds.cut(t + 1) - bonds.cut(t));
        for (int q = bonds.cut(t); q < bonds.cut(t + 1); ++q) c += double(as_j[std::size_t(q)]);
        // each cut lands on the first particle that reaches its share: off by one particle at most
        CHECK(std::abs(c - share) <= 2 * (double(most) + cost));
      }
    }
  // every particle once, part by part in ascending order, outside a region on this thread
  bonds.prepare(n, 3, 1.25);
  std::vector<std::size_t> seen;
  bonds.team_particles([&](std::size_t q) { seen.push_back(q); });
  REQUIRE(seen.size() == n);
  for (std::size_t q = 0; q < n; ++q) CHECK(seen[q] == q);
}

TEMPLATE_TEST_CASE("bonds computed in SIMD lanes give the scalar bond pass's bits", "[scene][determinism][lanes]", float, double) {
  using T = TestType;
  namespace sbt = sorted_bonds_test; // qualified: another file of the unity build has a Run too
  // the scalar SortedBonds pass gives the reference's bits for every partition and thread count
  // (the test above), so each lane run is compared with the reference; 70 steps (under ASan
  // each run takes about a second), past the bonds' end at step 40 and their removal at step 60
  constexpr int steps = 70;
  const sbt::Run<T> ref = sbt::run<T>(1, false, 1, steps);
  REQUIRE(ref.x.size() > 50);
  REQUIRE(ref.ended > 0);
  const auto check = [&](const sbt::Run<T>& r, int w, int threads, int parts) { sbt::check_same_run(r, ref, w, threads, parts); };
  // the target's width (2 doubles, 4 floats in the baseline build) on 2 threads with cross
  // bonds, and 2, 4, 8 lanes (deduce_t's other ABIs; fixed_size for 8) on one thread, the
  // parts then taken in turn (a loaded machine makes every 2-thread region wait); a block's
  // short group repeats a bond in its inactive lanes
  constexpr int native = int(stdx::native_simd<T>::size());
  check(sbt::run<T, native>(2, true, 3, steps), native, 2, 3);
  check(sbt::run<T, native>(2, true, 2, steps, 1.25, true), native, 2, 2); // each particle moved once its sums are done
  check(sbt::run<T, native>(1, true, 3, steps, 1.25, true), native, 1, 3);
  check(sbt::run<T, 2>(1, true, 1, steps), 2, 1, 1);
  check(sbt::run<T, 4>(1, true, 3, steps), 4, 1, 3);
  check(sbt::run<T, 8>(1, true, 2, steps), 8, 1, 2);
}

TEMPLATE_TEST_CASE("bond states kept column by column give the scalar bond pass's bits", "[scene][determinism][lanes]", float, double) {
  using T = TestType;
  namespace sbt = sorted_bonds_test;
  // as above, with the states in SortedBonds' columns: runs of W bonds loaded and stored as one
  // vector, the groups around a cross bond or an ended one lane by lane; the states at the end
  // (after the ended bonds' removal) read back from the columns
  constexpr int steps = 70;
  const sbt::Run<T> ref = sbt::run<T>(1, false, 1, steps);
  REQUIRE(ref.ended > 0);
  const auto check = [&](const sbt::Run<T>& r, int w, int threads, int parts) { sbt::check_same_run(r, ref, w, threads, parts); };
  constexpr int native = int(stdx::native_simd<T>::size());
  check(sbt::run<T, 0, true>(2, true, 3, steps), 0, 2, 3); // the scalar pass on the columns
  check(sbt::run<T, native, true>(2, true, 3, steps), native, 2, 3);
  check(sbt::run<T, native, true>(2, true, 2, steps, 1.25, true), native, 2, 2);
  check(sbt::run<T, 2, true>(1, true, 1, steps), 2, 1, 1);
  check(sbt::run<T, 4, true>(1, true, 3, steps), 4, 1, 3);
  check(sbt::run<T, 8, true>(1, true, 2, steps), 8, 1, 2);
}

TEST_CASE("bonds out of (i, j) order are refused", "[scene]") {
  SortedBonds<double, int> bonds;
  bonds.add({0, 2}, 0);
  CHECK_THROWS_AS(bonds.add({0, 1}, 0), ParameterError);
  CHECK_THROWS_AS(bonds.add({3, 3}, 0), ParameterError);
  bonds.add({1, 2}, 0);
  CHECK(bonds.size() == 2);
}
