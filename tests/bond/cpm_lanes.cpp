// update_lanes (bond/cpm_lanes.hpp), W bonds at once in SIMD lanes, against CpmBond::update lane
// by lane, bit for bit: state, stresses, status, broken and sliding, over random states and
// strains that mix every path of the law across the lanes of one call.
#include "support.hpp"

#include <icefrac/bond/cpm.hpp>
#include <icefrac/bond/cpm_lanes.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ios>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace icefrac;

namespace cpm_lanes_test { // the module is one unity build: names of its own

using test::Uniform;

// No tolerance anywhere: the lanes make update()'s IEEE operations (+, -, *, /, sqrt, the
// comparisons, the exp of the scalar code itself) in update()'s order, and each is correctly
// rounded whatever the vector width, so every lane's bits must be update()'s. memcmp, not ==, so
// that -0 against +0 and one NaN against another count as differences.
template <class T> bool same_bits(T a, T b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }

// A quiet NaN with a payload of its own (a state handed back must be the input's, payload and
// sign included) and its negative.
template <class T> T nan_with_payload(bool negative) {
  if constexpr (sizeof(T) == 8)
    return std::bit_cast<T>(std::uint64_t(negative ? 0xfff8'0000'0000'1234u : 0x7ff8'0000'0000'4321u));
  else
    return std::bit_cast<T>(std::uint32_t(negative ? 0xffc0'1234u : 0x7fc0'4321u));
}

template <class T> struct Sample {
  CpmState<T> s;
  T eps_n;
  Vec3<T> eps_t;
};

// How often each path of the law was taken (from update()'s results), so that a generator that
// drifted away from a path fails the test instead of no longer testing it.
struct Coverage {
  int elastic = 0, grew = 0, unloading = 0, sliding = 0, no_shear_strength = 0, broken = 0, softened = 0,
      omega_above_one = 0, non_finite = 0, out_of_range = 0;
  int mixed_status = 0, mixed_damage = 0; // calls with ok and not-ok lanes; with a lane past the onset and one not
};

constexpr double eps0 = 1e-4; // every law's epsCrackOnset

// Seed 002 eq 10's cohesion c0 = E eps0 tan(phi): in tension past the onset the yield circle's
// radius c0 (1 - omega) - sigmaN tan(phi) is negative, y = 0 (the shear return to zero).
template <class T> CpmMaterial<T> material(bool eq10_cohesion) {
  CpmMaterial<T> m;
  m.young = T(1e9);
  m.poisson = T(0.25);
  m.friction_angle = T(0.5);
  m.eps_crack_onset = T(eps0);
  m.rel_ductility = T(5);
  m.cohesion = eq10_cohesion ? T(1e9 * eps0 * std::tan(0.5)) : T(3e6);
  return m;
}

// What a law should show over its samples (the paths it has).
struct Expect {
  bool damage = true, broken = true, soften = false, omega_above_one = false, no_shear_strength = true;
};

// f(law, name, expect) for laws covering Yade's defaults, xi > 0, neverDamage, isoPrestress of
// both signs, a small omegaThreshold, epsSoft < 0, the linear damage law and the textbook return.
template <class T, class F> void for_each_law(F&& f) {
  {
    CpmMaterial<T> m = material<T>(false); // Yade's defaults but the must-be-given values
    f(CpmBond<T>::make(m), "defaults (c0 = 3 MPa, xi = 0)", Expect{true, false, false, false, false});
  }
  {
    CpmMaterial<T> m = material<T>(true);
    m.equiv_strain_shear_contrib = T(0.6);
    m.iso_prestress = T(3e4);
    CpmLawOptions<T> o;
    o.omega_threshold = T(0.2);
    o.eps_soft = T(-3e-4);
    o.rel_kn_soft = T(0.3);
    f(CpmBond<T>::make(m, o), "xi = 0.6, prestress 3e4, omegaThreshold 0.2, epsSoft -3e-4",
      Expect{true, true, true, false, true});
  }
  {
    CpmMaterial<T> m = material<T>(true);
    m.never_damage = true;
    m.equiv_strain_shear_contrib = T(0.4);
    m.iso_prestress = T(-5e4);
    f(CpmBond<T>::make(m), "neverDamage, xi = 0.4, prestress -5e4", Expect{false, false, false, false, true});
  }
  {
    CpmMaterial<T> m = material<T>(true);
    m.rel_ductility = T(3); // omega passes 1 at kappa = 3 eps0
    CpmLawOptions<T> o;
    o.eps_soft = T(-2e-4);
    f(CpmBond<T, LinearDamage>::make(m, o), "LinearDamage, epsSoft -2e-4", Expect{true, true, true, true, true});
  }
  {
    CpmMaterial<T> m = material<T>(true);
    m.equiv_strain_shear_contrib = T(0.3);
    m.iso_prestress = T(-2e4);
    CpmLawOptions<T> o;
    o.omega_threshold = T(0.5);
    f(CpmBond<T, ExponentialDamage, ReturnMappingPlasticStrain>::make(m, o), "ReturnMappingPlasticStrain, xi = 0.3",
      Expect{true, true, false, false, true});
  }
  {
    CpmMaterial<T> m = material<T>(true);
    m.rel_ductility = T(2);
    m.iso_prestress = T(1e4);
    CpmLawOptions<T> o;
    o.eps_soft = T(-1e-4);
    o.omega_threshold = T(0.9);
    f(CpmBond<T, LinearDamage, ReturnMappingPlasticStrain>::make(m, o), "LinearDamage, ReturnMappingPlasticStrain, epsSoft -1e-4",
      Expect{true, true, true, true, true});
  }
}

// One lane's input, of a kind drawn at random, so that the lanes of one call mix the kinds.
template <class Law, class T = typename Law::scalar_type> Sample<T> draw(const Law& law, Uniform& u) {
  const T inf = std::numeric_limits<T>::infinity();
  const auto vec = [&](double scale) { return Vec3<T>(T(u(-1, 1) * scale), T(u(-1, 1) * scale), T(u(-1, 1) * scale)); };
  const auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, u()); };
  const double eps_f = double(law.eps_fracture());
  Sample<T> x;
  x.s = law.state_from_kappa(T(u(0, 0.9) * eps0)); // below the onset unless a kind says otherwise
  x.eps_n = T(u(-0.5, 0.5) * eps0);
  x.eps_t = vec(1e-6);
  switch (int(u() * 11)) {
  case 0: // elastic: small strains, a virgin or lightly loaded bond
    break;
  case 1: // loading past the onset: kappa grows (the exponential of the scalar code)
    x.s = law.state_from_kappa(T(u(0, 3) * eps0));
    x.eps_n = T(double(x.s.kappa) + u(0.01, 2) * eps0);
    break;
  case 2: // unloading a damaged bond: kappa held, omega the stored one
    x.s = law.state_from_kappa(T(u(1, 5) * eps0));
    x.eps_n = T(u(-1, 0.99) * double(x.s.kappa));
    break;
  case 3: // shear beyond the yield circle (radial return), any normal strain
    x.s = law.state_from_kappa(T(u(0, 3) * eps0));
    x.eps_n = T(u(-20, 3) * eps0);
    x.eps_t = vec(log_uniform(1e-4, 5e-2));
    x.s.eps_t_pl = vec(1e-3);
    break;
  case 4: // compression, past epsSoft where a law has it (softening, epsNPl grows)
    x.eps_n = T(-log_uniform(1e-5, 3e-2));
    x.s.eps_n_pl = T(-u(0, 5) * eps0);
    x.eps_t = vec(1e-4);
    break;
  case 5: // far along the softening branch, in tension: omega > omegaThreshold (broken)
    x.s = law.state_from_kappa(T(u(1, 4) * eps_f));
    x.eps_n = T(u(0, 1.2) * double(x.s.kappa));
    x.eps_t = vec(3e-4);
    break;
  case 6: { // one input not finite: NaN (with a payload), +Inf or -Inf in a state or strain component
    const int pick = int(u() * 3);
    const T bad = pick == 0 ? nan_with_payload<T>(u() < 0.5) : pick == 1 ? inf : -inf;
    switch (int(u() * 10)) {
    case 0: x.s.kappa = bad; break;
    case 1: x.s.omega = bad; break;
    case 2: x.s.eps_n_pl = bad; break;
    case 3: x.s.eps_t_pl[0] = bad; break;
    case 4: x.s.eps_t_pl[1] = bad; break;
    case 5: x.s.eps_t_pl[2] = bad; break;
    case 6: x.eps_n = bad; break;
    case 7: x.eps_t[0] = bad; break;
    case 8: x.eps_t[1] = bad; break;
    default: x.eps_t[2] = bad; break;
    }
    break;
  }
  case 7: { // finite inputs whose stresses overflow (E epsN, or with xi > 0 the square of epsT)
    const T huge = std::numeric_limits<T>::max() / T(16);
    if (u() < 0.5)
      x.eps_n = u() < 0.5 ? huge : -huge;
    else
      x.eps_t = Vec3<T>(huge, T(0), -huge);
    break;
  }
  case 8: // outside the law's domain: omega < 0, omega > 1 (the linear law's domain), kappa < 0
    switch (int(u() * 4)) {
    case 0: x.s.omega = T(-u(1e-6, 0.5)); break;
    case 1: x.s.omega = T(u(1.01, 2)); break;
    case 2: x.s.kappa = T(-u(1e-6, 1) * eps0); break;
    default: x.s.omega = -std::numeric_limits<T>::denorm_min(); break;
    }
    x.eps_n = T(u(-2, 4) * eps0);
    break;
  case 9: // signed zeros everywhere: -0 and +0 must come out as update() gives them
    x.s = CpmState<T>{};
    x.s.kappa = u() < 0.5 ? T(-0.0) : T(0);
    x.s.eps_n_pl = u() < 0.5 ? T(-0.0) : T(0);
    for (int c = 0; c < 3; ++c) {
      x.s.eps_t_pl[c] = u() < 0.5 ? T(-0.0) : T(0);
      x.eps_t[c] = u() < 0.5 ? T(-0.0) : T(0);
    }
    x.eps_n = u() < 0.5 ? T(-0.0) : T(0);
    break;
  default: // anything: an inconsistent state (omega not g(kappa)) with plastic strains, wide strains
    x.s.kappa = T(log_uniform(1e-7, 10) * eps0);
    x.s.omega = T(u(0, 1));
    x.s.eps_n_pl = T(u(-10, 1) * eps0);
    x.s.eps_t_pl = vec(1e-3);
    x.eps_n = T(u(-30, 30) * eps0);
    x.eps_t = vec(log_uniform(1e-7, 1e-1));
    break;
  }
  return x;
}

