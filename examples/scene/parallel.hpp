#pragma once
// OpenMP loops of the scene kit. Every parallel loop writes only to its own index and every
// sum over particles or bonds is done in a fixed order, so a run gives bit-identical results
// on 1 and on 2 threads (tested in tests/scene/determinism.cpp).
#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>

#if defined(_OPENMP)
#include <omp.h>
#endif
#if defined(__linux__)
#include <unistd.h>
#endif

namespace icefrac::scene {

/// Threads the kit's loops will use (1 without OpenMP).
inline int threads() noexcept {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

inline void set_threads(int n) noexcept {
#if defined(_OPENMP)
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

/// OpenMP's wait policy: the OMP_WAIT_POLICY environment variable, else "spin N" for a
/// GOMP_SPINCOUNT of N, else "" (libgomp's default).
inline std::string wait_policy() {
  if (const char* v = std::getenv("OMP_WAIT_POLICY")) return v;
  if (const char* n = std::getenv("GOMP_SPINCOUNT")) return std::string("spin ") + n;
  return "";
}

/// The spin count a driver waits with unless the user chose a policy: about a microsecond.
inline constexpr const char* short_spin = "1000";

/// A driver's first call: unless the user chose a wait policy (OMP_WAIT_POLICY or
/// GOMP_SPINCOUNT), runs the program again with GOMP_SPINCOUNT=1000. libgomp reads the policy
/// once, before main. By default a thread that reaches a barrier first spins for its partner
/// for about a millisecond: on a machine whose other jobs deschedule that partner, every barrier
/// then waits a time slice (2 threads 3x slower than 1 on the cylinder at load 4). Sleeping at
/// once (the passive policy) costs a wake-up at every barrier instead: the rubble's 0.3 s default
/// ran 2 threads slower than 1 on an idle machine. A short spin is as fast as passive when
/// loaded and as fast as spinning when idle (docs/performance.md "Where the step goes"). exec
/// keeps the process id, so signals and parents see one process; if exec fails the run goes on
/// with the default. Not under valgrind, whose tool would not follow the exec (the callgrind
/// recipes of docs/performance.md).
inline void short_waits_by_default([[maybe_unused]] char** argv) noexcept {
#if defined(_OPENMP) && defined(__linux__)
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  // under valgrind (its preload library) exec would leave the tool: profile the run as it is
  if (const char* pre = std::getenv("LD_PRELOAD"); pre && std::strstr(pre, "vgpreload")) return;
  if (setenv("GOMP_SPINCOUNT", short_spin, 1) != 0) return;
  execv("/proc/self/exe", argv);
#endif
}

/// Below this many items a loop runs serially: a parallel region costs more than it saves.
/// (A tunable for tests and benchmarks; set it before a run, not during one.)
inline std::ptrdiff_t parallel_threshold = 2048;

/// body(k) for k in [0, n): in parallel when n is large enough. body must write only to index k.
template <class Body> void parallel_for(std::ptrdiff_t n, Body&& body) {
#if defined(_OPENMP)
  if (n >= parallel_threshold) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t k = 0; k < n; ++k) body(k);
    return;
  }
#endif
  for (std::ptrdiff_t k = 0; k < n; ++k) body(k);
}

/// The largest f(k) over k in [0, n), NaNs left out, and T(0) when none is larger: what a serial
/// fold of std::max from T(0) gives, on any thread count (the maximum of numbers is exact, so
/// the order the threads' partial maxima meet in does not matter).
template <class T, class F> T parallel_max(std::ptrdiff_t n, F&& f) {
  T worst = T(0);
#if defined(_OPENMP)
  if (n >= parallel_threshold && threads() > 1) {
#pragma omp parallel
    {
      T mine = T(0);
#pragma omp for schedule(static) nowait
      for (std::ptrdiff_t k = 0; k < n; ++k) mine = std::max(mine, f(k));
#pragma omp critical(icefrac_scene_parallel_max)
      worst = std::max(worst, mine);
    }
    return worst;
  }
#endif
  for (std::ptrdiff_t k = 0; k < n; ++k) worst = std::max(worst, f(k));
  return worst;
}

/// One parallel region for several loops (a whole step): body() runs once on every thread of
/// the team, in parallel when n is large enough (else on this thread alone). Inside it,
/// team_for / team_blocks share their iterations among the team and end with a barrier; code
/// between them runs on every thread. One region a step instead of one a loop saves the fork
/// and join of each loop; the static schedule gives each thread the same share of every loop.
template <class Body> void parallel_region(std::ptrdiff_t n, Body&& body) {
#if defined(_OPENMP)
  if (n >= parallel_threshold && threads() > 1) {
#pragma omp parallel
    body();
    return;
  }
#else
  (void)n;
#endif
  body();
}

/// body(k) for k in [0, n), shared among the threads of the enclosing parallel_region (all of
/// them on this thread outside one); a barrier at the end. body must write only to index k.
template <class Body> void team_for(std::ptrdiff_t n, Body&& body) {
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
  for (std::ptrdiff_t k = 0; k < n; ++k) body(k);
}

/// team_for without the barrier at the end: for a region's last loop (the region's end is a
/// barrier), saving one barrier a region.
template <class Body> void team_for_nowait(std::ptrdiff_t n, Body&& body) {
#if defined(_OPENMP)
#pragma omp for schedule(static) nowait
#endif
  for (std::ptrdiff_t k = 0; k < n; ++k) body(k);
}

/// Every thread of the enclosing parallel_region waits here for the others (nothing outside one).
inline void team_barrier() noexcept {
#if defined(_OPENMP)
#pragma omp barrier
#endif
}

/// body(begin, end) over consecutive blocks [begin, end) of at most `block` indices covering
/// [0, n), the blocks shared as team_for shares its indices; body must write only to the indices
/// of its block. For loops whose iterations are long dependent chains: a block lets them run in
/// phases (all normals, then the rest) whose short iterations the processor overlaps.
template <class Body> void team_blocks(std::ptrdiff_t n, std::ptrdiff_t block, Body&& body) {
  const std::ptrdiff_t blocks = (n + block - 1) / block;
  team_for(blocks, [&](std::ptrdiff_t b) { body(b * block, b * block + block < n ? b * block + block : n); });
}

/// This thread's rank in the enclosing parallel_region (0 outside one).
inline int team_rank() noexcept {
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

} // namespace icefrac::scene
