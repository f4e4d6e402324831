#pragma once
// Bonds sorted by (i, j) whose forces are summed in the bond loop itself: no force record per
// bond, no second pass over per-particle incidence lists. Each particle's sum is the one
// Interactions::sum makes, the same operations in the same order (its bonds as j, then as i,
// each in ascending k, from zero), so results are bit-identical to Interactions + sum() and
// independent of the thread count.
//
// Why the order holds: sorted by i, every bond (i', q) with q as j has i' < q and comes before
// q's own bonds (q, j'); so when the loop reaches q's first bond as i, q's j-part is complete,
// and its i-part is summed in registers. With several threads the particles are cut into
// contiguous parts, one a thread. A bond whose j lies in a later part than its i (a cross bond)
// is computed by j's part first of all (its k precede that part's own bonds for j), and leaves
// its share on i in a record; i's part adds its records after the barrier (their j, and so
// their k, follow all of i's own bonds). Any partition gives the same sums.
//
// The law is the one Interactions::compute_spheres takes for a central force:
//   SphereForce<T> law(std::size_t k, const SphereContact<T>& g, State& s),
// or one over W bonds at once in SIMD lanes (compute_lanes_in_team):
//   SphereForceLanes<T, W> law(const std::uint32_t (&k)[W], LaneMask<T, W> active,
//                              const SphereContactLanes<T, W>& g, State* states),
// which must leave the states and forces of inactive lanes alone. The lanes change only how
// the bonds' forces are computed, not the order they are summed in: a law whose lanes match its
// scalar form bit for bit gives the scalar pass's bits.
//
// A State that says it is made of State::columns values of T (ColumnState) is kept column by
// column, structure of arrays: the lane law then gets a ColumnLanes in place of State*, and
// loads and stores a field of W bonds whose k follow each other with one vector access.
#include "interactions.hpp"
#include "parallel.hpp"
#include "particles.hpp"
#include "sphere_lanes.hpp"

#include <icefrac/core/error.hpp>

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <type_traits>
#include <vector>

// A mutable lambda's always_inline: GCC takes the GNU attribute after `mutable`, clang before it.
#if defined(__clang__)
#define ICEFRAC_SCENE_MUTABLE_INLINE __attribute__((always_inline)) mutable
#else
#define ICEFRAC_SCENE_MUTABLE_INLINE mutable __attribute__((always_inline))
#endif

