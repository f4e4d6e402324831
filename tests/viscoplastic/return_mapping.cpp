// The rate-independent limit of the implicit Perzyna update (gamma dt -> infinity): the closed-form
// principal-space return to Mohr-Coulomb planes, edges and apex and the Rankine planes, against
// Kratos' cases (return_mapping_principal.csv), the triaxial peak strength (triaxial_peak.csv),
// the closest-point variational inequality, and the rounded (Abbo-Sloan) Newton return.
#include "support.hpp"
#include "viscoplastic/triaxial_cell.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

using namespace icefrac;
using icefrac::test::diag6;
using icefrac::test::eps;

TEMPLATE_TEST_CASE("rate-independent returns of return_mapping_principal.csv (Kratos)", "[return]", float, double) {
  using T = TestType;
  const auto t = test::read_csv("mc/return_mapping_principal.csv");
  REQUIRE(t.rows.size() == 6);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    INFO(t.str(r, "name"));
    const T c = T(t.num(r, "c")), phi = deg(T(t.num(r, "phi_deg"))), psi = deg(T(t.num(r, "psi_deg")));
    const T sT = T(t.num(r, "sigma_T"));
    const auto el = IsotropicElastic<T>::from_young_poisson(T(t.num(r, "E")), T(t.num(r, "nu")));
    const MohrCoulomb<T> mc(c, phi, psi);
    typename Material<IsotropicElastic<T>, RateIndependent<MohrCoulomb<T>>>::State s;
    s.stress = diag6<T>(T(t.num(r, "trial_s1")), T(t.num(r, "trial_s2")), T(t.num(r, "trial_s3")));
    UpdateResult<T> res;
    if (sT < mc.apex_mean_stress()) {
      const Material mat(el, RateIndependent(WithTensionCutoff(mc, sT)));
      res = mat.update(s, Sym6<T>::Zero(), T(1));
      CHECK(mat.yield_value(res.state.stress) <= 64 * eps<T> * 20);
    } else { // the cap lies beyond the apex: Mohr-Coulomb alone
      const Material mat(el, RateIndependent(mc));
      res = mat.update(s, Sym6<T>::Zero(), T(1));
      CHECK(mat.yield_value(res.state.stress) <= 64 * eps<T> * 20);
    }
    CHECK(res.status == Status::ok);
    CHECK(res.plastic);
    const Vec3<T> p = principal_values(res.state.stress);
    // closed form: rounding of a few k x k solves on O(10) stresses
    const T tol = 256 * eps<T> * 20;
    CHECK(p[0] == Approx(t.num(r, "exp_s1")).margin(tol));
    CHECK(p[1] == Approx(t.num(r, "exp_s2")).margin(tol));
    CHECK(p[2] == Approx(t.num(r, "exp_s3")).margin(tol));
    CHECK(res.work.active_sets <= 20);
  }
}

TEMPLATE_TEST_CASE("triaxial peak strength sigma_c + p tan^2(45 + phi/2) (triaxial_peak.csv)", "[return]", float, double) {
  using T = TestType;
  const auto t = test::read_csv("mc/triaxial_peak.csv");
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const MohrCoulomb<T> sharp(T(0.5e6), deg(T(30)));
  const MohrCoulomb<T, AbboSloan> round(T(0.5e6), deg(T(30)), Rounding<T>{deg(T(25)), T(0)});
  const Material m_sharp(el, RateIndependent(sharp));
  const Material m_round(el, RateIndependent(round));
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const T p = T(t.num(r, "confining_MPa") * 1e6);
    typename decltype(m_sharp)::State s;
    s.stress = diag6<T>(-p, -p, -p);
    auto s2 = s;
    // compress axially (zz) at constant confinement well past the peak, 20 steps
    for (int k = 0; k < 20; ++k) {
      const auto a = mixed_step(m_sharp, s, test::triaxial_cell(T(-1e-4), -p), T(1));
      REQUIRE(succeeded(a.status));
      s = a.state;
      const auto b = mixed_step(m_round, s2, test::triaxial_cell(T(-1e-4), -p), T(1));
      REQUIRE(succeeded(b.status));
      s2 = b.state;
    }
    // the sharp surface reaches the Mohr-Coulomb peak exactly: a TC-corner (edge) return
    const T peak = T(t.num(r, "peak_axial_compression_MPa") * 1e6);
    CHECK(-s.stress[2] == Approx(peak).epsilon(256 * eps<T>));
    CHECK(std::abs(s.stress[0] + p) <= 256 * eps<T> * peak);
    // the rounded surface is outside MC at the corner: its peak is higher, by K_MC/K_C2 at +30 deg
    const T K_mc = T(0.721687836487032), K_c2 = T(0.746148798269976); // abbo_sloan_K.csv, phi 30, theta_T 25
    // F = (I1/3) sin(phi) + sqrt(J2) K - c cos(phi) = 0 with sqrt(J2) = q/sqrt3, I1 = -3p - q
    const T sp = std::sin(deg(T(30))), ccos = T(0.5e6) * std::cos(deg(T(30)));
    const T q_round = (ccos + p * sp) / (K_c2 / std::sqrt(T(3)) - sp / 3);
    const T q_mc = (ccos + p * sp) / (K_mc / std::sqrt(T(3)) - sp / 3);
    CHECK(q_mc + p == Approx(peak).epsilon(1e3 * eps<T>));
    CHECK(-s2.stress[2] - p == Approx(q_round).epsilon(1e3 * eps<T>));
  }
}

