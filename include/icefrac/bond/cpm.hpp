#pragma once
// Yade's CPM bond law (Law2_ScGeom_CpmPhys_Cpm, public model of Yade 2023.02a) for one bond per
// step, as docs/references.md ("Yade CPM") describes it. Seed 002 eq 6-8 print a simplified form of the same
// law; where the print and Yade differ, this header follows Yade (each difference is named below).
//
//   strains in:   epsN (normal, tension positive) and the total shear strain vector epsT, both
//                 accumulated by the caller's contact geometry (Yade's ScGeom: epsT rotated with
//                 the contact and incremented by shearInc / L0);
//   state:        kappa (kappaD), omega, the normal plastic strain epsNPl, the shear plastic
//                 strain vector epsTPl (not rotated, as in Yade);
//   stresses out: sigmaN [Pa], sigmaT [Pa] (vector); forces Fn = sigmaN A, Fs = sigmaT A.
//
// The law works in stresses and strains; kn = E A / L0 and ks = G A / L0 (CpmBondGeometry) are what
// a time-step estimate needs, not the law.
//
// Where Yade (and so this header) differs from seed 002's printed formulas (docs/cpm.md):
//  - eq 7 prints eps_f / kappa before the exponential; Yade has eps0 / kappa (g(eps0) = 0);
//  - eq 7's equivalent strain: Yade takes the positive part <epsN - epsNPl>_+ (compression never
//    damages) and the TOTAL shear strain |epsT|, weighted by xi = equivStrainShearContrib;
//  - eq 8's "bond Poisson ratio" is Yade's poisson = G / E = ks / kn, not a Poisson ratio;
//  - eq 8 is elastic; Yade returns sigmaT onto |sigmaT| <= sigmaT_0 (1 - omega) - sigmaN tan(phi),
//    with the lagged plastic-strain update (YadeLaggedPlasticStrain);
//  - eq 10's c0 is Yade's independent input sigmaT (bond/cpm_ice.hpp computes it from eq 10).
#include "icefrac/core/range.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>

