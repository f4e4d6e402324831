#pragma once
// Where and along which plane an ice element fragments (seed 000 eq 6-9).
//
// Conventions: stresses are tension positive (icefrac). Seed 000 writes its criterion and its
// orientation formulas compression positive; they are converted at the equation with
// sigma_1^comp = -sigma_min and sigma_3^comp = -sigma_max (docs/conventions.md, "Signs"), and the 2D components with sigma_xx^comp = -sigma_xx, sigma_xy^comp = -sigma_xy.
//
// Two criteria:
//  - compressive-shear (seed 000 eq 6): sigma_1^c >= sigma_c + N_phi sigma_3^c, i.e.
//    -sigma_min >= sigma_c - N_phi sigma_max, with sigma_c from seed 000 eq 7 and
//    N_phi = tan^2(pi/4 + phi/2); margin_s = N_phi sigma_max - sigma_min - sigma_c.
//  - tensile: the most tensile principal stress reaches sigma_T; margin_t = sigma_max - sigma_T.
// A margin >= 0 fires. The tensile criterion is tested first and wins when both fire (seed 000:
// tensile stress states are the more susceptible; the Rankine cap is the tension branch of the
// failure surface). Note that eq 6 alone already fires in uniaxial tension at
// T_x = 2c cos phi/(1 + sin phi), so the tensile mode matters where sigma_T < T_x.
//
// Planes (a plane is given by its unit normal; in 2D also by the angle of its trace, the line
// it cuts in the x-y plane, measured from +x, in (-pi/2, pi/2]):
//  - tensile (seed 000 eq 9): the trace runs along the most compressive direction, the normal
//    is the most tensile principal direction.
//  - compressive-shear (seed 000 eq 8): two conjugate planes whose traces make +-(pi/4 - phi/2)
//    with the most compressive direction; in 3D they contain the intermediate principal
//    direction. These maximise |tau| + sigma_n tan(phi) (tension-positive sigma_n) over all
//    planes. Seed 000 lets a random number generator choose between them: here the caller
//    passes a uniform number u in [0, 1) (u < 1/2 picks the + plane) or its own generator, so
//    the kernel stays pure and runs are reproducible.
//
// Fallback when the orientation is not defined (documented, never NaN): if the principal
// stresses that fix a plane coincide to rounding (relative gap <= 64 eps), the plane comes
// from a fixed frame and the status is Status::degenerate. In 2D the most compressive
// direction is then taken along +x (tensile plane trace 0, normal +y; shear traces +-beta).
// In 3D the directions are those of icefrac::principal(), which returns the identity for a
// hydrostatic state and a deterministic orthonormal pair inside a repeated eigenspace (the
// uniaxial compression and tension states are of this kind: their planes form a cone).
// NaN or Inf input gives mode none, margins 0, the fallback plane, Status::non_finite_input.
#include "icefrac/core/range.hpp"
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/fracture/strength.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <random>
#include <string_view>