template <class T> std::string describe(const Sample<T>& x) {
  std::ostringstream o;
  o << std::hexfloat << "state {kappa " << x.s.kappa << ", omega " << x.s.omega << ", eps_n_pl " << x.s.eps_n_pl << ", eps_t_pl ("
    << x.s.eps_t_pl[0] << ", " << x.s.eps_t_pl[1] << ", " << x.s.eps_t_pl[2] << ")}, eps_n " << x.eps_n << ", eps_t (" << x.eps_t[0]
    << ", " << x.eps_t[1] << ", " << x.eps_t[2] << ")";
  return o.str();
}

template <class Law, class T = typename Law::scalar_type> void count(const Law& law, const Sample<T>& x, const CpmResult<T>& r, Coverage& c) {
  if (r.status == Status::non_finite_input) { ++c.non_finite; return; }
  if (r.status == Status::out_of_range) { ++c.out_of_range; return; }
  const bool grew = r.state.kappa > x.s.kappa && r.state.kappa >= law.eps_crack_onset() && !law.never_damage();
  c.grew += grew;
  c.unloading += !grew && x.s.kappa > law.eps_crack_onset() && r.state.omega > T(0);
  c.elastic += !r.sliding && r.state.omega == T(0) && r.state.eps_n_pl == x.s.eps_n_pl;
  c.sliding += r.sliding && r.sigma_t != Vec3<T>::Zero();
  c.no_shear_strength += r.sliding && r.sigma_t == Vec3<T>::Zero() && x.eps_t != Vec3<T>::Zero();
  c.broken += r.broken;
  c.softened += r.state.eps_n_pl != x.s.eps_n_pl;
  c.omega_above_one += x.s.omega > T(1);
}