TEMPLATE_TEST_CASE("rate-independent return: admissible, closest point, non-negative dissipation", "[return]", float,
                   double) {
  using T = TestType;
  std::mt19937_64 rng(12);
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const T c = T(0.5e6);
  const WithTensionCutoff y_sharp(MohrCoulomb<T>(c, deg(T(30))), T(0.6e6));
  const WithTensionCutoff y_round(MohrCoulomb<T, AbboSloan>(c, deg(T(30)), Rounding<T>{deg(T(25)), T(0.05e6)}), T(0.6e6));
  const Material m_sharp(el, RateIndependent(y_sharp));
  const Material m_round(el, RateIndependent(y_round));
  const T tol = 1e3 * eps<T> * T(1e7);
  int plastic = 0;
  for (int n = 0; n < 2000; ++n) {
    typename decltype(m_sharp)::State s;
    s.stress = test::random_sym6<T>(rng, T(5e6));
    if (n % 4 == 1) s.stress = from_principal<T>(Vec3<T>(-1e6, -1e6, -8e6), test::random_rotation<T>(rng)); // TC
    if (n % 4 == 2) s.stress = from_principal<T>(Vec3<T>(3e6, -2e6, -2e6), test::random_rotation<T>(rng));  // TE
    if (n % 8 == 3) s.stress = diag6<T>(T(4e6), T(4e6), T(4e6)); // hydrostatic tension past the apex
    for (int which : {0, 1}) {
      const auto r = which == 0 ? m_sharp.update(s, Sym6<T>::Zero(), T(1)) : m_round.update(s, Sym6<T>::Zero(), T(1));
      REQUIRE(r.status == Status::ok);
      const T F = which == 0 ? y_sharp.value(r.state.stress) : y_round.value(r.state.stress);
      CHECK(F <= tol);                        // on or inside the surface
      CHECK(r.dissipation >= -tol * T(1e-9)); // sigma : d eps_vp >= 0 (associated flow)
      if (r.plastic) {
        ++plastic;
        CHECK(std::abs(F) <= tol); // a plastic return ends on the surface
      }
    }
    // associated closest point in the energy norm: (sigma_tr - sigma) : D^-1 : (tau - sigma) <= 0
    // for every admissible tau (here random admissible stresses and the apex of the cap)
    const auto r = m_sharp.update(s, Sym6<T>::Zero(), T(1));
    const Sym6<T> dep = el.strain_rate(s.stress - r.state.stress);
    for (int k = 0; k < 10; ++k) {
      const Sym6<T> tau = test::random_sym6<T>(rng, T(1e6)) - Sym6<T>(identity2<T>() * T(2e6));
      if (y_sharp.value(tau) > 0) continue;
      CHECK(dep.dot(tau - r.state.stress) <= tol * T(1e-3));
    }
  }
  CHECK(plastic > 1000);
}

