#pragma once
// A hardening surface checked against its contract (concepts/material.hpp, HardeningSurface) in
// one call, in the style of check_yield_surface: check_hardening_surface(h, stress_scale, q_scale)
// returns a report any framework asserts on. At random internal variables q in [0, q_scale] and
// random stresses around the surface at q it checks
//   - the surface at q, at(q), against the YieldSurface contract (check_yield_surface, fewer samples);
//   - value_derivative(s, q) against central differences of at(q).value(s) in q, and for a
//     PrincipalHardeningSurface part_derivatives(p, q) against differences of each part
//     (the smooth part, then the planes) at the sorted principal stresses;
//   - that q moves the surface without turning the flow: the potential gradient at q and at
//     q + q_scale agree (the returns assume it);
//   - evolve(q, d): by_strain and by_internal against central differences of the increment, and
//     the increment isotropic in d (unchanged when d is rotated);
//   - finite outputs at q = 0 and at 100 q_scale.
// Steps and tolerances are check_yield_surface's: h = cbrt(eps) times the variable's size, a
// tolerance factor times eps^(2/3), kinks detected by differences at h and 2h that disagree.
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/testing/check_yield_surface.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace icefrac::testing {

/// Checks h against the HardeningSurface contract. stress_scale [Pa] > 0 a typical stress of the
/// surface, q_scale the size of each internal variable over a typical history (e.g. a few 1e-3
/// of equivalent plastic strain).
template <HardeningSurface H>
SurfaceReport check_hardening_surface(const H& h, typename H::scalar_type stress_scale,
                                      const InternalVariables<typename H::scalar_type, H::internal_count>& q_scale,
                                      SurfaceCheckOptions opt = {}) {
  using T = typename H::scalar_type;
  constexpr int N = H::internal_count;
  using Q = InternalVariables<T, N>;
  using Y = typename H::frozen_type;
  SurfaceReport report;
  detail::Checker<T> c(report, stress_scale, opt.tolerance);
  std::mt19937_64 gen(opt.seed);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  const T qs = std::max(T(q_scale.cwiseAbs().maxCoeff()), std::numeric_limits<T>::min());
  auto merge = [&](const SurfaceReport& r, const std::string& where) {
    report.checks += r.checks;
    report.skipped += r.skipped;
    report.failed += r.failed;
    for (const auto& f : r.failures) report.failures.push_back("at(q = " + where + "): " + f);
  };
  auto describe_q = [](const Q& q) {
    std::ostringstream o;
    o.precision(std::numeric_limits<T>::max_digits10);
    for (int j = 0; j < N; ++j) o << (j ? ", " : "") << q[j];
    return o.str();
  };

  const int q_samples = 4;
  for (int m = 0; m < q_samples; ++m) {
    Q q;
    for (int j = 0; j < N; ++j) q[j] = T(unit(gen)) * q_scale[j];
    const Y y = h.at(q);
    SurfaceCheckOptions sub = opt;
    sub.samples = std::max(opt.samples / q_samples, 10);
    sub.seed = opt.seed + std::uint64_t(m) + 1;
    merge(check_yield_surface(y, stress_scale, sub), describe_q(q));

    const T apex = yield_traits<Y>::apex_mean_stress(y);
    const T centre = std::abs(apex) < T(10) * stress_scale ? apex : T(0);
    for (int n = 0; n < sub.samples; ++n) {
      Vec3<T> p;
      for (int a = 0; a < 3; ++a) p[a] = centre + T(3) * stress_scale * T(u(gen)) - stress_scale;
      const Mat3<T> R = detail::random_rotation<T>(gen);
      const Sym6<T> s = from_principal<T>(p, R);
      const std::string at = detail::describe(s) + ", q = " + describe_q(q);
      const T S = c.size(s);

      // dF/dq against differences of F in q
      const Q dFdq = h.value_derivative(s, q);
      Eigen::Matrix<T, 1, N> fd;
      const T floor = S / qs;
      if (c.differences(q, [&](const Q& x) { return Eigen::Matrix<T, 1, 1>(h.at(x).value(s)); }, fd, qs, floor)) {
        for (int j = 0; j < N; ++j)
          c.near(dFdq[j], fd[j], std::max(T(std::abs(fd[j])), floor), "value_derivative against central differences in q", at, j);
      } else {
        c.skip();
      }

      // the parts' derivatives in principal space
      if constexpr (PrincipalHardeningSurface<H>) {
        constexpr int parts = icefrac::detail::part_count<Y>();
        const Vec3<T> ps = principal_values(s);
        auto part_values = [&](const Q& x) {
          const Y yx = h.at(x);
          Eigen::Matrix<T, parts, 1> f;
          int k = 0;
          if constexpr (Y::has_smooth_part) f[k++] = yield_traits<Y>::smooth_yield_value(yx, ps);
          for (int i = 0; i < Y::plane_count; ++i) {
            const auto pl = yield_traits<Y>::plane(yx, i);
            f[k++] = pl.normal.dot(ps) - pl.offset;
          }
          return f;
        };
        const auto dparts = h.part_derivatives(ps, q);
        Eigen::Matrix<T, parts, N> fdp;
        if (c.differences(q, part_values, fdp, qs, floor)) {
          for (int k = 0; k < parts * N; ++k)
            c.near(dparts(k), fdp(k), std::max(T(std::abs(fdp(k))), floor), "part_derivatives against central differences in q", at, k);
        } else {
          c.skip();
        }
      }

      // q does not turn the flow
      const Sym6<T> g0 = yield_traits<Y>::potential_gradient(y, s);
      const Y y1 = h.at(Q(q + q_scale));
      const Sym6<T> g1 = yield_traits<Y>::potential_gradient(y1, s);
      for (int k = 0; k < 6; ++k)
        c.near(g1[k], g0[k], std::max(T(1), T(g0.cwiseAbs().maxCoeff())), "potential gradient independent of q", at, k);

      // evolve: derivatives and isotropy, at a plastic strain increment of the surface's flow
      const Sym6<T> d = (T(1e-4) / std::max(T(g0.norm()), T(1e-30))) * g0 + T(1e-5) * from_principal<T>(Vec3<T>(T(u(gen)), T(u(gen)), T(u(gen))), R);
      const auto ev = h.evolve(q, d);
      const T ds = std::max(T(d.cwiseAbs().maxCoeff()), std::numeric_limits<T>::min());
      const T inc_floor = std::max(T(ev.increment.cwiseAbs().maxCoeff()), qs * T(1e-6));
      Eigen::Matrix<T, N, 6> fdd;
      if (c.differences(d, [&](const Sym6<T>& x) { return h.evolve(q, x).increment; }, fdd, ds, inc_floor / ds)) {
        for (int k = 0; k < N * 6; ++k)
          c.near(ev.by_strain(k), fdd(k), std::max(T(std::abs(fdd(k))), inc_floor / ds), "evolve().by_strain against central differences", at, k);
      } else {
        c.skip();
      }
      Eigen::Matrix<T, N, N> fdq;
      if (c.differences(q, [&](const Q& x) { return h.evolve(x, d).increment; }, fdq, qs, inc_floor / qs)) {
        for (int k = 0; k < N * N; ++k)
          c.near(ev.by_internal(k), fdq(k), std::max(T(std::abs(fdq(k))), inc_floor / qs), "evolve().by_internal against central differences", at, k);
      } else {
        c.skip();
      }
      const Mat3<T> R2 = detail::random_rotation<T>(gen);
      const Q turned = h.evolve(q, detail::rotate(d, R2)).increment;
      for (int j = 0; j < N; ++j) c.near(turned[j], ev.increment[j], inc_floor, "evolve() isotropic in the plastic strain", at, j);
    }
  }

  // finite at the ends of the internal variables' range
  for (const T f : {T(0), T(100)}) {
    const Q q = f * q_scale;
    const Sym6<T> s = from_principal<T>(Vec3<T>(stress_scale, T(0), -stress_scale), Mat3<T>::Identity());
    const T F = h.at(q).value(s);
    const Q dq = h.value_derivative(s, q);
    const auto ev = h.evolve(q, Sym6<T>::Constant(T(1e-4)));
    c.require(std::isfinite(F) && dq.allFinite() && ev.increment.allFinite() && ev.by_strain.allFinite() &&
                  ev.by_internal.allFinite(),
              "finite value, derivatives and evolution", "q = " + describe_q(q));
  }
  return report;
}

} // namespace icefrac::testing
