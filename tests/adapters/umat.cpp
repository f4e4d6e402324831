// The UMAT entry point called as Abaqus calls it (arrays, every argument by pointer, DDSDDE
// column-major, engineering shears), checked against Hooke's law in Abaqus notation, against
// Material<> called directly, and DDSDDE against central differences of STRESS.
#include "support.hpp"

#include <icefrac/adapters/umat.hpp>
#include <icefrac/yield/softening_mohr_coulomb.hpp>
#include "material/softening_drucker_prager.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <vector>

using namespace icefrac;
using icefrac::test::eps;

// a UMAT runs a TangentMaterial whose elastic() is an ElasticLaw (SSE, the fallback DDSDDE)
static_assert(umat::UmatMaterial<Material<IsotropicElastic<double>, Perzyna<MohrCoulomb<double>>>>);
static_assert(umat::UmatMaterial<Material<IsotropicElastic<double>>>);
static_assert(!umat::UmatMaterial<IsotropicElastic<double>>);

namespace {

using Ice = umat::IceProps<double>;
using IceRounded = umat::IceProps<double, AbboSloan>;

// Seed 000's ice, with psi < phi so that the plastic tangent is not symmetric (a transposed
// DDSDDE would then fail the finite-difference check).
constexpr double E = 9.5e9, nu = 0.33, c = 0.5e6, phi_deg = 30.0, psi_deg = 10.0, sigma_T = 0.8e6, fluidity = 1e-9;

/// One integration point as an Abaqus host holds it: every array the UMAT sees.
struct Host {
  int ndi = 3, nshr = 3, ntens = 6, nstatv = umat::statev_count, nprops = Ice::count;
  int noel = 7, npt = 3, layer = 1, kspt = 1, kinc = 1;
  int jstep[4] = {1, 1, 0, 0};
  std::array<double, 6> stress{}, stran{}, dstran{}, ddsddt{}, drplde{};
  std::vector<double> statev = std::vector<double>(umat::statev_count, 0.0);
  std::array<double, 36> ddsdde{};
  std::vector<double> props{E, nu, c, phi_deg, psi_deg, sigma_T, fluidity};
  double sse = 0, spd = 0, scd = 0, rpl = 0, drpldt = 0, pnewdt = 1, dtime = 1, temp = 0, dtemp = 0, celent = 0.1;
  double time[2] = {0, 0}, predef[1] = {0}, dpred[1] = {0}, coords[3] = {0, 0, 0};
  double drot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double dfgrd0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, dfgrd1[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  char cmname[80];

  Host() { std::fill(std::begin(cmname), std::end(cmname), ' '), cmname[0] = 'I', cmname[1] = 'C', cmname[2] = 'E'; }
  static Host plane_strain() {
    Host h;
    h.nshr = 1, h.ntens = 4;
    return h;
  }
  double& D(int i, int j) { return ddsdde[i + j * ntens]; } // DDSDDE(i+1, j+1), Fortran order

  template <class M> umat::Outcome call(const M& m) {
    return umat::umat(m, stress.data(), statev.data(), ddsdde.data(), &sse, &spd, &scd, &rpl, ddsddt.data(), drplde.data(),
                      &drpldt, stran.data(), dstran.data(), time, &dtime, &temp, &dtemp, predef, dpred, cmname,
                      &ndi, &nshr, &ntens, &nstatv, props.data(), &nprops, coords, drot, &pnewdt, &celent, dfgrd0,
                      dfgrd1, &noel, &npt, &layer, &kspt, jstep, &kinc, sizeof cmname);
  }
  template <class P> umat::Outcome call_props() {
    return umat::umat_from_props<P>(stress.data(), statev.data(), ddsdde.data(), &sse, &spd, &scd, &rpl,
                                    ddsddt.data(), drplde.data(), &drpldt, stran.data(), dstran.data(), time, &dtime, &temp,
                                    &dtemp, predef, dpred, cmname, &ndi, &nshr, &ntens, &nstatv, props.data(),
                                    &nprops, coords, drot, &pnewdt, &celent, dfgrd0, dfgrd1, &noel, &npt, &layer,
                                    &kspt, jstep, &kinc, sizeof cmname);
  }
};

Ice::material_type ice() { return Ice::make(Host{}.props.data(), Ice::count); }

/// Mandel vector of the first n Abaqus components (the others zero).
Sym6<double> mandel_stress(const std::array<double, 6>& a, int n) {
  Sym6<double> v = Sym6<double>::Zero();
  for (int k = 0; k < n; ++k) v[k] = a[k];
  return abaqus::from_stress(v);
}
Sym6<double> mandel_strain(const std::array<double, 6>& a, int n) {
  Sym6<double> v = Sym6<double>::Zero();
  for (int k = 0; k < n; ++k) v[k] = a[k];
  return abaqus::from_strain(v);
}

/// The largest |DDSDDE(i, j) - (STRESS_i(DSTRAN + h e_j) - STRESS_i(DSTRAN - h e_j)) / 2h| and
/// the tolerance it must meet. Central differences err by h^2/6 |d3 STRESS/d DSTRAN3| plus
/// rounding eps |STRESS| / h. The return map bends on the strain scale eps_c = sigma_T / E (the
/// distance to the next change of active set or Lode branch is of that order), so
/// |d3 STRESS| <~ E / eps_c^2; with h = 1e-4 eps_c truncation is <~ 1.7e-9 E and rounding
/// ~1e-11 E. The bound 1e-8 E leaves a factor 6 over the truncation estimate (measured: at most
/// 1e-9 E) and is a million times below the smallest non-zero tangent entry (~1e-2 E), so a
/// transposed, mis-ordered or mis-scaled (tensor vs engineering shear) DDSDDE fails it.
template <class M> void check_tangent_by_differences(const M& m, Host base) {
  const Host at = [&] {
    Host h = base;
    h.call(m);
    return h;
  }();
  const double eps_c = sigma_T / E, h = 1e-4 * eps_c;
  double worst = 0, sigma_max = 0;
  for (int k = 0; k < base.ntens; ++k) sigma_max = std::max(sigma_max, std::abs(at.stress[k]));
  for (int j = 0; j < base.ntens; ++j) {
    Host plus = base, minus = base;
    plus.dstran[j] += h;
    minus.dstran[j] -= h;
    REQUIRE(plus.call(m).status == Status::ok);
    REQUIRE(minus.call(m).status == Status::ok);
    for (int i = 0; i < base.ntens; ++i) {
      const double fd = (plus.stress[i] - minus.stress[i]) / (2 * h);
      worst = std::max(worst, std::abs(fd - at.ddsdde[i + j * base.ntens]));
    }
  }
  const double tol = 1e-8 * E;
  INFO("worst |DDSDDE - central difference| = " << worst << " Pa, tolerance " << tol << " Pa (rounding alone "
                                                  << eps<double> * sigma_max / h << " Pa)");
  CHECK(worst <= tol);
}

/// An increment whose return is plastic and not on an active-set boundary (checked by the caller
/// through the finite differences themselves, which would show the kink).
Host loaded(Host h, const std::array<double, 6>& de) {
  h.dstran = de;
  return h;
}

} // namespace

TEST_CASE("umat: an elastic 3D increment is Hooke's law in Abaqus order with engineering shears", "[umat]") {
  Host h;
  h.dstran = {1e-5, -2e-5, 0.5e-5, 3e-5, -1e-5, 2e-5}; // 11 22 33 g12 g13 g23, small: elastic
  const auto out = h.call(ice());
  REQUIRE(out.status == Status::ok);
  CHECK_FALSE(out.plastic);
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double tr = h.dstran[0] + h.dstran[1] + h.dstran[2];
  const double scale = E * 3e-5;
  for (int i = 0; i < 3; ++i) CHECK(std::abs(h.stress[i] - (lambda * tr + 2 * G * h.dstran[i])) <= 16 * eps<double> * scale);
  for (int i = 3; i < 6; ++i) CHECK(std::abs(h.stress[i] - G * h.dstran[i]) <= 16 * eps<double> * scale); // tau = G gamma
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const double want = i < 3 && j < 3 ? (i == j ? lambda + 2 * G : lambda) : (i == j ? G : 0.0);
      CHECK(std::abs(h.D(i, j) - want) <= 16 * eps<double> * E);
    }
  // SSE is the work STRESS . DSTRAN / 2 from zero: engineering shears make the plain dot product the work
  double work = 0;
  for (int i = 0; i < 6; ++i) work += h.stress[i] * h.dstran[i] / 2;
  CHECK(std::abs(h.sse - work) <= 64 * eps<double> * std::abs(work));
  CHECK(h.scd == 0.0);
  CHECK(h.pnewdt == 1.0); // not asked to change
  CHECK(h.rpl == 0.0);
}

