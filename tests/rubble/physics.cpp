// The rubble scene in motion, on tiny fields (seconds each): a floating block finds its draft,
// a single bond pulled apart dissipates G times its area, the field drifts at the prescribed
// speed and loads no panel when the structure is removed, and runs are deterministic.
#include "support.hpp"

#include <rubble/simulation.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <type_traits>
#include <vector>

using namespace icefrac;
using namespace icefrac::rubble;

namespace {
template <class T> RubbleMaterial<T> material(const char* sim = "1-1") { return RubbleMaterial<T>::from(*find_simulation(sim)); }

template <class T> Field<T> blocks_field(std::vector<Block<T>> blocks, T thickness) {
  Field<T> f;
  f.spec.thickness = thickness;
  f.spec.block = 2 * blocks.front().half[0];
  f.blocks = std::move(blocks);
  connect_faces(f);
  return f;
}

template <class T> Block<T> cube(Vec3<T> c, T side) {
  return {c, Vec3<T>::Constant(side / 2), side / 2, true, false};
}

template <class T> FieldSpec<T> tiny_spec() {
  FieldSpec<T> s;
  s.width = T(6);
  s.length = T(6);
  s.thickness = T(0.5);
  s.block = T(0.5);
  s.coarsening = 2;
  s.fine_half_width = T(10);
  s.fine_depth = T(10);
  return s;
}
} // namespace

TEMPLATE_TEST_CASE("a block at rest floats at the draft rho_r/rho_w h", "[rubble][hydro]", float, double) {
  using T = TestType;
  const T h = T(0.76), draft = T(rubble_density / water_density) * h;
  RunOptions<T> opt;
  opt.drift_speed = T(0);
  opt.structure = false;
  // at the draft buoyancy balances gravity: zero force and torque
  {
    Rubble<T> r(blocks_field<T>({cube<T>(Vec3<T>(T(0), T(0), h / 2 - draft), h)}, h), material<T>(), opt);
    const auto [F, M] = r.hydro(0);
    const T weight = r.physical_mass(0) * opt.gravity;
    CHECK(std::abs(F[2]) <= T(64) * test::eps<T> * weight); // a sum of 8 nodes of similar size
    CHECK(M.norm() <= T(64) * test::eps<T> * weight * h);
  }
  // released 5 cm too high it oscillates about the draft, and drag and mass damping calm it
  Rubble<T> r(blocks_field<T>({cube<T>(Vec3<T>(T(0), T(0), h / 2 - draft + T(0.05)), h)}, h), material<T>(), opt);
  const T z_eq = h / 2 - draft;
  T first_max = 0, late_max = 0, late_sum = 0;
  long late_n = 0;
  while (r.time() < T(40)) {
    r.step();
    const T dz = r.particles().position[0][2] - z_eq;
    if (r.time() < T(3)) first_max = std::max(first_max, std::abs(dz));
    if (r.time() > T(34)) { // the last few periods (about 1.4 s each)
      late_max = std::max(late_max, std::abs(dz));
      late_sum += dz;
      ++late_n;
    }
  }
  CHECK(first_max > T(0.04));
  CHECK(late_max < first_max / 2); // it is damped
  CHECK(std::abs(late_sum / T(late_n)) < T(2e-3)); // and the mean position is the draft (to 2 mm)
  // the heave period is 2 pi sqrt(m/(rho_w g A)) = 2 pi sqrt(draft/g): checked via the hydrostatic spring
  Rubble<T> q(blocks_field<T>({cube<T>(Vec3<T>(T(0), T(0), z_eq - T(0.01)), h)}, h), material<T>(), opt);
  const T lift = q.hydro(0).first[2];
  CHECK(lift == Approx(double(T(water_density) * opt.gravity * h * h * T(0.01))).epsilon(1e-3)); // rho_w g A dz
}