namespace icefrac {

// ---------------------------------------------------------------------------------------------
// Damage functions omega = g(kappa): plain functions, with derivative and inverse (plot, invert).
// ---------------------------------------------------------------------------------------------

/// Yade damLaw = 1 (default), seed 002 eq 7 with Yade's numerator:
///   g = 1 - (eps0 / kappa) exp(-(kappa - eps0) / eps_f) for kappa >= eps0, 0 below.
/// Seed 002 eq 7 prints eps_f / kappa in front of the exponential, which would give g(eps0) =
/// 1 - eps_f / eps0 < 0 at the onset; Yade (and the paper's Fig. 2b) have eps0 / kappa.
/// eps0 = epsCrackOnset [-], eps_f = epsFracture = relDuctility * eps0 [-].
template <class T> T cpm_exponential_damage(T kappa, T eps0, T eps_f) noexcept {
  if (!(kappa >= eps0)) return T(0);
  return T(1) - (eps0 / kappa) * std::exp(-(kappa - eps0) / eps_f);
}

/// d g / d kappa of the exponential law: (eps0/kappa)(1/kappa + 1/eps_f) exp(-(kappa - eps0)/eps_f)
/// above the onset, 0 below (Yade's funcGDKappa evaluates the formula on both sides).
template <class T> T cpm_exponential_damage_derivative(T kappa, T eps0, T eps_f) noexcept {
  if (!(kappa >= eps0)) return T(0);
  return (eps0 / kappa) * (T(1) / kappa + T(1) / eps_f) * std::exp(-(kappa - eps0) / eps_f);
}

/// kappa = g^-1(omega) of the exponential law, omega in [0, 1): the smallest kappa >= eps0 with
/// g(kappa) = omega (so omega = 0 gives eps0, the onset; Yade's funcGInv returns 0 there).
/// Newton on F(k) = ln(k/eps0) + (k - eps0)/eps_f + ln(1 - omega), which is increasing and
/// concave, so the iterates from k = eps0 rise monotonically to the root (quadratic convergence,
/// to machine precision; Yade stops at a step of 1e-3 eps0). omega >= 1 gives +inf, NaN gives NaN.
template <class T> T cpm_exponential_damage_inverse(T omega, T eps0, T eps_f) noexcept {
  if (std::isnan(omega)) return omega;
  if (omega <= T(0)) return eps0;
  if (omega >= T(1)) return std::numeric_limits<T>::infinity();
  const T target = -std::log1p(-omega); // ln(k/eps0) + (k - eps0)/eps_f = target >= 0
  T k = eps0;
  for (int i = 0; i < 200; ++i) {
    const T f = std::log(k / eps0) + (k - eps0) / eps_f - target;
    const T step = f / (T(1) / k + T(1) / eps_f);
    k -= step;
    if (!(std::abs(step) > T(2) * std::numeric_limits<T>::epsilon() * k)) break;
  }
  return k;
}

/// Yade damLaw = 0: linear softening of the stress, g = (1 - eps0/kappa) / (1 - eps0/eps_f) for
/// kappa >= eps0, 0 below. As in Yade it is not clamped: g passes 1 at kappa = eps_f, where Yade
/// deletes a bond in tension (omega > omegaThreshold = 1); needs eps_f > eps0.
template <class T> T cpm_linear_damage(T kappa, T eps0, T eps_f) noexcept {
  if (!(kappa >= eps0)) return T(0);
  return (T(1) - eps0 / kappa) / (T(1) - eps0 / eps_f);
}

/// d g / d kappa of the linear law: eps0 / ((1 - eps0/eps_f) kappa^2) above the onset, 0 below.
template <class T> T cpm_linear_damage_derivative(T kappa, T eps0, T eps_f) noexcept {
  if (!(kappa >= eps0)) return T(0);
  return eps0 / ((T(1) - eps0 / eps_f) * kappa * kappa);
}

/// kappa = g^-1(omega) of the linear law: eps0 / (1 - omega (1 - eps0/eps_f)), omega in [0, 1]
/// (omega = 0 gives eps0, omega = 1 gives eps_f).
template <class T> T cpm_linear_damage_inverse(T omega, T eps0, T eps_f) noexcept {
  if (omega <= T(0)) return eps0;
  return eps0 / (T(1) - omega * (T(1) - eps0 / eps_f));
}

// ---------------------------------------------------------------------------------------------
// Policies: the damage law (Yade's damLaw) and the shear plastic-strain update, as types.
// ---------------------------------------------------------------------------------------------

/// Constants a damage policy reads in the hot path (cached once by CpmBond).
template <class T> struct CpmDamageConstants {
  T eps0;           ///< epsCrackOnset [-]
  T eps_f;          ///< epsFracture = relDuctility eps0 [-]
  T inv_eps_f;      ///< 1 / eps_f [-]
  T inv_linear_den; ///< 1 / (1 - eps0 / eps_f) [-] (linear law only; 0 when eps_f = eps0)
};

/// Yade damLaw = 1 (the default, and seed 002 eq 7).
struct ExponentialDamage {
  static constexpr int yade_dam_law = 1;
  static constexpr const char* name = "exponential";
  /// relDuctility >= 1 (eps_f = eps0 is the most brittle exponential law).
  static constexpr bool accepts_rel_ductility_one = true;
  template <class T> static T damage(T kappa, T eps0, T eps_f) noexcept { return cpm_exponential_damage(kappa, eps0, eps_f); }
  template <class T> static T derivative(T kappa, T eps0, T eps_f) noexcept {
    return cpm_exponential_damage_derivative(kappa, eps0, eps_f);
  }
  template <class T> static T inverse(T omega, T eps0, T eps_f) noexcept {
    return cpm_exponential_damage_inverse(omega, eps0, eps_f);
  }
  /// 1 - g(kappa) for kappa >= eps0, computed without the cancellation of 1 - omega (a float
  /// bond near omega = 1 keeps its residual stress to full relative precision).
  template <class T> static T integrity(T kappa, const CpmDamageConstants<T>& c) noexcept {
    return (c.eps0 / kappa) * std::exp((c.eps0 - kappa) * c.inv_eps_f);
  }
};

/// Yade damLaw = 0.
struct LinearDamage {
  static constexpr int yade_dam_law = 0;
  static constexpr const char* name = "linear";
  /// relDuctility = 1 would divide by zero (Yade returns inf / NaN): rejected.
  static constexpr bool accepts_rel_ductility_one = false;
  /// As Yade: g passes 1 at kappa = eps_f, so a state with omega > 1 is in this law's domain.
  static constexpr bool omega_may_exceed_one = true;
  template <class T> static T damage(T kappa, T eps0, T eps_f) noexcept { return cpm_linear_damage(kappa, eps0, eps_f); }
  template <class T> static T derivative(T kappa, T eps0, T eps_f) noexcept {
    return cpm_linear_damage_derivative(kappa, eps0, eps_f);
  }
  template <class T> static T inverse(T omega, T eps0, T eps_f) noexcept { return cpm_linear_damage_inverse(omega, eps0, eps_f); }
  template <class T> static T integrity(T kappa, const CpmDamageConstants<T>& c) noexcept {
    return T(1) - (T(1) - c.eps0 / kappa) * c.inv_linear_den;
  }
};

namespace detail {
/// Whether omega <= 1 belongs to a damage law's domain (a law may say otherwise, as LinearDamage does).
template <class D> constexpr bool omega_at_most_one() noexcept {
  if constexpr (requires { D::omega_may_exceed_one; })
    return !D::omega_may_exceed_one;
  else
    return true;
}
} // namespace detail

/// What a damage law must provide to be used by CpmBond.
template <class L, class T>
concept CpmDamageLaw = requires(T k, T e0, T ef, const CpmDamageConstants<T>& c) {
  { L::template damage<T>(k, e0, ef) } -> std::convertible_to<T>;
  { L::template derivative<T>(k, e0, ef) } -> std::convertible_to<T>;
  { L::template inverse<T>(k, e0, ef) } -> std::convertible_to<T>;
  { L::template integrity<T>(k, c) } -> std::convertible_to<T>;
  { L::accepts_rel_ductility_one } -> std::convertible_to<bool>;
};

/// Yade's update (the default): after the radial return sigmaT = s sigmaT_trial, s = y/|sigmaT_trial|,
///   epsTPl += sigmaT_returned (1 - s) / G,
/// i.e. with the stress *after* the return, an increment s (1 - s) times the trial elastic strain
/// instead of (1 - s). The stress is still exactly on the yield circle; the missing part of the
/// plastic strain shows up as a slightly larger trial stress on the next step (docs/cpm.md, step 8).
struct YadeLaggedPlasticStrain {
  /// V a Vec3<T> and S its T, or W of them side by side (core/lanes.hpp: LaneVec3, Lanes).
  template <class V, class S> static V increment(const V& sigma_returned, const V& /*trial*/, S s, S inv_G) noexcept {
    return sigma_returned * ((S(1) - s) * inv_G);
  }
};

/// The textbook radial return: epsTPl += (1 - s) (epsT - epsTPl) = sigmaT_trial (1 - s) / G, so
/// that sigmaT = G (epsT - epsTPl) holds exactly after the step.
struct ReturnMappingPlasticStrain {
  template <class V, class S> static V increment(const V& /*returned*/, const V& trial, S s, S inv_G) noexcept {
    return trial * ((S(1) - s) * inv_G);
  }
};

template <class P, class T>
concept CpmPlasticUpdate = requires(const Vec3<T>& v, T s) {
  { P::increment(v, v, s, s) } -> std::convertible_to<Vec3<T>>;
};

/// W bonds of one CpmBond at once (bond/cpm_lanes.hpp); a friend, for the law's constants.
template <class Bond> struct CpmLaneLaw;

// ---------------------------------------------------------------------------------------------
// Parameters with Yade's names, meanings and defaults.
// ---------------------------------------------------------------------------------------------

/// A CPM material: the attributes of Yade's CpmMat (and its bases ElastMat, FrictMat), with
/// Yade's defaults. Yade's "must be given" attributes default to NaN and are rejected unset.
template <class T> struct CpmMaterial {
  /// Yade `young` [Pa]: bond normal modulus E, sigmaN = E epsN in compression and before damage
  /// (used in compression too; damage only softens tension).
  T young = T(1e9);
  /// Yade `poisson` [-]: the ratio G / E = ks / kn of the bond, NOT a Poisson ratio (seed 002's
  /// "bond Poisson ratio 0.65" is this ratio). sigmaT = G (epsT - epsTPl).
  T poisson = T(0.25);
  /// Yade `frictionAngle` [rad]: internal friction angle phi of the shear yield circle
  /// |sigmaT| <= sigmaT_0 (1 - omega) - sigmaN tan(phi).
  T friction_angle = T(0.5);
  /// Yade `sigmaT` [Pa], named for what it is: the undamaged cohesion c0 of the shear yield
  /// circle (CpmResult::sigma_t is the shear stress; the bond's strength in tension is
  /// CpmBond::crack_onset_stress() = E epsCrackOnset). Must be given.
  T cohesion = std::numeric_limits<T>::quiet_NaN();
  /// Yade `epsCrackOnset` [-]: eps0, the equivalent strain at which damage starts. Must be given.
  T eps_crack_onset = std::numeric_limits<T>::quiet_NaN();
  /// Yade `relDuctility` [-]: eps_f / eps0 >= 1 (seed 002's "relative ductility" 1.1). Must be given.
  T rel_ductility = std::numeric_limits<T>::quiet_NaN();
  /// Yade `equivStrainShearContrib` [-]: xi in eps_eq = sqrt(<epsN - epsNPl>_+^2 + xi^2 |epsT|^2)
  /// (seed 002's xi_1); 0 means shear never damages.
  T equiv_strain_shear_contrib = T(0);
  /// Yade `neverDamage`: omega stays 0 (the bond stays elastic in tension, still yields in shear).
  bool never_damage = false;
  /// Yade `isoPrestress` [Pa]: isotropic prestress; the law sees epsN + isoPrestress/E and
  /// subtracts isoPrestress from sigmaN at the end.
  T iso_prestress = T(0);
  /// Yade `density` [kg/m^3] (CpmMat's constructor sets 4800): not used by the law, kept so a
  /// scene can build its particles from the same record.
  T density = T(4800);
};

/// Attributes of Yade's Law2_ScGeom_CpmPhys_Cpm that act on the public model.
template <class T> struct CpmLawOptions {
  /// Yade `omegaThreshold` [-]: a bond in tension (epsN > 0) with omega > omegaThreshold is
  /// reported broken (Yade deletes it). The default 1 never breaks an exponential-law bond.
  T omega_threshold = T(1);
  /// Yade `epsSoft` [-]: compressive softening starts at epsN - epsNPl < epsSoft; only if
  /// epsSoft < 0 (Yade's default 1 switches it off).
  T eps_soft = T(1);
  /// Yade `relKnSoft` [-]: modulus of the softened compressive branch relative to E.
  T rel_kn_soft = T(0.3);
};

/// Bond geometry as Yade builds it on the first step of an interaction (Law2 "fresh").
template <class T> struct CpmBondGeometry {
  T cross_section; ///< A = pi min(R1, R2)^2 [m^2] (Yade crossSection)
  T ref_length;    ///< L0 [m] (Yade refLength): centre distance at bond creation, R for a wall
  T ref_pd;        ///< initial overlap R1 + R2 - L0 [m] (Yade refPD), 0 for a wall

  /// Two spheres of radii R1, R2 [m] whose centres are `distance` [m] apart when the bond forms.
  static CpmBondGeometry sphere_sphere(T R1, T R2, T distance) {
    range::length("R1", R1);
    range::length("R2", R2);
    range::length("distance", distance); // > 0: a zero-length bond has no strain
    const T r = std::min(R1, R2);
    return {std::numbers::pi_v<T> * r * r, distance, R1 + R2 - distance};
  }
  /// A sphere of radius R [m] bonded to a facet, wall or box: L0 = R, A = pi R^2, refPD = 0.
  static CpmBondGeometry sphere_wall(T R) {
    range::length("R", R);
    return {std::numbers::pi_v<T> * R * R, R, T(0)};
  }
  /// kn = E A / L0 [N/m] (Yade kn), for time-step estimates.
  T normal_stiffness(T E) const noexcept { return E * cross_section / ref_length; }
  /// ks = G A / L0 [N/m] (Yade ks).
  T shear_stiffness(T G) const noexcept { return G * cross_section / ref_length; }
  /// epsN = (d - L0) / L0 for the current centre distance d [m].
  T normal_strain(T distance) const noexcept { return (distance - ref_length) / ref_length; }
  /// Fn = sigmaN A [N], tension positive (Yade CpmPhys.Fn).
  T normal_force(T sigma_n) const noexcept { return sigma_n * cross_section; }
  /// Fs = sigmaT A [N] (Yade CpmPhys.Fs).
  Vec3<T> shear_force(const Vec3<T>& sigma_t) const noexcept { return sigma_t * cross_section; }
  /// The force on particle 1 [N], Fn n + Fs, with n the unit normal from particle 1 to particle 2
  /// and epsT the tangential displacement of 2 relative to 1 over L0 (Yade's ScGeom conventions);
  /// particle 2 receives the opposite force, both applied at the contact point (torques about the
  /// centres are the caller's). In tension Fn > 0 pulls particle 1 towards 2.
  Vec3<T> force_on_first(const Vec3<T>& n, T sigma_n, const Vec3<T>& sigma_t) const noexcept {
    return (sigma_n * cross_section) * n + sigma_t * cross_section;
  }
};

// ---------------------------------------------------------------------------------------------
// State and result.
// ---------------------------------------------------------------------------------------------

/// Per-bond state (48 bytes in double). Start from the default (virgin bond), or build a damaged
/// one with CpmBond::state_from_kappa / state_from_damage: omega must equal g(kappa), because the
/// law reuses the stored omega while kappa does not grow (Yade recomputes g(kappa) every step; the
/// results are the same for a consistent state).
template <class T> struct CpmState {
  T kappa = T(0);                          ///< kappaD [-]: largest equivalent strain so far
  T omega = T(0);                          ///< damage [-], = g(kappa) (kept so unloading needs no exp)
  T eps_n_pl = T(0);                       ///< epsNPl [-]: compressive plastic strain (epsSoft < 0 only)
  Vec3<T> eps_t_pl = Vec3<T>::Zero();      ///< epsTPl [-]: shear plastic strain, not rotated (as Yade)
};

template <class T> struct CpmResult {
  CpmState<T> state;                       ///< new state (the input state unless status is ok)
  T sigma_n = T(0);                        ///< sigmaN [Pa], tension positive, after isoPrestress
  Vec3<T> sigma_t = Vec3<T>::Zero();       ///< sigmaT [Pa]
  Status status = Status::ok;
  bool broken = false;                     ///< Yade would delete the bond: epsN > 0 and omega > omegaThreshold
  bool sliding = false;                    ///< the shear stress was returned to the yield circle this step
};

// ---------------------------------------------------------------------------------------------
// The law.
// ---------------------------------------------------------------------------------------------

/// One CPM bond law: parameters validated once, derived constants cached, `update` per bond and
/// step. `Damage` is Yade's damLaw as a type (ExponentialDamage = 1, LinearDamage = 0);
/// `Plastic` chooses Yade's lagged shear plastic strain (default) or the textbook return.
template <class T, class Damage = ExponentialDamage, class Plastic = YadeLaggedPlasticStrain>
  requires CpmDamageLaw<Damage, T> && CpmPlasticUpdate<Plastic, T>
class CpmBond {
public:
  using scalar_type = T;
  using state_type = CpmState<T>; ///< the per-bond history (BondLaw, concepts/bond.hpp)
  using damage_law = Damage;
  using plastic_update = Plastic;

