#pragma once
// Specimens: a random dense packing (a non-overlapping random cloud, then radius growth with
// overlap relaxation in a periodic cell), carved into a cylinder or a hyperboloid (spheres
// wholly inside, as Yade's pack.randomDensePack with a predicate), its porosity and
// homogeneity, reading and writing the `x y z r` text format of Yade's yade.export.text /
// ymport.text, and bond pairs within an interaction radius factor (Yade's
// interactionDetectionFactor on the first step).
#include "input_error.hpp"
#include "neighbours.hpp"
#include "particles.hpp"

#include <icefrac/core/error.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace icefrac::scene {

template <class T> struct Sphere {
  Vec3<T> centre; // [m]
  T radius;       // [m]
};

/// A specimen shape with its axis along z, from z = 0 to z = length, centred on x = y = 0.
template <class T> struct Shape {
  enum class Kind { cylinder, hyperboloid } kind = Kind::cylinder;
  T length = T(0.05);     // [m]
  T end_radius = T(0.025); // [m], radius of the ends (and of a cylinder)
  T neck_radius = T(0.025); // [m], radius at mid-length (hyperboloid)

  static Shape cylinder(T diameter, T length) {
    check::positive("cylinder diameter", diameter, "(0, inf) m");
    check::positive("cylinder length", length, "(0, inf) m");
    return Shape{Kind::cylinder, length, diameter / 2, diameter / 2};
  }
  /// Seed 002: 100 mm long, maximum diameter half the length, neck radius 4/5 of the end radius.
  static Shape hyperboloid(T length, T end_radius, T neck_radius) {
    check::positive("hyperboloid length", length, "(0, inf) m");
    check::positive("hyperboloid end radius", end_radius, "(0, inf) m");
    check::open("hyperboloid neck radius", neck_radius, T(0), end_radius, "(0, end radius) m");
    return Shape{Kind::hyperboloid, length, end_radius, neck_radius};
  }

  /// Radius of the section at height z [m]: r(z) = a sqrt(1 + (z - L/2)^2 / c^2) for the hyperboloid.
  T section_radius(T z) const noexcept {
    if (kind == Kind::cylinder) return end_radius;
    const T h = length / 2, a = neck_radius;
    const T c2 = h * h / ((end_radius / a) * (end_radius / a) - T(1));
    return a * std::sqrt(T(1) + (z - h) * (z - h) / c2);
  }
  T neck() const noexcept { return kind == Kind::cylinder ? end_radius : neck_radius; }
  T neck_area() const noexcept { return std::numbers::pi_v<T> * neck() * neck(); } // [m^2]

  /// Is a sphere of radius `pad` at x wholly inside? (radial test on the section radius)
  bool contains(const Vec3<T>& x, T pad) const noexcept {
    if (x[2] < pad || x[2] > length - pad) return false;
    const T rr = std::hypot(x[0], x[1]);
    return rr <= section_radius(x[2]) - pad;
  }

  T volume() const noexcept { // [m^3]
    if (kind == Kind::cylinder) return std::numbers::pi_v<T> * end_radius * end_radius * length;
    const T h = length / 2, a = neck_radius;
    const T c2 = h * h / ((end_radius / a) * (end_radius / a) - T(1));
    return std::numbers::pi_v<T> * a * a * (length + T(2) * h * h * h / (T(3) * c2));
  }
};

struct PackingReport {
  int growth_steps = 0;
  int relaxation_iterations = 0;
  double cell_fraction = 0;    // solid fraction reached in the periodic cell
  double max_overlap = 0;      // largest overlap left, relative to the mean radius
};

/// Solid fraction of the random cloud Yade's randomDensePack starts its compaction from
/// (cloudPorosity = 0.25 sizes the cell, SpherePack.makeCloud places the spheres in it).
inline constexpr double yade_cloud_fraction = 0.25;