TEMPLATE_TEST_CASE("one cohesive bond pulled apart dissipates G times its area", "[rubble][bond]", float, double) {
  using T = TestType;
  const T b = T(0.5);
  const auto m = material<T>();
  for (int mode = 0; mode < 2; ++mode) { // 0: opening (mode I), 1: sliding (mode II)
    RunOptions<T> opt;
    opt.structure = false; // the two blocks sit on the lighthouse's axis
    opt.work_book = true;
    Rubble<T> r(blocks_field<T>({cube<T>(Vec3<T>(-b / 2, T(0), T(0)), b), cube<T>(Vec3<T>(b / 2, T(0), T(0)), b)}, b), m, opt);
    REQUIRE(r.bonds() == 1);
    const Face<T>& f = r.field().faces.front();
    CHECK(f.area == Approx(double(b * b)).epsilon(1e-5));
    const T v = T(5e-3); // [m/s]: delta^F = 0.46 mm in about 0.1 s, hundreds of steps
    r.particles().prescribe(0, Vec3<T>::Zero());
    r.particles().prescribe(1, mode == 0 ? Vec3<T>(v, T(0), T(0)) : Vec3<T>(T(0), v, T(0)));
    while (r.bonds() > 0 && r.time() < T(5)) r.step();
    REQUIRE(r.bonds() == 0);
    const T G = mode == 0 ? m.G_I : m.G_II;
    // the law's own account, exact up to rounding of the curve's integral
    CHECK(r.bond_dissipation() == Approx(double(G * f.area)).epsilon(float(sizeof(T) == 4 ? 1e-3 : 1e-6)));
    // the work of the bond forces on the imposed separation (trapezoidal rule over hundreds of
    // steps); in float the position increments v dt = 1e-6 m are rounded to the ulp of 0.25 m
    // (3e-8 m), a few percent of bias on the separation
    const double tol = sizeof(T) == 4 ? 0.05 : 0.01;
    CHECK(r.bond_work() == Approx(double(G * f.area)).epsilon(tol));
    // it broke at the ultimate separation delta^F (plus at most one step of travel)
    const T dF = mode == 0 ? r.law(0).delta_I_F() : r.law(0).delta_II_F();
    CHECK(v * r.time() == Approx(double(dF)).epsilon(tol));
  }
}

TEST_CASE("a held block crushes against the wall at C_x over its height times the wall's chord", "[rubble][crushing]") {
  using T = double; // see the drift test
  const T b = T(0.76), R = T(lighthouse_diameter / 2), gap = T(0.05);
  const auto m = material<T>();
  RunOptions<T> opt;
  opt.drift_speed = T(0.25);
  opt.pile_up = false; // eroded when crushed through (the pile-up test below keeps its ice)
  // straight ahead of the axis, held (a boundary block): the wall comes at -V and enters its face
  Block<T> blk = cube<T>(Vec3<T>(T(0), -(R + gap + b / 2), T(0)), b);
  blk.boundary = true;
  Rubble<T> r(blocks_field<T>({blk}, b), m, opt);
  T checked = 0;
  while (r.time() < T(2.4)) {
    r.step();
    const T d = opt.drift_speed * (r.time() - r.dt()) - gap; // how far the wall had entered the face when the forces were computed
    if (d < T(0.01)) continue;
    // the crushing force of the entered part: C_x H chord, chord = 2 sqrt(2 R d - d^2) up to the
    // face width; the elastic indentation C_x H chord / (E* H) (< 1e-4 m) is neglected
    const T chord = std::min(T(2) * std::sqrt(T(2) * R * d - d * d), b);
    const T expect = m.compressive * b * chord;
    T panels = 0;
    for (T p : r.panel_forces()) panels += p;
    REQUIRE(panels == Approx(expect).epsilon(2e-3)); // d lags by at most one step, 5e-5 m
    CHECK(r.structure_force()[1] == Approx(expect).epsilon(2e-3)); // pushed along the drift
    checked += 1;
    if (r.is_eroded(0)) break;
  }
  CHECK(checked > 100);
  // crushed through: eroded once the crushed depth reaches the block's extent along the normal
  // (b here; before the wall holds the whole footprint, at b + R - sqrt(R^2 - b^2/4)), and the
  // load is gone
  while (r.time() < T(4.5) && !r.is_eroded(0)) r.step();
  CHECK(r.is_eroded(0));
  CHECK(opt.drift_speed * (r.time() - r.dt()) - gap == Approx(double(b)).margin(1e-3));
  r.step();
  for (T p : r.panel_forces()) CHECK(p == 0);
}

