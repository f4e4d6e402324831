#pragma once
// O(N) neighbour search on a uniform cell grid: pairs of particles whose centres are closer
// than factor (r_i + r_j) + margin. Cells are at least as wide as the largest such distance, so
// only the 27 cells around a particle's own cell are searched; radii far apart (rubble's fine and
// coarse blocks) get a grid for the small particles and one for the large ones. Output is sorted by (i, j) and
// identical for any thread count. An optional periodic box uses minimum-image distances.
#include "parallel.hpp"
#include "stop.hpp"

#include <icefrac/core/error.hpp>
#include <icefrac/core/tensor.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace icefrac::scene {

struct Pair {
  int i, j; // i < j
  friend bool operator==(const Pair&, const Pair&) = default;
  friend auto operator<=>(const Pair&, const Pair&) = default;
};

/// An axis-aligned periodic cell [lo, lo + size) [m].
template <class T> struct PeriodicBox {
  Vec3<T> lo = Vec3<T>::Zero();
  Vec3<T> size = Vec3<T>::Ones();
  /// xj - xi shifted to its nearest periodic image.
  Vec3<T> shortest(const Vec3<T>& xi, const Vec3<T>& xj) const noexcept {
    Vec3<T> d = xj - xi;
    for (int a = 0; a < 3; ++a) { // positions lie in the cell, so one shift is enough
      if (d[a] > size[a] / 2) d[a] -= size[a];
      else if (d[a] < -size[a] / 2) d[a] += size[a];
    }
    return d;
  }
  Vec3<T> wrap(Vec3<T> x) const noexcept {
    for (int a = 0; a < 3; ++a) {
      if (x[a] < lo[a] || x[a] >= lo[a] + size[a]) x[a] -= size[a] * std::floor((x[a] - lo[a]) / size[a]);
      if (x[a] >= lo[a] + size[a]) x[a] = lo[a]; // rounding at the upper face
    }
    return x;
  }
};

