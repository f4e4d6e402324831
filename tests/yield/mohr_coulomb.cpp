// Seed 000 eq 4-5 (Mohr-Coulomb with the Lode angle), sharp and Abbo-Sloan rounded, against the
// principal-stress form, the reference states of tests/data/mc, MOOSE's gold stresses and
// central finite differences.
#include "support.hpp"

#include <icefrac/yield/mohr_coulomb.hpp>

using namespace icefrac;
using icefrac::test::eps;

namespace {
using icefrac::test::diag;
template <class T> Sym6<T> from_row(const test::Table& t, size_t r, double unit = 1.0) {
  Mat3<T> A;
  A << T(t.num(r, "sxx") * unit), T(t.num(r, "sxy") * unit), T(t.num(r, "sxz") * unit), //
      T(t.num(r, "sxy") * unit), T(t.num(r, "syy") * unit), T(t.num(r, "syz") * unit),  //
      T(t.num(r, "sxz") * unit), T(t.num(r, "syz") * unit), T(t.num(r, "szz") * unit);
  return from_matrix(A);
}
/// central differences of f at x, step h per component
template <class T, class F> Sym6<T> fd_gradient(F f, const Sym6<T>& x, T h) {
  Sym6<T> g;
  for (int k = 0; k < 6; ++k) {
    Sym6<T> a = x, b = x;
    a[k] += h;
    b[k] -= h;
    g[k] = (f(a) - f(b)) / (2 * h);
  }
  return g;
}
template <class T, class G> Mat6<T> fd_jacobian(G g, const Sym6<T>& x, T h) {
  Mat6<T> J;
  for (int k = 0; k < 6; ++k) {
    Sym6<T> a = x, b = x;
    a[k] += h;
    b[k] -= h;
    J.col(k) = (g(a) - g(b)) / (2 * h);
  }
  return J;
}
} // namespace

TEMPLATE_TEST_CASE("seed 000 eq 4 equals the principal-stress Mohr-Coulomb on 10^4 random stresses", "[yield]", float,
                   double) {
  using T = TestType;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, 3);
  const T phis[] = {T(0), deg(T(10)), deg(T(30)), deg(T(45))};
  for (int n = 0; n < 10000; ++n) {
    const T phi = phis[pick(rng)], c = T(0.5) + T(pick(rng)) / 2;
    const MohrCoulomb<T> mc(c, phi);
    const Sym6<T> m = test::random_sym6<T>(rng, T(10));
    const auto inv = invariants(m);
    const T eq4 = mohr_coulomb_eq4(inv.I1, inv.J2, inv.lode, c, phi);
    // eq 4 reaches the corners through an asin: its error there is sqrt(eps) of the stress
    CHECK(std::abs(mc.value(m) - eq4) <= 16 * std::sqrt(eps<T>) * (m.norm() + c));
    CHECK(mc.value(m) <= mc.upper_bound(m) + 16 * eps<T> * (m.norm() + c));
  }
}

TEMPLATE_TEST_CASE("Mohr-Coulomb at the named states (tests/data/mc)", "[yield]", float, double) {
  using T = TestType;
  const auto t = test::read_csv("mc/invariants_named_states.csv");
  const MohrCoulomb<T> sharp(T(0.5), deg(T(30)));
  for (size_t r = 0; r < t.rows.size(); ++r) {
    INFO(t.str(r, "name"));
    const Sym6<T> m = from_row<T>(t, r);
    CHECK(sharp.value(m) == Approx(t.num(r, "F")).margin(32 * eps<T> * 6));
    // the rounded surface without apex rounding is the sharp one wherever |theta| <= theta_T
    const MohrCoulomb<T, AbboSloan> round(T(0.5), deg(T(30)), Rounding<T>{deg(T(25)), T(0)});
    if (std::abs(t.num(r, "Theta_deg")) < 24.0) CHECK(round.value(m) == Approx(t.num(r, "F")).margin(64 * eps<T> * 6));
    if (std::abs(t.num(r, "Theta_deg")) > 29.0) CHECK(round.value(m) > sharp.value(m)); // rounding is outside MC
  }
}

