#pragma once
// A yield surface checked against its own contract (concepts/material.hpp) in one call, with no
// test framework: check_yield_surface(y, stress_scale) returns a report whose failures any
// framework can assert on (REQUIRE(r.ok()), with r.text() as the message).
//
// At random stresses around the surface (principal values spread over a few stress_scale,
// turned by random rotations) it checks
//   - value, value_gradient and value_gradient_hessian agree on F;
//   - the gradient and the Hessian against central differences of F and of the gradient, and
//     the potential's Hessian against differences of potential_gradient (step h = cbrt(eps) S,
//     S the stress size, at h and 2h; tolerance ~ eps^(2/3), the rounding error at that step);
//   - the Hessian is symmetric, upper_bound >= F;
//   - for a PrincipalYieldSurface: F = principal_value = max(smooth part, planes) at the sorted
//     principal values, the Mandel gradient is the principal one turned to the eigenvectors
//     (sum_a dF/dsigma_a n_a (x) n_a, likewise for the potential), and the smooth part's own
//     derivatives against central differences in principal space;
//   - rotation invariance: F(R s R^T) = F(s) and dF(R s R^T) = R dF(s) R^T;
//   - the apex: F = 0 at apex_mean_stress (times the unit tensor), < 0 below it, > 0 above;
//   - finite value, gradient and Hessian at extreme stresses (zero, tiny, huge for the scalar type).
// A point where F has a kink within the step (an edge of a sharp surface, the cap) is detected
// by differences at h and 2h that disagree, and skipped; the report counts those.
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/testing/check_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace icefrac::testing {

/// What check_yield_surface found (the report every checker of testing/ returns).
using SurfaceReport = CheckReport;

struct SurfaceCheckOptions {
  int samples = 200;       ///< random stresses
  std::uint64_t seed = 1;  ///< of the generator: a run is reproducible
  double tolerance = 64;   ///< the tolerance is this times eps^(2/3) (relative)
};

/// Checks y against the YieldSurface contract (and the PrincipalYieldSurface one where y models
/// it). stress_scale [Pa] > 0 is a typical stress of the surface (its cohesion, its strength):
/// the samples spread over a few of it around the origin and the apex.
template <YieldSurface Y>
SurfaceReport check_yield_surface(const Y& y, typename Y::scalar_type stress_scale, SurfaceCheckOptions opt = {}) {
  using T = typename Y::scalar_type;
  using traits = yield_traits<Y>;
  using Mat63 = Eigen::Matrix<T, 6, 3>;
  SurfaceReport report;
  detail::Checker<T> c(report, stress_scale, opt.tolerance);
  std::mt19937_64 gen(opt.seed);
  std::uniform_real_distribution<double> u(-1, 1);

  // centre the samples on the apex when there is one within reach, else on the origin
  const T apex = traits::apex_mean_stress(y);
  const T centre = std::abs(apex) < T(10) * stress_scale ? apex : T(0);

  for (int n = 0; n < opt.samples; ++n) {
    Vec3<T> p;
    for (int a = 0; a < 3; ++a) p[a] = centre + T(3) * stress_scale * T(u(gen)) - stress_scale;
    const Mat3<T> R = detail::random_rotation<T>(gen);
    const Sym6<T> s = from_principal<T>(p, R);
    const std::string at = detail::describe(s);
    const T S = c.size(s);

    // one F, three ways
    const T F = y.value(s);
    const auto vg = y.value_gradient(s);
    const auto vgh = y.value_gradient_hessian(s);
    c.near(vg.value, F, S, "value_gradient().value against value()", at);
    c.near(vgh.value, F, S, "value_gradient_hessian().value against value()", at);
    const T gmax = std::max(T(1), T(vg.gradient.cwiseAbs().maxCoeff()));
    for (int k = 0; k < 6; ++k)
      c.near(vgh.gradient[k], vg.gradient[k], gmax, "value_gradient_hessian().gradient against value_gradient()", at, k);
    c.near(std::max(traits::upper_bound(y, s), F), traits::upper_bound(y, s), S, "upper_bound() below value()", at);

    // the derivatives against central differences
    Eigen::Matrix<T, 1, 6> dF;
    if (c.differences(s, [&](const Sym6<T>& x) { return Eigen::Matrix<T, 1, 1>(y.value(x)); }, dF, S, T(1))) {
      for (int k = 0; k < 6; ++k) c.near(vg.gradient[k], dF[k], gmax, "gradient against central differences of value()", at, k);
    } else {
      c.skip();
    }
    const T Hmax = std::max(T(vgh.hessian.cwiseAbs().maxCoeff()), T(1) / S);
    Mat6<T> dG;
    if (c.differences(s, [&](const Sym6<T>& x) { return y.value_gradient(x).gradient; }, dG, S, T(1) / S)) {
      for (int k = 0; k < 36; ++k) c.near(vgh.hessian(k), dG(k), Hmax, "Hessian against central differences of the gradient", at, k);
    } else {
      c.skip();
    }
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < i; ++j) c.near(vgh.hessian(i, j), vgh.hessian(j, i), Hmax, "Hessian not symmetric", at, 6 * j + i);
    if constexpr (traits::has_potential) {
      const auto pg = traits::potential_gradient(y, s);
      const auto pgh = traits::potential_gradient_hessian(y, s);
      const T pmax = std::max(T(1), T(pg.cwiseAbs().maxCoeff()));
      for (int k = 0; k < 6; ++k)
        c.near(pgh.gradient[k], pg[k], pmax, "potential_gradient_hessian().gradient against potential_gradient()", at, k);
      const T PHmax = std::max(T(pgh.hessian.cwiseAbs().maxCoeff()), T(1) / S);
      Mat6<T> dP;
      if (c.differences(s, [&](const Sym6<T>& x) { return traits::potential_gradient(y, x); }, dP, S, T(1) / S)) {
        for (int k = 0; k < 36; ++k)
          c.near(pgh.hessian(k), dP(k), PHmax, "potential Hessian against central differences of potential_gradient()", at, k);
      } else {
        c.skip();
      }
    }

    // rotation invariance
    {
      const Mat3<T> Q = detail::random_rotation<T>(gen);
      const Sym6<T> sq = detail::rotate(s, Q);
      c.near(y.value(sq), F, S, "value() not invariant under a rotation", at);
      const Sym6<T> gq = y.value_gradient(sq).gradient, want = detail::rotate<T>(vg.gradient, Q);
      for (int k = 0; k < 6; ++k) c.near(gq[k], want[k], gmax, "gradient does not turn with the stress", at, k);
    }

    // the principal form
    if constexpr (PrincipalYieldSurface<Y>) {
      const auto pr = principal(s);
      const Vec3<T>& sp = pr.values;
      c.near(traits::principal_value(y, sp), F, S, "principal_value() against value()", at);
      c.near(traits::max_over_parts(y, sp), F, S, "max(smooth part, planes) at the principal values against value()", at);
      // which part is F, and by how much it leads the next
      T best = -std::numeric_limits<T>::infinity(), second = best;
      Vec3<T> normal = Vec3<T>::Zero(), flow = normal;
      auto consider = [&](T f, const Vec3<T>& nrm, const Vec3<T>& flw) {
        if (f > best) {
          second = best;
          best = f;
          normal = nrm;
          flow = flw;
        } else {
          second = std::max(second, f);
        }
      };
      if constexpr (Y::has_smooth_part) {
        const auto sm = y.smooth_yield(sp);
        consider(sm.value, sm.gradient, traits::smooth_potential(y, sp).gradient);
        c.near(traits::smooth_yield_value(y, sp), sm.value, S, "smooth_yield_value() against smooth_yield().value", at);
        Eigen::Matrix<T, 1, 3> dS;
        const T smax = std::max(T(1), T(sm.gradient.cwiseAbs().maxCoeff()));
        if (c.differences(sp, [&](const Vec3<T>& x) { return Eigen::Matrix<T, 1, 1>(traits::smooth_yield_value(y, x)); }, dS, S, T(1))) {
          for (int k = 0; k < 3; ++k) c.near(sm.gradient[k], dS[k], smax, "smooth_yield() gradient against central differences", at, k);
        } else {
          c.skip();
        }
        Mat3<T> dSG;
        const T shmax = std::max(T(sm.hessian.cwiseAbs().maxCoeff()), T(1) / S);
        if (c.differences(sp, [&](const Vec3<T>& x) { return y.smooth_yield(x).gradient; }, dSG, S, T(1) / S)) {
          for (int k = 0; k < 9; ++k) c.near(sm.hessian(k), dSG(k), shmax, "smooth_yield() Hessian against central differences", at, k);
        } else {
          c.skip();
        }
      }
      for (int i = 0; i < Y::plane_count; ++i) {
        const auto pl = traits::plane(y, i);
        consider(pl.normal.dot(sp) - pl.offset, pl.normal, pl.flow);
      }
      // the Mandel gradient from the principal one, where F's part and the eigenvectors are clear
      const T gap = std::min(sp[0] - sp[1], sp[1] - sp[2]);
      if (best - second > T(1e-3) * S && gap > T(1e-3) * S) {
        Mat63 N;
        for (int a = 0; a < 3; ++a) N.col(a) = mandel_dyad<T>(pr.directions.col(a));
        const Sym6<T> g = N * normal, gp = N * flow;
        for (int k = 0; k < 6; ++k) c.near(vg.gradient[k], g[k], gmax, "gradient against the principal one turned to the eigenvectors", at, k);
        const Sym6<T> pg = traits::potential_gradient(y, s);
        const T pmax = std::max(T(1), T(pg.cwiseAbs().maxCoeff()));
        for (int k = 0; k < 6; ++k)
          c.near(pg[k], gp[k], pmax, "potential_gradient against the principal flow turned to the eigenvectors", at, k);
      } else {
        c.skip();
      }
    }
  }

  // the apex: F changes sign there along the hydrostatic axis
  if (std::isfinite(apex)) {
    const Sym6<T> one = identity2<T>();
    const T S = std::max(stress_scale, std::abs(apex));
    const std::string at = detail::describe<T>(apex * one);
    c.near(y.value(apex * one), T(0), S, "value() at apex_mean_stress", at);
    c.require(y.value((apex - stress_scale) * one) < T(0), "value() not negative below apex_mean_stress", at);
    c.require(y.value((apex + stress_scale) * one) > T(0), "value() not positive above apex_mean_stress", at);
  }

  // finite everywhere the scalar type reaches: zero, tiny and huge stresses of every kind
  {
    const T huge = std::cbrt(std::numeric_limits<T>::max()) / T(16);
    const T tiny = std::cbrt(std::numeric_limits<T>::min()) * T(16);
    std::vector<Sym6<T>> shapes;
    shapes.push_back(identity2<T>());                                    // hydrostatic
    shapes.push_back((Sym6<T>() << 1, 0, 0, 0, 0, 0).finished());        // uniaxial
    shapes.push_back((Sym6<T>() << 1, -1, 0, 0, 0, 0).finished());       // pure shear
    shapes.push_back((Sym6<T>() << 0, 0, 0, 0, 0, 1).finished());        // shear off the axes
    shapes.push_back((Sym6<T>() << 1, 1, -2, 0, 0, 0).finished());       // triaxial
    for (int k = 0; k < 4; ++k) {
      Sym6<T> r;
      for (int i = 0; i < 6; ++i) r[i] = T(u(gen));
      shapes.push_back(r);
    }
    std::vector<Sym6<T>> points{Sym6<T>::Zero()};
    for (const auto& sh : shapes)
      for (const T m : {huge, -huge, tiny, -tiny, stress_scale * T(1e6), -stress_scale * T(1e6)}) points.push_back(m * sh);
    for (const auto& s : points) {
      const auto vgh = y.value_gradient_hessian(s);
      const std::string at = detail::describe(s);
      c.require(std::isfinite(y.value(s)), "value() not finite", at);
      c.require(all_finite(y.value_gradient(s).gradient), "gradient not finite", at);
      c.require(std::isfinite(vgh.value) && all_finite(vgh.gradient) && all_finite(vgh.hessian), "value_gradient_hessian() not finite", at);
    }
  }
  return report;
}

} // namespace icefrac::testing