template <class T> class NeighbourSearch {
public:
  /// Pairs with |x_j - x_i| < factor (r_i + r_j) + margin (factor [-], margin [m]).
  /// With `box`, distances are minimum-image in that periodic cell (positions inside it).
  const std::vector<Pair>& find(const std::vector<Vec3<T>>& x, const std::vector<T>& r, T factor, T margin,
                                const PeriodicBox<T>* box = nullptr) {
    check::positive("neighbour factor", factor);
    check::non_negative("neighbour margin", margin);
    const std::ptrdiff_t n = std::ptrdiff_t(x.size());
    pairs_.clear();
    if (n < 2) return pairs_;
    // a cell index is a cast to int: a NaN or an overflowing span there is undefined behaviour
    for (std::ptrdiff_t q = 0; q < n; ++q)
      if (!x[std::size_t(q)].allFinite()) throw NonFiniteState("particle " + std::to_string(q) + " has a non-finite position");
    const auto [rmin_it, rmax_it] = std::minmax_element(r.begin(), r.end());
    const T rmin = *rmin_it, rmax = *rmax_it;
    // Two sizes far apart (fine blocks beside coarse ones): cells as wide as the largest pair's
    // reach would hold hundreds of small particles each, so the small ones get a grid of their
    // own, sized by their own largest radius, and the large ones another
    split_ = !box && rmax > T(split_ratio) * rmin;
    const T cut = std::sqrt(rmin * rmax); // the geometric mean: small <= cut < large
    for (int g = 0; g < (split_ ? 2 : 1); ++g) {
      members_.clear();
      for (std::ptrdiff_t p = 0; p < n; ++p)
        if (!split_ || (r[std::size_t(p)] <= cut) == (g == 0)) members_.push_back(int(p));
      build(grids_[std::size_t(g)], x, r, factor, margin, box);
    }
    // two passes (count, then fill) so each particle writes only its own slice
    count_.assign(std::size_t(n + 1), 0);
    parallel_for(n, [&](std::ptrdiff_t i) { count_[std::size_t(i + 1)] = visit(i, x, r, factor, margin, box, nullptr); });
    for (std::ptrdiff_t i = 0; i < n; ++i) count_[std::size_t(i + 1)] += count_[std::size_t(i)];
    pairs_.resize(std::size_t(count_[std::size_t(n)]));
    parallel_for(n, [&](std::ptrdiff_t i) {
      Pair* out = pairs_.data() + count_[std::size_t(i)];
      visit(i, x, r, factor, margin, box, out);
      std::sort(out, pairs_.data() + count_[std::size_t(i + 1)]);
    });
    return pairs_;
  }

  /// Largest over smallest radius beyond which the search keeps two grids (find()).
  static constexpr double split_ratio = 4;
  /// Whether the last find() kept two grids.
  bool split() const noexcept { return split_; }

private:
  /// A uniform grid of some of the particles: cells at least as wide as the largest reach
  /// between two of them, each cell's particles in ascending id.
  struct Grid {
    Vec3<T> lo = Vec3<T>::Zero();
    T rmax = 0;
    std::array<int, 3> dims{1, 1, 1};
    std::array<T, 3> width{1, 1, 1};
    std::vector<std::int64_t> start;
    std::vector<int> items;
  };

  // The grid g of members_ (a counting sort into cells: stable, so ids ascend in each cell).
  void build(Grid& g, const std::vector<Vec3<T>>& x, const std::vector<T>& r, T factor, T margin, const PeriodicBox<T>* box) {
    const std::int64_t n = std::int64_t(members_.size());
    g.rmax = T(0);
    for (int p : members_) g.rmax = std::max(g.rmax, r[std::size_t(p)]);
    const T reach = factor * 2 * g.rmax + margin; // the largest interaction distance among them
    Vec3<T> extent;
    if (box) {
      g.lo = box->lo;
      extent = box->size;
    } else {
      g.lo = x[std::size_t(members_[0])];
      Vec3<T> hi = g.lo;
      for (int p : members_) {
        g.lo = g.lo.cwiseMin(x[std::size_t(p)]);
        hi = hi.cwiseMax(x[std::size_t(p)]);
      }
      extent = (hi - g.lo).cwiseMax(Vec3<T>::Constant(reach));
      if (!extent.allFinite()) throw NonFiniteState("particle positions span more than the largest floating-point number");
    }
    for (int a = 0; a < 3; ++a) {
      // cap the grid so a sparse cloud does not allocate more cells than particles allow
      const T cells = reach > T(0) ? std::floor(extent[a] / reach) : T(1); // reach 0: points, one cell
      g.dims[a] = int(std::clamp<T>(cells, T(1), T(1 << 20)));
    }
    while (std::int64_t(g.dims[0]) * g.dims[1] * g.dims[2] > 8 * n + 64) {
      const int a = int(std::max_element(g.dims.begin(), g.dims.end()) - g.dims.begin());
      g.dims[a] = std::max(1, g.dims[a] / 2);
    }
    for (int a = 0; a < 3; ++a) {
      if (box && g.dims[a] < 3) g.dims[a] = 1; // fewer than 3 periodic cells: search all of that direction
      g.width[a] = extent[a] > T(0) ? extent[a] / T(g.dims[a]) : T(1);
    }
    const std::int64_t ncell = std::int64_t(g.dims[0]) * g.dims[1] * g.dims[2];
    cell_of_.resize(std::size_t(n));
    g.start.assign(std::size_t(ncell + 1), 0);
    for (std::int64_t m = 0; m < n; ++m) {
      cell_of_[std::size_t(m)] = index(g, cell(g, x[std::size_t(members_[std::size_t(m)])]));
      ++g.start[std::size_t(cell_of_[std::size_t(m)] + 1)];
    }
    for (std::int64_t c = 0; c < ncell; ++c) g.start[std::size_t(c + 1)] += g.start[std::size_t(c)];
    g.items.resize(std::size_t(n));
    fill_ = g.start;
    for (std::int64_t m = 0; m < n; ++m) g.items[std::size_t(fill_[std::size_t(cell_of_[std::size_t(m)])]++)] = members_[std::size_t(m)];
  }

  // The cell of position p in g, each index clamped to the grid (before the cast).
  static std::array<int, 3> cell(const Grid& g, const Vec3<T>& p) noexcept {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = int(std::clamp(std::floor((p[a] - g.lo[a]) / g.width[a]), T(0), T(g.dims[a] - 1)));
    return c;
  }
  static std::int64_t index(const Grid& g, const std::array<int, 3>& c) noexcept {
    return (std::int64_t(c[2]) * g.dims[1] + c[1]) * g.dims[0] + c[0];
  }

  // Counts (out == nullptr) or writes the partners j > i of particle i.
  std::int64_t visit(std::ptrdiff_t i, const std::vector<Vec3<T>>& x, const std::vector<T>& r, T factor, T margin,
                     const PeriodicBox<T>* box, Pair* out) const {
    std::int64_t found = 0;
    const auto test = [&](const Grid& g, int x0, int x1, int y0, int y1, int z0, int z1) {
      for (int zz = z0; zz <= z1; ++zz)
        for (int yy = y0; yy <= y1; ++yy)
          for (int xx = x0; xx <= x1; ++xx) {
            const int wx = (xx + g.dims[0]) % g.dims[0], wy = (yy + g.dims[1]) % g.dims[1], wz = (zz + g.dims[2]) % g.dims[2];
            const std::int64_t cc = index(g, {wx, wy, wz});
            for (std::int64_t s = g.start[std::size_t(cc)]; s < g.start[std::size_t(cc + 1)]; ++s) {
              const int j = g.items[std::size_t(s)];
              if (j <= i) continue;
              const Vec3<T> d = box ? box->shortest(x[std::size_t(i)], x[std::size_t(j)]) : Vec3<T>(x[std::size_t(j)] - x[std::size_t(i)]);
              const T reach = factor * (r[std::size_t(i)] + r[std::size_t(j)]) + margin;
              if (d.squaredNorm() < reach * reach) {
                if (out) out[found] = Pair{int(i), j};
                ++found;
              }
            }
          }
    };
    const Vec3<T>& xi = x[std::size_t(i)];
    if (!split_) { // one grid, cells at least the largest reach: the 27 around i's own
      const Grid& g = grids_[0];
      const std::array<int, 3> c = cell(g, xi);
      std::array<int, 3> from{}, to{};
      for (int a = 0; a < 3; ++a) {
        if (g.dims[a] == 1) from[a] = to[a] = 0;
        else if (box) from[a] = c[a] - 1, to[a] = c[a] + 1; // wrapped in test(); dims >= 3 so no repeats
        else from[a] = std::max(c[a] - 1, 0), to[a] = std::min(c[a] + 1, g.dims[a] - 1);
      }
      test(g, from[0], to[0], from[1], to[1], from[2], to[2]);
      return found;
    }
    // two grids (open space only): in each, the cells that meet the cube of i's largest reach
    // to its members; a cell index clamped to the grid still holds every member within it
    for (const Grid& g : grids_) {
      if (g.items.empty()) continue;
      const T reach = factor * (r[std::size_t(i)] + g.rmax) + margin;
      const std::array<int, 3> from = cell(g, (xi.array() - reach).matrix()), to = cell(g, (xi.array() + reach).matrix());
      test(g, from[0], to[0], from[1], to[1], from[2], to[2]);
    }
    return found;
  }

  std::array<Grid, 2> grids_{}; // [0] every particle, or with split_ the small ones; [1] the large ones
  bool split_ = false;
  std::vector<int> members_;
  std::vector<std::int64_t> cell_of_, fill_, count_;
  std::vector<Pair> pairs_;
};

/// One-shot convenience.
template <class T>
std::vector<Pair> find_pairs(const std::vector<Vec3<T>>& x, const std::vector<T>& r, T factor, T margin = T(0),
                             const PeriodicBox<T>* box = nullptr) {
  NeighbourSearch<T> s;
  return s.find(x, r, factor, margin, box);
}

} // namespace icefrac::scene