TEST_CASE("with crushing cycles a held block's wall load is a sawtooth of period delta / V and mean C_x", "[rubble][crushing]") {
  using T = double;
  const T b = T(0.76), R = T(lighthouse_diameter / 2), gap = T(0.05), delta = T(0.1);
  const T residual = GENERATE(T(0), T(0.4)); // the flakes leave no load, or 40 % of the peak
  CAPTURE(residual);
  const auto m = material<T>();
  RunOptions<T> opt;
  opt.drift_speed = T(0.25);
  opt.pile_up = false;
  opt.crush_cycle = delta;
  opt.crush_residual = residual;
  Block<T> blk = cube<T>(Vec3<T>(T(0), -(R + gap + b / 2), T(0)), b);
  blk.boundary = true;
  Rubble<T> r(blocks_field<T>({blk}, b), m, opt);
  const auto law = CrushingCycle<T>::make(m.compressive, delta, T(0.7), residual);
  // the chord is the whole face from d = R - sqrt(R^2 - b^2 / 4) = 0.02 m on: the area is b^2
  const T A = b * b;
  const T peak_force = law.peak_pressure() * A, residual_force = law.residual_pressure() * A;
  std::vector<T> drop_depth;
  T previous = 0, sum = 0, peak = 0;
  long samples = 0;
  while (!r.is_eroded(0) && r.time() < T(4.5)) {
    r.step();
    const T d = opt.drift_speed * (r.time() - r.dt()) - gap;
    T panels = 0;
    for (T p : r.panel_forces()) panels += p;
    // the drop from the peak (not the residual's release when the next cycle begins)
    if (previous > T(0.9) * peak_force && panels < previous - (peak_force - residual_force) / T(2)) drop_depth.push_back(d);
    previous = panels;
    if (drop_depth.size() >= 2 && !r.is_eroded(0)) { // whole cycles from the second drop on
      sum += panels;
      ++samples;
      peak = std::max(peak, panels);
    }
    if (drop_depth.size() == 6) break;
  }
  REQUIRE(drop_depth.size() == 6);
  // the area no longer changes, so each cycle is the last one moved by delta: the drops are delta
  // apart up to one step of travel
  const T travel = opt.drift_speed * r.dt();
  for (std::size_t i = 2; i < drop_depth.size(); ++i) CHECK(std::abs(drop_depth[i] - drop_depth[i - 1] - delta) <= 1.01 * travel);
  // the peak is p_peak b^2, short by at most one step's rise on the ramp, slope A p_peak / ramp
  CHECK(peak <= peak_force * (1 + 1e-12));
  CHECK(peak >= peak_force - peak_force / law.ramp_depth() * 1.01 * travel);
  // the mean over whole cycles, sampled at a uniform advance, is the work of a cycle over delta:
  // C_x b^2 plus the spring's energy lost at the drops, (F_p^2 / 2 - F_p F_r + F_r^2) / (k delta),
  // k = E* H the wall's spring (the kernel's closed form, tests/fracture/crushing_cycle.cpp): a
  // Riemann sum of the exact force over 4 cycles, off by at most a sample of the peak at either end
  sum -= previous; // the last sample opened a fifth cycle's drop
  const T mean = sum / T(samples - 1);
  const T k = m.block_structure().effective_modulus() * b;
  const T lost = peak_force * peak_force / T(2) - peak_force * residual_force + residual_force * residual_force;
  const T expect = m.compressive * A + lost / (k * delta);
  CHECK(std::abs(mean - expect) <= T(2) * peak_force / T(samples - 1));
  CHECK(mean > m.compressive * A);
  // crushed through at the flat model's depth: the cycles change when the ice fails, not how much
  while (r.time() < T(4.5) && !r.is_eroded(0)) r.step();
  CHECK(r.is_eroded(0));
  CHECK(opt.drift_speed * (r.time() - r.dt()) - gap == Approx(double(b)).margin(1e-3));
}

TEST_CASE("bad crushing options are parameter errors naming them", "[rubble][crushing]") {
  using T = double;
  using icefrac::test::require_parameter_error;
  const T b = T(0.76);
  const auto scene = [&](T cycle, T residual) {
    RunOptions<T> opt;
    opt.crush_cycle = cycle;
    opt.crush_residual = residual;
    Rubble<T> r(blocks_field<T>({cube<T>(Vec3<T>::Zero(), b)}, b), material<T>(), opt);
  };
  require_parameter_error([&] { scene(T(-0.1), T(0)); }, "crush_cycle");
  // refused with or without the cycles it shapes
  require_parameter_error([&] { scene(T(0), T(1.5)); }, "crush_residual");
  require_parameter_error([&] { scene(T(0.05), std::nan("")); }, "crush_residual");
}

