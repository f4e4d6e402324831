// Properties of the CPM bond law (docs/cpm.md, steps 2-11), its damage functions, extremes and bad
// parameters. Reference values come from the equations, never from the kernel's own output.
#include "support.hpp"

#include <icefrac/bond/cpm.hpp>
#include <icefrac/bond/cpm_ice.hpp>
#include <icefrac/concepts/bond.hpp>

#include <random>
#include <string>
#include <vector>

using namespace icefrac;
using icefrac::test::eps;

// a CPM bond is a bond law: history in, history out, for a normal strain and a shear strain vector
static_assert(BondLaw<CpmBond<double>, double, Vec3<double>>);
static_assert(BondLaw<CpmBond<float, LinearDamage, ReturnMappingPlasticStrain>, float, Vec3<float>>);
static_assert(!BondLaw<CpmBond<double>, Vec3<double>>); // a separation alone is not its kinematics

namespace {

template <class T> CpmMaterial<T> ice(T xi = T(0)) {
  auto m = grinevich2023_ice<T>();
  m.equiv_strain_shear_contrib = xi;
  return m;
}

/// A random walk in (epsN, epsT) that loads, unloads, reverses and compresses.
template <class T> std::vector<std::pair<T, Vec3<T>>> random_path(unsigned seed, int steps, T amplitude) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::pair<T, Vec3<T>>> path;
  double en = 0;
  Eigen::Vector3d et = Eigen::Vector3d::Zero();
  for (int i = 0; i < steps; ++i) {
    en += 0.08 * double(amplitude) * n(rng) + 0.01 * double(amplitude); // drifts into tension
    for (int k = 0; k < 3; ++k) et[k] += 0.05 * double(amplitude) * n(rng);
    path.emplace_back(T(en), et.cast<T>());
  }
  return path;
}

template <class T> T yield_radius(const CpmBond<T>& law, T omega, T sigma_n) {
  return std::max(T(0), law.cohesion() * (T(1) - omega) - sigma_n * law.tan_friction_angle());
}

} // namespace

TEMPLATE_TEST_CASE("damage functions: value, derivative by finite differences, inverse", "[bond][cpm]", float, double) {
  using T = TestType;
  const T e0 = T(1e-3), ef = T(1.1e-3);
  // the onset: no damage below eps0, zero damage at eps0
  CHECK(cpm_exponential_damage(T(0.5e-3), e0, ef) == 0);
  CHECK(cpm_exponential_damage(e0, e0, ef) == 0);
  CHECK(cpm_linear_damage(e0, e0, ef) == 0);
  CHECK(cpm_exponential_damage_derivative(T(0.5e-3), e0, ef) == 0);
  // the linear law reaches 1 at eps_f (full loss of stress: (1 - omega) E kappa = 0)
  CHECK(cpm_linear_damage(ef, e0, ef) == Approx(1).epsilon(8 * eps<T>));
  // the exponential law: 1 - omega = (eps0/kappa) exp(-(kappa - eps0)/eps_f) term by term
  for (T k : {T(1.05e-3), T(2e-3), T(1e-2)}) {
    const T expected = T(1) - (e0 / k) * std::exp(-(k - e0) / ef);
    CHECK(cpm_exponential_damage(k, e0, ef) == Approx(expected).epsilon(4 * eps<T>));
  }
  // derivative against central differences: error h^2 g'''/6 + eps/h, h ~ cbrt(eps) kappa
  for (T k : {T(1.01e-3), T(1.5e-3), T(3e-3), T(8e-3)}) {
    const T h = std::cbrt(eps<T>) * k;
    for (int law = 0; law < 2; ++law) {
      const auto g = [&](T x) { return law ? cpm_linear_damage(x, e0, ef) : cpm_exponential_damage(x, e0, ef); };
      const T d = law ? cpm_linear_damage_derivative(k, e0, ef) : cpm_exponential_damage_derivative(k, e0, ef);
      const T fd = (g(k + h) - g(k - h)) / (T(2) * h);
      INFO("law " << law << " kappa " << k);
      // rounding of g (|g| <= 1) over 2h, plus the h^2 truncation (relative (h/k)^2 for these laws)
      CHECK(std::abs(d - fd) <= T(4) * eps<T> / h + T(10) * (h / k) * (h / k) * std::abs(d));
    }
  }
  // the inverse inverts: g(g^-1(omega)) = omega and g^-1(g(kappa)) = kappa
  for (T w : {T(0), T(1e-6), T(0.1), T(0.5), T(0.9), T(0.999), T(0.999999)}) {
    INFO("omega " << w);
    const T ke = cpm_exponential_damage_inverse(w, e0, ef);
    CHECK(ke >= e0);
    CHECK(cpm_exponential_damage(ke, e0, ef) == Approx(w).margin(8 * eps<T>));
    const T kl = cpm_linear_damage_inverse(w, e0, ef);
    CHECK(cpm_linear_damage(kl, e0, ef) == Approx(w).margin(8 * eps<T>));
  }
  for (T k : {T(1.2e-3), T(4e-3), T(8e-3)}) {
    // kappa recovered to the conditioning of g: omega is rounded (absolute eps), so
    // d kappa = d omega / g'(kappa), plus the inverse's own rounding of kappa
    const T w = cpm_exponential_damage(k, e0, ef);
    const T dk = T(2) * eps<T> / cpm_exponential_damage_derivative(k, e0, ef) + T(8) * eps<T> * k;
    CHECK(std::abs(cpm_exponential_damage_inverse(w, e0, ef) - k) <= dk);
    CHECK(cpm_linear_damage_inverse(cpm_linear_damage(k, e0, ef), e0, ef) == Approx(k).epsilon(16 * eps<T>));
  }
  CHECK(std::isinf(cpm_exponential_damage_inverse(T(1), e0, ef)));
  CHECK(std::isnan(cpm_exponential_damage_inverse(std::numeric_limits<T>::quiet_NaN(), e0, ef)));
  // the policies forward to the same functions
  CHECK(ExponentialDamage::damage(T(2e-3), e0, ef) == cpm_exponential_damage(T(2e-3), e0, ef));
  CHECK(LinearDamage::inverse(T(0.3), e0, ef) == cpm_linear_damage_inverse(T(0.3), e0, ef));
}

