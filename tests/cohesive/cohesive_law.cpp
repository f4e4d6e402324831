// Mixed-mode cohesive law (seed 001 eq 8-11, *MAT_186 semantics): reference delta^F vectors,
// pure-mode curves, energy to failure, mixed-mode criteria, irreversibility, extremes, bad input.
#include "support.hpp"

#include <icefrac/cohesive/cohesive_law.hpp>
#include <icefrac/concepts/bond.hpp>
#include <icefrac/fracture/strength.hpp>

#include <string>

using namespace icefrac;
using icefrac::test::eps;

namespace {

/// The paper's long-tailed curve: onset at lambda_1 = 0.005 (Table 9) and A_TSLC = 0.26827 (the
/// area docs/references.md back-fits from Table 9), as (0,0) (0.005,1) (0.1,q) (1,0):
/// area = 0.0025 + 0.095 (1 + q)/2 + 0.9 q/2 = 0.05 + 0.4975 q.
template <class T> TabulatedTslc<T> paper_curve(double area = 0.26827) {
  return TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(area));
}

/// Accumulates the work of the traction along a sampled path by the trapezoid rule (in double),
/// separately for the normal and the tangential components, and the kernel's own dissipation.
struct Tally {
  double work_I = 0, work_II = 0, dissipated = 0, stored = 0;
  bool failed = false, all_ok = true, dissipation_non_negative = true;
  double work() const { return work_I + work_II; }
};

template <class Law, class Path, class T = typename Law::scalar_type>
Tally walk(const Law& law, CohesiveState<T>& state, const Path& path, int n, Tally tally = {}) {
  Vec3<T> d_old = path(0);
  auto r_old = law.update(state, d_old);
  Vec3<T> t_old = r_old.traction;
  for (int i = 1; i <= n; ++i) {
    const Vec3<T> d = path(i);
    const auto r = law.update(state, d);
    tally.all_ok = tally.all_ok && r.status == Status::ok;
    tally.dissipation_non_negative = tally.dissipation_non_negative && r.dissipated >= T(0);
    const Vec3<double> tm = (t_old.template cast<double>() + r.traction.template cast<double>()) / 2;
    const Vec3<double> dd = (d - d_old).template cast<double>();
    tally.work_I += tm[2] * dd[2];
    tally.work_II += tm[0] * dd[0] + tm[1] * dd[1];
    tally.dissipated += double(r.dissipated);
    tally.stored = double(r.stored);
    state = r.state;
    d_old = d;
    t_old = r.traction;
    if (r.state.failed) {
      tally.failed = true;
      break;
    }
  }
  return tally;
}

template <class T> CohesiveParameters<T> rubble_parameters() {
  // event 1 of seed 001 Table 9 in SI: T_x = 2c cos(phi)/(1 + sin(phi)), tau = c, G [J/m^2]
  const auto mc = MohrCoulombStrength<T>::from_cohesion_friction(T(0.067e6), deg(T(40)));
  return {mc.tensile(), mc.shear(), T(7.659), T(8.416)};
}

template <class T> CohesiveParameters<T> unequal_parameters() {
  // modes far apart, so that a wrong mixed-mode formula cannot pass by accident
  return {T(0.8e6), T(0.3e6), T(5), T(40)};
}

} // namespace

