// The scene kit's per-step costs on a bonded ice cylinder (seed 002 parameters): neighbour
// search per particle, leapfrog per particle, and one whole CPM interaction pass per bond
// (sphere geometry + CPM law + force assembly), float and double, one thread. The pass also
// reports the bytes it streams per bond (Interactions::streamed_bytes, plus the particles'
// force and torque reset and summed) and the fraction of this machine's stream bandwidth that
// is, measured in the same run by a STREAM triad (BM_stream_triad).
// The kit lives in examples/ (not an installed header): included by path.
#include "../examples/scene/integrator.hpp"
#include "../examples/scene/interactions.hpp"
#include "../examples/scene/ordering.hpp"
#include "../examples/scene/packing.hpp"
#include "../examples/scene/sorted_bonds.hpp"

#include <icefrac/bond/cpm.hpp>
#include <icefrac/bond/cpm_ice.hpp>
#include <icefrac/bond/cpm_lanes.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <vector>

using namespace icefrac;
using namespace icefrac::scene;

namespace {
// This thread's CPU time [s]: on a shared machine, wall time also counts the other jobs' turns.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// STREAM's triad a = b + s c over arrays far larger than the caches (3 x 64 MiB), best of 5,
// counting 32 bytes per element (two reads, one write and the write's line fill, as
// streamed_bytes counts a store) [bytes/s].
double triad(std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c) {
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = cpu_seconds();
    const double s = 1.0 + 1e-9 * rep;
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
    best = std::min(best, cpu_seconds() - t0);
  }
  return 32.0 * double(a.size()) / best;
}

double stream_bandwidth() { // measured once per run
  static const double bw = [] {
    std::vector<double> a(std::size_t(1) << 23, 0.0), b(a.size(), 1.0), c(a.size(), 2.0);
    return triad(a, b, c);
  }();
  return bw;
}

void BM_stream_triad(benchmark::State& state) {
  for (auto _ : state) state.counters["GB_per_s"] = stream_bandwidth() * 1e-9;
}
BENCHMARK(BM_stream_triad)->Iterations(1);

// The triad a = b + s c over three arrays of range(0) KiB together, from the L1 to DRAM: the
// bandwidth each level of the hierarchy gives one core, the roofline's memory ceilings
// (docs/performance.md, "The cylinder's bound"). 24 bytes an element, as STREAM counts (no line
// fill for the store: in cache there is none).
void BM_triad_sweep(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0)) * 1024 / 24;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(24 * n));
  state.counters["KiB"] = double(state.range(0));
}
BENCHMARK(BM_triad_sweep)->ArgName("KiB")->Arg(24)->Arg(512)->Arg(1024)->Arg(2048)->Arg(4096)->Arg(8192)->Arg(16384)
    ->Arg(32768)->Arg(65536)->Arg(196608)->MinTime(0.2);

template <class T> struct Bond {
  CpmState<T> cpm{};
  T area = 0, length = 0, inv_length = 0;
  Vec3<T> eps_t = Vec3<T>::Zero();
};

template <class T> struct Specimen {
  Particles<T> p;
  Interactions<T, Bond<T>> bonds;
  explicit Specimen(bool curve = true) {
    const auto shape = Shape<T>::cylinder(T(0.05), T(0.05));
    const auto packed = fill_shape(shape, T(1.5e-3), T(0), 1, 500);
    const auto s = curve ? along_curve(packed) : packed;
    p = to_particles(s, T(2148.7));
    for (const Pair& pr : bond_pairs(s, T(1.5))) {
      const T d = (p.position[std::size_t(pr.j)] - p.position[std::size_t(pr.i)]).norm();
      const T r = std::min(p.radius[std::size_t(pr.i)], p.radius[std::size_t(pr.j)]);
      bonds.add(pr, Bond<T>{{}, std::numbers::pi_v<T> * r * r, d, T(1) / d, Vec3<T>::Zero()});
    }
    // a uniform compression of 0.2 % with a little shear, so the law sees real strains
    for (std::size_t q = 0; q < p.size(); ++q) {
      p.position[q][2] *= T(0.998);
      p.velocity[q] = Vec3<T>(T(1e-3) * p.position[q][2], 0, -T(0.1) * p.position[q][2]);
    }
  }
};

