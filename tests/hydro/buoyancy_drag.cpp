// Buoyancy, drag and gravity, seed 001 eq 18-20, with partial submergence (Fig 11 b-c).
#include "support.hpp"

#include <icefrac/core/angle.hpp>
#include <icefrac/hydro/buoyancy_drag.hpp>

#include <array>
#include <bit>
#include <limits>
#include <string>

using namespace icefrac;
using icefrac::test::eps;

namespace {
// seed 001 Table 4 and section 4: water 1005, rubble 700 kg/m^3, C_D = 1.05; Table 9 element
constexpr double rho_w = 1005, rho_r = 700, g = 9.81, Lx = 0.2, Ly = 0.2, Lz = 0.19;
} // namespace

TEMPLATE_TEST_CASE("seed 001 eq 18-20 per node when fully submerged and at rest", "[hydro]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r)};
  CHECK(water.drag_coefficient() == T(1.05));
  for (HexFace face : {HexFace::top, HexFace::bottom}) {
    const auto f = water.hex_node(face, T(-1), T(Lx), T(Ly), T(Lz), T(0));
    CHECK(f.status == Status::ok);
    CHECK(f.submerged == T(1));
    CHECK(f.buoyancy == Approx(rho_w * g * Lx * Ly * Lz / 8).epsilon(8 * eps<T>));  // eq 18
    CHECK(f.gravity == Approx(-rho_r * g * Lx * Ly * Lz / 8).epsilon(8 * eps<T>)); // eq 20, last term
    CHECK(f.drag == T(0));
    CHECK(f.total == Approx((rho_w - rho_r) * g * Lx * Ly * Lz / 8).epsilon(32 * eps<T>));
  }
}

TEMPLATE_TEST_CASE("seed 001 eq 19: drag 1/2 rho_w V^2 C_D (L_ex L_ey)/8 against the motion", "[hydro]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r)};
  for (T v : {T(-2), T(-0.25), T(0.1), T(1.5)}) {
    const auto f = water.hex_node(HexFace::bottom, T(-0.5), T(Lx), T(Ly), T(Lz), v);
    CHECK(std::abs(f.drag) == Approx(0.5 * rho_w * double(v) * double(v) * 1.05 * Lx * Ly / 8).epsilon(8 * eps<T>));
    CHECK(f.drag * v < T(0)); // drag power is negative: it only dissipates
    const auto g2 = water.hex_node(HexFace::bottom, T(-0.5), T(Lx), T(Ly), T(Lz), -v);
    CHECK(g2.drag == -f.drag);
  }
  // out of the water there is no drag (and no buoyancy)
  const auto dry = water.hex_node(HexFace::bottom, T(1), T(Lx), T(Ly), T(Lz), T(3));
  CHECK(dry.drag == T(0));
  CHECK(dry.buoyancy == T(0));
  CHECK(dry.total == dry.gravity);
  // C_D = 0 turns drag off
  CHECK(BuoyancyDrag<T>(T(rho_w), T(rho_r), T(0)).hex_node(HexFace::top, T(0), T(Lx), T(Ly), T(Lz), T(2)).drag == T(0));
}

TEMPLATE_TEST_CASE("partial submergence: the shape of Fig 11 b-c", "[hydro]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r), T(1.05), T(g), T(0.3)}; // waterline at +0.3 m (event 1 water stage)
  const double full = rho_w * g * Lx * Ly * Lz / 8;
  for (HexFace face : {HexFace::top, HexFace::bottom}) {
    // the node's half-height column: [z - Lz/2, z] for a top node, [z, z + Lz/2] for a bottom node
    const double lo = face == HexFace::top ? 0.3 : 0.3 - Lz / 2; // node height where the column is just under
    const double hi = lo + Lz / 2;                               // node height where it just touches the water
    double prev = -1;
    bool monotone = true;
    for (int i = 0; i <= 400; ++i) {
      const double z = lo - 0.1 + (hi - lo + 0.2) * i / 400.0; // from submerged to dry
      const auto f = water.hex_node(face, T(z), T(Lx), T(Ly), T(Lz), T(0));
      double expected;
      if (z >= hi) expected = 0;          // above the waterline: nothing
      else if (z <= lo) expected = full;  // under: the constant of eq 18
      else expected = full * (hi - z) / (Lz / 2); // linear in between: the spring of Fig 11
      CHECK(double(f.buoyancy) == Approx(expected).margin(64 * double(eps<T>) * full));
      if (prev >= 0) monotone = monotone && double(f.buoyancy) <= prev + 64 * double(eps<T>) * full;
      prev = double(f.buoyancy);
    }
    CHECK(monotone);
  }
  CHECK(water.spring_stiffness(T(Lz / 2), T(Lx * Ly * Lz / 8)) == Approx(full / (Lz / 2)).epsilon(8 * eps<T>));
}

