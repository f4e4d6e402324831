// The beam bond of seed 002 eq 5: closed-form accumulation under constant relative motion, the
// break criteria, frame rotation, reversibility, bad input.
#include "support.hpp"

#include <icefrac/bond/beam.hpp>

#include <numbers>
#include <random>
#include <string>

using namespace icefrac;
using icefrac::test::eps;

namespace {
// a 1.5 mm bond of ice-like moduli over a 3 mm beam
template <class T> BeamBond<T> beam(T sigma_c = T(2e6), T tau_c = T(1e6)) {
  return BeamBond<T>::from_moduli(T(1.5e-3), T(3e-3), T(1.8e9), T(1.17e9), sigma_c, tau_c);
}
} // namespace

TEMPLATE_TEST_CASE("section properties: A = pi r^2, J = pi r^4 / 2, S = modulus / length", "[bond][beam]", float, double) {
  using T = TestType;
  const auto b = beam<T>();
  const double r = 1.5e-3, pi = std::numbers::pi;
  CHECK(b.area() == Approx(pi * r * r).epsilon(4 * eps<T>));
  CHECK(b.polar_moment() == Approx(pi * r * r * r * r / 2).epsilon(8 * eps<T>));
  CHECK(b.bending_inertia() == Approx(pi * r * r * r * r / 4).epsilon(8 * eps<T>));
  CHECK(b.normal_stiffness() == Approx(1.8e9 / 3e-3).epsilon(4 * eps<T>));
  CHECK(b.shear_stiffness() == Approx(1.17e9 / 3e-3).epsilon(4 * eps<T>));
}

TEMPLATE_TEST_CASE("seed 002 eq 5 under constant relative motion, one component at a time", "[bond][beam]", float, double) {
  using T = TestType;
  const auto b = beam<T>(std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity());
  const Vec3<T> n(T(0), T(0), T(1)), zero = Vec3<T>::Zero();
  const T dt = T(1e-6);
  const int steps = 100;
  const T t = T(steps) * dt;
  // each increment is exact up to one rounding; 100 sums of equal terms: ~ steps eps relative
  const T tol = T(2 * steps) * eps<T>;
  const double A = double(b.area()), J = double(b.polar_moment()), Sn = double(b.normal_stiffness()),
               St = double(b.shear_stiffness()), r = 1.5e-3;
  {
    // separation at v_n: Fn = -v_n Sn A t (the bond pulls particle 2 back), sigma_max = Sn v_n t
    BeamState<T> s;
    const Vec3<T> v(T(0), T(0), T(0.01));
    for (int i = 0; i < steps; ++i) s = b.update(s, n, v, zero, dt).state;
    CHECK(s.normal_force == Approx(-0.01 * Sn * A * double(t)).epsilon(tol));
    CHECK(b.max_normal_stress(s) == Approx(Sn * 0.01 * double(t)).epsilon(tol));
    CHECK(s.shear_force.norm() == 0);
    CHECK(b.max_shear_stress(s) == 0);
  }
  {
    // sliding at v_t: Ft = -v_t St A t, tau_max = St |v_t| t
    BeamState<T> s;
    const Vec3<T> v(T(0.01), T(-0.02), T(0));
    for (int i = 0; i < steps; ++i) s = b.update(s, n, v, zero, dt).state;
    CHECK((s.shear_force + v * T(St * A * double(t))).norm() <= tol * s.shear_force.norm());
    CHECK(b.max_shear_stress(s) == Approx(St * double(v.norm()) * double(t)).epsilon(tol));
    CHECK(s.normal_force == 0);
  }
  {
    // twist at w_n: Mn = -w_n St J t, tau_max = |Mn| r / J = St r w_n t
    BeamState<T> s;
    const Vec3<T> w(T(0), T(0), T(2));
    for (int i = 0; i < steps; ++i) s = b.update(s, n, zero, w, dt).state;
    CHECK(s.twisting_moment == Approx(-2 * St * J * double(t)).epsilon(tol));
    CHECK(b.max_shear_stress(s) == Approx(St * r * 2 * double(t)).epsilon(tol));
  }
  {
    // bending at w_t: Mt = -w_t Sn (J/2) t, sigma_max = |Mt| r / (J/2) = Sn r |w_t| t
    BeamState<T> s;
    const Vec3<T> w(T(3), T(0), T(0));
    for (int i = 0; i < steps; ++i) s = b.update(s, n, zero, w, dt).state;
    CHECK(s.bending_moment.x() == Approx(-3 * Sn * (J / 2) * double(t)).epsilon(tol));
    CHECK(b.max_normal_stress(s) == Approx(Sn * r * 3 * double(t)).epsilon(tol));
    // bending compresses one side: the criterion takes the tensile fibre, so it is positive either way
    BeamState<T> s2;
    for (int i = 0; i < steps; ++i) s2 = b.update(s2, n, zero, -w, dt).state;
    CHECK(b.max_normal_stress(s2) == Approx(b.max_normal_stress(s)).epsilon(tol));
  }
}

