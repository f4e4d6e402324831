#pragma once
// The rubble scene in motion: blocks bonded by the mixed-mode TSLC cohesive law (seed 001 eq
// 8-11), free blocks in Hertz contact with friction decay (eq 21) and 20 % contact damping,
// buoyancy, drag and gravity on the 8 corner nodes of each block (eq 18-20), mass damping
// (eq 22), the outer ring driven at the drift speed, and the rigid lighthouse whose 9 panels
// record the force normal to their faces. Leapfrog with rotations from the scene kit.
//
// A block meets the lighthouse with its box footprint, not its contact sphere: the part the wall
// has entered crushes at C_x over the block's height times the wall's chord inside the footprint
// (seed 001 eq 6-7 over the true contact area), behind a stiff elastic spring E* H; or, with
// RunOptions::crush_cycle, in load-drop cycles of that depth whose mean pressure is C_x; friction
// is the ice-structure set. The contact dashpot damps only the elastic overlap, so it adds nothing
// while a block crushes. A block crushed through its extent leaves the sheet as loose rubble
// piled beside the wall, above or below the sheet (seed 001 section 5); crushed through a second
// time, it is eroded.
//
// The scene is integrated in the frame that drifts with the field (Galilean): the field starts at
// rest, its driven ring is held at rest, and the lighthouse moves at -V along Y. Positions of
// blocks at rest then never accumulate rounding (bond separations are fractions of a mm on
// coordinates of tens of m: in float a moving field would tear itself apart), and the water's
// forces (drag, mass damping) use the ground velocity v + V e_y.
//
// Order of one step (fixed, so 1 thread == 2 threads bit for bit):
//   forces reset; each block's rotation matrix; bonds (parallel over bonds); contacts (parallel
//   over pairs); assembly per block in ascending interaction order; structure, hydro, mass
//   damping (parallel over blocks, each writing its own slot); panel sums in block order;
//   leapfrog; failed bonds dropped and their pairs admitted to the contact list; the contact list
//   rebuilt when a block has moved half the search margin.
//
// This file declares the scene and its step; the jobs of a step have a file each (README.md,
// "Files"), included at the end.
#include "field.hpp"
#include "lighthouse.hpp"
#include "materials.hpp"

#include <scene/integrator.hpp>
#include <scene/interactions.hpp>
#include <scene/neighbours.hpp>
#include <scene/parallel.hpp>
#include <scene/particles.hpp>

#include <icefrac/cohesive/cohesive_lanes.hpp>
#include <icefrac/contact/contact.hpp>
#include <icefrac/fracture/crushing_cycle.hpp>
#include <icefrac/hydro/buoyancy_drag.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <vector>

