#pragma once
// From a row of seed 001 Tables 7-8 to the laws of the DEM scene: the cohesive bond law of a
// face of given area and centre distance, and the contact laws of free blocks and of the
// lighthouse. Computed once when the scene is built.
//
// What Table 9 really used (docs/references.md, "seed 001 Table 9"): porosity
// eta = 1 - 700/917, E_r = E_ice (1 - sqrt(eta)) (eq 14), T_x = 2c cos phi/(1 + sin phi) and
// tau = c (eq 7), G_I = K_I^2/E_ice of the level ice (not the porosity-scaled eq 15-17 the text
// describes), G_II = G_I/(1 - nu^2), G_z = G_x L_z/L_x, delta^F = G/(A_TSLC T) (eq 8) with one
// area A_TSLC = 0.2683.
//
// The DEM blocks are rigid, so the bond must carry the elasticity of the bulk too: its penalty is
// the paper's interface stiffness T/(lambda_1 delta^F) in series with the bulk E_r/L over the
// centre distance L. Folded into the curve, the bulk stretches it by t T L/(E_r delta_I^F):
//   - the knee: the paper's tabulated load curve, (0, 0) (lambda_1, 1) (lambda_2, q)
//     (1, 0) with lambda_2 = 0.1 and the area A_TSLC, each point moved by t_k T L/(E_r delta_I^F).
//     The bulk returns on unloading what it took, so the area stays A_TSLC exactly;
//   - the exponential (default): linear up to lambda_1,eff = lambda_1 + T L/(E_r delta_I^F), then an
//     exponential tail re-fitted to the area A_TSLC.
// Either way G and delta^F are the paper's.
#include "scene_data.hpp"

#include <icefrac/cohesive/cohesive_law.hpp>
#include <icefrac/cohesive/porosity.hpp>
#include <icefrac/cohesive/tslc.hpp>
#include <icefrac/contact/coulomb.hpp>
#include <icefrac/contact/damping.hpp>
#include <icefrac/contact/friction.hpp>
#include <icefrac/contact/hertz.hpp>
#include <icefrac/core/angle.hpp>
#include <icefrac/core/error.hpp>
#include <icefrac/fracture/strength.hpp>

#include <cmath>
#include <limits>
#include <utility>
#include <variant>