TEMPLATE_TEST_CASE("omega stays in [0, 1] and never decreases, kappa never decreases", "[bond][cpm]", float, double) {
  using T = TestType;
  for (T xi : {T(0), T(2)}) {
    const auto law = CpmBond<T>::make(ice<T>(xi));
    for (unsigned seed = 1; seed <= 5; ++seed) {
      CpmState<T> s;
      for (const auto& [en, et] : random_path<T>(seed, 400, T(1e-3))) {
        const auto r = law.update(s, en, et);
        REQUIRE(r.status == Status::ok);
        CHECK(r.state.omega >= s.omega);
        CHECK(r.state.kappa >= s.kappa);
        CHECK(r.state.omega >= T(0));
        CHECK(r.state.omega <= T(1));
        // omega is always g(kappa): the stored value is the law's value
        CHECK(r.state.omega == Approx(law.damage(r.state.kappa)).margin(4 * eps<T>));
        s = r.state;
      }
    }
  }
}

TEMPLATE_TEST_CASE("unloading is secant to the origin, compression is undamaged", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>());
  const T E = law.young();
  for (T peak : {T(1.05e-3), T(1.5e-3), T(3e-3)}) {
    auto s = law.update(CpmState<T>{}, peak, Vec3<T>::Zero()).state;
    const T w = s.omega;
    REQUIRE(w > T(0));
    // back towards the origin: kappa and omega frozen, sigmaN = (1 - omega) E epsN (eq 6)
    for (T f : {T(1), T(0.75), T(0.3), T(0.01)}) {
      const auto r = law.update(s, f * peak, Vec3<T>::Zero());
      CHECK(r.state.kappa == s.kappa);
      CHECK(r.state.omega == w);
      CHECK(r.sigma_n == Approx((T(1) - w) * E * f * peak).epsilon(8 * eps<T> / (T(1) - w)));
      s = r.state;
    }
    // through the origin into compression: the full modulus E, whatever the damage (H(epsN) = 0)
    for (T c : {T(-1e-5), T(-1e-3), T(-5e-3)}) {
      const auto r = law.update(s, c, Vec3<T>::Zero());
      CHECK(r.sigma_n == Approx(E * c).epsilon(4 * eps<T>));
      CHECK(r.state.omega == w);
    }
  }
  // compression alone never damages, even with a shear weight (xi = 0 here; shear is zero)
  const auto law2 = CpmBond<T>::make(ice<T>(T(2)));
  CpmState<T> s;
  for (int i = 1; i <= 100; ++i) {
    const auto r = law2.update(s, T(-1e-4) * T(i), Vec3<T>::Zero());
    CHECK(r.state.kappa == 0);
    CHECK(r.state.omega == 0);
    s = r.state;
  }
}

