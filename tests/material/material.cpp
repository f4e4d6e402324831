// Material<Elastic, Inelastic, Integrator>: the elastic-only composition, NaN/Inf handling, bad
// parameters, and the extremes matrix (every update finite, with a documented
// Status, and the input state back whenever the step was not taken).
#include "support.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

#include <map>
#include <vector>

using namespace icefrac;
using icefrac::test::eps;
using icefrac::test::diag;

namespace {
template <class T> bool same(const MaterialState<T>& a, const MaterialState<T>& b) {
  auto eq = [](const Sym6<T>& x, const Sym6<T>& y) {
    for (int k = 0; k < 6; ++k)
      if (!(x[k] == y[k]) && !(std::isnan(x[k]) && std::isnan(y[k]))) return false;
    return true;
  };
  return eq(a.stress, b.stress) && eq(a.plastic_strain, b.plastic_strain) &&
         (a.equivalent_plastic_strain == b.equivalent_plastic_strain ||
          (std::isnan(a.equivalent_plastic_strain) && std::isnan(b.equivalent_plastic_strain)));
}
template <class T> bool finite_state(const MaterialState<T>& s) {
  return s.stress.allFinite() && s.plastic_strain.allFinite() && std::isfinite(s.equivalent_plastic_strain);
}
} // namespace

TEMPLATE_TEST_CASE("Material<Elastic> is the elastic update", "[material]", float, double) {
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33));
  const Material mat(el);
  static_assert(std::is_same_v<decltype(mat), const Material<IsotropicElastic<T>>>);
  std::mt19937_64 rng(31);
  for (int n = 0; n < 200; ++n) {
    MaterialState<T> s;
    s.stress = test::random_sym6<T>(rng, T(1e6));
    const Sym6<T> de = test::random_sym6<T>(rng, T(1e-4));
    const auto r = mat.update_with_tangent(s, de, T(1e-3));
    CHECK(r.status == Status::ok);
    CHECK(r.state.stress == Sym6<T>(s.stress + el.stress_increment(de))); // bit for bit
    CHECK(r.tangent == el.stiffness());
    CHECK(r.dissipation == T(0));
  }
}

TEMPLATE_TEST_CASE("NaN or Inf input: Status::non_finite_input and the input state back", "[material]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33));
  const MohrCoulomb<T> mc(T(0.5e6), deg(T(30)));
  const MohrCoulomb<T, AbboSloan> mr(T(0.5e6), deg(T(30)));
  const Material m0(el);
  const Material m1(el, Perzyna(WithTensionCutoff(mc, T(0.4e6)), T(1e-9)));
  const Material m2(el, Perzyna(mr, T(1e-9)), ExplicitEuler{10});
  const Material m3(el, RateIndependent(mr));
  MaterialState<T> good;
  good.stress = diag<T>(T(-1e6), T(-2e6), T(-9e6));
  const Sym6<T> de = Sym6<T>::Constant(T(1e-4));
  for (T bad : {nan, inf, -inf}) {
    for (int where = 0; where < 4; ++where) {
      MaterialState<T> s = good;
      Sym6<T> d = de;
      T dt = T(1e-3);
      if (where == 0) s.stress[3] = bad;
      if (where == 1) d[1] = bad;
      if (where == 2) dt = bad;
      if (where == 3) s.plastic_strain[0] = bad;
      auto check = [&](const auto& mat, bool checks_plastic_strain) {
        if (where == 3 && !checks_plastic_strain) return; // the elastic update never reads it
        const auto r = mat.update(s, d, dt);
        CHECK(r.status == Status::non_finite_input);
        CHECK(same(r.state, s));
      };
      check(m0, false);
      check(m1, true);
      check(m2, true);
      check(m3, true);
    }
  }
}