TEMPLATE_TEST_CASE("reference vectors: mixed-mode ultimate displacement, power law and B-K", "[cohesive][mixed]", float,
                   double) {
  using T = TestType;
  const auto tab = test::read_csv("ice/mat186_deltaF_vectors.csv");
  REQUIRE(tab.rows.size() == 16);
  for (size_t i = 0; i < tab.rows.size(); ++i) {
    // the file is in N, mm, MPa: any consistent unit system works, the law never assumes SI
    const CohesiveParameters<T> p{T(tab.num(i, "T_MPa")), T(tab.num(i, "S_MPa")), T(tab.num(i, "GIC_Nmm")),
                                  T(tab.num(i, "GIIC_Nmm"))};
    const T beta = tab.str(i, "beta") == "inf" ? std::numeric_limits<T>::infinity() : T(tab.num(i, "beta"));
    const T x = T(tab.num(i, "XMU_or_eta"));
    const double expected = tab.num(i, "deltaF_mm");
    const auto curve = paper_curve<T>();
    REQUIRE(double(curve.area()) == Approx(tab.num(i, "A_TSLC")).epsilon(16 * eps<T>));
    // the file's inputs are printed to 4-5 significant digits (G_IC = 0.007659: +-6.5e-5
    // relative; A = 0.26827: +-1.9e-5) and its delta^F were computed from unrounded ones
    const double tol = 5e-5 + 64 * double(eps<T>);
    if (tab.str(i, "law") == "power") {
      const CohesiveLaw<T, TabulatedTslc<T>, PowerLawMixedMode<T>> law(p, curve, PowerLawMixedMode<T>(x));
      CHECK(double(law.ultimate_separation(beta)) == Approx(expected).epsilon(tol));
      const CohesiveLaw<T, TabulatedTslc<T>, Mat186MixedMode<T>> card(p, curve, Mat186MixedMode<T>(0, x));
      CHECK(double(card.ultimate_separation(beta)) == Approx(expected).epsilon(tol));
    } else {
      const CohesiveLaw<T, TabulatedTslc<T>, BenzeggaghKenane<T>> law(p, curve, BenzeggaghKenane<T>(x));
      CHECK(double(law.ultimate_separation(beta)) == Approx(expected).epsilon(tol));
      const CohesiveLaw<T, TabulatedTslc<T>, Mat186MixedMode<T>> card(p, curve, Mat186MixedMode<T>(0, -x));
      CHECK(double(card.ultimate_separation(beta)) == Approx(expected).epsilon(tol));
    }
    // the printed eq 9 (exponent 1/(1+XMU), "tau + beta^2 T") is not what the table used
    if (tab.str(i, "paper_literal_formula_mm") != "")
      CHECK(std::abs(tab.num(i, "paper_literal_formula_mm") - expected) > 10 * expected);
  }
}

TEMPLATE_TEST_CASE("seed 001 eq 8: single-mode ultimate displacements and stiffnesses", "[cohesive]", float, double) {
  using T = TestType;
  const auto p = rubble_parameters<T>();
  const CohesiveLaw<T, TabulatedTslc<T>> law(p, paper_curve<T>());
  const T A = law.curve().area();
  CHECK(law.delta_I_F() == Approx(p.G_I / (A * p.normal_strength)).epsilon(4 * eps<T>));
  CHECK(law.delta_II_F() == Approx(p.G_II / (A * p.shear_strength)).epsilon(4 * eps<T>));
  // Table 9, event 1: 0.457 mm and 0.468 mm to the printed digits
  CHECK(std::abs(double(law.delta_I_F()) * 1e3 - 0.457) <= 0.0005);
  CHECK(std::abs(double(law.delta_II_F()) * 1e3 - 0.468) <= 0.0005);
  // E_N = T/(lambda_1 delta_I^F): the slope of the traction at small opening (exact on the rise)
  const Vec3<T> d(T(0), T(0), T(0.001) * law.delta_I_F());
  CHECK(law.update({}, d).traction[2] / d[2] == Approx(law.normal_stiffness()).epsilon(16 * eps<T>));
  CHECK(law.normal_stiffness() == Approx(p.normal_strength / (T(0.005) * law.delta_I_F())).epsilon(16 * eps<T>));
  CHECK(law.shear_stiffness() == Approx(p.shear_strength / (T(0.005) * law.delta_II_F())).epsilon(16 * eps<T>));
  CHECK(law.compression_stiffness() == Approx(law.normal_stiffness()).epsilon(4 * eps<T>));
}

TEMPLATE_TEST_CASE("pure modes follow the curve: t_3 = T t(delta_I/delta_I^F), |t_shear| = S t(delta_II/delta_II^F)",
                   "[cohesive]", float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  const TrapezoidalTslc<T> curve(T(0.02), T(0.4));
  const CohesiveLaw<T, TrapezoidalTslc<T>> law(p, curve);
  for (int i = 1; i < 100; ++i) {
    const T lam = T(i) / T(100);
    const auto rI = law.update({}, Vec3<T>(0, 0, lam * law.delta_I_F()));
    // lambda carries a few roundings; on the softening branch t' lambda / t reaches ~100 near
    // lambda = 1, so compare against T with an absolute margin of a few eps times T
    CHECK(rI.traction[2] == Approx(p.normal_strength * curve.value(lam)).margin(64 * eps<T> * p.normal_strength));
    CHECK(rI.traction.template head<2>().norm() == T(0));
    CHECK(rI.lambda == Approx(lam).epsilon(8 * eps<T>));
    // mode II in any tangential direction: isotropic in the plane, traction along the slip
    const T angle = T(0.37) * T(i);
    const Vec3<T> slip(std::cos(angle) * lam * law.delta_II_F(), std::sin(angle) * lam * law.delta_II_F(), T(0));
    const auto rII = law.update({}, slip);
    CHECK(rII.traction.norm() == Approx(p.shear_strength * curve.value(lam)).margin(64 * eps<T> * p.shear_strength));
    CHECK(rII.traction.cross(slip).norm() <= 32 * eps<T> * rII.traction.norm() * slip.norm());
    CHECK(rII.traction.dot(slip) >= T(0));
  }
}