TEMPLATE_TEST_CASE("F, Lode angle and gradient of F_gradient_random (tests/data/mc)", "[yield]", float, double) {
  using T = TestType;
  const auto t = test::read_csv("mc/F_gradient_random.csv");
  REQUIRE(t.rows.size() >= 20);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const T phi = deg(T(t.num(r, "phi_deg"))), c = T(t.num(r, "c"));
    const Sym6<T> m = from_row<T>(t, r);
    const MohrCoulomb<T> mc(c, phi);
    const auto vg = mc.value_gradient(m);
    CHECK(vg.value == Approx(t.num(r, "F")).margin(64 * eps<T> * 20));
    CHECK(to_deg(lode_angle(m)) == Approx(t.num(r, "Theta_deg")).margin(to_deg(8 * std::sqrt(eps<T>))));
    // tensor components; Mandel shears carry sqrt 2
    const T r2 = sqrt2<T>;
    Sym6<T> expected;
    expected << T(t.num(r, "dF_xx")), T(t.num(r, "dF_yy")), T(t.num(r, "dF_zz")), r2 * T(t.num(r, "dF_yz")),
        r2 * T(t.num(r, "dF_xz")), r2 * T(t.num(r, "dF_xy"));
    // the principal-form gradient has eigenvector accuracy, eps over the relative eigen-gap
    CHECK((vg.gradient - expected).norm() <= 1e3 * eps<T>);
    // the rounded surface without apex rounding agrees below the transition angle
    const MohrCoulomb<T, AbboSloan> round(c, phi, Rounding<T>{deg(T(25)), T(0)});
    if (std::abs(t.num(r, "Theta_deg")) < 24.0) {
      const auto rg = round.value_gradient(m);
      CHECK(rg.value == Approx(t.num(r, "F")).margin(64 * eps<T> * 20));
      CHECK((rg.gradient - expected).norm() <= 1e3 * eps<T>);
    }
  }
}

TEMPLATE_TEST_CASE("Abbo-Sloan C2 rounding: K at the corners (abbo_sloan_K.csv)", "[yield]", float, double) {
  using T = TestType;
  const auto t = test::read_csv("mc/abbo_sloan_K.csv");
  REQUIRE(t.rows.size() == 8);
  // at TC diag(-1,-1,-5) and TE diag(-1,-5,-5): sqrt(J2) K = F + c cos(phi) - I1/3 sin(phi)
  const Sym6<T> tc = diag<T>(-1, -1, -5), te = diag<T>(-1, -5, -5);
  const T sj2 = std::sqrt(T(16) / T(3));
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const T phi = deg(T(t.num(r, "phi_deg"))), thetaT = deg(T(t.num(r, "thetaT_deg")));
    const MohrCoulomb<T, AbboSloan> round(T(1), phi, Rounding<T>{thetaT, T(0)});
    const MohrCoulomb<T> sharp(T(1), phi);
    auto K = [&](const auto& y, const Sym6<T>& m) { return (y.value(m) + std::cos(phi) - trace(m) / 3 * std::sin(phi)) / sj2; };
    // x = sin 3 theta is exact at +-1 for these states, so K is evaluated at the corner itself
    CHECK(K(round, tc) == Approx(t.num(r, "K_C2_p30")).margin(64 * eps<T>));
    CHECK(K(round, te) == Approx(t.num(r, "K_C2_m30")).margin(64 * eps<T>));
    CHECK(K(sharp, tc) == Approx(t.num(r, "K_MC_p30")).margin(64 * eps<T>));
    CHECK(K(sharp, te) == Approx(t.num(r, "K_MC_m30")).margin(64 * eps<T>));
  }
}

TEST_CASE("Abbo-Sloan K is C2 across the transition angle", "[yield]") {
  using T = double;
  for (double phi_deg : {0.0, 20.0, 30.0, 50.0}) {
    const auto f = AbboSloanLode<T>::make(std::sin(deg(phi_deg)), deg(25.0));
    for (double side : {1.0, -1.0}) {
      const T xT = side * f.x_T, d = 1e-9;
      T a0, a1, a2, b0, b1, b2;
      f.eval(xT * (1 - d), a0, a1, a2); // MC side
      f.eval(xT * (1 + d), b0, b1, b2); // rounded side
      // jumps of order (d x_T) times the next derivative: continuity of value, slope, curvature
      CHECK(std::abs(a0 - b0) < 1e-8);
      CHECK(std::abs(a1 - b1) < 1e-7);
      CHECK(std::abs(a2 - b2) < 1e-5 * (1 + std::abs(a2)));
    }
  }
}

