// Coulomb friction with an elastic tangential spring: stick by hand, steady sliding by hand,
// the bound |F_t| <= mu F_n and non-negative dissipation on random load paths (2D and 3D),
// the exact energy balance of the scheme, release when F_n drops, the frame projection,
// extremes (v = 0, 1e6 m/s, NaN) and bad parameters.
#include "support.hpp"

#include <icefrac/contact/coulomb.hpp>

using namespace icefrac;
using icefrac::test::eps;

static_assert(TangentialModel<CoulombFriction<double>>);
static_assert(TangentialModel<CoulombFriction<float, ConstantFriction<float>>>);
static_assert(TangentialModel<NoFriction<double>>);

namespace {
template <class T> CoulombFriction<T> ice_ice() {
  return CoulombFriction<T>::make(FrictionDecay<T>::make(friction_sets::ice_ice_set1<T>), T(0.5));
}
} // namespace

TEMPLATE_TEST_CASE("stick: the spring force by hand", "[coulomb]", float, double) {
  using T = TestType;
  const auto c = ice_ice<T>();
  // k_n = 2e6 N/m, ratio 0.5: k_t = 1e6 N/m; v_t = (1e-3, 0, 0) m/s for 1e-3 s: u = 1e-6 m,
  // F = -1 N, far below mu F_n = 0.56 * 100 N
  const auto r = c.update(TangentialSpring<T, 3>{}, Vec3<T>(T(1e-3), 0, 0), T(100), T(2e6), T(1e-3));
  CHECK(r.status == Status::ok);
  CHECK_FALSE(r.sliding);
  CHECK(r.force.x() == Approx(T(-1)).epsilon(8 * eps<T>));
  CHECK(r.force.y() == T(0));
  CHECK(r.spring.displacement.x() == Approx(T(1e-6)).epsilon(8 * eps<T>));
  CHECK(r.dissipated == T(0));
  CHECK(r.stored == Approx(T(0.5e-6)).epsilon(16 * eps<T>)); // 1/2 k u^2
}

TEMPLATE_TEST_CASE("steady sliding: |F_t| = mu(v) F_n and the dissipation per step by hand", "[coulomb]", float, double) {
  using T = TestType;
  const auto c = ice_ice<T>();
  const T Fn = T(1000), kn = T(2e6), kt = T(1e6), dt = T(1e-4);
  const TangentVector<T, 2> v(T(0.3), T(-0.4)); // |v| = 0.5 m/s
  const T mu = c.law().mu(T(0.5));
  TangentialSpring<T, 2> s{};
  TangentialResult<T, 2> r;
  int steps_to_slip = 0;
  for (int k = 0; k < 200; ++k) {
    r = c.update(s, v, Fn, kn, dt);
    if (!r.sliding) ++steps_to_slip;
    s = r.spring;
  }
  // it sticks while k_t |v| t < mu F_n, i.e. for about mu F_n / (k_t |v| dt) steps
  CHECK(std::abs(steps_to_slip - int(mu * Fn / (kt * T(0.5) * dt))) <= 1);
  REQUIRE(r.sliding);
  CHECK(r.force.norm() == Approx(mu * Fn).epsilon(16 * eps<T>));
  CHECK(r.force.dot(v) / (r.force.norm() * v.norm()) == Approx(T(-1)).epsilon(16 * eps<T>)); // opposes sliding
  // steady sliding: the force stays mu F_n against the motion, the work mu F_n |v| dt per step
  // all goes into friction
  CHECK(r.dissipated == Approx(mu * Fn * T(0.5) * dt).epsilon(64 * eps<T>));
  // at 1e6 m/s the coefficient is mu_D: one step slides and the force is mu_D F_n
  const auto fast = c.update(TangentialSpring<T, 2>{}, TangentVector<T, 2>(T(1e6), 0), Fn, kn, dt);
  CHECK(fast.sliding);
  CHECK(fast.force.norm() == Approx(T(0.06) * Fn).epsilon(16 * eps<T>));
  CHECK(fast.dissipated >= T(0));
  CHECK(std::isfinite(fast.dissipated));
}

