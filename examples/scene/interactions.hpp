#pragma once
// Pairwise interactions (bonds and contacts) with a state the driver's law owns, and the
// deterministic force assembly: each interaction stores its force, then every particle sums
// its own interactions in a fixed order. No atomics, no reductions: 1 thread == 2 threads.
//
// The force law is not part of the kit. A driver passes a callable
//   PairForce<T> law(std::size_t k, const SphereContact<T>& g, State& s)
// (a SphereForce for a central force at the contact point; for non-spherical bodies,
// law(k, Pair, State&) -> PairForce through compute()).
#include "neighbours.hpp"
#include "parallel.hpp"
#include "particles.hpp"

#include <icefrac/core/error.hpp>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace icefrac::scene {

/// What a law returns for one interaction.
template <class T> struct PairForce {
  Vec3<T> force = Vec3<T>::Zero();  // on particle i [N]; particle j receives -force
  Vec3<T> point = Vec3<T>::Zero();  // where the force acts [m] (torque arm from each centre)
  Vec3<T> moment = Vec3<T>::Zero(); // extra couple on i [N m]; j receives -moment (beam bonds)
  bool keep = true;                 // false ends the interaction (removed by compact())
};

/// What a law of compute_spheres may return instead of PairForce when its force acts at the
/// contact point and it adds no couple (a central bond or contact law, as CPM's): the kit then
/// takes each torque from the arm along the normal, without the point. With a_i = r_i - p/2 and
/// a_j = r_j - p/2 (p the penetration; a_i + a_j = distance), the point is x_i + a_i n = x_j - a_j n,
/// so t_i = a_i n x F and t_j = (-a_j n) x (-F) = a_j n x F: one cross product for both.
template <class T> struct SphereForce {
  Vec3<T> force = Vec3<T>::Zero(); // on particle i at the contact point [N]; j receives -force
  bool keep = true;                // false ends the interaction (removed by compact())
};

/// Geometry of two spheres in contact or bonded (Yade's ScGeom semantics).
template <class T> struct SphereContact {
  Vec3<T> normal;          // unit vector from i to j
  T distance;              // between centres [m]
  T penetration;           // r_i + r_j - distance [m] (negative when apart)
  Vec3<T> point;           // contact point, i's centre + (r_i - penetration/2) n [m]
  Vec3<T> shear_increment; // tangential displacement of j relative to i at the point, this step [m]
  Vec3<T> normal_rotation; // small rotation vector taking last step's normal to this one [rad]
  Vec3<T> twist;           // rotation about the normal from the mean spin of the two [rad]

  /// Carries a tangential vector (a shear spring or shear strain) from last step's tangent
  /// plane into this one: the normal's rotation, then the mean twist (small-angle updates).
  Vec3<T> rotate(Vec3<T> v) const noexcept {
    v -= v.cross(normal_rotation);
    v -= v.cross(twist);
    return v;
  }
};

/// The normal and distance of two spheres (the first part of sphere_contact).
template <class T> struct SphereNormal {
  Vec3<T> normal; // unit vector from i to j
  T distance;     // between centres [m]
  T inverse;      // 1 / distance [1/m] (0 for coincident centres)
};

/// The scalar type of a particle storage P: Particles<T>, or any view with the same members
/// indexable by particle (sorted_bonds.hpp's ParticleView).
template <class P> using particle_scalar_t = std::remove_cvref_t<decltype(std::declval<const P&>().radius[0])>;

/// The part of sphere_contact with the long latencies (a sqrt and a division): computed for a
/// block of interactions before the rest, so that the processor overlaps them.
template <class P, class T = particle_scalar_t<P>>
[[gnu::always_inline]] inline SphereNormal<T> sphere_normal(const P& p, int i, int j) noexcept {
  SphereNormal<T> s;
  const Vec3<T> d = p.position[std::size_t(j)] - p.position[std::size_t(i)];
  s.distance = d.norm();
  s.inverse = s.distance > T(0) ? T(1) / s.distance : T(0);
  s.normal = s.distance > T(0) ? Vec3<T>(d * s.inverse) : Vec3<T>::UnitX();
  return s;
}

