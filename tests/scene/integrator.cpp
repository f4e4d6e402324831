// Leapfrog, Cundall damping, prescribed motion, free flight and the P-wave time step.
#include "linear_spring.hpp"
#include "support.hpp"

#include <scene/integrator.hpp>
#include <scene/interactions.hpp>

#include <numbers>

using namespace icefrac;
using namespace icefrac::scene;
using icefrac::test::eps;

namespace {
// Two spheres on a spring along x: sphere 0 held still, sphere 1 free. Returns the pieces.
template <class T> struct Oscillator {
  Particles<T> p;
  Interactions<T, test::Spring<T>> bonds;
  test::LinearSpring<T> law{T(2e3)};
  T rest = T(0.01), amplitude = T(1e-3);
  Oscillator() {
    p.add_sphere(Vec3<T>::Zero(), T(0.004), T(1000));
    p.add_sphere(Vec3<T>(rest + amplitude, 0, 0), T(0.004), T(1000));
    p.prescribe(0, Vec3<T>::Zero());
    bonds.add({0, 1}, test::Spring<T>{rest});
  }
  T omega() const { return std::sqrt(law.k / p.mass[1]); }
  void step(const Newton<T>& nw, T dt) {
    reset_forces(p);
    bonds.compute_spheres(p, dt, law);
    bonds.apply(p);
    leapfrog(p, nw, dt);
  }
};
} // namespace

TEMPLATE_TEST_CASE("undamped bonded oscillator keeps the leapfrog energy", "[scene][integrator]", float, double) {
  using T = TestType;
  Oscillator<T> o;
  const T w = o.omega(), dt = T(0.05) / w; // 126 steps a period
  const T E0 = T(0.5) * o.law.k * o.amplitude * o.amplitude;
  const Newton<T> nw{};
  T worst_shadow = 0, worst_plain = 0;
  const int steps = 20 * 126;
  for (int n = 0; n < steps; ++n) {
    const T x = o.p.position[1][0] - o.rest;
    const Vec3<T> v_before = o.p.velocity[1];
    o.step(nw, dt);
    const Vec3<T> v_after = o.p.velocity[1];
    // Leapfrog conserves m v(n-1/2).v(n+1/2)/2 + k x_n^2/2 exactly for a linear spring
    const T shadow = T(0.5) * o.p.mass[1] * v_before.dot(v_after) + T(0.5) * o.law.k * x * x;
    const T plain = T(0.5) * o.p.mass[1] * v_after.squaredNorm() + T(0.5) * o.law.k * x * x;
    worst_shadow = std::max(worst_shadow, std::abs(shadow - E0) / E0);
    worst_plain = std::max(worst_plain, std::abs(plain - E0) / E0);
  }
  // rounding only: a few eps per step on the position, accumulating like a random walk
  CHECK(worst_shadow <= 50 * eps<T> * std::sqrt(T(steps)));
  // the energy at mixed times oscillates by O(w dt) and never drifts
  CHECK(worst_plain <= w * dt);
  CHECK(worst_plain >= T(0.1) * w * dt); // ... and the check above is not vacuous
  // sphere 0 was prescribed at rest and stayed there
  CHECK(o.p.position[0].norm() == T(0));
}

TEMPLATE_TEST_CASE("leapfrog period matches the discrete dispersion relation", "[scene][integrator]", float, double) {
  using T = TestType;
  Oscillator<T> o;
  const T w = o.omega(), dt = T(0.2) / w;
  // exact discrete frequency of leapfrog: sin(w~ dt / 2) = w dt / 2
  const T wd = T(2) / dt * std::asin(w * dt / T(2));
  const int steps = int(std::round(T(8) * std::numbers::pi_v<T> / (wd * dt))); // four periods
  for (int n = 0; n < steps; ++n) o.step(Newton<T>{}, dt);
  const T phase = wd * dt * T(steps);
  const T expected = o.amplitude * std::cos(phase);
  // the rounding of the step count leaves a phase error of at most wd dt / 2
  CHECK(std::abs(o.p.position[1][0] - o.rest - expected) <= o.amplitude * (wd * dt / 2) * T(1.01));
}

