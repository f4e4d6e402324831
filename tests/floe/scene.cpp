// The floe scene on small floes (seconds each): the least-squares strain is exact for affine
// motion (patch test) and sees no rigid rotation; momentum and angular momentum in free flight;
// the momentum balance with the structure's impulse through cuts and contacts; mass conserved
// by cuts; the energy balance within 5 percent of the initial kinetic energy; same seed, same
// result (also on 1 and 2 threads); the Verlet list of contact candidates gives the same run as
// a search every step; the minimum fragment size and the size effect bound the cuts.
// The scene runs in double (as the driver does); the geometry tests cover float too.
#include "support.hpp"

#include <floe/floe.hpp>

#include <cmath>
#include <vector>

using namespace icefrac;
using namespace icefrac::floe;
using T = double;

namespace {
Params<T> small_floe() {
  Params<T> p;
  p.radius = 1.5;
  p.element_size = 0.3;
  p.speed = 0.6; // a small floe needs more speed to fragment
  p.duration = 0.02;
  p.seed = 7;
  return p;
}
struct Trace {
  std::vector<double> force;
  int cuts = 0, fragments = 0;
  std::size_t elements = 0;
  double energy_error_max = 0;
};
Trace run(Floe<T>& f, long steps) {
  Trace t;
  for (long s = 0; s < steps && f.time() < f.params().duration; ++s) {
    f.step();
    t.force.push_back(f.structure_force());
    t.energy_error_max = std::max(t.energy_error_max, double(f.energy_error()));
  }
  t.cuts = f.cuts();
  t.fragments = f.fragments();
  t.elements = f.size();
  return t;
}
} // namespace

TEST_CASE("floe: the fitted deformation is exact for affine motion and frame indifferent", "[floe]") {
  Floe<T> f(small_floe());
  Mat2<T> H;
  H << 1.0 + 2e-3, -4e-4, 7e-4, 1.0 - 1e-3; // stretch and shear
  const T a = 0.3;                            // and a finite rotation on top
  Mat2<T> Q;
  Q << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const Vec2<T> c(0.4, -0.2);
  f.place([&](const Vec2<T>& X) { return Vec2<T>(c + Q * H * X); });
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Mat2<T> F = f.fitted_deformation(k);
    // least squares reproduce a linear field to rounding (positions of order 5 m)
    CHECK((F - Q * H).cwiseAbs().maxCoeff() <= 1e3 * std::numeric_limits<T>::epsilon());
  }
  // the residual springs see nothing of an affine motion
  CHECK(f.residual_energy() <= 1e-18 * f.initial_energy());
  // Green strain of Q H is that of H alone: a rotation strains nothing
  const Mat2<T> F = f.fitted_deformation(0);
  const Mat2<T> E = (F.transpose() * F - Mat2<T>::Identity()) / 2;
  const Mat2<T> E0 = (H.transpose() * H - Mat2<T>::Identity()) / 2;
  CHECK((E - E0).cwiseAbs().maxCoeff() <= 1e3 * std::numeric_limits<T>::epsilon());
}

TEST_CASE("floe: free flight conserves momentum and angular momentum", "[floe]") {
  Params<T> p = small_floe();
  p.gap = 5; // far from the structure
  Floe<T> f(p);
  // a translation, a spin and a random vibration: internal forces act, the totals must not move
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1e-3);
  f.set_velocities([&](const Vec2<T>& x) { return Vec2<T>(0.6 - 0.05 * x[1] + n(rng), 0.05 * (x[0] + 6.5) + n(rng)); });
  const Vec2<T> P0 = f.momentum();
  const T L0 = f.angular_momentum();
  run(f, 400);
  CHECK(f.structure_force() == 0.0);
  const T scale = f.total_mass() * 0.6;
  // sums of pairwise-cancelling forces: rounding only, growing with the step count
  CHECK((f.momentum() - P0).norm() <= 1e-11 * scale);
  // angular momentum of the half-step velocities drifts at O(dt^2) in the leapfrog; spin is small
  CHECK(std::abs(f.angular_momentum() - L0) <= 1e-6 * std::abs(L0) + 1e-9 * scale);
  CHECK(f.energy_error() < 1e-3); // elastic vibration, nothing dissipates (contact damping idle)
}