TEMPLATE_TEST_CASE("the 8 nodes of a hexahedron carry the buoyancy of the whole element", "[hydro]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r)};
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int n = 0; n < 200; ++n) {
    const T z_bottom = T(u(rng)), v = T(u(rng));
    const auto whole = water.column(z_bottom, T(Lz), T(Lx * Ly * Lz), T(Lx * Ly), v);
    T b = 0, grav = 0;
    for (int k = 0; k < 4; ++k) {
      const auto top = water.hex_node(HexFace::top, z_bottom + T(Lz), T(Lx), T(Ly), T(Lz), v);
      const auto bottom = water.hex_node(HexFace::bottom, z_bottom, T(Lx), T(Ly), T(Lz), v);
      b += top.buoyancy + bottom.buoyancy;
      grav += top.gravity + bottom.gravity;
    }
    CHECK(b == Approx(whole.buoyancy).margin(64 * eps<T> * T(rho_w * g * Lx * Ly * Lz)));
    CHECK(grav == Approx(whole.gravity).epsilon(32 * eps<T>));
    // and a particle centred on the element is the same column
    const auto p = water.particle(z_bottom + T(Lz / 2), T(Lz), T(Lx * Ly * Lz), T(Lx * Ly), v);
    CHECK(p.buoyancy == Approx(whole.buoyancy).margin(16 * eps<T> * T(rho_w * g * Lx * Ly * Lz)));
  }
}

TEMPLATE_TEST_CASE("a released block floats at its draft, drag damps the bobbing", "[hydro]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r)};
  const T h = T(Lz), V = T(Lx * Ly * Lz), A = T(Lx * Ly), m = T(rho_r) * V;
  const T d = water.draft(h);
  CHECK(d == Approx(rho_r / rho_w * Lz).epsilon(4 * eps<T>));
  // at the draft, at rest, the forces balance (eq 20 = 0)
  const auto eq = water.column(-d, h, V, A, T(0));
  CHECK(std::abs(eq.total) <= 64 * eps<T> * std::abs(eq.gravity));
  // drop it from 5 cm too high and integrate (semi-implicit Euler): it settles at the draft and
  // its mechanical energy (kinetic + gravity + buoyancy potential) never grows
  double z = -double(d) + 0.05, v = 0, dt = 1e-4;
  auto energy = [&](double zb, double vz) {
    // potential of the buoyancy: int rho_w g V f(z) dz, f linear in the partly submerged band
    const double depth = std::min(std::max(-zb, 0.0), double(h));
    const double pot_b = -rho_w * g * double(V) / double(h) * depth * depth / 2 - rho_w * g * double(V) * std::max(-zb - double(h), 0.0);
    return 0.5 * double(m) * vz * vz + double(m) * g * zb - pot_b;
  };
  double e_prev = energy(z, v);
  bool decreasing = true;
  double late_max = 0, late_hi = -1e9, late_lo = 1e9;
  for (int i = 0; i < 100000; ++i) {
    const auto f = water.column(T(z), h, V, A, T(v));
    decreasing = decreasing && f.status == Status::ok;
    v += double(f.total) / double(m) * dt;
    z += v * dt;
    const double e = energy(z, v);
    decreasing = decreasing && e <= e_prev + 1e-9 + 1e-6 * std::abs(e_prev) * double(std::is_same_v<T, float>);
    e_prev = e;
    if (i >= 90000) { // the last second of ten
      late_max = std::max(late_max, std::abs(z + double(d)));
      late_hi = std::max(late_hi, z);
      late_lo = std::min(late_lo, z);
    }
  }
  CHECK(decreasing);
  // quadratic drag F = -k |v| v on an oscillator of frequency w = sqrt(rho_w g A / m) decays the
  // amplitude as 1/a = 1/a0 + 4 k w t / (3 pi m) (energy loss per cycle averaged, valid for
  // light damping): the amplitude at the start of the last second checks the size of eq 19
  const double k = 0.5 * rho_w * 1.05 * double(A), w = std::sqrt(rho_w * g * double(A) / double(m));
  const double a_pred = 1 / (1 / 0.05 + 4 * k * w * 9.0 / (3 * pi<double> * double(m)));
  CHECK(late_max == Approx(a_pred).epsilon(0.1));
  // and the bobbing is centred on the draft
  CHECK((late_hi + late_lo) / 2 == Approx(-double(d)).margin(5e-4));
}