TEMPLATE_TEST_CASE("break criteria: tension plus bending, shear plus twisting, never pure compression", "[bond][beam]",
                   float, double) {
  using T = TestType;
  const T sigma_c = T(2e6), tau_c = T(1e6);
  const auto b = beam<T>(sigma_c, tau_c);
  const Vec3<T> n(T(1), T(0), T(0)), zero = Vec3<T>::Zero();
  const T dt = T(1e-6), vn = T(0.01);
  // pure tension: sigma_max = Sn vn k dt after k steps; breaks at the first k with Sn vn k dt > sigma_c
  const int expected = int(std::floor(double(sigma_c) / (double(b.normal_stiffness()) * double(vn) * double(dt)))) + 1;
  BeamState<T> s;
  int k = 0;
  for (; k < 10 * expected; ++k) {
    const auto r = b.update(s, n, Vec3<T>(vn, T(0), T(0)), zero, dt);
    s = r.state;
    if (r.broken) break;
  }
  CHECK(std::abs(k + 1 - expected) <= 1); // rounding of the running sum may move the crossing by a step
  // tension and bending add: a load below sigma_c in each alone breaks the bond together
  BeamState<T> c;
  c.normal_force = -T(0.6) * sigma_c * b.area();                                        // 0.6 sigma_c of tension
  c.bending_moment = Vec3<T>(T(0), T(0.6) * sigma_c * b.bending_inertia() / b.radius(), T(0)); // 0.6 of bending
  auto r = b.update(c, n, zero, zero, dt);
  CHECK(r.sigma_max == Approx(1.2 * double(sigma_c)).epsilon(8 * eps<T>));
  CHECK(r.broken);
  // shear and twist add likewise
  BeamState<T> q;
  q.shear_force = Vec3<T>(T(0), T(0), T(0.6) * tau_c * b.area());
  q.twisting_moment = T(0.6) * tau_c * b.polar_moment() / b.radius();
  r = b.update(q, n, zero, zero, dt);
  CHECK(r.tau_max == Approx(1.2 * double(tau_c)).epsilon(8 * eps<T>));
  CHECK(r.broken);
  // each at 0.6 alone: intact
  q.twisting_moment = 0;
  CHECK_FALSE(b.update(q, n, zero, zero, dt).broken);
  // compression never breaks in tension: sigma_max < 0
  BeamState<T> p;
  p.normal_force = T(100) * sigma_c * b.area();
  r = b.update(p, n, zero, zero, dt);
  CHECK(r.sigma_max < 0);
  CHECK_FALSE(r.broken);
}

TEMPLATE_TEST_CASE("incremental and elastic: motion reversed returns the loads to zero", "[bond][beam]", float, double) {
  using T = TestType;
  const auto b = beam<T>(std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity());
  const Vec3<T> n(T(0), T(1), T(0));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::pair<Vec3<T>, Vec3<T>>> moves;
  for (int i = 0; i < 50; ++i)
    moves.emplace_back(Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))) * T(0.01), Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))));
  BeamState<T> s, peak;
  for (const auto& [v, w] : moves) s = b.update(s, n, v, w, T(1e-6)).state;
  peak = s;
  for (auto it = moves.rbegin(); it != moves.rend(); ++it) s = b.update(s, n, -it->first, -it->second, T(1e-6)).state;
  // 100 additions of terms as large as the peak load: ~100 eps of the peak
  CHECK(std::abs(s.normal_force) <= 256 * eps<T> * std::abs(peak.normal_force) + 1e-30);
  CHECK(s.shear_force.norm() <= 256 * eps<T> * peak.shear_force.norm());
  CHECK(std::abs(s.twisting_moment) <= 256 * eps<T> * std::abs(peak.twisting_moment));
  CHECK(s.bending_moment.norm() <= 256 * eps<T> * peak.bending_moment.norm());
}