TEST_CASE("umat: a plastic 3D increment equals Material::update_with_tangent called directly", "[umat]") {
  const auto m = ice();
  Host h = loaded(Host{}, {-4e-4, 1e-4, 0.5e-4, 2e-4, -1e-4, 0.5e-4});
  h.stress = {-0.2e6, -0.1e6, 0.05e6, 0.03e6, 0.0, -0.02e6};
  h.statev[6] = 1e-5; // some earlier viscoplastic strain (Mandel xx)
  h.statev[12] = 2e-5;
  h.scd = 3.0;
  const Host before = h;
  const auto out = h.call(m);
  REQUIRE(out.status == Status::ok);
  CHECK(out.plastic);

  MaterialState<double> s;
  s.stress = mandel_stress(before.stress, 6);
  s.plastic_strain[0] = 1e-5;
  s.equivalent_plastic_strain = 2e-5;
  const auto r = m.update_with_tangent(s, mandel_strain(before.dstran, 6), before.dtime);
  REQUIRE(r.plastic);
  const Sym6<double> sigma = abaqus::to_stress(r.state.stress);
  const Mat6<double> C = abaqus::to_stiffness(r.tangent);
  const double sscale = r.state.stress.cwiseAbs().maxCoeff();
  for (int i = 0; i < 6; ++i) {
    CHECK(std::abs(h.stress[i] - sigma[i]) <= 4 * eps<double> * sscale);
    for (int j = 0; j < 6; ++j) CHECK(std::abs(h.D(i, j) - C(i, j)) <= 4 * eps<double> * E);
  }
  std::array<double, 13> packed;
  pack(r.state, std::span<double, 13>(packed));
  for (int k = 0; k < 13; ++k) CHECK(std::abs(h.statev[k] - packed[k]) <= 4 * eps<double> * std::max(std::abs(packed[k]), 1e-30));
  CHECK(h.statev[12] > 2e-5);                                                 // equivalent strain grew
  CHECK(std::abs(h.scd - (3.0 + r.dissipation)) <= 4 * eps<double> * h.scd); // Perzyna: creep dissipation
  CHECK(r.dissipation > 0);
  CHECK(h.spd == 0.0);
  CHECK(std::abs(h.sse - m.elastic().energy_density(r.state.stress)) <= 4 * eps<double> * h.sse);
}