/// One bond of the pass: the CPM law on the bond's strains, the force at the contact point
/// (torques from the arms, as the cylinder driver's law).
template <class T>
[[gnu::always_inline]] inline SphereForce<T> cpm_bond_force(const CpmBond<T>& law, const SphereContact<T>& g, Bond<T>& b) noexcept {
  SphereForce<T> f;
  const Vec3<T> eps_t = g.rotate(b.eps_t) + g.shear_increment * b.inv_length;
  const CpmResult<T> r = law.update(b.cpm, (g.distance - b.length) * b.inv_length, eps_t);
  b.cpm = r.state;
  b.eps_t = eps_t;
  f.force = b.area * (r.sigma_n * g.normal + r.sigma_t);
  return f;
}

template <class T> void cpm_interaction_pass(benchmark::State& state, bool curve) {
  set_threads(1);
  Specimen<T> sp(curve);
  const auto law = CpmBond<T>::make(grinevich2023_ice<T>());
  const T dt = T(1.3e-6);
  const auto cpm = [&](std::size_t, const SphereContact<T>& g, Bond<T>& b)
                       __attribute__((always_inline)) { return cpm_bond_force(law, g, b); };
  const double t0 = cpu_seconds();
  for (auto _ : state) {
    reset_forces(sp.p);
    sp.bonds.compute_spheres(sp.p, dt, cpm);
    sp.bonds.apply(sp.p);
    benchmark::DoNotOptimize(sp.p.force[0]);
  }
  const double seconds = cpu_seconds() - t0;
  const double bond_steps = double(state.iterations()) * double(sp.bonds.size());
  state.SetItemsProcessed(state.iterations() * std::int64_t(sp.bonds.size()));
  state.counters["bonds"] = double(sp.bonds.size());
  // per particle: force and torque zeroed (write + line fill) and then read and written by apply
  const double per_particle = 4.0 * 2 * sizeof(Vec3<T>);
  const double bytes = double(decltype(sp.bonds)::streamed_bytes()) + per_particle * double(sp.p.size()) / double(sp.bonds.size());
  state.counters["bytes_per_bond"] = bytes;
  state.counters["stream_fraction"] = bytes * bond_steps / seconds / stream_bandwidth();
}
// The specimen's bonds in SortedBonds, prepared for one thread.
template <class T> SortedBonds<T, Bond<T>> sorted_bonds(const Specimen<T>& sp) {
  set_threads(1);
  SortedBonds<T, Bond<T>> bonds;
  for (std::size_t k = 0; k < sp.bonds.size(); ++k) bonds.add(sp.bonds.pair[k], sp.bonds.state[k]);
  bonds.prepare(sp.p.size(), 1);
  return bonds;
}

// The same pass with the bonds in SortedBonds (the cylinder driver's): each particle's sums in
// the bond loop, no force record or incidence pass; the same forces bit for bit.
template <class T> void BM_cpm_sorted_pass(benchmark::State& state) {
  Specimen<T> sp;
  auto bonds = sorted_bonds(sp);
  const auto law = CpmBond<T>::make(grinevich2023_ice<T>());
  const T dt = T(1.3e-6);
  const auto cpm = [law](std::size_t, const SphereContact<T>& g, Bond<T>& b)
                         __attribute__((always_inline)) { return cpm_bond_force(law, g, b); };
  for (auto _ : state) {
    bonds.compute_in_team(sp.p, dt, cpm);
    benchmark::DoNotOptimize(sp.p.force[0]);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(bonds.size()));
  state.counters["bonds"] = double(bonds.size());
}
BENCHMARK_TEMPLATE(BM_cpm_sorted_pass, double);