TEMPLATE_TEST_CASE("Perzyna and flow-function parameters are validated", "[material]", float, double) {
  using T = TestType;
  const MohrCoulomb<T> mc(T(1e6), deg(T(30)));
  CHECK_THROWS_AS(Perzyna(mc, T(-1)), ParameterError);
  CHECK_THROWS_AS(Perzyna(mc, std::numeric_limits<T>::quiet_NaN()), ParameterError);
  CHECK_THROWS_AS(Perzyna(mc, std::numeric_limits<T>::infinity()), ParameterError);
  try {
    Perzyna(mc, T(-1));
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == "gamma");
  }
  CHECK_THROWS_AS(NormalizedPowerLaw<T>(T(0), T(2)), ParameterError);
  CHECK_THROWS_AS(NormalizedPowerLaw<T>(T(1), T(0.5)), ParameterError);
  CHECK_NOTHROW(Perzyna(mc, T(0)));
}

namespace {
/// The classes of updates that end not_converged or degenerate in the extremes matrix (README
/// "Extremes"): each is a limit of the method or of the scalar type, not a failure to look into.
enum class Extreme {
  none,            // ok, substepped, or a refusal that is expected (unstable_step of forward Euler)
  no_strength,     // rounded surface with phi <= 1e-8 and c <= 1e-12: a line along the hydrostatic
                   // axis; the return removes the deviator (degenerate)
  far_apex,        // rounded surface, phi = 1e-8, c = 1e9: the sharp (a = 0) apex at 1e17 Pa, where
                   // a 1e7 Pa deviator is below its rounding; the no-strength fallback (degenerate)
  flat_edge_float, // sharp surface, phi = 89 deg, float: the edge system's planes are parallel to
                   // 1 - sin(phi) = 1.5e-4, beyond float's resolution; hydrostatic fallback (degenerate)
  unexplained
};
struct ExtremeCase {
  bool rounded, cap;
  double phi, c, gamma_dt;
  int state, increment;
};
template <class T> Extreme classify(const ExtremeCase& k, Status st) {
  if (st != Status::not_converged && st != Status::degenerate) return Extreme::none;
  const bool tiny_phi = k.phi <= 1e-8, tiny_c = k.c <= 1e-12, flat = k.phi > 1.5;
  if (st == Status::degenerate && k.rounded && tiny_phi && tiny_c) return Extreme::no_strength;
  if (st == Status::degenerate && k.rounded && tiny_phi && k.c >= 1e9 && k.state == 3) return Extreme::far_apex;
  if (st == Status::degenerate && !k.rounded && flat && std::is_same_v<T, float>) return Extreme::flat_edge_float;
  return Extreme::unexplained;
}

template <class T, class M> void sweep(const M& mat, ExtremeCase k, const std::vector<MaterialState<T>>& states,
                                       const std::vector<Sym6<T>>& increments, const std::vector<T>& dts, T gamma,
                                       int& updates, int& refused, std::map<Extreme, int>& classes) {
  for (size_t si = 0; si < states.size(); ++si)
    for (size_t ii = 0; ii < increments.size(); ++ii)
      for (T dt : dts) {
        const auto& s = states[si];
        const auto r = mat.update_with_tangent(s, increments[ii], dt);
        ++updates;
        const bool documented = r.status == Status::ok || r.status == Status::substepped ||
                                r.status == Status::degenerate || r.status == Status::not_converged ||
                                r.status == Status::unstable_step || r.status == Status::out_of_range;
        CHECK(documented);
        CHECK(finite_state(r.state));
        CHECK(r.tangent.allFinite());
        CHECK(std::isfinite(r.dissipation));
        k.state = int(si);
        k.increment = int(ii);
        k.gamma_dt = double(gamma) * double(dt);
        ++classes[classify<T>(k, r.status)];
        if (!succeeded(r.status)) {
          ++refused;
          CHECK(same(r.state, s)); // a step not taken leaves the state as it was
        }
      }
}
} // namespace

