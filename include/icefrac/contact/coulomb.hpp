#pragma once
// Coulomb friction with an elastic tangential spring and slip (the Cundall-Strack scheme):
// the spring holds the elastic tangential displacement of a contact (its history, owned by
// the caller, one per contact); each step it is stretched by the tangential relative motion,
// and if the spring force exceeds mu F_n it is scaled back onto the Coulomb limit (slip).
// Seed 000 couples its fragments by Coulomb friction with Hertzian stiffness; the tangential
// stiffness here is a ratio of the current normal stiffness, so the Hertz and linear normal
// models both carry over (Mindlin's ratio is in hertz.hpp).
//
// Energy: with the force taken at the middle of the step, the work done on the contact by the
// tangential motion is W = -(F_old + F_new)/2 . v_t dt, and the step's friction dissipation is
// the energy balance D = E_old + W - E_new (E = |F|^2 / (2 k_t), the spring energy). It is
// zero while sticking (exactly: the spring is linear), F_max |v_t| dt in steady sliding
// (exactly), and the whole released spring energy when F_n drops at rest. In a slip step that
// reverses the spring past zero the midpoint rule can give a small negative value: it is
// clamped at zero, so D >= 0 always.
//
// Frame rotation: the spring is stored in world components in the tangent plane. If the
// contact normal turns, call project_spring() with the new normal before the update.
#include "icefrac/contact/friction.hpp"
#include "icefrac/core/error.hpp"
#include "icefrac/core/status.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <type_traits>