namespace {
struct MooseCase {
  const char* file;
  double c, phi_deg, tip, edge_deg;
  bool all_plastic;
  double tol; // |F|/c on plastic rows (MOOSE's own tolerance)
};
} // namespace

TEST_CASE("MOOSE gold stresses lie on the rounded surface (moose_*.csv)", "[yield]") {
  using T = double;
  // parameters from tests/data/mc/moose_cases.json; MOOSE's tip smoother is a sin(phi)
  const MooseCase cases[] = {{"mc/moose_small_deform1_uo.csv", 10, 60, 4, 25, true, 1e-9},
                             {"mc/moose_small_deform2_small_strain.csv", 10, 20, 4, 20, true, 2e-5},
                             {"mc/moose_small_deform3.csv", 10, 50, 4, 20, false, 1e-9}};
  for (const auto& mc_case : cases) {
    INFO(mc_case.file);
    const auto t = test::read_csv(mc_case.file);
    const T phi = deg(mc_case.phi_deg);
    const MohrCoulomb<T, AbboSloan> y(mc_case.c, phi, Rounding<T>{deg(mc_case.edge_deg), mc_case.tip / std::sin(phi)});
    for (size_t r = 0; r < t.rows.size(); ++r) {
      const Sym6<T> m = diag<T>(t.num(r, "s_xx"), t.num(r, "s_yy"), t.num(r, "s_zz"));
      const T F = y.value(m), f_gold = t.num(r, "f");
      CHECK(std::abs(F - f_gold) <= 1e-12 * mc_case.c);
      if (mc_case.all_plastic) CHECK(std::abs(F) <= mc_case.tol * mc_case.c);
    }
  }
  SECTION("planar1: the sharp apex c cot(phi)") {
    const auto t = test::read_csv("mc/moose_planar1.csv");
    const MohrCoulomb<T> y(10.0, 1.04719756);
    const Sym6<T> m = diag<T>(t.num(0, "s_xx"), t.num(0, "s_yy"), t.num(0, "s_zz"));
    CHECK(std::abs(y.value(m)) <= 1e-8 * 10);
    CHECK(y.apex_mean_stress() == Approx(t.num(0, "s_xx")).epsilon(1e-8));
  }
  SECTION("uni_axial1: friction angle hardening phi(kappa) = res + (v0 - res) exp(-rate kappa)") {
    const auto t = test::read_csv("mc/moose_uni_axial1.csv");
    for (size_t r = 0; r < t.rows.size(); ++r) {
      const T kappa = t.num(r, "mc_int");
      const T phi = 0.6981317 + (0.0 - 0.6981317) * std::exp(-1e4 * kappa);
      const MohrCoulomb<T, AbboSloan> y(1e7, phi, Rounding<T>{deg(25.0), 0.0});
      const Sym6<T> m = diag<T>(t.num(r, "s_xx"), t.num(r, "s_yy"), t.num(r, "s_zz"));
      // MOOSE prints f to ~1e-7 Pa absolute on a 1e7 Pa cohesion
      CHECK(std::abs(y.value(m) - t.num(r, "f")) <= 1e-8 * 1e7);
    }
  }
}