  /// The bond law of two particles of one material (Yade Ip2 copies every value).
  static CpmBond make(const CpmMaterial<T>& m, const CpmLawOptions<T>& options = {}) {
    validate(m);
    validate(options);
    return CpmBond(m.young, m.young * m.poisson, std::tan(m.friction_angle), m, options);
  }

  /// The bond law between two different materials, averaged as Yade's Ip2 does: arithmetic means
  /// of every value; G = mean(poisson) mean(young); the friction angles are averaged before tan is
  /// taken; neverDamage if either has it. (Yade takes damLaw from material 1: here it is `Damage`.)
  static CpmBond make(const CpmMaterial<T>& a, const CpmMaterial<T>& b, const CpmLawOptions<T>& options = {}) {
    validate(a);
    validate(b);
    const auto avg = [](T x, T y) { return T(0.5) * (x + y); };
    CpmMaterial<T> m;
    m.young = avg(a.young, b.young);
    m.poisson = avg(a.poisson, b.poisson);
    m.friction_angle = avg(a.friction_angle, b.friction_angle);
    m.cohesion = avg(a.cohesion, b.cohesion);
    m.eps_crack_onset = avg(a.eps_crack_onset, b.eps_crack_onset);
    m.rel_ductility = avg(a.rel_ductility, b.rel_ductility);
    m.equiv_strain_shear_contrib = avg(a.equiv_strain_shear_contrib, b.equiv_strain_shear_contrib);
    m.never_damage = a.never_damage || b.never_damage;
    m.iso_prestress = avg(a.iso_prestress, b.iso_prestress);
    m.density = avg(a.density, b.density);
    return make(m, options);
  }