namespace icefrac {

template <class T, int D> using TangentVector = Eigen::Matrix<T, D, 1>;

/// A contact's tangential history: the elastic tangential displacement [m] (D = 2 or 3).
template <class T, int D> struct TangentialSpring {
  TangentVector<T, D> displacement = TangentVector<T, D>::Zero();
};

template <class T, int D> struct TangentialResult {
  TangentVector<T, D> force = TangentVector<T, D>::Zero(); ///< on body 1 [N], opposing its sliding
  TangentialSpring<T, D> spring;                           ///< the new history
  T dissipated = T(0);                                     ///< friction work this step [J], >= 0
  T stored = T(0);                                         ///< spring energy after the step [J]
  bool sliding = false;
  Status status = Status::ok;
};

/// A tangential model: `update(spring, v_t, F_n, k_n, dt)` in 2D and 3D (see CoulombFriction).
template <class M>
concept TangentialModel = requires(const M& model, typename M::scalar_type x, const TangentialSpring<typename M::scalar_type, 2>& s2,
                                   const TangentVector<typename M::scalar_type, 2>& v2,
                                   const TangentialSpring<typename M::scalar_type, 3>& s3,
                                   const TangentVector<typename M::scalar_type, 3>& v3) {
  typename M::scalar_type;
  { model.update(s2, v2, x, x, x) } noexcept -> std::same_as<TangentialResult<typename M::scalar_type, 2>>;
  { model.update(s3, v3, x, x, x) } noexcept -> std::same_as<TangentialResult<typename M::scalar_type, 3>>;
};

namespace detail {
/// |v| without under- or overflow of its squares: the plain sqrt(v.v) on the hot path, Eigen's
/// scaled stableNorm when v.v left the normal range (a trial force of 1e-170 N would otherwise
/// have norm 0 and pass the Coulomb test against a limit of 0).
template <class V> typename V::Scalar safe_norm(const V& v) noexcept {
  using T = typename V::Scalar;
  const T n2 = v.squaredNorm();
  if (n2 >= std::numeric_limits<T>::min() && n2 <= std::numeric_limits<T>::max()) return std::sqrt(n2);
  return n2 == T(0) && v.cwiseAbs().maxCoeff() == T(0) ? T(0) : v.stableNorm();
}
} // namespace detail

/// The spring turned into the tangent plane of a new unit normal n, keeping its length.
template <class T, int D>
TangentialSpring<T, D> project_spring(const TangentialSpring<T, D>& s, const TangentVector<T, D>& n) noexcept {
  const T length = s.displacement.norm();
  TangentVector<T, D> u = s.displacement - s.displacement.dot(n) * n;
  const T l = u.norm();
  if (!(l > T(0))) return {TangentVector<T, D>::Zero()}; // spring along the normal (or empty)
  return {u * (length / l)};
}

template <class T, FrictionLaw Law = FrictionDecay<T>> class CoulombFriction {
public:
  using scalar_type = T;
  using law_type = Law;

  /// law: the friction coefficient as a function of slip speed; stiffness_ratio k_t / k_n [-] in
  /// [1e-3, 1e3] (Mindlin's is 2/3 to 1 for nu in [0, 0.5]).
  static CoulombFriction make(Law law, T stiffness_ratio) {
    check::closed("stiffness_ratio", stiffness_ratio, T(1e-3), T(1e3), "[1e-3, 1e3]");
    return CoulombFriction(law, stiffness_ratio);
  }

  /// One step. spring: the history at the start; v_t [m/s]: relative tangential velocity of
  /// body 1 with respect to body 2 at the contact, in the tangent plane; F_n [N]: normal force
  /// (<= 0: no friction, the spring is released); k_n [N/m] >= 0: current normal stiffness;
  /// dt [s] >= 0. NaN/Inf anywhere, or k_n < 0 or dt < 0: zero force, spring unchanged,
  /// Status::non_finite_input. A force, spring or energy the scalar cannot hold: zero force,
  /// spring unchanged, Status::out_of_range.
  template <int D>
  TangentialResult<T, D> update(const TangentialSpring<T, D>& spring, const std::type_identity_t<TangentVector<T, D>>& v_t,
                                T F_n, T k_n, T dt) const noexcept {
    TangentialResult<T, D> r;
    r.spring = spring;
    if (!(spring.displacement.allFinite() && v_t.allFinite() && std::isfinite(F_n) && std::isfinite(k_n) &&
          std::isfinite(dt)) ||
        k_n < T(0) || dt < T(0)) {
      r.status = Status::non_finite_input;
      return r;
    }
    const T k_t = ratio_ * k_n;
    const TangentVector<T, D> u_trial = spring.displacement + v_t * dt;
    const TangentVector<T, D> f_trial = -k_t * u_trial;
    const T f_trial_norm = detail::safe_norm(f_trial);
    const T limit = F_n > T(0) ? law_.mu(v_t.norm()) * F_n : T(0); // Coulomb: |F_t| <= mu F_n
    if (f_trial_norm <= limit) {                                     // stick
      r.force = f_trial;
      r.spring.displacement = u_trial;
      r.stored = k_t > T(0) ? f_trial_norm * f_trial_norm / (T(2) * k_t) : T(0);
      return checked(r, spring);
    }
    // slip: back onto the limit along the trial direction; the spring shrinks to match
    r.sliding = true;
    const T scale = limit / f_trial_norm;
    if (scale >= std::numeric_limits<T>::min()) {
      r.force = f_trial * scale;
      r.spring.displacement = u_trial * scale;
    } else { // rare: a subnormal scale keeps too few bits to hold |F| <= mu F_n; normalise first
      r.force = (f_trial / f_trial_norm) * limit;
      r.spring.displacement = (u_trial / f_trial_norm) * limit;
    }
    // k_t > 0 here, since f_trial_norm > limit >= 0
    const T before = k_t * spring.displacement.squaredNorm() / T(2);
    r.stored = limit * limit / (T(2) * k_t);
    const T work = -((-k_t * spring.displacement + r.force) / T(2)).dot(v_t) * dt;
    r.dissipated = std::max(before + work - r.stored, T(0));
    return checked(r, spring);
  }

  T stiffness_ratio() const noexcept { return ratio_; }
  const Law& law() const noexcept { return law_; }

private:
  CoulombFriction(Law law, T ratio) : law_(law), ratio_(ratio) {}
  template <int D> static TangentialResult<T, D> checked(const TangentialResult<T, D>& r, const TangentialSpring<T, D>& spring) noexcept {
    if (r.force.allFinite() && r.spring.displacement.allFinite() && std::isfinite(r.stored) && std::isfinite(r.dissipated))
      return r;
    TangentialResult<T, D> refused;
    refused.spring = spring;
    refused.status = Status::out_of_range;
    return refused;
  }
  Law law_;
  T ratio_; ///< k_t / k_n [-]
};

/// A frictionless contact: the tangential slot that costs nothing.
template <class T> class NoFriction {
public:
  using scalar_type = T;
  template <int D>
  TangentialResult<T, D> update(const TangentialSpring<T, D>&, const std::type_identity_t<TangentVector<T, D>>&, T, T,
                                T) const noexcept {
    return {};
  }
};

} // namespace icefrac