TEMPLATE_TEST_CASE("the shear stress never leaves the yield circle, inside it is elastic", "[bond][cpm]", float, double) {
  using T = TestType;
  for (T xi : {T(0), T(2)}) {
    const auto law = CpmBond<T>::make(ice<T>(xi));
    for (unsigned seed = 11; seed <= 15; ++seed) {
      CpmState<T> s;
      int sliding = 0;
      for (const auto& [en, et] : random_path<T>(seed, 400, T(1e-3))) {
        const auto r = law.update(s, en, et);
        const T y = yield_radius(law, r.state.omega, r.sigma_n);
        // the radial return scales onto the circle: one rounding of y/|trial| and of the product
        CHECK(r.sigma_t.norm() <= y * (T(1) + 8 * eps<T>) + law.cohesion() * eps<T>);
        if (!r.sliding) {
          // elastic: sigmaT = G (epsT - epsTPl) with epsTPl unchanged
          CHECK((r.sigma_t - law.shear_modulus() * (et - s.eps_t_pl)).norm() <= 8 * eps<T> * law.cohesion() * 10);
          CHECK(r.state.eps_t_pl == s.eps_t_pl);
        } else {
          ++sliding;
          CHECK(r.sigma_t.norm() == Approx(y).epsilon(8 * eps<T>).margin(law.cohesion() * eps<T>));
        }
        s = r.state;
      }
      CHECK(sliding > 0); // the path does slide, so the return was exercised
    }
  }
}

TEMPLATE_TEST_CASE("plastic strain: Yade's lagged update and the textbook return", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto yade = CpmBond<T>::make(ice<T>());
  const auto book = CpmBond<T, ExponentialDamage, ReturnMappingPlasticStrain>::make(ice<T>());
  const T G = yade.shear_modulus(), c0 = yade.cohesion();
  // one step into sliding from the virgin state, shear only: trial = G epsT, s = c0 / |trial|
  const Vec3<T> et(T(0), T(2e-4), T(0));
  const T s = c0 / (G * et.norm());
  const auto ry = yade.update(CpmState<T>{}, T(0), et);
  const auto rb = book.update(CpmState<T>{}, T(0), et);
  REQUIRE(ry.sliding);
  // the stress is the same, on the circle
  CHECK(ry.sigma_t.norm() == Approx(c0).epsilon(4 * eps<T>));
  CHECK((ry.sigma_t - rb.sigma_t).norm() <= 4 * eps<T> * c0);
  // Yade: s (1 - s) epsT; textbook: (1 - s) epsT (docs/cpm.md, step 8)
  CHECK(ry.state.eps_t_pl.y() == Approx(s * (1 - s) * et.y()).epsilon(32 * eps<T>));
  CHECK(rb.state.eps_t_pl.y() == Approx((1 - s) * et.y()).epsilon(32 * eps<T>));
  // the textbook return leaves sigmaT = G (epsT - epsTPl) exactly; Yade's does not
  CHECK((G * (et - rb.state.eps_t_pl) - rb.sigma_t).norm() <= 64 * eps<T> * c0);
  CHECK((G * (et - ry.state.eps_t_pl) - ry.sigma_t).norm() > T(1e-3) * c0);
}

TEMPLATE_TEST_CASE("tension shrinks the yield circle, compression widens it, damage erodes the cohesion", "[bond][cpm]",
                   float, double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>());
  const T G = law.shear_modulus(), c0 = law.cohesion(), tp = law.tan_friction_angle();
  const Vec3<T> big(T(0), T(1e-2), T(0)); // far outside any circle here
  for (T en : {T(-3e-3), T(-1e-4), T(0), T(5e-4)}) {
    const auto r = law.update(CpmState<T>{}, en, big);
    CHECK(r.sigma_t.norm() == Approx(std::max(T(0), c0 - r.sigma_n * tp)).epsilon(8 * eps<T>));
  }
  auto damaged = law.state_from_damage(T(0.6));
  const auto r = law.update(damaged, T(0), big);
  CHECK(r.sigma_t.norm() == Approx(c0 * T(0.4)).epsilon(64 * eps<T>));
  CHECK(G > 0);
}

