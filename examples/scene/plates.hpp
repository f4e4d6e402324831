#pragma once
// Rigid plates: axis-aligned planes moved at a prescribed speed, pushing on the particles
// through a contact law the driver passes in, with the reaction force summed in a fixed
// order (deterministic). WallContact is the plate law of a Yade CPM scene (a sphere against a
// facet or wall: L0 = R, A = pi R^2, no cohesion, Coulomb friction).
#include "parallel.hpp"
#include "particles.hpp"

#include <icefrac/core/error.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace icefrac::scene {

/// Geometry of one particle against a plate.
template <class T> struct PlateContact {
  Vec3<T> normal;          // unit, from the plate into the particle
  T overlap;               // r - distance from the plane [m] (> 0 when touching)
  T radius;                // [m]
  Vec3<T> point;           // contact point [m]
  Vec3<T> shear_increment; // tangential displacement of the particle relative to the plate this step [m]
};

template <class T> class Plate {
public:
  int axis = 2;          // normal along x (0), y (1) or z (2)
  T side = T(1);         // +1: particles lie on the + side of the plate, -1: on the - side
  T position = T(0);     // plane coordinate along the axis [m]
  T velocity = T(0);     // along the axis [m/s]
  T reaction = T(0);     // force of the particles on the plate along its inward normal [N], > 0 when pressed
  std::size_t touching = 0;

  Plate() = default;
  Plate(int axis_, T side_, T position_, T velocity_ = T(0)) : axis(axis_), side(side_), position(position_), velocity(velocity_) {
    check::require(axis_ >= 0 && axis_ <= 2, "plate axis", axis_, "{0, 1, 2}");
    check::require(side_ == T(1) || side_ == T(-1), "plate side", side_, "{-1, +1}");
  }

  /// law(particle, const PlateContact&, Vec3 shear_state&) -> force on the particle [N].
  /// The shear state is the plate's own per-particle store, reset when contact is lost.
  template <class Law> void apply(Particles<T>& p, T dt, Law&& law) {
    prepare(p.size());
    parallel_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t q) { push(p, dt, law, std::size_t(q)); });
    sum_reaction();
  }

  /// apply() in three parts, for a driver's own loop over particles: prepare(n) before the
  /// loop, push(q) for each particle q (touches particle q only), sum_reaction() after it.
  void prepare(std::size_t n) {
    if (shear_.size() != n) {
      shear_.assign(n, Vec3<T>::Zero());
      force_.assign(n, Vec3<T>::Zero());
    }
  }
  template <class Law> [[gnu::always_inline]] void push(Particles<T>& p, T dt, Law&& law, std::size_t q) {
    const T gap = side * (p.position[q][axis] - position);
    const T r = p.radius[q];
    if (gap >= r) {
      shear_[q].setZero();
      force_[q].setZero();
      return;
    }
    Vec3<T> nrm = Vec3<T>::Zero();
    nrm[axis] = side;
    Vec3<T> plate_velocity = Vec3<T>::Zero();
    plate_velocity[axis] = velocity;
    PlateContact<T> g;
    g.normal = nrm;
    g.overlap = r - gap;
    g.radius = r;
    const T arm = r - g.overlap / 2;
    g.point = p.position[q] - arm * nrm;
    const Vec3<T> vel = p.velocity[q] + p.angular_velocity[q].cross(-arm * nrm) - plate_velocity;
    g.shear_increment = (vel - vel.dot(nrm) * nrm) * dt;
    const Vec3<T> f = law(q, static_cast<const PlateContact<T>&>(g), shear_[q]);
    force_[q] = f;
    p.force[q] += f;
    p.torque[q] += (g.point - p.position[q]).cross(f);
  }
  void sum_reaction() noexcept {
    reaction = T(0);
    touching = 0;
    for (std::size_t q = 0; q < force_.size(); ++q) { // fixed order: the same sum on any thread count
      reaction += force_[q][axis] * side;
      touching += force_[q][axis] != T(0);
    }
  }

  void move(T dt) noexcept { position += velocity * dt; }

private:
  std::vector<Vec3<T>> shear_, force_;
};

/// Sphere against a rigid plate as in a Yade CPM scene: kn = E pi R (L0 = R, A = pi R^2),
/// ks = G pi R, no tension, Coulomb friction |Fs| <= tan(phi) Fn.
template <class T> struct WallContact {
  T young;       // [Pa]
  T shear_ratio; // G / E [-] (Yade's CPM "poisson")
  T tan_friction; // [-]

  static WallContact make(T young, T shear_ratio, T friction_angle) {
    check::positive("wall young", young, "(0, inf) Pa");
    check::non_negative("wall shear ratio", shear_ratio);
    check::half_open("wall friction angle", friction_angle, T(0), std::numbers::pi_v<T> / 2, "[0, pi/2) rad");
    return WallContact{young, shear_ratio, std::tan(friction_angle)};
  }

  Vec3<T> operator()(std::size_t, const PlateContact<T>& g, Vec3<T>& shear) const noexcept {
    const T kn = young * std::numbers::pi_v<T> * g.radius;
    const T fn = kn * g.overlap;
    shear += g.shear_increment;
    shear -= shear.dot(g.normal) * g.normal;
    const T ks = kn * shear_ratio;
    Vec3<T> fs = -ks * shear;
    const T limit = tan_friction * fn, mag = fs.norm();
    if (mag > limit && mag > T(0)) { // slide: keep the spring on the friction circle
      fs *= limit / mag;
      shear = ks > T(0) ? Vec3<T>(-fs / ks) : Vec3<T>::Zero();
    }
    return fn * g.normal + fs;
  }
};

} // namespace icefrac::scene