TEMPLATE_TEST_CASE("Cundall damping removes energy but leaves free flight alone", "[scene][integrator]", float, double) {
  using T = TestType;
  Oscillator<T> o;
  const T w = o.omega(), dt = T(0.05) / w;
  const auto nw = Newton<T>::make(T(0.3));
  const auto energy = [&] {
    const T x = o.p.position[1][0] - o.rest;
    return T(0.5) * o.p.mass[1] * o.p.velocity[1].squaredNorm() + T(0.5) * o.law.k * x * x;
  };
  T previous = energy();
  for (int period = 0; period < 5; ++period) {
    for (int n = 0; n < 126; ++n) o.step(nw, dt);
    // damping 0.3 removes a fixed fraction of the work every quarter cycle: the energy must fall
    // by much more than the O(w dt) = 5% leapfrog ripple each period
    CHECK(energy() < T(0.8) * previous);
    previous = energy();
  }
  // a free particle without force keeps its velocity exactly: the damping scales forces only
  Particles<T> p;
  p.add_sphere(Vec3<T>::Zero(), T(0.01), T(900));
  p.velocity[0] = Vec3<T>(1, -2, T(0.5));
  p.angular_velocity[0] = Vec3<T>(3, 0, 1);
  for (int n = 0; n < 100; ++n) {
    reset_forces(p);
    leapfrog(p, nw, T(1e-3));
  }
  CHECK(p.velocity[0] == Vec3<T>(1, -2, T(0.5)));
  CHECK(p.angular_velocity[0] == Vec3<T>(3, 0, 1));
  // x = v t up to the rounding of 100 additions
  CHECK((p.position[0] - T(0.1) * Vec3<T>(1, -2, T(0.5))).norm() <= 200 * eps<T>);
}

TEMPLATE_TEST_CASE("bonded free flight conserves momentum", "[scene][integrator]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles<T> p;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const Vec3<T> x = T(0.002) * Vec3<T>(T(i), T(j), T(k)) + T(1e-4) * Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng)));
        const auto q = p.add_sphere(x, T(0.001) * T(1 + 0.2 * u(rng)), T(900));
        p.velocity[q] = Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))) * T(0.01);
        p.angular_velocity[q] = Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))) * T(10);
      }
  Interactions<T, test::ShearSpring<T>> bonds;
  for (const Pair& pr : find_pairs(p.position, p.radius, T(1.5)))
    bonds.add(pr, {T(0.9) * (p.position[std::size_t(pr.j)] - p.position[std::size_t(pr.i)]).norm()}); // prestressed
  REQUIRE(bonds.size() > 100);
  const test::LinearShearSpring<T> law{T(1e4), T(5e3)};
  const Vec3<T> q0 = p.momentum();
  T scale = 0; // sum |m v|: the size of the numbers whose rounding we see
  const T dt = T(1e-6);
  for (int n = 0; n < 500; ++n) {
    reset_forces(p);
    bonds.compute_spheres(p, dt, law);
    bonds.apply(p);
    leapfrog(p, Newton<T>{}, dt);
  }
  T impulse = 0; // sum |F dt| over particles in the last step: the rounding of equal-and-opposite pairs
  for (std::size_t q = 0; q < p.size(); ++q) {
    scale += p.mass[q] * p.velocity[q].norm();
    impulse += p.force[q].norm() * dt;
  }
  // each step adds +F and -F of every bond: momentum changes only by rounding, about eps of the
  // impulses per step
  CHECK((p.momentum() - q0).norm() <= 8 * eps<T> * (scale + 500 * impulse));
  CHECK(impulse > T(0)); // the bonds did push
}

TEMPLATE_TEST_CASE("P-wave time step is r sqrt(rho / E)", "[scene][integrator]", float, double) {
  using T = TestType;
  Particles<T> p;
  p.add_sphere(Vec3<T>::Zero(), T(2e-3), T(2000));
  p.add_sphere(Vec3<T>::Ones(), T(1.5e-3), T(2148.713));
  const T E = T(1.8e9);
  CHECK(p_wave_time_step(p, E) == Approx(T(1.5e-3) * std::sqrt(T(2148.713) / E)).epsilon(20 * eps<T>));
  CHECK_THROWS_AS(p_wave_time_step(p, T(-1)), ParameterError);
  CHECK_THROWS_AS(Newton<T>::make(T(1)), ParameterError);
}