TEMPLATE_TEST_CASE("equivalent strain: positive part of epsN, total shear strain weighted by xi", "[bond][cpm]", float,
                   double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>(T(2)));
  const Vec3<T> et(T(1e-4), T(-2e-4), T(3e-4));
  // tension: kappa = sqrt(epsN^2 + xi^2 |epsT|^2)
  auto r = law.update(CpmState<T>{}, T(5e-4), et);
  CHECK(r.state.kappa == Approx(std::sqrt(T(25e-8) + T(4) * et.squaredNorm())).epsilon(4 * eps<T>));
  // compression: only the shear part counts
  r = law.update(CpmState<T>{}, T(-5e-4), et);
  CHECK(r.state.kappa == Approx(T(2) * et.norm()).epsilon(4 * eps<T>));
  // the total strain, not the elastic part: a sliding bond keeps accumulating kappa
  auto s = CpmState<T>{};
  T last = 0;
  for (int i = 1; i <= 50; ++i) {
    s = law.update(s, T(0), Vec3<T>(T(0), T(2e-5) * T(i), T(0))).state;
    CHECK(s.kappa == Approx(T(2) * T(2e-5) * T(i)).epsilon(4 * eps<T>));
    CHECK(s.kappa > last);
    last = s.kappa;
  }
}

TEMPLATE_TEST_CASE("neverDamage, isoPrestress, the linear law and Yade's deletion rule", "[bond][cpm]", float, double) {
  using T = TestType;
  auto m = ice<T>();
  m.never_damage = true;
  const auto never = CpmBond<T>::make(m);
  auto r = never.update(CpmState<T>{}, T(5e-3), Vec3<T>::Zero());
  CHECK(r.state.omega == 0);
  CHECK(r.sigma_n == Approx(never.young() * T(5e-3)).epsilon(4 * eps<T>));

  // isoPrestress p: the law sees epsN + p/E and subtracts p, so sigmaN = E epsN while elastic,
  // and damage starts at epsN = eps0 - p/E
  m = ice<T>();
  m.iso_prestress = T(-1e6);
  const auto pre = CpmBond<T>::make(m);
  r = pre.update(CpmState<T>{}, T(2e-4), Vec3<T>::Zero());
  CHECK(r.sigma_n == Approx(pre.young() * T(2e-4)).epsilon(64 * eps<T>));
  const T onset = T(1e-3) + T(1e6) / pre.young();
  CHECK(pre.update(CpmState<T>{}, onset * T(0.999), Vec3<T>::Zero()).state.omega == 0);
  CHECK(pre.update(CpmState<T>{}, onset * T(1.01), Vec3<T>::Zero()).state.omega > 0);

  // the linear law: sigmaN falls linearly from E eps0 to 0 at eps_f, then Yade deletes the bond
  const auto lin = CpmBond<T, LinearDamage>::make(ice<T>());
  const T E = lin.young(), e0 = T(1e-3), ef = T(1.1e-3);
  for (T en : {T(1.02e-3), T(1.05e-3), T(1.08e-3)}) {
    const auto q = lin.update(CpmState<T>{}, en, Vec3<T>::Zero());
    const T expected = E * e0 * (ef - en) / (ef - e0); // the straight softening line
    CHECK(q.sigma_n == Approx(expected).epsilon(256 * eps<T>)); // (ef - en) / (ef - e0) cancels ~ 1/0.1
    CHECK_FALSE(q.broken);
  }
  const auto q = lin.update(CpmState<T>{}, T(1.2e-3), Vec3<T>::Zero());
  CHECK(q.state.omega > 1); // Yade does not clamp the linear law
  CHECK(q.broken);
  // the same bond in compression is not deleted (Yade requires epsN > 0)
  CHECK_FALSE(lin.update(q.state, T(-1e-4), Vec3<T>::Zero()).broken);
  // the exponential law with omegaThreshold 1 is never deleted; a lower threshold deletes it
  const auto expo = CpmBond<T>::make(ice<T>());
  CHECK_FALSE(expo.update(CpmState<T>{}, T(0.5), Vec3<T>::Zero()).broken);
  CpmLawOptions<T> o;
  o.omega_threshold = T(0.5);
  const auto strict = CpmBond<T>::make(ice<T>(), o);
  CHECK(strict.update(CpmState<T>{}, T(2e-3), Vec3<T>::Zero()).broken);
  CHECK_FALSE(strict.update(CpmState<T>{}, T(1.01e-3), Vec3<T>::Zero()).broken);
}

