// icefrac-lammps-specimen: writes a LAMMPS data file (atom_style hybrid sphere bond) and an
// include file of the scene's variables and end groups, for the decks of this folder.
//   icefrac-lammps-specimen bar NX NY NZ RADIUS RATE OUT       sc lattice, nearest-neighbour bonds
//   icefrac-lammps-specimen packing FILE RADIUS RATE OUT [zorder]   'x y z r' lines (icefrac-cylinder
//                                                               --export-packing), bonds as the driver;
//                                                               zorder: atom ids along a Z-order curve
// Both load along z by their end particles as icefrac-cylinder's "ends" loading does: ends within
// 2.2 r of either face, a linear initial velocity profile, dt = 0.8 x the P-wave time step.
// RADIUS [m] sets the element density (seed 002 eq 9), RATE [1/s] the strain rate.
#include <icefrac/bond/cpm_ice.hpp>
#include <icefrac/core/tensor.hpp>
#include <scene/ordering.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {
using V3 = icefrac::Vec3<double>;
struct Sphere { V3 x; double r; };
struct Bond { int i, j; };

[[noreturn]] void fail(const std::string& msg) {
  std::fprintf(stderr, "icefrac-lammps-specimen: error: %s\n", msg.c_str());
  std::exit(2);
}
double number(const char* s, const char* name) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v) || !(v > 0)) fail(std::string(name) + " must be a number > 0, got '" + s + "'");
  return v;
}

std::vector<Sphere> read_packing(const std::string& file) {
  std::ifstream in(file);
  if (!in) fail("cannot open packing file '" + file + "'");
  std::vector<Sphere> s;
  std::string line;
  for (long k = 1; std::getline(in, line); ++k) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    double v[4];
    std::string rest;
    if (!(ss >> v[0] >> v[1] >> v[2] >> v[3]) || (ss >> rest) || !(v[3] > 0))
      fail(file + ":" + std::to_string(k) + ": expected 'x y z r' with r > 0, got '" + line + "'");
    s.push_back({V3(v[0], v[1], v[2]), v[3]});
  }
  if (s.size() < 10) fail(file + ": fewer than 10 spheres");
  // icefrac-cylinder's to_specimen_frame: the longest extent becomes z, centred in x and y, base at z = 0
  V3 lo = V3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto& q : s) {
    lo = lo.cwiseMin(q.x - V3::Constant(q.r));
    hi = hi.cwiseMax(q.x + V3::Constant(q.r));
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  for (auto& q : s) {
    const V3 c = q.x;
    q.x = V3(c[a1] - (lo[a1] + hi[a1]) / 2, c[a2] - (lo[a2] + hi[a2]) / 2, c[axis] - lo[axis]);
  }
  return s;
}

// The spheres along the Morton curve of their bounding box (the scene kit's, as the drivers
// number theirs): spheres close in space get close ids, so LAMMPS, which keeps its atoms in read
// order here, finds a bond's two records close in memory. Ties keep the file's order.
void z_order(std::vector<Sphere>& s) {
  std::vector<V3> x(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) x[i] = s[i].x;
  std::vector<Sphere> sorted;
  sorted.reserve(s.size());
  for (const std::size_t i : icefrac::scene::morton_order(x)) sorted.push_back(s[i]);
  s = std::move(sorted);
}