TEMPLATE_TEST_CASE("consistent tangent of the rate-independent return against finite differences", "[return][tangent]",
                   float, double) {
  using T = TestType;
  std::mt19937_64 rng(13);
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const T c = T(0.5e6);
  const Material m_sharp(el, RateIndependent(WithTensionCutoff(MohrCoulomb<T>(c, deg(T(30)), deg(T(10))), T(0.6e6))));
  const Material m_round(el, RateIndependent(MohrCoulomb<T, AbboSloan>(c, deg(T(30)), deg(T(15)), Rounding<T>{deg(T(25)), T(0.1e6)})));
  // central differences in strain: truncation h^2 and rounding eps/h; the map is piecewise smooth,
  // so points whose stencil crosses a region boundary are skipped (their active set changes)
  const T h = std::cbrt(eps<T>) * T(1e-4);
  const T tol = 300 * std::pow(eps<T>, T(2) / 3);
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    typename decltype(m_sharp)::State s;
    s.stress = test::random_sym6<T>(rng, T(1e6));
    const Sym6<T> de = test::random_sym6<T>(rng, T(8e-4));
    auto check_one = [&](const auto& mat) {
      const auto r = mat.update_with_tangent(s, de, T(1));
      if (!r.plastic) return;
      auto fd = [&](T step, Mat6<T>& J) {
        for (int k = 0; k < 6; ++k) {
          Sym6<T> a = de, b = de;
          a[k] += step;
          b[k] -= step;
          const auto ra = mat.update(s, a, T(1)), rb = mat.update(s, b, T(1));
          if (!ra.plastic || !rb.plastic) return false;
          J.col(k) = (ra.state.stress - rb.state.stress) / (2 * step);
        }
        return true;
      };
      Mat6<T> fd1, fd2;
      if (!fd(h, fd1) || !fd(h / 2, fd2)) return;
      const T D = el.stiffness().norm();
      // two step sizes that disagree: the stencil crosses a region boundary (an active-set switch)
      if ((fd1 - fd2).norm() > tol * D) return;
      ++checked;
      CHECK((r.tangent - fd2).norm() <= tol * D);
    };
    check_one(m_sharp);
    check_one(m_round);
  }
  CHECK(checked > 200);
}

TEMPLATE_TEST_CASE("rounded return: the hyperbola start solves the backward-Euler equations in the Mohr-Coulomb zone",
                   "[return][rounded]", float, double) {
  // Within the transition angle the rounded surface is sqrt((l.p)^2 + b^2) over the mean:
  // detail::hyperbola_return solves the same equations on (mu, q), so its point must satisfy
  // sigma = trial - mu/2G D g(sigma), Phi(F(sigma)) = eta mu/2G with the full derivatives, and
  // equal the Newton on all four unknowns from the trial (to that Newton's tolerance), where
  // the point it returns is still in the trial's zone (else it is only the Newton's start).
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const Mat3<T> De = detail::principal_stiffness(el.bulk(), el.shear());
  const T ls = De(0, 0) - De(0, 1);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3e6, 3e6);
  for (const T psi : {deg(T(30)), deg(T(10))}) {
    const MohrCoulomb<T, AbboSloan> mc(T(0.5e6), deg(T(30)), psi, Rounding<T>{deg(T(25)), T(0.05e6)});
    auto check = [&](const auto& inel, T eta) {
      int in_zone = 0, kept = 0;
      for (int n = 0; n < 400; ++n) {
        Vec3<T> trial(T(u(rng)), T(u(rng)), T(u(rng)));
        std::sort(trial.data(), trial.data() + 3, std::greater<T>());
        const auto h = mc.smooth_hyperbola(trial);
        if (!h.valid || !(mc.smooth_yield_value(trial) > T(0))) continue;
        ++in_zone;
        const T scale = std::max(trial.cwiseAbs().maxCoeff(), mc.smooth_yield_value(trial));
        const T tol_f = T(256) * eps<T> * scale;
        Vec3<T> sig;
        T mu = T(-1);
        int its = 0;
        if (!detail::hyperbola_return(h, inel, trial, De, eta, tol_f, sig, mu, its)) continue;
        const auto at = mc.smooth_hyperbola(sig);
        if (!at.valid || at.l != h.l) continue; // left the zone: only a start for the Newton below
        ++kept;
        INFO("trial " << trial.transpose() << " psi " << psi);
        CHECK(mu >= T(0));
        const Vec3<T> g = mc.smooth_potential(sig).gradient;
        const T F = mc.smooth_yield(sig).value;
        CHECK((sig - trial + (mu / ls) * (De * g)).cwiseAbs().maxCoeff() <= 64 * eps<T> * scale);
        CHECK(std::abs(inel.overstress(F) - eta * mu / ls) <= 64 * eps<T> * scale);
        Vec3<T> sig_n = trial;
        T mu_n = 0, f0 = 0;
        detail::SmoothAloneSystem<T> J;
        int it_n = 0;
        REQUIRE(detail::smooth_alone_newton(mc, inel, trial, De, eta, tol_f, sig_n, mu_n, f0, J, it_n));
        CHECK((sig - sig_n).cwiseAbs().maxCoeff() <= 4 * tol_f);
      }
      CHECK(in_zone > 40);
      CHECK(kept > in_zone / 4);
    };
    check(RateIndependent(mc), T(0));
    const Perzyna pz(mc, T(1e-7));
    check(pz, pz.eta(T(1e-3)));
  }
}