TEMPLATE_TEST_CASE("non-cohesive contacts: no tension, Coulomb friction in compression", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>());
  const Vec3<T> et(T(0), T(1e-3), T(0));
  auto r = law.update_noncohesive(CpmState<T>{}, T(1e-5), et);
  CHECK(r.broken);
  CHECK(r.sigma_n == 0);
  CHECK(r.sigma_t.norm() == 0);
  r = law.update_noncohesive(CpmState<T>{}, T(-1e-3), et);
  CHECK_FALSE(r.broken);
  CHECK(r.sigma_n == Approx(-law.young() * T(1e-3)).epsilon(4 * eps<T>));
  CHECK(r.sigma_t.norm() == Approx(-r.sigma_n * law.tan_friction_angle()).epsilon(8 * eps<T>));
}

TEMPLATE_TEST_CASE("compressive softening (Law2.epsSoft < 0): docs/cpm.md step 7 and elastic unloading", "[bond][cpm]",
                   float, double) {
  using T = TestType;
  CpmLawOptions<T> o;
  o.eps_soft = T(-2e-3);
  o.rel_kn_soft = T(0.3);
  const auto law = CpmBond<T>::make(ice<T>(), o);
  const T E = law.young();
  // one step from the virgin bond past epsSoft: sigmaSoft = E (epsSoft + relKnSoft (epsN - epsSoft)),
  // epsNPl = (E epsN - sigmaSoft) / E
  const T x = T(-3e-3);
  const auto one = law.update(CpmState<T>{}, x, Vec3<T>::Zero());
  const T soft = E * (o.eps_soft + o.rel_kn_soft * (x - o.eps_soft));
  CHECK(one.sigma_n == Approx(soft).epsilon(16 * eps<T>));
  CHECK(one.state.eps_n_pl == Approx((E * x - soft) / E).epsilon(64 * eps<T>));
  // before epsSoft: elastic, no plastic strain
  const auto before = law.update(CpmState<T>{}, T(-1.9e-3), Vec3<T>::Zero());
  CHECK(before.sigma_n == Approx(E * T(-1.9e-3)).epsilon(4 * eps<T>));
  CHECK(before.state.eps_n_pl == 0);
  // along a path: always sigmaN = E (epsN - epsNPl), the plastic strain only grows in compression,
  // and the stress is never more compressive than the elastic line
  CpmState<T> s;
  T en = 0;
  for (int i = 1; i <= 40; ++i) {
    en = T(-1e-4) * T(i);
    const auto r = law.update(s, en, Vec3<T>::Zero());
    CHECK(r.sigma_n == Approx(E * (en - r.state.eps_n_pl)).epsilon(64 * eps<T>));
    CHECK(r.state.eps_n_pl <= s.eps_n_pl);
    CHECK(r.sigma_n >= E * en * (1 + 4 * eps<T>));
    s = r.state;
  }
  CHECK(s.eps_n_pl < 0);
  // unloading: slope E from the softened point, no new plastic strain
  const auto u = law.update(s, en + T(5e-4), Vec3<T>::Zero());
  CHECK(u.sigma_n == Approx(E * (en + T(5e-4) - s.eps_n_pl)).epsilon(64 * eps<T>));
  CHECK(u.state.eps_n_pl == s.eps_n_pl);
}