TEMPLATE_TEST_CASE("energy: work to failure in pure modes equals G within 0.5% for every curve shape", "[cohesive][energy]",
                   float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  auto check_curve = [&](const auto& curve, const char* name) {
    INFO(name);
    using C = std::decay_t<decltype(curve)>;
    const CohesiveLaw<T, C> law(p, curve);
    for (int mode : {1, 2}) {
      INFO("mode " << mode);
      const T dF = mode == 1 ? law.delta_I_F() : law.delta_II_F();
      const double G = mode == 1 ? double(p.G_I) : double(p.G_II);
      // 20000 steps to 1.001 delta^F: 100 steps on the steepest rise (lambda_1 = 0.01); the
      // trapezoid rule is exact on linear pieces and O(h^2) on the exponential branch
      const int n = 20000;
      auto path = [&](int i) -> Vec3<T> {
        const T s = T(1.001) * dF * T(i) / T(n);
        return mode == 1 ? Vec3<T>(0, 0, s) : Vec3<T>(s * T(0.6), s * T(-0.8), 0);
      };
      CohesiveState<T> st{};
      const Tally t = walk(law, st, path, n);
      CHECK(t.failed);
      CHECK(st.failed);
      CHECK(t.all_ok);
      CHECK(t.dissipation_non_negative);
      CHECK(t.work() == Approx(G).epsilon(0.005));
      // the kernel's own bookkeeping: sum of per-step dissipation is G (exact by construction, up
      // to the rounding of n float additions)
      CHECK(t.dissipated == Approx(G).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-9));
      // the other mode carried nothing
      CHECK((mode == 1 ? t.work_II : t.work_I) == 0.0);
    }
  };
  check_curve(BilinearTslc<T>(T(0.01)), "bilinear");
  check_curve(TrapezoidalTslc<T>(T(0.01), T(0.5)), "trapezoidal");
  check_curve(ExponentialTslc<T>(T(0.01), T(6)), "exponential");
  check_curve(paper_curve<T>(), "tabulated, paper-like tail");
  check_curve(TabulatedTslc<T>({T(0), T(0.01), T(0.03), T(0.2), T(0.7), T(1)}, {T(0), T(1), T(0.9), T(0.6), T(0.05), T(0)}),
              "tabulated, 6 points");
}

TEMPLATE_TEST_CASE("energy: mixed-mode proportional loading meets the mixed-mode criterion", "[cohesive][energy][mixed]",
                   float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  const double GI = double(p.G_I), GII = double(p.G_II);
  const ExponentialTslc<T> curve(T(0.01), T(3));
  // one proportional path to failure at mixity beta; returns (G_I, G_II) measured as work
  auto energies = [&](const auto& law, double beta) {
    const double th = std::atan(beta);
    const double L = 1.002 * double(law.ultimate_separation(T(beta)));
    const int n = 20000;
    auto path = [&](int i) -> Vec3<T> {
      const double s = L * i / n;
      return Vec3<T>(T(s * std::sin(th) * 0.8), T(s * std::sin(th) * 0.6), T(s * std::cos(th)));
    };
    CohesiveState<T> st{};
    const Tally t = walk(law, st, path, n);
    CHECK(t.failed);
    CHECK(t.dissipation_non_negative);
    CHECK(t.work() == Approx(t.dissipated).epsilon(0.005)); // kernel bookkeeping matches the work
    return std::pair{t.work_I, t.work_II};
  };
  for (double beta : {0.25, 1.0, 4.0}) {
    INFO("beta = " << beta);
    for (double xmu : {1.0, 2.0}) {
      INFO("power law XMU = " << xmu);
      const CohesiveLaw<T, ExponentialTslc<T>, PowerLawMixedMode<T>> law(p, curve, PowerLawMixedMode<T>(T(xmu)));
      const auto [gI, gII] = energies(law, beta);
      CHECK(std::pow(gI / GI, xmu) + std::pow(gII / GII, xmu) == Approx(1).epsilon(0.005));
      // and the split the header states: G_I = A T delta^F/(1 + beta^2)
      const double dF = double(law.ultimate_separation(T(beta)));
      CHECK(gI == Approx(double(curve.area()) * double(p.normal_strength) * dF / (1 + beta * beta)).epsilon(0.005));
    }
    for (double eta : {1.45, 2.0}) {
      INFO("B-K eta = " << eta);
      const CohesiveLaw<T, ExponentialTslc<T>, BenzeggaghKenane<T>> law(p, curve, BenzeggaghKenane<T>(T(eta)));
      const auto [gI, gII] = energies(law, beta);
      const double GT = gI + gII;
      CHECK(GT == Approx(GI + (GII - GI) * std::pow(gII / GT, eta)).epsilon(0.005));
    }
    {
      INFO("TES = 1");
      const CohesiveLaw<T, ExponentialTslc<T>, NormalizedComponents<T>> law(p, curve, NormalizedComponents<T>{});
      const auto [gI, gII] = energies(law, beta);
      CHECK(gI / GI + gII / GII == Approx(1).epsilon(0.005));
      const CohesiveLaw<T, ExponentialTslc<T>, Mat186MixedMode<T>> card(p, curve, Mat186MixedMode<T>(1, T(2)));
      CHECK(card.ultimate_separation(T(beta)) == Approx(law.ultimate_separation(T(beta))).epsilon(4 * eps<T>));
    }
  }
}