TEMPLATE_TEST_CASE("a free spinning body turns by w t, unless a sphere scene opts out", "[scene][integrator]", float, double) {
  using T = TestType;
  Particles<T> p;
  p.add(Vec3<T>::Zero(), T(0.01), T(1), Vec3<T>::Constant(T(1e-4))); // isotropic: a cube or a sphere
  p.angular_velocity[0] = Vec3<T>(0, 0, T(2)); // rad/s about z
  auto nw = Newton<T>::make(T(0));
  for (int n = 0; n < 100; ++n) leapfrog(p, nw, T(1e-3));
  const Eigen::AngleAxis<T> aa(p.orientation[0]);
  // 100 exact rotations of 2e-3 rad about z: 0.2 rad, up to rounding of the quaternion products
  CHECK(aa.angle() == Approx(T(0.2)).epsilon(100 * eps<T>));
  CHECK(std::abs(aa.axis()[2]) == Approx(T(1)).epsilon(100 * eps<T>));
  nw.orientations = false;
  const auto before = p.orientation[0];
  leapfrog(p, nw, T(1e-3));
  CHECK(p.orientation[0].coeffs() == before.coeffs());
}

namespace {
template <class T> Vec3<T> random_direction(test::Uniform& u) {
  for (;;) {
    const Eigen::Vector3d v(u(-1, 1), u(-1, 1), u(-1, 1));
    if (v.norm() > 0.1 && v.norm() <= 1) return v.normalized().cast<T>();
  }
}
} // namespace

TEMPLATE_TEST_CASE("a step's turn is AngleAxis(|w| dt, w/|w|) on both sides of the series' threshold", "[scene][integrator]",
                   float, double) {
  using T = TestType;
  test::Uniform u(5);
  // angles |w| dt from 1e-12 rad to 2e-2 rad on a log grid, with the series' threshold h = 1e-3
  // (angle 2e-3) approached from both sides
  std::vector<double> angles;
  for (int i = 0; i <= 40; ++i) angles.push_back(std::pow(10.0, -12.0 + 10.3 * i / 40));
  for (const double f : {1 - 1e-6, 1 - 1e-9, 1 + 1e-9, 1 + 1e-6}) angles.push_back(2e-3 * f);
  int series = 0, exact = 0;
  for (const double angle : angles)
    for (const double dt : {1e-4, 2.5e-3}) {
      const Vec3<T> axis = random_direction<T>(u);
      const Vec3<T> w = T(angle / dt) * axis;
      const Eigen::Quaternion<T> q = scene::detail::turn(w, T(dt));
      const Eigen::Quaternion<T> ref(Eigen::AngleAxis<T>(w.norm() * T(dt), w.normalized()));
      INFO("angle " << angle << " dt " << dt);
      (w.squaredNorm() * T(dt * dt / 4) < T(1e-6) ? series : exact) += 1;
      // the series of sin h / h and cos h leaves out terms below 1e-20 of the kept ones; what is
      // left is rounding: a few products and sums on either side (and AngleAxis's sqrt and
      // normalization), 8 eps of |sin h| on the vector part, 4 eps on cos h
      CHECK(std::abs(q.w() - ref.w()) <= T(4) * eps<T>);
      CHECK((q.vec() - ref.vec()).cwiseAbs().maxCoeff() <= T(8) * eps<T> * ref.vec().norm());
      // unit to rounding: cos^2 + sin^2 of the rounded series, a few eps
      CHECK(std::abs(q.norm() - T(1)) <= T(4) * eps<T>);
    }
  CHECK(series > 40);
  CHECK(exact > 10);
}