TEMPLATE_TEST_CASE("extremes matrix: phi, c, gamma, dt, huge increments, apex, corners, hydrostatic axis", "[material][extremes]",
                   float, double) {
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  std::mt19937_64 rng(41);
  std::vector<Sym6<T>> increments{Sym6<T>::Zero()};
  for (T mag : {T(1e-6), T(1e-3), T(1e-1)}) increments.push_back(test::random_sym6<T>(rng, mag));
  increments.push_back(diag<T>(T(1e-1), T(1e-1), T(1e-1)));        // hydrostatic tension far past any apex
  increments.push_back(diag<T>(T(-1e-1), T(-1e-1), T(-1e-1)));     // hydrostatic compression
  increments.push_back(diag<T>(T(0.03), T(-0.015), T(-0.015)));    // along the TE meridian
  const std::vector<T> dts{T(0), T(1e-12), T(1e6)};
  int updates = 0, refused = 0;
  std::map<Extreme, int> classes;
  for (T phi : {T(0), T(1e-8), deg(T(30)), deg(T(89))})
    for (T c : {T(0), T(1e-12), T(1e9)}) {
      const MohrCoulomb<T> sharp(c, phi);
      const MohrCoulomb<T, AbboSloan> round(c, phi, Rounding<T>{deg(T(25)), T(0)});
      // states: zero, on the two Lode corners, on the hydrostatic axis at and beyond the apex
      const T apex = std::isfinite(sharp.apex_mean_stress()) ? sharp.apex_mean_stress() : T(1e9);
      std::vector<MaterialState<T>> states(7);
      states[1].stress = diag<T>(T(-1e6), T(-1e6), T(-5e6));
      states[2].stress = diag<T>(T(1e6), T(-2e6), T(-2e6));
      states[3].stress = diag<T>(apex, apex, apex);
      states[4].stress = diag<T>(T(2) * apex + T(1e6), T(2) * apex + T(1e6), T(2) * apex + T(1e6));
      states[5].stress = diag<T>(T(-3e7), T(-3e7), T(-3e7));
      states[6].stress = test::random_sym6<T>(rng, T(1e7));
      const ExtremeCase sharp_k{false, false, double(phi), double(c), 0, 0, 0}, round_k{true, false, double(phi), double(c), 0, 0, 0};
      ExtremeCase sharp_cap_k = sharp_k, round_cap_k = round_k;
      sharp_cap_k.cap = round_cap_k.cap = true;
      for (T gamma : {T(0), T(1e-20), T(1e20)}) {
        sweep<T>(Material(el, Perzyna(sharp, gamma)), sharp_k, states, increments, dts, gamma, updates, refused, classes);
        sweep<T>(Material(el, Perzyna(round, gamma)), round_k, states, increments, dts, gamma, updates, refused, classes);
        sweep<T>(Material(el, Perzyna(sharp, gamma), ExplicitEuler{10}), sharp_k, states, increments, dts, gamma, updates, refused,
                 classes);
        if (c > T(0) && phi > T(0)) {
          const T sT = std::min(T(0.5) * sharp.apex_mean_stress(), T(1e9));
          sweep<T>(Material(el, Perzyna(WithTensionCutoff(sharp, sT), gamma)), sharp_cap_k, states, increments, dts, gamma, updates,
                   refused, classes);
          sweep<T>(Material(el, Perzyna(WithTensionCutoff(round, sT), gamma)), round_cap_k, states, increments, dts, gamma, updates,
                   refused, classes);
        }
      }
      // the rate-independent limit: gamma dt = +inf
      sweep<T>(Material(el, RateIndependent(sharp)), sharp_k, states, increments, dts, std::numeric_limits<T>::infinity(), updates,
               refused, classes);
      sweep<T>(Material(el, RateIndependent(round)), round_k, states, increments, dts, std::numeric_limits<T>::infinity(), updates,
               refused, classes);
    }
  CHECK(updates > 10000);
  // forward Euler cannot take gamma = 1e20 steps: those must be refused, not returned wrong
  CHECK(refused > 0);
  // every not_converged or degenerate update belongs to a documented class
  CHECK(classes[Extreme::unexplained] == 0);
  CHECK(classes[Extreme::no_strength] > 0);
  if constexpr (std::is_same_v<T, float>)
    CHECK(classes[Extreme::flat_edge_float] > 0);
  else
    CHECK(classes[Extreme::flat_edge_float] == 0); // double resolves the phi = 89 deg edges
  // no class is not_converged any more (flat_cap, 14 in both types, is fixed: next test case),
  // so unexplained == 0 also says that no update of the matrix ends not_converged
  WARN("extremes: " << updates << " updates, " << refused << " refused; no_strength " << classes[Extreme::no_strength]
                     << ", far_apex " << classes[Extreme::far_apex] << ", flat_edge_float " << classes[Extreme::flat_edge_float]);
}

