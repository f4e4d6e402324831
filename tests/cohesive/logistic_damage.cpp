// Logistic damage, seed 001 eq 12-13 with the missing "- 1" restored, and its regularization.
#include "support.hpp"

#include <icefrac/cohesive/logistic_damage.hpp>

#include <string>

using namespace icefrac;
using icefrac::test::eps;

TEMPLATE_TEST_CASE("seed 001 eq 13 (corrected): zero at onset, d_max at infinity, eq 13 term by term", "[cohesive][logistic]",
                   float, double) {
  using T = TestType;
  const T Tx = T(0.062e6), C = T(5e-5); // C (t - T) = 1 at 20 kPa above onset
  for (T D : {T(0.5), T(1), T(4)}) {
    const LogisticDamage<T> law(Tx, C, D, T(0.99));
    CHECK(law.damage(Tx) == T(0));
    CHECK(law.damage(Tx - T(1e3)) == T(0));
    CHECK(law.damage(T(0)) == T(0));
    CHECK(law.damage(Tx + T(1e7)) == Approx(0.99).epsilon(4 * eps<T>));
    T prev = T(0);
    bool monotone = true;
    for (int i = 1; i <= 400; ++i) {
      const T t = Tx + T(250) * T(i);
      const T d = law.damage(t);
      // eq 13 as the paper meant it, evaluated in long double straight from the formula
      const long double x = (long double)C * ((long double)t - (long double)Tx);
      const long double ref = 0.99L / D * ((1 + (long double)D) / (1 + D * std::exp(-x)) - 1);
      CHECK(double(d) == Approx(double(ref)).epsilon(16 * eps<T>));
      monotone = monotone && d >= prev && d < T(0.99);
      prev = d;
    }
    CHECK(monotone);
    // the formula as printed (no "- 1") is not zero at onset: d(T) = d_max/D
    const double printed_at_onset = 0.99 / double(D) * ((1 + double(D)) / (1 + double(D)));
    CHECK(printed_at_onset > 0.1);
  }
  // D = 1: d = d_max tanh(C (t - T)/2)
  const LogisticDamage<T> one(Tx, C);
  for (T x : {T(0.01), T(0.5), T(2), T(10)})
    CHECK(one.damage(Tx + x / C) == Approx(0.99 * std::tanh(double(x) / 2)).epsilon(16 * eps<T>));
}

TEMPLATE_TEST_CASE("logistic damage: inverse and derivative", "[cohesive][logistic]", float, double) {
  using T = TestType;
  const LogisticDamage<T> law(T(0.034e6), T(1e-4), T(2), T(0.99));
  for (T d : {T(1e-4), T(0.1), T(0.5), T(0.9), T(0.98)}) {
    const T t = law.traction_at(d);
    // t carries a rounding of eps t, which moves d by eps t d'(t): relative to d that is large
    // just above onset (t - T small); plus a few eps from the formulas themselves
    const T tol = 64 * eps<T> + 4 * eps<T> * t * law.derivative(t) / d;
    CHECK(law.damage(t) == Approx(d).epsilon(tol));
  }
  CHECK(law.traction_at(T(0)) == law.threshold());
  CHECK(std::isinf(law.traction_at(T(0.99))));
  for (int i = 1; i < 50; ++i) {
    const double t = 0.034e6 + 600.0 * i;
    const double h = std::is_same_v<T, float> ? 50.0 : 1.0; // O(h^2 d''') truncation vs eps/h rounding
    const double fd = (double(law.damage(T(t + h))) - double(law.damage(T(t - h)))) / (2 * h);
    CHECK(double(law.derivative(T(t))) == Approx(fd).epsilon(std::is_same_v<T, float> ? 2e-2 : 1e-6));
  }
  CHECK(law.derivative(T(0)) == T(0));
}

TEMPLATE_TEST_CASE("seed 001 eq 12: damaged traction, damage never heals", "[cohesive][logistic]", float, double) {
  using T = TestType;
  const LogisticDamage<T> law(T(0.062e6), T(5e-5));
  LogisticDamageState<T> s{};
  T dmax_seen = T(0);
  bool ok = true;
  // traction up, down, up further, down
  for (T t : {T(0), T(0.05e6), T(0.08e6), T(0.1e6), T(0.07e6), T(0), T(0.09e6), T(0.12e6), T(0.03e6)}) {
    const auto r = law.update(s, t);
    ok = ok && r.status == Status::ok && r.state.damage >= s.damage;
    dmax_seen = std::max(dmax_seen, law.damage(t));
    CHECK(r.state.damage == dmax_seen);
    CHECK(r.traction == Approx((1 - r.state.damage) * t).epsilon(2 * eps<T>));
    s = r.state;
  }
  CHECK(ok);
  CHECK(s.damage == law.damage(T(0.12e6)));
  // NaN and Inf: status, state unchanged
  for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
    const auto r = law.update(s, bad);
    CHECK(r.status == Status::non_finite_input);
    CHECK(r.state.damage == s.damage);
    CHECK(law.update({bad}, T(1e5)).status == Status::non_finite_input);
  }
}

