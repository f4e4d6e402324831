// Perzyna viscoplasticity (seed 000 eq 2-3) integrated by backward and forward Euler, against the
// closed-form 1-D solutions of docs/derivations.md, "Perzyna in 1-D" (uniaxial stress at the +30 deg corner,
// driven in 3-D with free lateral stress): constant strain rate and relaxation, reached at first
// order as dt shrinks; the discrete amplification factors exactly; stability detection; the
// rate-independent limit; power-law flow; the consistent tangent against finite differences.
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

namespace {
// docs/derivations.md, "Perzyna in 1-D": E = 9500 MPa, nu = 0.3, c = 0.5 MPa, phi = 30 deg; alpha = (1 - sin phi)/2
constexpr double E_ = 9.5e9, nu_ = 0.3, c_ = 0.5e6, alpha_ = 0.25;
const double qy_ = 1.7320508075688772e6; // c cos(phi) / alpha

template <class T> auto ice_material(T gamma_per_MPa_s) {
  const auto el = IsotropicElastic<T>::from_young_poisson(T(E_), T(nu_));
  return Material(el, Perzyna(MohrCoulomb<T>(T(c_), deg(T(30))), T(gamma_per_MPa_s * 1e-6)));
}
template <class T> auto ice_material_explicit(T gamma_per_MPa_s, ExplicitEuler ex) {
  const auto el = IsotropicElastic<T>::from_young_poisson(T(E_), T(nu_));
  return Material(el, Perzyna(MohrCoulomb<T>(T(c_), deg(T(30))), T(gamma_per_MPa_s * 1e-6)), ex);
}

/// q = -sigma_zz after straining to eps_end at rate R in n steps, lateral stress free.
template <class M, class T> std::pair<T, T> constant_rate(const M& mat, T R, int n, T eps_mid, T eps_end) {
  typename M::State s;
  const T de = eps_end / T(n), dt = de / R;
  T q_mid = 0;
  const int n_mid = int(std::lround(eps_mid / de));
  for (int k = 1; k <= n; ++k) {
    const auto r = mixed_step(mat, s, test::triaxial_cell(-de, T(0)), dt);
    REQUIRE(succeeded(r.status));
    s = r.state;
    if (k == n_mid) q_mid = -s.stress[2];
  }
  return {q_mid, -s.stress[2]};
}
} // namespace

TEST_CASE("Perzyna backward Euler at constant strain rate converges to the closed form at first order", "[perzyna]") {
  using T = double;
  const auto t = test::read_csv("mc/perzyna_constant_rate.csv");
  int rows = 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const T gamma = t.num(r, "gamma_per_MPa_s"), R = t.num(r, "strain_rate_per_s");
    if (gamma > 1.0) continue; // gamma >= 1e3 is rate-independent to 1e-5: covered by the limit test
    INFO("gamma " << gamma << " rate " << R);
    ++rows;
    const auto mat = ice_material<T>(gamma);
    const T q1 = t.num(r, "q_at_eps_5e-4_MPa") * 1e6, q2 = t.num(r, "q_at_eps_2e-3_MPa") * 1e6;
    const auto a = constant_rate(mat, R, 200, 5e-4, 2e-3);
    const auto b = constant_rate(mat, R, 400, 5e-4, 2e-3);
    const auto c = constant_rate(mat, R, 800, 5e-4, 2e-3);
    const T ea = std::abs(a.second - q2), eb = std::abs(b.second - q2), ec = std::abs(c.second - q2);
    // first order: halving dt halves the error (or the error is already at rounding level)
    const T floor = 1e-9 * q2;
    if (ea > 100 * floor) {
      CHECK(ea / eb == Approx(2).margin(0.3));
      CHECK(eb / ec == Approx(2).margin(0.3));
    }
    // and the error at 800 steps is within the first-order bound lambda dt (q2 - q_y) of the jump
    CHECK(ec <= 1e-2 * std::abs(q2 - qy_) + floor);
    CHECK(std::abs(c.first - q1) <= 1e-2 * std::abs(q1 - qy_) + 1e-9 * q1);
    // Richardson extrapolation of the two finest runs removes the first-order term
    CHECK(std::abs(2 * c.second - b.second - q2) <= 1e-4 * std::abs(q2 - qy_) + floor);
  }
  CHECK(rows == 6);
}

