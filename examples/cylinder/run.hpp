#pragma once
// One icefrac-cylinder test, assembled from the scene kit and the CPM bond law: a Yade CPM
// scene, step for step. Bonds made on the first step within an interaction radius factor, CPM
// law on every interaction (cohesive bonds, and non-cohesive contacts for spheres that touch
// later), NewtonIntegrator with Cundall damping, loading by rigid plates (seed 002) or by
// driving the end particles (Yade's UniaxialStrainer).
#include "config.hpp"

#include <icefrac/bond/cpm_lanes.hpp>

#include <scene/budget.hpp>
#include <scene/integrator.hpp>
#include <scene/interactions.hpp>
#include <scene/ordering.hpp>
#include <scene/pair_key.hpp>
#include <scene/parallel.hpp>
#include <scene/plates.hpp>
#include <scene/sorted_bonds.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <unordered_set>
#include <vector>

namespace icefrac::cylinder {

/// One row of the history.
struct Sample {
  long step;
  T time, strain, stress, mean_damage, broken_fraction;
};

struct Result {
  std::size_t particles = 0, bonds = 0, contacts_max = 0, end_neg = 0, end_pos = 0;
  long steps = 0;
  T dt = 0, porosity = 0, area = 0, specimen_length = 0;
  T peak_stress = 0, strain_at_peak = 0;
  std::size_t broken_bonds = 0;
  T mean_damage = 0;
  double wall_time = 0, setup_time = 0, ns_per_bond_step = 0;
  double cpu_ns_per_bond_step = 0; // process CPU time (all threads) per bond-step: on a loaded machine, the cost
  double mean_interactions = 0;
  T final_strain = 0;
  bool interrupted = false;
  std::string stop_reason;
  std::string failed; // non-empty: the state turned non-finite ("non-finite state at step N")
  std::vector<Sample> history;
};

/// The state of one interaction: a cohesive CPM bond (made on the first step) or a frictional
/// contact (CPM non-cohesive, made when two spheres touch later and ended when they separate).
/// Only what the next step reads (104 bytes).
struct Link {
  CpmState<T> cpm{};
  T area = 0;            // cross-section A [m^2] (CpmBondGeometry::cross_section)
  T ref_length = 0;      // L0 [m] (CpmBondGeometry::ref_length)
  T inv_length = 0;      // 1 / L0 [1/m]
  V3 eps_t = V3::Zero(); // total shear strain, rotated with the contact (ScGeom)
  bool touching = false; // contacts only: a CPM interaction exists (bonds and contacts are kept apart)

  void set_geometry(T r1, T r2, T distance) {
    const auto geo = CpmBondGeometry<T>::sphere_sphere(r1, r2, distance);
    area = geo.cross_section;
    ref_length = geo.ref_length;
    inv_length = 1 / distance;
  }
};

/// A cohesive bond: a Link's values but `touching`, kept by SortedBonds column by column
/// (scene::ColumnState), so the lanes load and store each of them for W bonds at once.
struct Bond {
  CpmState<T> cpm{};
  T area = 0, ref_length = 0, inv_length = 0;
  V3 eps_t = V3::Zero();

  enum Column : int { kappa, omega, eps_n_pl, eps_t_pl, area_c = eps_t_pl + 3, ref_length_c, inv_length_c, eps_t_c, end = eps_t_c + 3 };
  static constexpr int columns = end;
  T column(int c) const noexcept { return at(*this, c); }
  void set_column(int c, T v) noexcept { at(*this, c) = v; }