/// Geometry of spheres i, j at this step, given their sphere_normal and the normal of the previous
/// step. Velocities are the leapfrog half-step ones, so shear_increment = (tangential relative
/// velocity) dt. The relative velocity is Yade's ratcheting-free form (Ig2_Sphere_Sphere_ScGeom
/// with its default avoidGranularRatcheting, after McNamara et al.): the translation difference
/// scaled by (r_i + r_j) / distance and the spins acting on the radii, not on the contact-point
/// arms, so that a closed cycle of rotations and normal motions leaves no shear behind.
template <class P, class T = particle_scalar_t<P>>
[[gnu::always_inline]] inline SphereContact<T> sphere_contact(const P& p, int i, int j, const SphereNormal<T>& s,
                                                               const Vec3<T>& previous_normal, T dt) noexcept {
  SphereContact<T> g;
  const std::size_t a = std::size_t(i), b = std::size_t(j);
  g.distance = s.distance;
  g.normal = s.normal;
  const T ri = p.radius[a], rj = p.radius[b];
  g.penetration = ri + rj - g.distance;
  g.point = p.position[a] + (ri - g.penetration / 2) * g.normal;
  const T alpha = (ri + rj) * s.inverse;
  const Vec3<T> rel = (p.velocity[b] - p.velocity[a]) * alpha - p.angular_velocity[b].cross(rj * g.normal) -
                      p.angular_velocity[a].cross(ri * g.normal);
  g.shear_increment = (rel - g.normal.dot(rel) * g.normal) * dt;
  g.normal_rotation = previous_normal.cross(g.normal);
  g.twist = (T(0.5) * dt * g.normal.dot(p.angular_velocity[a] + p.angular_velocity[b])) * g.normal;
  return g;
}

/// Both parts at once.
template <class T>
[[gnu::always_inline]] inline SphereContact<T> sphere_contact(const Particles<T>& p, int i, int j, const Vec3<T>& previous_normal, T dt) noexcept {
  return sphere_contact(p, i, j, sphere_normal(p, i, j), previous_normal, dt);
}

/// Drops the entries whose alive flag is 0 from four parallel arrays, keeping the order of the
/// others (Interactions and SortedBonds); true when any was dropped.
template <class Pairs, class States, class Normals, class Alive>
bool compact_alive(Pairs& pair, States& state, Normals& normal, Alive& alive) {
  const std::size_t n = alive.size();
  // the first ended one: before it nothing moves (most calls find none)
  std::size_t w = std::size_t(std::find(alive.begin(), alive.end(), 0) - alive.begin());
  for (std::size_t k = w; k < n; ++k) {
    if (!alive[k]) continue;
    if (w != k) {
      pair[w] = pair[k];
      state[w] = std::move(state[k]);
      normal[w] = normal[k];
      alive[w] = 1;
    }
    ++w;
  }
  pair.resize(w);
  state.resize(w);
  normal.resize(w);
  alive.resize(w);
  return w != n;
}