TEMPLATE_TEST_CASE("hydro: non-finite input and bad parameters", "[hydro][errors]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r)};
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  for (T bad : {nan, inf}) {
    CHECK(water.column(bad, T(1), T(1), T(1), T(0)).status == Status::non_finite_input);
    CHECK(water.column(T(0), T(1), T(1), T(1), bad).status == Status::non_finite_input);
    const auto r = water.hex_node(HexFace::top, T(0), T(Lx), bad, T(Lz), T(0));
    CHECK(r.status == Status::non_finite_input);
    CHECK(r.total == T(0));
  }
  // zero height: a point, in or out of the water, flagged
  const auto pt = water.column(T(-0.1), T(0), T(1e-3), T(1e-2), T(0));
  CHECK(pt.status == Status::degenerate);
  CHECK(pt.submerged == T(1));
  auto name_of = [](auto&& make) { return test::parameter_named_by(make); };
  CHECK(name_of([] { BuoyancyDrag<T>(T(0), T(700)); }) == "rho_water");
  CHECK(name_of([] { BuoyancyDrag<T>(T(1005), T(-1)); }) == "rho_element");
  CHECK(name_of([] { BuoyancyDrag<T>(T(1005), T(700), T(-0.1)); }) == "C_D");
  CHECK(name_of([] { BuoyancyDrag<T>(T(1005), T(700), T(1.05), T(0)); }) == "g");
  CHECK(name_of([&] { BuoyancyDrag<T>(T(1005), T(700), T(1.05), T(9.81), nan); }) == "waterline");
}

TEMPLATE_TEST_CASE("buoyancy: overflowing forces are refused, absurd parameters named", "[hydro][extremes]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r)};
  // a finite volume near max: rho_w g V overflows, so nothing is returned and the status says why
  const HydroForce<T> r = water.column(T(-1), T(0.5), std::numeric_limits<T>::max(), T(1), T(0));
  CHECK(r.status == Status::out_of_range);
  CHECK(r.total == T(0));
  CHECK(r.buoyancy == T(0));
  // core/range.hpp: densities [1, 1e5] kg/m^3, C_D [0, 100], g [1e-3, 1e3] m/s^2
  test::require_parameter_error([] { BuoyancyDrag<T>(T(1e30), T(rho_r)); }, "rho_water");
  test::require_parameter_error([] { BuoyancyDrag<T>(T(rho_w), T(1e-30)); }, "rho_element");
  test::require_parameter_error([] { BuoyancyDrag<T>(T(rho_w), T(rho_r), T(1e6)); }, "C_D");
  test::require_parameter_error([] { BuoyancyDrag<T>(T(rho_w), T(rho_r), T(1), T(1e20)); }, "g");
}

TEMPLATE_TEST_CASE("prepare(h, V, A).total(z, vz) is column(z, h, V, A, vz).total bit for bit", "[hydro][prepared]", float,
                   double) {
  using T = TestType;
  // the prepared constants are column()'s partial products (rho_w g V, -1/2 rho_w C_D A,
  // -rho_r g V) in column()'s order, and total() finishes each product and the sum as column()
  // does: the same roundings, so the same bits (exact ==). A waterline off zero makes the depth a
  // rounded difference too.
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r), T(1.05), T(9.81), T(0.37)};
  test::Uniform uniform(42);
  const auto u = [&](double lo, double hi) { return T(uniform(lo, hi)); };
  int dry = 0, partly = 0, under = 0;
  for (const auto& [h, V, A] : {std::array<T, 3>{T(Lz / 2), T(Lx * Ly * Lz / 8), T(Lx * Ly / 8)},
                                std::array<T, 3>{T(2.5), T(3.1), T(1.7)}, std::array<T, 3>{T(0.1), T(0), T(0)}}) {
    const PreparedColumn<T> c = water.prepare(h, V, A);
    for (int i = 0; i < 400; ++i) {
      // the bottom from 1.5 heights below the waterline (under) to half a height above it (dry)
      const T z = water.waterline() + u(-1.5, 0.5) * h;
      const T vz = i % 5 == 0 ? T(0) : (i % 5 == 1 ? -T(0) : u(-3, 3));
      const HydroForce<T> ref = water.column(z, h, V, A, vz);
      REQUIRE(ref.status == Status::ok);
      INFO("h " << h << " V " << V << " A " << A << " z_bottom " << z << " vz " << vz);
      REQUIRE(c.total(z, vz) == ref.total);
      dry += ref.submerged == T(0);
      partly += ref.submerged > T(0) && ref.submerged < T(1);
      under += ref.submerged == T(1);
    }
    // the three regimes' edges: the bottom at the waterline, the top at it
    for (const T z : {water.waterline(), water.waterline() - h})
      for (const T vz : {T(-1), T(0), T(1)}) REQUIRE(c.total(z, vz) == water.column(z, h, V, A, vz).total);
  }
  CHECK(dry > 100);
  CHECK(partly > 100);
  CHECK(under > 100);
}