  // --- parameters (Yade CpmPhys names in brackets)
  T young() const noexcept { return E_; }                         ///< E [Pa] (CpmPhys.E)
  T shear_modulus() const noexcept { return G_; }                 ///< G = poisson E [Pa] (CpmPhys.G)
  T tan_friction_angle() const noexcept { return tan_phi_; }      ///< [-] (tanFrictionAngle)
  T cohesion() const noexcept { return c0_; }                     ///< sigmaT_0 [Pa] (undamagedCohesion)
  T eps_crack_onset() const noexcept { return dc_.eps0; }         ///< eps0 [-]
  T eps_fracture() const noexcept { return dc_.eps_f; }           ///< eps_f = relDuctility eps0 [-] (epsFracture)
  T equiv_strain_shear_contrib() const noexcept { return xi_; }   ///< xi [-]
  bool never_damage() const noexcept { return never_damage_; }
  T iso_prestress() const noexcept { return prestress_; }         ///< [Pa]
  const CpmLawOptions<T>& options() const noexcept { return options_; }
  /// The stress at which an undamaged bond starts to damage in pure tension, E eps0 [Pa] (the peak
  /// of sigmaN(epsN): the bond's strength in tension).
  T crack_onset_stress() const noexcept { return E_ * dc_.eps0; }

