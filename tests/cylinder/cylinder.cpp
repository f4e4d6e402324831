// The cylinder driver on tiny specimens: elastic slope against the energy bound of the bond
// stiffnesses, no damage in the elastic range, tension weaker than compression, reproducibility,
// a bond's columns (its fields, each once) and a bad packing line named in the error.
#include "support.hpp"

#include <cylinder/run.hpp>

#include <filesystem>
#include <fstream>

using namespace icefrac;
using namespace icefrac::cylinder;

namespace {
Options tiny(Mode mode) {
  Options o;
  o.mode = mode;
  o.loading = Loading::ends;
  o.radius = 1e-3;
  o.length = 0.024;
  o.diameter = 0.012;
  o.neck_ratio = 0.8;
  o.cell_spheres = 300;
  o.threads = 1;
  return with_mode_defaults(o);
}
} // namespace

// Minimum potential energy: with the end particles displaced by -+delta/2 along the axis, the
// reaction F satisfies F delta / 2 = W_min <= W(any admissible field). The field u_z = strain *
// (z - z_mid) with the ends clamped to -+delta/2, no lateral motion and no rotation, is
// admissible; its bond energy sum (kn (du.n)^2 + ks |du_t|^2) / 2 bounds F from above.
TEST_CASE("elastic slope is below the affine energy bound of the bonds and near it", "[cylinder]") {
  Options o = tiny(Mode::compression); // a cylinder loaded through its ends
  o.strain_rate = 0.05;
  o.max_strain = 0.3 * o.eps0; // well below damage onset
  const Result r = run(o);
  REQUIRE(r.particles > 150);
  // the slope of the last half of the loading (past the start-up wave), least squares
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& s : r.history)
    if (std::abs(s.strain) > 0.15 * o.eps0) {
      sx += s.strain; sy += s.stress; sxx += s.strain * s.strain; sxy += s.strain * s.stress; ++n;
    }
  REQUIRE(n > 10);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx); // [Pa]

  // the bound, from the same specimen and the same end groups (independent of run())
  const auto s = specimen(o);
  const auto bonds = scene::bond_pairs(s, o.interaction_factor);
  double zlo = 1e9, zhi = -1e9;
  for (const auto& q : s) { zlo = std::min(zlo, q.centre[2] - q.radius); zhi = std::max(zhi, q.centre[2] + q.radius); }
  std::vector<int> group(s.size(), 0);
  std::size_t first_neg = s.size(), first_pos = s.size();
  for (std::size_t q = 0; q < s.size(); ++q) {
    if (s[q].centre[2] - 2.2 * s[q].radius < zlo) { group[q] = -1; first_neg = std::min(first_neg, q); }
    if (s[q].centre[2] + 2.2 * s[q].radius > zhi) { group[q] = 1; first_pos = std::min(first_pos, q); }
  }
  const double L0 = s[first_pos].centre[2] - s[first_neg].centre[2], zmid = s[first_neg].centre[2] + L0 / 2;
  const double delta = 1e-6 * L0;
  const auto u = [&](std::size_t q) { // admissible axial displacement
    return group[q] != 0 ? group[q] * delta / 2 : delta / L0 * (s[q].centre[2] - zmid);
  };
  double W = 0;
  for (const auto& b : bonds) {
    const auto& a = s[std::size_t(b.i)];
    const auto& c = s[std::size_t(b.j)];
    const V3 d = c.centre - a.centre;
    const double L = d.norm(), A = std::numbers::pi * std::pow(std::min(a.radius, c.radius), 2);
    const V3 nrm = d / L, du = V3(0, 0, u(std::size_t(b.j)) - u(std::size_t(b.i)));
    const double kn = o.young * A / L, ks = o.ks_kn * kn; // Yade CPM: kn = E A / L0, ks = (G/E) kn
    const double dn = du.dot(nrm);
    W += 0.5 * (kn * dn * dn + ks * (du - dn * nrm).squaredNorm());
  }
  const double bound = 2 * W / delta / r.area / (delta / L0); // stiffness bound sigma/strain [Pa]
  // the dynamic run is quasi-static to a few percent (rate 0.05/s, damping 0.4): allow 5% over
  CAPTURE(slope, bound, slope / bound);
  CHECK(std::abs(slope) <= 1.05 * bound);
  // non-affine relaxation (free rotations, the free lateral surface of a specimen only six
  // radii across) takes away about half of the affine stiffness here (measured 0.53); a factor
  // of 2 error in the bond area, kn or the stress area would leave this window
  CHECK(std::abs(slope) >= 0.4 * bound);
  CHECK(slope > 0); // compression: stress and strain both negative
  CHECK(r.broken_bonds == 0);
}

TEST_CASE("no bond is damaged in the elastic range", "[cylinder]") {
  Options o = tiny(Mode::hyperboloid_tension);
  o.max_strain = 0.25 * o.eps0;
  const Result r = run(o);
  CHECK(r.mean_damage == 0.0); // every kappa stayed below eps0: omega is exactly zero
  CHECK(r.broken_bonds == 0);
  CHECK(r.peak_stress > 0);
  CHECK(r.stop_reason == "max strain");
}

