#pragma once
// An elastic law checked against its own contract (ElasticLaw, concepts/material.hpp) in one
// call, with no test framework: check_elastic_law(e) returns a report (testing/check_report.hpp)
// whose failures any framework can assert on (REQUIRE(r.ok()), with r.text() as the message).
//
// At random strains (entries up to strain_scale) and random stresses (up to the stresses D gives
// them) it checks
//   - stress_increment(x) = stiffness() x;
//   - strain_rate is its inverse (the compliance): strain_rate(stress_increment(x)) = x, and
//     stress_increment(strain_rate(s)) = s;
//   - stiffness() is symmetric and positive definite, bulk() and shear() are positive;
//   - isotropy as the principal-space return and the batch predictor assume it:
//     stiffness() = (K - 2G/3) 1 (x) 1 + 2G I with K = bulk(), G = shear(), and
//     stress_increment, strain_rate and energy_density turn with a random rotation;
//   - energy_density(s) = s : D^-1 : s / 2, D^-1 s from a Cholesky solve of stiffness() (not
//     from strain_rate), and its gradient against central differences is strain_rate(s);
//   - zero in, zero out, and finite output at tiny and huge inputs of the scalar type.
// Tolerances: a product with D or a solve with it rounds to a few eps cond(D) relative, cond(D)
// from the extreme eigenvalues of stiffness(); a central difference at h = cbrt(eps) S of a quadratic
// (the energy) has no truncation error and rounds to eps^(2/3) relative.
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/testing/check_report.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace icefrac::testing {

struct ElasticCheckOptions {
  int samples = 50;           ///< random strains and stresses
  std::uint64_t seed = 1;     ///< of the generator: a run is reproducible
  double tolerance = 64;      ///< the tolerances are this times eps cond(D) and eps^(2/3) (relative)
  double strain_scale = 1e-3; ///< [-] largest entry of a random strain (the law is linear: any size)
  bool isotropic = true;      ///< false: skip the isotropic form and rotation invariance (a law no
                              ///< principal-space return or batch predictor will see)
};

/// Checks e against the ElasticLaw contract.
template <ElasticLaw E> CheckReport check_elastic_law(const E& e, ElasticCheckOptions opt = {}) {
  using T = typename E::scalar_type;
  constexpr T eps = std::numeric_limits<T>::epsilon();
  CheckReport report;
  std::mt19937_64 gen(opt.seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto random6 = [&](T scale) {
    Sym6<T> x;
    for (int i = 0; i < 6; ++i) x[i] = scale * T(u(gen));
    return x;
  };

  // the stiffness on its own: symmetric, positive definite (a Cholesky factor), and how well
  // conditioned: its extreme eigenvalues by power and inverse iteration, whose Rayleigh quotients
  // err by the square of the vector's error (an eigen-solver would cost seconds of compile time)
  const Mat6<T> D = e.stiffness();
  const Eigen::LLT<Mat6<T>> llt(D);
  const bool pd = all_finite(D) && llt.info() == Eigen::Success;
  T lmin = T(1), lmax = T(1);
  if (pd) {
    Sym6<T> v = random6(T(1)), w = v; // a random start has a part along every eigenvector
    for (int it = 0; it < 64; ++it) {
      v = (D * v).normalized();
      w = llt.solve(w).normalized();
    }
    lmax = v.dot(D * v);
    lmin = w.dot(D * w);
  }
  const T cond = pd && lmin > T(0) ? lmax / lmin : T(1); // where D is not usable, its failures are reported below
  const T lin = T(opt.tolerance) * eps * cond;
  const T stress_scale = pd ? lmax * T(opt.strain_scale) : T(1);
  detail::Checker<T> c(report, stress_scale, opt.tolerance);
  const std::string at_D = "stiffness()";
  c.require(pd, "stiffness() not positive definite (no Cholesky factor) or not finite", at_D);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < i; ++j) c.within(D(i, j), D(j, i), lin * lmax, "stiffness() not symmetric", at_D, 6 * j + i);
  const T K = T(e.bulk()), G = T(e.shear());
  c.require(std::isfinite(K) && K > T(0), "bulk() not positive and finite", at_D);
  c.require(std::isfinite(G) && G > T(0), "shear() not positive and finite", at_D);
  if (opt.isotropic) {
    const Sym6<T> one = identity2<T>();
    const Mat6<T> iso = (K - T(2) * G / T(3)) * one * one.transpose() + (T(2) * G) * Mat6<T>::Identity();
    for (int k = 0; k < 36; ++k)
      c.within(D(k), iso(k), lin * std::max(lmax, T(iso.cwiseAbs().maxCoeff())),
               "stiffness() against (K - 2G/3) 1 (x) 1 + 2G I of bulk() and shear()", at_D, k);
  }

  for (int n = 0; n < opt.samples; ++n) {
    // a strain: D x, and the compliance back
    const Sym6<T> x = random6(T(opt.strain_scale));
    const std::string at_x = "strain " + detail::describe(x);
    const Sym6<T> s_x = e.stress_increment(x), Dx = D * x;
    for (int k = 0; k < 6; ++k) c.within(s_x[k], Dx[k], lin * lmax * x.norm(), "stress_increment(x) against stiffness() x", at_x, k);
    const Sym6<T> back = e.strain_rate(s_x);
    for (int k = 0; k < 6; ++k) c.within(back[k], x[k], lin * x.norm(), "strain_rate(stress_increment(x)) against x", at_x, k);

    // a stress: the compliance, the energy and its gradient
    const Sym6<T> s = random6(stress_scale);
    const std::string at_s = "stress " + detail::describe(s);
    const Sym6<T> x_s = e.strain_rate(s);
    const Sym6<T> forth = e.stress_increment(x_s);
    for (int k = 0; k < 6; ++k) c.within(forth[k], s[k], lin * s.norm(), "stress_increment(strain_rate(s)) against s", at_s, k);
    const T ds = pd ? s.norm() / lmin : s.norm(); // size of D^-1 s
    const Sym6<T> solved = llt.solve(s);
    for (int k = 0; k < 6; ++k) c.within(x_s[k], solved[k], lin * ds, "strain_rate(s) against stiffness()^-1 s", at_s, k);
    const T W = T(e.energy_density(s));
    c.require(W >= T(0), "energy_density(s) negative", at_s);
    c.within(W, s.dot(solved) / T(2), lin * s.norm() * ds, "energy_density(s) against s . stiffness()^-1 s / 2", at_s);
    Eigen::Matrix<T, 1, 6> dW;
    // the energy is quadratic: differences at h and 2h agree, so none is skipped
    if (c.differences(s, [&](const Sym6<T>& y) { return Eigen::Matrix<T, 1, 1>(T(e.energy_density(y))); }, dW, c.size(s), ds)) {
      for (int k = 0; k < 6; ++k) c.near(dW[k], x_s[k], ds, "strain_rate(s) against central differences of energy_density", at_s, k);
    } else {
      c.require(false, "energy_density not quadratic: differences at h and 2h disagree", at_s);
    }

    // isotropy: the law turns with the rotation
    if (opt.isotropic) {
      const Mat3<T> R = detail::random_rotation<T>(gen);
      const Sym6<T> sx = e.stress_increment(detail::rotate(x, R)), want_sx = detail::rotate(s_x, R);
      for (int k = 0; k < 6; ++k)
        c.within(sx[k], want_sx[k], lin * lmax * x.norm(), "stress_increment does not turn with the strain", at_x, k);
      const Sym6<T> xs = e.strain_rate(detail::rotate(s, R)), want_xs = detail::rotate(x_s, R);
      for (int k = 0; k < 6; ++k) c.within(xs[k], want_xs[k], lin * ds, "strain_rate does not turn with the stress", at_s, k);
      c.within(T(e.energy_density(detail::rotate(s, R))), W, lin * s.norm() * ds, "energy_density not invariant under a rotation", at_s);
    }
  }

  // zero in, zero out; finite at the extremes of the scalar type. Huge: squares of the entries
  // (the energy) and their sums stay finite; tiny: the squares stay above the underflow.
  {
    const std::string at0 = "zero";
    c.require(e.stress_increment(Sym6<T>::Zero()).isZero(0), "stress_increment(0) not 0", at0);
    c.require(e.strain_rate(Sym6<T>::Zero()).isZero(0), "strain_rate(0) not 0", at0);
    c.require(T(e.energy_density(Sym6<T>::Zero())) == T(0), "energy_density(0) not 0", at0);
    const T huge = std::sqrt(std::numeric_limits<T>::max()) / T(16);
    const T tiny = std::sqrt(std::numeric_limits<T>::min()) * T(16);
    std::vector<Sym6<T>> shapes;
    shapes.push_back(identity2<T>());                              // hydrostatic
    shapes.push_back((Sym6<T>() << 1, 0, 0, 0, 0, 0).finished());  // uniaxial
    shapes.push_back((Sym6<T>() << 1, -1, 0, 0, 0, 0).finished()); // pure shear
    shapes.push_back((Sym6<T>() << 0, 0, 0, 0, 0, 1).finished());  // shear off the axes
    for (int k = 0; k < 4; ++k) shapes.push_back(random6(T(1)));
    const T to_strain = pd ? T(1) / lmax : T(1);
    for (const auto& sh : shapes)
      for (const T m : {huge, -huge, tiny, -tiny}) {
        const Sym6<T> s = m * sh, x = (m * to_strain) * sh;
        c.require(all_finite(e.stress_increment(x)), "stress_increment(x) not finite", "strain " + detail::describe(x));
        c.require(all_finite(e.strain_rate(s)), "strain_rate(s) not finite", "stress " + detail::describe(s));
        c.require(std::isfinite(T(e.energy_density(s))), "energy_density(s) not finite", "stress " + detail::describe(s));
      }
  }
  return report;
}

} // namespace icefrac::testing