TEMPLATE_TEST_CASE("energy: unloading and reloading below the previous maximum dissipate nothing", "[cohesive][energy]",
                   float, double) {
  using T = TestType;
  const auto p = rubble_parameters<T>();
  const CohesiveLaw<T, TabulatedTslc<T>, BenzeggaghKenane<T>> law(p, paper_curve<T>(), BenzeggaghKenane<T>(T(1.45)));
  const Vec3<T> dir = Vec3<T>(T(0.3), T(0.2), T(1)).normalized();
  const T L = law.ultimate_separation(std::hypot(dir[0], dir[1]) / dir[2]);
  const int n = 4000;
  CohesiveState<T> st{};
  // load to lambda = 0.4
  Tally t = walk(law, st, [&](int i) -> Vec3<T> { return dir * (T(0.4) * L * T(i) / T(n)); }, n);
  const double dissipated_at_peak = t.dissipated;
  CHECK(double(st.lambda_max) == Approx(0.4).epsilon(64 * eps<T>));
  const auto at_peak = law.update(st, dir * (T(0.4) * L));
  // unload to zero and reload, twice, with a closing (compressive) excursion in between
  for (int cycle = 0; cycle < 2; ++cycle) {
    const double before = t.dissipated, work_before = t.work();
    t = walk(law, st, [&](int i) -> Vec3<T> { return dir * (T(0.4) * L * T(n - i) / T(n)); }, n, t);
    // on the way down the traction follows the secant: half the separation, half the traction
    const auto half = law.update(st, dir * (T(0.2) * L));
    CHECK((half.traction - at_peak.traction / 2).norm() <= 64 * eps<T> * at_peak.traction.norm());
    CHECK(half.dissipated == T(0));
    const auto closed = law.update(st, Vec3<T>(0, 0, T(-0.1) * L));
    CHECK(closed.state.lambda_max == st.lambda_max);
    CHECK(closed.dissipated == T(0));
    t = walk(law, st, [&](int i) -> Vec3<T> { return dir * (T(0.4) * L * T(i) / T(n)); }, n, t);
    CHECK(t.dissipated == before); // exactly nothing new
    // the cycle is elastic: the work over it vanishes (trapezoid on a linear path is exact)
    CHECK(std::abs(t.work() - work_before) <= 1e-3 * dissipated_at_peak + 1e4 * double(eps<T>) * work_before);
  }
  CHECK(double(st.lambda_max) == Approx(0.4).epsilon(64 * eps<T>));
  // then to failure: the total is the mixed-mode energy G_I + G_II of the one-shot path
  t = walk(law, st, [&](int i) -> Vec3<T> { return dir * (T(0.4) * L + T(0.61) * L * T(i) / T(n)); }, n, t);
  CHECK(t.failed);
  CohesiveState<T> fresh{};
  const Tally once = walk(law, fresh, [&](int i) -> Vec3<T> { return dir * (T(1.01) * L * T(i) / T(2 * n)); }, 2 * n);
  CHECK(t.dissipated == Approx(once.dissipated).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-9));
  CHECK(t.work() == Approx(once.work()).epsilon(0.005));
}