namespace icefrac::scene {

/// Raw pointers to the particle fields the bond loop reads and writes. Through the vectors, a
/// store of a force could change a vector's own pointer for all the compiler knows, which it
/// then loads again for every access.
template <class T> struct ParticleView {
  const Vec3<T>* position;
  const Vec3<T>* velocity;
  const Vec3<T>* angular_velocity;
  const T* radius;
  Vec3<T>* force;
  Vec3<T>* torque;
  explicit ParticleView(Particles<T>& p) noexcept
      : position(p.position.data()), velocity(p.velocity.data()), angular_velocity(p.angular_velocity.data()),
        radius(p.radius.data()), force(p.force.data()), torque(p.torque.data()) {}
};

// sphere_normal() and sphere_contact() (interactions.hpp) read a ParticleView as they read Particles.

/// A bond state of State::columns values of T, read and written by index (column c of a state).
template <class S, class T>
concept ColumnState = requires(S s, const S cs, int c, T v) {
  { S::columns } -> std::convertible_to<int>;
  { cs.column(c) } -> std::convertible_to<T>;
  s.set_column(c, v);
};

/// Bonds' states column by column, in chunks of `chunk` bonds: column c of bond k at
/// base[index(c, k)], so the values of one column for bonds k0 .. k0 + W - 1 (k0 a multiple of
/// W, W dividing chunk) are side by side, and its columns at fixed distances from the first.
template <class T, class S> struct ColumnsRef {
  static constexpr std::size_t chunk = 16; // the widest lanes: 16 floats in AVX-512
  T* base;
  static constexpr std::size_t index(int c, std::size_t k) noexcept {
    return (k - k % chunk) * std::size_t(S::columns) + std::size_t(c) * chunk + k % chunk;
  }
  [[gnu::always_inline]] S get(std::size_t k) const noexcept {
    S s;
    for (int c = 0; c < S::columns; ++c) s.set_column(c, base[index(c, k)]);
    return s;
  }
  [[gnu::always_inline]] void set(std::size_t k, const S& s) const noexcept {
    for (int c = 0; c < S::columns; ++c) base[index(c, k)] = s.column(c);
  }
};

/// W bonds' states as a lane law sees them (SortedBonds with a ColumnState): lane l is bond k[l];
/// run says the k[l] are k[0] + l with k[0] a multiple of W, all lanes active, so a column's W
/// values are one vector load or store.
template <class T, class S, int W> struct ColumnLanes {
  using V = Lanes<T, W>;
  using Ref = ColumnsRef<T, S>;
  static_assert(Ref::chunk % W == 0, "W must divide the chunk of the columns");
  T* base;
  const std::uint32_t* k;
  bool run;
  T* first; // run: column 0 of bond k[0]

  ColumnLanes(Ref r, const std::uint32_t* ks, bool is_run) noexcept
      : base(r.base), k(ks), run(is_run), first(r.base + Ref::index(0, ks[0])) {}

  [[gnu::always_inline]] V load(int c) const noexcept {
    if (run) return V(first + std::size_t(c) * Ref::chunk, stdx::element_aligned);
    return V([&](auto l) { return base[Ref::index(c, k[int(l)])]; });
  }
  [[gnu::always_inline]] LaneVec3<T, W> load3(int c) const noexcept { return {load(c), load(c + 1), load(c + 2)}; }
  /// Whether store_all may write every lane: a run in which m holds everywhere.
  [[gnu::always_inline]] bool dense(const LaneMask<T, W>& m) const noexcept { return run && stdx::all_of(m); }
  /// Column c of lane l becomes v[l] in every lane (dense).
  [[gnu::always_inline]] void store_all(int c, const V& v) const noexcept {
    v.copy_to(first + std::size_t(c) * Ref::chunk, stdx::element_aligned);
  }
  /// Column c of lane l becomes v[l] where m[l]; the others keep theirs.
  [[gnu::always_inline]] void store(int c, const V& v, const LaneMask<T, W>& m) const noexcept {
    for (int l = 0; l < W; ++l)
      if (m[l]) base[Ref::index(c, k[l])] = v[l];
  }
};

/// std::vector<S>'s part SortedBonds uses, column by column (ColumnsRef's layout): s[k] is a
/// proxy that reads or writes bond k's columns.
template <class T, class S> class StateColumns {
public:
  using Ref = ColumnsRef<T, S>;
  class Row {
  public:
    Row(StateColumns& s, std::size_t k) noexcept : s_(s), k_(k) {}
    Row& operator=(const S& v) noexcept { return s_.data().set(k_, v), *this; }
    Row& operator=(const Row& o) noexcept { return *this = S(o); }
    Row& operator=(Row&& o) noexcept { return *this = S(o); }
    operator S() const noexcept { return s_.get(k_); }

  private:
    StateColumns& s_;
    std::size_t k_;
  };

  std::size_t size() const noexcept { return n_; }
  Row operator[](std::size_t k) noexcept { return {*this, k}; }
  S get(std::size_t k) const noexcept { return Ref{const_cast<T*>(v_.data())}.get(k); }
  Ref data() noexcept { return {v_.data()}; }
  void push_back(const S& s) {
    resize(n_ + 1);
    data().set(n_ - 1, s);
  }
  void resize(std::size_t n) {
    const std::size_t chunks = (n + Ref::chunk - 1) / Ref::chunk;
    v_.resize(chunks * Ref::chunk * std::size_t(S::columns));
    for (std::size_t k = n_; k < n; ++k) data().set(k, S{});
    n_ = n;
  }
  void clear() noexcept { resize(0); }

private:
  std::vector<T> v_;
  std::size_t n_ = 0;
};

template <class T, class State> class SortedBonds {
  static constexpr bool columnar = ColumnState<State, T>;
  using Store = std::conditional_t<columnar, StateColumns<T, State>, std::vector<State>>;

public:
  std::vector<Pair> pair;          // ascending (i, j), i < j
  std::vector<std::uint8_t> alive; // 0 once the law said keep = false

  std::size_t size() const noexcept { return pair.size(); }

  static constexpr std::size_t block = 32; // bonds per block: their normals first (sqrt, division)

  /// Appends a bond; pairs must come in ascending (i, j) order, as bond_pairs gives them.
  void add(Pair pr, const State& s) {
    check::require(pr.i < pr.j && (pair.empty() || pair.back() < pr), "bond order", double(size()),
                   "ascending (i, j) with i < j (bond_pairs' order)");
    pair.push_back(pr);
    state_.push_back(s);
    normal_.push_back(Vec3<T>::Zero());
    alive.push_back(1);
    stale_ = true;
  }

  /// The bonds' states by k, the cross bonds' brought in from their part's copy (outside a region).
  const std::vector<State>& states() {
    sync();
    if constexpr (columnar) {
      rows_.resize(size());
      for (std::size_t k = 0; k < size(); ++k) rows_[k] = state_.get(k);
      return rows_;
    } else {
      return state_;
    }
  }

  /// Drops the bonds whose law ended them, keeping the order of the others.
  void compact() {
    sync();
    if (compact_alive(pair, state_, normal_, alive)) {
      shadow_ = false; // the cross bonds' k change
      stale_ = true;
    }
  }

  /// Cuts the particles into `parts` parts of about equal cost (the threads of the region that
  /// calls compute_in_team; 1 outside one) after a change of the bonds. A part's cost: the bonds
  /// it computes, and `particle_cost` bonds' worth for each of its particles (the driver's pass
  /// over them in team_particles; 0: bonds only).
  void prepare(std::size_t n_particles, int parts, double particle_cost = 0) {
    parts = std::max(1, parts);
    if (!stale_ && n_particles_ == n_particles && parts_ == parts && particle_cost_ == particle_cost) return;
    // 32-bit bond and record indices
    check::require(size() < (std::size_t(1) << 31), "bonds", double(size()), "[0, 2^31)");
    check::require(particle_cost >= 0 && particle_cost < 1e6, "particle cost", particle_cost, "[0, 1e6) bonds");
    sync(); // the old cross bonds' states, before the new cuts
    shadow_ = false;
    n_particles_ = n_particles;
    parts_ = parts;
    particle_cost_ = particle_cost;
    // part t owns particles [cut_[t], cut_[t + 1]) and the bonds whose i it owns, from first_[t].
    // It computes the bonds whose j it owns (its own but the cross ones, and the cross bonds
    // that end in it), so the cuts divide the bonds counted by j evenly: cut by i, the last
    // part would also take every cross bond (2 % of a hyperboloid's bonds for each of 2 parts).
    std::vector<std::size_t> below(n_particles + 1, 0); // below[q]: bonds whose j < q
    for (const Pair& pr : pair) ++below[std::size_t(pr.j) + 1];
    for (std::size_t q = 0; q < n_particles; ++q) below[q + 1] += below[q];
    // cost(q): of the particles below q and their bonds counted by j; rising with q
    const auto cost = [&](std::size_t q) { return double(below[q]) + particle_cost * double(q); };
    const double total = cost(n_particles);
    cut_.assign(std::size_t(parts) + 1, int(n_particles));
    cut_[0] = 0;
    first_.assign(std::size_t(parts) + 1, size());
    first_[0] = 0;
    for (std::size_t t = 1; t < std::size_t(parts); ++t) {
      const double target = total * double(t) / double(parts);
      std::size_t lo = 0, hi = n_particles; // the first q with cost(q) >= target
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (cost(mid) < target) lo = mid + 1;
        else hi = mid;
      }
      cut_[t] = std::max(cut_[t - 1], int(lo));
      first_[t] = std::size_t(std::lower_bound(pair.begin(), pair.end(), cut_[t], [](const Pair& pr, int i) { return pr.i < i; }) -
                              pair.begin());
    }
    // cross bonds, in ascending k: computed by j's part, their share on i left in a record
    incoming_.assign(std::size_t(parts), {});
    record_.clear();
    out_begin_.assign(n_particles, 0);
    out_end_.assign(n_particles, 0);
    std::uint32_t r = 0;
    for (std::size_t k = 0; k < size(); ++k) {
      const int t = part_of(pair[k].j);
      if (t == part_of(pair[k].i)) continue;
      const std::size_t i = std::size_t(pair[k].i);
      if (out_end_[i] == out_begin_[i]) out_begin_[i] = out_end_[i] = r;
      incoming_[std::size_t(t)].push_back({std::uint32_t(k), r++});
      ++out_end_[i];
    }
    record_.resize(r);
    // the cross bonds' states and normals move to their own arrays, written by j's part alone:
    // in state_ they would share cache lines with the bonds beside them, which i's part writes
    // every step, and each such line would go from core to core twice a step
    if (r > 0) {
      cross_state_.resize(size());
      cross_normal_.resize(size());
      for (const auto& in : incoming_)
        for (const Incoming& c : in) {
          cross_state_[c.k] = state_[c.k];
          cross_normal_[c.k] = normal_[c.k];
        }
      shadow_ = true;
    } else {
      cross_state_.clear();
      cross_normal_.clear();
    }
    boundary_.clear();
    for (std::size_t q = 0; q < n_particles; ++q)
      if (out_end_[q] > out_begin_[q]) boundary_.push_back(std::uint32_t(q));
    stale_ = false;
  }