TEST_CASE("tensile strength is below compressive strength", "[cylinder]") {
  const Result t = run(tiny(Mode::hyperboloid_tension));
  const Result c = run(tiny(Mode::hyperboloid_compression));
  CHECK(t.peak_stress > 0);
  CHECK(c.peak_stress < 0);
  // a CPM bond fails in tension at E eps0 but only by shear under compression (its cohesion and
  // friction grow with pressure): the specimen is several times stronger in compression
  CHECK(-c.peak_stress > 1.5 * t.peak_stress);
  CHECK(t.broken_bonds > 0); // the tension test did reach failure
}

TEST_CASE("same seed, same result - another seed, another specimen", "[cylinder]") {
  Options o = tiny(Mode::hyperboloid_tension);
  o.max_strain = 0.3 * o.eps0;
  const Result a = run(o), b = run(o);
  REQUIRE(a.history.size() == b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) CHECK(a.history[k].stress == b.history[k].stress);
  CHECK(a.peak_stress == b.peak_stress);
  // and on two threads, with the kit's loops forced parallel on this small scene (a short run:
  // on a loaded machine every parallel region waits for a descheduled thread)
  o.max_strain = 0.05 * o.eps0;
  const Result a1 = run(o);
  const auto saved = scene::parallel_threshold;
  scene::parallel_threshold = 8;
  o.threads = 2;
  const Result c = run(o);
  scene::parallel_threshold = saved;
  scene::set_threads(1);
  REQUIRE(c.history.size() == a1.history.size());
  for (std::size_t k = 0; k < c.history.size(); ++k) CHECK(c.history[k].stress == a1.history[k].stress);
  o.seed = 2;
  o.threads = 1;
  const Result d = run(o);
  // another specimen: the count may coincide on so small a cell, the bonds and the response not
  CHECK((d.particles != a1.particles || d.bonds != a1.bonds));
  REQUIRE(d.history.size() > 1);
  CHECK(d.history.back().stress != a1.history.back().stress);
}

TEST_CASE("a bond's columns are its fields, each once", "[cylinder]") {
  // SortedBonds keeps a Bond column by column and the lane law reads the columns by name: each
  // name must be its own field, and every field a column
  Bond b;
  for (int c = 0; c < Bond::columns; ++c) b.set_column(c, T(c + 1));
  const auto at = [](int c) { return T(c + 1); };
  CHECK(b.cpm.kappa == at(Bond::kappa));
  CHECK(b.cpm.omega == at(Bond::omega));
  CHECK(b.cpm.eps_n_pl == at(Bond::eps_n_pl));
  CHECK(b.cpm.eps_t_pl == V3(at(Bond::eps_t_pl), at(Bond::eps_t_pl + 1), at(Bond::eps_t_pl + 2)));
  CHECK(b.area == at(Bond::area_c));
  CHECK(b.ref_length == at(Bond::ref_length_c));
  CHECK(b.inv_length == at(Bond::inv_length_c));
  CHECK(b.eps_t == V3(at(Bond::eps_t_c), at(Bond::eps_t_c + 1), at(Bond::eps_t_c + 2)));
  CHECK(sizeof(Bond) == std::size_t(Bond::columns) * sizeof(T)); // no field outside the columns
  for (int c = 0; c < Bond::columns; ++c) CHECK(b.column(c) == at(c));
  // a bond made from a Link keeps its values
  Link l;
  l.set_geometry(1e-3, 2e-3, 2.9e-3);
  l.cpm = {0.1, 0.2, 0.3, V3(1, 2, 3)};
  l.eps_t = V3(4, 5, 6);
  const Bond o = Bond::of(l);
  CHECK((o.area == l.area && o.ref_length == l.ref_length && o.inv_length == l.inv_length && o.eps_t == l.eps_t));
  CHECK((o.cpm.kappa == 0.1 && o.cpm.omega == 0.2 && o.cpm.eps_n_pl == 0.3 && o.cpm.eps_t_pl == V3(1, 2, 3)));
}

TEST_CASE("a packing file with a bad line stops the run with the line named", "[cylinder]") {
  const auto dir = std::filesystem::temp_directory_path() / "icefrac-cylinder-test";
  std::filesystem::create_directories(dir);
  const auto file = (dir / "bad.txt").string();
  std::ofstream(file) << "#format x_y_z_r\n0 0 0.001 0.001\n0 0 0.003 0.001\n0.002 0 0.002 one\n";
  Options o = tiny(Mode::hyperboloid_tension);
  o.packing = file;
  try {
    run(o);
    FAIL("no error for a bad packing line");
  } catch (const scene::PackingFormatError& e) {
    CHECK(e.line() == 4);
    CHECK(std::string(e.what()).find("bad.txt:4") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("invalid options are rejected by name", "[cylinder]") {
  Options o = tiny(Mode::hyperboloid_tension);
  o.strain_rate = -1;
  CHECK_THROWS_WITH(run(o), Catch::Contains("strain rate"));
  o = tiny(Mode::compression);
  o.loading = Loading::plates;
  o.mode = Mode::hyperboloid_tension; // plates cannot pull
  CHECK_THROWS_WITH(run(o), Catch::Contains("loading"));
  o = tiny(Mode::hyperboloid_tension);
  o.rel_ductility = 0.5;
  CHECK_THROWS_WITH(run(o), Catch::Contains("relDuctility"));
}
