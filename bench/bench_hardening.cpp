// What hardening costs: the rate-independent sharp Mohr-Coulomb return on the mixed batch of
// mc_batch.hpp, perfectly plastic against SofteningMohrCoulomb with a linear, exponential and
// tabulated cohesion (the same c at kappa = 0, each point at its own kappa), with and without
// the tangent. The difference is the Newton on kappa around the return (one to three returns a
// plastic point) and the sensitivity solve.
#include "batch.hpp"
#include "mc_batch.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/softening_mohr_coulomb.hpp>

#include <benchmark/benchmark.h>

#include <vector>

using namespace icefrac;

namespace {
template <class T> IsotropicElastic<T> ice() { return IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3)); }
template <class T> constexpr T c0 = T(0.5e6);

template <class M, class T> void run(benchmark::State& state, const M& mat, bool tangent) {
  const auto b = bench::mc_batch<T>(bench::batch_size);
  std::vector<typename M::State> states(b.stress.size());
  for (size_t i = 0; i < states.size(); ++i) {
    states[i].stress = b.stress[i];
    if constexpr (M::internal_count > 0) states[i].internal[0] = T(2e-3) * T(i % 7) / T(7); // softened by 0..2e-3
  }
  for (auto _ : state) {
    for (size_t i = 0; i < states.size(); ++i) {
      if (tangent) {
        const auto r = mat.update_with_tangent(states[i], b.increment[i], T(1));
        benchmark::DoNotOptimize(r.tangent.data());
        benchmark::DoNotOptimize(r.state.stress.data());
      } else {
        const auto r = mat.update(states[i], b.increment[i], T(1));
        benchmark::DoNotOptimize(r.state.stress.data());
      }
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * int64_t(states.size()));
}
} // namespace

template <class T> static void BM_hardening_none(benchmark::State& state) {
  run<decltype(Material(ice<T>(), RateIndependent(MohrCoulomb<T>(c0<T>, deg(T(30)))))), T>(
      state, Material(ice<T>(), RateIndependent(MohrCoulomb<T>(c0<T>, deg(T(30))))), state.range(0) != 0);
}
BENCHMARK_TEMPLATE(BM_hardening_none, float)->Arg(0)->Arg(1)->ArgName("tangent");
BENCHMARK_TEMPLATE(BM_hardening_none, double)->Arg(0)->Arg(1)->ArgName("tangent");

template <class T, class Curve> static void hardening(benchmark::State& state, Curve curve) {
  const Material mat(ice<T>(), RateIndependent(SofteningMohrCoulomb<T, Curve>(curve, deg(T(30)))));
  run<decltype(mat), T>(state, mat, state.range(0) != 0);
}
template <class T> static void BM_hardening_linear(benchmark::State& state) {
  hardening<T>(state, LinearHardening<T>(c0<T>, T(-5e7), T(0.1e6)));
}
template <class T> static void BM_hardening_exponential(benchmark::State& state) {
  hardening<T>(state, ExponentialHardening<T>(c0<T>, T(0.15e6), T(2e-3)));
}
template <class T> static void BM_hardening_tabulated(benchmark::State& state) {
  hardening<T>(state, TabulatedHardening<T>{{T(0), c0<T>}, {T(1e-3), T(0.6e6)}, {T(3e-3), T(0.25e6)}, {T(6e-3), T(0.15e6)}});
}
BENCHMARK_TEMPLATE(BM_hardening_linear, float)->Arg(0)->Arg(1)->ArgName("tangent");
BENCHMARK_TEMPLATE(BM_hardening_linear, double)->Arg(0)->Arg(1)->ArgName("tangent");
BENCHMARK_TEMPLATE(BM_hardening_exponential, double)->Arg(0)->Arg(1)->ArgName("tangent");
BENCHMARK_TEMPLATE(BM_hardening_tabulated, double)->Arg(0)->Arg(1)->ArgName("tangent");