  static Bond of(const Link& l) noexcept { return {l.cpm, l.area, l.ref_length, l.inv_length, l.eps_t}; }

private:
  template <class Self> static auto at(Self& b, int c) noexcept -> std::conditional_t<std::is_const_v<Self>, const T&, T&> {
    switch (c) {
    case kappa: return b.cpm.kappa;
    case omega: return b.cpm.omega;
    case eps_n_pl: return b.cpm.eps_n_pl;
    case eps_t_pl: case eps_t_pl + 1: case eps_t_pl + 2: return b.cpm.eps_t_pl[c - eps_t_pl];
    case area_c: return b.area;
    case ref_length_c: return b.ref_length;
    case inv_length_c: return b.inv_length;
    default: return b.eps_t[c - eps_t_c];
    }
  }
};

/// What a snapshot shows: the particles with each one's damage (the mean omega of its cohesive
/// bonds, Yade normDmg) and count of broken bonds (omega >= 0.99), the cohesive bonds still there
/// with their omega, and the plates (with plates loading) where they stand, with their reactions.
struct Snapshot {
  long step;
  T time; // [s], step dt
  const scene::Particles<T>& particles;
  const std::vector<T>& damage;
  const std::vector<T>& broken;
  std::vector<scene::Pair> bonds;
  std::vector<T> bond_damage;
  bool plates = false;
  T bottom = 0, top = 0;                   // plate positions along z [m]
  T bottom_reaction = 0, top_reaction = 0; // [N], > 0 pressed
};

/// Callbacks a caller may give: a sample was recorded; a snapshot is due.
struct Hooks {
  std::function<void(const Sample&)> on_sample;
  std::function<void(const Snapshot&)> on_snapshot;
  std::function<void(long step, long max_steps, T strain, T stress)> on_progress;
  std::function<bool()> stop_requested;
  double snapshot_interval = 0; // simulated seconds between snapshots (0: the first and the last only)
  long sample_every = 0; // 0: about every 1e-5 strain
};


/// One test from setup to its stop: the specimen and its bonds (the constructor), then steps.
/// Yade's engine order within a step: interactions (the CPM law), forces summed per particle,
/// plate contacts, the leapfrog with Cundall damping; then the stress and the strain, the peak,
/// the contact detection when a particle drifted half the Verlet margin.
class Test {
public:
  /// Throws ParameterError / PackingFormatError on bad input before the first step.
  Test(const Options& o, const Hooks& hooks)
      : o_(o), hooks_(hooks), t_setup_(std::chrono::steady_clock::now()), mat_(checked_material(o)), law_(CpmBond<T>::make(mat_)),
        sense_(o.mode == Mode::hyperboloid_tension ? T(1) : T(-1)) {
    using namespace scene;
    if (o.packing.empty()) { // refused before the packing is generated: about 2.5 kB a sphere with its bonds
      const T solid = T(0.62) * shape_of(o).volume() / (T(4) / T(3) * std::numbers::pi_v<T> * std::pow(o.radius, 3));
      check_memory(2500.0 * double(solid) + 300.0 * o.cell_spheres,
                   "a specimen of about " + std::to_string(std::llround(double(solid))) + " spheres (--particle-radius, --length, --diameter)");
    }
    // numbered along a space-filling curve, so that a bond's two spheres are close in memory;
    // first[n] is the particle that was n-th in the packing (Yade's order, used for the ends)
    const auto packed = specimen(o);
    std::vector<std::size_t> order;
    const auto spheres = along_curve(packed, &order);
    std::vector<std::size_t> first(order.size());
    for (std::size_t q = 0; q < order.size(); ++q) first[order[q]] = q;
    p_ = to_particles(spheres, mat_.density);
    res_.particles = p_.size();
    check::require(p_.size() >= 10, "particles", double(p_.size()), "[10, inf) (specimen too small for the radius)");
    const auto shape = shape_of(o);
    res_.porosity = o.packing.empty() ? porosity(packed, shape) : T(0);
    make_bonds(spheres);
    load(first, shape);
    res_.dt = o.dt_safety * p_wave_time_step(p_, mat_.young);
    dt_ = res_.dt;
    check::require(std::isfinite(dt_) && dt_ > 0, "time step", dt_, "(0, inf) s (from --particle-radius, --density, --young)");
    nw_ = Newton<T>::make(o.cundall_damping);
    nw_.orientations = false; // spheres only: their orientation is never read
    wall_ = WallContact<T>::make(mat_.young, mat_.poisson, mat_.friction_angle); // non-cohesive CPM wall
    margin_ = 0.1 * o.radius;
    anchor_ = p_.position;
    detect();
    sample_every_ =
        hooks.sample_every > 0 ? hooks.sample_every : std::max(1L, long(std::llround(1e-5 / (o.strain_rate * dt_))));
    res_.setup_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup_).count();
  }