TEST_CASE("umat: DDSDDE is d STRESS / d DSTRAN in 3D (central differences, column-major)", "[umat]") {
  const auto m = ice();
  SECTION("elastic") { check_tangent_by_differences(m, loaded(Host{}, {1e-5, -2e-5, 0.5e-5, 3e-5, -1e-5, 2e-5})); }
  SECTION("Mohr-Coulomb face, non-associated") {
    Host h = loaded(Host{}, {-4e-4, 1e-4, 0.5e-4, 2e-4, -1e-4, 0.5e-4});
    REQUIRE(Host(h).call(m).plastic);
    check_tangent_by_differences(m, h);
  }
  SECTION("tension cut-off") {
    Host h = loaded(Host{}, {1.2e-4, -0.3e-4, -0.4e-4, 0.2e-4, 0.1e-4, -0.1e-4});
    REQUIRE(Host(h).call(m).plastic);
    check_tangent_by_differences(m, h);
  }
  SECTION("Abbo-Sloan rounded surface") {
    Host h = loaded(Host{}, {-4e-4, 1e-4, 0.5e-4, 2e-4, -1e-4, 0.5e-4});
    h.props = {E, nu, c, phi_deg, psi_deg, sigma_T, fluidity, 25.0, 0.05e6};
    h.nprops = IceRounded::count;
    const auto mr = IceRounded::make(h.props.data(), h.nprops);
    REQUIRE(Host(h).call(mr).plastic);
    check_tangent_by_differences(mr, h);
  }
}