TEMPLATE_TEST_CASE("extremes: kappa to infinity, tiny eps0, relDuctility 1, zero-length bond", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>());
  // kappa -> infinity: omega -> 1, the residual tension and the cohesion vanish, nothing is NaN
  for (T k : {T(1), T(1e10), std::numeric_limits<T>::max() / T(4)}) {
    const auto s = law.state_from_kappa(k);
    CHECK(s.omega == 1);
    const auto r = law.update(s, T(1e-2), Vec3<T>(T(0), T(1e-3), T(0)));
    REQUIRE(r.status == Status::ok);
    CHECK(r.sigma_n == 0);
    CHECK(r.sigma_t.norm() == 0); // y = c0 (1 - 1) - 0 = 0
    CHECK(law.relative_residual_strength(r.state) == 0);
  }
  // a huge tensile strain on a virgin bond: fully damaged in one step, finite
  auto r = law.update(CpmState<T>{}, T(1e20), Vec3<T>::Zero());
  CHECK(r.status == Status::ok);
  CHECK(r.sigma_n == 0);
  CHECK(r.state.omega == 1);
  // eps0 tiny: any tension destroys the bond at once, exactly, without NaN
  auto m = ice<T>();
  m.eps_crack_onset = T(1e-30);
  const auto brittle = CpmBond<T>::make(m);
  r = brittle.update(CpmState<T>{}, T(1e-6), Vec3<T>::Zero());
  CHECK(r.status == Status::ok);
  CHECK(r.state.omega == 1);
  CHECK(r.sigma_n == 0);
  r = brittle.update(CpmState<T>{}, T(1e-30), Vec3<T>::Zero()); // kappa == eps0 exactly: omega 0
  CHECK(r.state.omega == 0);
  // relDuctility exactly 1 (Yade's lower bound): eps_f = eps0, continuous at the onset
  m = ice<T>();
  m.rel_ductility = T(1);
  const auto rd1 = CpmBond<T>::make(m);
  CHECK(rd1.eps_fracture() == rd1.eps_crack_onset());
  CHECK(rd1.update(CpmState<T>{}, T(1e-3), Vec3<T>::Zero()).state.omega == 0);
  const T w = rd1.update(CpmState<T>{}, T(1.001e-3), Vec3<T>::Zero()).state.omega;
  CHECK(w == Approx(1 - std::exp(T(-1e-3)) / T(1.001)).epsilon(1e-3)); // eq 7 with eps_f = eps0
  CHECK(w < T(0.01));
  // ... and rejected for the linear law, which would divide by zero
  using LinearBond = CpmBond<T, LinearDamage>;
  CHECK_THROWS_AS(LinearBond::make(m), ParameterError);
  // zero-length bond: rejected where the geometry is built
  try {
    (void)CpmBondGeometry<T>::sphere_sphere(T(1e-3), T(1e-3), T(0));
    FAIL("a zero-length bond was accepted");
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == "distance");
  }
  CHECK_THROWS_AS(CpmBondGeometry<T>::sphere_wall(T(0)), ParameterError);
}

TEMPLATE_TEST_CASE("NaN or Inf anywhere: Status::non_finite_input and the state unchanged", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>(T(1)));
  CpmState<T> s = law.state_from_damage(T(0.3));
  s.eps_t_pl << T(1e-5), T(-2e-5), T(3e-6);
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  const Vec3<T> et(T(1e-4), T(0), T(0));
  const auto same = [&](const CpmResult<T>& r) {
    CHECK(r.status == Status::non_finite_input);
    CHECK(r.state.kappa == s.kappa);
    CHECK(r.state.omega == s.omega);
    CHECK(r.state.eps_n_pl == s.eps_n_pl);
    CHECK(r.state.eps_t_pl == s.eps_t_pl);
    CHECK(std::isfinite(r.sigma_n));
    CHECK(r.sigma_t.allFinite());
    CHECK_FALSE(r.broken);
  };
  for (T bad : {nan, inf, -inf}) {
    same(law.update(s, bad, et));
    for (int k = 0; k < 3; ++k) {
      Vec3<T> e = et;
      e[k] = bad;
      same(law.update(s, T(1e-4), e));
    }
  }
  // a corrupted state is caught too
  CpmState<T> corrupt = s;
  corrupt.kappa = nan;
  auto r = law.update(corrupt, T(1e-4), et);
  CHECK(r.status == Status::non_finite_input);
  corrupt = s;
  corrupt.eps_t_pl.z() = nan;
  CHECK(law.update(corrupt, T(1e-4), et).status == Status::non_finite_input);
  // and a finite step still works afterwards
  CHECK(law.update(s, T(1e-4), et).status == Status::ok);
}

