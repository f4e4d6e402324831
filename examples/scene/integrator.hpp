#pragma once
// Leapfrog (velocity Verlet with half-step velocities, as Yade's NewtonIntegrator) for
// translation and rotation, with Cundall's non-viscous damping, plus the P-wave time step.
#include "parallel.hpp"
#include "particles.hpp"

#include <icefrac/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace icefrac::scene {

template <class T> struct Newton {
  T damping = T(0);                   // Cundall non-viscous damping [-], in [0, 1) (Yade NewtonIntegrator.damping)
  Vec3<T> gravity = Vec3<T>::Zero();  // [m/s^2]
  bool planar = false;                // 2D scene: motion in x-y, rotation about z only
  bool orientations = true;           // integrate orientations; a scene of spheres may switch this off
                                      // (a sphere's orientation changes nothing; aspherical ones are always integrated)

  static Newton make(T damping, Vec3<T> gravity = Vec3<T>::Zero(), bool planar = false) {
    check::half_open("damping", damping, T(0), T(1), "[0, 1)");
    check::finite("gravity", gravity.norm());
    return Newton{damping, gravity, planar, true};
  }
};

template <class T> void reset_forces(Particles<T>& p) {
  parallel_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t q) {
    p.force[std::size_t(q)].setZero();
    p.torque[std::size_t(q)].setZero();
  });
}

namespace detail {
/// 1 - damping sign(v) as a select of the three values (exactly the numbers of the product
/// 1 - d sign(v): 1 - d, 1 + d or 1), without an integer sign and its conversion.
template <class T> [[gnu::always_inline]] inline T damping_factor(T v, T less, T more) noexcept {
  return v > T(0) ? less : (v < T(0) ? more : T(1));
}
/// The unit quaternion of the turn by w dt: (cos h, sin h w/|w|), h = |w| dt/2. A step's angle is
/// small: below h = 1e-3 the series sin h = h (1 - h^2/6 (1 - h^2/20)) and cos h = 1 - h^2/2
/// (1 - h^2/12) are exact to rounding (the first terms left out are below 1e-20 of the kept ones),
/// and sin h w/|w| = (dt/2)(...) w needs neither sin, cos, a square root nor a division.
template <class T> Eigen::Quaternion<T> turn(const Vec3<T>& w, T dt) noexcept {
  const T h2 = w.squaredNorm() * (dt * dt / T(4));
  if (h2 < T(1e-6)) {
    constexpr T sixth = T(1) / T(6), twentieth = T(1) / T(20), twelfth = T(1) / T(12); // they only correct below 1e-6
    const Vec3<T> v = (dt / T(2) * (T(1) - h2 * sixth * (T(1) - h2 * twentieth))) * w;
    return Eigen::Quaternion<T>(T(1) - h2 / T(2) * (T(1) - h2 * twelfth), v[0], v[1], v[2]);
  }
  return Eigen::Quaternion<T>(Eigen::AngleAxis<T>(w.norm() * dt, w.normalized()));
}

/// q / |q|. For a q within rounding of unit length (a product of unit quaternions), one Newton
/// step of 1/sqrt at 1, q (1 - e/2) with e = |q|^2 - 1, whose error (3/8) e^2 is below half an ulp
/// while |e| < sqrt(eps): no square root, no division.
template <class T> Eigen::Quaternion<T> renormalized(const Eigen::Quaternion<T>& q) noexcept {
  constexpr T near = sizeof(T) >= sizeof(double) ? T(0x1p-26) : T(0x1p-12); // sqrt(eps), or just under it
  const T e = q.squaredNorm() - T(1);
  Eigen::Quaternion<T> r = q;
  if (std::abs(e) < near) r.coeffs() *= T(1) - e / T(2);
  else r.normalize();
  return r;
}
} // namespace detail