TEST_CASE("umat: plane strain (NDI = 3, NSHR = 1) is the 3D call with zero 13, 23 strains", "[umat]") {
  const auto m = ice();
  for (const std::array<double, 6> de : {std::array<double, 6>{1e-5, -2e-5, 0, 3e-5, 0, 0},
                                         std::array<double, 6>{-4e-4, 1e-4, 0, 2e-4, 0, 0},
                                         std::array<double, 6>{1.2e-4, -0.3e-4, 0, 0.2e-4, 0, 0}}) {
    Host p = Host::plane_strain(), full;
    p.stress = full.stress = {-0.1e6, 0.05e6, -0.02e6, 0.04e6, 0, 0};
    p.dstran = full.dstran = de;
    p.dstran[4] = p.dstran[5] = std::numeric_limits<double>::quiet_NaN(); // not in a 4-vector: never read
    p.stress[4] = p.stress[5] = std::numeric_limits<double>::quiet_NaN();
    const auto a = p.call(m), b = full.call(m);
    REQUIRE(a.status == Status::ok);
    REQUIRE(b.status == Status::ok);
    CHECK(a.plastic == b.plastic);
    for (int i = 0; i < 4; ++i) {
      CHECK(p.stress[i] == full.stress[i]);
      for (int j = 0; j < 4; ++j) CHECK(p.D(i, j) == full.D(i, j)); // the 4x4 block, packed with leading dimension 4
    }
    CHECK(std::isnan(p.stress[4])); // the UMAT wrote 4 components only
    CHECK(full.stress[4] == 0.0);   // and the 3D out-of-plane shears stay zero (z -> -z symmetry)
    CHECK(full.stress[5] == 0.0);
    CHECK(p.stress[2] != 0.0); // plane strain carries sigma_33
    for (int k = 0; k < umat::statev_count; ++k) CHECK(p.statev[k] == full.statev[k]);
  }
  Host h = Host::plane_strain();
  h.dstran = {-4e-4, 1e-4, 0, 2e-4, 0, 0};
  check_tangent_by_differences(m, h);
}

TEST_CASE("umat: STATEV carries the state across increments, rotated by DROT", "[umat]") {
  const auto m = ice();
  Host h;
  MaterialState<double> s;
  const std::array<double, 6> de{-2e-4, 0.5e-4, 0.2e-4, 1e-4, 0, 0};
  for (int n = 0; n < 3; ++n) { // three increments through STATEV equal three chained updates
    h.dstran = de;
    REQUIRE(h.call(m).status == Status::ok);
    s = m.update(s, mandel_strain(de, 6), 1.0).state;
  }
  for (int k = 0; k < 6; ++k) CHECK(std::abs(h.statev[6 + k] - s.plastic_strain[k]) <= 16 * eps<double> * s.plastic_strain.norm());
  CHECK(s.equivalent_plastic_strain > 0);

  // a rigid rotation of 90 degrees about 3 in the increment (NLGEOM): eps_vp_11 and eps_vp_22 swap
  Host r;
  r.statev[6] = 1e-3, r.statev[7] = -2e-3;
  const double drot[9] = {0, 1, 0, -1, 0, 0, 0, 0, 1}; // DROT(1,2) = -1, DROT(2,1) = 1, column-major
  std::copy(std::begin(drot), std::end(drot), r.drot);
  REQUIRE(r.call(m).status == Status::ok); // zero DSTRAN: elastic, only the rotation acts
  CHECK(std::abs(r.statev[6] - (-2e-3)) <= 4 * eps<double> * 2e-3);
  CHECK(std::abs(r.statev[7] - 1e-3) <= 4 * eps<double> * 2e-3);
}