TEMPLATE_TEST_CASE("bad parameters give a ParameterError naming the Yade attribute", "[bond][cpm]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  const auto expect = [](const CpmMaterial<T>& m, const std::string& name) {
    try {
      (void)CpmBond<T>::make(m);
      FAIL("accepted a bad " << name);
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == name);
    }
  };
  // Yade's defaults leave sigmaT, epsCrackOnset, relDuctility unset (NaN): rejected, in that order
  expect(CpmMaterial<T>{}, "sigmaT");
  auto set = [](auto f) {
    auto m = grinevich2023_ice<T>();
    f(m);
    return m;
  };
  for (T v : {T(0), T(-1), nan, inf}) expect(set([&](auto& m) { m.young = v; }), "young");
  for (T v : {T(0), T(-0.1), nan}) expect(set([&](auto& m) { m.poisson = v; }), "poisson");
  for (T v : {T(-0.01), pi<T> / 2, nan}) expect(set([&](auto& m) { m.friction_angle = v; }), "frictionAngle");
  for (T v : {T(-1), nan, inf}) expect(set([&](auto& m) { m.cohesion = v; }), "sigmaT");
  for (T v : {T(0), T(-1e-3), nan, inf}) expect(set([&](auto& m) { m.eps_crack_onset = v; }), "epsCrackOnset");
  for (T v : {T(0.99), T(0), nan, inf}) expect(set([&](auto& m) { m.rel_ductility = v; }), "relDuctility");
  for (T v : {T(-1), nan}) expect(set([&](auto& m) { m.equiv_strain_shear_contrib = v; }), "equivStrainShearContrib");
  for (T v : {nan, inf}) expect(set([&](auto& m) { m.iso_prestress = v; }), "isoPrestress");
  expect(set([&](auto& m) { m.density = T(0); }), "density");
  const auto expect_opt = [](CpmLawOptions<T> o, const std::string& name) {
    try {
      (void)CpmBond<T>::make(grinevich2023_ice<T>(), o);
      FAIL("accepted a bad " << name);
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == name);
    }
  };
  CpmLawOptions<T> o;
  o.omega_threshold = T(-1);
  expect_opt(o, "omegaThreshold");
  o = {};
  o.eps_soft = nan;
  expect_opt(o, "epsSoft");
  o = {};
  o.rel_kn_soft = T(0);
  expect_opt(o, "relKnSoft");
}

TEMPLATE_TEST_CASE("two materials are averaged as Yade's Ip2 does", "[bond][cpm]", float, double) {
  using T = TestType;
  auto a = grinevich2023_ice<T>(), b = grinevich2023_ice<T>();
  b.young = T(3e9);
  b.poisson = T(0.25);
  b.friction_angle = deg(T(30));
  b.cohesion = T(1e6);
  b.never_damage = true;
  const auto law = CpmBond<T>::make(a, b);
  CHECK(law.young() == Approx(2.4e9).epsilon(4 * eps<T>));
  CHECK(law.shear_modulus() == Approx(0.45 * 2.4e9).epsilon(4 * eps<T>)); // mean(poisson) mean(young)
  CHECK(law.tan_friction_angle() == Approx(std::tan(double(deg(T(18))))).epsilon(8 * eps<T>));
  CHECK(law.cohesion() == Approx(0.5 * (double(a.cohesion) + 1e6)).epsilon(4 * eps<T>));
  CHECK(law.never_damage());
  // one material with itself is that material
  const auto same = CpmBond<T>::make(a, a);
  const auto one = CpmBond<T>::make(a);
  CHECK(same.young() == one.young());
  CHECK(same.cohesion() == one.cohesion());
  CHECK(same.eps_fracture() == one.eps_fracture());
}

TEMPLATE_TEST_CASE("update_bonds over many bonds equals one update per bond", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>(T(1)));
  const size_t n = 257;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3e-3, 3e-3);
  std::vector<CpmState<T>> states(n), ref(n);
  for (int step = 0; step < 20; ++step) {
    std::vector<T> en(n), sn(n);
    std::vector<Vec3<T>> et(n), st(n);
    std::vector<unsigned char> broken(n);
    for (size_t i = 0; i < n; ++i) {
      en[i] = T(u(rng));
      et[i] = Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))) * T(0.3);
    }
    en[7] = std::numeric_limits<T>::quiet_NaN();
    const size_t failed = update_bonds<T>(law, states, en, et, sn, st, broken);
    CHECK(failed == 1);
    for (size_t i = 0; i < n; ++i) {
      const auto r = update(law, ref[i], en[i], et[i]);
      ref[i] = r.state;
      CHECK(states[i].kappa == ref[i].kappa);
      CHECK(states[i].eps_t_pl == ref[i].eps_t_pl);
      if (r.status == Status::ok) {
        CHECK(sn[i] == r.sigma_n);
        CHECK(st[i] == r.sigma_t);
        CHECK(bool(broken[i]) == r.broken);
      }
    }
  }
}