  /// Inside a parallel_region whose team has the prepared number of threads (or on one thread
  /// outside one): the sphere geometry and the law for every bond, each particle's bond force
  /// and torque written to p.force / p.torque (assigned, not added), except the shares of the
  /// cross bonds, which add_cross() adds after the barrier at the end.
  template <class Law> void compute_in_team(Particles<T>& p, T dt, Law&& law) {
    team_for(std::ptrdiff_t(parts_), [&](std::ptrdiff_t t) {
      // the shares own a copy of the law: the stores cannot change what it holds (a law's constants)
      sum_part(p, std::size_t(t), [dt, local = law](const ParticleView<T>& v, const Arrays& a, const std::uint32_t* ks, std::size_t n,
                                                    Share* out) ICEFRAC_SCENE_MUTABLE_INLINE {
        scalar_shares(v, a, dt, local, ks, n, out);
      });
    });
  }

  /// compute_in_team with a law over W bonds at once: the bonds' geometry and laws of a block in
  /// lanes of W live bonds, then the block's sums in the scalar pass's order.
  template <int W, class LaneLaw> void compute_lanes_in_team(Particles<T>& p, T dt, LaneLaw&& law) {
    team_for(std::ptrdiff_t(parts_), [&](std::ptrdiff_t t) {
      sum_part(p, std::size_t(t), [dt, local = law](const ParticleView<T>& v, const Arrays& a, const std::uint32_t* ks, std::size_t n,
                                                    Share* out) ICEFRAC_SCENE_MUTABLE_INLINE {
        lane_shares<W>(v, a, dt, local, ks, n, out);
      });
    });
  }