  /// Steps to the first stop: the strain limit, the stress drop, the step limit, a non-finite
  /// state, or an interrupt.
  Result run() {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    drifts_.assign(std::size_t(std::max(1, scene::threads())), T(0)); // one slot a thread of the step's region
    sample(0, 0);
    snapshot();
    next_snapshot_ = hooks_.snapshot_interval;
    res_.stop_reason = "max steps";
    for (step_ = 1; step_ <= o_.max_steps; ++step_)
      if (!advance()) break;
    res_.steps = std::min(step_, o_.max_steps);
    if (!res_.failed.empty()) {
      res_.steps = step_ - 1; // the files hold the steps up to the last finite one
      res_.stop_reason = res_.failed;
    } else {
      step_ = res_.steps; // the loop's counter ends one past --max-steps when that stopped it
      res_.final_strain = strain_;
      if (res_.history.empty() || res_.history.back().step != res_.steps) sample(strain_, stress_);
      if (last_snapshot_ != step_) snapshot();
    }
    res_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res_.mean_interactions = res_.steps > 0 ? interaction_steps_ / double(res_.steps) : 0;
    res_.ns_per_bond_step = interaction_steps_ > 0 ? res_.wall_time * 1e9 / interaction_steps_ : 0;
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    res_.cpu_ns_per_bond_step = interaction_steps_ > 0 ? cpu * 1e9 / interaction_steps_ : 0;
    return res_;
  }

private:
  static CpmMaterial<T> checked_material(const Options& o) {
    if (o.threads > 0) scene::set_threads(o.threads);
    check::positive("strain rate", o.strain_rate, "(0, inf) 1/s");
    check::require(o.stress_every >= 1, "stress every", o.stress_every, "[1, inf) steps");
    check::positive("max strain", o.max_strain, "(0, inf)");
    check::half_open("stop ratio", o.stop_ratio, T(0), T(1), "[0, 1)");
    check::open("dt safety", o.dt_safety, T(0), T(1), "(0, 1)");
    check::require(o.interaction_factor >= 1, "interaction factor", o.interaction_factor, "[1, inf)");
    return material(o);
  }

  /// Bonds: every pair within the interaction factor on the first step (Yade: cohesive).
  void make_bonds(const std::vector<scene::Sphere<T>>& spheres) {
    for (const scene::Pair& pr : scene::bond_pairs(spheres, o_.interaction_factor)) {
      Link l;
      const T d = (p_.position[std::size_t(pr.j)] - p_.position[std::size_t(pr.i)]).norm();
      l.set_geometry(p_.radius[std::size_t(pr.i)], p_.radius[std::size_t(pr.j)], d);
      bonds_.add(pr, Bond::of(l));
      known_.insert(scene::PairKey::of(pr));
    }
    res_.bonds = bonds_.size();
  }

  /// The loading: plates moving apart or together at the strain rate, or the end particles
  /// driven (first: the particles in the packing's order); the stress area.
  void load(const std::vector<std::size_t>& first, const scene::Shape<T>& shape) {
    using namespace scene;
    const bool tension = o_.mode == Mode::hyperboloid_tension;
    T zlo = 1e30, zhi = -1e30;
    for (std::size_t q = 0; q < p_.size(); ++q) {
      zlo = std::min(zlo, p_.position[q][2] - p_.radius[q]);
      zhi = std::max(zhi, p_.position[q][2] + p_.radius[q]);
    }
    height_ = zhi - zlo;
    bottom_ = Plate<T>(2, T(1), zlo);
    top_ = Plate<T>(2, T(-1), zhi);
    length0_ = height_;
    if (o_.loading == Loading::plates) {
      top_.velocity = sense_ * o_.strain_rate * height_ / 2; // symmetric, as the strainer
      bottom_.velocity = -sense_ * o_.strain_rate * height_ / 2;
      check::require(!tension, "loading", 0, "ends (plates cannot pull a specimen)");
    } else { // Yade's uniaxialTestFeatures (distFactor 2.2) and UniaxialStrainer (axial DOF blocked)
      for (std::size_t q : first) { // in the packing's order: the first end particles are Yade's
        if (p_.position[q][2] - 2.2 * p_.radius[q] < zlo) neg_.push_back(q);
        if (p_.position[q][2] + 2.2 * p_.radius[q] > zhi) pos_.push_back(q);
      }
      check::require(!neg_.empty() && !pos_.empty(), "end particles", 0, "at least one at each end");
      res_.end_neg = neg_.size();
      res_.end_pos = pos_.size();
      length0_ = p_.position[pos_[0]][2] - p_.position[neg_[0]][2]; // between the first particles, as Yade
      const T v_end = sense_ * o_.strain_rate * length0_ / 2;
      const T z0 = p_.position[neg_[0]][2];
      for (std::size_t q = 0; q < p_.size(); ++q) // setSpeeds: a linear axial velocity profile
        p_.velocity[q][2] = -v_end + 2 * v_end * (p_.position[q][2] - z0) / length0_;
      for (auto q : neg_) {
        p_.block(q, dof::z);
        p_.velocity[q][2] = -v_end;
      }
      for (auto q : pos_) {
        p_.block(q, dof::z);
        p_.velocity[q][2] = v_end;
      }
    }
    res_.specimen_length = length0_;
    res_.area = o_.area > 0 ? o_.area
                            : (o_.loading == Loading::plates ? std::numbers::pi * std::pow(shape.end_radius, 2) : shape.neck_area());
  }