TEST_CASE("a block crushed through piles its ice up beside the wall, above the sheet it left", "[rubble][crushing][pile-up]") {
  using T = double;
  const T b = T(0.76), R = T(lighthouse_diameter / 2), gap = T(0.05);
  RunOptions<T> opt;
  opt.drift_speed = T(0.25);
  // three held blocks one above the other (the sheet's three layers) straight ahead of the axis:
  // the sheet spans [-0.53, 0.23] m, so the lowest block (centre -0.25) is in its lower half and
  // goes under it, the other two (0, +0.25) go on top, the second one stacked on the first
  const int layers = 3;
  const T hz = b / T(layers);
  std::vector<Block<T>> blocks;
  for (int layer = 0; layer < layers; ++layer) {
    Block<T> blk{Vec3<T>(T(0), -(R + gap + b / 2), T(layer - 1) * hz), Vec3<T>(b / 2, b / 2, hz / 2), hz / 2, true, true};
    blocks.push_back(blk);
  }
  Field<T> f = blocks_field<T>(blocks, b);
  REQUIRE(f.faces.size() == 2); // bonded across the two horizontal faces
  Rubble<T> r(std::move(f), material<T>(), opt);
  std::vector<T> mass;
  for (std::size_t q = 0; q < 3; ++q) mass.push_back(r.particles().mass[q]);
  const T bottom = -r.field().spec.draft(), top = bottom + b;
  REQUIRE(T(-hz) < (top + bottom) / 2);
  REQUIRE(T(0) > (top + bottom) / 2);
  const auto all_piled = [&] { return r.is_piled(0) && r.is_piled(1) && r.is_piled(2); };
  while (r.time() < T(4.5) && !all_piled()) r.step();
  // all crushed through together, when the wall had entered them by their extent, as eroded
  // blocks are (the test above), but their ice is kept: loose, unbonded, free, not eroded
  REQUIRE(all_piled());
  CHECK(opt.drift_speed * (r.time() - r.dt()) - gap == Approx(double(b)).margin(1e-3));
  CHECK(r.eroded() == 0);
  for (std::size_t q = 0; q < 3; ++q) {
    const Vec3<T> x = r.particles().position[q];
    CHECK(r.particles().mass[q] == mass[q]); // the whole block's ice, no mass lost
    CHECK(r.particles().blocked[q] == 0);
    // beside the wall on the line through the axis, clear of it by its plan half diagonal
    const T radial = std::hypot(x[0], x[1] - r.structure_y());
    CHECK(radial == Approx(double(R + std::hypot(b / 2, b / 2) * T(1.01))).epsilon(1e-12));
    CHECK(std::abs(x[0]) < 1e-12);
    // one step after the lift it moves with the wall (at rest on the ground), up to one step of
    // gravity and of the water's forces
    CHECK(r.ground_velocity(q).norm() < T(9.81) * r.dt() * T(2));
    // no two pieces' contact spheres overlap
    for (std::size_t k = 0; k < q; ++k)
      CHECK((x - r.particles().position[k]).norm() >= r.particles().radius[q] + r.particles().radius[k]);
  }
  // the lowest layer's ice lies under the sheet's bottom face; the middle layer's (piled first,
  // in block order) on its top face, the top layer's one piece higher, on the middle one's
  const T step = hz * T(1.01);
  CHECK(r.particles().position[0][2] == Approx(double(bottom - step / 2)).margin(T(1e-6)));
  CHECK(r.particles().position[1][2] == Approx(double(top + step / 2)).margin(T(1e-6)));
  CHECK(r.particles().position[2][2] == Approx(double(top + step / 2 + step)).margin(T(1e-6)));
  // on the next step their bonds are gone, and they are clear of the wall: no panel is loaded
  r.step();
  CHECK(r.bonds() == 0);
  for (T p : r.panel_forces()) CHECK(p == 0);
}

// The field scenes run in double only: a bond's elastic stretch under the water's forces (a few
// N on 1.5e8 N/m per point: 3e-8 m) is below the float ulp of a coordinate of 8 m (1e-6 m), so
// in float the blocks cannot feel their bonds (tried: the field shakes itself apart). The
// kernels themselves are tested in float and double in their own modules.
TEST_CASE("without the structure the field drifts at the drift speed and no panel is loaded", "[rubble][drift]") {
  using T = double;
  RunOptions<T> opt;
  opt.drift_speed = T(0.25);
  opt.structure = false;
  Rubble<T> r(make_field(tiny_spec<T>()), material<T>(), opt);
  const T y0 = r.particles().position[0][1];
  T panel_max = 0;
  while (r.time() < T(1.0)) { // the front would reach the wall after 0.2 s
    r.step();
    for (T p : r.panel_forces()) panel_max = std::max(panel_max, std::abs(p));
  }
  CHECK(panel_max == T(0));
  T vsum = 0, vx = 0;
  int n = 0;
  for (std::size_t q = 0; q < r.particles().size(); ++q)
    if (r.particles().blocked[q] == 0) {
      vsum += r.ground_velocity(q)[1];
      vx = std::max(vx, std::abs(r.ground_velocity(q)[0]));
      ++n;
    }
  REQUIRE(n > 10);
  CHECK(vsum / T(n) == Approx(0.25).epsilon(0.01));
  CHECK(vx < T(0.01));
  // the scene runs in the drifting frame: a driven block stays put, the lighthouse comes at -V
  CHECK(r.particles().position[0][1] == y0);
  CHECK(r.structure_y() == Approx(double(-T(0.25) * r.time())).epsilon(1e-5));
  CHECK(r.bonds() == r.initial_bonds()); // nothing broke
  // the same field with the structure does load the panels (so the zero above means something)
  opt.structure = true;
  Rubble<T> s(make_field(tiny_spec<T>()), material<T>(), opt);
  T p5 = 0;
  while (s.time() < T(0.6)) {
    s.step();
    p5 = std::max(p5, s.panel_forces()[4]);
  }
  CHECK(p5 > T(1e3));
}