TEMPLATE_TEST_CASE("irreversibility: lambda_max and the secant never recover", "[cohesive]", float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  const CohesiveLaw<T, BilinearTslc<T>> law(p, BilinearTslc<T>(T(0.05)));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  CohesiveState<T> st{};
  T secant_prev = law.normal_stiffness();
  bool monotone = true, energy_ok = true;
  for (int k = 0; k < 3000 && !st.failed; ++k) {
    // a random walk in separation space with a slow opening drift
    const Vec3<T> d(T(u(rng)) * law.delta_II_F() * T(0.6), T(u(rng)) * law.delta_II_F() * T(0.6),
                    T(u(rng) + 0.0004 * k) * law.delta_I_F() * T(0.5));
    const auto r = law.update(st, d);
    REQUIRE(r.status == Status::ok);
    monotone = monotone && r.state.lambda_max >= st.lambda_max;
    energy_ok = energy_ok && r.dissipated >= T(0) && r.stored >= T(0);
    // the normal secant t_3/delta_3 (pure opening probe) never stiffens
    const auto probe = law.update(r.state, Vec3<T>(0, 0, T(1e-6) * law.delta_I_F()));
    const T secant = probe.traction[2] / (T(1e-6) * law.delta_I_F());
    monotone = monotone && secant <= secant_prev * (1 + 64 * eps<T>);
    secant_prev = secant;
    st = r.state;
  }
  CHECK(monotone);
  CHECK(energy_ok);
}

TEMPLATE_TEST_CASE("compression: a penalty resists closing and causes no damage", "[cohesive]", float, double) {
  using T = TestType;
  auto p = rubble_parameters<T>();
  const CohesiveLaw<T, TabulatedTslc<T>> law(p, paper_curve<T>());
  p.stfsf = T(1.5);
  const CohesiveLaw<T, TabulatedTslc<T>> stiff(p, paper_curve<T>());
  for (T f : {T(-1e-3), T(-0.5), T(-20)}) {
    const Vec3<T> d(0, 0, f * law.delta_I_F());
    const auto r = law.update({}, d);
    CHECK(r.traction[2] == Approx(law.normal_stiffness() * d[2]).epsilon(8 * eps<T>));
    CHECK(r.state.lambda_max == T(0));
    CHECK(!r.state.failed);
    CHECK(r.dissipated == T(0));
    CHECK(r.stored == Approx(law.normal_stiffness() * d[2] * d[2] / 2).epsilon(8 * eps<T>));
    CHECK(stiff.update({}, d).traction[2] == Approx(T(2.5) * r.traction[2]).epsilon(8 * eps<T>));
  }
  // the penalty is not damaged: after softening in opening, closing is as stiff as before
  const auto soft = law.update({}, Vec3<T>(0, 0, T(0.6) * law.delta_I_F()));
  const auto closing = law.update(soft.state, Vec3<T>(0, 0, T(-0.1) * law.delta_I_F()));
  CHECK(closing.traction[2] == Approx(T(-0.1) * law.delta_I_F() * law.normal_stiffness()).epsilon(8 * eps<T>));
  // shear under compression is pure mode II
  const T slip = T(0.3) * law.delta_II_F();
  const auto sc = law.update({}, Vec3<T>(slip, 0, T(-0.2) * law.delta_I_F()));
  CHECK(sc.lambda == Approx(0.3).epsilon(8 * eps<T>));
  CHECK(sc.traction[0] == Approx(law.update({}, Vec3<T>(slip, 0, 0)).traction[0]).epsilon(4 * eps<T>));
}