template <class T, class State> class Interactions {
public:
  std::vector<Pair> pair;
  std::vector<State> state;
  std::vector<Vec3<T>> normal;     // last step's normal (sphere geometry)
  std::vector<std::uint8_t> alive; // 0 once the law said keep = false

  std::size_t size() const noexcept { return pair.size(); }

  static constexpr std::ptrdiff_t block = 32; // interactions per block of compute_spheres

  void add(Pair pr, const State& s) {
    pair.push_back(pr);
    state.push_back(s);
    normal.push_back(Vec3<T>::Zero());
    alive.push_back(1);
    stale_ = true;
  }

  void reserve(std::size_t n) {
    pair.reserve(n); state.reserve(n); normal.reserve(n); alive.reserve(n);
  }

  /// Sphere geometry then the driver's law, for every live interaction (parallel over k). The
  /// law returns a PairForce, or a SphereForce for a force at the contact point without a couple.
  template <class Law> void compute_spheres(const Particles<T>& p, T dt, Law&& law) {
    prepare(p.size());
    parallel_region(std::ptrdiff_t(size()), [&] { compute_spheres_in_team(p, dt, law); });
  }

  /// compute_spheres inside a parallel_region (the interactions shared among its threads, a
  /// barrier at the end); prepare() must have been called before the region. In blocks of
  /// `block` interactions: first the sphere_normal of the block (short independent chains through
  /// a sqrt and a division, which the processor overlaps), then the rest and the laws.
  template <class Law> void compute_spheres_in_team(const Particles<T>& p, T dt, Law&& law) {
    team_blocks(std::ptrdiff_t(size()), block, [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
      SphereNormal<T> s[block];
      for (std::ptrdiff_t kk = begin; kk < end; ++kk)
        if (alive[std::size_t(kk)]) s[kk - begin] = sphere_normal(p, pair[std::size_t(kk)].i, pair[std::size_t(kk)].j);
      for (std::ptrdiff_t kk = begin; kk < end; ++kk) {
        const std::size_t k = std::size_t(kk);
        if (!alive[k]) { clear(k); continue; }
        const Pair pr = pair[k];
        const Vec3<T> previous = normal[k];
        SphereContact<T> g = sphere_contact(p, pr.i, pr.j, s[kk - begin], previous, dt);
        if (previous[0] == T(0) && previous[1] == T(0) && previous[2] == T(0))
          g.normal_rotation.setZero(); // first step: nothing to carry over
        normal[k] = g.normal;
        const auto r = law(k, static_cast<const SphereContact<T>&>(g), state[k]);
        if constexpr (std::is_same_v<std::decay_t<decltype(r)>, SphereForce<T>>)
          store_central(k, p, g, r);
        else
          store(k, p, r);
      }
    });
  }

  /// Any geometry: law(k, pair, state) -> PairForce (parallel over k).
  template <class Law> void compute(const Particles<T>& p, Law&& law) {
    prepare(p.size());
    parallel_for(std::ptrdiff_t(size()), [&](std::ptrdiff_t kk) {
      const std::size_t k = std::size_t(kk);
      if (!alive[k]) { clear(k); return; }
      store(k, p, law(k, pair[k], state[k]));
    });
  }

  /// What apply() reads of one interaction: its force on i and the torques on i and j.
  struct Stored {
    Vec3<T> force;
    Vec3<T> torque[2]; // on i, on j
  };

  /// compute() W interactions at a time (parallel over the groups): group(k0, n, out) computes
  /// those of k0, ..., k0 + n - 1 (n <= W) that it can and keeps, writing out[l] for k0 + l
  /// (the torques as store() makes them: (point - x_i) x F + moment on i, (point - x_j) x (-F) -
  /// moment on j), and returns the set it did (bit l); law(k, pair, state) does the others. For
  /// a law with a lane form (SIMD across interactions) that some interactions leave.
  template <int W, class Group, class Law> void compute_grouped(const Particles<T>& p, Group&& group, Law&& law) {
    static_assert(W >= 1 && W <= 32);
    prepare(p.size());
    const std::size_t n = size();
    parallel_for(std::ptrdiff_t((n + W - 1) / W), [&](std::ptrdiff_t gg) {
      const std::size_t k0 = std::size_t(gg) * W, m = std::min<std::size_t>(W, n - k0);
      const unsigned done = group(k0, m, stored_.data() + k0);
      for (std::size_t l = 0; l < m; ++l) {
        const std::size_t k = k0 + l;
        if ((done >> l) & 1u) continue;
        if (!alive[k]) clear(k);
        else store(k, p, law(k, pair[k], state[k]));
      }
    });
  }

  /// Adds the stored forces and torques to p.force / p.torque, each particle summing its own
  /// interactions in a fixed order (parallel over particles, deterministic; see sum()).
  void apply(Particles<T>& p) const {
    parallel_for(std::ptrdiff_t(p.size()), [&](std::ptrdiff_t q) {
      Vec3<T> f, t;
      sum(std::size_t(q), f, t);
      p.force[std::size_t(q)] += f;
      p.torque[std::size_t(q)] += t;
    });
  }

  /// The force f and torque t of particle q's interactions at the last compute, summed in
  /// ascending order from zero (apply() adds them; a driver's own particle loop may assign them,
  /// which is the same as adding them to a reset force: 0 + f == f, f is never -0).
  [[gnu::always_inline]] void sum(std::size_t q, Vec3<T>& force, Vec3<T>& torque) const noexcept {
    Vec3<T> f = Vec3<T>::Zero(), t = Vec3<T>::Zero(); // in registers: force may alias the store
    // q's interactions as j, then as i, each in ascending k: for interactions numbered by (i, j)
    // with i < j, as bond_pairs gives them, this is the ascending order of all of them
    for (std::uint32_t s = start_[q]; s < split_[q]; ++s) {
      const Stored& r = stored_[entry_[s]];
      f -= r.force;
      t += r.torque[1];
    }
    for (std::uint32_t s = split_[q]; s < start_[q + 1]; ++s) {
      const Stored& r = stored_[entry_[s]];
      f += r.force;
      t += r.torque[0];
    }
    force = f;
    torque = t;
  }

  /// Drops the interactions whose law ended them, keeping the order of the others.
  void compact() {
    if (compact_alive(pair, state, normal, alive)) stale_ = true;
  }

  std::size_t live() const noexcept {
    std::size_t n = 0;
    for (auto a : alive) n += a;
    return n;
  }

  /// Sizes the force store and rebuilds the incidence lists after a change of the interactions:
  /// what compute_spheres does first, and what a driver must call before compute_spheres_in_team.
  void prepare(std::size_t n_particles) {
    stored_.resize(size());
    if (stale_ || start_.size() != n_particles + 1) rebuild_incidence(n_particles);
  }

  /// Force on i of interaction k at the last compute [N].
  const Vec3<T>& force(std::size_t k) const noexcept { return stored_[k].force; }

  /// Bytes one compute + apply streams per interaction of this container, counting each array
  /// once per read and once per write (a store also reads its line first: write-allocate) and
  /// taking the gathers of particle fields as cache hits (particles numbered along a curve).
  /// The law's own arrays outside State are not counted.
  static constexpr std::size_t streamed_bytes() noexcept {
    return sizeof(Pair) + 1 + 2 * sizeof(State) + 2 * sizeof(Vec3<T>) // pair, alive, state r/w, normal r/w
           + 2 * sizeof(Stored)                                      // the stored record, write-allocate
           + 2 * (sizeof(std::uint32_t) + sizeof(Stored));           // apply: one entry + record per end
  }

private:

  void clear(std::size_t k) noexcept {
    stored_[k].force.setZero();
    stored_[k].torque[0].setZero();
    stored_[k].torque[1].setZero();
  }
  void store(std::size_t k, const Particles<T>& p, const PairForce<T>& r) noexcept {
    const Pair pr = pair[k];
    Stored& out = stored_[k];
    out.force = r.force;
    out.torque[0] = (r.point - p.position[std::size_t(pr.i)]).cross(r.force) + r.moment;
    out.torque[1] = (r.point - p.position[std::size_t(pr.j)]).cross(-r.force) - r.moment;
    if (!r.keep) alive[k] = 0;
  }
  void store_central(std::size_t k, const Particles<T>& p, const SphereContact<T>& g, const SphereForce<T>& r) noexcept {
    const Pair pr = pair[k];
    Stored& out = stored_[k];
    const T half = g.penetration / 2;
    const Vec3<T> c = g.normal.cross(r.force);
    out.force = r.force;
    out.torque[0] = (p.radius[std::size_t(pr.i)] - half) * c;
    out.torque[1] = (p.radius[std::size_t(pr.j)] - half) * c;
    if (!r.keep) alive[k] = 0;
  }
  void rebuild_incidence(std::size_t n) {
    // 32-bit entries and offsets (two per interaction): at most 2^31 interactions
    check::require(size() < (std::size_t(1) << 31), "interactions", double(size()), "[0, 2^31)");
    start_.assign(n + 1, 0);
    split_.assign(n, 0);
    for (const Pair& pr : pair) {
      ++start_[std::size_t(pr.i) + 1];
      ++start_[std::size_t(pr.j) + 1];
      ++split_[std::size_t(pr.j)];
    }
    for (std::size_t q = 0; q < n; ++q) {
      start_[q + 1] += start_[q];
      split_[q] += start_[q];
    }
    entry_.resize(2 * size());
    std::vector<std::uint32_t> as_j(start_.begin(), start_.end() - 1), as_i(split_);
    for (std::size_t k = 0; k < size(); ++k) { // ascending k on each side: a fixed summation order
      entry_[as_i[std::size_t(pair[k].i)]++] = std::uint32_t(k);
      entry_[as_j[std::size_t(pair[k].j)]++] = std::uint32_t(k);
    }
    stale_ = false;
  }

  std::vector<Stored> stored_;
  std::vector<std::uint32_t> start_, split_, entry_; // q's entries: [start_, split_) as j, [split_, start_ + 1) as i
  bool stale_ = true;
};

} // namespace icefrac::scene