TEMPLATE_TEST_CASE("regularization by L_eqv: the damage-opening curve beyond onset does not depend on the element size",
                   "[cohesive][logistic]", float, double) {
  using T = TestType;
  const T E = T(1864e6), Tx = T(0.062e6), C = T(2e-4);
  const T L_ref = equivalent_length(T(0.2 * 0.2 * 0.19)); // Table 9's 200 x 200 x 190 mm element
  CHECK(L_ref == Approx(std::cbrt(0.2 * 0.2 * 0.19)).epsilon(4 * eps<T>));
  const LogisticDamage<T> base(Tx, C);
  const CrackBandRegularization<T> band(L_ref);
  // at the reference size the law is unchanged
  CHECK(regularized(base, band, L_ref).rate() == Approx(C).epsilon(2 * eps<T>));
  // the damage at a given opening beyond onset, delta - delta_T with delta_T = T L / E
  auto damage_at = [&](const LogisticDamage<T>& law, T L, T opening_beyond) {
    const T delta = Tx * L / E + opening_beyond;
    return law.damage(E * delta / L); // nominal traction from the element strain
  };
  for (T L : {T(0.5) * L_ref, T(2) * L_ref, T(5) * L_ref}) {
    const auto reg = regularized(base, band, L);
    const auto raw = regularized(base, NoRegularization{}, L);
    CHECK(raw.rate() == C);
    double worst_reg = 0, worst_raw = 0;
    for (int i = 1; i <= 50; ++i) {
      const T w = T(2e-6) * T(i); // opening beyond onset [m]
      const double ref = double(damage_at(base, L_ref, w));
      worst_reg = std::max(worst_reg, std::abs(double(damage_at(reg, L, w)) - ref));
      worst_raw = std::max(worst_raw, std::abs(double(damage_at(raw, L, w)) - ref));
    }
    // rounding: the opening is a small difference of delta and delta_T (~1e-5 m each)
    CHECK(worst_reg <= (std::is_same_v<T, float> ? 1e-4 : 1e-10));
    CHECK(worst_raw > 0.02); // without it the damage at the same opening changes with L
  }
}

TEMPLATE_TEST_CASE("logistic damage rejects bad parameters naming them", "[cohesive][logistic][errors]", float, double) {
  using T = TestType;
  auto name_of = [](auto&& make) { return test::parameter_named_by(make); };
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK(name_of([] { LogisticDamage<T>(T(-1), T(1e-4)); }) == "T");
  CHECK(name_of([&] { LogisticDamage<T>(nan, T(1e-4)); }) == "T");
  CHECK(name_of([] { LogisticDamage<T>(T(1e5), T(0)); }) == "C");
  CHECK(name_of([] { LogisticDamage<T>(T(1e5), T(1e-4), T(0)); }) == "D");
  CHECK(name_of([] { LogisticDamage<T>(T(1e5), T(1e-4), T(1), T(0)); }) == "d_max");
  CHECK(name_of([] { LogisticDamage<T>(T(1e5), T(1e-4), T(1), T(1.01)); }) == "d_max");
  CHECK(name_of([] { LogisticDamage<T>(T(1e5), T(1e-4), T(1), T(1)); }) == "no error");
  CHECK(name_of([] { CrackBandRegularization<T>(T(0)); }) == "L_ref");
  CHECK(name_of([] { equivalent_length(T(-1)); }) == "volume");
  const LogisticDamage<T> law(T(1e5), T(1e-4));
  CHECK(name_of([&] { regularized(law, NoRegularization{}, T(0)); }) == "L_eqv");
}

TEMPLATE_TEST_CASE("logistic damage: a state outside [0, 1] is refused and kept", "[cohesive][logistic][extremes]", float,
                   double) {
  using T = TestType;
  const LogisticDamage<T> law(T(0.034e6), T(1e-4), T(2), T(0.99));
  for (T bad : {T(-0.5), T(1.5)}) {
    const auto r = law.update(LogisticDamageState<T>{bad}, T(1e5));
    CHECK(r.status == Status::out_of_range);
    CHECK(r.state.damage == bad);
    CHECK(r.traction == T(0));
  }
  // the bounds themselves are damages: 1 is a fully broken element, traction (1 - 1) t = 0
  const auto full = law.update(LogisticDamageState<T>{T(1)}, T(1e5));
  CHECK(full.status == Status::ok);
  CHECK(full.traction == T(0));
  test::require_parameter_error([] { LogisticDamage<T>(T(1e30), T(1e-4)); }, "T");
}