  /// The CPM law on one contact, non-cohesive (docs/cpm.md "Every step"): a candidate becomes a
  /// CPM interaction once its spheres touch and stops being one when the law breaks it (Yade
  /// deletes it; a contact may form again later). Fn n + Fs on i at the contact point (a
  /// SphereForce: the kit takes the torques from the arms along the normal).
  [[gnu::always_inline]] scene::SphereForce<T> contact(std::size_t k, const scene::SphereContact<T>& g, Link& l) const {
    scene::SphereForce<T> f;
    if (!l.touching) {
      if (g.penetration <= 0) return f;
      l.touching = true;
      const scene::Pair pr = contacts_.pair[k];
      l.set_geometry(p_.radius[std::size_t(pr.i)], p_.radius[std::size_t(pr.j)], g.distance);
      l.cpm = {};
      l.eps_t.setZero();
    }
    const T eps_n = (g.distance - l.ref_length) * l.inv_length; // (d - L0) / L0
    const V3 eps_t = g.rotate(l.eps_t) + g.shear_increment * l.inv_length;
    const CpmResult<T> r = law_.update_noncohesive(l.cpm, eps_n, eps_t);
    if (r.status != Status::ok) return f;
    if (r.broken) {
      l.touching = false;
      return f;
    }
    l.cpm = r.state;
    l.eps_t = eps_t;
    f.force = l.area * (r.sigma_n * g.normal + r.sigma_t);
    return f;
  }

  /// The CPM law on W cohesive bonds at once (SortedBonds' lanes), with update()'s bits lane by
  /// lane: a bond whose status is not ok keeps its state and gives no force; a broken one ends.
  template <int W>
  [[gnu::always_inline]] static scene::SphereForceLanes<T, W> cpm_lanes(const CpmBond<T>& law, const LaneMask<T, W>& active,
                                                                        const scene::SphereContactLanes<T, W>& g,
                                                                        const scene::ColumnLanes<T, Bond, W>& b) {
    using L = Lanes<T, W>;
    using L3 = LaneVec3<T, W>;
    const CpmStateLanes<T, W> s{b.load(Bond::kappa), b.load(Bond::omega), b.load(Bond::eps_n_pl), b.load3(Bond::eps_t_pl)};
    const L inv_length = b.load(Bond::inv_length_c);
    const L eps_n = (g.distance - b.load(Bond::ref_length_c)) * inv_length;
    const L3 eps_t = g.rotate(b.load3(Bond::eps_t_c)) + g.shear_increment * inv_length;
    const CpmResultLanes<T, W> r = update_lanes(law, s, eps_n, eps_t);
    const auto carries = r.ok && !r.broken;
    const auto keeps = active && carries; // the lanes whose state is written
    const auto put = [&](auto&& store) __attribute__((always_inline)) {
      store(Bond::kappa, r.state.kappa);
      store(Bond::omega, r.state.omega);
      store(Bond::eps_n_pl, r.state.eps_n_pl);
      for (int c = 0; c < 3; ++c) {
        store(Bond::eps_t_pl + c, c == 0 ? r.state.eps_t_pl.x : c == 1 ? r.state.eps_t_pl.y : r.state.eps_t_pl.z);
        store(Bond::eps_t_c + c, c == 0 ? eps_t.x : c == 1 ? eps_t.y : eps_t.z);
      }
    };
    if (b.dense(keeps)) put([&](int c, const L& v) __attribute__((always_inline)) { b.store_all(c, v); });
    else put([&](int c, const L& v) __attribute__((always_inline)) { b.store(c, v, keeps); });
    scene::SphereForceLanes<T, W> f;
    f.force = select(carries, b.load(Bond::area_c) * (r.sigma_n * g.normal + r.sigma_t), L3::zero());
    f.keep = !r.broken;
    return f;
  }

