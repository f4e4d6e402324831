#pragma once
// Mixed-mode cohesive law with a normalized traction-separation load curve, seed 001 eq 8-11,
// with the semantics of LS-DYNA *MAT_186 (*MAT_COHESIVE_GENERAL) as reconstructed in
// docs/references.md ("LS-DYNA *MAT_186"; the printed eq 9 is garbled, corrected there).
//
// Local frame of the interface: delta_1, delta_2 tangential, delta_3 normal (opening positive).
//   delta_I  = max(delta_3, 0)                      seed 001 eq 10-11 (no damage in compression)
//   delta_II = sqrt(delta_1^2 + delta_2^2)          seed 001 eq 11
//   lambda   = sqrt((delta_I/L_I)^2 + (delta_II/L_II)^2), with (L_I, L_II) from the mixed-mode
//              policy: (delta^F(beta), delta^F(beta)) for TES = 0, (delta_I^F, delta_II^F) for TES = 1.
//   traction t_3 = T s delta_I / L_I, t_{1,2} = S s delta_{1,2} / L_II, s = t(lambda_max)/lambda_max
//              (the secant of the curve at the largest lambda reached: unloading and reloading run
//              along it to the origin, seed 001 section 3.1).
// With this split the energies dissipated in each mode under proportional loading are
//   G_I = A T delta^F / (1 + beta^2),  G_II = A S delta^F beta^2 / (1 + beta^2)   (TES = 0),
// and *MAT_186's power-law and Benzeggagh-Kenane delta^F(beta) (docs/references.md) are exactly the lengths that
// make (G_I, G_II) satisfy the corresponding mixed-mode criterion (tested). The other
// candidate split, t_i = [t/lambda] (T/delta_I^F) delta_i, gives the same pure-mode limits but
// energies that do not satisfy those criteria, so it is not used. The price: for TES = 0 the
// undamaged stiffness in mixed mode is T t'(0)/delta^F(beta) (normal) and S t'(0)/delta^F(beta)
// (shear), so it depends on the mixity, and a closed non-proportional loop below the onset does
// not return exactly the work put in (TES = 1 has constant stiffnesses and no such effect).
// In compression (delta_3 < 0) an undamaged penalty resists closing: t_3 = (1 + STFSF) E_N delta_3,
// E_N = T t'(0) / delta_I^F the initial normal stiffness. Once lambda reaches 1 the bond has
// failed: zero traction from then on, and the caller removes it.
//
// Per bond and step in a DEM scene (delta in the bond frame: 1, 2 tangential, 3 along the normal):
//   CohesiveLaw<double, TabulatedTslc<double>> law({T_x, tau, G_I, G_II}, curve);   // once
//   auto r = law.update(bond.state, delta, area);   // state in, state out, noexcept
//   bond.state = r.state;                           // r.force [N]: -force on the block that moved
//   if (r.state.failed) remove(bond);               // by +delta, +force on the other one
// r.dissipated [J] is the energy dissipated in the step (sum over the bond's life = G_I + G_II of
// its path for proportional loading), r.stored [J] the recoverable energy. The dissipation of a
// step is the growth of int_0^lambda_max t - lambda_max t/2 times the energy scale of the step's
// direction: exact on proportional paths, first order in the change of direction otherwise.
#include "icefrac/cohesive/tslc.hpp"
#include "icefrac/core/range.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <type_traits>