TEMPLATE_TEST_CASE("rounded gradient and Hessian against central differences, corners included", "[yield]", float,
                   double) {
  using T = TestType;
  std::mt19937_64 rng(5);
  // central differences: truncation h^2 f''' plus rounding eps f / h; h = cbrt(eps) balances them
  const T h_rel = std::cbrt(eps<T>);
  const T tol = 200 * std::pow(eps<T>, T(2) / 3);
  const MohrCoulomb<T, AbboSloan> y(T(1), deg(T(30)), deg(T(10)), Rounding<T>{deg(T(25)), T(0.3)});
  for (int n = 0; n < 300; ++n) {
    Sym6<T> m = test::random_sym6<T>(rng, T(3));
    if (n % 3 == 1) m = from_principal<T>(Vec3<T>(-1, -1, -5), test::random_rotation<T>(rng)); // TC corner
    if (n % 3 == 2) m = from_principal<T>(Vec3<T>(1, -2, -2), test::random_rotation<T>(rng));  // TE corner
    const T h = h_rel * (m.norm() + 1);
    const auto d = y.value_gradient_hessian(m);
    const Sym6<T> g_fd = fd_gradient<T>([&](const Sym6<T>& x) { return y.value(x); }, m, h);
    CHECK((d.gradient - g_fd).norm() <= tol * (1 + d.gradient.norm()));
    const Mat6<T> H_fd = fd_jacobian<T>([&](const Sym6<T>& x) { return y.value_gradient(x).gradient; }, m, h);
    CHECK((d.hessian - H_fd).norm() <= tol * (m.norm() + 1) * (1 + d.hessian.norm()));
    const auto p = y.potential_gradient_hessian(m);
    const Mat6<T> Hp_fd = fd_jacobian<T>([&](const Sym6<T>& x) { return y.potential_gradient(x); }, m, h);
    CHECK((p.hessian - Hp_fd).norm() <= tol * (m.norm() + 1) * (1 + p.hessian.norm()));
    CHECK((d.hessian - d.hessian.transpose()).norm() <= 64 * eps<T> * (1 + d.hessian.norm()));
    // principal-space form agrees with the tensor form for a diagonal stress
    const Vec3<T> pv = principal_values(m);
    const auto dp = y.smooth_yield(pv);
    const auto dd = y.value_gradient_hessian(diag<T>(pv[0], pv[1], pv[2]));
    CHECK(dp.value == Approx(dd.value).margin(64 * eps<T> * (m.norm() + 1)));
    CHECK((dp.gradient - dd.gradient.template head<3>()).norm() <= 64 * eps<T>);
    CHECK((dp.hessian - dd.hessian.template topLeftCorner<3, 3>()).norm() <= 1e3 * eps<T> * (1 + dp.hessian.norm()));
  }
}

TEMPLATE_TEST_CASE("sharp gradient and Hessian against central differences away from the corners", "[yield]", float,
                   double) {
  using T = TestType;
  std::mt19937_64 rng(6);
  const T h_rel = std::cbrt(eps<T>);
  const T tol = 200 * std::pow(eps<T>, T(2) / 3);
  const MohrCoulomb<T> y(T(1), deg(T(30)), deg(T(15)));
  int tested = 0;
  for (int n = 0; n < 400; ++n) {
    const Sym6<T> m = test::random_sym6<T>(rng, T(3));
    const Vec3<T> p = principal_values(m);
    const T gap = std::min(p[0] - p[1], p[1] - p[2]);
    if (gap < T(0.3) * (p[0] - p[2])) continue; // the Hessian grows like 1/gap near the edges
    ++tested;
    const T h = h_rel * (m.norm() + 1);
    const auto d = y.value_gradient_hessian(m);
    const Sym6<T> g_fd = fd_gradient<T>([&](const Sym6<T>& x) { return y.value(x); }, m, h);
    CHECK((d.gradient - g_fd).norm() <= tol * (1 + d.gradient.norm()));
    const Mat6<T> H_fd = fd_jacobian<T>([&](const Sym6<T>& x) { return y.value_gradient(x).gradient; }, m, h);
    CHECK((d.hessian - H_fd).norm() <= tol * (m.norm() + 1) * (1 + d.hessian.norm()));
    const Mat6<T> Hp_fd = fd_jacobian<T>([&](const Sym6<T>& x) { return y.potential_gradient(x); }, m, h);
    CHECK((y.potential_gradient_hessian(m).hessian - Hp_fd).norm() <= tol * (m.norm() + 1) * (1 + d.hessian.norm()));
  }
  CHECK(tested > 50);
}

TEMPLATE_TEST_CASE("F is isotropic: invariant under rotation, gradient rotates with the stress", "[yield]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(8);
  const MohrCoulomb<T> sharp(T(1), deg(T(30)));
  const MohrCoulomb<T, AbboSloan> round(T(1), deg(T(30)), Rounding<T>{deg(T(27)), T(0.2)});
  for (int n = 0; n < 200; ++n) {
    const Sym6<T> m = test::random_sym6<T>(rng, T(5));
    const Mat3<T> R = test::random_rotation<T>(rng);
    const Sym6<T> mr = from_matrix<T>(R * to_matrix(m) * R.transpose());
    CHECK(sharp.value(mr) == Approx(sharp.value(m)).margin(64 * eps<T> * (m.norm() + 1)));
    CHECK(round.value(mr) == Approx(round.value(m)).margin(64 * eps<T> * (m.norm() + 1)));
    const Sym6<T> g = round.value_gradient(m).gradient;
    const Sym6<T> gr = from_matrix<T>(R * to_matrix(g) * R.transpose());
    CHECK((round.value_gradient(mr).gradient - gr).norm() <= 256 * eps<T> * (1 + g.norm()));
  }
}