  /// compute_in_team, then finish(q) once for every particle q as soon as its bond sums are
  /// complete but for its cross shares (finish adds them with add_cross): before the barrier for
  /// the particles no other part reads (the most), in its part's pass, while their sums are in
  /// that thread's cache; after it for the particles other parts read (the i of cross bonds),
  /// shared among the team. finish must write only to particle q and read no other particle.
  /// No barrier at the end: the region's end, or a team_barrier() before reading other particles.
  template <class Law, class Finish> void compute_and_finish_in_team(Particles<T>& p, T dt, Law&& law, Finish&& finish) {
    sum_and_finish(p, [dt, local = law](const ParticleView<T>& v, const Arrays& a, const std::uint32_t* ks, std::size_t n,
                                        Share* out) ICEFRAC_SCENE_MUTABLE_INLINE { scalar_shares(v, a, dt, local, ks, n, out); },
                   finish);
  }

  /// compute_and_finish_in_team with compute_lanes_in_team's law over W bonds at once.
  template <int W, class LaneLaw, class Finish> void compute_lanes_and_finish_in_team(Particles<T>& p, T dt, LaneLaw&& law, Finish&& finish) {
    sum_and_finish(p, [dt, local = law](const ParticleView<T>& v, const Arrays& a, const std::uint32_t* ks, std::size_t n,
                                        Share* out) ICEFRAC_SCENE_MUTABLE_INLINE { lane_shares<W>(v, a, dt, local, ks, n, out); },
                   finish);
  }