  /// omega = g(kappa) for this bond (0 if neverDamage).
  T damage(T kappa) const noexcept { return never_damage_ ? T(0) : Damage::damage(kappa, dc_.eps0, dc_.eps_f); }
  T damage_derivative(T kappa) const noexcept {
    return never_damage_ ? T(0) : Damage::derivative(kappa, dc_.eps0, dc_.eps_f);
  }
  T damage_inverse(T omega) const noexcept { return Damage::inverse(omega, dc_.eps0, dc_.eps_f); }

  /// A state with the given history variable kappa (omega = g(kappa), no plastic strain).
  CpmState<T> state_from_kappa(T kappa) const noexcept {
    CpmState<T> s;
    s.kappa = kappa;
    s.omega = damage(kappa);
    return s;
  }
  /// A state with damage omega (Yade setDamage): kappa = g^-1(omega).
  CpmState<T> state_from_damage(T omega) const noexcept {
    if (never_damage_) return {};
    return state_from_kappa(damage_inverse(omega));
  }
  /// Yade relResidualStrength (output only): 1 below the onset, else (1 - omega) kappa / eps0.
  T relative_residual_strength(const CpmState<T>& s) const noexcept {
    return s.kappa < dc_.eps0 ? T(1) : (T(1) - s.omega) * s.kappa / dc_.eps0;
  }
  /// Elastic energy of the bond per unit volume A L0 [J/m^3], as Yade's Law2.elasticEnergy:
  /// sigmaN^2 / (2 (1 - H omega) E) + |sigmaT|^2 / (2 G).
  T elastic_energy_density(const CpmResult<T>& r, T eps_n) const noexcept {
    const T en = eps_n + prestress_strain_ - r.state.eps_n_pl;
    const T k = (en > T(0) ? T(1) - r.state.omega : T(1)) * E_;
    const T sn = r.sigma_n + prestress_;
    return (k > T(0) ? sn * sn / (T(2) * k) : T(0)) + r.sigma_t.squaredNorm() * (T(0.5) * inv_G_);
  }