  /// Contact detection with a Verlet margin (Yade's collider with verletDist).
  void detect() {
    for (std::size_t k = 0; k < contacts_.size(); ++k) { // forget candidates that drifted apart
      if (contacts_.state[k].touching) continue;
      const scene::Pair pr = contacts_.pair[k];
      const T d = (p_.position[std::size_t(pr.j)] - p_.position[std::size_t(pr.i)]).norm();
      if (d > p_.radius[std::size_t(pr.i)] + p_.radius[std::size_t(pr.j)] + margin_) contacts_.alive[k] = 0;
    }
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      if (!bonds_.alive[k]) known_.erase(scene::PairKey::of(bonds_.pair[k]));
    for (std::size_t k = 0; k < contacts_.size(); ++k)
      if (!contacts_.alive[k]) known_.erase(scene::PairKey::of(contacts_.pair[k]));
    bonds_.compact();
    contacts_.compact();
    for (const scene::Pair& pr : search_.find(p_.position, p_.radius, T(1), margin_))
      if (known_.insert(scene::PairKey::of(pr)).second) contacts_.add(pr, Link{});
    anchor_ = p_.position;
  }

  /// A history row: the damage and the broken fraction of the bonds.
  void sample(T strain, T stress) {
    T dmg = 0;
    std::size_t broken = 0;
    const std::size_t cohesive = bonds_.size();
    const std::vector<Bond>& state = bonds_.states();
    for (std::size_t k = 0; k < bonds_.size(); ++k) {
      dmg += state[k].cpm.omega;
      broken += state[k].cpm.omega >= 0.99 || !bonds_.alive[k];
    }
    broken += res_.bonds - cohesive; // deleted bonds
    res_.broken_bonds = broken;
    res_.mean_damage = res_.bonds ? (dmg + T(res_.bonds - cohesive)) / T(res_.bonds) : 0;
    const Sample s{step_, T(step_) * dt_, strain, stress, res_.mean_damage, res_.bonds ? T(broken) / T(res_.bonds) : 0};
    res_.history.push_back(s);
    if (hooks_.on_sample) hooks_.on_sample(s);
  }

  /// A snapshot: the per-particle fields (mean bond damage, Yade normDmg; broken bonds), the
  /// cohesive bonds still there, the plates.
  void snapshot() {
    if (!hooks_.on_snapshot) return;
    std::vector<T> damage(p_.size(), 0), broken(p_.size(), 0), count(p_.size(), 0);
    const std::vector<Bond>& state = bonds_.states();
    for (std::size_t k = 0; k < bonds_.size(); ++k) {
      const Bond& l = state[k];
      for (int e : {bonds_.pair[k].i, bonds_.pair[k].j}) {
        damage[std::size_t(e)] += l.cpm.omega;
        broken[std::size_t(e)] += l.cpm.omega >= 0.99;
        count[std::size_t(e)] += 1;
      }
    }
    for (std::size_t q = 0; q < p_.size(); ++q) damage[q] = count[q] > 0 ? damage[q] / count[q] : 0; // Yade normDmg
    const bool plates = o_.loading == Loading::plates;
    Snapshot s{step_, T(step_) * dt_, p_, damage, broken, {}, {}, plates, bottom_.position, top_.position,
               plates ? bottom_.reaction : T(0), plates ? top_.reaction : T(0)};
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      if (bonds_.alive[k]) {
        s.bonds.push_back(bonds_.pair[k]);
        s.bond_damage.push_back(state[k].cpm.omega);
      }
    hooks_.on_snapshot(s);
    last_snapshot_ = step_;
  }

