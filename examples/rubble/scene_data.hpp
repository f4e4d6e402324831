#pragma once
// The rubble scene as the paper describes it (seed 001), as data: the two measured sub-load
// events (Table 1), the parameter sets of the two parametric studies (Tables 7 and 8), the
// ice-to-ice friction sets (Table 6), the measured and simulated statistics of the total force
// (Tables 10 and 11) and the measured panel line loads (Tables 2 and 3). Every row names the
// table it comes from; nothing here is computed.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace icefrac::rubble {

/// Seed 001 Table 1 (with Table 4 and sections 4.3, 5). Event 2 is printed "3103_0900" in
/// Table 1 and "2103_0900" everywhere else: the same event (seeds/README.md).
struct Event {
  int number;                 ///< 1 or 2
  std::string_view id;        ///< STRICE 2002 database id
  double thickness;           ///< h_avg [m]
  double drift_speed;         ///< V_i [m/s]
  double drift_direction_deg; ///< theta [deg] from North (the ice comes from there)
  double element_z;           ///< bulk element size in z [m] (section 4: 190 mm and 125 mm)
  double mass_damping_ratio;  ///< zeta [-] of eq 22 (section 4.3: 0.75 % and 0.5 %)
  double duration;            ///< [s] the measured record Tables 2-3 and 10-11 are over (Table 1)
  double measured_rate;       ///< [Hz] the measuring system's sampling rate (section 5: 50 Hz and 30 Hz)
};

inline constexpr std::array<Event, 2> events{{
    {1, "0603_0600", 0.760, 0.25, 45.0, 0.190, 0.0075, 120, 50}, // Table 1 row 1; section 5
    {2, "2103_0900", 0.500, 0.15, 45.0, 0.125, 0.005, 120, 30},  // Table 1 row 2; section 5
}};

/// One simulation of the parametric studies: seed 001 Table 7 (1-1 .. 1-6, event 1) and
/// Table 8 (2-1 .. 2-7, event 2). Units as printed: kPa, degrees, kPa sqrt(m); D_c multiplies a
/// speed in eq 21, so its unit is s/m (printed "[-]").
struct Simulation {
  std::string_view name;  ///< "1-1"
  int event;              ///< 1 or 2
  double cohesion_kpa;    ///< c [kPa]
  double friction_deg;    ///< phi [deg]
  double decay;           ///< D_c [s/m] of the ice-ice friction (eq 21)
  double toughness_kpa;   ///< K_I^c of the level ice [kPa sqrt(m)]
  // the paper's simulated statistics of P_t, Table 10 (event 1) or Table 11 (event 2)
  double paper_peak_mn, paper_mean_mn, paper_std_mn;
};

inline constexpr std::array<Simulation, 13> simulations{{
    // Table 7 columns 1.1 .. 1.6 and Table 10 columns 1-1 .. 1-6
    {"1-1", 1, 67, 40, 10.4, 175, 0.40, 0.22, 0.06},
    {"1-2", 1, 36, 40, 10.4, 175, 0.27, 0.16, 0.03},
    {"1-3", 1, 67, 20, 10.4, 175, 0.29, 0.19, 0.03},
    {"1-4", 1, 67, 60, 10.4, 175, 0.60, 0.17, 0.06},
    {"1-5", 1, 67, 40, 10.4, 100, 0.39, 0.20, 0.05},
    {"1-6", 1, 67, 40, 10.4, 250, 0.34, 0.21, 0.04},
    // Table 8 columns 2-1 .. 2-7 and Table 11 columns 2-1 .. 2-7
    {"2-1", 2, 36, 40, 6.61, 175, 0.33, 0.21, 0.04},
    {"2-2", 2, 67, 40, 6.61, 175, 0.70, 0.47, 0.12},
    {"2-3", 2, 36, 20, 6.61, 175, 0.41, 0.23, 0.04},
    {"2-4", 2, 36, 60, 6.61, 175, 0.50, 0.31, 0.08},
    {"2-5", 2, 36, 40, 2.00, 175, 0.42, 0.30, 0.05},
    {"2-6", 2, 36, 40, 6.61, 100, 0.44, 0.29, 0.05},
    {"2-7", 2, 36, 40, 6.61, 250, 0.48, 0.29, 0.06},
}};