  /// body(q) for every particle q, inside the region of compute_*_in_team after it: each part's
  /// particles on the thread that computed the part's bonds (team_for's share of the parts), so
  /// the sums it wrote are read from its own cache and the positions it writes are the ones its
  /// bonds read next step, not the other thread's. body must write only to particle q. No
  /// barrier at the end: the region's end, or a team_barrier() before reading other particles.
  template <class Body> void team_particles(Body&& body) const {
    team_for_nowait(std::ptrdiff_t(parts_), [&](std::ptrdiff_t t) {
      for (int q = cut_[std::size_t(t)]; q < cut_[std::size_t(t) + 1]; ++q) body(std::size_t(q));
    });
  }

  /// Adds to f and t the shares of particle q's cross bonds (after compute_in_team's barrier).
  [[gnu::always_inline]] void add_cross(std::size_t q, Vec3<T>& f, Vec3<T>& t) const noexcept {
    for (std::uint32_t r = out_begin_[q]; r < out_end_[q]; ++r) {
      f += record_[r].force;
      t += record_[r].torque;
    }
  }

  /// Part t's particles are [cut(t), cut(t + 1)), t in [0, parts] (after prepare).
  int cut(int t) const noexcept { return cut_[std::size_t(t)]; }

  std::size_t live() const noexcept {
    std::size_t n = 0;
    for (auto a : alive) n += a;
    return n;
  }

private:
  struct Record {
    Vec3<T> force;  // on i [N]
    Vec3<T> torque; // on i [N m]
  };
  struct Incoming {
    std::uint32_t k, record;
  };

  // each part's bond sums by shares (sum_part's law), then its particles that no other part
  // reads, then those the others read, after the barrier
  template <class Shares, class Finish> void sum_and_finish(Particles<T>& p, const Shares& shares, Finish& finish) {
    team_for(std::ptrdiff_t(parts_), [&](std::ptrdiff_t t) {
      sum_part(p, std::size_t(t), shares);
      finish_inner(std::size_t(t), finish);
    });
    finish_boundary(finish);
  }
  // part t's particles without records: no other part reads them
  template <class Finish> [[gnu::always_inline]] void finish_inner(std::size_t t, Finish& finish) const {
    for (int q = cut_[t]; q < cut_[t + 1]; ++q)
      if (out_end_[std::size_t(q)] == out_begin_[std::size_t(q)]) finish(std::size_t(q));
  }
  // after the barrier: the particles with records, shared among the team
  template <class Finish> [[gnu::always_inline]] void finish_boundary(Finish& finish) const {
    team_for_nowait(std::ptrdiff_t(boundary_.size()), [&](std::ptrdiff_t m) { finish(std::size_t(boundary_[std::size_t(m)])); });
  }

  // the cross bonds' states and normals back into state_ and normal_
  void sync() {
    if (!shadow_) return;
    for (const auto& in : incoming_)
      for (const Incoming& c : in) {
        state_[c.k] = cross_state_[c.k];
        normal_[c.k] = cross_normal_[c.k];
      }
  }

  int part_of(int q) const noexcept {
    return int(std::upper_bound(cut_.begin() + 1, cut_.end() - 1, q) - cut_.begin()) - 1;
  }

  // The geometry and the law of bond k: the force F on i, and c = n x F with the half
  // penetration, from which the torques come (Interactions::store_central's arms).
  struct Share {
    Vec3<T> force, c;
    T half;
  };
  // the bonds' arrays, as raw pointers for the reason of ParticleView
  struct Arrays {
    const Pair* pair;
    decltype(std::declval<Store&>().data()) state; // State*, or ColumnsRef
    Vec3<T>* normal;
    std::uint8_t* alive;
  };
  template <class Law>
  [[gnu::always_inline]] static Share bond(const ParticleView<T>& p, const Arrays& a, T dt, Law& law, std::size_t k,
                                           const SphereNormal<T>& s) {
    if (!a.alive[k]) return {Vec3<T>::Zero(), Vec3<T>::Zero(), T(0)}; // the zeros Interactions::clear stores
    const Pair pr = a.pair[k];
    const Vec3<T> previous = a.normal[k];
    SphereContact<T> g = sphere_contact(p, pr.i, pr.j, s, previous, dt);
    if (previous[0] == T(0) && previous[1] == T(0) && previous[2] == T(0))
      g.normal_rotation.setZero(); // first step: nothing to carry over
    a.normal[k] = g.normal;
    SphereForce<T> r;
    if constexpr (columnar) {
      State st = a.state.get(k);
      r = law(k, static_cast<const SphereContact<T>&>(g), st);
      a.state.set(k, st);
    } else {
      r = law(k, static_cast<const SphereContact<T>&>(g), a.state[k]);
    }
    if (!r.keep) a.alive[k] = 0;
    return {r.force, g.normal.cross(r.force), g.penetration / 2};
  }