namespace icefrac::rubble {

/// The bond's normalized load curve, one of two shapes (header comment); each member visits the
/// one it holds, which every bond of a run shares.
template <class T> class BondCurve {
public:
  using scalar_type = T;
  explicit BondCurve(TabulatedTslc<T> knee) : curve_(std::move(knee)) {}
  explicit BondCurve(ExponentialTslc<T> exponential) : curve_(exponential) {}
  T value(T l) const noexcept { return visit([&](const auto& c) { return c.value(l); }); }
  T integral(T l) const noexcept { return visit([&](const auto& c) { return c.integral(l); }); }
  T area() const noexcept { return visit([](const auto& c) { return c.area(); }); }
  T initial_slope() const noexcept { return visit([](const auto& c) { return c.initial_slope(); }); }
  T onset() const noexcept { return visit([](const auto& c) { return c.onset(); }); }
  T rise_end() const noexcept { return visit([](const auto& c) { return c.rise_end(); }); }
  T dissipation_between(T a, T b) const noexcept { return visit([&](const auto& c) { return c.dissipation_between(a, b); }); }
  bool tabulated() const noexcept { return std::holds_alternative<TabulatedTslc<T>>(curve_); }

private:
  // std::visit may throw bad_variant_access (never here: nothing leaves the variant valueless);
  // get_if keeps the members noexcept
  template <class F> T visit(F&& f) const noexcept {
    if (const auto* k = std::get_if<TabulatedTslc<T>>(&curve_)) return f(*k);
    return f(*std::get_if<ExponentialTslc<T>>(&curve_));
  }
  std::variant<ExponentialTslc<T>, TabulatedTslc<T>> curve_;
};

template <class T> using BondLaw = CohesiveLaw<T, BondCurve<T>, PowerLawMixedMode<T>>;
template <class T> using Friction = CoulombFriction<T, FrictionDecay<T>>;

/// Everything a run needs from one simulation of Tables 7-8.
template <class T> struct RubbleMaterial {
  T porosity;          ///< eta [-]
  T modulus;           ///< E_r [Pa], eq 14
  T tensile;           ///< T_x [Pa], eq 7
  T shear;             ///< tau = c [Pa], eq 7
  T compressive;       ///< C_x [Pa], eq 7 (reported; the bulk is not crushed in this DEM)
  T G_I;               ///< [J/m^2] for a lateral face
  T G_II;              ///< [J/m^2]
  T lambda_1;          ///< the paper's onset of damage (Table 9) [-]
  T area;              ///< A_TSLC [-]
  bool knee = false;   ///< the bond curve's shape: the paper's tabulated knee instead of the exponential tail
  T xmu;               ///< XMU [-] of eq 9 (section 3.1: 1)
  FrictionCoefficients<T> ice_ice;       ///< Table 6 set with the simulation's D_c
  FrictionCoefficients<T> ice_structure; ///< section 4.2: 0.1, 0.05, 0.02
  T contact_damping;   ///< VDC [-] (section 4.3: 20 % of critical)
  T mass_damping;      ///< D [1/s] of eq 22

  static RubbleMaterial from(const Simulation& sim) {
    const Event& ev = event(sim.event);
    RubbleMaterial m{};
    m.porosity = porosity_from_densities(T(rubble_density), T(pure_ice_density));
    m.modulus = rubble_modulus(T(ice_modulus), m.porosity);
    const T c = T(sim.cohesion_kpa * 1e3), phi = deg(T(sim.friction_deg));
    const auto mc = MohrCoulombStrength<T>::from_cohesion_friction(c, phi);
    m.tensile = mc.tensile();
    m.shear = mc.shear();
    m.compressive = mc.compressive();
    const T K = T(sim.toughness_kpa * 1e3);
    const auto G = table9_fracture_energies(K, T(ice_modulus), T(poisson)); // docs/references.md
    m.G_I = G.mode_I;
    m.G_II = G.mode_II;
    m.lambda_1 = T(sim.event == 1 ? paper_lambda1_event1 : paper_lambda1_event2);
    m.area = T(paper_tslc_area);
    m.xmu = T(1);
    m.ice_ice = {T(0.56), T(0.06), T(sim.decay)}; // Table 6: mu_S, mu_D; D_c of Tables 7-8
    m.ice_structure = friction_sets::ice_structure<T>;
    m.contact_damping = seed001_contact_damping_ratio<T>;
    m.mass_damping = mass_damping_coefficient(T(ev.mass_damping_ratio), seed001_f_low<T>);
    return m;
  }

  T delta_I_F(T G_scale = T(1)) const { return G_scale * G_I / (area * tensile); } ///< eq 8 [m]

  /// The onset of the bond curve for a face whose blocks' centres are `distance` [m] apart:
  /// interface and bulk in series (see the header comment).
  T bond_onset(T distance, T G_scale = T(1)) const {
    return lambda_1 + tensile * distance / (modulus * delta_I_F(G_scale));
  }

  /// The bond law of a face between blocks `distance` [m] apart; G_scale [-] scales both
  /// energies (Table 9: L_z/L_x for a horizontal face).
  BondLaw<T> bond_law(T distance, T G_scale = T(1)) const {
    CohesiveParameters<T> p{tensile, shear, G_scale * G_I, G_scale * G_II, T(0)};
    return BondLaw<T>(p, bond_curve(distance, G_scale), PowerLawMixedMode<T>(xmu));
  }

  /// The bond's curve for that face (header comment). The knee in series with a bulk so soft that
  /// the knee would fall behind the peak (a snap-back, centre distances above about 1.7 m) keeps
  /// the knee lambda_2 - lambda_1 past the peak, its height re-fitted to the area.
  BondCurve<T> bond_curve(T distance, T G_scale = T(1)) const {
    const T onset = bond_onset(distance, G_scale);
    if (!knee) return BondCurve<T>(ExponentialTslc<T>::with_area(onset, area));
    const T lambda_2 = T(paper_tslc_knee);
    const auto paper = TabulatedTslc<T>::knee_with_area(lambda_1, lambda_2, area);
    const T bulk = onset - lambda_1, q = paper.tractions()[2];
    if (bulk * (T(1) - q) < lambda_2 - lambda_1) return BondCurve<T>(paper.in_series_with(bulk));
    return BondCurve<T>(TabulatedTslc<T>::knee_with_area(onset, onset + (lambda_2 - lambda_1), area));
  }

  HertzNormal<T> block_block() const { return HertzNormal<T>::from_materials(modulus, T(poisson), modulus, T(poisson)); }
  HertzNormal<T> block_structure() const {
    return HertzNormal<T>::from_materials(modulus, T(poisson), std::numeric_limits<T>::infinity(), T(poisson));
  }
  Friction<T> friction_ice_ice() const {
    return Friction<T>::make(FrictionDecay<T>::make(ice_ice), mindlin_stiffness_ratio(T(poisson)));
  }
  Friction<T> friction_ice_structure() const {
    return Friction<T>::make(FrictionDecay<T>::make(ice_structure), mindlin_stiffness_ratio(T(poisson)));
  }
};

} // namespace icefrac::rubble