/// The measured statistics of P_t [MN]: the "Measured" columns of Table 10 and Table 11.
struct MeasuredForce {
  double peak_mn, mean_mn, std_mn;
};
inline constexpr std::array<MeasuredForce, 2> measured_force{{
    {0.43, 0.09, 0.07}, // Table 10, event 1 (0603_0600)
    {0.36, 0.18, 0.07}, // Table 11, event 2 (2103_0900)
}};

/// Measured panel line loads [kN/m] of panels 1..9 (width L_i = 1.21 m): Table 2 (event 1) and
/// Table 3 (event 2), columns P_mean, P_max, P_st.dev and P(P_t^max).
struct PanelLineLoads {
  std::array<double, 9> mean, max, std, at_peak;
};
inline constexpr std::array<PanelLineLoads, 2> measured_panels{{
    {{37, 21, 23, 24, 17, 19, 19, 18, 0},           // Table 2 P_mean
     {613, 332, 270, 543, 512, 386, 425, 530, 5},   // Table 2 P_max
     {45, 32, 23, 26, 29, 23, 39, 43, 1},           // Table 2 P_st.dev
     {22, 77, 234, 284, 408, 158, 87, 103, 0}},     // Table 2 P(P_t^max)
    {{21, 12, 19, 12, 17, 30, 30, 29, 0},           // Table 3 P_mean
     {346, 254, 204, 437, 666, 660, 245, 441, 0},   // Table 3 P_max
     {31, 24, 25, 39, 57, 40, 49, 62, 0},           // Table 3 P_st.dev
     {61, 0, 3, 183, 551, 39, 14, 2, 0}},           // Table 3 P(P_t^max)
}};

/// Seed 001 section 2 and Fig 1: 9 panels of width 1.21 m, each covering alpha_0 = 18 degrees
/// of the 7.5 m waterline diameter, 162 degrees in all; panel n = 5 faces the drift.
inline constexpr int panel_count = 9;
inline constexpr int panel_facing_drift = 5;
inline constexpr double panel_width = 1.21;      ///< L_i [m], Tables 2-3
inline constexpr double panel_angle_deg = 18.0;  ///< alpha_0 [deg], eq 3
inline constexpr double lighthouse_diameter = 7.5; ///< D [m] at the waterline, section 2

/// Seed 001 Table 4 and section 3.2.
inline constexpr double water_density = 1005;   ///< rho_w [kg/m^3]
inline constexpr double pure_ice_density = 917; ///< rho_pice [kg/m^3]
inline constexpr double rubble_density = 700;   ///< rho_r [kg/m^3]
inline constexpr double ice_modulus = 4000e6;   ///< E_ice [Pa]
inline constexpr double drag_coefficient = 1.05; ///< C_D [-], section 4.1 (a cube)
inline constexpr double poisson = 0.3;          ///< nu [-] (docs/references.md, "seed 001 Table 9": Table 9 used 0.3)
/// Table 9: lambda_1 (normalized separation at the onset of damage) of sims 1-1 and 2-1; the
/// re-derivation in docs/references.md finds A_TSLC = 0.2683 for every event-1 separation at failure.
inline constexpr double paper_lambda1_event1 = 0.005;
inline constexpr double paper_lambda1_event2 = 0.001;
inline constexpr double paper_tslc_area = 0.2683;
/// lambda_2 [-] of the knee, (lambda_2, q) with q from the area, of the long-tailed load curve
/// icefrac reads into Fig 6b (the tail that gives A_TSLC = 0.2683 < 1/2).
inline constexpr double paper_tslc_knee = 0.1;
inline constexpr double paper_block_size = 0.200; ///< bulk element size in x and y [m], section 4
inline constexpr double paper_simulated_time = 60; ///< [s], section 5
inline constexpr double paper_sampling_rate = 50;  ///< [Hz] of the paper's simulations, both events (section 5)

inline const Event& event(int number) { return events.at(std::size_t(number - 1)); }

inline std::optional<Simulation> find_simulation(std::string_view name) {
  for (const auto& s : simulations)
    if (s.name == name) return s;
  // Table 7 prints its columns "1.1": accept that spelling too
  if (name.size() == 3 && name[1] == '.') {
    std::string n(name);
    n[1] = '-';
    for (const auto& s : simulations)
      if (s.name == n) return s;
  }
  return std::nullopt;
}

/// The default simulation of an event: 1-1 or 2-1 (the ones Table 9 details).
inline std::string_view default_simulation(int event_number) { return event_number == 1 ? "1-1" : "2-1"; }

} // namespace icefrac::rubble