namespace detail {
/// integrate()'s first half: particle q's velocities v(t + dt/2), w(t + dt/2).
template <class T>
[[gnu::always_inline]] inline void update_velocities(Particles<T>& p, const Newton<T>& nw, T dt, std::size_t q,
                                                     const Mat3<T>* rotation) noexcept {
  Vec3<T>& v = p.velocity[q];
  Vec3<T>& w = p.angular_velocity[q];
  const std::uint8_t blocked = p.blocked[q];
  if (blocked != dof::all) {
    Vec3<T> a = p.force[q] / p.mass[q] + nw.gravity;
    const T less = T(1) - nw.damping, more = T(1) + nw.damping; // 1 - d sign(a v) for sign +1, -1
    if (nw.damping > T(0))
      for (int k = 0; k < 3; ++k) a[k] *= detail::damping_factor(a[k] * (v[k] + T(0.5) * dt * a[k]), less, more);
    for (int k = 0; k < 3; ++k)
      if (!(blocked & dof::along(k))) v[k] += dt * a[k];
    const Vec3<T>& I = p.inertia[q];
    Vec3<T> alpha;
    if (I[0] == I[1] && I[1] == I[2]) {
      alpha = p.torque[q] / I[0]; // sphere: the gyroscopic term of eq 4 vanishes
    } else {                      // body frame, explicit Euler equations (seed 002 eq 4)
      const Mat3<T> R = rotation ? *rotation : p.orientation[q].toRotationMatrix();
      const Vec3<T> wb = R.transpose() * w;
      const Vec3<T> mb = R.transpose() * p.torque[q] - wb.cross(I.cwiseProduct(wb));
      alpha = R * mb.cwiseQuotient(I);
    }
    if (nw.damping > T(0))
      for (int k = 0; k < 3; ++k) alpha[k] *= detail::damping_factor(alpha[k] * (w[k] + T(0.5) * dt * alpha[k]), less, more);
    for (int k = 0; k < 3; ++k)
      if (!(blocked & std::uint8_t(dof::rx << k))) w[k] += dt * alpha[k];
    if (nw.planar) {
      v[2] = T(0);
      w[0] = w[1] = T(0);
    }
  }
}

/// integrate()'s second half: particle q's position and orientation at t + dt from its new velocities.
template <class T>
[[gnu::always_inline]] inline void update_pose(Particles<T>& p, const Newton<T>& nw, T dt, std::size_t q) noexcept {
  const Vec3<T>& v = p.velocity[q];
  const Vec3<T>& w = p.angular_velocity[q];
  p.position[q] += dt * v;
  const Vec3<T>& I = p.inertia[q];
  const bool sphere = I[0] == I[1] && I[1] == I[2];
  if (!(sphere && !nw.orientations) && w.squaredNorm() > T(0))
    p.orientation[q] = renormalized(Eigen::Quaternion<T>(turn(w, dt) * p.orientation[q]));
}
} // namespace detail

/// One step of particle q: v(t + dt/2) = v(t - dt/2) + dt a(t), x(t + dt) = x(t) + dt v(t + dt/2)
/// (seed 002 eq 3), and the same for rotations (eq 4). Damping scales each acceleration component
/// by 1 - damping sign(a_k v_k), with v_k estimated at time t (v + a dt/2), for translations and
/// rotations alike, as Yade's cundallDamp2nd. Blocked degrees of freedom keep their velocity.
/// Reads and writes particle q only, so a driver may call it in its own loop over particles
/// (right after q's force is summed: one pass over the particles instead of two).
/// `rotation`, when given, is q's orientation as a matrix (a driver that built it this step).
template <class T>
[[gnu::always_inline]] inline void integrate(Particles<T>& p, const Newton<T>& nw, T dt, std::size_t q,
                                             const Mat3<T>* rotation = nullptr) noexcept {
  detail::update_velocities(p, nw, dt, q, rotation);
  detail::update_pose(p, nw, dt, q);
}

/// integrate() for every particle (parallel over particles).
template <class T> void leapfrog(Particles<T>& p, const Newton<T>& nw, T dt) {
  parallel_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t q) { integrate(p, nw, dt, std::size_t(q)); });
}

/// leapfrog() with every particle's orientation given as a matrix (rotations[q]), in two passes
/// over the particles, the velocities of all,
/// then the positions and orientations of all: the same operations per particle as integrate(),
/// so the same bits, but two short dependency chains per particle instead of one long one, so the
/// processor overlaps more particles (a scene of many aspherical bodies: the rotation update waits
/// on the Euler equations' divisions).
template <class T>
void leapfrog_two_pass(Particles<T>& p, const Newton<T>& nw, T dt, const std::vector<Mat3<T>>& rotations) {
  parallel_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t q) {
    detail::update_velocities(p, nw, dt, std::size_t(q), &rotations[std::size_t(q)]);
  });
  parallel_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t q) { detail::update_pose(p, nw, dt, std::size_t(q)); });
}

/// Yade's PWaveTimeStep: min over particles of r / sqrt(E / rho) [s], rho from each particle's
/// mass and radius (spheres), `young` the bond modulus [Pa]. Multiply by a safety factor < 1.
template <class T> T p_wave_time_step(const Particles<T>& p, T young) {
  check::positive("young", young, "(0, inf) Pa");
  T dt = std::numeric_limits<T>::infinity();
  for (std::size_t q = 0; q < p.size(); ++q) {
    const T r = p.radius[q];
    const T rho = p.mass[q] / (T(4) / T(3) * std::numbers::pi_v<T> * r * r * r);
    dt = std::min(dt, r / std::sqrt(young / rho));
  }
  return dt;
}

} // namespace icefrac::scene