  // The shares of bonds ks[0..count) into out[0..count), one bond at a time: the normals of
  // the block first (short independent chains through a sqrt and a division), then the rest.
  template <class Law>
  [[gnu::always_inline]] static void scalar_shares(const ParticleView<T>& p, const Arrays& a, T dt, Law& law,
                                                   const std::uint32_t* ks, std::size_t count, Share* out) {
    SphereNormal<T> s[block];
    for (std::size_t m = 0; m < count; ++m)
      if (a.alive[ks[m]]) s[m] = sphere_normal(p, a.pair[ks[m]].i, a.pair[ks[m]].j);
    for (std::size_t m = 0; m < count; ++m) out[m] = bond(p, a, dt, law, ks[m], s[m]);
  }

  // The same, W live bonds at a time in lanes (a dead bond's share is zero, as bond() gives it).
  template <int W, class LaneLaw>
  [[gnu::always_inline]] static void lane_shares(const ParticleView<T>& p, const Arrays& a, T dt, LaneLaw& law,
                                                 const std::uint32_t* ks, std::size_t count, Share* out) {
    using L3 = LaneVec3<T, W>;
    std::uint32_t live[block];
    std::size_t n = 0;
    for (std::size_t m = 0; m < count; ++m) {
      if (a.alive[ks[m]]) live[n++] = std::uint32_t(m);
      else out[m] = {Vec3<T>::Zero(), Vec3<T>::Zero(), T(0)};
    }
    for (std::size_t g0 = 0, len = 0; g0 < n; g0 += len) {
      // a group of W live bonds, or with a ColumnState: a run (W bonds whose k follow each other
      // from a multiple of W), or up to W bonds before the next run
      len = std::min<std::size_t>(W, n - g0);
      bool run = false;
      if constexpr (columnar) {
        const auto key = [&](std::size_t h) { return ks[live[h]]; }; // ascending
        const auto begins_run = [&](std::size_t h) {
          return key(h) % W == 0 && h + W <= n && key(h + W - 1) == key(h) + std::uint32_t(W - 1);
        };
        run = begins_run(g0);
        if (!run)
          for (len = 1; len < W && g0 + len < n && !begins_run(g0 + len);) ++len;
      }
      std::uint32_t slot[W], k[W];
      int i[W], j[W];
      for (int l = 0; l < W; ++l) { // a short group repeats its last bond in inactive lanes
        slot[l] = live[g0 + std::min(std::size_t(l), len - 1)];
        k[l] = ks[slot[l]];
        i[l] = a.pair[k[l]].i;
        j[l] = a.pair[k[l]].j;
      }
      const LaneMask<T, W> active = Lanes<T, W>([](auto l) { return T(int(l)); }) < Lanes<T, W>(T(len));
      const L3 previous = L3::gather([&](int l) -> const Vec3<T>& { return a.normal[k[l]]; });
      const SphereContactLanes<T, W> g = sphere_contact_lanes<W>(p, i, j, previous, dt);
      const int lanes = int(len);
      for (int l = 0; l < lanes; ++l) a.normal[k[l]] = g.normal.lane(l);
      SphereForceLanes<T, W> f;
      if constexpr (columnar) {
        f = law(k, active, static_cast<const SphereContactLanes<T, W>&>(g), ColumnLanes<T, State, W>(a.state, k, run));
      } else {
        f = law(k, active, static_cast<const SphereContactLanes<T, W>&>(g), a.state);
      }
      const L3 c = g.normal.cross(f.force);
      const Lanes<T, W> half = g.penetration / Lanes<T, W>(T(2));
      for (int l = 0; l < lanes; ++l) {
        if (!f.keep[l]) a.alive[k[l]] = 0;
        out[slot[l]] = {f.force.lane(l), c.lane(l), T(half[l])};
      }
    }
  }