TEST_CASE("umat: a failed update asks for a smaller increment and leaves STRESS and STATEV alone", "[umat]") {
  const auto m = ice();
  for (const bool nan_strain : {true, false}) {
    Host h;
    h.stress = {-0.1e6, 0.05e6, -0.02e6, 0.04e6, 0, 0};
    h.statev[8] = 1e-4;
    h.sse = 5, h.scd = 6;
    h.dstran = {-4e-4, 1e-4, 0, 2e-4, 0, 0};
    if (nan_strain)
      h.dstran[1] = std::numeric_limits<double>::quiet_NaN();
    else
      h.dtime = -1; // a negative time increment
    const Host before = h;
    const auto out = h.call(m);
    CHECK(out.status == Status::non_finite_input);
    CHECK(h.pnewdt == umat::cutback);
    CHECK(h.pnewdt < 1.0);
    CHECK(h.stress == before.stress);
    CHECK(h.statev == before.statev);
    CHECK(h.sse == 5.0);
    CHECK(h.scd == 6.0);
    for (int i = 0; i < 36; ++i) CHECK(std::isfinite(h.ddsdde[i])); // the elastic stiffness, not garbage
    CHECK(h.D(0, 0) == Approx(m.elastic().p_wave()));
  }
  Host h; // a host that already asked for less keeps its own smaller value
  h.dstran[0] = std::numeric_limits<double>::infinity();
  h.pnewdt = 0.1;
  h.call(m);
  CHECK(h.pnewdt == 0.1);
}

TEST_CASE("umat: PROPS build the documented material, bad PROPS and sizes name themselves", "[umat]") {
  Host a = loaded(Host{}, {-4e-4, 1e-4, 0.5e-4, 2e-4, -1e-4, 0.5e-4}), b = a;
  a.call_props<Ice>();
  const Ice::material_type by_hand{IsotropicElastic<double>::from_young_poisson(E, nu),
                                Perzyna{WithTensionCutoff{MohrCoulomb<double>{c, deg(phi_deg), deg(psi_deg)}, sigma_T}, fluidity}};
  b.call(by_hand);
  CHECK(a.stress == b.stress);
  CHECK(a.ddsdde == b.ddsdde);
  CHECK(a.statev == b.statev);

  auto named = [](auto edit) {
    Host h;
    edit(h);
    return test::parameter_named_by([&] { h.call_props<Ice>(); });
  };
  CHECK(named([](Host& h) { h.props[0] = -1; }) == "PROPS(1) E");
  CHECK(named([](Host& h) { h.props[1] = 0.5; }) == "PROPS(2) nu");
  CHECK(named([](Host& h) { h.props[2] = -1; }) == "PROPS(3) c");
  CHECK(named([](Host& h) { h.props[3] = 90; }) == "PROPS(4) phi");
  CHECK(named([](Host& h) { h.props[4] = 31; }) == "PROPS(5) psi");
  CHECK(named([](Host& h) { h.props[5] = 1e6; }) == "PROPS(6) sigma_T"); // above c cot(phi) = 0.87 MPa
  CHECK(named([](Host& h) { h.props[6] = -1; }) == "PROPS(7) gamma");
  CHECK(named([](Host& h) { h.nprops = 6; }) == "NPROPS");
  CHECK(named([](Host& h) { h.ndi = 2, h.ntens = 3; }) == "NDI");
  CHECK(named([](Host& h) { h.nshr = 2, h.ntens = 5; }) == "NSHR");
  CHECK(named([](Host& h) { h.ntens = 5; }) == "NTENS");
  CHECK(named([](Host& h) { h.nstatv = 12; }) == "NSTATV");
  CHECK(test::parameter_named_by([] {
          const double p[9] = {E, nu, c, phi_deg, psi_deg, sigma_T, fluidity, 30.0, 0};
          IceRounded::make(p, 9);
        }) == "PROPS(8) theta_T");
  CHECK(test::parameter_named_by([] {
          const double p[9] = {E, nu, c, phi_deg, psi_deg, sigma_T, fluidity, 25.0, 1e7};
          IceRounded::make(p, 9);
        }) == "PROPS(9) a");
}