/// Random sequential addition in a periodic cell, as Yade's SpherePack.makeCloud: each sphere at
/// a uniform random position that overlaps no sphere placed before it, up to `attempts` tries
/// (then it goes where the last try put it; the relaxation that follows removes the overlap).
/// A non-overlapping start is more uniform than independent positions: the number of centres in
/// a window scatters less (tests/scene/packing_homogeneity.cpp), and growth from it keeps that.
template <class T>
std::vector<Vec3<T>> random_cloud(const PeriodicBox<T>& box, const std::vector<T>& r, std::mt19937_64& rng,
                                  int attempts = 1000) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = r.size();
  const T rmax = n ? *std::max_element(r.begin(), r.end()) : T(1);
  std::array<int, 3> g{};
  for (int a = 0; a < 3; ++a) g[std::size_t(a)] = std::max(1, int(box.size[a] / (2 * rmax)));
  const auto bucket = [&](const Vec3<T>& x, int a) {
    return std::min(g[std::size_t(a)] - 1, int((x[a] - box.lo[a]) / box.size[a] * T(g[std::size_t(a)])));
  };
  const std::size_t buckets = std::size_t(g[0]) * std::size_t(g[1]) * std::size_t(g[2]);
  std::vector<std::vector<std::uint32_t>> grid(buckets);
  const auto at = [&](int i, int j, int k) -> std::vector<std::uint32_t>& {
    i = (i % g[0] + g[0]) % g[0];
    j = (j % g[1] + g[1]) % g[1];
    k = (k % g[2] + g[2]) % g[2];
    return grid[(std::size_t(i) * std::size_t(g[1]) + std::size_t(j)) * std::size_t(g[2]) + std::size_t(k)];
  };
  std::vector<Vec3<T>> x(n);
  for (std::size_t p = 0; p < n; ++p) {
    for (int t = 0; t < attempts; ++t) {
      for (int a = 0; a < 3; ++a) x[p][a] = box.lo[a] + box.size[a] * T(u(rng));
      const int bi = bucket(x[p], 0), bj = bucket(x[p], 1), bk = bucket(x[p], 2);
      bool free = true;
      // a bucket is at least 2 rmax wide, so overlaps lie in the 27 around (in a cell under 3
      // buckets wide some repeat: checked twice, harmless)
      for (int di = -1; di <= 1 && free; ++di) {
        for (int dj = -1; dj <= 1 && free; ++dj)
          for (int dk = -1; dk <= 1 && free; ++dk)
            for (std::uint32_t q : at(bi + di, bj + dj, bk + dk))
              if (box.shortest(x[p], x[q]).norm() < r[p] + r[q]) {
                free = false;
                break;
              }
      }
      if (free) break;
    }
    at(bucket(x[p], 0), bucket(x[p], 1), bucket(x[p], 2)).push_back(std::uint32_t(p));
  }
  return x;
}

