#pragma once
// The sphere geometry of W interactions at once (SIMD lanes, core/lanes.hpp), lane by lane the
// bits of sphere_normal + sphere_contact (interactions.hpp), and what a law over W lanes returns.
#include "interactions.hpp"

#include <icefrac/core/lanes.hpp>

#include <cstdint>

namespace icefrac::scene {

/// SphereContact of W interactions (without the contact point: a central law's torques come
/// from the arms along the normal).
template <class T, int W> struct SphereContactLanes {
  using V = Lanes<T, W>;
  LaneVec3<T, W> normal;
  V distance, penetration;
  LaneVec3<T, W> shear_increment, normal_rotation, twist;

  /// SphereContact::rotate, lane by lane.
  LaneVec3<T, W> rotate(LaneVec3<T, W> v) const noexcept {
    v -= v.cross(normal_rotation);
    v -= v.cross(twist);
    return v;
  }
};

/// What a law over W lanes returns: SphereForce lane by lane.
template <class T, int W> struct SphereForceLanes {
  LaneVec3<T, W> force; // on i at the contact point [N] (0 in lanes the law left)
  LaneMask<T, W> keep;  // false ends the interaction
};

/// The geometry of pairs (i[l], j[l]) whose last normals are `previous` (all zero on an
/// interaction's first step: no rotation is carried over then).
template <int W, class P, class T = particle_scalar_t<P>>
[[gnu::always_inline]] inline SphereContactLanes<T, W> sphere_contact_lanes(const P& p, const int (&i)[W], const int (&j)[W],
                                                                            const LaneVec3<T, W>& previous, T dt) noexcept {
  using V = Lanes<T, W>;
  using L3 = LaneVec3<T, W>;
  const auto at = [](const auto& field, const int (&q)[W]) {
    return L3::gather([&](int l) -> const Vec3<T>& { return field[std::size_t(q[l])]; });
  };
  SphereContactLanes<T, W> g;
  const V zero(T(0));
  const L3 d = at(p.position, j) - at(p.position, i);
  g.distance = stdx::sqrt(d.squared_norm());
  const auto apart = g.distance > zero;
  const V inverse = select(apart, V(T(1)) / g.distance, zero);
  g.normal = select(apart, d * inverse, L3{V(T(1)), zero, zero});
  const V ri([&](auto l) { return p.radius[std::size_t(i[l])]; });
  const V rj([&](auto l) { return p.radius[std::size_t(j[l])]; });
  g.penetration = ri + rj - g.distance;
  const V alpha = (ri + rj) * inverse;
  const L3 wi = at(p.angular_velocity, i), wj = at(p.angular_velocity, j);
  const L3 rel = (at(p.velocity, j) - at(p.velocity, i)) * alpha - wj.cross(rj * g.normal) - wi.cross(ri * g.normal);
  g.shear_increment = (rel - g.normal.dot(rel) * g.normal) * V(dt);
  const auto first = previous.x == zero && previous.y == zero && previous.z == zero;
  g.normal_rotation = select(first, L3::zero(), previous.cross(g.normal));
  g.twist = (V(T(0.5) * dt) * g.normal.dot(wi + wj)) * g.normal;
  return g;
}

} // namespace icefrac::scene