  /// One step of the cohesive bond (docs/cpm.md, "Every step", items 2-11). eps_n [-] is the normal
  /// strain (d - L0)/L0, eps_t [-] the total shear strain vector. NaN/Inf anywhere, in the
  /// inputs, the state or the stresses they would give (a strain so large that E epsN, or with
  /// xi > 0 its square, overflows): Status::non_finite_input, state unchanged, stresses zero.
  CpmResult<T> update(const CpmState<T>& s, T eps_n, const Vec3<T>& eps_t) const noexcept {
    return step<true>(s, eps_n, eps_t);
  }

  /// The same law for a non-cohesive CPM contact (Yade's isCohesive = false, for contacts made
  /// after Ip2.cohesiveThresholdIter): omega = 1, so no tension (broken as soon as epsN > 0) and
  /// pure Coulomb friction |sigmaT| <= -sigmaN tan(phi) in compression. kappa is left as given.
  CpmResult<T> update_noncohesive(const CpmState<T>& s, T eps_n, const Vec3<T>& eps_t) const noexcept {
    return step<false>(s, eps_n, eps_t);
  }

private:
  CpmBond(T E, T G, T tan_phi, const CpmMaterial<T>& m, const CpmLawOptions<T>& o)
      : E_(E), G_(G), inv_E_(T(1) / E), inv_G_(T(1) / G), tan_phi_(tan_phi), c0_(m.cohesion),
        xi_(m.equiv_strain_shear_contrib), xi2_(m.equiv_strain_shear_contrib * m.equiv_strain_shear_contrib),
        never_damage_(m.never_damage), prestress_(m.iso_prestress), prestress_strain_(m.iso_prestress / E),
        options_(o) {
    dc_.eps0 = m.eps_crack_onset;
    dc_.eps_f = m.eps_crack_onset * m.rel_ductility;
    dc_.inv_eps_f = T(1) / dc_.eps_f;
    dc_.inv_linear_den = dc_.eps_f > dc_.eps0 ? T(1) / (T(1) - dc_.eps0 / dc_.eps_f) : T(0);
    // neverDamage folded into the onset: kappa never reaches +inf, so omega stays 0 branch-free.
    onset_ = m.never_damage ? std::numeric_limits<T>::infinity() : dc_.eps0;
    eps_soft_ = o.eps_soft < T(0) ? o.eps_soft : -std::numeric_limits<T>::infinity();
    E_soft_ = E * o.rel_kn_soft;
  }

  static void validate(const CpmMaterial<T>& m) {
    // physical ranges (core/range.hpp). A bond modulus from soft polymers to diamond: outside it
    // kn dt^2/m under- or overflows. With the density's range the wave speed sqrt(young/density)
    // (ice: 3.1e3 m/s) lies in [0.1, 1e6] m/s, so it needs no check of its own.
    range::modulus("young", m.young);
    check::positive("poisson", m.poisson, "(0, inf) (CPM's poisson is G/E = ks/kn, not a Poisson ratio)");
    range::friction_angle("frictionAngle", m.friction_angle);
    check::closed("sigmaT", m.cohesion, T(0), T(1e11), "[0, 1e11] Pa (the cohesion; must be given, Yade's default is NaN)");
    check::positive("epsCrackOnset", m.eps_crack_onset, "(0, inf) (must be given; Yade's default is NaN)");
    if (Damage::accepts_rel_ductility_one)
      check::require(std::isfinite(m.rel_ductility) && m.rel_ductility >= T(1), "relDuctility", m.rel_ductility,
                     "[1, inf) (must be given; Yade's default is NaN)");
    else
      check::require(std::isfinite(m.rel_ductility) && m.rel_ductility > T(1), "relDuctility", m.rel_ductility,
                     "(1, inf) for the linear damage law (must be given; Yade's default is NaN)");
    const T eps_f = m.eps_crack_onset * m.rel_ductility;
    check::require(std::isfinite(eps_f) && std::isfinite(T(1) / eps_f), "epsCrackOnset", m.eps_crack_onset,
                   "(0, inf) with epsCrackOnset * relDuctility and its inverse finite");
    check::non_negative("equivStrainShearContrib", m.equiv_strain_shear_contrib, "[0, inf)");
    check::finite("isoPrestress", m.iso_prestress);
    range::density("density", m.density);
    // the bond's shear modulus young * poisson (ks = poisson kn) is a derived modulus
    check::require(std::isfinite(m.young * m.poisson) && m.young * m.poisson >= T(1e2) && m.young * m.poisson <= T(1e15),
                   "poisson", m.poisson, "(0, inf) with young * poisson (the shear modulus) in [1e2, 1e15] Pa");
  }
  static void validate(const CpmLawOptions<T>& o) {
    check::non_negative("omegaThreshold", o.omega_threshold, "[0, inf)");
    check::finite("epsSoft", o.eps_soft);
    check::positive("relKnSoft", o.rel_kn_soft, "(0, inf)");
  }