TEST_CASE("Perzyna forward Euler at constant strain rate converges at first order", "[perzyna]") {
  using T = double;
  const auto t = test::read_csv("mc/perzyna_constant_rate.csv");
  // the CSV's keys are decimal text: match them to a relative 1e-9, not with == on a parsed double
  const auto key = [](T value, T wanted) { return std::abs(value - wanted) <= 1e-9 * std::abs(wanted); };
  int rows = 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const T gamma = t.num(r, "gamma_per_MPa_s"), R = t.num(r, "strain_rate_per_s");
    // R = 0.1 1/s, gamma = 1e-3 and 1: 200 steps are below the 3-D stability limit dt_crit_FE and
    // the error is far above rounding (gamma >= 1e3 needs dt below the limit, gamma = 1e-6 barely yields)
    if (!(key(R, 0.1) && (key(gamma, 1.0) || key(gamma, 1e-3)))) continue;
    INFO("gamma " << gamma);
    ++rows;
    const T q2 = t.num(r, "q_at_eps_2e-3_MPa") * 1e6;
    const auto mat = ice_material_explicit<T>(gamma, ExplicitEuler{1});
    const auto a = constant_rate(mat, R, 200, 5e-4, 2e-3);
    const auto b = constant_rate(mat, R, 400, 5e-4, 2e-3);
    const auto c = constant_rate(mat, R, 800, 5e-4, 2e-3);
    const T ea = std::abs(a.second - q2), eb = std::abs(b.second - q2), ec = std::abs(c.second - q2);
    // the coarsest error is far above rounding (1e-9 q2), so the ratios measure the method's order
    CAPTURE(ea, eb, ec);
    REQUIRE(ea > 1e-7 * q2);
    // first order: halving dt halves the error
    CHECK(ea / eb == Approx(2).margin(0.4));
    CHECK(eb / ec == Approx(2).margin(0.4));
    CHECK(ec <= 2e-2 * std::abs(q2 - qy_) + 1e-9 * q2);
  }
  REQUIRE(rows == 2);
}

TEMPLATE_TEST_CASE("Perzyna relaxation: the exact discrete amplification of backward and forward Euler", "[perzyna]",
                   float, double) {
  using T = TestType;
  const T q0 = T(3e6);
  for (double gamma : {1e-3, 1.0, 1e3}) {
    INFO("gamma " << gamma);
    const T lambda = T(E_ * gamma * 1e-6 * alpha_ * alpha_); // 1-D relaxation rate [1/s]
    const T dt = T(0.05) / lambda;
    const auto be = ice_material<T>(T(gamma));
    const auto fe = ice_material_explicit<T>(T(gamma), ExplicitEuler{1});
    typename decltype(be)::State sb, sf;
    sb.stress = sf.stress = diag6<T>(0, 0, -q0);
    for (int k = 1; k <= 40; ++k) {
      const auto rb = mixed_step(be, sb, test::triaxial_cell(T(0), T(0)), dt);
      const auto rf = mixed_step(fe, sf, test::triaxial_cell(T(0), T(0)), dt);
      REQUIRE(rb.status == Status::ok);
      REQUIRE(rf.status == Status::ok);
      sb = rb.state;
      sf = rf.state;
      // BE: (q - q_y) shrinks by 1/(1 + lambda dt); FE: by (1 - lambda dt), every step
      const T x = lambda * dt;
      const T qb = T(qy_) + (q0 - T(qy_)) * std::pow(T(1) + x, -T(k));
      const T qf = T(qy_) + (q0 - T(qy_)) * std::pow(T(1) - x, T(k));
      CHECK(-sb.stress[2] == Approx(qb).epsilon(64 * k * eps<T>));
      CHECK(-sf.stress[2] == Approx(qf).epsilon(64 * k * eps<T>));
      CHECK(std::abs(sb.stress[0]) <= 64 * eps<T> * q0); // lateral stress stays free
    }
  }
}

TEST_CASE("Perzyna relaxation reaches perzyna_relaxation.csv as dt shrinks", "[perzyna]") {
  using T = double;
  const auto t = test::read_csv("mc/perzyna_relaxation.csv");
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const T gamma = t.num(r, "gamma_per_MPa_s"), time = t.num(r, "t_s"), q_ref = t.num(r, "q_MPa") * 1e6;
    INFO("gamma " << gamma << " t " << time);
    const auto mat = ice_material<T>(gamma);
    typename decltype(mat)::State s;
    s.stress = diag6<T>(0, 0, -3e6);
    const int n = 2000;
    for (int k = 0; k < n; ++k) s = mixed_step(mat, s, test::triaxial_cell(T(0), T(0)), time / n).state;
    // BE error (1 + x)^-n - e^-nx ~ n x^2/2 e^-nx with x = lambda t / n
    const T lt = E_ * gamma * 1e-6 * alpha_ * alpha_ * time;
    const T bound = (3e6 - qy_) * std::exp(-lt) * lt * lt / (2 * n) * 1.2 + 1e-9 * q_ref;
    CHECK(std::abs(-s.stress[2] - q_ref) <= bound + (lt > 50 ? 1e-9 * q_ref : 0.0));
  }
}

