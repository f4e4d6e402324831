// Instruction counts and one-run time ratios of the material-point updates, outside
// Google Benchmark so that callgrind sees one loop per variant and nothing else:
//   cmake --build build/release --target icefrac-points-profile   (points_profile below is that binary)
//   bench/points_profile.sh build/release/bench/icefrac-points-profile    (callgrind: instructions per point of each variant)
//     (eigen_floor: the trial, the cone check, principal() and the rebuild alone, the sharp update's floor)
//   bench/points_profile.sh build/release/bench/icefrac-points-profile stage0 stage6 stage1 stage2 stage3 stage4 stage5
//     (the sharp update in stages, run_stage below; rstage<k>: the rounded one)
//   taskset -c 1 ./points_profile time             (ns per point and the ratio to computeDirect, one run)
//   ./points_profile hist                           (Newton iterations of the rounded return per plastic point)
// The batch is bench_material.cpp's (mc_batch, 1024 points: 40 % elastic, 30 % plastic, 30 % corners),
// the materials are its sharp and rounded Mohr-Coulomb with the cap, Perzyna, dt = 1 ms.
#include "mc_batch.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>

using namespace icefrac;
using T = double;

namespace {
volatile double sink;

template <class M> __attribute__((noinline)) void run_material(const M& mat, const bench::McBatch<T>& b, bool tangent) {
  double acc = 0;
  for (size_t i = 0; i < b.stress.size(); ++i) {
    MaterialState<T> s;
    s.stress = b.stress[i];
    if (tangent) {
      const auto r = mat.update_with_tangent(s, b.increment[i], T(1e-3));
      acc += r.tangent(0, 0) + r.state.stress[0];
    } else {
      acc += mat.update(s, b.increment[i], T(1e-3)).state.stress[0];
    }
  }
  sink = acc;
}

/// The floor of a sharp update that keeps the trial eigenvectors: the trial stress, the cone
/// check, the eigen-solve with directions and the rebuild, no return (what the sharp update
/// cannot avoid at its plastic points).
template <class Y, class E> __attribute__((noinline)) void run_eigen_floor(const Y& y, const E& el, const bench::McBatch<T>& b) {
  double acc = 0;
  for (size_t i = 0; i < b.stress.size(); ++i) {
    const Sym6<T> trial = b.stress[i] + el.stress_increment(b.increment[i]);
    if (yield_traits<Y>::upper_bound(y, trial) <= T(0)) {
      acc += trial[0];
      continue;
    }
    const auto pr = principal(trial);
    acc += from_principal<T>(pr.values, pr.directions)[0];
  }
  sink = acc;
}

/// The sharp (or rounded) update in stages, each variant `stage<k>` one stage more than the one
/// before it, so that callgrind's difference of two is what that stage costs per batch point:
///   0 the trial stress and the cone check (ImplicitReturn's first elastic exit)
///   6 0 plus principal_values (no directions) and the yield check at them
///   1 0 plus principal() with directions and the yield check (the second elastic exit)
///   2 1 plus the return in principal space (the region tests and the closed-form solves)
///   3 2 plus the rebuild from_principal, the plastic strain and the dissipation (the update
///     without Material's input and output checks)
///   4 2 with Q, d sigma_p / d sigma_tr_p (the return that the tangent needs)
///   5 4 plus the rebuild and the spectral tangent P Cp P^T (the update with tangent, unchecked)
template <int stage, class Y, class I, class E>
__attribute__((noinline)) void run_stage(const Y& y, const I& inel, const E& el, const bench::McBatch<T>& b) {
  using traits = yield_traits<Y>;
  const Mat3<T> De = detail::principal_stiffness(el.bulk(), el.shear());
  const T eta = inel.eta(T(1e-3));
  double acc = 0;
  for (size_t i = 0; i < b.stress.size(); ++i) {
    const Sym6<T> trial = b.stress[i] + el.stress_increment(b.increment[i]);
    if (traits::upper_bound(y, trial) <= T(0)) {
      acc += trial[0];
      continue;
    }
    if constexpr (stage == 0) {
      acc += trial[1];
    } else if constexpr (stage == 6) {
      const Vec3<T> v = principal_values(trial);
      acc += traits::max_over_parts(y, v) <= T(0) ? trial[0] : v[0];
    } else {
      const auto pr = principal(trial);
      if (traits::max_over_parts(y, pr.values) <= T(0)) {
        acc += trial[0];
        continue;
      }
      if constexpr (stage == 1) {
        acc += pr.values[0] + pr.directions(0, 0);
      } else {
        const auto ret = detail::frozen_return(y, inel, pr.values, De, eta, stage >= 4);
        if constexpr (stage == 2) acc += ret.stress[0];
        else if constexpr (stage == 4) acc += ret.stress[0] + ret.Q(0, 0);
        else {
          const Sym6<T> sig = from_principal<T>(ret.stress, pr.directions);
          const Sym6<T> dep = el.strain_rate(trial - sig);
          acc += sig[0] + std::sqrt(T(2) / T(3) * dep.squaredNorm()) + sig.dot(dep);
          if constexpr (stage == 5) {
            Mat6<T> C;
            detail::spectral_tangent(ret.stress, pr.values, pr.directions, ret.Q, De, el.shear(), C);
            acc += C(0, 0);
          }
        }
      }
    }
  }
  sink = acc;
}

__attribute__((noinline)) void run_compute_direct(const bench::McBatch<T>& b) {
  double acc = 0;
  for (size_t i = 0; i < b.stress.size(); ++i) {
    Eigen::SelfAdjointEigenSolver<Mat3<T>> es;
    es.computeDirect(to_matrix(b.stress[i]));
    acc += es.eigenvalues()[0] + es.eigenvectors()(0, 0);
  }
  sink = acc;
}
} // namespace