TEMPLATE_TEST_CASE("the corners and the apex: finite values, bounded gradients", "[yield]", float, double) {
  using T = TestType;
  const MohrCoulomb<T> sharp(T(1), deg(T(30)));
  const MohrCoulomb<T, AbboSloan> round(T(1), deg(T(30)), Rounding<T>{deg(T(25)), T(0.1)});
  const MohrCoulomb<T, AbboSloan> round_sharp_apex(T(1), deg(T(30)), Rounding<T>{deg(T(25)), T(0)});
  const T apex = std::sqrt(T(3)); // c cot(30 deg)
  for (const Sym6<T>& m : {diag<T>(-1, -1, -5), diag<T>(0, 0, -2), diag<T>(1, 0, 0), diag<T>(apex, apex, apex),
                           diag<T>(5, 5, 5), diag<T>(-7, -7, -7), Sym6<T>(Sym6<T>::Zero())}) {
    for (const auto& d : {round.value_gradient_hessian(m), round_sharp_apex.value_gradient_hessian(m)}) {
      CHECK(std::isfinite(d.value));
      CHECK(d.gradient.allFinite());
      CHECK(d.hessian.allFinite());
      CHECK(d.gradient.norm() < 2);
    }
    const auto s = sharp.value_gradient_hessian(m);
    CHECK(std::isfinite(s.value));
    CHECK(s.gradient.allFinite());
    CHECK(s.hessian.allFinite());
  }
  // at the sharp apex F = 0; the rounded apex moves inwards by a
  CHECK(sharp.value(diag<T>(apex, apex, apex)) == Approx(0).margin(16 * eps<T>));
  CHECK(round.value(diag<T>(apex - T(0.1), apex - T(0.1), apex - T(0.1))) == Approx(0).margin(16 * eps<T>));
  CHECK(round.apex_mean_stress() == Approx(apex - T(0.1)).epsilon(16 * eps<T>));
  // triaxial_peak: the uniaxial compressive strength is sigma_c = 2c cos(phi)/(1 - sin(phi)) = sqrt3 for c = 0.5
  const MohrCoulomb<T> half(T(0.5), deg(T(30)));
  CHECK(half.uniaxial_compressive_strength() == Approx(1.7320508075688772).epsilon(8 * eps<T>));
}

TEMPLATE_TEST_CASE("Mohr-Coulomb parameters are validated", "[yield]", float, double) {
  using T = TestType;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK_THROWS_AS(MohrCoulomb<T>(T(-1), T(0.5)), ParameterError);
  CHECK_THROWS_AS(MohrCoulomb<T>(nan, T(0.5)), ParameterError);
  CHECK_THROWS_AS(MohrCoulomb<T>(T(1), pi<T> / 2), ParameterError);
  CHECK_THROWS_AS(MohrCoulomb<T>(T(1), T(-0.1)), ParameterError);
  CHECK_THROWS_AS(MohrCoulomb<T>(T(1), nan), ParameterError);
  CHECK_THROWS_AS(MohrCoulomb<T>(T(1), T(0.5), T(0.6)), ParameterError); // psi > phi
  CHECK_THROWS_AS((MohrCoulomb<T, AbboSloan>(T(1), T(0.5), Rounding<T>{pi<T> / 6, T(0)})), ParameterError);
  CHECK_THROWS_AS((MohrCoulomb<T, AbboSloan>(T(1), T(0.5), Rounding<T>{T(0.3), T(-1)})), ParameterError);
  CHECK_THROWS_AS((MohrCoulomb<T, AbboSloan>(T(1), deg(T(30)), Rounding<T>{T(0.3), T(2)})), ParameterError);
  try {
    MohrCoulomb<T>(T(1), T(2));
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == "phi");
  }
  CHECK_NOTHROW(MohrCoulomb<T>(T(0), T(0)));
  CHECK_NOTHROW(MohrCoulomb<T>(T(1e-12), T(1e-8)));
  CHECK_NOTHROW(MohrCoulomb<T>(T(1e9), deg(T(89))));
  static_assert(PrincipalYieldSurface<MohrCoulomb<T>>);
  static_assert(PrincipalYieldSurface<MohrCoulomb<T, AbboSloan>>);
}