TEMPLATE_TEST_CASE("seed 002 helpers: eq 9 density, eq 10 cohesion, the paper's parameter set", "[bond][cpm]", float,
                   double) {
  using T = TestType;
  // Yade's test histories' material: density = 276742 * 0.0015 + 1733.6 = 2148.713 kg/m^3, sigmaT = 189187.62347821766 Pa
  CHECK(grinevich_element_density(T(1.5e-3)) == Approx(2148.713).epsilon(4 * eps<T>));
  CHECK(grinevich_element_density(T(0)) == Approx(1733.6).epsilon(4 * eps<T>));
  CHECK(grinevich_element_density(T(2e-3)) - grinevich_element_density(T(1e-3)) == Approx(276.742).epsilon(2e3 * eps<T>));
  const T c0 = cpm_cohesion_from_friction(T(1.8e9), T(1e-3), deg(T(6)));
  CHECK(c0 == Approx(189187.62347821766).epsilon(8 * eps<T>));
  CHECK(c0 == Approx(0.1892e6).epsilon(1e-4)); // the 0.1892 MPa
  const auto m = grinevich2023_ice<T>();
  CHECK(m.young == T(1.8e9));
  CHECK(m.poisson == T(0.65));
  CHECK(m.friction_angle == Approx(0.10471975511965977).epsilon(4 * eps<T>));
  CHECK(m.eps_crack_onset == T(1e-3));
  CHECK(m.rel_ductility == T(1.1));
  CHECK(m.cohesion == c0);
  CHECK(m.density == grinevich_element_density(grinevich2023_element_radius<T>));
  CHECK_NOTHROW(CpmBond<T>::make(m));
}

TEMPLATE_TEST_CASE("forces from stresses: Fn = sigmaN A along n on particle 1, Fs = sigmaT A", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto g = CpmBondGeometry<T>::sphere_sphere(T(1e-3), T(2e-3), T(2.9e-3));
  // A from the smaller radius, L0 the distance at creation, refPD the initial overlap
  CHECK(g.cross_section == Approx(std::numbers::pi * 1e-6).epsilon(4 * eps<T>));
  CHECK(g.ref_pd == Approx(0.1e-3).epsilon(64 * eps<T>));
  CHECK(g.normal_strain(T(2.9e-3 * 1.01)) == Approx(0.01).epsilon(64 * eps<T>));
  const auto w = CpmBondGeometry<T>::sphere_wall(T(2e-3));
  CHECK(w.ref_length == T(2e-3));
  CHECK(w.cross_section == Approx(std::numbers::pi * 4e-6).epsilon(4 * eps<T>));
  CHECK(w.ref_pd == 0);
  const Vec3<T> n = Vec3<T>(T(1), T(2), T(-2)) / T(3);
  const Vec3<T> st(T(2), T(-2), T(-1)); // perpendicular to n
  const Vec3<T> f = g.force_on_first(n, T(5e5), st);
  CHECK(f.dot(n) == Approx(5e5 * double(g.cross_section)).epsilon(16 * eps<T>)); // tension pulls 1 towards 2
  CHECK((f - f.dot(n) * n - st * g.cross_section).norm() <= 16 * eps<T> * f.norm());
  CHECK(g.normal_force(T(5e5)) == Approx(5e5 * double(g.cross_section)).epsilon(4 * eps<T>));
}

TEMPLATE_TEST_CASE("elastic energy density as Yade's Law2.elasticEnergy: sigma^2 / (2 k)", "[bond][cpm]", float, double) {
  using T = TestType;
  const auto law = CpmBond<T>::make(ice<T>());
  const T E = law.young(), G = law.shear_modulus();
  const Vec3<T> et(T(1e-5), T(-2e-5), T(0));
  // undamaged: E en^2 / 2 + G |et|^2 / 2
  auto r = law.update(CpmState<T>{}, T(4e-4), et);
  CHECK(law.elastic_energy_density(r, T(4e-4)) ==
        Approx(E * T(16e-8) / 2 + G * et.squaredNorm() / 2).epsilon(16 * eps<T>));
  // damaged and in tension: the secant stiffness (1 - omega) E stores sigma^2 / (2 (1 - omega) E)
  const auto s = law.state_from_damage(T(0.5));
  r = law.update(s, T(5e-4), Vec3<T>::Zero());
  CHECK(law.elastic_energy_density(r, T(5e-4)) == Approx(T(0.5) * E * T(25e-8) / 2).epsilon(64 * eps<T>));
  // in compression the full modulus again
  r = law.update(s, T(-5e-4), Vec3<T>::Zero());
  CHECK(law.elastic_energy_density(r, T(-5e-4)) == Approx(E * T(25e-8) / 2).epsilon(16 * eps<T>));
}
