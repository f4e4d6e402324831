#pragma once
// Mohr-Coulomb yield surface with the Lode angle, seed 000 eq 4-5, tension positive:
//   F = (I1/3) sin(phi) + sqrt(J2) K(theta) - c cos(phi),  K = cos(theta) - sin(theta) sin(phi)/sqrt(3)
// with the standard J2 = s:s/2 and J3 = det(s) (seed 000 eq 5 prints both wrongly, see
// docs/references.md) and the sine Lode convention of docs/conventions.md. With these, eq 4 is
// exactly the principal-stress form (docs/derivations.md, "Mohr-Coulomb in principal stresses")
//   F = (sigma_1 - sigma_3)/2 + (sigma_1 + sigma_3)/2 sin(phi) - c cos(phi).
// The surface has corners at theta = +-pi/6, where uniaxial and triaxial compression (+pi/6) and
// uniaxial tension (-pi/6) sit. Two corner policies, two types sharing MohrCoulombParameters:
//   MohrCoulomb<T, SharpCorners>: the exact pyramid; gradients from the principal form, and the
//                 integrator returns to planes, edges (Koiter) and the apex in closed form.
//   MohrCoulomb<T, AbboSloan>: the C2 three-term rounding K = A + B sin3t + C sin^2 3t beyond the
//                 transition angle (Abbo, Lyamin, Sloan & Hambleton 2011, as in TFEL and MOOSE)
//                 and the hyperbolic apex sqrt(J2 K^2 + a^2 sin^2 phi) (apex moves to c cot(phi) - a).
// They are two specialisations rather than one class switching on the tag in every member: the
// two share only their parameters, and each offers the principal-space part the return needs
// (planes for the pyramid, a smooth part for the rounded cone) and nothing it cannot honour (the
// rounded surface has no planes and no exact principal_value).
// A dilation angle psi <= phi gives the non-associated potential G (phi replaced by psi); for the
// rounded surface G's apex term is chosen so that the apices of F and G coincide (as TFEL does).
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/angle.hpp"
#include "icefrac/core/eigen_derivatives.hpp"
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace icefrac {

/// Corner policy: the exact pyramid, handled as a multi-surface (Koiter) surface.
struct SharpCorners {};
/// Corner policy: Abbo-Sloan C2 Lode rounding and hyperbolic apex rounding.
struct AbboSloan {};

/// Parameters of the AbboSloan policy.
template <class T> struct Rounding {
  T transition_angle = deg(T(25)); ///< theta_T [rad] in (0, pi/6): MC for |theta| <= theta_T
  T apex = T(0);                   ///< a [Pa] in [0, c cot(phi)]: hyperbolic apex rounding (TFEL's a)
};

/// K(theta) of seed 000 eq 4 for one friction-like angle (sin_angle = sin(phi) for F, sin(psi)
/// for G): cos(theta) - sin(theta) sin_angle / sqrt(3), theta [rad] in [-pi/6, pi/6].
template <class T> T mohr_coulomb_lode(T theta, T sin_angle) noexcept {
  return std::cos(theta) - std::sin(theta) * sin_angle / std::sqrt(T(3));
}
/// dK/dtheta of mohr_coulomb_lode.
template <class T> T mohr_coulomb_lode_derivative(T theta, T sin_angle) noexcept {
  return -std::sin(theta) - std::cos(theta) * sin_angle / std::sqrt(T(3));
}

/// K = A + B x + C x^2 with x = sin(3 theta), the Abbo-Sloan rounding beyond the transition angle.
template <class T> struct AbboSloanCoefficients {
  T A, B, C; ///< [-]
};

/// The coefficients that make the rounded K meet mohr_coulomb_lode with equal value, slope and
/// curvature at theta = +theta_T (side > 0, the triaxial-compression side) or -theta_T (side < 0)
/// (Abbo, Lyamin, Sloan & Hambleton 2011; docs/derivations.md, "Abbo-Sloan coefficients").
/// theta_T [rad] in (0, pi/6).
template <class T> AbboSloanCoefficients<T> abbo_sloan_coefficients(T sin_angle, T theta_T, int side) noexcept {
  const T t = side > 0 ? theta_T : -theta_T;
  const T c3 = std::cos(T(3) * t), x = std::sin(T(3) * t);
  const T k = mohr_coulomb_lode(t, sin_angle), k1 = mohr_coulomb_lode_derivative(t, sin_angle), k2 = -k; // K'' = -K
  // dK/dt = 3 cos3t dK/dx, d2K/dt2 = 9 cos^2 3t d2K/dx2 - 9 sin3t dK/dx
  AbboSloanCoefficients<T> r;
  r.C = (k2 + T(3) * x * k1 / c3) / (T(18) * c3 * c3);
  r.B = k1 / (T(3) * c3) - T(2) * r.C * x;
  r.A = k - r.B * x - r.C * x * x;
  return r;
}

/// The Lode function K of one friction-like angle with the Abbo-Sloan rounding, as a function of
/// x = sin(3 theta), with its first two derivatives in x: plain mohr_coulomb_lode for
/// |theta| <= theta_T, the quadratic of abbo_sloan_coefficients beyond.
template <class T> struct AbboSloanLode {
  T sin_angle = 0;   ///< sin(phi) or sin(psi)
  T x_T = 1;         ///< sin(3 theta_T); |x| <= x_T is plain MC
  T sin_T = T(0.5);  ///< sin(theta_T): the same bound on sin(theta)
  T A[2]{}, B[2]{}, C[2]{}; ///< rounding coefficients, [0] for theta > theta_T, [1] for theta < -theta_T

  /// sin_angle in [0, 1), theta_T [rad] in (0, pi/6).
  static AbboSloanLode make(T sin_angle, T theta_T) noexcept {
    AbboSloanLode f;
    f.sin_angle = sin_angle;
    f.x_T = std::sin(T(3) * theta_T);
    f.sin_T = std::sin(theta_T);
    for (int side = 0; side < 2; ++side) {
      const auto k = abbo_sloan_coefficients(sin_angle, theta_T, side == 0 ? 1 : -1);
      f.A[side] = k.A;
      f.B[side] = k.B;
      f.C[side] = k.C;
    }
    return f;
  }

  /// K at a Lode angle theta [rad] in [-pi/6, pi/6].
  T operator()(T theta) const noexcept {
    T g, g1, g2;
    eval(std::sin(T(3) * theta), g, g1, g2);
    return g;
  }

  /// K, dK/dx, d2K/dx2 at x = sin(3 theta).
  void eval(T x, T& g, T& g1, T& g2) const noexcept {
    if (std::abs(x) <= x_T) {
      const T c3 = std::sqrt(std::max(T(1) - x * x, T(0))); // >= cos(3 theta_T) > 0
      const T t = std::asin(x) / T(3);
      const T k = mohr_coulomb_lode(t, sin_angle), k1 = mohr_coulomb_lode_derivative(t, sin_angle);
      g = k;
      g1 = k1 / (T(3) * c3);
      g2 = -k / (T(9) * c3 * c3) + k1 * x / (T(3) * c3 * c3 * c3);
    } else {
      const int side = x > T(0) ? 0 : 1;
      g = A[side] + (B[side] + C[side] * x) * x;
      g1 = B[side] + T(2) * C[side] * x;
      g2 = T(2) * C[side];
    }
  }

  /// max of K over theta in [-pi/6, pi/6] (for the circumscribed-cone bound).
  T max_value() const noexcept {
    const T s = sin_angle;
    const T t_peak = std::atan(-s / std::sqrt(T(3))); // in [-pi/6, 0]
    const T theta_T = std::asin(x_T) / T(3);
    T m = std::max(mohr_coulomb_lode(theta_T, s), mohr_coulomb_lode(-theta_T, s));
    if (std::abs(t_peak) <= theta_T) m = std::max(m, mohr_coulomb_lode(t_peak, s));
    for (int side = 0; side < 2; ++side) {
      const T lo = side == 0 ? x_T : T(-1), hi = side == 0 ? T(1) : -x_T;
      auto q = [&](T x) { return A[side] + (B[side] + C[side] * x) * x; };
      m = std::max({m, q(lo), q(hi)});
      if (C[side] != T(0)) {
        const T xv = -B[side] / (T(2) * C[side]);
        if (xv > lo && xv < hi) m = std::max(m, q(xv));
      }
    }
    return m;
  }
};

namespace detail {

/// R(J2, J3) = sqrt(J2 K(x)^2 + b^2) and its derivatives in the scale-free invariants
/// J2^ = J2/scale^2, J3^ = J3/scale^3 (scale = the largest deviator component), so that
/// gradient = r2 s^ + r3 t^ and hessian = (r2 P + r3 T4^ + r22 s^s^ + r23 (s^t^ + t^s^) + r33 t^t^)/scale.
template <class T> struct RoundedChain {
  T rho, r2, r3, r22, r23, r33;

  static RoundedChain make(const AbboSloanLode<T>& lode, T j2, T j3, T b_hat) noexcept {
    RoundedChain c{};
    const T x = sin3_lode_from(j2, j3);
    T g, g1, g2;
    lode.eval(x, g, g1, g2);
    const T sq = std::sqrt(j2);
    const T x2 = T(-1.5) * x / j2;                 // dx/dJ2
    const T x3 = T(-1.5) * std::sqrt(T(3)) / (j2 * sq); // dx/dJ3
    const T q = j2 * g * g;
    const T q2 = g * g - T(3) * x * g * g1;
    const T q3 = T(2) * j2 * g * g1 * x3;
    const T w = g * g1 + T(3) * x * (g1 * g1 + g * g2);
    const T q22 = -w * x2, q23 = -w * x3, q33 = T(2) * j2 * (g1 * g1 + g * g2) * x3 * x3;
    c.rho = std::sqrt(q + b_hat * b_hat);
    const T h = T(1) / (T(2) * c.rho), h3 = T(1) / (T(4) * c.rho * c.rho * c.rho);
    c.r2 = q2 * h;
    c.r3 = q3 * h;
    c.r22 = q22 * h - q2 * q2 * h3;
    c.r23 = q23 * h - q2 * q3 * h3;
    c.r33 = q33 * h - q3 * q3 * h3;
    return c;
  }
};

} // namespace detail

/// The parameters both corner policies share, validated once: c [Pa] cohesion >= 0, phi [rad]
/// friction angle in [0, pi/2), psi [rad] dilation angle in [0, phi].
template <class T> class MohrCoulombParameters {
public:
  MohrCoulombParameters(T c, T phi, T psi) {
    range::strength_or_zero("c", c); // physical ranges: core/range.hpp
    range::friction_angle("phi", phi);
    check::closed("psi", psi, T(0), phi, "[0, phi] rad");
    c_ = c;
    phi_ = phi;
    psi_ = psi;
    sin_phi_ = std::sin(phi);
    cos_phi_ = std::cos(phi);
    sin_psi_ = std::sin(psi);
    k_ = c * cos_phi_;
    apex_ = sin_phi_ > T(0) ? c * cos_phi_ / sin_phi_ : std::numeric_limits<T>::infinity();
  }

  T cohesion() const noexcept { return c_; }        ///< c [Pa]
  T friction_angle() const noexcept { return phi_; } ///< phi [rad]
  T dilation_angle() const noexcept { return psi_; } ///< psi [rad]
  T sin_phi() const noexcept { return sin_phi_; }
  T cos_phi() const noexcept { return cos_phi_; }
  T sin_psi() const noexcept { return sin_psi_; }
  /// psi = phi: G = F + const, the integrator evaluates one of them
  bool associated() const noexcept { return psi_ == phi_; }
  /// Mean stress of the apex [Pa]: c cot(phi) (minus a when rounded); +inf for phi = 0.
  T apex_mean_stress() const noexcept { return apex_; }
  /// Uniaxial compressive strength 2 c cos(phi)/(1 - sin(phi)) [Pa] (seed 000 eq 7 sigma_c).
  T uniaxial_compressive_strength() const noexcept { return T(2) * k_ / (T(1) - sin_phi_); }

protected:
  /// c [Pa] >= 0 changed and the terms derived from it, the angles kept (a softening surface
  /// at its current cohesion: no trigonometry, no validation, so it is cheap and cannot throw).
  void set_cohesion(T c) noexcept {
    c_ = c;
    k_ = c * cos_phi_;
    apex_ = sin_phi_ > T(0) ? c * cos_phi_ / sin_phi_ : std::numeric_limits<T>::infinity();
  }

  T c_ = 0, phi_ = 0, psi_ = 0;              // [Pa], [rad], [rad]
  T sin_phi_ = 0, cos_phi_ = 1, sin_psi_ = 0;
  T k_ = 0;                                  // c cos(phi) [Pa]
  T apex_ = 0;                               // [Pa]
};

/// MohrCoulomb<T, SharpCorners> or MohrCoulomb<T, AbboSloan>.
template <class T, class Corners = SharpCorners> class MohrCoulomb {
  static_assert(!std::is_same_v<Corners, Corners>, "MohrCoulomb corner policy: SharpCorners or AbboSloan");
};

/// The exact pyramid, a multi-surface (Koiter) surface of three planes near the sorted sextant.
template <class T> class MohrCoulomb<T, SharpCorners> : public MohrCoulombParameters<T> {
  using P = MohrCoulombParameters<T>;

public:
  using scalar_type = T;
  using corner_policy = SharpCorners;
  static constexpr int plane_count = 3;
  static constexpr bool has_smooth_part = false;

  /// c [Pa] cohesion >= 0, phi [rad] friction angle in [0, pi/2), associated flow (psi = phi).
  MohrCoulomb(T c, T phi) : MohrCoulomb(c, phi, phi) {}
  /// c [Pa] >= 0, phi [rad] in [0, pi/2), psi [rad] dilation angle in [0, phi].
  MohrCoulomb(T c, T phi, T psi) : P(c, phi, psi) {
    k_max_ = std::sqrt(T(1) + this->sin_phi_ * this->sin_phi_ / T(3)); // max of cos t - sin t sin(phi)/sqrt3
  }

  /// The same surface with cohesion c [Pa] >= 0 (the caller keeps c in range; SofteningMohrCoulomb).
  MohrCoulomb with_cohesion(T c) const noexcept {
    MohrCoulomb m = *this;
    m.set_cohesion(c);
    return m;
  }

  /// F from the principal values.
  T value(const Sym6<T>& sigma) const noexcept { return principal_value(principal_values(sigma)); }

  /// F of principal stresses (sorted, sigma_1 >= sigma_2 >= sigma_3).
  T principal_value(const Vec3<T>& p) const noexcept {
    return T(0.5) * ((T(1) + this->sin_phi_) * p[0] - (T(1) - this->sin_phi_) * p[2]) - this->k_;
  }

  /// Upper bound of F from the circumscribed Drucker-Prager cone: I1/3 sin(phi) + sqrt(J2) K_max - c cos(phi).
  T upper_bound(const Sym6<T>& sigma) const noexcept {
    return trace(sigma) / T(3) * this->sin_phi_ + std::sqrt(J2(sigma)) * k_max_ - this->k_;
  }

  ValueGradient<T> value_gradient(const Sym6<T>& sigma) const noexcept {
    const auto p = principal(sigma);
    return {principal_value(p.values), plane_gradient(this->sin_phi_, p)};
  }

  /// Value, gradient and second derivative. There is no second derivative on the edges: there
  /// the tied pair's term is left out (and it grows like 1/gap near them).
  ValueGradientHessian<T> value_gradient_hessian(const Sym6<T>& sigma) const noexcept {
    const auto p = principal(sigma);
    return {principal_value(p.values), plane_gradient(this->sin_phi_, p), plane_hessian(this->sin_phi_, p)};
  }

  /// dG/dsigma of the flow potential (phi replaced by psi).
  Sym6<T> potential_gradient(const Sym6<T>& sigma) const noexcept {
    return plane_gradient(this->sin_psi_, principal(sigma));
  }

  /// G (up to a constant), dG/dsigma and d2G/dsigma2.
  ValueGradientHessian<T> potential_gradient_hessian(const Sym6<T>& sigma) const noexcept {
    const auto p = principal(sigma);
    const T s = this->sin_psi_;
    return {T(0.5) * ((T(1) + s) * p.values[0] - (T(1) - s) * p.values[2]), plane_gradient(s, p), plane_hessian(s, p)};
  }

  /// The pyramid near the sorted sextant: plane 0 is the main plane (sigma_1, sigma_3),
  /// plane 1 its triaxial-compression neighbour (sigma_2 as the largest), plane 2 its
  /// triaxial-extension neighbour (sigma_2 as the smallest).
  PrincipalPlane<T> plane(int i) const noexcept {
    const T a = T(0.5) * (T(1) + this->sin_phi_), b = T(-0.5) * (T(1) - this->sin_phi_);
    const T ga = T(0.5) * (T(1) + this->sin_psi_), gb = T(-0.5) * (T(1) - this->sin_psi_);
    switch (i) {
    case 1: return {Vec3<T>(0, a, b), Vec3<T>(0, ga, gb), this->k_};
    case 2: return {Vec3<T>(a, b, 0), Vec3<T>(ga, gb, 0), this->k_};
    default: return {Vec3<T>(a, 0, b), Vec3<T>(ga, 0, gb), this->k_};
    }
  }

  /// An edge plane (1 or 2) is only active together with the main plane 0.
  static constexpr bool plausible_active_set(unsigned mask) noexcept { return (mask & 6u) == 0u || (mask & 1u); }

private:
  static Sym6<T> plane_gradient(T s, const Principal<T>& p) noexcept {
    // n = (1 + sin)/2 v1 (x) v1 - (1 - sin)/2 v3 (x) v3 (docs/derivations.md). On an edge (a tie
    // to rounding) the eigenvectors of the tied pair are arbitrary: take the mean of the two
    // planes' normals, the symmetric element of the subdifferential, independent of that choice.
    const Vec3<T>& v = p.values;
    const T tie = T(1024) * std::numeric_limits<T>::epsilon() * (std::abs(v[0]) + std::abs(v[2]));
    Sym6<T> hi = mandel_dyad<T>(p.directions.col(0)), lo = mandel_dyad<T>(p.directions.col(2));
    if (v[0] - v[1] <= tie && v[1] - v[2] > tie) hi = (hi + mandel_dyad<T>(p.directions.col(1))) / T(2);
    if (v[1] - v[2] <= tie && v[0] - v[1] > tie) lo = (lo + mandel_dyad<T>(p.directions.col(1))) / T(2);
    return T(0.5) * (T(1) + s) * hi - T(0.5) * (T(1) - s) * lo;
  }
  static Mat6<T> plane_hessian(T s, const Principal<T>& p) noexcept {
    return T(0.5) * (T(1) + s) * eigenvalue_hessian(0, p) - T(0.5) * (T(1) - s) * eigenvalue_hessian(2, p);
  }

  T k_max_ = 1; // max_theta K
};

/// The Abbo-Sloan rounded surface: smooth in the Lode angle and at the apex.
template <class T> class MohrCoulomb<T, AbboSloan> : public MohrCoulombParameters<T> {
  using P = MohrCoulombParameters<T>;

public:
  using scalar_type = T;
  using corner_policy = AbboSloan;
  static constexpr int plane_count = 0;
  static constexpr bool has_smooth_part = true;

  /// c [Pa] cohesion >= 0, phi [rad] friction angle in [0, pi/2), associated flow (psi = phi).
  MohrCoulomb(T c, T phi, Rounding<T> r = {}) : MohrCoulomb(c, phi, phi, r) {}

  /// c [Pa] >= 0, phi [rad] in [0, pi/2), psi [rad] dilation angle in [0, phi], rounding r.
  MohrCoulomb(T c, T phi, T psi, Rounding<T> r = {}) : P(c, phi, psi) {
    const T sin_phi = this->sin_phi_, sin_psi = this->sin_psi_;
    check::open("transition_angle", r.transition_angle, T(0), pi<T> / T(6), "(0, pi/6) rad");
    check::require(std::isfinite(r.apex) && r.apex >= T(0) && (sin_phi == T(0) || r.apex <= this->apex_), "apex", r.apex,
                   "[0, c cot(phi)] Pa");
    rounding_ = r;
    lode_F_ = AbboSloanLode<T>::make(sin_phi, r.transition_angle);
    lode_G_ = AbboSloanLode<T>::make(sin_psi, r.transition_angle);
    b_F_ = r.apex * sin_phi;
    // G's apex at F's: b_G = c cos(psi) - (c cot(phi) - a) sin(psi) = c sin(phi - psi)/sin(phi) + a sin(psi)
    b_G_ = psi == phi ? b_F_ : c * std::sin(phi - psi) / sin_phi + r.apex * sin_psi;
    k_max_ = lode_F_.max_value();
    this->apex_ -= sin_phi > T(0) ? r.apex : T(0);
  }

  Rounding<T> rounding() const noexcept { return rounding_; }
  /// K(x) of F (phi) and of G (psi), with the coefficients of the rounding.
  const AbboSloanLode<T>& yield_lode() const noexcept { return lode_F_; }
  const AbboSloanLode<T>& potential_lode() const noexcept { return lode_G_; }

  /// F from the rounded invariant form.
  T value(const Sym6<T>& sigma) const noexcept {
    T scale;
    const Sym6<T> s = detail::scaled_deviator(sigma, scale);
    return trace(sigma) / T(3) * this->sin_phi_ + rounded_radius(lode_F_, s, scale, b_F_) - this->k_;
  }

  /// Upper bound of F from the circumscribed Drucker-Prager cone: I1/3 sin(phi) + sqrt(J2) K_max + b - c cos(phi).
  T upper_bound(const Sym6<T>& sigma) const noexcept {
    return trace(sigma) / T(3) * this->sin_phi_ + std::sqrt(J2(sigma)) * k_max_ + b_F_ - this->k_;
  }

  ValueGradient<T> value_gradient(const Sym6<T>& sigma) const noexcept {
    const auto d = rounded_derivatives<false>(lode_F_, this->sin_phi_, b_F_, sigma);
    return {d.value - this->k_, d.gradient};
  }

  ValueGradientHessian<T> value_gradient_hessian(const Sym6<T>& sigma) const noexcept {
    auto d = rounded_derivatives<true>(lode_F_, this->sin_phi_, b_F_, sigma);
    d.value -= this->k_;
    return d;
  }

  /// dG/dsigma of the flow potential (phi replaced by psi).
  Sym6<T> potential_gradient(const Sym6<T>& sigma) const noexcept {
    return rounded_derivatives<false>(lode_G_, this->sin_psi_, b_G_, sigma).gradient;
  }

  /// G (up to a constant), dG/dsigma and d2G/dsigma2.
  ValueGradientHessian<T> potential_gradient_hessian(const Sym6<T>& sigma) const noexcept {
    return rounded_derivatives<true>(lode_G_, this->sin_psi_, b_G_, sigma);
  }

  /// The rounded surface in principal space: F, dF/dsigma_p, d2F/dsigma_p2.
  PrincipalDerivatives<T> smooth_yield(const Vec3<T>& p) const noexcept {
    auto d = principal_rounded<true>(lode_F_, this->sin_phi_, b_F_, p);
    d.value -= this->k_;
    return d;
  }
  /// smooth_yield(p).value without the derivatives (the yield checks).
  T smooth_yield_value(const Vec3<T>& p) const noexcept {
    return principal_rounded<false>(lode_F_, this->sin_phi_, b_F_, p).value - this->k_;
  }
  PrincipalDerivatives<T> smooth_potential(const Vec3<T>& p) const noexcept {
    return principal_rounded<true>(lode_G_, this->sin_psi_, b_G_, p);
  }

  /// Within the transition angle F and G are hyperbolas over L . p (within_transition below):
  /// F = sin(phi) mean + sqrt(L^2 + b_F^2) - c cos(phi), G with psi and b_G.
  SmoothHyperbola<T> smooth_hyperbola(const Vec3<T>& p) const noexcept {
    SmoothHyperbola<T> h;
    const T mean = (p[0] + p[1] + p[2]) / T(3);
    Vec3<T> s = p - Vec3<T>::Constant(mean);
    const T scale = s.cwiseAbs().maxCoeff();
    if (!(scale > T(0))) return h;
    s /= scale;
    int hi, mid, lo;
    if (!within_transition(s, s.squaredNorm() / T(2), lode_F_.sin_T, hi, mid, lo)) return h;
    h.valid = true;
    h.l = linear_lode_direction(this->sin_phi_, hi, mid, lo);
    h.l_g = linear_lode_direction(this->sin_psi_, hi, mid, lo);
    h.s = this->sin_phi_;
    h.b = b_F_;
    h.k = this->k_;
    h.s_g = this->sin_psi_;
    h.b_g = b_G_;
    return h;
  }

private:
  /// sqrt(J2 K^2 + b^2) from a scaled deviator (s = s^ scale).
  static T rounded_radius(const AbboSloanLode<T>& lode, const Sym6<T>& s_hat, T scale, T b) noexcept {
    if (!(scale > T(0))) return b;
    T g, g1, g2;
    lode.eval(sin3_lode_from(J2(s_hat), J3(s_hat)), g, g1, g2);
    const T bh = b / scale;
    return scale * std::sqrt(J2(s_hat) * g * g + bh * bh);
  }

  /// Rounded F + c cos(phi) (or G + const) with gradient and optionally the Hessian, seed 000
  /// eq 4 with K rounded: dF = sin/3 1 + dR/dJ2 s + dR/dJ3 t, t = dev(s.s).
  template <bool with_hessian>
  static auto rounded_derivatives(const AbboSloanLode<T>& lode, T s_angle, T b, const Sym6<T>& sigma) noexcept {
    using Out = std::conditional_t<with_hessian, ValueGradientHessian<T>, ValueGradient<T>>;
    Out out{};
    T scale;
    const Sym6<T> s = detail::scaled_deviator(sigma, scale);
    const T mean = trace(sigma) / T(3);
    out.gradient = s_angle / T(3) * identity2<T>();
    if constexpr (with_hessian) out.hessian.setZero();
    if (!(scale > T(0)) || !(J2(s) > T(0))) { // hydrostatic: theta := 0, direction undefined (documented limit)
      out.value = mean * s_angle + b;
      if constexpr (with_hessian) {
        if (b > T(0)) {
          T g, g1, g2;
          lode.eval(T(0), g, g1, g2);
          out.hessian = (g * g / (T(2) * b)) * deviatoric_projector<T>();
        }
      }
      return out;
    }
    const T j2 = J2(s), j3 = J3(s);
    const auto c = detail::RoundedChain<T>::make(lode, j2, j3, b / scale);
    const Sym6<T> t = deviator(mandel_square(s));
    out.value = mean * s_angle + scale * c.rho;
    out.gradient += c.r2 * s + c.r3 * t;
    if constexpr (with_hessian) {
      out.hessian = (c.r2 * deviatoric_projector<T>() + c.r3 * deviator_square_derivative(s) +
                     c.r22 * s * s.transpose() + c.r23 * (s * t.transpose() + t * s.transpose()) +
                     c.r33 * t * t.transpose()) /
                    scale;
    }
    return out;
  }

  /// Within the transition angle K is plain Mohr-Coulomb, and sqrt(J2) K is linear in the
  /// sorted deviator, L = (s_1 - s_3)/2 - sin(angle) s_2/2 (sqrt(J2) cos(theta) = (s_1 - s_3)/2,
  /// sqrt(J2) sin(theta) = sqrt(3) s_2/2): no asin, sin or cos, and the Hessian of
  /// sqrt(L^2 + b^2) is rank one. True there, with the indices of the largest, middle and
  /// smallest of the deviator s (J2 = j2); the test is |sin(theta)| <= sin(theta_T) squared.
  static bool within_transition(const Vec3<T>& s, T j2, T sin_T, int& hi, int& mid, int& lo) noexcept {
    hi = 0;
    lo = 0;
    for (int i = 1; i < 3; ++i) {
      if (s[i] > s[hi]) hi = i;
      if (s[i] < s[lo]) lo = i;
    }
    mid = 3 - hi - lo;
    return hi != lo && T(3) * s[mid] * s[mid] <= T(4) * j2 * sin_T * sin_T;
  }
  /// dL/dp: the deviatoric part of (1/2, -sin/2, -1/2) on (hi, mid, lo).
  static Vec3<T> linear_lode_direction(T sin_angle, int hi, int mid, int lo) noexcept {
    Vec3<T> l;
    l[hi] = T(0.5) + sin_angle / T(6);
    l[mid] = -sin_angle / T(3);
    l[lo] = T(-0.5) + sin_angle / T(6);
    return l;
  }

  /// F + c cos(phi) (or G + const) in principal space, with dF/dp and d2F/dp2 if `derivatives`.
  template <bool derivatives>
  static PrincipalDerivatives<T> principal_rounded(const AbboSloanLode<T>& lode, T s_angle, T b,
                                                   const Vec3<T>& p) noexcept {
    PrincipalDerivatives<T> out;
    const T mean = (p[0] + p[1] + p[2]) / T(3);
    Vec3<T> s = p - Vec3<T>::Constant(mean);
    const T scale = s.cwiseAbs().maxCoeff();
    const T j2_unscaled = ((p[0] - p[1]) * (p[0] - p[1]) + (p[1] - p[2]) * (p[1] - p[2]) + (p[2] - p[0]) * (p[2] - p[0]));
    if (!(scale > T(0)) || !(j2_unscaled > T(0))) {
      out.value = mean * s_angle + b;
      if constexpr (derivatives) {
        out.gradient.setConstant(s_angle / T(3));
        out.hessian.setZero();
        if (b > T(0)) {
          T g, g1, g2;
          lode.eval(T(0), g, g1, g2);
          out.hessian = (g * g / (T(2) * b)) * (Mat3<T>::Identity() - Mat3<T>::Constant(T(1) / T(3)));
        }
      }
      return out;
    }
    s /= scale;
    const T j2 = s.squaredNorm() / T(2), bh = b / scale;
    int hi, mid, lo;
    if (within_transition(s, j2, lode.sin_T, hi, mid, lo)) {
      const T sa = lode.sin_angle;
      const T L = T(0.5) * (s[hi] - s[lo]) - T(0.5) * sa * s[mid];
      const T rho = std::sqrt(L * L + bh * bh);
      out.value = mean * s_angle + scale * rho;
      if constexpr (derivatives) {
        const Vec3<T> l = linear_lode_direction(sa, hi, mid, lo);
        out.gradient = Vec3<T>::Constant(s_angle / T(3)) + (L / rho) * l;
        out.hessian = (bh * bh / (rho * rho * rho * scale)) * (l * l.transpose());
      }
      return out;
    }
    const T j3 = s[0] * s[1] * s[2];
    if constexpr (!derivatives) {
      T g, g1, g2;
      lode.eval(sin3_lode_from(j2, j3), g, g1, g2);
      out.value = mean * s_angle + scale * std::sqrt(j2 * g * g + bh * bh);
      return out;
    } else {
      const auto c = detail::RoundedChain<T>::make(lode, j2, j3, bh);
      const Vec3<T> t = s.cwiseProduct(s) - Vec3<T>::Constant(T(2) / T(3) * j2);
      out.value = mean * s_angle + scale * c.rho;
      out.gradient = Vec3<T>::Constant(s_angle / T(3)) + c.r2 * s + c.r3 * t;
      // r2 P + r3 dt/dsigma + r22 s s^T + r23 (s t^T + t s^T) + r33 t t^T, entry by entry (it is
      // symmetric): P_ij = delta_ij - 1/3, dt_i/dsigma_j = 2 s_i delta_ij - 2/3 (s_i + s_j), and
      // the outer products s_i u_j + t_i v_j with u = r22 s + r23 t, v = r23 s + r33 t
      const Vec3<T> u = c.r22 * s + c.r23 * t, v = c.r23 * s + c.r33 * t;
      const T inv = T(1) / scale, off = -c.r2 / T(3);
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) {
          T e = off - c.r3 * (T(2) / T(3)) * (s[i] + s[j]) + s[i] * u[j] + t[i] * v[j];
          if (i == j) e += c.r2 + T(2) * c.r3 * s[i];
          out.hessian(i, j) = out.hessian(j, i) = e * inv;
        }
      return out;
    }
  }

  T k_max_ = 1;         // max_theta K
  T b_F_ = 0, b_G_ = 0; // apex terms a sin(phi), a_G sin(psi) [Pa]
  Rounding<T> rounding_{};
  AbboSloanLode<T> lode_F_{}, lode_G_{};
};

/// Seed 000 eq 4 literally, from the invariants (I1 [Pa], J2 [Pa^2], Lode angle [rad]): for
/// checking the principal form; kernels use the principal form, which has no asin at the corners.
template <class T> T mohr_coulomb_eq4(T i1, T j2, T lode, T c, T phi) noexcept {
  const T s = std::sin(phi);
  return i1 / T(3) * s + std::sqrt(j2) * (std::cos(lode) - std::sin(lode) * s / std::sqrt(T(3))) - c * std::cos(phi);
}

} // namespace icefrac