namespace {
template <class T, int D> void random_paths(std::uint64_t seed) {
  const auto c = ice_ice<T>();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int path = 0; path < 50; ++path) {
    TangentialSpring<T, D> s{};
    const T kn = T(1e6 * (1.5 + u(rng)));
    for (int k = 0; k < 400; ++k) {
      TangentVector<T, D> v;
      for (int i = 0; i < D; ++i) v[i] = T(u(rng) * (k % 50 == 0 ? 10.0 : 0.05));
      const T Fn = T(500 * (1 + u(rng)) - (k % 37 == 0 ? 600 : 0)); // sometimes unloaded
      const T dt = T(1e-4);
      const auto r = c.update(s, v, Fn, kn, dt);
      REQUIRE(r.status == Status::ok);
      const T mu = c.law().mu(v.norm());
      const T limit = std::max(Fn, T(0)) * mu;
      CHECK(r.force.norm() <= limit * (1 + 8 * eps<T>) + std::numeric_limits<T>::min());
      CHECK(r.dissipated >= T(0));
      CHECK(mu >= T(0.06) * (1 - 2 * eps<T>));
      CHECK(mu <= T(0.56) * (1 + 2 * eps<T>));
      // energy balance: the midpoint work of the force = stored change + dissipated (unless
      // the dissipation was clamped at zero, where the balance has a surplus)
      const T kt = c.stiffness_ratio() * kn;
      const T work = -((-kt * s.displacement + r.force) / 2).dot(v) * dt;
      const T before = kt / 2 * s.displacement.squaredNorm();
      const T scale = before + r.stored + std::abs(work) + r.dissipated;
      if (r.dissipated > 0 || !r.sliding) CHECK(work == Approx(r.stored - before + r.dissipated).margin(32 * eps<T> * scale));
      else CHECK(work <= r.stored - before + 32 * eps<T> * scale);
      s = r.spring;
    }
  }
}
} // namespace

TEMPLATE_TEST_CASE("random load paths: bounded force, non-negative dissipation, exact energy balance", "[coulomb]",
                   float, double) {
  random_paths<TestType, 2>(61);
  random_paths<TestType, 3>(62);
}

TEMPLATE_TEST_CASE("unloading releases the spring, v = 0 keeps it", "[coulomb]", float, double) {
  using T = TestType;
  const auto c = ice_ice<T>();
  const T kn = T(2e6), kt = T(1e6);
  TangentialSpring<T, 3> s{Vec3<T>(T(2e-5), T(-1e-5), 0)}; // F = k_t |u| = 22.4 N
  // v = 0 and enough normal force: pure stick, nothing moves, nothing is lost
  auto r = c.update(s, Vec3<T>::Zero(), T(1000), kn, T(1e-3));
  CHECK_FALSE(r.sliding);
  CHECK(r.spring.displacement == s.displacement);
  CHECK(r.dissipated == T(0));
  // F_n drops to zero (separation of the surfaces): force zero, spring empty, its energy dissipated
  r = c.update(s, Vec3<T>::Zero(), T(0), kn, T(1e-3));
  CHECK(r.sliding);
  CHECK(r.force.norm() == T(0));
  CHECK(r.spring.displacement.norm() == T(0));
  CHECK(r.dissipated == Approx(kt / 2 * s.displacement.squaredNorm()).epsilon(16 * eps<T>));
  // a tensile normal force behaves like zero
  CHECK(c.update(s, Vec3<T>::Zero(), T(-50), kn, T(1e-3)).force.norm() == T(0));
  // F_n drops to half the spring force / mu: the spring is scaled back onto the limit
  const T Fn = T(0.5) * kt * s.displacement.norm() / T(0.56);
  r = c.update(s, Vec3<T>::Zero(), Fn, kn, T(1e-3));
  CHECK(r.force.norm() == Approx(T(0.56) * Fn).epsilon(16 * eps<T>));
  CHECK((r.spring.displacement.normalized() - s.displacement.normalized()).norm() <= 8 * eps<T>);
}

TEMPLATE_TEST_CASE("project_spring keeps the length in the new tangent plane", "[coulomb]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(63);
  for (int k = 0; k < 200; ++k) {
    const Mat3<T> Q = test::random_rotation<T>(rng);
    const TangentialSpring<T, 3> s{Q.col(0) * T(1e-4)};
    const Vec3<T> n = (Q.col(2) + T(0.2) * Q.col(0)).normalized(); // the normal tilted by ~11 deg
    const auto p = project_spring(s, n);
    CHECK(p.displacement.norm() == Approx(T(1e-4)).epsilon(8 * eps<T>));
    CHECK(std::abs(p.displacement.dot(n)) <= 8 * eps<T> * T(1e-4));
  }
  // a spring along the normal has no tangential part: it is released, not NaN
  const auto z = project_spring(TangentialSpring<T, 2>{TangentVector<T, 2>(0, T(1e-3))}, TangentVector<T, 2>(0, 1));
  CHECK(z.displacement.norm() == T(0));
}

TEMPLATE_TEST_CASE("NaN, Inf and invalid inputs leave the spring unchanged", "[coulomb][extremes]", float, double) {
  using T = TestType;
  const auto c = ice_ice<T>();
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  const TangentialSpring<T, 3> s{Vec3<T>(T(1e-5), 0, 0)};
  for (T bad : {nan, inf}) {
    for (int which = 0; which < 5; ++which) {
      Vec3<T> v(T(0.1), 0, 0);
      T Fn = T(100), kn = T(1e6), dt = T(1e-4);
      TangentialSpring<T, 3> s_in = s;
      if (which == 0) v.y() = bad;
      if (which == 1) Fn = bad;
      if (which == 2) kn = bad;
      if (which == 3) dt = bad;
      if (which == 4) s_in.displacement.z() = bad;
      const auto r = c.update(s_in, v, Fn, kn, dt);
      CHECK(r.status == Status::non_finite_input);
      CHECK(r.force.norm() == T(0));
      CHECK(r.dissipated == T(0));
      if (which != 4) CHECK(r.spring.displacement == s.displacement);
    }
  }
  CHECK(c.update(s, Vec3<T>::Zero(), T(1), T(1e6), T(-1)).status == Status::non_finite_input); // dt < 0
  CHECK(c.update(s, Vec3<T>::Zero(), T(1), T(-1e6), T(1)).status == Status::non_finite_input); // k_n < 0
  // k_n = 0 (a Hertz contact at first touch): no force, no NaN
  const auto r0 = c.update(TangentialSpring<T, 3>{}, Vec3<T>(1, 0, 0), T(0), T(0), T(1e-3));
  CHECK(r0.status == Status::ok);
  CHECK(r0.force.allFinite());
  CHECK(r0.force.norm() == T(0));
}