TEMPLATE_TEST_CASE("forward Euler past its stability limit sub-steps or refuses, never silently wrong", "[perzyna]",
                   float, double) {
  using T = TestType;
  const T gamma = T(1e6); // 1/(MPa s): the 3-D limit is dt < 1/(gamma n:D:n) = 1.7e-10 s
  const T dt = T(1e-7);
  MaterialState<T> s;
  s.stress = diag6<T>(0, 0, T(-3e6));
  // refused: one sub-step allowed
  const auto capped = ice_material_explicit<T>(gamma, ExplicitEuler{1, 1});
  const auto r0 = capped.update(s, Sym6<T>::Zero(), dt);
  CHECK(r0.status == Status::unstable_step);
  CHECK(r0.state.stress == s.stress);
  // refined: sub-steps until stable, and the result is then close to backward Euler's
  const auto refined = ice_material_explicit<T>(gamma, ExplicitEuler{1, 100000});
  const auto r1 = refined.update(s, Sym6<T>::Zero(), dt);
  CHECK(r1.status == Status::substepped);
  // at least dt / dt_crit sub-steps, dt_crit = 1/(gamma n:D:n) with n the normal FE uses there
  const MohrCoulomb<T> mc0(T(c_), deg(T(30)));
  const Sym6<T> n0 = mc0.value_gradient(s.stress).gradient;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(E_), T(nu_));
  CHECK(T(r1.work.substeps) >= dt * gamma * T(1e-6) * n0.dot(el.stress_increment(n0)));
  CHECK(r1.work.substeps > 100);
  const auto be = ice_material<T>(gamma).update(s, Sym6<T>::Zero(), dt);
  CHECK(be.status == Status::ok);
  // both relax the overstress F = alpha q - c cos(phi) by orders of magnitude in this step
  const MohrCoulomb<T> mc(T(c_), deg(T(30)));
  const T F0 = mc.value(s.stress);
  CHECK(mc.value(r1.state.stress) < T(1e-2) * F0);
  CHECK(mc.value(be.state.stress) < T(1e-2) * F0);
  CHECK(mc.value(r1.state.stress) >= -T(1e-3) * F0); // no overshoot below yield
}

TEMPLATE_TEST_CASE("Perzyna backward Euler tends to the rate-independent return as gamma dt grows", "[perzyna]", float,
                   double) {
  using T = TestType;
  std::mt19937_64 rng(21);
  const auto el = IsotropicElastic<T>::from_young_poisson(T(E_), T(nu_));
  const WithTensionCutoff y(MohrCoulomb<T>(T(c_), deg(T(30)), deg(T(10))), T(0.7e6));
  const Material ri(el, RateIndependent(y));
  for (int n = 0; n < 300; ++n) {
    MaterialState<T> s;
    s.stress = test::random_sym6<T>(rng, T(4e6));
    const auto a = ri.update(s, Sym6<T>::Zero(), T(1));
    T prev = std::numeric_limits<T>::infinity();
    for (T gdt : {T(1e-9), T(1e-7), T(1e-5), T(1e-3)}) { // gamma dt [1/Pa]
      const Material vp(el, Perzyna(y, gdt));
      const auto b = vp.update(s, Sym6<T>::Zero(), T(1));
      REQUIRE(b.status == Status::ok);
      const T d = (b.state.stress - a.state.stress).norm();
      // distance to the rate-independent stress ~ F_overstress ~ 1/(gamma dt n:D:n) for large gamma dt
      CHECK(d <= prev + 64 * eps<T> * T(1e7));
      prev = d;
      // F >= 0 and never above the trial's
      const T F = y.value(b.state.stress);
      if (b.plastic) CHECK(F >= -256 * eps<T> * T(1e7));
      CHECK(F <= std::max(y.value(s.stress), T(0)) + 256 * eps<T> * T(1e7));
    }
    CHECK(prev <= 1e-4 * T(1e7) + 1e3 * eps<T> * T(1e7));
  }
}