/// cpm_bond_force for W bonds at once (update_lanes), lane by lane the same bits.
template <int W, class T>
[[gnu::always_inline]] inline SphereForceLanes<T, W> cpm_bond_force_lanes(const CpmBond<T>& law, const std::uint32_t (&k)[W],
                                                                          const LaneMask<T, W>& active,
                                                                          const SphereContactLanes<T, W>& g, Bond<T>* bonds) noexcept {
  using L = Lanes<T, W>;
  using L3 = LaneVec3<T, W>;
  const auto s = CpmStateLanes<T, W>::gather([&](int l) -> const CpmState<T>& { return bonds[k[l]].cpm; });
  const L inv_length([&](auto l) { return bonds[k[l]].inv_length; });
  const L length([&](auto l) { return bonds[k[l]].length; });
  const L3 eps_t = g.rotate(L3::gather([&](int l) -> const Vec3<T>& { return bonds[k[l]].eps_t; })) + g.shear_increment * inv_length;
  const CpmResultLanes<T, W> r = update_lanes(law, s, (g.distance - length) * inv_length, eps_t);
  for (int l = 0; l < W; ++l)
    if (active[l]) {
      bonds[k[l]].cpm = r.state.lane(l);
      bonds[k[l]].eps_t = eps_t.lane(l);
    }
  const L area([&](auto l) { return bonds[k[l]].area; });
  return {area * (r.sigma_n * g.normal + r.sigma_t), LaneMask<T, W>(true)};
}

// The sorted pass with the geometry and the law in SIMD lanes across bonds (the cylinder
// driver's), as wide as the build's vectors: 2 doubles in the baseline x86-64 build, 8 in the
// native preset on a processor with AVX-512.
template <class T> void BM_cpm_sorted_lanes_pass(benchmark::State& state) {
  constexpr int W = int(stdx::native_simd<T>::size());
  Specimen<T> sp;
  auto bonds = sorted_bonds(sp);
  const auto law = CpmBond<T>::make(grinevich2023_ice<T>());
  const T dt = T(1.3e-6);
  const auto cpm = [law](const std::uint32_t(&k)[W], const LaneMask<T, W>& active, const SphereContactLanes<T, W>& g,
                         Bond<T>* b) __attribute__((always_inline)) { return cpm_bond_force_lanes<W>(law, k, active, g, b); };
  for (auto _ : state) {
    bonds.template compute_lanes_in_team<W>(sp.p, dt, cpm);
    benchmark::DoNotOptimize(sp.p.force[0]);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(bonds.size()));
  state.counters["bonds"] = double(bonds.size());
  state.counters["lanes"] = W;
}
BENCHMARK_TEMPLATE(BM_cpm_sorted_lanes_pass, double);

// particles numbered along the Morton curve (the drivers' order) ...
template <class T> void BM_cpm_interaction_pass(benchmark::State& state) { cpm_interaction_pass<T>(state, true); }
// ... and in the packing's own (random) order, to show what the numbering is worth
template <class T> void BM_cpm_interaction_pass_unsorted(benchmark::State& state) { cpm_interaction_pass<T>(state, false); }
BENCHMARK_TEMPLATE(BM_cpm_interaction_pass, float);
BENCHMARK_TEMPLATE(BM_cpm_interaction_pass, double);
BENCHMARK_TEMPLATE(BM_cpm_interaction_pass_unsorted, double);

template <class T> void BM_leapfrog(benchmark::State& state) {
  set_threads(1);
  Specimen<T> sp;
  const auto nw = Newton<T>::make(T(0.4));
  for (std::size_t q = 0; q < sp.p.size(); ++q) sp.p.force[q] = Vec3<T>(T(1e-3), T(-2e-3), T(1e-2));
  for (auto _ : state) {
    leapfrog(sp.p, nw, T(1e-9));
    benchmark::DoNotOptimize(sp.p.position[0]);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(sp.p.size()));
}
BENCHMARK_TEMPLATE(BM_leapfrog, float);
BENCHMARK_TEMPLATE(BM_leapfrog, double);

template <class T> void BM_neighbour_search(benchmark::State& state) {
  set_threads(1);
  Specimen<T> sp;
  NeighbourSearch<T> search;
  for (auto _ : state) benchmark::DoNotOptimize(search.find(sp.p.position, sp.p.radius, T(1), T(1.5e-4)).size());
  state.SetItemsProcessed(state.iterations() * std::int64_t(sp.p.size()));
}
BENCHMARK_TEMPLATE(BM_neighbour_search, float);
BENCHMARK_TEMPLATE(BM_neighbour_search, double);
} // namespace