namespace icefrac::rubble {

template <class T> struct RunOptions {
  T drift_speed = T(0.25);     ///< V [m/s] of the field (driven ring and initial state) over the ground
  T mass_scaling = T(1);       ///< inertial mass / physical mass [-] >= 1 (weight and buoyancy use the physical mass)
  T dt_safety = T(0.8);       ///< fraction of the stable step 2/omega_max [-] (README: the time step)
  bool structure = true;       ///< the lighthouse is there
  int intfail = 4;             ///< failed points (of 4) that delete a bond (LS-DYNA INTFAIL)
  T scatter = T(0);            ///< bond strengths scaled by a factor uniform in [1 - s, 1 + s] [-]
  unsigned long long seed = 1; ///< for the scatter
  T gravity = T(9.81);         ///< [m/s^2]
  bool crushing = true;        ///< bulk compressive strength C_x caps compression (seed 001 eq 6-7)
  T erosion = T(1);            ///< a block crushed against the structure through this fraction of its extent is eroded [-]
  bool pile_up = true;         ///< the ice of a crushed-through block piles up beside the wall instead of vanishing (body_forces.hpp)
  T crush_cycle = T(0);        ///< depth crushed per load-drop cycle against the structure [m] (fracture/crushing_cycle.hpp); 0: a flat C_x
  T crush_residual = T(0);     ///< with crush_cycle: the pressure after a cycle's drop, as a fraction of its peak [-] in [0, 1]
  bool bond_lanes = true;      ///< the bonds W at a time in SIMD lanes where they can (bonds.hpp, bond_lanes); false: one at a time. The same bits either way
  bool work_book = false;      ///< keep bond_work(), the trapezoidal work of the bond forces: a check of the law's own dissipation (48 bytes read and written per point, and the point-by-point path for every bond)
};

/// What a bond's step needs of its face, in the blocks' initial frames (constant): the 4 points
/// sit at mid +- qu e_u +- qv e_v (u, v the face's two in-plane axes), so that once each block's
/// rotation R is known, a point's arm is R mid +- qu R e_u +- qv R e_v: two matrix-vector
/// products per bond and columns of R, instead of one product per point and block.
template <class T> struct BondGeometry {
  Vec3<T> mid_i, mid_j; ///< face centre minus block i's / j's centre [m]
  T qu, qv;             ///< the points' offsets from the face centre along u and v [m]
  T share, cap;         ///< each point's share of the face [m^2], C_x on that share [N]
  T sign;               ///< +1 when j lies along +axis from i, else -1
  std::uint32_t law;    ///< index into the distinct bond laws
  std::uint8_t axis, u, v;
};

template <class T> struct BondState {
  int face = -1;
  std::array<CohesiveState<T>, 4> point{};
  std::array<T, 4> closure{T(0), T(0), T(0), T(0)}; ///< plastic normal closure of each point (<= 0) [m]
  std::array<T, 4> secant{};    ///< law.secant(point[q].lambda_max) [-], kept with it (bonds.hpp)
  T dissipated = T(0); ///< this step [J]
  T crushed = T(0);    ///< this step: plastic work of compression [J]
  bool lanes = false;  ///< this step took the bond's 4 points at once (bonds.hpp: points_at_once or bond_lanes)
  bool across = false; ///< this step took the bond in the lane pass, beside other bonds (bonds.hpp, bond_lanes)
  // the work book (RunOptions::work_book), after what every step touches
  T work = T(0);       ///< this step: force times separation increment [J]
  std::array<Vec3<T>, 4> last{Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero()}; ///< separation at the previous step [m]
  std::array<Vec3<T>, 4> last_force{Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero()}; ///< on i at the previous step [N]
};

template <class T> struct ContactState {
  TangentialSpring<T, 3> spring{};
  T plastic = T(0); ///< crushed overlap [m]: the elastic overlap is the overlap minus this
};

/// Overlap [m] at which a Hertz contact of effective modulus E* [Pa] and radius R* [m] carries F [N].
template <class T> T hertz_overlap(T F, T E_star, T R) noexcept {
  return std::cbrt(std::pow(T(3) * F / (T(4) * E_star * std::sqrt(R)), T(2)));
}

template <class T> using ContactLaw = Contact<HertzNormal<T>, Friction<T>, ViscousDamping<T>>;
template <class T> using WallLaw = Contact<LinearNormal<T>, Friction<T>, ViscousDamping<T>>;

template <class T> class Rubble {
public:
  using Panels = std::array<T, panel_count>;
  /// Bonds per group of the lane pass: the target's vector of T (2 doubles with SSE2, 4 with AVX).
  static constexpr int lane_width = int(stdx::native_simd<T>::size());

  Rubble(Field<T> field, const RubbleMaterial<T>& material, const RunOptions<T>& options)
      : field_(std::move(field)), mat_(material), opt_(options),
        block_contact_(mat_.block_block(), mat_.friction_ice_ice(), ViscousDamping<T>::make(mat_.contact_damping)),
        hydro_(field_.spec.water_density, field_.spec.density, T(drag_coefficient), options.gravity) {
    check::require(std::isfinite(opt_.mass_scaling) && opt_.mass_scaling >= T(1), "mass_scaling", opt_.mass_scaling, "[1, inf)");
    check::open("dt_safety", opt_.dt_safety, T(0), T(1), "(0, 1)");
    check::require(opt_.intfail >= 1 && opt_.intfail <= 4, "intfail", T(opt_.intfail), "{1, 2, 3, 4}");
    check::half_open("scatter", opt_.scatter, T(0), T(1), "[0, 1)");
    check::finite("drift_speed", opt_.drift_speed);
    check::positive("erosion", opt_.erosion, "(0, inf) of the block size");
    check::non_negative("crush_cycle", opt_.crush_cycle, "[0, inf) m");
    check::closed("crush_residual", opt_.crush_residual, T(0), T(1), "[0, 1] of the peak");
    if (opt_.crush_cycle > T(0)) cycle_ = CrushingCycle<T>::make(mat_.compressive, opt_.crush_cycle, T(0.7), opt_.crush_residual);
    build();
  }

  // --- the run ---
  void step() {
    scene::reset_forces(p_);
    rotations();
    bond_forces();
    contact_forces();
    body_forces();
    scene::leapfrog_two_pass(p_, newton_, dt_, rot_);
    ++steps_;
    time_ = dt_ * T(steps_);
    structure_y_ = -opt_.drift_speed * dt_ * T(steps_); // no accumulated rounding
    ended_.clear();
    // most steps end no bond: a scan for a 0 instead of a serial pass over every bond (2 threads cannot share it)
    if (!bonds_.alive.empty() && std::memchr(bonds_.alive.data(), 0, bonds_.alive.size())) {
      for (std::size_t k = 0; k < bonds_.size(); ++k)
        if (!bonds_.alive[k]) ended_.push_back(bonds_.pair[k]);
      bonds_.compact();
    }
    if (bonded_dirty_ || moved_beyond_margin()) search();
    else if (!ended_.empty()) admit(ended_);
  }

  // --- what a driver or a test reads ---
  T time() const noexcept { return time_; }
  /// Where the lighthouse axis is in the field's frame: (0, structure_y, 0) [m].
  T structure_y() const noexcept { return structure_y_; }
  /// Velocity of block q over the ground [m/s].
  Vec3<T> ground_velocity(std::size_t q) const noexcept { return p_.velocity[q] + drift(); }
  Vec3<T> drift() const noexcept { return Vec3<T>(T(0), opt_.drift_speed, T(0)); }
  T dt() const noexcept { return dt_; }
  long steps() const noexcept { return steps_; }
  const Field<T>& field() const noexcept { return field_; }
  const RubbleMaterial<T>& material() const noexcept { return mat_; }
  const scene::Particles<T>& particles() const noexcept { return p_; }
  scene::Particles<T>& particles() noexcept { return p_; }
  std::size_t bonds() const noexcept { return bonds_.size(); }
  /// The bonds still there: their block pairs and states (for pictures).
  const scene::Interactions<T, BondState<T>>& bond_list() const noexcept { return bonds_; }
  std::size_t initial_bonds() const noexcept { return field_.faces.size(); }
  std::size_t contacts() const noexcept { return contacts_.size(); }
  const Panels& panel_forces() const noexcept { return panels_; } ///< this step, [N], pressing each panel
  Vec3<T> structure_force() const noexcept { return structure_force_; } ///< on the structure, all contacts [N]
  T bond_dissipation() const noexcept { return bond_dissipated_; } ///< cumulative [J]
  T bond_work() const noexcept { return bond_work_; }                ///< cumulative work into bonds [J] (0 without RunOptions::work_book)
  T physical_mass(std::size_t q) const noexcept { return mass_phys_[q]; }
  T crushing_dissipation() const noexcept { return crush_dissipated_; } ///< cumulative, bonds and structure [J]
  std::size_t eroded() const noexcept {
    std::size_t n = 0;
    for (auto e : eroded_) n += e;
    return n;
  }
  bool is_eroded(std::size_t q) const noexcept { return eroded_[q] != 0; }
  /// Blocks crushed loose and piled up beside the wall (RunOptions::pile_up).
  std::size_t piled() const noexcept {
    std::size_t n = 0;
    for (auto e : loose_) n += e;
    return n;
  }
  bool is_piled(std::size_t q) const noexcept { return loose_[q] != 0; }
  const BondLaw<T>& law(int face) const noexcept { return laws_[geometry_[std::size_t(face)].law]; }
  /// Failed bond points of each block [-], for pictures.
  std::vector<double> broken_fraction() const {
    std::vector<double> alive(p_.size(), 0), total(p_.size(), 0), out(p_.size(), 0);
    for (const Face<T>& f : field_.faces) {
      total[std::size_t(f.i)] += 4;
      total[std::size_t(f.j)] += 4;
    }
    for (std::size_t k = 0; k < bonds_.size(); ++k) {
      int ok = 0;
      for (const auto& s : bonds_.state[k].point) ok += s.failed ? 0 : 1;
      alive[std::size_t(bonds_.pair[k].i)] += ok;
      alive[std::size_t(bonds_.pair[k].j)] += ok;
    }
    for (std::size_t q = 0; q < p_.size(); ++q) out[q] = total[q] > 0 ? 1.0 - alive[q] / total[q] : 0.0;
    return out;
  }

  /// Buoyancy, drag and gravity of block q in its current pose (seed 001 eq 18-20 on the 8
  /// corner nodes): force [N] and torque about the centre [N m].
  std::pair<Vec3<T>, Vec3<T>> hydro(std::size_t q) const noexcept; // body_forces.hpp
  /// hydro() with block q's rotation matrix R given.
  std::pair<Vec3<T>, Vec3<T>> hydro(std::size_t q, const Mat3<T>& R) const noexcept;

private:
  // build.hpp
  void build();
  T wall_stiffness(std::size_t q) const noexcept;
  T min_contact_radius() const noexcept;
  T stable_step() const;
  BondGeometry<T> bond_geometry(const Face<T>& f, std::uint32_t law) const;
  // bonds.hpp
  void rotations();
  void bond_forces();
  using BondRecord = typename scene::Interactions<T, BondState<T>>::Stored;
  unsigned bond_lanes(std::size_t k0, std::size_t count, BondRecord* out) noexcept;
  bool points_at_once(BondState<T>& s, const BondGeometry<T>& g, const BondLaw<T>& law, const std::array<Vec3<T>, 3>& frame,
                     const std::array<Vec3<T>, 3>& offsets, Vec3<T>& total, Vec3<T>& fu, Vec3<T>& fv) const noexcept;
  // block_contacts.hpp
  void contact_forces();
  bool moved_beyond_margin() const noexcept;
  void search();
  void admit(std::vector<scene::Pair>& pairs);
  // body_forces.hpp
  void body_forces();
  std::pair<Footprint<T>, T> footprint(std::size_t q) const noexcept;
  bool structure_contact(std::size_t q);
  void pile_up(std::size_t q);
  void wall_force(std::size_t q, const WallCrush<T>& w, T elastic, bool crushing);
  void water_forces(std::size_t q);

  Field<T> field_;
  RubbleMaterial<T> mat_;
  RunOptions<T> opt_;
  ContactLaw<T> block_contact_;
  BuoyancyDrag<T> hydro_;
  scene::Newton<T> newton_{};
  scene::Particles<T> p_;
  std::vector<T> mass_phys_;
  std::vector<Vec3<T>> inertia_phys_;
  std::vector<PreparedColumn<T>> columns_; ///< each block's corner columns in the water
  std::vector<Mat3<T>> rot_; ///< each block's rotation matrix on this step (orientation fixed until the leapfrog)
  std::vector<BondLaw<T>> laws_;          ///< the distinct bond laws (without scatter: a handful)
  std::vector<BondGeometry<T>> geometry_; ///< per face
  std::vector<CohesiveLaneConstants<T>> lane_laws_; ///< laws_'s constants for the lane pass (empty: no lane pass)
  scene::Interactions<T, BondState<T>> bonds_;
  scene::Interactions<T, ContactState<T>> contacts_;
  std::vector<scene::Pair> bonded_;
  std::vector<scene::Pair> ended_; ///< the bonds that ended on this step
  scene::NeighbourSearch<T> searcher_;
  std::vector<Vec3<T>> searched_at_;
  std::vector<TangentialSpring<T, 3>> wall_springs_;
  std::vector<WallLaw<T>> wall_law_;
  std::vector<std::uint8_t> touches_;
  std::vector<std::uint8_t> near_; ///< this step: within reach of the wall (body_forces.hpp)
  std::vector<Panels> panel_part_;
  std::vector<Vec3<T>> wall_force_;
  std::vector<T> crush_, crush_step_, face_area_;
  std::optional<CrushingCycle<T>> cycle_; ///< RunOptions::crush_cycle > 0: the wall crushes in load-drop cycles
  std::vector<T> cycle_start_;            ///< crush_ where each block's current cycle began [m]
  std::vector<T> reach2_; ///< (R + |half|)^2: beyond this squared distance from the axis a block cannot touch the wall [m^2]
  std::vector<std::uint8_t> eroded_;
  std::vector<std::uint8_t> loose_;   ///< crushed loose and piled up: no bonds, free rubble
  std::vector<std::uint8_t> through_; ///< crushed through on this step, to be piled up (serially, in block order)
  T crush_dissipated_ = 0;
  Panels panels_{};
  Vec3<T> structure_force_ = Vec3<T>::Zero();
  T margin_ = 0, dt_ = 0, time_ = 0, structure_y_ = 0, bond_dissipated_ = 0, bond_work_ = 0;
  long steps_ = 0;
  bool bonded_dirty_ = true;
};

} // namespace icefrac::rubble

#include "build.hpp"
#include "bonds.hpp"
#include "block_contacts.hpp"
#include "body_forces.hpp"