TEMPLATE_TEST_CASE("power-law Perzyna: backward Euler satisfies Lambda = gamma dt Phi(F(sigma_n+1))", "[perzyna]", float,
                   double) {
  using T = TestType;
  std::mt19937_64 rng(22);
  const auto el = IsotropicElastic<T>::from_young_poisson(T(E_), T(nu_));
  const MohrCoulomb<T> mc(T(c_), deg(T(30)));
  const T gdt = T(1e-9);
  const Material vp(el, Perzyna(mc, gdt, NormalizedPowerLaw<T>(T(1e5), T(3))));
  int checked = 0;
  for (int n = 0; n < 500; ++n) {
    MaterialState<T> s;
    s.stress = test::random_sym6<T>(rng, T(4e6));
    const auto r = vp.update(s, Sym6<T>::Zero(), T(1));
    REQUIRE(r.status == Status::ok);
    if (!r.plastic) continue;
    const Vec3<T> p = principal_values(r.state.stress);
    // single-plane returns only: there d eps_vp = Lambda g with |g| known; an apex return is
    // hydrostatic up to the rebuild's roundings, a spread of a few ulps of |sigma|
    const T spread = p[0] - p[2];
    if (spread <= T(1024) * eps<T> * p.cwiseAbs().maxCoeff()) continue;
    if (std::min(p[0] - p[1], p[1] - p[2]) < T(1e-3) * spread) continue;
    const T s30 = std::sin(deg(T(30)));
    const T gnorm = std::sqrt((1 + s30) * (1 + s30) + (1 - s30) * (1 - s30)) / 2;
    const T Lambda = r.state.plastic_strain.norm() / gnorm;
    const T F = mc.value(r.state.stress);
    ++checked;
    // F at the returned stress carries the cancellation and solver error ~ 512 eps |sigma|, the
    // cube triples it relatively
    const T rel = 3 * 512 * eps<T> * r.state.stress.norm() / F + 64 * eps<T>;
    CHECK(Lambda == Approx(gdt * T(1e5) * std::pow(F / T(1e5), T(3))).epsilon(rel));
    CHECK(r.dissipation >= 0);
  }
  CHECK(checked > 100);
}

TEMPLATE_TEST_CASE("Perzyna consistent tangent against finite differences", "[perzyna][tangent]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(23);
  const auto el = IsotropicElastic<T>::from_young_poisson(T(E_), T(nu_));
  const T gamma = T(1e-12), dt = T(1e3); // gamma dt = 1e-9 1/Pa: overstress of order 0.1 MPa
  const Material lin(el, Perzyna(WithTensionCutoff(MohrCoulomb<T>(T(c_), deg(T(30)), deg(T(10))), T(0.7e6)), gamma));
  const Material pow(el, Perzyna(MohrCoulomb<T>(T(c_), deg(T(30))), gamma, NormalizedPowerLaw<T>(T(1e5), T(2))));
  const Material rnd(el, Perzyna(MohrCoulomb<T, AbboSloan>(T(c_), deg(T(30)), Rounding<T>{deg(T(25)), T(0.1e6)}), gamma));
  const T h = std::cbrt(eps<T>) * T(1e-4);
  const T tol = 300 * std::pow(eps<T>, T(2) / 3);
  int checked = 0;
  auto check_one = [&](const auto& mat, const MaterialState<T>& s, const Sym6<T>& de) {
    const auto r = mat.update_with_tangent(s, de, dt);
    if (!r.plastic) return;
    auto fd = [&](T step, Mat6<T>& J) {
      for (int k = 0; k < 6; ++k) {
        Sym6<T> a = de, b = de;
        a[k] += step;
        b[k] -= step;
        const auto ra = mat.update(s, a, dt), rb = mat.update(s, b, dt);
        if (!ra.plastic || !rb.plastic) return false;
        J.col(k) = (ra.state.stress - rb.state.stress) / (2 * step);
      }
      return true;
    };
    Mat6<T> fd1, fd2;
    if (!fd(h, fd1) || !fd(h / 2, fd2)) return;
    const T D = el.stiffness().norm();
    // the Newton return stops at a residual of 256 eps |sigma|: noise of that over 2h in the FD
    const T noise = 256 * eps<T> * (s.stress.norm() + el.stiffness().norm() * de.norm()) / (h * D);
    if ((fd1 - fd2).norm() > (tol + 2 * noise) * D) return; // the stencil crosses an active-set switch
    ++checked;
    CHECK((r.tangent - fd2).norm() <= (tol + 2 * noise) * D);
  };
  for (int n = 0; n < 200; ++n) {
    MaterialState<T> s;
    s.stress = test::random_sym6<T>(rng, T(1e6));
    const Sym6<T> de = test::random_sym6<T>(rng, T(8e-4));
    check_one(lin, s, de);
    check_one(pow, s, de);
    check_one(rnd, s, de);
  }
  CHECK(checked > 250);
}