TEST_CASE("umat: an elastic-only Material runs through the same entry point", "[umat]") {
  Material elastic{IsotropicElastic<double>::from_young_poisson(E, nu)};
  Host h;
  h.dstran = {-4e-4, 1e-4, 0.5e-4, 2e-4, -1e-4, 0.5e-4};
  REQUIRE(h.call(elastic).status == Status::ok);
  const double G = E / (2 * (1 + nu));
  CHECK(std::abs(h.stress[3] - G * 2e-4) <= 16 * eps<double> * E * 4e-4);
  CHECK(h.spd == 0.0);
  CHECK(h.scd == 0.0);
  for (int k = 6; k < 13; ++k) CHECK(h.statev[k] == 0.0);
}

TEST_CASE("umat: a float Material runs on Abaqus's double arrays", "[umat]") {
  const auto m32 = umat::IceProps<float>::make(Host{}.props.data(), Ice::count);
  Host a = loaded(Host{}, {-4e-4, 1e-4, 0.5e-4, 2e-4, -1e-4, 0.5e-4}), b = a;
  a.stress = b.stress = {-0.2e6, -0.1e6, 0.05e6, 0.03e6, 0.0, -0.02e6};
  REQUIRE(a.call(m32).status == Status::ok);
  REQUIRE(b.call(ice()).status == Status::ok);
  // the float return differs from the double one by float rounding of inputs of size |sigma| and
  // E |d eps|, through a return that is Lipschitz with constant ~1: a few float eps of the largest
  // stress or of E (16 allowed; measured 1.4 and 1.7)
  double scale = 0;
  for (int k = 0; k < 6; ++k) scale = std::max(scale, std::abs(b.stress[k]));
  for (int k = 0; k < 6; ++k) CHECK(std::abs(a.stress[k] - b.stress[k]) <= 16 * eps<float> * scale);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) CHECK(std::abs(a.D(i, j) - b.D(i, j)) <= 16 * eps<float> * E);
  for (int k = 0; k < umat::statev_count; ++k) CHECK(double(float(a.statev[k])) == a.statev[k]); // float values, exactly
}

TEST_CASE("umat: a hardening surface's internal variables live in STATEV(14..)", "[umat][hardening]") {
  const auto el = IsotropicElastic<double>::from_young_poisson(E, nu);
  const SofteningMohrCoulomb<double, LinearHardening<double>> mc({c, -5e7, 0.1e6}, deg(phi_deg), deg(psi_deg));
  const Material library(el, Perzyna(mc, fluidity));
  const Material user(el, RateIndependent(user_hardening_test::SofteningDruckerPrager<double>{0.1, 1e6, -2e8}));
  auto drive = [&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    STATIC_REQUIRE(umat::statev_count_of<M> == 14);
    Host h;
    h.nstatv = 14;
    h.statev.assign(14, 0.0);
    typename M::State s;
    for (int k = 0; k < 30; ++k) {
      h.dstran = {-1e-4, 3e-5, 2e-5, 1e-5, 0, 0}; // engineering shear, Abaqus order
      // the direct update starts from the stress the host hands over: STRESS's tensor shears
      // times sqrt 2 need not give back the Mandel entries' last bit
      s.stress = abaqus::from_stress<double>(Sym6<double>(Eigen::Map<const Sym6<double>>(h.stress.data())));
      const auto out = h.call(m);
      REQUIRE(succeeded(out.status));
      const auto r = m.update_with_tangent(s, abaqus::from_strain(Sym6<double>(Eigen::Map<const Sym6<double>>(h.dstran.data()))), 1.0);
      s = r.state;
      // the host's copy of the state is the direct update's, bit for bit
      CHECK(h.statev[13] == s.internal[0]);
      CHECK(h.statev[12] == s.equivalent_plastic_strain);
    }
    CHECK(s.internal[0] > 0.0);
    // a deck that declares 13 state variables is refused, naming NSTATV and the count it needs
    Host short_deck;
    CHECK_THROWS_WITH(short_deck.call(m), Catch::Contains("NSTATV") && Catch::Contains("[14, inf)"));
  };
  drive(library);
  drive(user);
}