  template <bool Cohesive> CpmResult<T> step(const CpmState<T>& s, T eps_n_in, const Vec3<T>& eps_t) const noexcept {
    const T eps_n = eps_n_in + prestress_strain_; // 2. prestress enters as a strain
    return stress_step<Cohesive>(s, eps_n, eps_t, damage_step<Cohesive>(s, eps_n, eps_t));
  }

public:
  /// The two halves of one update, for batch callers (update_bonds): damage_step needs only
  /// kappa and may call exp; stress_step does the rest. update() is stress_step(damage_step()).
  struct DamageStep {
    T kappa;     ///< new kappa [-]
    T omega;     ///< new omega [-]
    T integrity; ///< 1 - omega [-], computed without cancellation where it was evaluated
  };

  /// Steps 3-5 for the prestressed normal strain eps_n (= epsN + isoPrestress/E).
  template <bool Cohesive = true>
  DamageStep damage_step(const CpmState<T>& s, T eps_n, const Vec3<T>& eps_t) const noexcept {
    if constexpr (!Cohesive) {
      return {s.kappa, T(1), T(0)};
    } else {
      // 3.-4. seed 002 eq 7 (Yade's form): equivalent strain from the positive part of the normal
      //       strain and the TOTAL shear strain, kappa = its maximum so far
      // (xi = 0, Yade's default, needs neither the squares nor the sqrt, and cannot overflow)
      const T pos = std::max(eps_n - s.eps_n_pl, T(0));
      T candidate = pos;
      if (xi2_ != T(0)) candidate = std::sqrt(pos * pos + xi2_ * eps_t.squaredNorm());
      DamageStep d;
      d.kappa = std::max(s.kappa, candidate);
      // 5. omega = g(kappa), evaluated only when kappa grew past the onset (no exp below it or
      //    while unloading: omega is then the stored g(kappa))
      if (d.kappa >= onset_) {
        if (d.kappa > s.kappa) {
          d.integrity = Damage::integrity(d.kappa, dc_);
          d.omega = T(1) - d.integrity;
        } else {
          d.integrity = T(1) - s.omega;
          d.omega = s.omega;
        }
      } else {
        d.integrity = T(1);
        d.omega = T(0);
      }
      return d;
    }
  }