TEMPLATE_TEST_CASE("renormalized: unit length and the same direction, by the Newton step or the exact division",
                   "[scene][integrator]", float, double) {
  using T = TestType;
  test::Uniform u(9);
  const T near = std::sqrt(eps<T>); // the switch: |q|^2 - 1 below it takes the Newton step
  // scale errors (1 + e): far below the switch (double 1e-10, float 1e-5), just below it (|q|^2 - 1
  // = 0.9 sqrt(eps), where the step's error (3/8) e^2 is largest), and beyond it (1e-3)
  const T small = T(sizeof(T) >= sizeof(double) ? 1e-10 : 1e-5);
  for (const T e : {small, -small, T(0.45) * near, T(-0.45) * near, T(1e-3), T(-1e-3), T(0.3)}) {
    for (int i = 0; i < 50; ++i) {
      Eigen::Vector4d c(u(-1, 1), u(-1, 1), u(-1, 1), u(-1, 1));
      c.normalize();
      const Eigen::Quaternion<T> unit{T(c[3]), T(c[0]), T(c[1]), T(c[2])};
      Eigen::Quaternion<T> q = unit;
      q.coeffs() *= T(1) + e;
      const Eigen::Quaternion<T> r = scene::detail::renormalized(q);
      INFO("e " << e << " q " << q.coeffs().transpose());
      // the Newton step's truncation is below half an ulp while |e| < sqrt(eps); with the
      // roundings of |q|^2, 1 - e/2 and the four products, and of norm() itself: 4 eps
      CHECK(std::abs(r.norm() - T(1)) <= T(4) * eps<T>);
      // the same direction: r is q times one positive factor, so r equals q / |q| to that
      CHECK((r.coeffs() - q.normalized().coeffs()).cwiseAbs().maxCoeff() <= T(4) * eps<T>);
    }
  }
}

TEMPLATE_TEST_CASE("a torque-free body spinning about a principal axis stays unit and turns by |w| t", "[scene][integrator]",
                   float, double) {
  using T = TestType;
  // a sphere-like body (isotropic) and a box rotating about its axis of least inertia (stable:
  // the Euler terms of the rounding of R^T w do not grow); |w| dt/2 = 7.5e-4 (the series) and 2.5e-3
  // (AngleAxis); 600 steps, a total turn below pi so that the angle is unambiguous
  const T dt = T(1e-3);
  const int steps = 600;
  for (const bool isotropic : {true, false})
    for (const T speed : {T(1.5), T(5)}) {
      INFO((isotropic ? "isotropic" : "box I = (1, 2, 3) 1e-4") << ", |w| = " << speed);
      Particles<T> p;
      const Vec3<T> I = isotropic ? Vec3<T>::Constant(T(2e-4)) : Vec3<T>(T(1e-4), T(2e-4), T(3e-4));
      p.add(Vec3<T>::Zero(), T(0.01), T(1), I);
      const Eigen::Quaternion<T> q0 =
          Eigen::Quaternion<T>(Eigen::AngleAxis<T>(T(0.7), Vec3<T>(T(1), T(2), T(-2)).normalized()));
      p.orientation[0] = q0;
      const Vec3<T> axis = q0.toRotationMatrix().col(0); // the body's x axis in the world
      p.angular_velocity[0] = speed * axis;
      const auto nw = Newton<T>::make(T(0));
      T worst_norm = 0;
      for (int n = 0; n < steps; ++n) {
        leapfrog(p, nw, dt);
        worst_norm = std::max(worst_norm, std::abs(p.orientation[0].norm() - T(1)));
      }
      // renormalized every step: within rounding of unit length all along
      CHECK(worst_norm <= T(10) * eps<T>);
      // the closed form exp(w t/2) q0 with t = steps dt: each step's turn and product round to a
      // few eps and the errors add at most linearly, 8 eps a step
      const T t = dt * T(steps);
      const Eigen::Quaternion<T> closed = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(speed * t, axis)) * q0;
      const Eigen::Quaternion<T> diff = p.orientation[0] * closed.conjugate();
      CHECK(T(2) * std::asin(std::min(T(1), diff.vec().norm())) <= T(8 * steps) * eps<T>);
      const Eigen::AngleAxis<T> turned(p.orientation[0] * q0.conjugate());
      CHECK(std::abs(turned.angle() - speed * t) <= T(8 * steps) * eps<T>);
      CHECK(std::abs(std::abs(turned.axis().dot(axis)) - T(1)) <= T(8 * steps) * eps<T>);
    }
}