TEST_CASE("same seed, same result - 1 and 2 threads alike", "[rubble][determinism]") {
  using T = double; // see the drift test
  const auto run = [](int threads, unsigned long long seed) {
    scene::set_threads(threads);
    const auto saved = scene::parallel_threshold;
    scene::parallel_threshold = 8;
    RunOptions<T> opt;
    opt.scatter = T(0.3);
    opt.seed = seed;
    Rubble<T> r(make_field(tiny_spec<T>()), material<T>(), opt);
    std::vector<T> history;
    while (r.time() < T(0.6)) {
      r.step();
      for (T p : r.panel_forces()) history.push_back(p);
    }
    scene::parallel_threshold = saved;
    return std::make_pair(r.particles().position, history);
  };
  const auto a = run(1, 7), b = run(2, 7), c = run(2, 8);
  CHECK(a.first == b.first); // bit for bit
  CHECK(a.second == b.second);
  CHECK(a.second != c.second); // the seed does reach the strengths
  T peak = 0;
  for (T p : a.second) peak = std::max(peak, p);
  CHECK(peak > T(0));
}

TEMPLATE_TEST_CASE("a bond that ends joins the contact list: pushed back together, the blocks repel by Hertz",
                   "[rubble][bond][contact]", float, double) {
  using T = TestType;
  const T b = T(0.5), v = T(5e-3); // [m/s]: delta^F = 0.46 mm in about 0.1 s
  const auto m = material<T>();
  RunOptions<T> opt;
  opt.structure = false;
  opt.drift_speed = T(0);
  Rubble<T> r(blocks_field<T>({cube<T>(Vec3<T>(-b / 2, T(0), T(0)), b), cube<T>(Vec3<T>(b / 2, T(0), T(0)), b)}, b), m, opt);
  REQUIRE(r.bonds() == 1);
  CHECK(r.contacts() == 0); // a bonded pair is no contact candidate
  auto& p = r.particles();
  p.prescribe(0, Vec3<T>::Zero());
  p.prescribe(1, Vec3<T>(v, T(0), T(0)));
  std::size_t contacts_while_bonded = 0;
  while (r.bonds() > 0 && r.time() < T(1)) {
    r.step();
    if (r.bonds() > 0) contacts_while_bonded = std::max(contacts_while_bonded, r.contacts());
  }
  REQUIRE(r.bonds() == 0);
  CHECK(contacts_while_bonded == 0);
  // on the step the bond ended the pair joined the list (the blocks moved 0.5 mm, far less than
  // the search margin, so no search was due: the bond's end alone put it there)
  CHECK(r.contacts() == 1);
  // pushed back until the contact spheres (radius b/2 each) overlap by 0.1 mm, then held still
  p.prescribe(1, Vec3<T>(-v, T(0), T(0)));
  const auto overlap = [&] { return p.radius[0] + p.radius[1] - (p.position[1] - p.position[0]).norm(); };
  while (overlap() < T(1e-4) && r.time() < T(2)) r.step();
  REQUIRE(overlap() >= T(1e-4));
  p.prescribe(1, Vec3<T>::Zero());
  const T delta = overlap();
  r.step(); // at rest: no dashpot, no friction, the Hertz force alone
  const T R = p.radius[0] * p.radius[1] / (p.radius[0] + p.radius[1]);
  const T F = m.block_block().response(delta, R).force;
  REQUIRE(F > T(0));
  // block 0 is pushed away (-x) by F, block 1 the other way; held blocks feel no water. The
  // overlap is a difference of positions near 0.25 m: a few of their ulps, relative to 0.1 mm,
  // times 3/2 for delta^(3/2), bound the difference
  const T tol = T(1.5) * T(4) * test::eps<T> * b / delta + T(8) * test::eps<T>;
  CHECK(p.force[0][0] == Approx(-F).epsilon(tol));
  CHECK(p.force[1][0] == Approx(F).epsilon(tol));
  CHECK(std::abs(p.force[0][1]) <= tol * F);
  CHECK(std::abs(p.force[0][2]) <= tol * F);
}