  /// Steps 6-11 given the damage of this step.
  template <bool Cohesive = true>
  CpmResult<T> stress_step(const CpmState<T>& s, T eps_n, const Vec3<T>& eps_t, const DamageStep& d) const noexcept {
    CpmResult<T> r;
    CpmState<T>& n = r.state;
    n.kappa = d.kappa;
    n.omega = Cohesive ? d.omega : s.omega;
    n.eps_n_pl = s.eps_n_pl;
    n.eps_t_pl = s.eps_t_pl;
    const T omega = d.omega;
    const T en = eps_n - s.eps_n_pl; // elastic normal strain
    // 6. seed 002 eq 6: damage acts in tension only; unloading is secant to the origin
    const T factor = en > T(0) ? d.integrity : T(1); // a select, not a branch
    T sigma_n = E_ * (factor * en);
    // 7. compressive softening (Law2.epsSoft < 0 only; eps_soft_ = -inf otherwise), as docs/cpm.md
    //    states it: the softened line is written in the elastic strain epsN - epsNPl, so under
    //    continued compression the stress levels off at a value that depends on the step size
    //    (each step restarts the line from the last returned point). Not covered by Yade's histories.
    if (en < eps_soft_) {
      const T sigma_soft = E_ * options_.eps_soft + E_soft_ * (en - options_.eps_soft);
      if (sigma_soft > sigma_n) {
        n.eps_n_pl += (sigma_n - sigma_soft) * inv_E_;
        sigma_n = sigma_soft;
      }
    }
    // 8. seed 002 eq 8 (tau = k_t eps_t, elastic trial) and Yade's Mohr-Coulomb circle with cohesion
    //    degraded by damage, radial return
    const Vec3<T> trial = G_ * (eps_t - s.eps_t_pl);
    const T y = std::max(T(0), c0_ * (T(1) - omega) - sigma_n * tan_phi_);
    const T t2 = trial.squaredNorm();
    if (t2 > y * y) {
      // y = 0 is common: in tension past eps0 with c0 = E eps0 tan(phi) (seed 002 eq 10) the circle
      // is (1 - omega) E tan(phi) (eps0 - en) < 0, so a damaging bond carries no shear; the scale is
      // then exactly 0 without a sqrt and a division
      const T scale = y > T(0) ? y / std::sqrt(t2) : T(0);
      r.sigma_t = trial * scale;
      n.eps_t_pl += Plastic::increment(r.sigma_t, trial, scale, inv_G_);
      r.sliding = true;
    } else {
      r.sigma_t = trial;
    }
    // 10. prestress back out of the stress; 11. Yade's deletion rule
    r.sigma_n = sigma_n - prestress_;
    r.broken = eps_n > T(0) && (!Cohesive || omega > options_.omega_threshold);
    // one finiteness test covers inputs, state and overflow: NaN/Inf reaches one of these (the
    // input omega too: a NaN damage below the onset would otherwise come back as 0, repaired)
    const T check = r.sigma_n + r.sigma_t.sum() + n.kappa + n.omega + n.eps_n_pl + n.eps_t_pl.sum() + s.omega;
    // a state outside the law's domain is refused, not repaired: omega in [0, 1] (>= 0 for a law
    // whose omega passes 1, as Yade's linear one), kappa >= 0
    const bool in_domain =
        s.omega >= T(0) && (!detail::omega_at_most_one<Damage>() || s.omega <= T(1)) && s.kappa >= T(0);
    if (!(check - check == T(0)) || !in_domain) {
      r.state = s;
      r.sigma_n = T(0);
      r.sigma_t.setZero();
      r.status = check - check == T(0) ? Status::out_of_range : Status::non_finite_input;
      r.broken = false;
      r.sliding = false;
    }
    return r;
  }

  /// isoPrestress / E [-], the strain the prestress adds to epsN (for batch callers).
  T prestress_strain() const noexcept { return prestress_strain_; }

private:
  template <class Bond> friend struct CpmLaneLaw;
  T E_, G_, inv_E_, inv_G_, tan_phi_, c0_, xi_, xi2_;
  bool never_damage_;
  T prestress_, prestress_strain_;
  CpmLawOptions<T> options_;
  CpmDamageConstants<T> dc_{};
  T onset_{}, eps_soft_{}, E_soft_{};

};

/// update(law, state, epsN, epsT) -> {state, sigmaN, sigmaT, status, broken, sliding}.
template <class T, class D, class P>
CpmResult<T> update(const CpmBond<T, D, P>& law, const CpmState<T>& s, T eps_n, const Vec3<T>& eps_t) noexcept {
  return law.update(s, eps_n, eps_t);
}

/// Every bond of a scene in one call: states updated in place (left unchanged where the status is
/// not ok), stresses written out. The spans must have equal lengths. Returns the number of bonds
/// whose status is not ok; `broken` (optional, may be empty) receives Yade's deletion flag.
template <class T, class D, class P>
std::size_t update_bonds(const CpmBond<T, D, P>& law, std::span<CpmState<T>> states, std::span<const T> eps_n,
                         std::span<const Vec3<T>> eps_t, std::span<T> sigma_n, std::span<Vec3<T>> sigma_t,
                         std::span<unsigned char> broken = {}) noexcept {
  std::size_t failed = 0;
  const std::size_t count = states.size();
  const bool want_broken = broken.size() == count;
  // A local copy of the parameters: the compiler then knows the output stores cannot change them
  // and keeps them in registers instead of reloading every constant for every bond. (A split into a
  // damage pass and a stress pass over chunks saved 1 ns on damaging bonds but cost 1 ns on elastic
  // and sliding ones, which dominate a scene: measured, not kept.)
  const CpmBond<T, D, P> local = law;
  for (std::size_t i = 0; i < count; ++i) {
    const CpmResult<T> r = local.update(states[i], eps_n[i], eps_t[i]);
    states[i] = r.state;
    sigma_n[i] = r.sigma_n;
    sigma_t[i] = r.sigma_t;
    if (want_broken) broken[i] = static_cast<unsigned char>(r.broken);
    failed += r.status != Status::ok;
  }
  return failed;
}

} // namespace icefrac