/// Random dense packing of a periodic cell: radii uniform in r (1 +- spread); a random cloud at
/// Yade's cloud fraction 0.25 (random_cloud), then the radii grow towards their targets while
/// overlaps are relaxed (each overlapping pair is pushed apart along its normal, all pairs at
/// once, in a fixed order). Reproducible from `seed` on any thread count. `fraction` is the solid
/// fraction aimed at (up to 0.60-0.63; random close packing is about 0.64).
template <class T>
std::vector<Sphere<T>> random_dense_packing(const PeriodicBox<T>& box, T radius, T spread, std::uint64_t seed,
                                            T fraction = T(0.62), PackingReport* report = nullptr) {
  check::positive("packing radius", radius, "(0, inf) m");
  check::half_open("packing radius spread", spread, T(0), T(1), "[0, 1)");
  check::open("packing fraction", fraction, T(0), T(0.7), "(0, 0.7)");
  for (int a = 0; a < 3; ++a) check::require(box.size[a] > 6 * radius, "packing cell size", box.size[a], "> 6 radius");
  const T V = box.size.prod();
  const T mean_volume = T(4) / T(3) * std::numbers::pi_v<T> * radius * radius * radius * (T(1) + spread * spread);
  const std::size_t n = std::size_t(std::llround(double(fraction * V / mean_volume)));
  check::require(n >= 2 && n <= 50'000'000, "packing particle count", double(n), "[2, 5e7]");

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<T> target(n), r(n);
  for (std::size_t p = 0; p < n; ++p) target[p] = radius * (T(1) + spread * T(2 * u(rng) - 1));
  // the cloud: the targets scaled to Yade's cloud fraction (or the targets, for a looser packing)
  T scale = std::min(T(1), T(std::cbrt(yade_cloud_fraction / double(fraction))));
  for (std::size_t p = 0; p < n; ++p) r[p] = scale * target[p];
  std::vector<Vec3<T>> x = random_cloud(box, r, rng);
  NeighbourSearch<T> search;
  std::vector<Vec3<T>> shift(n);
  std::vector<Vec3<T>> anchor = x; // positions at the last neighbour search
  const T margin = T(0.4) * radius;
  const T tol = T(4e-3);          // overlap allowed, relative to the radius
  int iterations = 0, steps = 0;
  T worst = 0;
  std::vector<Pair> pairs;
  bool fresh = false;
  for (; steps < 400; ++steps) {
    throw_if_interrupted("packing generation"); // minutes for a large specimen: Ctrl-C must not wait
    for (std::size_t p = 0; p < n; ++p) r[p] = scale * target[p];
    for (int it = 0; it < 200; ++it, ++iterations) {
      if (!fresh) {
        pairs = search.find(x, r, T(1), margin, &box);
        anchor = x;
        fresh = true;
      }
      std::fill(shift.begin(), shift.end(), Vec3<T>::Zero());
      worst = 0;
      for (const Pair& pr : pairs) { // fixed order
        const Vec3<T> d = box.shortest(x[std::size_t(pr.i)], x[std::size_t(pr.j)]);
        const T dist = d.norm(), touch = r[std::size_t(pr.i)] + r[std::size_t(pr.j)];
        if (dist >= touch) continue;
        const T ov = touch - dist;
        worst = std::max(worst, ov / std::min(r[std::size_t(pr.i)], r[std::size_t(pr.j)]));
        const Vec3<T> nrm = dist > T(0) ? Vec3<T>(d / dist) : Vec3<T>::UnitX();
        // heavier push on the smaller sphere keeps large ones from being shoved around
        const T wi = r[std::size_t(pr.j)] / touch, wj = r[std::size_t(pr.i)] / touch;
        shift[std::size_t(pr.i)] -= T(0.8) * ov * wi * 2 * nrm;
        shift[std::size_t(pr.j)] += T(0.8) * ov * wj * 2 * nrm;
      }
      if (worst < tol) break; // the packing as it stands meets the tolerance
      T moved = 0;
      for (std::size_t p = 0; p < n; ++p) {
        x[p] = box.wrap(Vec3<T>(x[p] + shift[p] / T(2)));
        moved = std::max(moved, box.shortest(anchor[p], x[p]).norm());
      }
      if (moved > margin / 2) fresh = false;
    }
    if (scale >= T(1) && worst < tol) break;
    // grow while relaxation keeps up; near jamming it cannot, so growth slows
    scale = std::min(T(1), scale * (worst < tol ? T(1.02) : T(1.002)));
    fresh = false;
  }
  std::vector<Sphere<T>> out(n);
  double solid = 0;
  for (std::size_t p = 0; p < n; ++p) {
    out[p] = Sphere<T>{x[p], r[p]};
    solid += 4.0 / 3.0 * std::numbers::pi * double(r[p]) * double(r[p]) * double(r[p]);
  }
  if (report) *report = PackingReport{steps, iterations, solid / double(V), double(worst)};
  return out;
}

/// The spheres of a packing wholly inside the shape (shape frame: axis z, base at z = 0), with
/// the packing's cell placed so that it covers the shape.
template <class T> std::vector<Sphere<T>> carve(const std::vector<Sphere<T>>& packing, const Shape<T>& shape) {
  std::vector<Sphere<T>> out;
  for (const auto& s : packing)
    if (shape.contains(s.centre, s.radius)) out.push_back(s);
  return out;
}

/// A periodic cell just covering the shape: x, y in [-R, R], z in [0, L].
template <class T> PeriodicBox<T> covering_box(const Shape<T>& shape) {
  PeriodicBox<T> b;
  b.lo = Vec3<T>(-shape.end_radius, -shape.end_radius, T(0));
  b.size = Vec3<T>(2 * shape.end_radius, 2 * shape.end_radius, shape.length);
  return b;
}

/// Solid fraction of Yade's compacted periodic cell in pack.randomDensePack (spheresInCell > 0,
/// rRelFuzz = 0): PeriIsoCompressor with friction angle 0.5 rad stops at a random loose packing
/// of frictional spheres, well below the frictionless 0.62-0.64. Mean of Yade 2023.02a's cells
/// over 10 packings, 0.545-0.569 (tests/data/yade/packing_stats.json, bench/yade_packing_stats.sh).
template <class T> inline constexpr T yade_cell_fraction = T(0.553);

