// Instruction counts and one-run time ratios of update_batch against the scalar loop over the
// same points (issue 15 item 3), outside Google Benchmark so that callgrind sees one loop per
// variant and nothing else:
//   cmake --build build/release --target icefrac-batch-profile
//   bench/batch_profile.sh build/release/bench/icefrac-batch-profile   (callgrind: instructions per point)
//   taskset -c 1 build/release/bench/icefrac-batch-profile time        (ns per point, interleaved, one run)
// The batch is bench_batch.cpp's: the mixed batch of mc_batch (1024 points: 40 % elastic, 30 %
// plastic, 30 % corners), sharp Mohr-Coulomb with the cap, Perzyna gamma = 1e-7 /(Pa s), dt = 1 ms.
#include "mc_batch.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material/batch.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace icefrac;

namespace {
volatile double sink;

template <class T> auto profile_material() {
  return Material(IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3)),
                  Perzyna(WithTensionCutoff(MohrCoulomb<T>(T(0.5e6), deg(T(30))), T(0.6e6)), T(1e-7)));
}

/// The same points as AoS states (the scalar loop's input) and as SoA arrays (update_batch's).
template <class T> struct Points {
  bench::McBatch<T> b = bench::mc_batch<T>(1024);
  std::size_t n = b.stress.size();
  std::vector<MaterialState<T>> states;
  std::vector<T> stress, plastic, eq, de, out_stress, tangent;
  std::vector<Status> status;
  Points() : states(n), stress(6 * n), plastic(6 * n), eq(n), de(6 * n), out_stress(6 * n), tangent(36 * n), status(n) {
    for (std::size_t i = 0; i < n; ++i) {
      states[i].stress = b.stress[i];
      for (int k = 0; k < 6; ++k) {
        stress[std::size_t(k) * n + i] = b.stress[i][k];
        de[std::size_t(k) * n + i] = b.increment[i][k];
      }
    }
  }
};

template <class T, class M> __attribute__((noinline)) void run_scalar(const M& mat, const Points<T>& p, bool tangent) {
  double acc = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    if (tangent) {
      const auto r = mat.update_with_tangent(p.states[i], p.b.increment[i], T(1e-3));
      acc += double(r.tangent(0, 0) + r.state.stress[0]);
    } else {
      acc += double(mat.update(p.states[i], p.b.increment[i], T(1e-3)).state.stress[0]);
    }
  }
  sink = acc;
}

/// As bench_batch.cpp's SoABatch::run: fresh stresses out, the plastic strain in place.
template <class T, class M> __attribute__((noinline)) void run_batch(const M& mat, Points<T>& p, bool tangent) {
  StateArrays<T> in, out;
  IncrementArrays<T> inc;
  for (int k = 0; k < 6; ++k) {
    in.stress[k] = p.stress.data() + std::size_t(k) * p.n;
    in.plastic_strain[k] = out.plastic_strain[k] = p.plastic.data() + std::size_t(k) * p.n;
    out.stress[k] = p.out_stress.data() + std::size_t(k) * p.n;
    inc.strain[k] = p.de.data() + std::size_t(k) * p.n;
  }
  in.equivalent_plastic_strain = out.equivalent_plastic_strain = p.eq.data();
  inc.dt_all = T(1e-3);
  update_batch(mat, p.n, in, inc, out, ResultArrays<T>{p.status.data(), nullptr, nullptr, nullptr, tangent ? p.tangent.data() : nullptr});
  sink = double(p.out_stress[0]);
}

template <class T> struct Runner {
  decltype(profile_material<T>()) mat = profile_material<T>();
  Points<T> p;
  bool run(const std::string& v, const std::string& suffix) {
    if (v == "scalar_" + suffix) run_scalar(mat, p, false);
    else if (v == "scalar_tangent_" + suffix) run_scalar(mat, p, true);
    else if (v == "batch_" + suffix) run_batch(mat, p, false);
    else if (v == "batch_tangent_" + suffix) run_batch(mat, p, true);
    else return false;
    return true;
  }
};
} // namespace

int main(int argc, char** argv) {
  Runner<float> rf;
  Runner<double> rd;
  const std::string what = argc > 1 ? argv[1] : "";
  auto variant = [&](const std::string& v) { return rf.run(v, "float") || rd.run(v, "double"); };
  if (variant(what)) return 0;
  if (what == "time") {
    const char* names[] = {"scalar_float", "batch_float", "scalar_double", "batch_double",
                           "scalar_tangent_float", "batch_tangent_float", "scalar_tangent_double", "batch_tangent_double"};
    constexpr int nv = 8;
    double best[nv];
    std::fill_n(best, nv, 1e30);
    for (int rep = 0; rep < 30; ++rep) // interleaved, best of 30: the machine's load cancels in the ratios
      for (int v = 0; v < nv; ++v) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < 20; ++k) variant(names[v]);
        const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / (20.0 * 1024);
        best[v] = std::min(best[v], ns);
      }
    for (int v = 0; v < nv; v += 2)
      std::printf("%-22s %7.1f ns  %-22s %7.1f ns  batch/scalar %.2f\n", names[v], best[v], names[v + 1], best[v + 1], best[v + 1] / best[v]);
    std::printf("double/float: scalar %.2f, batch %.2f; with tangent: scalar %.2f, batch %.2f\n", best[2] / best[0], best[3] / best[1],
                best[6] / best[4], best[7] / best[5]);
    return 0;
  }
  std::fprintf(stderr, "usage: %s scalar|batch[_tangent]_float|_double, or time\n", argv[0]);
  return 2;
}