// icefrac-cylinder's bonds: every pair closer than 1.5 (r_i + r_j) (Yade's interaction factor),
// in ascending (i, j), found through a grid of cells no smaller than the longest reach
std::vector<Bond> packing_bonds(const std::vector<Sphere>& s, double factor) {
  double rmax = 0;
  V3 lo = V3::Constant(std::numeric_limits<double>::max());
  for (const auto& q : s) rmax = std::max(rmax, q.r), lo = lo.cwiseMin(q.x);
  const double cell = 2 * factor * rmax;
  long n[3] = {1, 1, 1};
  for (const auto& q : s)
    for (int a = 0; a < 3; ++a) n[a] = std::max(n[a], long((q.x[a] - lo[a]) / cell) + 1);
  const auto cell_of = [&](const V3& x, int a) { return long((x[a] - lo[a]) / cell); };
  const auto index = [&](long cx, long cy, long cz) { return std::size_t((cz * n[1] + cy) * n[0] + cx); };
  // spheres by cell (counting sort): cell c holds order[start[c], start[c + 1])
  std::vector<std::size_t> start(std::size_t(n[0] * n[1] * n[2]) + 1, 0), order(s.size());
  for (const auto& q : s) ++start[index(cell_of(q.x, 0), cell_of(q.x, 1), cell_of(q.x, 2)) + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < s.size(); ++i) order[fill[index(cell_of(s[i].x, 0), cell_of(s[i].x, 1), cell_of(s[i].x, 2))]++] = i;
  std::vector<Bond> b;
  std::vector<int> near;
  for (std::size_t i = 0; i < s.size(); ++i) {
    near.clear();
    const long c[3] = {cell_of(s[i].x, 0), cell_of(s[i].x, 1), cell_of(s[i].x, 2)};
    for (long z = std::max(0L, c[2] - 1); z <= std::min(n[2] - 1, c[2] + 1); ++z)
      for (long y = std::max(0L, c[1] - 1); y <= std::min(n[1] - 1, c[1] + 1); ++y)
        for (long x = std::max(0L, c[0] - 1); x <= std::min(n[0] - 1, c[0] + 1); ++x) {
          const std::size_t k = index(x, y, z);
          for (std::size_t o = start[k]; o < start[k + 1]; ++o) {
            const std::size_t j = order[o];
            const double reach = factor * (s[i].r + s[j].r);
            if (j > i && (s[j].x - s[i].x).squaredNorm() < reach * reach) near.push_back(int(j));
          }
        }
    std::sort(near.begin(), near.end());
    for (int j : near) b.push_back({int(i), j});
  }
  return b;
}

