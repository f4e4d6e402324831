#pragma once
// The beam (parallel) bond of seed 002 eq 5: forces and moments accumulated incrementally from the
// relative velocities of the two particles, with the usual break criteria on the largest normal
// and shear stress in the beam's cross-section (Potyondy & Cundall's parallel bond, the linear
// bond of EDEM that seed 002 names).
//
//   dFn = -v_n S_n A dt,   dFt = -v_t S_t A dt,   dMn = -w_n S_t J dt,   dMt = -w_t S_n (J/2) dt,
//
// A = pi r_b^2, J = pi r_b^4 / 2 (polar), J/2 = pi r_b^4 / 4 the bending moment of inertia I.
// Conventions: n is the unit normal from particle 1 to particle 2; v = v2 - v1 the relative
// velocity at the bond (the caller adds the rotational parts), w = w2 - w1 the relative angular
// velocity. The state holds the force and moment the bond exerts ON PARTICLE 2 (particle 1 receives
// the opposite, plus the moment of the force about its centre, which the caller's lever arm gives).
// So a separating pair (v_n > 0) gets Fn < 0: the bond pulls particle 2 back; the tension in the
// beam is -Fn.
#include "icefrac/core/range.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace icefrac {

template <class T> struct BeamState {
  T normal_force = T(0);                    ///< Fn [N], along n, on particle 2 (negative in tension)
  Vec3<T> shear_force = Vec3<T>::Zero();    ///< Ft [N], perpendicular to n, on particle 2
  T twisting_moment = T(0);                 ///< Mn [N m], about n, on particle 2
  Vec3<T> bending_moment = Vec3<T>::Zero(); ///< Mt [N m], perpendicular to n, on particle 2

  /// The force on particle 2 [N] (particle 1 gets its negative).
  Vec3<T> force(const Vec3<T>& n) const noexcept { return normal_force * n + shear_force; }
  /// The moment on particle 2 [N m] besides the moment of the force (particle 1 gets its negative).
  Vec3<T> moment(const Vec3<T>& n) const noexcept { return twisting_moment * n + bending_moment; }
};

template <class T> struct BeamResult {
  BeamState<T> state;       ///< loads after the step (the input state unless status is ok)
  T sigma_max = T(0);       ///< largest normal stress in the section, -Fn/A + |Mt| r_b / I [Pa] (tension > 0)
  T tau_max = T(0);         ///< largest shear stress, |Ft|/A + |Mn| r_b / J [Pa]
  Status status = Status::ok;
  /// sigma_max > tensile strength or tau_max > shear strength: the bond breaks and carries no load
  /// from now on (the caller removes it; `state` keeps the loads it broke at, for output).
  bool broken = false;
};