  /// One parallel region: the bonds with each particle's bond sums (SortedBonds), the contacts,
  /// then each particle's cross-bond shares and contact sums, plate contacts, leapfrog and its
  /// drift from the anchor, on the thread of its bond part; without contacts, right after that
  /// part's bonds (SortedBonds::compute_lanes_and_finish_in_team).
  void integrate_step() {
    using namespace scene;
    const std::size_t interactions = bonds_.size() + contacts_.size();
    bonds_.prepare(p_.size(), threads(), particle_cost);
    contacts_.prepare(p_.size());
    if (o_.loading == Loading::plates) {
      bottom_.prepare(p_.size());
      top_.prepare(p_.size());
    }
    std::fill(drifts_.begin(), drifts_.end(), T(0));
    // the bond law holds its own copy of the CPM constants (SortedBonds copies the law per part)
    const auto bond_lanes = [law = law_](const std::uint32_t(&)[lanes], const LaneMask<T, lanes>& active,
                                         const SphereContactLanes<T, lanes>& g, const ColumnLanes<T, Bond, lanes>& b)
                                __attribute__((always_inline)) { return cpm_lanes<lanes>(law, active, g, b); };
    const auto contact_law = [this](std::size_t k, const SphereContact<T>& g, Link& l) { return contact(k, g, l); };
    const bool contacts = contacts_.size() > 0; // the same on every thread
    parallel_region(std::ptrdiff_t(interactions), [&] {
      T drift = 0; // this thread's largest squared drift, NaN once one is NaN
      const auto finish = [&](std::size_t q) {
        bonds_.add_cross(q, p_.force[q], p_.torque[q]);
        if (contacts) {
          V3 f, t;
          contacts_.sum(q, f, t);
          p_.force[q] += f;
          p_.torque[q] += t;
        }
        if (o_.loading == Loading::plates) {
          bottom_.push(p_, dt_, wall_, q);
          top_.push(p_, dt_, wall_, q);
        }
        integrate(p_, nw_, dt_, q);
        const T d2 = (p_.position[q] - anchor_[q]).squaredNorm();
        if (!(d2 <= drift) && drift == drift) drift = d2;
      };
      if (contacts) { // the contacts read any particle: every particle moves after them
        bonds_.compute_lanes_in_team<lanes>(p_, dt_, bond_lanes);
        contacts_.compute_spheres_in_team(p_, dt_, contact_law);
        bonds_.team_particles(finish);
      } else {
        bonds_.compute_lanes_and_finish_in_team<lanes>(p_, dt_, bond_lanes, finish);
      }
      drifts_[std::size_t(team_rank())] = drift;
    });
    interaction_steps_ += double(interactions);
  }

  /// The stress on the loaded ends and the strain between them (seed 002 eq 1 with plates).
  void measure() {
    if (o_.loading == Loading::plates) {
      bottom_.sum_reaction();
      top_.sum_reaction();
      stress_ = -(bottom_.reaction + top_.reaction) / (2 * res_.area); // pressing plates: compression < 0
    } else {
      T f_neg = 0, f_pos = 0; // forces on the end particles along the axis (Yade sumNegForces, sumPosForces)
      for (auto q : neg_) f_neg += p_.force[q][2];
      for (auto q : pos_) f_pos -= p_.force[q][2];
      stress_ = (f_pos + f_neg) / (2 * res_.area);
    }
    if (o_.loading == Loading::plates) {
      bottom_.move(dt_);
      top_.move(dt_);
      strain_ = ((top_.position - bottom_.position) - height_) / height_; // seed 002 eq 1
    } else {
      strain_ = (p_.position[pos_[0]][2] - p_.position[neg_[0]][2]) / length0_ - 1;
    }
  }