void write(const std::string& out, const std::vector<Sphere>& s, const std::vector<Bond>& bonds, double density, double rate,
           double young, const std::string& extra) {
  double zlo = 1e300, zhi = -1e300;
  for (const auto& q : s) zlo = std::min(zlo, q.x[2] - q.r), zhi = std::max(zhi, q.x[2] + q.r);
  std::vector<int> neg, pos;
  for (std::size_t q = 0; q < s.size(); ++q) {
    if (s[q].x[2] - 2.2 * s[q].r < zlo) neg.push_back(int(q));
    if (s[q].x[2] + 2.2 * s[q].r > zhi) pos.push_back(int(q));
  }
  const double length0 = s[std::size_t(pos[0])].x[2] - s[std::size_t(neg[0])].x[2];
  const double v_end = rate * length0 / 2, z0 = s[std::size_t(neg[0])].x[2];
  double dt = std::numeric_limits<double>::infinity(); // P-wave time step, as the driver computes it
  for (const auto& q : s) {
    const double mass = density * 4.0 / 3.0 * std::numbers::pi * q.r * q.r * q.r;
    const double rho = mass / (4.0 / 3.0 * std::numbers::pi * q.r * q.r * q.r);
    dt = std::min(dt, q.r / std::sqrt(young / rho));
  }
  dt *= 0.8; // the driver's --dt-safety default
  V3 lo = V3::Constant(1e300), hi = -lo;
  for (const auto& q : s) lo = lo.cwiseMin(q.x - V3::Constant(q.r)), hi = hi.cwiseMax(q.x + V3::Constant(q.r));
  const V3 pad = 0.05 * (hi - lo);
  std::FILE* f = std::fopen((out + ".data").c_str(), "w");
  if (!f) fail("cannot write " + out + ".data");
  std::fprintf(f, "icefrac-lammps-specimen\n\n%zu atoms\n1 atom types\n%zu bonds\n1 bond types\n\n", s.size(), bonds.size());
  for (int a = 0; a < 3; ++a) std::fprintf(f, "%.17g %.17g %clo %chi\n", lo[a] - pad[a], hi[a] + pad[a], 'x' + a, 'x' + a);
  std::fprintf(f, "\nAtoms # hybrid sphere bond: id type x y z diameter density molecule\n\n");
  for (std::size_t q = 0; q < s.size(); ++q)
    std::fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g 1\n", q + 1, s[q].x[0], s[q].x[1], s[q].x[2], 2 * s[q].r, density);
  std::fprintf(f, "\nVelocities\n\n");
  std::vector<double> vz(s.size());
  for (std::size_t q = 0; q < s.size(); ++q) vz[q] = -v_end + 2 * v_end * (s[q].x[2] - z0) / length0;
  for (int q : neg) vz[std::size_t(q)] = -v_end;
  for (int q : pos) vz[std::size_t(q)] = v_end;
  for (std::size_t q = 0; q < s.size(); ++q) std::fprintf(f, "%zu 0 0 %.17g 0 0 0\n", q + 1, vz[q]);
  std::fprintf(f, "\nBonds\n\n");
  for (std::size_t k = 0; k < bonds.size(); ++k) std::fprintf(f, "%zu 1 %d %d\n", k + 1, bonds[k].i + 1, bonds[k].j + 1);
  std::fclose(f);
  double rmax = 0, reach = 0;
  for (const auto& q : s) rmax = std::max(rmax, q.r);
  for (const auto& b : bonds) reach = std::max(reach, (s[std::size_t(b.j)].x - s[std::size_t(b.i)].x).norm());
  std::FILE* g = std::fopen((out + ".vars").c_str(), "w");
  if (!g) fail("cannot write " + out + ".vars");
  std::fprintf(g, "# written by icefrac-lammps-specimen\n");
  std::fprintf(g, "variable dt equal %.17g\nvariable length0 equal %.17g\nvariable id_neg equal %d\nvariable id_pos equal %d\n", dt,
               length0, neg[0] + 1, pos[0] + 1);
  std::fprintf(g, "variable rate equal %.17g\n", rate);
  std::fprintf(g, "variable nbonds equal %zu\nvariable reach equal %.17g\nvariable rmax equal %.17g\n%s", bonds.size(), reach, rmax, extra.c_str());
  std::fclose(g);
  g = std::fopen((out + ".in").c_str(), "w"); // the specimen: data, variables, end groups
  if (!g) fail("cannot write " + out + ".in");
  std::fprintf(g, "# written by icefrac-lammps-specimen\nread_data %s.data\ninclude %s.vars\n", out.c_str(), out.c_str());
  for (const auto& [name, list] : {std::pair{"neg", &neg}, std::pair{"pos", &pos}}) {
    std::fprintf(g, "group %s id", name);
    for (int q : *list) std::fprintf(g, " %d", q + 1);
    std::fprintf(g, "\n");
  }
  std::fclose(g);
  std::printf("%zu spheres, %zu bonds, %zu + %zu end spheres, dt %.4g s -> %s.data, .vars, .in\n", s.size(), bonds.size(), neg.size(),
              pos.size(), dt, out.c_str());
}
} // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  const double young = 1.8e9; // seed 002's bond modulus, for the time step (the decks set the law)
  if (mode == "bar" && argc == 8) {
    const int n[3] = {std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4])};
    if (n[0] < 1 || n[1] < 1 || n[2] < 2 || n[0] * n[1] * n[2] < 10) fail("bar needs NX, NY >= 1, NZ >= 2 and at least 10 spheres");
    const double r = number(argv[5], "RADIUS"), rate = number(argv[6], "RATE");
    std::vector<Sphere> s;
    std::vector<Bond> b;
    const auto id = [&](int i, int j, int k) { return (k * n[1] + j) * n[0] + i; };
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          s.push_back({V3(2 * r * i, 2 * r * j, 2 * r * k + r), r});
          if (i > 0) b.push_back({id(i - 1, j, k), id(i, j, k)});
          if (j > 0) b.push_back({id(i, j - 1, k), id(i, j, k)});
          if (k > 0) b.push_back({id(i, j, k - 1), id(i, j, k)});
        }
    char extra[128];
    std::snprintf(extra, sizeof extra, "variable chains equal %d\nvariable radius equal %.17g\n", n[0] * n[1], r);
    write(argv[7], s, b, icefrac::grinevich_element_density(r), rate, young, extra);
    return 0;
  }
  if (mode == "packing" && (argc == 6 || argc == 7)) {
    auto s = read_packing(argv[2]);
    if (argc == 7) {
      if (std::string(argv[6]) != "zorder") fail(std::string("packing: expected 'zorder' after OUT, got '") + argv[6] + "'");
      z_order(s);
    }
    const double r = number(argv[3], "RADIUS"), rate = number(argv[4], "RATE");
    write(argv[5], s, packing_bonds(s, 1.5), icefrac::grinevich_element_density(r), rate, young, "");
    return 0;
  }
  fail("usage: icefrac-lammps-specimen bar NX NY NZ RADIUS RATE OUT | packing FILE RADIUS RATE OUT [zorder]");
}