/// Repeats one periodic cell (lower corner at 0, `cell` its size) over the shape's covering box
/// and keeps the spheres wholly inside the shape (Yade's SpherePack.cellFill, then
/// filterSpherePack with the shape as predicate).
template <class T>
std::vector<Sphere<T>> tile_and_carve(const std::vector<Sphere<T>>& unit, const Vec3<T>& cell, const Shape<T>& shape) {
  const PeriodicBox<T> cover = covering_box(shape);
  std::array<int, 3> reps{};
  for (int a = 0; a < 3; ++a) reps[std::size_t(a)] = int(std::ceil(cover.size[a] / cell[a]));
  std::vector<Sphere<T>> out;
  for (int i = 0; i < reps[0]; ++i)
    for (int j = 0; j < reps[1]; ++j)
      for (int k = 0; k < reps[2]; ++k) {
        const Vec3<T> offset = cover.lo + cell.cwiseProduct(Vec3<T>(T(i), T(j), T(k)));
        for (const auto& s : unit) {
          const Sphere<T> q{s.centre + offset, s.radius};
          if (shape.contains(q.centre, q.radius)) out.push_back(q);
        }
      }
  return out;
}

/// The periodic cell Yade's randomDensePack(spheresInCell = n) compacts for a shape: the
/// proportions of the shape's bounding box (keepProportions), each side at least 8 radii,
/// holding about `cell_spheres` spheres at solid fraction `fraction`.
template <class T> Vec3<T> packing_cell(const Shape<T>& shape, T radius, T spread, int cell_spheres, T fraction) {
  const T mean_volume = T(4) / T(3) * std::numbers::pi_v<T> * radius * radius * radius * (T(1) + spread * spread);
  const Vec3<T> dim = covering_box(shape).size;
  const T scale = std::cbrt(T(cell_spheres) * mean_volume / fraction / dim.prod());
  return (scale * dim).cwiseMax(Vec3<T>::Constant(T(8) * radius * (T(1) + spread)));
}

/// Fills a shape as Yade's randomDensePack(spheresInCell = n) does: one random dense periodic
/// cell of about `cell_spheres` spheres (packing_cell), repeated over the shape's bounding box,
/// then carved. The cell is grown to Yade's solid fraction by random_dense_packing from a cloud
/// like Yade's, instead of Yade's frictional isotropic compaction: at the same fraction the
/// specimen's porosity, particles per volume and bonds per particle at factor 1.5 agree with
/// Yade's within 1 % (tests/scene/packing_yade.cpp), the cell is as homogeneous
/// (tests/scene/packing_homogeneity.cpp), and hyperboloid tension peaks fall within the spread
/// of those on Yade's packings (README), in under a second. Cost grows with the cell, not with
/// the specimen, so a million-particle specimen is cheap.
template <class T>
std::vector<Sphere<T>> fill_shape(const Shape<T>& shape, T radius, T spread, std::uint64_t seed, int cell_spheres = 2000,
                                  T fraction = yade_cell_fraction<T>, PackingReport* report = nullptr) {
  check::require(cell_spheres >= 50, "spheres in cell", cell_spheres, "[50, inf)");
  PeriodicBox<T> cell;
  cell.lo.setZero();
  cell.size = packing_cell(shape, radius, spread, cell_spheres, fraction);
  return tile_and_carve(random_dense_packing(cell, radius, spread, seed, fraction, report), cell.size, shape);
}

/// Porosity of a specimen: 1 - (volume of the spheres) / (volume of the shape).
template <class T> T porosity(const std::vector<Sphere<T>>& spheres, const Shape<T>& shape) {
  double solid = 0;
  for (const auto& s : spheres) solid += 4.0 / 3.0 * std::numbers::pi * std::pow(double(s.radius), 3);
  return T(1.0 - solid / double(shape.volume()));
}

/// Homogeneity of a periodic packing: the index of dispersion (variance / mean) of the number
/// of centres in the boxes of a partition of the cell, m = round(side / window) boxes a side,
/// averaged over the 8 partitions shifted by 0 or half a box along each axis. 1 for independent
/// positions (Poisson), 0 for a lattice that fills every box alike; a packing grown from
/// independent positions keeps more of that scatter than Yade's compaction of a non-overlapping
/// cloud (bench/yade_packing_stats.py takes the same figure of Yade's cells).
template <class T> double number_dispersion(const std::vector<Sphere<T>>& s, const PeriodicBox<T>& box, T window) {
  check::positive("dispersion window", window, "(0, inf) m");
  std::array<int, 3> m{};
  for (int a = 0; a < 3; ++a) m[std::size_t(a)] = std::max(1, int(std::lround(double(box.size[a] / window))));
  const std::size_t boxes = std::size_t(m[0]) * std::size_t(m[1]) * std::size_t(m[2]);
  check::require(!s.empty() && boxes >= 2, "dispersion boxes", double(boxes), "[2, inf) with spheres");
  std::vector<double> count(boxes);
  double sum = 0;
  for (int shift = 0; shift < 8; ++shift) {
    std::fill(count.begin(), count.end(), 0.0);
    for (const auto& q : s) {
      std::size_t flat = 0;
      for (int a = 0; a < 3; ++a) {
        const double u = double((q.centre[a] - box.lo[a]) / box.size[a]) * m[std::size_t(a)] + 0.5 * ((shift >> a) & 1);
        const int k = int(std::floor(u - m[std::size_t(a)] * std::floor(u / m[std::size_t(a)])));
        flat = flat * std::size_t(m[std::size_t(a)]) + std::size_t(std::clamp(k, 0, m[std::size_t(a)] - 1));
      }
      count[flat] += 1;
    }
    const double mean = double(s.size()) / double(boxes);
    double var = 0;
    for (double c : count) var += (c - mean) * (c - mean);
    sum += var / double(boxes) / mean;
  }
  return sum / 8;
}