  /// Step step_; false when the run stops after it.
  bool advance() {
    integrate_step();
    measure();
    if (step_ % o_.stress_every == 0 && sense_ * stress_ > sense_ * peak_) {
      peak_ = stress_;
      res_.peak_stress = stress_;
      res_.strain_at_peak = strain_;
    }
    // the largest squared drift of the threads (a max: the same for any thread count); a NaN
    // is kept, and a square that overflows (a sphere 1e154 m away) counts as non-finite too
    T moved = 0;
    for (const T d2 : drifts_)
      if (!(d2 <= moved) && moved == moved) moved = d2;
    if (!std::isfinite(moved) || !std::isfinite(stress_) || !std::isfinite(strain_)) {
      res_.failed = "non-finite state at step " + std::to_string(step_);
      return false;
    }
    if (4 * moved > margin_ * margin_) detect(); // two particles may have closed the margin
    const std::size_t interactions = bonds_.size() + contacts_.size();
    res_.contacts_max = std::max(res_.contacts_max, interactions - std::min(interactions, res_.bonds));
    if (step_ % sample_every_ == 0) sample(strain_, stress_);
    if (const T S = hooks_.snapshot_interval, tol = T(1e-9) * S, t = T(step_) * dt_; S > 0 && t >= next_snapshot_ - tol) {
      snapshot(); // on the grid k S (the tolerance: a step that lands on k S in exact arithmetic)
      while (next_snapshot_ - tol <= t) next_snapshot_ += S;
    }
    if (hooks_.on_progress && step_ % 200 == 0) hooks_.on_progress(step_, o_.max_steps, strain_, stress_);
    if (std::abs(strain_) >= o_.max_strain) { res_.stop_reason = "max strain"; return false; }
    if (o_.stop_ratio > 0 && peak_ != 0 && std::abs(stress_) < o_.stop_ratio * std::abs(peak_) &&
        std::abs(strain_) > std::abs(res_.strain_at_peak) && std::abs(strain_) > o_.eps0 / 4) { // earlier, the start-up wave can dip the stress
      res_.stop_reason = "stress below stop ratio of the peak";
      return false;
    }
    if (hooks_.stop_requested && hooks_.stop_requested()) { res_.interrupted = true; res_.stop_reason = "interrupted"; return false; }
    return true;
  }

  // a particle's pass in the step (its cross shares, the leapfrog, its drift) against one bond's
  // geometry and law, for the threads' shares: one thread's timers, 0.88 against 4.30 Gcycles for
  // 4848 particles and 29387 bonds
  static constexpr double particle_cost = 1.25;

  // bonds side by side in the bond pass: the target's vector width (2 doubles in the baseline
  // x86-64 build, 8 with -march=native on a processor with AVX-512)
  static constexpr int lanes = int(stdx::native_simd<T>::size());

  const Options& o_;
  const Hooks& hooks_;
  std::chrono::steady_clock::time_point t_setup_;
  CpmMaterial<T> mat_;
  CpmBond<T> law_;
  T sense_;             // +1 tension, -1 compression
  scene::Particles<T> p_;
  scene::SortedBonds<T, Bond> bonds_;        // the cohesive bonds, made on the first step
  scene::Interactions<T, Link> contacts_;    // candidate and touching contacts (non-cohesive)
  std::unordered_set<scene::PairKey, scene::PairKey::Hash> known_; // every pair bonds_ and contacts_ hold
  scene::Plate<T> bottom_{2, T(1), T(0)}, top_{2, T(-1), T(0)};
  std::vector<std::size_t> neg_, pos_; // end particles (ends loading)
  T height_ = 0, length0_ = 0, dt_ = 0, margin_ = 0;
  scene::Newton<T> nw_{};
  scene::WallContact<T> wall_{};
  std::vector<V3> anchor_; // positions at the last detection
  scene::NeighbourSearch<T> search_;
  long sample_every_ = 1;
  Result res_;
  long step_ = 0, last_snapshot_ = -1;
  T strain_ = 0, stress_ = 0, peak_ = 0, next_snapshot_ = 0;
  double interaction_steps_ = 0;
  std::vector<T> drifts_;
};

/// Runs one test. Throws ParameterError / PackingFormatError on bad input before the first step.
inline Result run(const Options& o, const Hooks& hooks = {}) { return Test(o, hooks).run(); }

} // namespace icefrac::cylinder