// W samples through update_lanes and each through update(): the number of lanes that differ,
// the first few with their differing fields in `mismatches`.
template <int W, class Law, class T = typename Law::scalar_type>
int compare(const Law& law, const std::array<Sample<T>, W>& x, Coverage& c, std::vector<std::string>& mismatches) {
  using V = Lanes<T, W>;
  using L3 = LaneVec3<T, W>;
  CpmStateLanes<T, W> s;
  s.kappa = V([&](auto l) { return x[l].s.kappa; });
  s.omega = V([&](auto l) { return x[l].s.omega; });
  s.eps_n_pl = V([&](auto l) { return x[l].s.eps_n_pl; });
  s.eps_t_pl = L3::gather([&](int l) -> const Vec3<T>& { return x[std::size_t(l)].s.eps_t_pl; });
  const V eps_n([&](auto l) { return x[l].eps_n; });
  const L3 eps_t = L3::gather([&](int l) -> const Vec3<T>& { return x[std::size_t(l)].eps_t; });
  const CpmResultLanes<T, W> r = update_lanes<W>(law, s, eps_n, eps_t);
  int differing = 0;
  const Coverage before = c;
  int ok = 0;
  for (int l = 0; l < W; ++l) {
    const Sample<T>& xl = x[std::size_t(l)];
    const CpmResult<T> ref = law.update(xl.s, xl.eps_n, xl.eps_t);
    count(law, xl, ref, c);
    ok += ref.status == Status::ok;
    std::string diff;
    const auto field = [&](const char* name, T lane, T scalar) {
      if (!same_bits(lane, scalar)) {
        std::ostringstream o;
        o << std::hexfloat << " " << name << ": lanes " << lane << ", update() " << scalar << ";";
        diff += o.str();
      }
    };
    field("kappa", r.state.kappa[l], ref.state.kappa);
    field("omega", r.state.omega[l], ref.state.omega);
    field("eps_n_pl", r.state.eps_n_pl[l], ref.state.eps_n_pl);
    const Vec3<T> pl = r.state.eps_t_pl.lane(l), st = r.sigma_t.lane(l);
    for (int k = 0; k < 3; ++k) {
      const std::string i = "[" + std::to_string(k) + "]";
      field(("eps_t_pl" + i).c_str(), pl[k], ref.state.eps_t_pl[k]);
      field(("sigma_t" + i).c_str(), st[k], ref.sigma_t[k]);
    }
    field("sigma_n", r.sigma_n[l], ref.sigma_n);
    if (r.status(l) != ref.status) diff += " status: lanes " + std::to_string(int(r.status(l))) + ", update() " + std::to_string(int(ref.status)) + ";";
    if (bool(r.broken[l]) != ref.broken) diff += " broken differs;";
    if (bool(r.sliding[l]) != ref.sliding) diff += " sliding differs;";
    if (diff.empty()) continue;
    ++differing;
    if (mismatches.size() < 6)
      mismatches.push_back("lane " + std::to_string(l) + " of " + std::to_string(W) + ", " + describe(xl) + ":" + diff);
  }
  c.mixed_status += ok > 0 && ok < W;
  c.mixed_damage += c.grew > before.grew && c.grew - before.grew < W;
  return differing;
}

