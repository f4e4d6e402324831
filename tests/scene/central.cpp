// A central law's SphereForce: the kit's torques from the arms along the normal are the torques
// (point - x) x F of the same force returned as a PairForce at the contact point.
#include "support.hpp"

#include <scene/interactions.hpp>
#include <scene/packing.hpp>

#include <random>

using namespace icefrac;
using namespace icefrac::scene;

namespace {
template <class T> struct CentralSpring {
  Vec3<T> shear = Vec3<T>::Zero();
};

// a spring with a shear part (so that the torques are not zero) in both return types
template <class T, bool Central> auto central_spring(T kn, T ks, T rest) {
  return [=](std::size_t, const SphereContact<T>& g, CentralSpring<T>& s) {
    s.shear = g.rotate(s.shear) + g.shear_increment;
    const Vec3<T> force = kn * (g.distance - rest) * g.normal + ks * s.shear;
    if constexpr (Central) {
      SphereForce<T> f;
      f.force = force;
      return f;
    } else {
      PairForce<T> f;
      f.force = force;
      f.point = g.point;
      return f;
    }
  };
}
} // namespace

TEMPLATE_TEST_CASE("SphereForce torques equal the torques of the force at the contact point", "[scene][interactions]", float, double) {
  using T = TestType;
  const auto spheres = fill_shape(Shape<T>::cylinder(T(0.012), T(0.012)), T(1e-3), T(0.1), 3, 200);
  Particles<T> p = to_particles(spheres, T(2000));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t q = 0; q < p.size(); ++q) { // spins and shears in every direction
    p.velocity[q] = Vec3<T>(T(0.01 * u(rng)), T(0.01 * u(rng)), T(0.01 * u(rng)));
    p.angular_velocity[q] = Vec3<T>(T(10 * u(rng)), T(10 * u(rng)), T(10 * u(rng)));
  }
  Interactions<T, CentralSpring<T>> at_point, central;
  for (const Pair& pr : bond_pairs(spheres, T(1.5))) {
    at_point.add(pr, {});
    central.add(pr, {});
  }
  REQUIRE(central.size() > 100);
  const T dt = T(1e-5), kn = T(1e5), ks = T(4e4), rest = T(2e-3);
  Particles<T> a = p, b = p;
  for (int n = 0; n < 3; ++n) {
    at_point.compute_spheres(a, dt, central_spring<T, false>(kn, ks, rest));
    central.compute_spheres(b, dt, central_spring<T, true>(kn, ks, rest));
  }
  reset_forces(a);
  reset_forces(b);
  at_point.apply(a);
  central.apply(b);
  // the forces are the same numbers; the torques differ by the rounding of the arm point - x
  // (a few eps of the coordinates, |x| + r <= 0.02 m) times |F|, summed over a particle's bonds
  T largest = 0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    CHECK(a.force[q] == b.force[q]);
    T f = 0; // sum of |F| of q's bonds
    for (std::size_t k = 0; k < central.size(); ++k)
      if (std::size_t(central.pair[k].i) == q || std::size_t(central.pair[k].j) == q) f += central.force(k).norm();
    CHECK((a.torque[q] - b.torque[q]).norm() <= 16 * test::eps<T> * T(0.02) * f);
    largest = std::max(largest, b.torque[q].norm());
  }
  CHECK(largest > T(0)); // the shear springs do turn the spheres
}