namespace icefrac {

namespace detail {
/// The correctly rounded square root of a scalar or of each coefficient of an Eigen array. Eigen's
/// own float packet sqrt is an approximate reciprocal root with a Newton step (EIGEN_FAST_MATH),
/// up to 4 ulp off std::sqrt; the double one is the exact instruction.
template <class V> V exact_sqrt(const V& x) noexcept {
  if constexpr (std::is_arithmetic_v<V>) {
    return std::sqrt(x);
  } else {
    using T = typename V::Scalar;
    if constexpr (std::is_same_v<T, double>) return x.sqrt();
    else return x.unaryExpr([](T v) { return std::sqrt(v); });
  }
}
} // namespace detail

/// The single-mode data every mixed-mode policy may read (built and cached by the law).
template <class T> struct CohesiveModes {
  T normal_strength;  ///< T [Pa] peak traction in mode I
  T shear_strength;   ///< S [Pa] peak traction in mode II
  T G_I;              ///< G_I^c [J/m^2] mode I fracture energy (total area under the curve)
  T G_II;             ///< G_II^c [J/m^2] mode II fracture energy
  T area;             ///< A_TSLC [-]
  T delta_I_F;        ///< delta_I^F = G_I/(A T) [m], seed 001 eq 8
  T delta_II_F;       ///< delta_II^F = G_II/(A S) [m], seed 001 eq 8
  T inv_area;         ///< 1/A_TSLC [-], cached
  T normal_ratio;     ///< T/G_I [1/m], cached
  T shear_ratio;      ///< S/G_II [1/m], cached
};

/// The lengths that normalize the two separations into lambda [m].
template <class T> struct UltimateLengths {
  T normal; ///< L_I [m]
  T shear;  ///< L_II [m]
};

/// A mixed-mode policy maps the direction of the separation, given by c2 = delta_I^2/delta_m^2
/// and s2 = delta_II^2/delta_m^2 (c2 + s2 = 1; beta^2 = s2/c2), to the normalizing lengths.
template <class M, class T>
concept MixedModeLaw = requires(const M m, const CohesiveModes<T>& d, T c2, T s2) {
  { m.lengths(d, c2, s2) } noexcept -> std::same_as<UltimateLengths<T>>;
};

/// Optional, for speed: (1/L_I, 1/L_II) [1/m] without the two divisions of inverting lengths().
template <class M, class T>
concept HasInverseLengths = requires(const M m, const CohesiveModes<T>& d, T c2, T s2) {
  { m.inverse_lengths(d, c2, s2) } noexcept -> std::same_as<UltimateLengths<T>>;
};

/// TES = 0 with XMU > 0: power-law criterion (G_I/G_IC)^XMU + (G_II/G_IIC)^XMU = 1, i.e.
///   delta^F = (1 + beta^2)/A [(T/G_IC)^XMU + (S beta^2/G_IIC)^XMU]^(-1/XMU)   (seed 001 eq 9 as
/// corrected in docs/references.md; written with c2, s2 so that beta -> inf needs no limit).
template <class T> class PowerLawMixedMode {
public:
  /// xmu [-] > 0, exponent of the power law (1: linear interaction, seed 001 used 1).
  /// XMU [-] in [0.1, 100]: measured exponents are 1 to 2; (G/G_c)^XMU and its 1/XMU root under-
  /// or overflow outside (a fuzzing finding: XMU = 2.2e-16, tests/fuzz/corpus/cohesive/regression-5).
  explicit PowerLawMixedMode(T xmu) : xmu_(xmu) { check::closed("XMU", xmu, T(0.1), T(100), "[0.1, 100] for the power law"); }
  T exponent() const noexcept { return xmu_; }

  UltimateLengths<T> lengths(const CohesiveModes<T>& d, T c2, T s2) const noexcept { // seed 001 eq 9 (corrected)
    const T dF = d.inv_area / criterion(d, c2, s2);
    return {dF, dF};
  }
  /// (1/L_I, 1/L_II) [1/m] for T or for points in an Eigen::Array of T.
  template <class V> UltimateLengths<V> inverse_lengths(const CohesiveModes<T>& d, const V& c2, const V& s2) const noexcept {
    const V inv = d.area * criterion(d, c2, s2);
    return {inv, inv};
  }

private:
  // [(c2 T/G_IC)^XMU + (s2 S/G_IIC)^XMU]^(1/XMU) [1/m], the two common exponents without pow()
  template <class V> V criterion(const CohesiveModes<T>& d, const V& c2, const V& s2) const noexcept {
    using std::pow;
    const V a = c2 * d.normal_ratio, b = s2 * d.shear_ratio;
    if (xmu_ == T(1)) return a + b;
    if (xmu_ == T(2)) return detail::exact_sqrt<V>(a * a + b * b);
    return pow(V(pow(a, xmu_) + pow(b, xmu_)), T(1) / xmu_);
  }
  T xmu_;
};

/// TES = 0 with XMU < 0: Benzeggagh-Kenane criterion G_T = G_IC + (G_IIC - G_IC)(G_II/G_T)^eta,
/// eta = |XMU|:  delta^F = (1 + beta^2)/(A (T + beta^2 S)) [G_IC + (G_IIC - G_IC)(beta^2 S/(T + beta^2 S))^eta].
template <class T> class BenzeggaghKenane {
public:
  /// eta [-] > 0 (LS-DYNA: XMU = -eta).
  /// eta [-] in [0.1, 100] (measured: 1 to 3; XMU = -eta < 0).
  explicit BenzeggaghKenane(T eta) : eta_(eta) { check::closed("eta", eta, T(0.1), T(100), "[0.1, 100] (XMU = -eta < 0)"); }
  T exponent() const noexcept { return eta_; }

  UltimateLengths<T> lengths(const CohesiveModes<T>& d, T c2, T s2) const noexcept { // seed 001 eq 9, B-K form
    const T w = c2 * d.normal_strength + s2 * d.shear_strength; // (T + beta^2 S)/(1 + beta^2)
    const T ratio = s2 * d.shear_strength / w;                    // G_II / G_T
    const T dF = (d.G_I + (d.G_II - d.G_I) * std::pow(ratio, eta_)) / (d.area * w);
    return {dF, dF};
  }

private:
  T eta_;
};

/// TES = 1: each separation normalized by its own single-mode ultimate displacement (as *MAT_185,
/// Tvergaard-Hutchinson). The criterion this produces is linear, G_I/G_IC + G_II/G_IIC = 1,
/// whatever XMU is.
template <class T> struct NormalizedComponents {
  UltimateLengths<T> lengths(const CohesiveModes<T>& d, T, T) const noexcept { return {d.delta_I_F, d.delta_II_F}; }
};

/// The *MAT_186 card as LS-DYNA reads it: TES in {0, 1}, XMU > 0 power law, XMU < 0 B-K
/// (XMU = 0 is invalid). One runtime branch per update; the typed policies above avoid it.
template <class T> class Mat186MixedMode {
public:
  /// tes [-] in {0, 1}, xmu [-] non-zero (ignored when tes = 1).
  Mat186MixedMode(int tes, T xmu)
      : tes_(checked_tes(tes)), xmu_(checked_xmu(xmu)), power_(xmu > T(0) ? xmu : T(1)), bk_(xmu < T(0) ? -xmu : T(1)) {}
  int tes() const noexcept { return tes_; }
  T xmu() const noexcept { return xmu_; }

  UltimateLengths<T> lengths(const CohesiveModes<T>& d, T c2, T s2) const noexcept {
    if (tes_ == 1) return NormalizedComponents<T>{}.lengths(d, c2, s2);
    if (xmu_ > T(0)) return power_.lengths(d, c2, s2);
    return bk_.lengths(d, c2, s2);
  }

private:
  static int checked_tes(int tes) {
    check::require(tes == 0 || tes == 1, "TES", tes, "{0, 1}");
    return tes;
  }
  static T checked_xmu(T xmu) {
    check::require(std::isfinite(xmu) && std::abs(xmu) >= T(0.1) && std::abs(xmu) <= T(100), "XMU", xmu,
                   "[-100, -0.1] Benzeggagh-Kenane or [0.1, 100] power law");
    return xmu;
  }
  int tes_;
  T xmu_;
  PowerLawMixedMode<T> power_;
  BenzeggaghKenane<T> bk_;
};

/// Strengths and energies of one interface.
template <class T> struct CohesiveParameters {
  T normal_strength; ///< T [Pa] > 0, peak normal traction (mode I), e.g. T_x of seed 001 eq 7
  T shear_strength;  ///< S [Pa] > 0, peak shear traction (mode II), e.g. tau = c
  T G_I;             ///< G_I^c [J/m^2] > 0, area under the mode I traction-separation curve
  T G_II;            ///< G_II^c [J/m^2] > 0, area under the mode II curve
  T stfsf = T(0);    ///< STFSF [-] >= 0: compressive penalty stiffness is (1 + STFSF) E_N
};

/// Per-interface history (owned by the caller, one per bond or integration point).
template <class T> struct CohesiveState {
  T lambda_max = T(0); ///< largest normalized separation reached [-], in [0, 1]
  bool failed = false; ///< lambda reached 1: the bond carries nothing and is to be removed
};

template <class T> struct CohesiveResult {
  CohesiveState<T> state;
  Vec3<T> traction = Vec3<T>::Zero(); ///< (t_1, t_2, t_3) [Pa], conjugate to the separation: work = int t . d(delta)
  T lambda = T(0);                    ///< normalized separation of this step [-] (not clamped)
  T dissipated = T(0);                ///< energy dissipated in this step [J/m^2], >= 0
  T stored = T(0);                    ///< recoverable elastic energy at the end of the step [J/m^2]
  Status status = Status::ok;
};

/// The same update for a bond of mid-plane area A [m^2]: forces and energies, ready for a DEM step.
template <class T> struct CohesiveBondResult {
  CohesiveState<T> state;
  Vec3<T> force = Vec3<T>::Zero(); ///< area * traction [N]; the block that moved by +delta feels -force
  T dissipated = T(0);             ///< [J]
  T stored = T(0);                 ///< [J]
  Status status = Status::ok;
};

template <class T, TractionSeparation Curve, MixedModeLaw<T> Mix = PowerLawMixedMode<T>> class CohesiveLaw {
  static_assert(std::is_same_v<typename Curve::scalar_type, T>, "CohesiveLaw: the curve's scalar_type must be T");

public:
  using scalar_type = T;
  using curve_type = Curve;
  using mixed_mode_type = Mix;
  using state_type = CohesiveState<T>; ///< the per-interface history (BondLaw, concepts/bond.hpp)

  /// Validates the parameters (ParameterError names the field) and caches delta^F per mode.
  CohesiveLaw(const CohesiveParameters<T>& p, Curve curve, Mix mix = Mix{T(1)})
      : curve_(std::move(curve)), mix_(std::move(mix)) {
    // physical ranges (core/range.hpp)
    range::strength("T", p.normal_strength);
    range::strength("S", p.shear_strength);
    range::fracture_energy("G_I", p.G_I);
    range::fracture_energy("G_II", p.G_II);
    check::non_negative("STFSF", p.stfsf, "[0, inf)");
    const T A = curve_.area();
    modes_ = {p.normal_strength, p.shear_strength, p.G_I, p.G_II, A, p.G_I / (A * p.normal_strength),
              p.G_II / (A * p.shear_strength), // seed 001 eq 8
              T(1) / A, p.normal_strength / p.G_I, p.shear_strength / p.G_II};
    slope0_ = curve_.initial_slope();
    if constexpr (HasLinearRise<Curve>) rise_end_ = curve_.rise_end();
    penalty_ = (T(1) + p.stfsf) * normal_stiffness();
    // derived: the curve's area and slope, the failure separations and the stiffnesses they give
    check::require(A > T(0) && A < T(1), "A_TSLC (of the curve)", A, "(0, 1)");
    check::require(std::isfinite(slope0_) && slope0_ > T(0), "t'(0) (of the curve)", slope0_, "(0, inf)");
    // the strengths are the curve's peak: a curve not normalized to 1 would scale them silently
    const T peak = curve_.value(curve_.onset());
    check::require(std::abs(peak - T(1)) <= T(16) * std::numeric_limits<T>::epsilon(), "t(onset) (of the curve)", peak,
                   "1: the curve is normalized to its peak");
    check::require(std::isfinite(penalty_) && std::isfinite(shear_stiffness()) && shear_stiffness() > T(0) &&
                       normal_stiffness() > T(0),
                   "STFSF", p.stfsf, "values whose stiffnesses (1 + STFSF) T t'(0) / delta^F are finite");
  }

  const CohesiveModes<T>& modes() const noexcept { return modes_; }
  const Curve& curve() const noexcept { return curve_; }
  const Mix& mixed_mode() const noexcept { return mix_; }
  T delta_I_F() const noexcept { return modes_.delta_I_F; }   ///< [m], seed 001 eq 8
  T delta_II_F() const noexcept { return modes_.delta_II_F; } ///< [m], seed 001 eq 8
  /// E_N = T t'(0)/delta_I^F [Pa/m], the undamaged normal stiffness (sets the explicit time step).
  T normal_stiffness() const noexcept { return modes_.normal_strength * slope0_ / modes_.delta_I_F; }
  /// E_T = S t'(0)/delta_II^F [Pa/m], the undamaged shear stiffness in pure mode II.
  T shear_stiffness() const noexcept { return modes_.shear_strength * slope0_ / modes_.delta_II_F; }
  T compression_stiffness() const noexcept { return penalty_; } ///< (1 + STFSF) E_N [Pa/m]

  /// Mixed-mode ultimate separation delta^F(beta) [m] for mode mixity beta = delta_II/delta_I
  /// (beta = inf: pure mode II). For TES = 1 policies, the length of the separation vector at
  /// failure along that direction.
  T ultimate_separation(T beta) const noexcept {
    const T c2 = std::isinf(beta) ? T(0) : T(1) / (T(1) + beta * beta);
    const T s2 = std::isinf(beta) ? T(1) : beta * beta / (T(1) + beta * beta);
    const UltimateLengths<T> L = mix_.lengths(modes_, c2, s2);
    return T(1) / std::sqrt(c2 / (L.normal * L.normal) + s2 / (L.shear * L.shear));
  }

  /// One step: separation (delta_1, delta_2, delta_3) [m] at the end of the step. Total, not
  /// incremental: the law is a function of the separation and of lambda_max.
  [[gnu::always_inline]] inline CohesiveResult<T> update(const CohesiveState<T>& state, const Vec3<T>& separation) const noexcept {
    CohesiveResult<T> r;
    r.state = state;
    if (!all_finite(separation) || !std::isfinite(state.lambda_max)) {
      r.status = Status::non_finite_input;
      return r;
    }
    if (!(state.lambda_max >= T(0) && state.lambda_max <= T(1))) { // a history no update can have made
      r.status = Status::out_of_range;
      return r;
    }
    if (state.failed) return r;
    const T d3 = separation[2];
    const T dI = d3 > T(0) ? d3 : T(0); // seed 001 eq 10
    // the squares of (delta_I, delta_II), delta_II = |(delta_1, delta_2)| (seed 001 eq 11), over m^2:
    // m = 1 for a separation of a physical size, else its largest component, so that no square
    // can under- or overflow (no sqrt is needed: only the squares enter lambda)
    const T e1 = std::abs(separation[0]), e2 = std::abs(separation[1]);
    const T largest = std::max(dI, std::max(e1, e2));
    Direction dir;
    if (largest >= direct_min && largest <= direct_max)
      dir = direction(T(1), dI * dI, separation[0] * separation[0] + separation[1] * separation[1]);
    if (!(dir.q2 >= std::numeric_limits<T>::min() && dir.q2 <= std::numeric_limits<T>::max())) // tiny, huge or zero
      dir = scaled_direction(separation, dI, largest);
    const T m = dir.m, a2 = dir.a2, b2 = dir.b2, q2 = dir.q2;
    const UltimateLengths<T>& iL = dir.inverse;
    r.lambda = m * std::sqrt(q2);
    const T lmax_old = state.lambda_max;
    const T lmax = r.lambda > lmax_old ? r.lambda : lmax_old;
    // energy per unit normalized dissipation for this direction: (T a^2/L_I + S b^2/L_II)/q^2
    const auto energy_scale = [&] {
      return (modes_.normal_strength * a2 * iL.normal + modes_.shear_strength * b2 * iL.shear) / q2;
    };
    // failure: what was left of the dissipation goes now. lambda carries a few roundings, so
    // within 8 eps of 1 counts as 1: a separation of exactly delta^F fails in float and double
    if (lmax >= T(1) - T(8) * std::numeric_limits<T>::epsilon()) {
      r.state = {T(1), true};
      const T dd = dissipation_between(lmax_old, T(1));
      r.dissipated = dd > T(0) ? energy_scale() * dd : T(0);
      return r;
    }
    const bool rising = lmax <= rise_end_; // on the curve's linear rise: secant t'(0), no dissipation
    const T s = secant(lmax);
    const T kI = modes_.normal_strength * s * iL.normal, kII = modes_.shear_strength * s * iL.shear;
    r.traction[0] = kII * separation[0];
    r.traction[1] = kII * separation[1];
    r.traction[2] = d3 > T(0) ? kI * d3 : penalty_ * d3;
    r.stored = (r.traction.dot(separation)) / T(2);
    if (lmax > lmax_old && !rising) {
      const T dd = dissipation_between(lmax_old, lmax);
      r.dissipated = dd > T(0) ? energy_scale() * dd : T(0); // a difference of D may round below 0: never report it
    }
    r.state.lambda_max = lmax;
    // a closing far beyond any contact's (the penalty times 1e306 m) overflows: refuse it
    if (!(all_finite(r.traction) && std::isfinite(r.stored) && std::isfinite(r.dissipated))) {
      r = CohesiveResult<T>{};
      r.state = state;
      r.status = Status::out_of_range;
    }
    return r;
  }

  /// update() for W points at once, the coefficients of an Eigen::Array<T, W, 1> (SIMD where
  /// the machine has it), while every one stays on the curve's linear rise: what most points of
  /// a scene at rest do. Point by point the operations of update() (the same tractions and
  /// lambda_max), without the energies: nothing is dissipated on the rise, and the stored energy
  /// is not computed. The caller passes points whose state has not failed. Returns false and
  /// writes nothing when a point leaves the rise, has a separation outside the range where
  /// update() needs no scaling, or is not finite: the caller then runs update() on each point.
  template <int W>
    requires HasLinearRise<Curve> &&
             requires(const Mix m, const Eigen::Array<T, W, 1>& c) { m.inverse_lengths(CohesiveModes<T>{}, c, c); }
  [[gnu::always_inline]] bool update_rising(Eigen::Array<T, W, 1>& lambda_max, const std::array<Eigen::Array<T, W, 1>, 3>& separation,
                     std::array<Eigen::Array<T, W, 1>, 3>& traction) const noexcept {
    return lanes<false, W>(lambda_max, Eigen::Array<T, W, 1>::Constant(slope0_), separation, traction); // the secant unused
  }

  /// The end of the curve's linear rise in lambda [-] (0 when the curve does not say), and its
  /// slope t'(0) [-]: what a lane kernel of other laws' points (cohesive_lanes.hpp) reads.
  T rise_end() const noexcept { return rise_end_; }
  T initial_slope() const noexcept { return slope0_; }

  // separations [m] whose squares are normal numbers; lambda is then computed unscaled unless
  // its square still leaves the normal range (checked)
  static constexpr T direct_min = sizeof(T) >= sizeof(double) ? T(1e-100) : T(1e-12);
  static constexpr T direct_max = sizeof(T) >= sizeof(double) ? T(1e100) : T(1e12);

  /// t(lambda_max)/lambda_max [-], the secant of the curve that update() unloads and reloads
  /// along: t'(0) on the rise (and at lambda_max = 0).
  T secant(T lambda_max) const noexcept {
    if (lambda_max <= rise_end_) return slope0_;
    return lambda_max > T(0) ? curve_.value(lambda_max) / lambda_max : slope0_;
  }

  /// update_rising() widened to every point whose step dissipates nothing: on the curve's linear
  /// rise, or back inside its damage surface (lambda <= lambda_max), unloading or reloading along
  /// its secant. secant[l] is secant(lambda_max[l]), which the caller keeps with the state: so
  /// the curve is not evaluated, and after the first damage of a scene (when most points sit a
  /// little beyond the rise, inside their lambda_max) the points still go W at a time. Point by
  /// point the tractions and lambda_max of update(). The caller passes points that have not
  /// failed; false, with nothing written, when a point is damaged further beyond the rise, or has
  /// a separation out of the unscaled range or not finite (update() then does each point).
  template <int W>
    requires HasLinearRise<Curve> &&
             requires(const Mix m, const Eigen::Array<T, W, 1>& c) { m.inverse_lengths(CohesiveModes<T>{}, c, c); }
  [[gnu::always_inline]] bool update_secant(Eigen::Array<T, W, 1>& lambda_max, const Eigen::Array<T, W, 1>& secant,
                                            const std::array<Eigen::Array<T, W, 1>, 3>& separation,
                                            std::array<Eigen::Array<T, W, 1>, 3>& traction) const noexcept {
    return lanes<true, W>(lambda_max, secant, separation, traction);
  }

  /// update() for a bond of mid-plane area [m^2] >= 0: force = area * traction [N], energies [J].
  /// A non-finite or negative area gives Status::non_finite_input and the state unchanged.
  CohesiveBondResult<T> update(const CohesiveState<T>& state, const Vec3<T>& separation, T area) const noexcept {
    const CohesiveResult<T> r = update(state, separation);
    if (!std::isfinite(area) || area < T(0)) return {state, Vec3<T>::Zero(), T(0), T(0), Status::non_finite_input};
    const CohesiveBondResult<T> b{r.state, area * r.traction, area * r.dissipated, area * r.stored, r.status};
    if (succeeded(r.status) && !(all_finite(b.force) && std::isfinite(b.dissipated) && std::isfinite(b.stored)))
      return {state, Vec3<T>::Zero(), T(0), T(0), Status::out_of_range}; // the area times the traction overflows
    return b;
  }

  /// Normalized energy dissipated on reaching lambda for the first time, int_0^lambda t - lambda t / 2:
  /// the work put in minus what secant unloading gives back. Reaches A_TSLC at lambda = 1.
  T dissipation_fraction(T lambda) const noexcept {
    if (lambda >= T(1)) return curve_.area();
    return curve_.integral(lambda) - lambda * curve_.value(lambda) / T(2);
  }

  /// D(b) - D(a): exact per linear piece when the curve offers it (HasDissipationBetween).
  T dissipation_between(T a, T b) const noexcept {
    if constexpr (HasDissipationBetween<Curve>)
      return curve_.dissipation_between(a, b);
    else
      return dissipation_fraction(b) - dissipation_fraction(a);
  }

private:
  // update_rising (Inside false) and update_secant (true): update()'s operations on W lanes
  template <bool Inside, int W>
  [[gnu::always_inline]] bool lanes(Eigen::Array<T, W, 1>& lambda_max, const Eigen::Array<T, W, 1>& secant,
                                    const std::array<Eigen::Array<T, W, 1>, 3>& separation,
                                    std::array<Eigen::Array<T, W, 1>, 3>& traction) const noexcept {
    using V = Eigen::Array<T, W, 1>;
    const V& d1 = separation[0];
    const V& d2 = separation[1];
    const V& d3 = separation[2];
    const V dI = d3.max(T(0)); // seed 001 eq 10
    const V largest = dI.max(d1.abs()).max(d2.abs());
    const V a2 = dI * dI, b2 = d1 * d1 + d2 * d2;
    const V inv_n2 = (a2 + b2).inverse();
    const UltimateLengths<V> iL = mix_.inverse_lengths(modes_, V(a2 * inv_n2), V(b2 * inv_n2));
    const V q2 = a2 * iL.normal * iL.normal + b2 * iL.shear * iL.shear;
    const V lambda = detail::exact_sqrt(q2);
    const V lmax = (lambda > lambda_max).select(lambda, lambda_max);
    const bool in_range = ((largest >= direct_min) && (largest <= direct_max) && (d3.abs() <= direct_max) &&
                           (q2 >= std::numeric_limits<T>::min()) && (q2 <= std::numeric_limits<T>::max()) &&
                           (lambda_max >= T(0)))
                              .all();
    if (!in_range) return false;
    const auto rising = lmax <= rise_end_;
    const bool all_rising = rising.all(); // a sheet at rest: no secant to select
    if (!all_rising && !(Inside && ((rising || (lambda <= lambda_max)) && (lambda_max < T(1))).all())) return false;
    V s = V::Constant(slope0_);
    if (!all_rising)
      for (int l = 0; l < W; ++l)
        if (!rising[l]) s[l] = secant[l];
    const V kI = modes_.normal_strength * s * iL.normal, kII = modes_.shear_strength * s * iL.shear;
    traction[0] = kII * d1;
    traction[1] = kII * d2;
    const V opening = kI * d3, closing = penalty_ * d3;
    for (int l = 0; l < W; ++l) traction[2][l] = d3[l] > T(0) ? opening[l] : closing[l]; // (a select GCC 12 calls out of line here)
    lambda_max = lmax;
    return true;
  }


  // the direction of (delta_I, delta_II) as their squares a2, b2 over m^2, with (1/L_I, 1/L_II)
  // and q2 = (lambda/m)^2
  struct Direction {
    T m = T(1), a2 = T(0), b2 = T(0), q2 = T(0);
    UltimateLengths<T> inverse{};
  };
  [[gnu::always_inline]] Direction direction(T m, T a2, T b2) const noexcept {
    const T inv_n2 = T(1) / (a2 + b2);
    const UltimateLengths<T> iL = inverse_lengths(a2 * inv_n2, b2 * inv_n2);
    return {m, a2, b2, a2 * iL.normal * iL.normal + b2 * iL.shear * iL.shear, iL};
  }
  // the same from the separation scaled by its largest component: no square can overflow
  [[gnu::noinline]] Direction scaled_direction(const Vec3<T>& separation, T dI, T m) const noexcept {
    if (m >= std::numeric_limits<T>::min()) {
      const T inv = T(1) / m, u = separation[0] * inv, v = separation[1] * inv, a = dI * inv;
      return direction(m, a * a, u * u + v * v);
    }
    if (m > T(0)) { // a subnormal separation: 1/m would overflow, so divide instead
      const T u = separation[0] / m, v = separation[1] / m, a = dI / m;
      return direction(m, a * a, u * u + v * v);
    }
    return direction(T(0), T(1), T(0)); // pure mode I when there is no separation (the traction is zero anyway)
  }

  UltimateLengths<T> inverse_lengths(T c2, T s2) const noexcept {
    if constexpr (HasInverseLengths<Mix, T>) {
      return mix_.inverse_lengths(modes_, c2, s2);
    } else {
      const UltimateLengths<T> L = mix_.lengths(modes_, c2, s2);
      return {T(1) / L.normal, T(1) / L.shear};
    }
  }

  Curve curve_;
  Mix mix_;
  CohesiveModes<T> modes_{};
  T slope0_{};
  T penalty_{};
  T rise_end_{}; ///< below it the curve is its initial line (0 when the curve does not say)
};

} // namespace icefrac