TEMPLATE_TEST_CASE("Lode function K(theta) and the Abbo-Sloan coefficients", "[yield][lode]", float, double) {
  using T = TestType;
  for (double phi_deg : {0.0, 20.0, 30.0, 50.0}) {
    const T s = std::sin(deg(T(phi_deg))), thetaT = deg(T(25));
    // seed 000 eq 4 at the corners: K(+-pi/6) = sqrt(3)/2 -+ sin(phi)/(2 sqrt(3))
    CHECK(mohr_coulomb_lode(pi<T> / 6, s) == Approx(std::sqrt(T(3)) / 2 - s / (2 * std::sqrt(T(3)))).epsilon(8 * eps<T>));
    CHECK(mohr_coulomb_lode(-pi<T> / 6, s) == Approx(std::sqrt(T(3)) / 2 + s / (2 * std::sqrt(T(3)))).epsilon(8 * eps<T>));
    for (int side : {1, -1}) {
      const auto c = abbo_sloan_coefficients(s, thetaT, side);
      const T t = side * thetaT, x = std::sin(3 * t), c3 = std::cos(3 * t);
      // value and slope meet plain MC at the transition angle: K = A + B x + C x^2,
      // dK/dtheta = 3 cos(3 theta) (B + 2 C x); curvature: the C2 test above
      const T scale = 1 + std::abs(c.A) + std::abs(c.B) + std::abs(c.C);
      CHECK(std::abs(c.A + (c.B + c.C * x) * x - mohr_coulomb_lode(t, s)) <= 64 * eps<T> * scale);
      CHECK(std::abs(3 * c3 * (c.B + 2 * c.C * x) - mohr_coulomb_lode_derivative(t, s)) <= 64 * eps<T> * scale);
      // the rounded surface uses exactly these coefficients beyond theta_T
      const MohrCoulomb<T, AbboSloan> round(T(1), deg(T(phi_deg)), Rounding<T>{thetaT, T(0)});
      const AbboSloanLode<T>& K = round.yield_lode();
      const T tb = side * deg(T(28)), xb = std::sin(3 * tb);
      CHECK(K(tb) == Approx(c.A + (c.B + c.C * xb) * xb).epsilon(16 * eps<T>));
    }
  }
}

TEMPLATE_TEST_CASE("rounded surface in principal space: the plain zone is the principal-stress form, values alone agree",
                   "[yield]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(11);
  // without apex rounding, inside the transition angle the rounded F is seed 000 eq 4 itself,
  // ((1 + sin phi) sigma_1 - (1 - sin phi) sigma_3)/2 - c cos(phi): smooth_yield evaluates it there
  // from the sorted principal values (no Lode angle), so agreement to a few eps |sigma| is an
  // equation check; its gradient is the plane's normal, its Hessian zero (no apex term)
  const T theta_T = deg(T(25));
  const MohrCoulomb<T, AbboSloan> plain(T(1), deg(T(30)), Rounding<T>{theta_T, T(0)});
  const MohrCoulomb<T, AbboSloan> apex(T(1), deg(T(30)), deg(T(10)), Rounding<T>{theta_T, T(0.3)});
  const MohrCoulomb<T> sharp(T(1), deg(T(30)));
  const T s = std::sin(deg(T(30)));
  int in_zone = 0;
  for (int n = 0; n < 2000; ++n) {
    const Vec3<T> p = principal_values(test::random_sym6<T>(rng, T(3)));
    const T scale = p.cwiseAbs().maxCoeff() + 1;
    // plain zone: |theta| <= theta_T with theta from the invariants (its own asin route)
    if (std::abs(lode_angle(diag<T>(p[0], p[1], p[2]))) <= theta_T * (1 - 1e-3)) {
      ++in_zone;
      const auto d = plain.smooth_yield(p);
      CHECK(d.value == Approx(sharp.principal_value(p)).margin(16 * eps<T> * scale));
      CHECK((d.gradient - Vec3<T>(T(0.5) * (1 + s), 0, T(-0.5) * (1 - s))).norm() <= 16 * eps<T>);
      CHECK(d.hessian.norm() == T(0));
    }
    // the value-only route (the yield checks) is the same arithmetic as the value with derivatives
    CHECK(plain.smooth_yield_value(p) == plain.smooth_yield(p).value);
    CHECK(apex.smooth_yield_value(p) == apex.smooth_yield(p).value);
  }
  CHECK(in_zone > 500); // the random spectra do sample the plain zone
}