TEST_CASE("floe: impact with fragmentation keeps mass, momentum balance and energy balance", "[floe]") {
  Floe<T> f(small_floe());
  const T m0 = f.total_mass();
  const Vec2<T> P0 = f.momentum();
  const Trace t = run(f, 100000);
  INFO("cuts " << t.cuts << ", fragments " << t.fragments << ", energy error max " << t.energy_error_max);
  REQUIRE(t.cuts > 0); // the test is about fragmentation: it must happen
  // cuts share the mass exactly (masses from areas, the second as the remainder)
  CHECK(f.total_mass() == Approx(m0).epsilon(64 * std::numeric_limits<T>::epsilon() * double(t.elements)));
  // the floe's momentum changes only by the structure's impulse: cuts, contacts between pieces
  // and the continuum forces are all internal
  const Vec2<T> dP = f.momentum() - P0;
  CHECK((dP - f.structure_impulse()).norm() <= 1e-9 * P0.norm());
  CHECK(f.structure_impulse()[0] < -0.05 * P0.norm()); // the structure really pushed back
  // kinetic + elastic + dissipated = initial kinetic energy, within 5 percent
  CHECK(t.energy_error_max < 0.05);
  // every dissipation is non-negative
  const auto& e = f.energies();
  CHECK(e.plastic >= -1e-9 * f.initial_energy());
  CHECK(e.friction >= 0);
  CHECK(e.damping >= 0);
  CHECK(e.fracture >= -1e-3 * f.initial_energy());
  CHECK(f.material_failures() == 0);
}

TEST_CASE("floe: same seed, same result - threads do not change it", "[floe]") {
  Params<T> p = small_floe();
  p.duration = 0.012;
  Floe<T> a(p), b(p);
  const Trace ta = run(a, 100000), tb = run(b, 100000);
  CHECK(ta.force == tb.force); // bit for bit
  CHECK(ta.cuts == tb.cuts);
  CHECK(ta.fragments == tb.fragments);
  // the parallel loops write per element and sum in a fixed order
  const auto threshold = scene::parallel_threshold;
  scene::parallel_threshold = 1;
  scene::set_threads(2);
  Floe<T> c(p);
  const Trace tc = run(c, 100000);
  scene::parallel_threshold = threshold;
  CHECK(tc.force == ta.force);
  // another seed is another floe
  p.seed = 8;
  Floe<T> d(p);
  const Trace td = run(d, 100000);
  CHECK(td.force != ta.force);
}

TEST_CASE("floe: the Verlet list finds the contacts a search every step finds", "[floe]") {
  // A left-out pair is farther apart than its bounding circles while no element has moved or
  // grown by half the skin, so the contacts, and the run, are the same bits as with a search
  // every step (skin 0), also for a skin as wide as the elements; cuts and rigid pieces
  // included, against the face and against the pier.
  for (const Structure structure : {Structure::wall, Structure::pier}) {
    Params<T> p = small_floe();
    p.structure = structure;
    p.duration = 0.015;
    p.contact_skin = 0;
    Floe<T> every(p);
    p.contact_skin = 0.1;
    Floe<T> verlet(p);
    p.contact_skin = 1;
    Floe<T> wide(p);
    const Trace te = run(every, 100000), tv = run(verlet, 100000), tw = run(wide, 100000);
    INFO("structure " << int(structure) << ", cuts " << tv.cuts << ", searches " << verlet.searches() << " in " << verlet.steps() << " steps");
    REQUIRE(tv.cuts > 0); // pieces that meet each other are part of the test
    CHECK(every.searches() == every.steps());
    CHECK(verlet.searches() < verlet.steps() / 4);
    CHECK(tv.force == te.force); // bit for bit
    CHECK(tw.force == te.force);
    CHECK(verlet.energies().friction == every.energies().friction); // friction between pieces too
    CHECK(wide.energies().damping == every.energies().damping);
    CHECK(tv.fragments == te.fragments);
  }
}

TEST_CASE("floe: the minimum fragment size and the size effect bound the cuts", "[floe]") {
  Params<T> p = small_floe();
  p.duration = 0.015;
  {
    Params<T> q = p;
    q.min_fragment = 10 * q.element_size; // every element is below it: nothing may split
    Floe<T> f(q);
    const Trace t = run(f, 100000);
    CHECK(t.cuts == 0);
    CHECK(t.fragments == 1);
  }
  Floe<T> f(p);
  const Trace t = run(f, 100000);
  REQUIRE(t.cuts > 0);
  // a piece comes from an element of size >= d_min and keeps >= 5 % of its area
  for (const auto& e : f.elements()) CHECK(e.size() >= std::sqrt(0.05) * p.min_fragment * (1 - 1e-9));
  // a stronger size effect (sigma_T grows faster as pieces shrink) never cuts more
  Params<T> q = p;
  q.strength_exponent = 2.0;
  Floe<T> g(q);
  const Trace tg = run(g, 100000);
  CHECK(tg.cuts <= t.cuts);
}

TEST_CASE("floe: plane strain and the pier run and stay balanced", "[floe]") {
  Params<T> p = small_floe();
  p.duration = 0.01;
  p.plane_stress = false;
  Floe<T> f(p);
  const Trace t = run(f, 100000);
  CHECK(t.energy_error_max < 0.05);
  p.plane_stress = true;
  p.structure = Structure::pier;
  p.pier_radius = 0.3;
  Floe<T> g(p);
  const Trace tg = run(g, 100000);
  CHECK(*std::max_element(tg.force.begin(), tg.force.end()) > 0);
  CHECK(tg.energy_error_max < 0.05);
  Params<T> bad = small_floe();
  bad.dt_safety = 2;
  CHECK_THROWS_AS(Floe<T>(bad), ParameterError);
}