TEMPLATE_TEST_CASE("extremes: zero, exactly delta^F, far beyond, sign reversals, beta limits, NaN", "[cohesive][extremes]",
                   float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  const CohesiveLaw<T, ExponentialTslc<T>, PowerLawMixedMode<T>> law(p, ExponentialTslc<T>(T(0.01), T(4)),
                                                                     PowerLawMixedMode<T>(T(2)));
  // zero separation
  const auto z = law.update({}, Vec3<T>::Zero());
  CHECK(z.status == Status::ok);
  CHECK(z.traction == Vec3<T>::Zero());
  CHECK(z.lambda == T(0));
  CHECK(z.state.lambda_max == T(0));
  CHECK(z.dissipated == T(0));
  // exactly at delta^F in one step: failed, no traction, all of G dissipated at once
  const auto at = law.update({}, Vec3<T>(0, 0, law.delta_I_F()));
  CHECK(at.state.failed);
  CHECK(at.state.lambda_max == T(1));
  CHECK(at.traction == Vec3<T>::Zero());
  CHECK(at.dissipated == Approx(p.G_I).epsilon(16 * eps<T>));
  // just below: not failed, a tiny traction
  const auto below = law.update({}, Vec3<T>(0, 0, law.delta_I_F() * (1 - 64 * eps<T>)));
  CHECK(!below.state.failed);
  CHECK(below.traction[2] >= T(0));
  CHECK(below.traction[2] < T(1e-3) * p.normal_strength);
  // far beyond, up to the largest representable separation: failed, finite, G once
  for (T far : {T(10) * law.delta_I_F(), T(1e20), std::numeric_limits<T>::max()}) {
    const auto r = law.update({}, Vec3<T>(far, -far, far));
    CHECK(r.state.failed);
    CHECK(r.traction == Vec3<T>::Zero());
    CHECK(std::isfinite(r.dissipated));
    CHECK(r.dissipated > T(0));
  }
  // a failed bond stays failed and carries nothing, whatever comes
  const auto after = law.update(at.state, Vec3<T>(0, 0, T(0.1) * law.delta_I_F()));
  CHECK(after.state.failed);
  CHECK(after.traction == Vec3<T>::Zero());
  CHECK(after.dissipated == T(0));
  // sign reversals: the tangential traction is odd in the slip, the normal one opens/closes
  const Vec3<T> d(T(0.2) * law.delta_II_F(), T(-0.1) * law.delta_II_F(), T(0.3) * law.delta_I_F());
  const auto a = law.update({}, d);
  const auto b = law.update({}, Vec3<T>(-d[0], -d[1], d[2]));
  CHECK(b.traction[0] == -a.traction[0]);
  CHECK(b.traction[1] == -a.traction[1]);
  CHECK(b.traction[2] == a.traction[2]);
  CHECK(b.lambda == a.lambda);
  const auto c = law.update(a.state, Vec3<T>(d[0], d[1], -d[2]));
  CHECK(c.traction[2] < T(0));
  CHECK(c.state.lambda_max == a.state.lambda_max); // closing never damages
  // beta -> 0 and beta -> inf: delta^F(beta) reaches the single-mode values continuously
  CHECK(law.ultimate_separation(T(0)) == Approx(law.delta_I_F()).epsilon(8 * eps<T>));
  CHECK(law.ultimate_separation(std::numeric_limits<T>::infinity()) == Approx(law.delta_II_F()).epsilon(8 * eps<T>));
  CHECK(law.ultimate_separation(T(1e-4)) == Approx(law.delta_I_F()).epsilon(1e-6));
  CHECK(law.ultimate_separation(T(1e4)) == Approx(law.delta_II_F()).epsilon(1e-6));
  // continuity: on a log grid of beta, consecutive values differ by at most the step times the
  // largest log-slope |d ln delta^F / d ln beta| <= 2 of the power law (factor 1.25 for rounding)
  const int steps = 4000;
  const double dlog = std::log(10.0) * 8.0 / steps;
  double prev = double(law.ultimate_separation(T(1e-4)));
  double max_jump = 0;
  for (int i = 1; i <= steps; ++i) {
    const double beta = std::pow(10.0, -4.0 + 8.0 * i / steps);
    const double v = double(law.ultimate_separation(T(beta)));
    max_jump = std::max(max_jump, std::abs(std::log(v / prev)));
    prev = v;
  }
  CHECK(max_jump <= 2.5 * dlog);
  // tractions too: a tiny slip next to pure opening, a tiny opening next to pure slip
  const T s0 = T(0.4) * law.delta_I_F();
  const auto pureI = law.update({}, Vec3<T>(0, 0, s0));
  const auto nearI = law.update({}, Vec3<T>(T(1e-6) * s0, 0, s0));
  CHECK(nearI.traction[2] == Approx(pureI.traction[2]).epsilon(1e-5));
  const T s1 = T(0.4) * law.delta_II_F();
  const auto pureII = law.update({}, Vec3<T>(s1, 0, 0));
  const auto nearII = law.update({}, Vec3<T>(s1, 0, T(1e-6) * s1));
  CHECK(nearII.traction[0] == Approx(pureII.traction[0]).epsilon(1e-5));
  // NaN and Inf: status, state unchanged, no traction
  const CohesiveState<T> st{T(0.3), false};
  for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
    for (int k = 0; k < 3; ++k) {
      Vec3<T> v = d;
      v[k] = bad;
      const auto r = law.update(st, v);
      CHECK(r.status == Status::non_finite_input);
      CHECK(r.state.lambda_max == st.lambda_max);
      CHECK(r.state.failed == st.failed);
      CHECK(r.traction == Vec3<T>::Zero());
      CHECK(r.dissipated == T(0));
    }
    const auto rs = law.update(CohesiveState<T>{bad, false}, d);
    CHECK(rs.status == Status::non_finite_input);
    const auto rb = law.update(st, d, bad);
    CHECK(rb.status == Status::non_finite_input);
    CHECK(rb.state.lambda_max == st.lambda_max);
  }
}