namespace icefrac {

enum class FractureMode : std::uint8_t { none, tensile, compressive_shear };

constexpr std::string_view to_string(FractureMode m) noexcept {
  switch (m) {
  case FractureMode::none: return "none";
  case FractureMode::tensile: return "tensile";
  case FractureMode::compressive_shear: return "compressive_shear";
  }
  return "unknown";
}

/// The in-plane (x-y) components of a stress [Pa], tension positive, tensor shear.
template <class T> struct InPlaneStress {
  T xx, yy, xy;
};

/// The x-y block of a Mandel stress (xy = m[5] / sqrt 2).
template <class T> InPlaneStress<T> in_plane(const Sym6<T>& m) noexcept { return {m[0], m[1], m[5] * inv_sqrt2<T>}; }

/// Which conjugate compressive-shear plane: + is theta_p + beta, - is theta_p - beta.
enum class Conjugate : std::uint8_t { plus, minus };

/// u in [0, 1), uniform, owned by the caller: u < 1/2 picks the + plane (NaN picks -).
template <class T> Conjugate conjugate_from_uniform(T u) noexcept { return u < T(0.5) ? Conjugate::plus : Conjugate::minus; }

/// One fair draw from the caller's generator (exact integer split of its range, no rounding).
template <std::uniform_random_bit_generator G> Conjugate conjugate_from(G& g) {
  using R = typename G::result_type;
  const R half = R((G::max() - G::min()) / 2);
  return R(g() - G::min()) <= half ? Conjugate::plus : Conjugate::minus;
}

template <class T> struct FragmentationCheck {
  FractureMode mode = FractureMode::none;
  T margin = T(0);         ///< [Pa] margin of the mode that fired; with none, the larger (nearer) of the two
  T tensile_margin = T(0); ///< sigma_max - sigma_T [Pa]
  T shear_margin = T(0);   ///< N_phi sigma_max - sigma_min - sigma_c [Pa] (seed 000 eq 6)
  Status status = Status::ok;
  bool fires() const noexcept { return mode != FractureMode::none; }
};

template <class T> struct FracturePlane2 {
  T trace_angle = T(0);           ///< [rad] in (-pi/2, pi/2], angle of the plane's trace from +x
  Vec2<T> normal = Vec2<T>(0, 1); ///< unit normal = trace direction turned by +pi/2
  Status status = Status::ok;
};

template <class T> struct FracturePlane3 {
  Vec3<T> normal = Vec3<T>::UnitX(); ///< unit normal (its sign carries no meaning)
  Status status = Status::ok;
};

template <class P> struct ConjugatePair {
  P plus, minus;
};

/// A check together with the plane it selected (the plane is meaningful only if it fired).
template <class T, class Plane> struct Fragmentation {
  FragmentationCheck<T> check;
  Plane plane;
};

template <class T> class FragmentationCriterion {
public:
  using scalar_type = T;

  /// c [Pa] cohesion in [1e-3, 1e11] Pa; phi [rad] friction angle in [0, pi/2); sigma_T [Pa]
  /// tensile strength in [1e-3, 1e11] Pa (the reference value; a size-dependent one can be passed
  /// to each check). Ranges: core/range.hpp.
  static FragmentationCriterion make(T c, T phi, T sigma_T) {
    range::strength("c", c);
    range::friction_angle("phi", phi);
    range::strength("sigma_T", sigma_T);
    return FragmentationCriterion(c, phi, sigma_T);
  }

  T cohesion() const noexcept { return c_; }               ///< c [Pa]
  T friction_angle() const noexcept { return phi_; }       ///< phi [rad]
  T tensile_strength() const noexcept { return sigma_T_; } ///< sigma_T [Pa]
  T compressive_strength() const noexcept { return sigma_c_; } ///< sigma_c [Pa], seed 000 eq 7
  T passive() const noexcept { return N_phi_; }            ///< N_phi = tan^2(pi/4 + phi/2) [-]
  T plane_angle() const noexcept { return beta_; }         ///< beta = pi/4 - phi/2 [rad], seed 000 eq 8

  // ---- criteria -------------------------------------------------------------------------

  /// Both criteria from the extreme principal stresses s_max >= s_min [Pa] (tension positive)
  /// and a tensile strength sigma_T [Pa] (pass a size-dependent value, see size_effect.hpp).
  FragmentationCheck<T> check_principal(T s_max, T s_min, T sigma_T) const noexcept {
    FragmentationCheck<T> r;
    if (!(std::isfinite(s_max) && std::isfinite(s_min) && std::isfinite(sigma_T))) {
      r.status = Status::non_finite_input;
      return r;
    }
    r.tensile_margin = s_max - sigma_T;
    r.shear_margin = N_phi_ * s_max - s_min - sigma_c_; // seed 000 eq 6, converted to tension positive
    if (!(std::isfinite(r.tensile_margin) && std::isfinite(r.shear_margin))) { // stresses near T's max overflow
      r = {};
      r.status = Status::out_of_range;
      return r;
    }
    if (r.tensile_margin >= T(0)) {
      r.mode = FractureMode::tensile;
      r.margin = r.tensile_margin;
    } else if (r.shear_margin >= T(0)) {
      r.mode = FractureMode::compressive_shear;
      r.margin = r.shear_margin;
    } else {
      r.margin = std::max(r.tensile_margin, r.shear_margin); // the nearer one, in Pa
    }
    return r;
  }

  /// 3D check of a Mandel stress [Pa] with the reference sigma_T.
  FragmentationCheck<T> check(const Sym6<T>& stress) const noexcept { return check(stress, sigma_T_); }

  /// 3D check with a given tensile strength sigma_T [Pa].
  FragmentationCheck<T> check(const Sym6<T>& stress, T sigma_T) const noexcept {
    if (!stress.allFinite()) return check_principal(std::numeric_limits<T>::quiet_NaN(), T(0), sigma_T);
    const Vec3<T> p = principal_values(stress);
    return check_principal(p[0], p[2], sigma_T);
  }

  /// 2D check (seed 000's floe): the in-plane principal stresses only.
  FragmentationCheck<T> check(const InPlaneStress<T>& s) const noexcept { return check(s, sigma_T_); }

  FragmentationCheck<T> check(const InPlaneStress<T>& s, T sigma_T) const noexcept {
    if (!(std::isfinite(s.xx) && std::isfinite(s.yy) && std::isfinite(s.xy)))
      return check_principal(std::numeric_limits<T>::quiet_NaN(), T(0), sigma_T);
    const Vec2<T> p = principal_values_2d(s.xx, s.yy, s.xy);
    return check_principal(p[0], p[1], sigma_T);
  }

  // ---- planes in 2D (x-y) ---------------------------------------------------------------

  /// The tensile plane, seed 000 eq 9: trace along the most compressive in-plane direction.
  FracturePlane2<T> tensile_plane(const InPlaneStress<T>& s) const noexcept {
    const Orientation2 o = compressive_direction(s);
    return plane2(o.angle, o.status);
  }

  /// Both conjugate compressive-shear planes, seed 000 eq 8: traces at theta_p +- beta.
  ConjugatePair<FracturePlane2<T>> compressive_shear_planes(const InPlaneStress<T>& s) const noexcept {
    const Orientation2 o = compressive_direction(s);
    return {plane2(o.angle + beta_, o.status), plane2(o.angle - beta_, o.status)};
  }

  FracturePlane2<T> compressive_shear_plane(const InPlaneStress<T>& s, Conjugate which) const noexcept {
    const Orientation2 o = compressive_direction(s);
    return plane2(which == Conjugate::plus ? o.angle + beta_ : o.angle - beta_, o.status);
  }

  /// The plane of a mode (none gives the tensile plane's orientation, for plotting).
  FracturePlane2<T> plane(const InPlaneStress<T>& s, FractureMode mode, Conjugate which) const noexcept {
    return mode == FractureMode::compressive_shear ? compressive_shear_plane(s, which) : tensile_plane(s);
  }

  /// Check and plane in one call; `u` in [0, 1) chooses the conjugate (u < 1/2: +). The
  /// plane is selected only when the check fires (otherwise it is the default, with the
  /// check's status).
  Fragmentation<T, FracturePlane2<T>> fragment(const InPlaneStress<T>& s, T sigma_T, T u) const noexcept {
    return fragment(s, sigma_T, conjugate_from_uniform(u));
  }

  Fragmentation<T, FracturePlane2<T>> fragment(const InPlaneStress<T>& s, T sigma_T, Conjugate which) const noexcept {
    Fragmentation<T, FracturePlane2<T>> r{check(s, sigma_T), {}};
    if (r.check.fires()) r.plane = plane(s, r.check.mode, which);
    else r.plane.status = r.check.status;
    return r;
  }

  /// With the caller's generator, drawn from only when a compressive-shear plane is chosen.
  template <std::uniform_random_bit_generator G>
  Fragmentation<T, FracturePlane2<T>> fragment(const InPlaneStress<T>& s, T sigma_T, G& g) const {
    Fragmentation<T, FracturePlane2<T>> r{check(s, sigma_T), {}};
    if (r.check.mode == FractureMode::compressive_shear) r.plane = compressive_shear_plane(s, conjugate_from(g));
    else if (r.check.fires()) r.plane = tensile_plane(s);
    else r.plane.status = r.check.status;
    return r;
  }

  // ---- planes in 3D ---------------------------------------------------------------------

  /// The tensile plane: normal along the most tensile principal direction.
  FracturePlane3<T> tensile_plane(const Sym6<T>& stress) const noexcept {
    if (!stress.allFinite()) return {Vec3<T>::UnitX(), Status::non_finite_input};
    return tensile_plane(principal(stress));
  }

  /// The same from principal values and directions the caller already has (icefrac::principal).
  FracturePlane3<T> tensile_plane(const Principal<T>& p) const noexcept {
    FracturePlane3<T> r;
    r.normal = p.directions.col(0);
    r.status = separated(p.values[0], p.values[1], p.values) ? Status::ok : Status::degenerate;
    return r;
  }

  /// The two conjugate compressive-shear planes: each contains the intermediate principal
  /// direction e2, and its in-plane direction cos(beta) e3 +- sin(beta) e1 makes +-beta with
  /// the most compressive direction e3, so the normal is cos(beta) e1 -+ sin(beta) e3.
  ConjugatePair<FracturePlane3<T>> compressive_shear_planes(const Sym6<T>& stress) const noexcept {
    if (!stress.allFinite()) {
      ConjugatePair<FracturePlane3<T>> r;
      r.plus.status = r.minus.status = Status::non_finite_input;
      return r;
    }
    return compressive_shear_planes(principal(stress));
  }

  ConjugatePair<FracturePlane3<T>> compressive_shear_planes(const Principal<T>& p) const noexcept {
    ConjugatePair<FracturePlane3<T>> r;
    const Vec3<T> e1 = p.directions.col(0), e3 = p.directions.col(2);
    const bool ok = separated(p.values[0], p.values[1], p.values) && separated(p.values[1], p.values[2], p.values);
    r.plus.normal = cos_beta_ * e1 - sin_beta_ * e3;
    r.minus.normal = cos_beta_ * e1 + sin_beta_ * e3;
    r.plus.status = r.minus.status = ok ? Status::ok : Status::degenerate;
    return r;
  }

  FracturePlane3<T> compressive_shear_plane(const Sym6<T>& stress, Conjugate which) const noexcept {
    const auto pair = compressive_shear_planes(stress);
    return which == Conjugate::plus ? pair.plus : pair.minus;
  }

  FracturePlane3<T> plane(const Sym6<T>& stress, FractureMode mode, Conjugate which) const noexcept {
    return mode == FractureMode::compressive_shear ? compressive_shear_plane(stress, which) : tensile_plane(stress);
  }

  FracturePlane3<T> plane(const Principal<T>& p, FractureMode mode, Conjugate which) const noexcept {
    if (mode != FractureMode::compressive_shear) return tensile_plane(p);
    const auto pair = compressive_shear_planes(p);
    return which == Conjugate::plus ? pair.plus : pair.minus;
  }

  /// Check and plane in one call, sharing one eigen-decomposition; `u` in [0, 1) chooses the
  /// conjugate (u < 1/2: +). The plane is meaningful only when the check fires.
  Fragmentation<T, FracturePlane3<T>> fragment(const Sym6<T>& stress, T sigma_T, T u) const noexcept {
    return fragment(stress, sigma_T, conjugate_from_uniform(u));
  }

  /// With the caller's generator, drawn from only when a compressive-shear plane is chosen.
  template <std::uniform_random_bit_generator G>
  Fragmentation<T, FracturePlane3<T>> fragment(const Sym6<T>& stress, T sigma_T, G& g) const {
    return fragment_with(stress, sigma_T, [&g] { return conjugate_from(g); });
  }

  Fragmentation<T, FracturePlane3<T>> fragment(const Sym6<T>& stress, T sigma_T, Conjugate which) const noexcept {
    return fragment_with(stress, sigma_T, [which]() noexcept { return which; });
  }

private:
  template <class Choose>
  Fragmentation<T, FracturePlane3<T>> fragment_with(const Sym6<T>& stress, T sigma_T, Choose&& choose) const
      noexcept(noexcept(choose())) {
    Fragmentation<T, FracturePlane3<T>> r{};
    if (!stress.allFinite()) {
      r.check = check_principal(std::numeric_limits<T>::quiet_NaN(), T(0), sigma_T);
      r.plane.status = r.check.status;
      return r;
    }
    const Principal<T> p = principal(stress); // one decomposition for the check and the plane
    r.check = check_principal(p.values[0], p.values[2], sigma_T);
    if (r.check.mode == FractureMode::compressive_shear) r.plane = plane(p, r.check.mode, choose());
    else if (r.check.fires()) r.plane = tensile_plane(p);
    else r.plane.status = r.check.status;
    return r;
  }

  FragmentationCriterion(T c, T phi, T sigma_T)
      : c_(c), phi_(phi), sigma_T_(sigma_T), sigma_c_(compressive_strength_tan_form(c, phi)), N_phi_(passive_coefficient(phi)),
        beta_(pi<T> / T(4) - phi / T(2)), cos_beta_(std::cos(beta_)), sin_beta_(std::sin(beta_)) {}

  /// Relative gap below which two principal stresses count as equal (orientation undefined).
  static constexpr T gap_tolerance = T(64) * std::numeric_limits<T>::epsilon();

  static bool separated(T a, T b, const Vec3<T>& values) noexcept {
    return a - b > gap_tolerance * values.cwiseAbs().maxCoeff();
  }

  struct Orientation2 {
    T angle;
    Status status;
  };

  /// theta_p, the direction of the most compressive in-plane stress (seed 000's sigma_1):
  /// eq 8-9 print atan((sigma_1 - sigma_xx)/sigma_xy), compression positive, which is singular
  /// at sigma_xy = 0. The same angle (mod pi) is 1/2 atan2(2 sigma_xy, sigma_xx - sigma_yy) in
  /// compression-positive components, i.e. 1/2 atan2(-2 s_xy, s_yy - s_xx) here: well defined
  /// whenever the two in-plane principal stresses differ.
  static Orientation2 compressive_direction(const InPlaneStress<T>& s) noexcept {
    if (!(std::isfinite(s.xx) && std::isfinite(s.yy) && std::isfinite(s.xy))) return {T(0), Status::non_finite_input};
    const T radius = std::hypot((s.xx - s.yy) / T(2), s.xy);
    const T scale = std::max({std::abs(s.xx), std::abs(s.yy), std::abs(s.xy)});
    if (!(radius > gap_tolerance * scale)) return {T(0), Status::degenerate}; // equal principal stresses
    return {std::atan2(T(-2) * s.xy, s.yy - s.xx) / T(2), Status::ok};           // seed 000 eq 8-9
  }

  /// Wraps a trace angle to (-pi/2, pi/2] and builds the plane.
  static FracturePlane2<T> plane2(T angle, Status status) noexcept {
    if (angle > pi<T> / T(2)) angle -= pi<T>;
    if (angle <= -pi<T> / T(2)) angle += pi<T>;
    FracturePlane2<T> p;
    p.trace_angle = angle;
    p.normal = Vec2<T>(-std::sin(angle), std::cos(angle));
    p.status = status;
    return p;
  }

  T c_;         ///< [Pa]
  T phi_;       ///< [rad]
  T sigma_T_;   ///< [Pa]
  T sigma_c_;   ///< [Pa]
  T N_phi_;     ///< [-]
  T beta_;      ///< [rad]
  T cos_beta_;  ///< [-]
  T sin_beta_;  ///< [-]
};

} // namespace icefrac
