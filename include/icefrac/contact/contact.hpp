#pragma once
// A contact law composed of three slots, each a policy type: Contact<Normal, Tangential,
// Damping>, e.g. Contact<HertzNormal<T>, CoulombFriction<T, FrictionDecay<T>>, ViscousDamping<T>>.
// A slot left out (NoFriction, NoDamping) costs nothing.
//
// One update per contact and step: overlap, normal and tangential relative velocity, the
// tangential spring (the history, owned by the caller), dt -> normal force, tangential force,
// new spring, dissipated energies. Works in 2D (D = 2, discs/polygons) and 3D (D = 3).
//
// Order of the slots (fixed, so it cannot silently change the physics): elastic normal force,
// plus damping, clamped at zero (a contact never pulls); the Coulomb limit uses that total
// normal force. Open contact (overlap <= 0): zero forces and the spring released, so a new
// touch starts without history.
#include "icefrac/contact/coulomb.hpp"
#include "icefrac/contact/damping.hpp"
#include "icefrac/contact/normal.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace icefrac {

/// The kinematics of one contact in one step.
template <class T, int D> struct ContactKinematics {
  T overlap = T(0);      ///< delta [m], > 0 in contact
  T normal_speed = T(0); ///< d(delta)/dt [m/s], > 0 approaching
  TangentVector<T, D> tangential_velocity = TangentVector<T, D>::Zero(); ///< of body 1 w.r.t. body 2, in the tangent plane [m/s]
  T effective_radius = T(0); ///< R* [m] (Hertz sphere contact; ignored by linear and line models)
  T effective_mass = T(0);   ///< m* [kg] (viscous damping)
};

/// Kinematics from the geometry a driver has: the unit normal n pointing from body 1 to body 2,
/// the relative velocity v_rel = v_1 - v_2 of the material points at the contact [m/s], the
/// overlap [m], R* [m] and m* [kg]. The overlap rate is v_rel . n (> 0 approaching), the
/// tangential velocity is v_rel minus its normal part.
template <class T, int D>
ContactKinematics<T, D> contact_kinematics(const TangentVector<T, D>& n, const std::type_identity_t<TangentVector<T, D>>& v_rel,
                                           T overlap, T effective_radius, T effective_mass) noexcept {
  const T vn = v_rel.dot(n);
  return {overlap, vn, v_rel - vn * n, effective_radius, effective_mass};
}

template <class T, int D> struct ContactResult {
  T normal_force = T(0);                                              ///< F_n [N] >= 0, repulsive, along the normal
  TangentVector<T, D> tangential_force = TangentVector<T, D>::Zero(); ///< on body 1 [N]
  TangentialSpring<T, D> spring;                                      ///< the new history
  T friction_dissipated = T(0); ///< [J] this step, >= 0
  T damping_dissipated = T(0);  ///< [J] this step, >= 0
  T elastic_energy = T(0);      ///< normal + tangential stored energy after the step [J]
  bool sliding = false;
  Status status = Status::ok;
};

/// The total contact force on body 1 [N] (body 2 receives its opposite), for the normal n
/// from body 1 to body 2: the normal force pushes body 1 back along -n.
template <class T, int D>
TangentVector<T, D> force_on_first(const ContactResult<T, D>& r, const std::type_identity_t<TangentVector<T, D>>& n) noexcept {
  return r.tangential_force - r.normal_force * n;
}

template <NormalModel Normal, TangentialModel Tangential = NoFriction<typename Normal::scalar_type>,
          ContactDamping Damping = NoDamping<typename Normal::scalar_type>>
class Contact {
public:
  using scalar_type = typename Normal::scalar_type;
  using T = scalar_type;

  Contact(Normal normal, Tangential tangential = {}, Damping damping = {})
      : normal_(normal), tangential_(tangential), damping_(damping) {}

  /// dt [s] >= 0. NaN/Inf in any input (or dt < 0): zero forces, spring unchanged,
  /// Status::non_finite_input. A normal model that cannot evaluate (Hertz with R* <= 0):
  /// zero forces, spring unchanged, Status::degenerate. A force or energy the scalar cannot hold
  /// (from either slot or their sum): zero forces, spring unchanged, Status::out_of_range.
  template <int D>
  ContactResult<T, D> update(const TangentialSpring<T, D>& spring, const ContactKinematics<T, D>& k, T dt) const noexcept {
    ContactResult<T, D> r;
    r.spring = spring;
    if (!(std::isfinite(k.overlap) && std::isfinite(k.normal_speed) && k.tangential_velocity.allFinite() &&
          std::isfinite(k.effective_radius) && std::isfinite(k.effective_mass) && spring.displacement.allFinite() &&
          std::isfinite(dt)) ||
        dt < T(0)) {
      r.status = Status::non_finite_input;
      return r;
    }
    if (!(k.overlap > T(0))) { // open: no force, history released
      r.spring = {};
      return r;
    }
    const NormalResponse<T> n = normal_.response(k.overlap, k.effective_radius);
    if (n.status != Status::ok) {
      r.status = n.status;
      return r;
    }
    const T f_damp = damping_.force(k.normal_speed, n.stiffness, k.effective_mass);
    r.normal_force = std::max(n.force + f_damp, T(0)); // a contact never pulls
    // the damping force actually applied, times the overlap change: >= 0 (same sign as v_n)
    r.damping_dissipated = std::max((r.normal_force - n.force) * k.normal_speed * dt, T(0));
    const TangentialResult<T, D> t = tangential_.update(spring, k.tangential_velocity, r.normal_force, n.stiffness, dt);
    r.tangential_force = t.force;
    r.spring = t.spring;
    r.friction_dissipated = t.dissipated;
    r.elastic_energy = n.energy + t.stored;
    r.sliding = t.sliding;
    r.status = t.status;
    if (succeeded(r.status) && !(std::isfinite(r.normal_force) && std::isfinite(r.damping_dissipated) &&
                                 std::isfinite(r.elastic_energy) && std::isfinite(r.friction_dissipated) &&
                                 r.tangential_force.allFinite() && r.spring.displacement.allFinite())) {
      r = ContactResult<T, D>{};
      r.spring = spring;
      r.status = Status::out_of_range;
    }
    return r;
  }

  const Normal& normal() const noexcept { return normal_; }
  const Tangential& tangential() const noexcept { return tangential_; }
  const Damping& damping() const noexcept { return damping_; }

private:
  Normal normal_;
  Tangential tangential_;
  Damping damping_;
};

} // namespace icefrac