TEMPLATE_TEST_CASE("bond form: forces and energies scale with the mid-plane area", "[cohesive]", float, double) {
  using T = TestType;
  const CohesiveLaw<T, TabulatedTslc<T>> law(rubble_parameters<T>(), paper_curve<T>());
  const T area = T(0.2 * 0.19); // one 200 x 190 mm face of a Table 9 element
  const Vec3<T> d(T(1e-5), T(2e-5), T(1.5e-4));
  const auto r = law.update({}, d);
  const auto b = law.update({}, d, area);
  CHECK(b.status == Status::ok);
  CHECK((b.force - area * r.traction).norm() == T(0));
  CHECK(b.dissipated == area * r.dissipated);
  CHECK(b.stored == area * r.stored);
  CHECK(b.state.lambda_max == r.state.lambda_max);
}

TEMPLATE_TEST_CASE("bad parameters name themselves", "[cohesive][errors]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  auto name_of = [](auto&& make) { return test::parameter_named_by(make); };
  const BilinearTslc<T> curve(T(0.01));
  auto law_with = [&](CohesiveParameters<T> p) { return name_of([&] { CohesiveLaw<T, BilinearTslc<T>>(p, curve); }); };
  const CohesiveParameters<T> ok{T(1e5), T(1e5), T(5), T(5)};
  CHECK(law_with(ok) == "no error");
  for (T bad : {T(0), T(-1), nan}) {
    auto p = ok;
    p.normal_strength = bad;
    CHECK(law_with(p) == "T");
    p = ok;
    p.shear_strength = bad;
    CHECK(law_with(p) == "S");
    p = ok;
    p.G_I = bad;
    CHECK(law_with(p) == "G_I");
    p = ok;
    p.G_II = bad;
    CHECK(law_with(p) == "G_II");
  }
  auto p = ok;
  p.stfsf = T(-0.5);
  CHECK(law_with(p) == "STFSF");
  CHECK(name_of([] { PowerLawMixedMode<T>(T(0)); }) == "XMU");
  CHECK(name_of([] { PowerLawMixedMode<T>(T(-1)); }) == "XMU");
  CHECK(name_of([] { BenzeggaghKenane<T>(T(0)); }) == "eta");
  CHECK(name_of([] { Mat186MixedMode<T>(0, T(0)); }) == "XMU");
  CHECK(name_of([&] { Mat186MixedMode<T>(0, nan); }) == "XMU");
  CHECK(name_of([] { Mat186MixedMode<T>(2, T(1)); }) == "TES");
  CHECK(name_of([] { Mat186MixedMode<T>(1, T(-2)); }) == "no error");
}

namespace {
/// "How do I add my own curve?": a user's policy is any type with these five members. This one
/// is a smooth cubic rise-and-fall t = 27/4 lambda (1 - lambda)^2 (peak 1 at lambda = 1/3),
/// area 27/4 * 1/12 = 9/16, written in a few lines and used unchanged by the cohesive law.
// --8<-- [start:curve] (docs/extending.md shows this block)
template <class T> struct CubicTslc {
  using scalar_type = T;
  T value(T l) const noexcept {
    l = l < T(0) ? T(0) : (l > T(1) ? T(1) : l);
    return T(27) / T(4) * l * (1 - l) * (1 - l);
  }
  T integral(T l) const noexcept { // 27/4 (l^2/2 - 2 l^3/3 + l^4/4)
    l = l < T(0) ? T(0) : (l > T(1) ? T(1) : l);
    return T(27) / T(4) * (l * l / 2 - T(2) * l * l * l / 3 + l * l * l * l / 4);
  }
  T area() const noexcept { return T(9) / T(16); }
  T initial_slope() const noexcept { return T(27) / T(4); }
  T onset() const noexcept { return T(1) / T(3); }
};
// --8<-- [end:curve]
struct NotACurve {
  using scalar_type = double;
  double value(double) const noexcept { return 0; }
};
/// The cubic at twice the height: peak 2, so the strengths would silently double.
template <class T> struct TallCubic : CubicTslc<T> {
  T value(T l) const noexcept { return 2 * CubicTslc<T>::value(l); }
};
} // namespace