TEMPLATE_TEST_CASE("prepare refuses a non-positive or non-finite height, a negative or non-finite volume or footprint",
                   "[hydro][prepared][errors]", float, double) {
  using T = TestType;
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r)};
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  for (const T bad : {T(0), -T(0), T(-0.1), nan, inf, -inf})
    test::require_parameter_error([&] { water.prepare(bad, T(1), T(1)); }, "height");
  for (const T bad : {T(-1e-3), -std::numeric_limits<T>::denorm_min(), nan, inf}) {
    test::require_parameter_error([&] { water.prepare(T(1), bad, T(1)); }, "volume");
    test::require_parameter_error([&] { water.prepare(T(1), T(1), bad); }, "footprint");
  }
  // zero volume and footprint are a column that weighs and drags nothing
  CHECK_NOTHROW(water.prepare(T(1), T(0), T(0)));
  CHECK(water.prepare(T(1), T(0), T(0)).total(T(-0.5), T(2)) == T(0));
}

TEMPLATE_TEST_CASE("total() over an array of columns is total() per column bit for bit, NaN included", "[hydro][prepared]",
                   float, double) {
  using T = TestType;
  // 8 columns (a block's corners: the SIMD lanes) and 3 (not a multiple of the lanes: one by one),
  // over the three regimes, signed zero speeds, the regimes' edges and a NaN depth or speed: each
  // coefficient must be the scalar total()'s bits (a NaN stays NaN: the caller checks the body once).
  const BuoyancyDrag<T> water{T(rho_w), T(rho_r), T(1.05), T(9.81), T(0.37)};
  const PreparedColumn<T> c = water.prepare(T(Lz / 2), T(Lx * Ly * Lz / 8), T(Lx * Ly / 8));
  const T h = c.height, nan = std::numeric_limits<T>::quiet_NaN();
  test::Uniform uniform(7);
  const auto u = [&](double lo, double hi) { return T(uniform(lo, hi)); };
  const auto same = [](T a, T b) { return std::isnan(a) ? std::isnan(b) : std::bit_cast<std::array<unsigned char, sizeof(T)>>(a) == std::bit_cast<std::array<unsigned char, sizeof(T)>>(b); };
  int dry = 0, partly = 0, under = 0, nans = 0;
  for (int round = 0; round < 200; ++round) {
    Eigen::Array<T, 8, 1> z, vz;
    for (int i = 0; i < 8; ++i) {
      z[i] = water.waterline() + u(-1.5, 0.5) * h;
      vz[i] = i == 0 ? T(0) : (i == 1 ? -T(0) : u(-3, 3));
    }
    if (round % 10 == 0) z[round / 10 % 8] = round % 20 == 0 ? water.waterline() : water.waterline() - h;
    if (round % 50 == 7) z[3] = nan;
    if (round % 50 == 9) vz[5] = nan;
    const Eigen::Array<T, 8, 1> t = c.total(z, vz);
    const Eigen::Array<T, 3, 1> t3 = c.total(Eigen::Array<T, 3, 1>(z.template head<3>()), Eigen::Array<T, 3, 1>(vz.template head<3>()));
    for (int i = 0; i < 8; ++i) {
      INFO("z_bottom " << z[i] << " vz " << vz[i]);
      const T ref = c.total(z[i], vz[i]);
      REQUIRE(same(t[i], ref));
      if (i < 3) REQUIRE(same(t3[i], ref));
      const T f = (c.waterline - z[i]) / h;
      nans += std::isnan(ref);
      dry += f <= T(0);
      partly += f > T(0) && f < T(1);
      under += f >= T(1);
    }
  }
  CHECK(nans > 4); // the 4 NaN depths, and the NaN speeds of wetted columns (a dry one drags nothing)
  CHECK(dry > 200);
  CHECK(partly > 200);
  CHECK(under > 200);
}
