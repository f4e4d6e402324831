#pragma once
// Level ice to ice rubble by porosity, seed 001 eq 14-17, and the fracture energy of eq 15.
// These are calibration relations (called once when a scene is built), so they validate their
// arguments and throw ParameterError; none of them is on a hot path.
//
// What seed 001 Table 9 really used (docs/references.md, "seed 001 Table 9"; tested):
//   eta = 1 - rho_r/rho_pure = 1 - 700/917 = 0.2366 (the text rounds it to 0.24, which gives
//   E_r = 2040 instead of the table's 2054); E_r and K_Icr scaled by (1 - sqrt(eta)); but
//   G_I = K_I^2/E_ice of the *level* ice (not porosity-scaled, no (1 - nu^2)), G_II = G_I/(1 - nu^2),
//   and E_eff = E_r (1 - nu^2) (the text's 5/6 E gives 1712, not 1864).
#include "icefrac/core/range.hpp"

#include <cmath>

namespace icefrac {

/// eta = 1 - rho_r/rho_pure [-]: porosity of rubble of bulk density rho_r [kg/m^3] made of ice of
/// density rho_pure [kg/m^3] (seed 001 section 3.2: 700 and 917 give 0.2366). 0 < rho_r <= rho_pure.
template <class T> T porosity_from_densities(T rho_rubble, T rho_pure) {
  range::density("rho_pure", rho_pure);
  range::density("rho_rubble", rho_rubble);
  check::require(rho_rubble <= rho_pure, "rho_rubble", rho_rubble, "[1, rho_pure] kg/m^3");
  return T(1) - rho_rubble / rho_pure;
}

/// The scaling factor 1 - sqrt(eta) [-] of seed 001 eq 14 and 16; eta [-] in [0, 1).
template <class T> T porosity_factor(T eta) {
  check::half_open("eta", eta, T(0), T(1), "[0, 1)");
  return T(1) - std::sqrt(eta);
}

/// E_r = E_ice (1 - sqrt(eta)) [Pa], seed 001 eq 14. E_ice [Pa] > 0, eta [-] in [0, 1).
template <class T> T rubble_modulus(T E_ice, T eta) { // seed 001 eq 14
  range::modulus("E_ice", E_ice);
  return E_ice * porosity_factor(eta);
}

/// K_Icr = K_I (1 - sqrt(eta)) [Pa sqrt(m)], seed 001 eq 16. K_I [Pa sqrt(m)] > 0.
template <class T> T rubble_toughness(T K_I, T eta) { // seed 001 eq 16
  range::toughness("K_I", K_I);
  return K_I * porosity_factor(eta);
}

/// G = (1 - nu^2) K^2 / E [J/m^2], seed 001 eq 15 (plane-strain Irwin relation).
/// K [Pa sqrt(m)] > 0, E [Pa] > 0, nu [-] in [0, 0.5).
template <class T> T fracture_energy(T K, T E, T nu) { // seed 001 eq 15
  range::toughness("K", K);
  range::modulus("E", E);
  check::half_open("nu", nu, T(0), T(0.5), "[0, 0.5)");
  return (T(1) - nu * nu) * K * K / E;
}

/// Mode I and mode II fracture energies [J/m^2] of a cohesive face.
template <class T> struct FractureEnergies {
  T mode_I;  ///< G_I [J/m^2]
  T mode_II; ///< G_II [J/m^2]
};

/// The fracture energies seed 001 Table 9 actually used (not eq 15-17 as printed, see the header
/// comment): G_I = K_I^2/E_ice of the level ice and G_II = G_I/(1 - nu^2). K_I [Pa sqrt(m)] > 0,
/// E_ice [Pa] > 0, nu [-] in [0, 0.5). Scale both by L_z/L_x for a face normal to z (Table 9).
template <class T> FractureEnergies<T> table9_fracture_energies(T K_I, T E_ice, T nu) {
  range::toughness("K_I", K_I);
  range::modulus("E_ice", E_ice);
  check::half_open("nu", nu, T(0), T(0.5), "[0, 0.5)");
  const T G_I = K_I * K_I / E_ice;
  return {G_I, G_I / (T(1) - nu * nu)};
}

/// G_r = (1 - sqrt(eta)) G_ice [J/m^2], seed 001 eq 17: eq 15 with eq 14 and 16 substituted.
template <class T> T rubble_fracture_energy(T G_ice, T eta) { // seed 001 eq 17
  range::fracture_energy("G_ice", G_ice);
  return G_ice * porosity_factor(eta);
}

/// E_eff = E_r (1 - nu^2) [Pa]: the cohesive-element modulus seed 001 Table 9 lists (1869 for its
/// 1864; the text's "5/6 E" does not reproduce it, see effective_modulus_five_sixths).
template <class T> T effective_modulus(T E_r, T nu) {
  range::modulus("E_r", E_r);
  check::half_open("nu", nu, T(0), T(0.5), "[0, 0.5)");
  return E_r * (T(1) - nu * nu);
}

/// E_eff = 5/6 E [Pa], as seed 001 section 3.1 states it (Table 9 did not use it).
template <class T> T effective_modulus_five_sixths(T E) {
  range::modulus("E", E);
  return E * T(5) / T(6);
}

/// The rubble properties of one scene, computed once from the level ice (seed 001 eq 14-17).
template <class T> struct RubbleProperties {
  T porosity;        ///< eta [-]
  T modulus;         ///< E_r [Pa], eq 14
  T toughness;       ///< K_Icr [Pa sqrt(m)], eq 16
  T fracture_energy; ///< G_r = (1 - nu^2) K_Icr^2 / E_r [Pa m = J/m^2], eq 15 on the scaled values (= eq 17)

  /// E_ice [Pa] > 0, K_I [Pa sqrt(m)] > 0, nu [-] in [0, 0.5), eta [-] in [0, 1).
  static RubbleProperties from_level_ice(T E_ice, T K_I, T nu, T eta) {
    const T E_r = rubble_modulus(E_ice, eta), K_r = rubble_toughness(K_I, eta);
    return {eta, E_r, K_r, icefrac::fracture_energy(K_r, E_r, nu)};
  }
  /// The same with eta = 1 - rho_r/rho_pure (densities [kg/m^3]).
  static RubbleProperties from_densities(T E_ice, T K_I, T nu, T rho_rubble, T rho_pure) {
    return from_level_ice(E_ice, K_I, nu, porosity_from_densities(rho_rubble, rho_pure));
  }
};

} // namespace icefrac