TEMPLATE_TEST_CASE("leapfrog_two_pass gives integrate()'s bits particle by particle, with damping, blocked freedoms and both turns", "[scene][integrator]",
                   float, double) {
  using T = TestType;
  // boxes and spheres, random forces, torques, spins (both sides of the turn's series threshold)
  // and orientations; one held, some with blocked freedoms, one at rest; damped. The two-pass
  // leapfrog must reproduce the one-pass leapfrog bit for bit, step after step (a pose from a
  // velocity not yet updated, or a rotation read after the turn, would differ at once).
  test::Uniform u(25);
  Particles<T> a;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    const bool sphere = i % 4 == 0;
    const Vec3<T> I = sphere ? Vec3<T>::Constant(T(2e-4)) : Vec3<T>(T(u(1, 3) * 1e-4), T(u(1, 3) * 1e-4), T(u(1, 3) * 1e-4));
    a.add(Vec3<T>(T(u(-1, 1)), T(u(-1, 1)), T(u(-1, 1))), T(0.01), T(u(0.5, 2)), I);
    a.orientation[std::size_t(i)] = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(T(u(0, 3)), random_direction<T>(u)));
    a.velocity[std::size_t(i)] = Vec3<T>(T(u(-1, 1)), T(u(-1, 1)), T(u(-1, 1)));
    a.angular_velocity[std::size_t(i)] = T(i % 3 == 0 ? u(0.1, 1.5) : u(2.5, 6)) * random_direction<T>(u);
  }
  a.prescribe(1, Vec3<T>(T(0.1), 0, 0));
  a.block(2, std::uint8_t(dof::along(0) | (dof::rx << 2)));
  a.block(3, std::uint8_t(dof::rx << 1));
  a.angular_velocity[5].setZero();
  Particles<T> b = a;
  const Particles<T> start = a;
  const auto nw = Newton<T>::make(T(0.3), Vec3<T>(0, 0, T(-9.81)));
  const T dt = T(1e-3);
  for (int s = 0; s < 20; ++s) {
    std::vector<Mat3<T>> rot(a.size());
    for (std::size_t q = 0; q < a.size(); ++q) {
      rot[q] = a.orientation[q].toRotationMatrix();
      a.force[q] = b.force[q] = Vec3<T>(T(u(-5, 5)), T(u(-5, 5)), T(u(-5, 5)));
      a.torque[q] = b.torque[q] = Vec3<T>(T(u(-1, 1)), T(u(-1, 1)), T(u(-1, 1))) * T(1e-3);
    }
    for (std::size_t q = 0; q < a.size(); ++q) integrate(a, nw, dt, q, &rot[q]); // one pass, particle by particle
    leapfrog_two_pass(b, nw, dt, rot);
    for (std::size_t q = 0; q < a.size(); ++q) {
      INFO("step " << s << ", particle " << q);
      REQUIRE(a.velocity[q] == b.velocity[q]);
      REQUIRE(a.angular_velocity[q] == b.angular_velocity[q]);
      REQUIRE(a.position[q] == b.position[q]);
      REQUIRE(a.orientation[q].coeffs() == b.orientation[q].coeffs());
    }
  }
  // the scene moved: the check compared states that changed, turns by the series and by AngleAxis
  // included; the held particle kept its spin, the blocked freedoms their velocities
  for (const std::size_t q : {std::size_t(0), std::size_t(4), std::size_t(6)}) CHECK(a.orientation[q].coeffs() != start.orientation[q].coeffs());
  CHECK(a.angular_velocity[1] == start.angular_velocity[1]);
  CHECK(a.velocity[2][0] == start.velocity[2][0]);
  CHECK(a.angular_velocity[2][2] == start.angular_velocity[2][2]);
}
