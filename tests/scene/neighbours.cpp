// Cell-list neighbour search against the O(N^2) definition, open and periodic.
#include "support.hpp"

#include <scene/neighbours.hpp>

#include <algorithm>

using namespace icefrac;
using namespace icefrac::scene;

namespace {
template <class T>
std::vector<Pair> brute_force(const std::vector<Vec3<T>>& x, const std::vector<T>& r, T factor, T margin,
                              const PeriodicBox<T>* box) {
  std::vector<Pair> out;
  for (int i = 0; i < int(x.size()); ++i)
    for (int j = i + 1; j < int(x.size()); ++j) {
      const Vec3<T> d = box ? box->shortest(x[std::size_t(i)], x[std::size_t(j)]) : Vec3<T>(x[std::size_t(j)] - x[std::size_t(i)]);
      const T reach = factor * (r[std::size_t(i)] + r[std::size_t(j)]) + margin;
      if (d.squaredNorm() < reach * reach) out.push_back({i, j});
    }
  return out;
}

template <class T> void random_cloud(std::mt19937_64& rng, int n, const Vec3<T>& lo, const Vec3<T>& size, T rmin, T rmax,
                                     std::vector<Vec3<T>>& x, std::vector<T>& r) {
  std::uniform_real_distribution<double> u(0, 1);
  x.resize(std::size_t(n));
  r.resize(std::size_t(n));
  for (int p = 0; p < n; ++p) {
    for (int a = 0; a < 3; ++a) x[std::size_t(p)][a] = lo[a] + T(u(rng)) * size[a];
    r[std::size_t(p)] = rmin + T(u(rng)) * (rmax - rmin);
  }
}
} // namespace

TEMPLATE_TEST_CASE("cell list finds exactly the brute-force pairs", "[scene][neighbours]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<Vec3<T>> x;
    std::vector<T> r;
    // flat and elongated clouds too, so that some directions have a single cell
    const Vec3<T> size = trial % 3 == 0 ? Vec3<T>(1, 1, 1) : trial % 3 == 1 ? Vec3<T>(3, 1, T(0.05)) : Vec3<T>(T(0.2), T(0.2), 4);
    random_cloud<T>(rng, 900, Vec3<T>(-1, 2, 0), size, T(0.01), T(0.04), x, r);
    const T factor = trial < 3 ? T(1) : T(1.5), margin = trial % 2 ? T(0.01) : T(0);
    const auto fast = find_pairs(x, r, factor, margin);
    const auto slow = brute_force(x, r, factor, margin, static_cast<const PeriodicBox<T>*>(nullptr));
    REQUIRE(slow.size() > 100); // the test means something only if there are many pairs
    CHECK(fast == slow);        // same pairs, same (i, j) order
  }
}

TEMPLATE_TEST_CASE("periodic cell list uses minimum images", "[scene][neighbours]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(12);
  PeriodicBox<T> box;
  box.lo = Vec3<T>(-1, 0, 2);
  for (const Vec3<T>& size : {Vec3<T>(1, 1, 1), Vec3<T>(T(0.15), 1, 1)}) { // the second has < 3 cells in x
    box.size = size;
    std::vector<Vec3<T>> x;
    std::vector<T> r;
    random_cloud<T>(rng, 700, box.lo, box.size, T(0.01), T(0.03), x, r);
    const auto fast = find_pairs(x, r, T(1.2), T(0.005), &box);
    const auto slow = brute_force(x, r, T(1.2), T(0.005), &box);
    REQUIRE(slow.size() > 100);
    CHECK(fast == slow);
    // some pairs must cross the boundary, or the periodic path was not exercised
    const auto crossing = std::count_if(slow.begin(), slow.end(), [&](const Pair& p) {
      return (x[std::size_t(p.j)] - x[std::size_t(p.i)]).norm() > T(0.5) * size.minCoeff();
    });
    CHECK(crossing > 0);
  }
}

TEMPLATE_TEST_CASE("neighbour search gives the same pairs on 1 and 2 threads", "[scene][neighbours]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(13);
  std::vector<Vec3<T>> x;
  std::vector<T> r;
  random_cloud<T>(rng, 5000, Vec3<T>::Zero(), Vec3<T>::Ones(), T(0.01), T(0.02), x, r);
  set_threads(1);
  const auto one = find_pairs(x, r, T(1.5));
  set_threads(2);
  const auto two = find_pairs(x, r, T(1.5));
  CHECK(one == two);
  CHECK(!one.empty());
}

TEMPLATE_TEST_CASE("two grids for radii far apart find exactly the brute-force pairs", "[scene][neighbours]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0, 1);
  // a rubble field in small: a sheet of fine cubes in layers, coarse ones around and beside it
  // (some beyond the fine sheet's extent, some far off), and a few fine ones lifted out of it
  std::vector<Vec3<T>> x;
  std::vector<T> r;
  const T b = T(0.2);
  for (int iy = 0; iy < 30; ++iy)
    for (int ix = 0; ix < 20; ++ix)
      for (int iz = 0; iz < 3; ++iz) {
        const Vec3<T> jitter(T(0.01 * (u(rng) - 0.5)), T(0.01 * (u(rng) - 0.5)), T(0.01 * (u(rng) - 0.5)));
        x.push_back(Vec3<T>(T(ix) * b, T(iy) * b, T(iz) * T(0.15)) + jitter);
        r.push_back(T(0.095) + T(0.01 * u(rng))); // 0.2 apart in plan: touching or nearly
      }
  for (int k = 0; k < 60; ++k) { // coarse: radius 0.8, in a ring around the sheet and inside it
    x.emplace_back(T(-3 + 10 * u(rng)), T(-3 + 12 * u(rng)), T(0.15));
    r.push_back(T(0.8));
  }
  x.emplace_back(T(100), T(100), T(0)); // far from everything
  r.push_back(T(0.8));
  for (int k = 0; k < 10; ++k) { // piled up above the sheet
    x.emplace_back(T(4 * u(rng)), T(6 * u(rng)), T(0.6 + 0.5 * u(rng)));
    r.push_back(T(0.075));
  }
  for (const T margin : {T(0), T(0.02)}) {
    NeighbourSearch<T> search;
    const std::vector<Pair> fast = search.find(x, r, T(1), margin);
    CHECK(search.split());
    const auto slow = brute_force(x, r, T(1), margin, static_cast<const PeriodicBox<T>*>(nullptr));
    const auto coarse = std::count_if(slow.begin(), slow.end(), [&](const Pair& p) { return r[std::size_t(p.i)] > T(0.5) || r[std::size_t(p.j)] > T(0.5); });
    REQUIRE(coarse > 100); // pairs across the two grids and within the coarse one
    REQUIRE(slow.size() > std::size_t(coarse) + 1000); // and within the fine one
    CHECK(fast == slow);
    set_threads(2);
    CHECK(search.find(x, r, T(1), margin) == slow);
    set_threads(1);
  }
}
