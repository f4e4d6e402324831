// sphere_contact_lanes, the geometry of W sphere pairs at once, against sphere_normal +
// sphere_contact pair by pair (as SortedBonds' scalar pass calls them), bit for bit.
#include "support.hpp"

#include <scene/interactions.hpp>
#include <scene/sphere_lanes.hpp>

#include <array>
#include <cstring>
#include <ios>
#include <sstream>
#include <string>
#include <vector>

using namespace icefrac;
using namespace icefrac::scene;

namespace sphere_lanes_test { // the module is one unity build: names of its own

using test::Uniform;

// No tolerance: the lanes make the scalar geometry's IEEE operations in its order (LaneVec3 sums
// three terms as Eigen does for T), each correctly rounded whatever the width. memcmp, so that
// -0 against +0 counts.
template <class T> bool same_bits(const Vec3<T>& a, const Vec3<T>& b) { return std::memcmp(a.data(), b.data(), sizeof(Vec3<T>)) == 0; }
template <class T> bool same_bits(T a, T b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }

template <class T> Vec3<T> random_vec(Uniform& u, double scale) {
  return Vec3<T>(T(u(-1, 1) * scale), T(u(-1, 1) * scale), T(u(-1, 1) * scale));
}

// 64 spheres of mm size in a 1 cm box with random velocities and spins; particle 1 sits on 0
// and 3 on 2 (coincident centres: distance 0, the normal UnitX), 5 a hair from 4 (a distance
// whose square underflows to 0 or is subnormal).
template <class T> Particles<T> particles(Uniform& u) {
  Particles<T> p;
  for (int q = 0; q < 64; ++q) p.add_sphere(random_vec<T>(u, 5e-3), T(u(0.5e-3, 1.5e-3)), T(900));
  p.position[1] = p.position[0];
  p.position[3] = p.position[2];
  const T hair = sizeof(T) == 8 ? T(1e-160) : T(1e-22);
  p.position[5] = p.position[4] + Vec3<T>(hair, -hair, T(0));
  for (std::size_t q = 0; q < p.size(); ++q) {
    p.velocity[q] = random_vec<T>(u, 0.1);
    p.angular_velocity[q] = random_vec<T>(u, 100);
  }
  p.velocity[3] = Vec3<T>(T(-0.0), T(0), T(-0.0)); // signed zeros into the relative velocity
  return p;
}

// The previous normal of a pair: zero (the first step) with either sign, this step's normal, a
// random unit vector near it or anywhere.
template <class T> Vec3<T> previous_normal(const Particles<T>& p, int i, int j, Uniform& u) {
  switch (int(u() * 5)) {
  case 0: return Vec3<T>::Zero();
  case 1: return Vec3<T>(T(-0.0), T(0), T(-0.0));
  case 2: return sphere_normal(p, i, j).normal;
  case 3: return (sphere_normal(p, i, j).normal + random_vec<T>(u, 1e-3)).normalized();
  default: return random_vec<T>(u, 1).normalized();
  }
}

template <int W, class T>
int compare(const Particles<T>& p, const int (&i)[W], const int (&j)[W], const std::array<Vec3<T>, W>& previous, T dt, Uniform& u,
            std::vector<std::string>& mismatches) {
  using L3 = LaneVec3<T, W>;
  const L3 prev = L3::gather([&](int l) -> const Vec3<T>& { return previous[std::size_t(l)]; });
  const SphereContactLanes<T, W> g = sphere_contact_lanes<W>(p, i, j, prev, dt);
  // rotate() of a tangential vector (a shear spring), lane by lane
  std::array<Vec3<T>, W> v;
  for (auto& x : v) x = random_vec<T>(u, 1e-4);
  const L3 rotated = g.rotate(L3::gather([&](int l) -> const Vec3<T>& { return v[std::size_t(l)]; }));
  int differing = 0;
  for (int l = 0; l < W; ++l) {
    const Vec3<T>& pn = previous[std::size_t(l)];
    SphereContact<T> s = sphere_contact(p, i[l], j[l], sphere_normal(p, i[l], j[l]), pn, dt);
    if (pn[0] == T(0) && pn[1] == T(0) && pn[2] == T(0)) s.normal_rotation.setZero(); // SortedBonds' first step
    std::string diff;
    if (!same_bits(g.normal.lane(l), s.normal)) diff += " normal;";
    if (!same_bits(T(g.distance[l]), s.distance)) diff += " distance;";
    if (!same_bits(T(g.penetration[l]), s.penetration)) diff += " penetration;";
    if (!same_bits(g.shear_increment.lane(l), s.shear_increment)) diff += " shear_increment;";
    if (!same_bits(g.normal_rotation.lane(l), s.normal_rotation)) diff += " normal_rotation;";
    if (!same_bits(g.twist.lane(l), s.twist)) diff += " twist;";
    if (!same_bits(rotated.lane(l), s.rotate(v[std::size_t(l)]))) diff += " rotate();";
    if (diff.empty()) continue;
    ++differing;
    if (mismatches.size() < 6) {
      std::ostringstream o;
      o << std::hexfloat << "lane " << l << " of " << W << ", pair (" << i[l] << ", " << j[l] << "), previous normal (" << pn[0] << ", "
        << pn[1] << ", " << pn[2] << "):" << diff;
      mismatches.push_back(o.str());
    }
  }
  return differing;
}

// `groups` calls of W random pairs; the first lanes of the first calls are the coincident and
// the nearly coincident pairs
template <int W, class T> void check_width(const Particles<T>& p, T dt, Uniform& u, int groups) {
  std::vector<std::string> mismatches;
  int differing = 0;
  const int special[][2] = {{0, 1}, {2, 3}, {4, 5}, {1, 0}};
  for (int g = 0; g < groups; ++g) {
    int i[W], j[W];
    std::array<Vec3<T>, W> previous;
    for (int l = 0; l < W; ++l) {
      const int n = g * W + l;
      if (n < 4) {
        i[l] = special[n][0];
        j[l] = special[n][1];
      } else {
        i[l] = int(u() * 64);
        j[l] = (i[l] + 1 + int(u() * 63)) % 64;
      }
      previous[std::size_t(l)] = previous_normal(p, i[l], j[l], u);
    }
    differing += compare<W>(p, i, j, previous, dt, u, mismatches);
  }
  std::string first;
  for (const std::string& m : mismatches) first += "\n  " + m;
  INFO("W = " << W << ": " << differing << " of " << groups * W << " lanes differ" << first);
  CHECK(differing == 0);
}

} // namespace sphere_lanes_test

TEMPLATE_TEST_CASE("sphere_contact_lanes gives sphere_normal + sphere_contact's bits lane by lane", "[scene][lanes]", float, double) {
  using T = TestType;
  using namespace sphere_lanes_test;
  Uniform u(77);
  const Particles<T> p = particles<T>(u);
  REQUIRE(sphere_normal(p, 0, 1).distance == T(0));
  REQUIRE(sphere_normal(p, 4, 5).distance < T(1e-20));
  const T dt = T(2e-7);
  // the target's width and 1, 2, 4, 8 lanes (deduce_t's native and fixed_size ABIs)
  constexpr int native = int(stdx::native_simd<T>::size());
  check_width<native>(p, dt, u, 256 / native);
  check_width<1>(p, dt, u, 64);
  check_width<2>(p, dt, u, 64);
  check_width<4>(p, dt, u, 32);
  check_width<8>(p, dt, u, 16);
}