class PackingFormatError : public InputError {
public:
  PackingFormatError(const std::string& file, long line, const std::string& what)
      : InputError(file + ":" + std::to_string(line) + ": " + what), line_(line) {}
  long line() const noexcept { return line_; }

private:
  long line_;
};

/// Reads one sphere a line, `x y z r` in metres (Yade's yade.export.text format; '#' lines and
/// blank lines skipped). A malformed line throws PackingFormatError naming file and line.
template <class T> std::vector<Sphere<T>> read_packing(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw PackingFormatError(file, 0, "cannot open the packing file");
  std::vector<Sphere<T>> out;
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    double v[4];
    std::string rest;
    if (!(ss >> v[0] >> v[1] >> v[2] >> v[3]) || (ss >> rest))
      throw PackingFormatError(file, number, "expected four numbers 'x y z r', got '" + line + "'");
    for (double c : v)
      if (!std::isfinite(c)) throw PackingFormatError(file, number, "non-finite value in '" + line + "'");
    if (!(v[3] > 0)) throw PackingFormatError(file, number, "radius must be positive in '" + line + "'");
    out.push_back(Sphere<T>{Vec3<T>(T(v[0]), T(v[1]), T(v[2])), T(v[3])});
  }
  if (out.empty()) throw PackingFormatError(file, 0, "no spheres in the packing file");
  return out;
}

template <class T> void write_packing(const std::string& file, const std::vector<Sphere<T>>& spheres) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file);
  out << "#format x_y_z_r\n" << std::setprecision(17);
  for (const auto& s : spheres) out << s.centre[0] << ' ' << s.centre[1] << ' ' << s.centre[2] << ' ' << s.radius << '\n';
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file);
}

/// Moves a packing into the shape frame: its longest extent (or `axis` 0/1/2) becomes z, the
/// centre of its bounding box goes to x = y = 0 and its lowest sphere bottom to z = 0.
template <class T> std::vector<Sphere<T>> to_specimen_frame(std::vector<Sphere<T>> s, int axis = -1) {
  Vec3<T> lo = Vec3<T>::Constant(std::numeric_limits<T>::max()), hi = -lo;
  for (const auto& q : s) {
    lo = lo.cwiseMin(q.centre - Vec3<T>::Constant(q.radius));
    hi = hi.cwiseMax(q.centre + Vec3<T>::Constant(q.radius));
  }
  if (axis < 0) (hi - lo).maxCoeff(&axis);
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  for (auto& q : s) {
    const Vec3<T> c = q.centre;
    q.centre = Vec3<T>(c[a1] - (lo[a1] + hi[a1]) / 2, c[a2] - (lo[a2] + hi[a2]) / 2, c[axis] - lo[axis]);
  }
  return s;
}

/// Pairs closer than factor (r_i + r_j): Yade's bonds on the first step with
/// interactionDetectionFactor = factor (1.5 in its uniaxial example).
template <class T> std::vector<Pair> bond_pairs(const std::vector<Sphere<T>>& s, T factor) {
  std::vector<Vec3<T>> x(s.size());
  std::vector<T> r(s.size());
  for (std::size_t p = 0; p < s.size(); ++p) {
    x[p] = s[p].centre;
    r[p] = s[p].radius;
  }
  return find_pairs(x, r, factor);
}

/// Particles from spheres of one density [kg/m^3].
template <class T> Particles<T> to_particles(const std::vector<Sphere<T>>& s, T density) {
  check::positive("density", density, "(0, inf) kg/m^3");
  Particles<T> p;
  p.reserve(s.size());
  for (const auto& q : s) p.add_sphere(q.centre, q.radius, density);
  return p;
}

} // namespace icefrac::scene