static_assert(TractionSeparation<CubicTslc<double>>);
static_assert(!TractionSeparation<NotACurve>); // no integral/area/...: rejected at compile time
// a cohesive law is a bond law: history in, history out, for a separation (and an area)
static_assert(BondLaw<CohesiveLaw<double, CubicTslc<double>>, Vec3<double>>);
static_assert(BondLaw<CohesiveLaw<float, BilinearTslc<float>>, Vec3<float>, float>);
static_assert(!BondLaw<CohesiveLaw<double, CubicTslc<double>>, double>); // a scalar is no separation
static_assert(MixedModeLaw<PowerLawMixedMode<float>, float> && MixedModeLaw<NormalizedComponents<double>, double>);

TEMPLATE_TEST_CASE("a user's own curve policy plugs in and dissipates G", "[cohesive][energy][policy]", float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  const CohesiveLaw<T, CubicTslc<T>> law(p, CubicTslc<T>{});
  CHECK(law.delta_I_F() == Approx(p.G_I / (T(9) / T(16) * p.normal_strength)).epsilon(4 * eps<T>));
  const int n = 20000;
  CohesiveState<T> st{};
  const Tally t = walk(law, st, [&](int i) { return Vec3<T>(0, 0, T(1.001) * law.delta_I_F() * T(i) / T(n)); }, n);
  CHECK(t.failed);
  CHECK(t.work() == Approx(p.G_I).epsilon(0.005));
  CHECK(t.dissipated == Approx(p.G_I).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-9));
}

TEMPLATE_TEST_CASE("a curve must be normalized to its peak: t(onset) = 1", "[cohesive][policy]", float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  CHECK(CubicTslc<T>{}.value(CubicTslc<T>{}.onset()) == Approx(1).epsilon(4 * eps<T>));
  CHECK_NOTHROW(CohesiveLaw<T, CubicTslc<T>>(p, CubicTslc<T>{}));
  CHECK_THROWS_AS((CohesiveLaw<T, TallCubic<T>>(p, TallCubic<T>{})), ParameterError);
}

TEMPLATE_TEST_CASE("below onset: TES = 1 is elastic on any loop, TES = 0 only on proportional paths",
                   "[cohesive][energy][mixed]", float, double) {
  using T = TestType;
  const auto p = unequal_parameters<T>();
  const BilinearTslc<T> curve(T(0.3));
  const CohesiveLaw<T, BilinearTslc<T>, NormalizedComponents<T>> tes1(p, curve, NormalizedComponents<T>{});
  const CohesiveLaw<T, BilinearTslc<T>, PowerLawMixedMode<T>> tes0(p, curve, PowerLawMixedMode<T>(T(1)));
  // a square loop in the (delta_1, delta_3) plane, well below the onset lambda_1 = 0.3
  auto loop = [](const auto& law) {
    const T a = T(0.1) * law.delta_I_F(), b = T(0.1) * law.delta_II_F();
    const Vec3<T> corners[5] = {{b, 0, a}, {2 * b, 0, a}, {2 * b, 0, 2 * a}, {b, 0, 2 * a}, {b, 0, a}};
    const int n = 400;
    CohesiveState<T> st{};
    Tally t = walk(law, st, [&](int i) { return corners[0] * (T(i) / T(n)); }, n); // in from the origin
    const double before = t.work(), stored = t.stored;
    for (int s = 0; s < 4; ++s)
      t = walk(law, st, [&](int i) { return corners[s] + (corners[s + 1] - corners[s]) * (T(i) / T(n)); }, n, t);
    CHECK(st.lambda_max < T(0.3)); // never left the elastic range
    CHECK(t.dissipated == 0.0);
    return std::abs(t.work() - before) / stored;
  };
  // constant stiffnesses: the trapezoid rule is exact on a linear field along straight segments
  CHECK(loop(tes1) <= 1e3 * double(eps<T>));
  // mixity-dependent stiffness T t'(0)/delta^F(beta): the loop does not close (documented)
  CHECK(loop(tes0) > 1e-3);
}