TEMPLATE_TEST_CASE("the rounded cone nearly parallel to the cap (phi = 89 deg) returns from 1e9 Pa outside", "[material][extremes]",
                   float, double) {
  // The extremes matrix's former flat_cap class: the cone is parallel to the cap plane to
  // 1 - sin(phi) = 1.5e-4 and the Newton on the cone + cap set diverged from the trial; it now
  // starts from the converged return of the largest subset already tried (smooth_return.hpp).
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  std::mt19937_64 rng(43);
  int returns = 0;
  for (T c : {T(1e-12), T(1e9)}) {
    const MohrCoulomb<T, AbboSloan> round(c, deg(T(89)), Rounding<T>{deg(T(25)), T(0)});
    const auto y = WithTensionCutoff(round, std::min(T(0.5) * round.apex_mean_stress(), T(1e9)));
    const Material ri(el, RateIndependent(y));
    for (T gamma_dt : {T(1e8), T(1e26)}) {
      const Material mat(el, Perzyna(y, T(1e20)));
      for (int n = 0; n < 20; ++n) {
        MaterialState<T> s;
        s.stress = test::random_sym6<T>(rng, T(1e7));
        const Sym6<T> de = test::random_sym6<T>(rng, T(1e-1));
        const Sym6<T> trial = s.stress + el.stress_increment(de);
        if (!(y.value(trial) > T(0))) continue; // a random increment may unload: nothing to return
        ++returns;
        const T size = trial.norm(); // ~1e9 Pa
        const auto r = mat.update_with_tangent(s, de, gamma_dt / T(1e20));
        const auto q = ri.update(s, de, T(1));
        REQUIRE(r.status == Status::ok);
        CHECK(r.plastic);
        CHECK(r.tangent.allFinite());
        // on the surface to the return's tolerance (256 eps of the trial's size); the overstress
        // Lambda / (gamma dt) is below 1e-8 Pa here
        CHECK(std::abs(y.value(r.state.stress)) <= T(256) * eps<T> * size);
        // and the rate-independent return of the same trial (gamma dt -> inf), to its rounding
        REQUIRE(q.status == Status::ok);
        CHECK((r.state.stress - q.state.stress).norm() <= T(1e3) * eps<T> * size);
      }
    }
  }
  CHECK(returns >= 40); // of 80 draws: the case is exercised, not skipped
}

TEMPLATE_TEST_CASE("explicit Euler with gamma = 1e20 over dt = 1e6 s is refused, implicit is rate-independent", "[material][extremes]",
                   float, double) {
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const MohrCoulomb<T> mc(T(0.5e6), deg(T(30)));
  MaterialState<T> s;
  s.stress = diag<T>(T(0), T(0), T(-5e6)); // uniaxial compression, well past sigma_c = 1.73 MPa
  const auto fe = Material(el, Perzyna(mc, T(1e20)), ExplicitEuler{100}).update(s, Sym6<T>::Zero(), T(1e6));
  CHECK(fe.status == Status::unstable_step);
  CHECK(same(fe.state, s));
  const auto be = Material(el, Perzyna(mc, T(1e20))).update(s, Sym6<T>::Zero(), T(1e6));
  const auto ri = Material(el, RateIndependent(mc)).update(s, Sym6<T>::Zero(), T(1e6));
  CHECK(be.status == Status::ok);
  CHECK((be.state.stress - ri.state.stress).norm() <= 1e3 * eps<T> * T(5e6));
  CHECK(std::abs(mc.value(be.state.stress)) <= 1e3 * eps<T> * T(5e6));
}