template <class T> class BeamBond {
public:
  using scalar_type = T;

  /// r_b [m] bond (beam) radius; S_n, S_t [Pa/m] normal and shear stiffness per unit area;
  /// sigma_c [Pa] normal (tension plus bending) strength, tau_c [Pa] shear strength of the beam (+inf: unbreakable).
  static BeamBond make(T bond_radius, T normal_stiffness, T shear_stiffness, T normal_strength, T shear_strength) {
    // physical ranges (core/range.hpp); +inf strengths make an unbreakable beam
    range::length("bond_radius", bond_radius);
    range::area_stiffness("normal_stiffness", normal_stiffness);
    range::area_stiffness("shear_stiffness", shear_stiffness);
    check::require(normal_strength == std::numeric_limits<T>::infinity() || (normal_strength >= T(1e-3) && normal_strength <= T(1e11)),
                   "normal_strength", normal_strength, "[1e-3, 1e11] Pa or +inf");
    check::require(shear_strength == std::numeric_limits<T>::infinity() || (shear_strength >= T(1e-3) && shear_strength <= T(1e11)),
                   "shear_strength", shear_strength, "[1e-3, 1e11] Pa or +inf");
    return BeamBond(bond_radius, normal_stiffness, shear_stiffness, normal_strength, shear_strength);
  }

  /// A beam of length L [m] (centre distance) made of a material with moduli E, G [Pa]:
  /// S_n = E / L, S_t = G / L (so S_n A = E A / L is the axial spring of the beam).
  static BeamBond from_moduli(T bond_radius, T length, T young, T shear_modulus, T normal_strength, T shear_strength) {
    range::length("length", length);
    range::modulus("young", young);
    range::derived_modulus("shear_modulus", shear_modulus);
    return make(bond_radius, young / length, shear_modulus / length, normal_strength, shear_strength);
  }

  T radius() const noexcept { return r_; }                ///< r_b [m]
  T area() const noexcept { return A_; }                  ///< A = pi r_b^2 [m^2]
  T polar_moment() const noexcept { return J_; }          ///< J = pi r_b^4 / 2 [m^4]
  T bending_inertia() const noexcept { return I_; }       ///< I = J / 2 = pi r_b^4 / 4 [m^4]
  T normal_stiffness() const noexcept { return Sn_; }     ///< S_n [Pa/m]
  T shear_stiffness() const noexcept { return St_; }      ///< S_t [Pa/m]
  T normal_strength() const noexcept { return sigma_c_; }
  T shear_strength() const noexcept { return tau_c_; }

  /// The two stresses of the break criteria for a given state.
  T max_normal_stress(const BeamState<T>& s) const noexcept {
    return -s.normal_force * inv_A_ + s.bending_moment.norm() * r_over_I_;
  }
  T max_shear_stress(const BeamState<T>& s) const noexcept {
    return s.shear_force.norm() * inv_A_ + std::abs(s.twisting_moment) * r_over_J_;
  }

  /// One step of seed 002 eq 5. n: unit normal 1 -> 2 at the end of the step; v, w: relative
  /// velocity [m/s] and angular velocity [rad/s] of particle 2 with respect to 1; dt [s].
  /// The shear force and bending moment kept from earlier steps are first turned into the plane
  /// normal to the current n (projection, magnitude kept), so a rigid rotation of the pair does not
  /// change them. NaN/Inf in the inputs or state: Status::non_finite_input, state unchanged; finite
  /// inputs whose forces or stresses overflow: Status::out_of_range, state unchanged.
  BeamResult<T> update(const BeamState<T>& s, const Vec3<T>& n, const Vec3<T>& v, const Vec3<T>& w, T dt) const noexcept {
    BeamResult<T> r;
    BeamState<T>& o = r.state;
    const T vn = v.dot(n), wn = w.dot(n);
    const Vec3<T> vt = v - vn * n, wt = w - wn * n;
    o.normal_force = s.normal_force - vn * SnA_ * dt;                               // seed 002 eq 5, dFn
    o.shear_force = in_plane(s.shear_force, n) - vt * (StA_ * dt);                  // seed 002 eq 5, dFt
    o.twisting_moment = s.twisting_moment - wn * StJ_ * dt;                         // seed 002 eq 5, dMn
    o.bending_moment = in_plane(s.bending_moment, n) - wt * (SnI_ * dt);            // seed 002 eq 5, dMt
    r.sigma_max = max_normal_stress(o);
    r.tau_max = max_shear_stress(o);
    const T check = r.sigma_max + r.tau_max + o.normal_force + o.twisting_moment + o.shear_force.sum() +
                    o.bending_moment.sum();
    if (!(check - check == T(0))) { // off the hot path: tell a bad input from an overflow
      const bool finite_in = std::isfinite(s.normal_force) && std::isfinite(s.twisting_moment) && s.shear_force.allFinite() &&
                             s.bending_moment.allFinite() && n.allFinite() && v.allFinite() && w.allFinite() && std::isfinite(dt);
      r.state = s;
      r.sigma_max = r.tau_max = T(0);
      r.status = finite_in ? Status::out_of_range : Status::non_finite_input;
      return r;
    }
    r.broken = r.sigma_max > sigma_c_ || r.tau_max > tau_c_;
    return r;
  }

private:
  BeamBond(T r, T Sn, T St, T sc, T tc)
      : r_(r), A_(std::numbers::pi_v<T> * r * r), J_(std::numbers::pi_v<T> * r * r * r * r / T(2)), I_(J_ / T(2)),
        Sn_(Sn), St_(St), sigma_c_(sc), tau_c_(tc), inv_A_(T(1) / A_), r_over_I_(r / I_), r_over_J_(r / J_),
        SnA_(Sn * A_), StA_(St * A_), StJ_(St * J_), SnI_(Sn * I_) {}

  /// The part of a tangential vector kept from the last step, turned into the plane normal to n.
  static Vec3<T> in_plane(const Vec3<T>& x, const Vec3<T>& n) noexcept {
    const T before2 = x.squaredNorm();
    Vec3<T> p = x - x.dot(n) * n;
    const T after2 = p.squaredNorm();
    if (after2 > T(0)) p *= std::sqrt(before2 / after2);
    return p;
  }

  T r_, A_, J_, I_, Sn_, St_, sigma_c_, tau_c_;
  T inv_A_, r_over_I_, r_over_J_, SnA_, StA_, StJ_, SnI_;
};

} // namespace icefrac