TEMPLATE_TEST_CASE("a bond on its rise pulls with k A delta, the sum of its four points' law.update() tractions",
                   "[rubble][bond]", float, double) {
  using T = TestType;
  const T b = T(0.5);
  const auto m = material<T>();
  RunOptions<T> opt;
  opt.structure = false;
  opt.drift_speed = T(0);
  const auto make = [&] {
    Rubble<T> r(blocks_field<T>({cube<T>(Vec3<T>(-b / 2, T(0), T(0)), b), cube<T>(Vec3<T>(b / 2, T(0), T(0)), b)}, b), m, opt);
    r.particles().prescribe(0, Vec3<T>::Zero());
    r.particles().prescribe(1, Vec3<T>::Zero());
    return r;
  };
  const Rubble<T> probe = make();
  const auto& law = probe.law(0);
  const T A = probe.field().faces.front().area, end = law.curve().rise_end();
  // separations of powers of 2, about a third of the rise: the block's position 0.25 + delta and
  // the point separations are then exact, and so is the bond frame (the blocks do not turn)
  const T dn = std::exp2(std::floor(std::log2(end * law.delta_I_F() / T(3))));
  const T ds = std::exp2(std::floor(std::log2(end * law.delta_II_F() / T(3))));
  for (const Vec3<T>& delta : {Vec3<T>(dn, T(0), T(0)), Vec3<T>(T(0), ds, T(0)), Vec3<T>(T(0), T(0), ds),
                               Vec3<T>(-dn, T(0), T(0)), Vec3<T>(dn, ds, -ds), Vec3<T>(-dn, -ds, ds)}) {
    INFO("block 1 moved by " << delta.transpose());
    Rubble<T> r = make();
    r.particles().position[1] += delta;
    r.step(); // the blocks are held: they feel the bond alone and stay put
    // every point has separation delta: in the bond frame (normal x, tangents the other two) the
    // law's traction, the same for the 4 points; each carries A/4 of it, block 0 the sum
    const auto t = law.update(CohesiveState<T>{}, Vec3<T>(delta[1], delta[2], delta[0]));
    REQUIRE(t.status == Status::ok);
    REQUIRE(t.lambda <= end);
    const Vec3<T> expected = A * Vec3<T>(t.traction[2], t.traction[0], t.traction[1]);
    // a held block feels no water: its force is the bond's alone. The 4 equal point forces
    // (A/4) t sum exactly (times 4, a power of 2), and A/4 is exact: equal to rounding
    const Vec3<T> bond = r.particles().force[0];
    for (int c = 0; c < 3; ++c) CHECK(bond[c] == Approx(expected[c]).epsilon(4 * test::eps<T>).margin(1e-30));
    // the stiffnesses the law states: k_N = E_N (opening), (1 + STFSF) E_N (closing), k_T = E_T
    // in pure modes (the mixed-mode lengths are the pure ones there to a few roundings)
    const bool pure_normal = delta[1] == T(0) && delta[2] == T(0), pure_shear = delta[0] == T(0);
    if (pure_normal) {
      const T k = delta[0] > T(0) ? law.normal_stiffness() : law.compression_stiffness();
      CHECK(bond[0] == Approx(k * A * delta[0]).epsilon(16 * test::eps<T>));
    }
    if (pure_shear) {
      CHECK(bond[1] == Approx(law.shear_stiffness() * A * delta[1]).epsilon(16 * test::eps<T>).margin(1e-30));
      CHECK(bond[2] == Approx(law.shear_stiffness() * A * delta[2]).epsilon(16 * test::eps<T>).margin(1e-30));
    }
    // block 1 feels the opposite
    CHECK(r.particles().force[1] == -bond);
  }
}