template <int W, class Law> void check_width(const Law& law, Uniform& u, int groups, Coverage& c) {
  using T = typename Law::scalar_type;
  std::vector<std::string> mismatches;
  int lanes = 0;
  for (int g = 0; g < groups; ++g) {
    std::array<Sample<T>, W> x;
    for (auto& xl : x) xl = draw(law, u);
    lanes += compare<W>(law, x, c, mismatches);
  }
  std::string first;
  for (const std::string& m : mismatches) first += "\n  " + m;
  INFO("W = " << W << (std::is_same_v<typename Lanes<T, W>::abi_type, stdx::simd_abi::native<T>> ? " (native ABI)" : "")
              << ": " << lanes << " of " << groups * W << " lanes differ" << first);
  CHECK(lanes == 0);
}

} // namespace cpm_lanes_test

TEMPLATE_TEST_CASE("update_lanes equals update() lane by lane, bit for bit, on every path of the law", "[bond][cpm][lanes]", float,
                   double) {
  using T = TestType;
  using namespace cpm_lanes_test;
  Uniform u(20270101);
  for_each_law<T>([&](const auto& law, const char* name, const Expect& expect) {
    INFO("law: " << name);
    Coverage c;
    // the target's own width (native_simd), and 1, 2, 4, 8 lanes: deduce_t gives the target's
    // vector type where it has one of that width and fixed_size where not; both must match
    constexpr int native = int(stdx::native_simd<T>::size());
    check_width<native>(law, u, 512 / native, c);
    check_width<1>(law, u, 128, c);
    check_width<2>(law, u, 128, c);
    check_width<4>(law, u, 64, c);
    check_width<8>(law, u, 32, c);
    // every path was taken (about 1300 lanes a law, about a tenth of them each kind)
    CHECK(c.elastic > 20);
    CHECK(c.sliding > 20);
    CHECK(c.non_finite > 20);
    CHECK(c.out_of_range > 10);
    CHECK(c.mixed_status > 20); // the not-ok lanes' selects beside ok lanes
    if (expect.damage) {
      CHECK(c.grew > 20);
      CHECK(c.mixed_damage > 20); // the lane-by-lane exponential beside lanes that skip it
      CHECK(c.unloading > 20);
    } else {
      CHECK(c.grew == 0);
    }
    if (expect.no_shear_strength) CHECK(c.no_shear_strength > 5);
    if (expect.broken) CHECK(c.broken > 5);
    if (expect.soften) CHECK(c.softened > 10);
    else CHECK(c.softened == 0);
    if (expect.omega_above_one) CHECK(c.omega_above_one > 5);
  });
}