  // Part t's step: its particles' bond sums, each bond's share from shares(p, a, ks, count, out)
  // for a block of bond indices at a time. Particle i's sums are kept in registers from its
  // j-part on and written when its last bond is done.
  template <class Shares> void sum_part(Particles<T>& particles, std::size_t t, Shares shares) {
    const ParticleView<T> p(particles);
    const Arrays a{pair.data(), state_.data(), normal_.data(), alive.data()};
    const Arrays cross{pair.data(), cross_state_.data(), cross_normal_.data(), alive.data()};
    const Pair* const pairs = a.pair;
    const int lo = cut_[t], hi = cut_[t + 1];
    for (int q = lo; q < hi; ++q) {
      p.force[std::size_t(q)].setZero();
      p.torque[std::size_t(q)].setZero();
    }
    std::uint32_t ks[block];
    Share share[block];
    // the cross bonds whose j this part owns: their k come first in each such j's sum
    const std::vector<Incoming>& incoming = incoming_[t];
    for (std::size_t b0 = 0; b0 < incoming.size(); b0 += block) {
      const std::size_t count = std::min(block, incoming.size() - b0);
      for (std::size_t m = 0; m < count; ++m) ks[m] = incoming[b0 + m].k;
      shares(p, cross, ks, count, share);
      for (std::size_t m = 0; m < count; ++m) {
        const Incoming& in = incoming[b0 + m];
        const Pair pr = pairs[in.k];
        const Share& b = share[m];
        p.force[std::size_t(pr.j)] -= b.force;
        p.torque[std::size_t(pr.j)] += (p.radius[std::size_t(pr.j)] - b.half) * b.c;
        record_[in.record] = {b.force, (p.radius[std::size_t(pr.i)] - b.half) * b.c};
      }
    }
    // this part's own bonds, a block at a time
    const std::size_t begin = first_[t], end = first_[t + 1];
    int current = -1;
    Vec3<T> f = Vec3<T>::Zero(), tq = Vec3<T>::Zero();
    for (std::size_t b0 = begin; b0 < end; b0 += block) {
      const std::size_t b1 = std::min(end, b0 + block);
      std::size_t count = 0;
      for (std::size_t k = b0; k < b1; ++k)
        if (pairs[k].j < hi) ks[count++] = std::uint32_t(k); // a cross bond is j's part's
      shares(p, a, ks, count, share);
      for (std::size_t m = 0; m < count; ++m) {
        const Pair pr = pairs[ks[m]];
        if (pr.i != current) {
          if (current >= 0) {
            p.force[std::size_t(current)] = f;
            p.torque[std::size_t(current)] = tq;
          }
          current = pr.i;
          f = p.force[std::size_t(current)];
          tq = p.torque[std::size_t(current)];
        }
        const Share& b = share[m];
        p.force[std::size_t(pr.j)] -= b.force;
        p.torque[std::size_t(pr.j)] += (p.radius[std::size_t(pr.j)] - b.half) * b.c;
        f += b.force;
        tq += (p.radius[std::size_t(pr.i)] - b.half) * b.c;
      }
    }
    if (current >= 0) {
      p.force[std::size_t(current)] = f;
      p.torque[std::size_t(current)] = tq;
    }
  }

  Store state_;
  std::vector<Vec3<T>> normal_;           // last step's normal (sphere geometry)
  Store cross_state_;                     // the cross bonds' states at their k while shadow_ (the rest unused)
  std::vector<State> rows_;               // states(), column by column's copy
  std::vector<Vec3<T>> cross_normal_;
  bool shadow_ = false;
  std::vector<int> cut_;                  // part t's particles: [cut_[t], cut_[t + 1])
  std::vector<std::size_t> first_;        // part t's bonds (by i): [first_[t], first_[t + 1])
  std::vector<std::vector<Incoming>> incoming_;
  std::vector<Record> record_;
  std::vector<std::uint32_t> out_begin_, out_end_; // particle q's records, in ascending k
  std::vector<std::uint32_t> boundary_;            // the particles with records, ascending
  std::size_t n_particles_ = 0;
  int parts_ = 0;
  double particle_cost_ = 0;
  bool stale_ = true;
};

} // namespace icefrac::scene