int main(int argc, char** argv) {
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const auto sharp = WithTensionCutoff(MohrCoulomb<T>(T(0.5e6), deg(T(30))), T(0.6e6));
  const auto rounded =
      WithTensionCutoff(MohrCoulomb<T, AbboSloan>(T(0.5e6), deg(T(30)), Rounding<T>{deg(T(25)), T(0.05e6)}), T(0.6e6));
  const Material ms(el, Perzyna(sharp, T(1e-7)));
  const Material mr(el, Perzyna(rounded, T(1e-7)));
  const auto b = bench::mc_batch<T>(1024);
  const char* what = argc > 1 ? argv[1] : "";
  auto variant = [&](const char* v) {
    if (!std::strcmp(v, "eigen")) run_compute_direct(b);
    else if (!std::strcmp(v, "eigen_floor")) run_eigen_floor(sharp, el, b);
    else if (!std::strcmp(v, "sharp")) run_material(ms, b, false);
    else if (!std::strcmp(v, "sharp_tangent")) run_material(ms, b, true);
    else if (!std::strcmp(v, "rounded")) run_material(mr, b, false);
    else if (!std::strcmp(v, "rounded_tangent")) run_material(mr, b, true);
    else if (!std::strncmp(v, "stage", 5) || !std::strncmp(v, "rstage", 6)) {
      const bool r = v[0] == 'r';
      const int k = v[r ? 6 : 5] - '0';
      auto go = [&](const auto& y) {
        const auto inel = Perzyna(y, T(1e-7));
        switch (k) {
        case 0: run_stage<0>(y, inel, el, b); break;
        case 1: run_stage<1>(y, inel, el, b); break;
        case 2: run_stage<2>(y, inel, el, b); break;
        case 3: run_stage<3>(y, inel, el, b); break;
        case 4: run_stage<4>(y, inel, el, b); break;
        case 5: run_stage<5>(y, inel, el, b); break;
        case 6: run_stage<6>(y, inel, el, b); break;
        default: return false;
        }
        return true;
      };
      return r ? go(rounded) : go(sharp);
    } else return false;
    return true;
  };
  if (variant(what)) return 0;
  if (!std::strcmp(what, "time")) {
    const char* names[] = {"eigen", "eigen_floor", "sharp", "sharp_tangent", "rounded", "rounded_tangent",
                           "stage0", "stage6", "stage1", "stage2", "stage3", "stage4", "stage5"};
    constexpr int n = sizeof(names) / sizeof(names[0]);
    double best[n];
    std::fill(best, best + n, 1e30);
    for (int rep = 0; rep < 30; ++rep) // interleaved, best of 30: the machine's load cancels in the ratios
      for (int v = 0; v < n; ++v) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < 20; ++k) variant(names[v]);
        const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / (20.0 * 1024);
        best[v] = std::min(best[v], ns);
      }
    for (int v = 0; v < n; ++v) std::printf("%-16s %8.1f ns  %5.2fx computeDirect\n", names[v], best[v], best[v] / best[0]);
    return 0;
  }
  if (!std::strcmp(what, "hist")) {
    int h[64] = {0};
    for (size_t i = 0; i < b.stress.size(); ++i) {
      MaterialState<T> s;
      s.stress = b.stress[i];
      const auto r = mr.update(s, b.increment[i], T(1e-3));
      if (r.plastic) ++h[std::min(63, r.work.newton_iterations)];
    }
    std::printf("Newton iterations (counted per residual evaluation checked, all active sets): points\n");
    for (int i = 0; i < 64; ++i)
      if (h[i]) std::printf("%d: %d\n", i, h[i]);
    return 0;
  }
  std::fprintf(stderr, "usage: %s eigen|eigen_floor|sharp|sharp_tangent|rounded|rounded_tangent|stage<k>|rstage<k>|time|hist\n", argv[0]);
  return 2;
}