TEMPLATE_TEST_CASE("a rigid rotation of the pair keeps the tangential loads in the plane and their size", "[bond][beam]",
                   float, double) {
  using T = TestType;
  const auto b = beam<T>(std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity());
  BeamState<T> s;
  s.normal_force = T(-3);
  s.shear_force = Vec3<T>(T(0), T(2), T(0));
  s.bending_moment = Vec3<T>(T(0), T(0), T(1e-3));
  Vec3<T> n(T(1), T(0), T(0));
  const T f = s.shear_force.norm(), m = s.bending_moment.norm();
  // turn the pair by 90 degrees in small steps about z; the relative velocity is a rigid rotation
  // (v = w x d has no stretch) and w is equal on both particles, so the relative w is zero
  const int steps = 900;
  const T dtheta = std::numbers::pi_v<T> / T(2) / T(steps);
  for (int i = 1; i <= steps; ++i) {
    const T a = dtheta * T(i);
    n = Vec3<T>(std::cos(a), std::sin(a), T(0));
    s = b.update(s, n, Vec3<T>::Zero(), Vec3<T>::Zero(), T(1e-6)).state;
    // each step's projection and rescale rounds a few times: the bound grows linearly with the steps
    CHECK(std::abs(s.shear_force.dot(n)) <= 16 * eps<T> * f);
    CHECK(s.shear_force.norm() == Approx(f).epsilon(4 * eps<T> * T(i)));
    CHECK(s.bending_moment.norm() == Approx(m).epsilon(4 * eps<T> * T(i)));
  }
  CHECK(s.normal_force == T(-3));
  // the shear force followed the normal round: it started along +y, n went +x -> +y, so it is now -x
  CHECK(s.shear_force.x() == Approx(-2).epsilon(1e-2));
  // the force on particle 2 is Fn n + Ft
  CHECK((s.force(n) - (s.normal_force * n + s.shear_force)).norm() == 0);
}

TEMPLATE_TEST_CASE("beam: NaN or Inf input keeps the state, bad parameters are named", "[bond][beam]", float, double) {
  using T = TestType;
  const auto b = beam<T>();
  BeamState<T> s;
  s.normal_force = T(-1);
  const Vec3<T> n(T(0), T(0), T(1)), v(T(0), T(0), T(0.01));
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  for (T bad : {nan, inf}) {
    auto r = b.update(s, n, Vec3<T>(bad, T(0), T(0)), Vec3<T>::Zero(), T(1e-6));
    CHECK(r.status == Status::non_finite_input);
    CHECK(r.state.normal_force == s.normal_force);
    CHECK_FALSE(r.broken);
    r = b.update(s, n, v, Vec3<T>(T(0), bad, T(0)), T(1e-6));
    CHECK(r.status == Status::non_finite_input);
    r = b.update(s, n, v, Vec3<T>::Zero(), bad);
    CHECK(r.status == Status::non_finite_input);
    CHECK(r.state.normal_force == s.normal_force);
  }
  // finite but overflowing: a normal force near max over a beam section well below 1 m^2 gives an
  // infinite stress; the step is refused as out of range, not as a bad input, and the state kept
  BeamState<T> huge;
  huge.normal_force = std::numeric_limits<T>::max();
  REQUIRE(b.area() < T(0.5));
  const auto o = b.update(huge, n, Vec3<T>::Zero(), Vec3<T>::Zero(), T(1e-6));
  CHECK(o.status == Status::out_of_range);
  CHECK(o.state.normal_force == huge.normal_force);
  CHECK(o.sigma_max == T(0));
  const auto expect = [](auto make, const std::string& name) {
    try {
      (void)make();
      FAIL("accepted a bad " << name);
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == name);
    }
  };
  expect([] { return BeamBond<T>::make(T(0), T(1), T(1), T(1), T(1)); }, "bond_radius");
  expect([] { return BeamBond<T>::make(T(1e-3), T(-1), T(1), T(1), T(1)); }, "normal_stiffness");
  expect([] { return BeamBond<T>::make(T(1e-3), T(1), std::numeric_limits<T>::quiet_NaN(), T(1), T(1)); },
         "shear_stiffness");
  expect([] { return BeamBond<T>::make(T(1e-3), T(1), T(1), T(0), T(1)); }, "normal_strength");
  expect([] { return BeamBond<T>::make(T(1e-3), T(1), T(1), T(1), std::numeric_limits<T>::quiet_NaN()); },
         "shear_strength");
  expect([] { return BeamBond<T>::from_moduli(T(1e-3), T(0), T(1e9), T(1e9), T(1), T(1)); }, "length");
  // physical ranges (core/range.hpp): finite but absurd values are refused too
  expect([] { return BeamBond<T>::make(T(1e30), T(1), T(1), T(1), T(1)); }, "bond_radius");
  expect([] { return BeamBond<T>::make(T(1e-3), T(1e30), T(1), T(1), T(1)); }, "normal_stiffness");
  expect([] { return BeamBond<T>::from_moduli(T(1e-3), T(1), T(1e20), T(1e9), T(1), T(1)); }, "young");
  CHECK_NOTHROW(BeamBond<T>::make(T(1e-3), T(1), T(1), std::numeric_limits<T>::infinity(), T(1)));
}
