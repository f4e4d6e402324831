#pragma once
// O(N) neighbour search on a uniform cell grid: pairs of particles whose centres are closer
// than factor (r_i + r_j) + margin. Cells are at least as wide as the largest such distance, so
// only the 27 cells around a particle's own cell are searched. Output is sorted by (i, j) and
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
    const T rmax = *std::max_element(r.begin(), r.end());
    const T reach = factor * 2 * rmax + margin; // the largest interaction distance
    Vec3<T> lo, extent;
    if (box) {
      lo = box->lo;
      extent = box->size;
    } else {
      lo = x[0];
      Vec3<T> hi = x[0];
      for (const auto& p : x) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      extent = (hi - lo).cwiseMax(Vec3<T>::Constant(reach));
      if (!extent.allFinite()) throw NonFiniteState("particle positions span more than the largest floating-point number");
    }
    for (int a = 0; a < 3; ++a) {
      // cap the grid so a sparse cloud does not allocate more cells than particles allow
      const T cells = std::floor(extent[a] / reach);
      dims_[a] = int(std::clamp<T>(cells, T(1), T(1 << 20)));
    }
    while (std::int64_t(dims_[0]) * dims_[1] * dims_[2] > 8 * std::int64_t(n) + 64) {
      const int a = int(std::max_element(dims_.begin(), dims_.end()) - dims_.begin());
      dims_[a] = std::max(1, dims_[a] / 2);
    }
    for (int a = 0; a < 3; ++a) {
      if (box && dims_[a] < 3) dims_[a] = 1; // fewer than 3 periodic cells: search all of that direction
      width_[a] = extent[a] / T(dims_[a]);
    }
    const std::int64_t ncell = std::int64_t(dims_[0]) * dims_[1] * dims_[2];
    // counting sort of particles into cells (stable: ids ascend inside each cell)
    cell_of_.resize(std::size_t(n));
    cell_start_.assign(std::size_t(ncell + 1), 0);
    for (std::ptrdiff_t p = 0; p < n; ++p) {
      cell_of_[std::size_t(p)] = cell_index(x[std::size_t(p)], lo);
      ++cell_start_[std::size_t(cell_of_[std::size_t(p)] + 1)];
    }
    for (std::int64_t c = 0; c < ncell; ++c) cell_start_[std::size_t(c + 1)] += cell_start_[std::size_t(c)];
    items_.resize(std::size_t(n));
    fill_ = cell_start_;
    for (std::ptrdiff_t p = 0; p < n; ++p) items_[std::size_t(fill_[std::size_t(cell_of_[std::size_t(p)])]++)] = int(p);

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

private:
  std::int64_t cell_index(const Vec3<T>& p, const Vec3<T>& lo) const noexcept {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = int(std::clamp(std::floor((p[a] - lo[a]) / width_[a]), T(0), T(dims_[a] - 1))); // clamped before the cast
    return (std::int64_t(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
  }

  // Counts (out == nullptr) or writes the partners j > i of particle i.
  std::int64_t visit(std::ptrdiff_t i, const std::vector<Vec3<T>>& x, const std::vector<T>& r, T factor, T margin,
                     const PeriodicBox<T>* box, Pair* out) const {
    const std::int64_t c = cell_of_[std::size_t(i)];
    const int cx = int(c % dims_[0]), cy = int((c / dims_[0]) % dims_[1]), cz = int(c / (std::int64_t(dims_[0]) * dims_[1]));
    std::int64_t found = 0;
    const auto range = [&](int a, int centre, int& from, int& to) {
      if (dims_[a] == 1) { from = to = 0; return; }
      if (box) { from = centre - 1; to = centre + 1; return; } // wrapped below; dims >= 3 so no repeats
      from = std::max(centre - 1, 0);
      to = std::min(centre + 1, dims_[a] - 1);
    };
    int x0, x1, y0, y1, z0, z1;
    range(0, cx, x0, x1);
    range(1, cy, y0, y1);
    range(2, cz, z0, z1);
    for (int zz = z0; zz <= z1; ++zz)
      for (int yy = y0; yy <= y1; ++yy)
        for (int xx = x0; xx <= x1; ++xx) {
          const int wx = (xx + dims_[0]) % dims_[0], wy = (yy + dims_[1]) % dims_[1], wz = (zz + dims_[2]) % dims_[2];
          const std::int64_t cc = (std::int64_t(wz) * dims_[1] + wy) * dims_[0] + wx;
          for (std::int64_t s = cell_start_[std::size_t(cc)]; s < cell_start_[std::size_t(cc + 1)]; ++s) {
            const int j = items_[std::size_t(s)];
            if (j <= i) continue;
            const Vec3<T> d = box ? box->shortest(x[std::size_t(i)], x[std::size_t(j)]) : Vec3<T>(x[std::size_t(j)] - x[std::size_t(i)]);
            const T reach = factor * (r[std::size_t(i)] + r[std::size_t(j)]) + margin;
            if (d.squaredNorm() < reach * reach) {
              if (out) out[found] = Pair{int(i), j};
              ++found;
            }
          }
        }
    return found;
  }

  std::array<int, 3> dims_{1, 1, 1};
  std::array<T, 3> width_{1, 1, 1};
  std::vector<std::int64_t> cell_of_, cell_start_, fill_, count_;
  std::vector<int> items_;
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