TEMPLATE_TEST_CASE("bad Coulomb parameters name themselves", "[coulomb][errors]", float, double) {
  using T = TestType;
  const auto law = FrictionDecay<T>::make(friction_sets::ice_structure<T>);
  for (T bad : {T(0), T(-1), std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
    try {
      CoulombFriction<T>::make(law, bad);
      FAIL("no ParameterError");
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == "stiffness_ratio");
    }
  }
}

namespace {
/// A user's own friction law, to show what the FrictionLaw concept asks for: a scalar type and
/// `mu(v)`, noexcept. Here friction that weakens linearly to a floor.
// --8<-- [start:friction] (docs/extending.md shows this block)
template <class T> struct LinearWeakening {
  using scalar_type = T;
  T mu0, slope, floor; // [-], [s/m], [-]
  T mu(T v) const noexcept { return std::max(floor, mu0 - slope * std::abs(v)); }
};
// --8<-- [end:friction]
} // namespace
static_assert(FrictionLaw<LinearWeakening<double>>);
static_assert(!FrictionLaw<double>);

TEMPLATE_TEST_CASE("a user's own friction law plugs into the Coulomb slot", "[coulomb]", float, double) {
  using T = TestType;
  const auto c = CoulombFriction<T, LinearWeakening<T>>::make(LinearWeakening<T>{T(0.5), T(1), T(0.1)}, T(1));
  // at 0.2 m/s mu = 0.3: a long step slides at 0.3 F_n
  const auto r = c.update(TangentialSpring<T, 2>{}, TangentVector<T, 2>(T(0.2), 0), T(100), T(1e6), T(1));
  CHECK(r.sliding);
  CHECK(r.force.norm() == Approx(T(30)).epsilon(16 * eps<T>));
}

TEMPLATE_TEST_CASE("the Coulomb limit holds when the trial force's squares underflow", "[contact][coulomb][extremes]", float,
                   double) {
  using T = TestType;
  // a spring of sqrt(min)/16 per component: its squared norm underflows to 0, so a plain norm said
  // |F_trial| = 0 <= mu F_n = 0 and the step stuck with a non-zero force against no normal force
  const T tiny = std::sqrt(std::numeric_limits<T>::min()) / T(16);
  TangentialSpring<T, 3> s;
  s.displacement << tiny, -tiny, tiny;
  const auto c = ice_ice<T>();
  const auto r = c.update(s, TangentVector<T, 3>::Zero(), T(0), T(1), T(1e-3));
  REQUIRE(r.status == Status::ok);
  // no normal force, so the limit is 0: the spring is released and no force remains
  CHECK(r.sliding);
  CHECK(r.force.cwiseAbs().maxCoeff() == T(0));
  CHECK(r.spring.displacement.cwiseAbs().maxCoeff() == T(0));
}

TEST_CASE("the Coulomb limit holds when the slip scale is subnormal", "[contact][coulomb][extremes]") {
  // fuzzing finding (tests/fuzz/corpus/contact/regression-3): a tangential speed of 1.7e304 m/s
  // gave a trial force near 1e308 N against a limit of 4e-3 N; limit/|F_trial| = 3e-311 is
  // subnormal, kept 42 bits, and the slipped force came out 1e-13 above mu F_n
  using T = double;
  const auto c = CoulombFriction<T>::make(FrictionDecay<T>::make(T(0.01), T(0.0106), T(9.6)), T(0.1));
  TangentialSpring<T, 3> s;
  TangentVector<T, 3> v(T(-140), T(-1.75e-6), T(-1.7265625e304));
  const T F_n = T(0.4), k_n = T(5e5);
  const auto r = c.update(s, v, F_n, k_n, T(0.15));
  REQUIRE(r.status == Status::ok);
  REQUIRE(r.sliding);
  // mu(|v| -> inf) = mu_D; the force lies on the limit to a few eps, never above it
  CHECK(r.force.stableNorm() <= T(0.0106) * F_n * (T(1) + T(4) * test::eps<T>));
  CHECK(r.force.stableNorm() >= T(0.0106) * F_n * (T(1) - T(4) * test::eps<T>));
}