TEMPLATE_TEST_CASE("a bond's 4 points at once give the forces and moments of the point-by-point path", "[rubble][bond]",
                   float, double) {
  // on the rise, then damaged beyond it (point by point in both runs), then back inside lambda_max
  using T = TestType;
  const T b = T(0.5);
  const auto m = material<T>();
  // with the work book on, every bond takes the point-by-point path (it needs each point's
  // force); without it, a bond on its rise takes the 4 lanes at once. Block 1 moved and turned
  // a little, so that the 4 points have different separations (bending and torsion)
  test::Uniform u(3);
  for (int c = 0; c < 6; ++c) {
    std::array<Rubble<T>*, 2> runs{};
    std::vector<std::unique_ptr<Rubble<T>>> keep;
    const Vec3<double> dir(u(-1, 1), u(-1, 1), u(-1, 1)), axis = Vec3<double>(u(-1, 1), u(-1, 1), u(-1, 1)).normalized();
    for (const bool book : {false, true}) {
      RunOptions<T> opt;
      opt.structure = false;
      opt.drift_speed = T(0);
      opt.work_book = book;
      keep.push_back(std::make_unique<Rubble<T>>(
          blocks_field<T>({cube<T>(Vec3<T>(-b / 2, T(0), T(0)), b), cube<T>(Vec3<T>(b / 2, T(0), T(0)), b)}, b), m, opt));
      runs[book] = keep.back().get();
    }
    const auto& law = runs[0]->law(0);
    const T reach = law.curve().rise_end() * std::min(law.delta_I_F(), law.delta_II_F()) / T(8); // [m]: every point well on the rise
    for (Rubble<T>* r : runs) {
      r->particles().prescribe(0, Vec3<T>::Zero());
      r->particles().prescribe(1, Vec3<T>::Zero());
    }
    // block 1 at `scale` times the reach from its place, turned by as much
    const auto pose = [&](T scale, bool lanes_expected, const char* what) {
      INFO("case " << c << ", " << what);
      for (Rubble<T>* r : runs) {
        auto& p = r->particles();
        p.position[1] = Vec3<T>(b / 2, T(0), T(0)) + scale * reach * dir.cast<T>();
        p.orientation[1] = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(T(scale * reach / b), axis.cast<T>()));
        r->step();
      }
      REQUIRE(runs[0]->bond_list().state[0].lanes == lanes_expected);
      REQUIRE(!runs[1]->bond_list().state[0].lanes);
      const auto& lanes = runs[0]->particles();
      const auto& points = runs[1]->particles();
      // the same operations in the same order: bit for bit in double. In float the lanes' dot
      // products are summed (x + y) + z where Eigen's Vector3f sums x + (y + z): a few roundings
      // of the largest point force (below k A/4 times the largest point separation), the moments
      // their arms (b/2) times that
      const T F = std::max(law.normal_stiffness(), law.shear_stiffness()) * runs[0]->field().faces.front().area * T(2) *
                  scale * reach;
      for (std::size_t q = 0; q < 2; ++q) {
        if constexpr (std::is_same_v<T, double>) {
          CHECK(lanes.force[q] == points.force[q]);
          CHECK(lanes.torque[q] == points.torque[q]);
        }
        CHECK((lanes.force[q] - points.force[q]).cwiseAbs().maxCoeff() <= T(8) * test::eps<T> * F);
        CHECK((lanes.torque[q] - points.torque[q]).cwiseAbs().maxCoeff() <= T(8) * test::eps<T> * F * b);
      }
      for (std::size_t k = 0; k < 4; ++k) {
        const T a = runs[0]->bond_list().state[0].point[k].lambda_max, e = runs[1]->bond_list().state[0].point[k].lambda_max;
        CHECK(a > T(0));
        CHECK(a == Approx(e).epsilon(8 * test::eps<T>));
      }
    };
    pose(T(1), true, "on the rise");
    pose(T(24), false, "damaged beyond the rise"); // lambda about 3 rise_end
    pose(T(12), true, "back inside lambda_max");
    int damaged = 0; // so the lanes took secants, not only the rise
    for (std::size_t k = 0; k < 4; ++k) damaged += runs[0]->bond_list().state[0].point[k].lambda_max > law.curve().rise_end();
    CHECK(damaged >= 2);
  }
}

TEMPLATE_TEST_CASE("the bonds side by side in lanes give the bond-by-bond pass's forces, torques and states bit for bit",
                   "[rubble][bond][lanes]", float, double) {
  // a 4 x 3 x 2 stack of cubes, its top layer shifted (so that a vertical face's centre lies off
  // both blocks' axes: every term of R mid counts), bonds with their own strengths (scatter:
  // every lane its own law), each block moved and turned its own way; the same poses with the
  // lane pass and without
  using T = TestType;
  constexpr int W = Rubble<T>::lane_width;
  const T b = T(0.5);
  std::vector<Block<T>> blocks;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x)
        blocks.push_back(cube<T>(Vec3<T>((T(x) + T(z) / T(3)) * b, (T(y) + T(z) / T(5)) * b, T(z) * b), b));
  std::array<std::unique_ptr<Rubble<T>>, 2> runs;
  for (const bool lanes : {true, false}) {
    RunOptions<T> opt;
    opt.structure = false;
    opt.drift_speed = T(0);
    opt.scatter = T(0.3);
    opt.bond_lanes = lanes;
    runs[lanes ? 0 : 1] = std::make_unique<Rubble<T>>(blocks_field<T>(blocks, T(2) * b), material<T>(), opt);
  }
  Rubble<T>& with = *runs[0];
  Rubble<T>& without = *runs[1];
  const int bonds = int(with.bonds());
  REQUIRE(bonds > 46); // 17 lateral faces a layer, and each top block over up to 4 below
  const std::size_t n = blocks.size();
  for (auto& r : runs)
    for (std::size_t q = 0; q < n; ++q) r->particles().prescribe(q, Vec3<T>::Zero());
  const auto& law = with.law(0);
  const T reach = law.curve().rise_end() * std::min(law.delta_I_F(), law.delta_II_F()) / T(8); // [m]
  test::Uniform u(11);
  std::vector<Vec3<T>> dir(n), axis(n);
  for (std::size_t q = 0; q < n; ++q) {
    dir[q] = Vec3<double>(u(-1, 1), u(-1, 1), u(-1, 1)).cast<T>();
    axis[q] = Vec3<double>(u(-1, 1), u(-1, 1), u(-1, 1)).normalized().cast<T>();
  }
  // every block at `scale` times the reach from its place (plus `push` along x per column, to
  // close the vertical faces), turned by as much; then one step of both runs, compared
  const auto pose = [&](T scale, T push, const char* what, bool lanes_expected) {
    INFO(what);
    for (auto& r : runs) {
      auto& p = r->particles();
      for (std::size_t q = 0; q < n; ++q) {
        p.position[q] = blocks[q].centre + scale * reach * dir[q] - Vec3<T>(push * reach * T(q % 4), T(0), T(0));
        p.orientation[q] = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(scale * reach / b, axis[q]));
      }
      r->step();
    }
    REQUIRE(with.bonds() == without.bonds());
    std::array<int, W> slots{};
    int across = 0;
    for (std::size_t k = 0; k < with.bonds(); ++k) {
      const BondState<T>& a = with.bond_list().state[k];
      const BondState<T>& e = without.bond_list().state[k];
      REQUIRE(with.bond_list().pair[k].i == without.bond_list().pair[k].i);
      REQUIRE(with.bond_list().pair[k].j == without.bond_list().pair[k].j);
      REQUIRE(!e.across);
      if (a.across) {
        ++slots[k % W];
        ++across;
      }
      for (std::size_t q = 0; q < 4; ++q) {
        CHECK(a.point[q].lambda_max == e.point[q].lambda_max);
        CHECK(a.point[q].failed == e.point[q].failed);
        CHECK(a.closure[q] == e.closure[q]);
        CHECK(a.secant[q] == e.secant[q]);
      }
    }
    for (std::size_t q = 0; q < n; ++q) {
      CHECK(with.particles().force[q] == without.particles().force[q]);
      CHECK(with.particles().torque[q] == without.particles().torque[q]);
    }
    CHECK(with.bond_dissipation() == without.bond_dissipation());
    CHECK(with.crushing_dissipation() == without.crushing_dissipation());
    if (lanes_expected) // every lane of a group computed some bond
      for (int l = 0; l < W; ++l) CHECK(slots[std::size_t(l)] > 0);
    return across;
  };
  // at the built pose a point whose separation is exactly 0 (lambda 0/0) leaves its bond to the
  // bond-by-bond pass; the shifted layer's centres round, so some separations are not 0
  CHECK(pose(T(0), T(0), "at rest: separations 0 or of rounding size", false) < bonds);
  CHECK(pose(T(1e-3), T(0), "a sheet at rest: tiny separations on the rise", true) > bonds / 2);
  CHECK(pose(T(1), T(0), "loaded on the rise", true) == bonds);
  const int softening = pose(T(24), T(0), "softening: damaged beyond the rise, those bond by bond", false);
  CHECK(softening < bonds);
  CHECK(pose(T(12), T(0), "unloaded inside lambda_max: the lanes take the secants", true) > softening);
  CHECK(pose(T(1), T(2000), "closed past the crushing cap: those bond by bond", false) < bonds);
  const std::size_t before = with.bonds();
  pose(T(400), T(0), "failing: points fail, bonds end", false);
  CHECK(with.bonds() < before);
  pose(T(1), T(0), "after failures: the bonds left", false);
}
