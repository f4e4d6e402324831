// seed 000 eq 1 both ways, stiffness and compliance, parameters and their errors.
#include "support.hpp"

#include <icefrac/core/invariants.hpp>
#include <icefrac/elastic/isotropic.hpp>

using namespace icefrac;
using icefrac::test::eps;

TEMPLATE_TEST_CASE("(E, nu) and (K, G) describe the same material", "[elastic]", float, double) {
  using T = TestType;
  const auto a = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33));
  CHECK(a.young() == Approx(9.5e9).epsilon(8 * eps<T>));
  CHECK(a.poisson() == Approx(0.33).epsilon(16 * eps<T>));
  const auto b = IsotropicElastic<T>::from_bulk_shear(a.bulk(), a.shear());
  CHECK(b.young() == Approx(a.young()).epsilon(8 * eps<T>));
  CHECK(a.lame_lambda() == Approx(9.5e9 * 0.33 / (1.33 * (1 - 0.66))).epsilon(16 * eps<T>));
}

TEMPLATE_TEST_CASE("seed 000 eq 1: the strain rate from a stress rate, as printed", "[elastic]", float, double) {
  using T = TestType;
  const auto ice = IsotropicElastic<T>::from_bulk_shear(T(7.9e9), T(3.6e9));
  std::mt19937_64 rng(21);
  for (int n = 0; n < 200; ++n) {
    const Sym6<T> sig_dot = test::random_sym6<T>(rng, T(1e6));
    // eq 1 term by term on 3x3 matrices: sigma'_ij / 2G + sigma_kk / 9K delta_ij
    const Mat3<T> S = to_matrix(sig_dot);
    const T kk = S.trace();
    const Mat3<T> dev = S - (kk / 3) * Mat3<T>::Identity();
    const Mat3<T> expected = dev / (2 * ice.shear()) + (kk / (9 * ice.bulk())) * Mat3<T>::Identity();
    const Sym6<T> got = ice.strain_rate(sig_dot);
    CHECK((to_matrix(got) - expected).norm() <= 16 * eps<T> * expected.norm());
    // and back again: the two directions are inverse
    CHECK((ice.stress_rate(got) - sig_dot).norm() <= 32 * eps<T> * sig_dot.norm());
    CHECK((ice.stiffness() * got - sig_dot).norm() <= 32 * eps<T> * sig_dot.norm());
  }
}

TEMPLATE_TEST_CASE("uniaxial stress, hydrostatic pressure and pure shear", "[elastic]", float, double) {
  using T = TestType;
  const T E = T(9.5e9), nu = T(0.3);
  const auto ice = IsotropicElastic<T>::from_young_poisson(E, nu);
  Sym6<T> s = Sym6<T>::Zero();
  s[2] = T(-2e6);
  const Sym6<T> e = ice.strain_rate(s);
  CHECK(e[2] == Approx(-2e6 / E).epsilon(16 * eps<T>));
  CHECK(e[0] == Approx(nu * 2e6 / E).epsilon(16 * eps<T>));
  CHECK(e[1] == Approx(e[0]).epsilon(4 * eps<T>));
  const Sym6<T> p = -T(1e6) * identity2<T>();
  CHECK(trace(ice.strain_rate(p)) == Approx(-3e6 / (3 * ice.bulk())).epsilon(16 * eps<T>));
  Sym6<T> gamma = Sym6<T>::Zero();
  gamma[5] = sqrt2<T> * T(0.5e-3); // eps_xy = gamma_xy / 2 = 0.5e-3
  CHECK(ice.stress_rate(gamma)[5] / sqrt2<T> == Approx(ice.shear() * 1e-3).epsilon(16 * eps<T>));
}

TEMPLATE_TEST_CASE("stiffness times compliance is the identity, both are symmetric positive definite", "[elastic]", float,
                   double) {
  using T = TestType;
  for (T nu : {T(-0.99), T(-0.2), T(0), T(0.33), T(0.4999)}) {
    const auto ice = IsotropicElastic<T>::from_young_poisson(T(9.5e9), nu);
    const Mat6<T> D = ice.stiffness(), C = ice.compliance();
    // each entry of D C sums products whose size is set by K/G: the error scales with it
    const T ratio = std::max(ice.bulk() / ice.shear(), ice.shear() / ice.bulk());
    CHECK((D * C - Mat6<T>::Identity()).norm() <= 32 * eps<T> * ratio);
    CHECK((D - D.transpose()).norm() == T(0));
    Eigen::SelfAdjointEigenSolver<Mat6<T>> es(D);
    CHECK(es.eigenvalues().minCoeff() > T(0));
    CHECK(es.eigenvalues().minCoeff() == Approx(std::min(3 * ice.bulk(), 2 * ice.shear())).epsilon(64 * eps<T> * ratio));
  }
}

TEMPLATE_TEST_CASE("the elastic law commutes with rotations", "[elastic]", float, double) {
  using T = TestType;
  const auto ice = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33));
  std::mt19937_64 rng(22);
  for (int n = 0; n < 200; ++n) {
    const Sym6<T> e = test::random_sym6<T>(rng, T(1e-3));
    const Mat3<T> Q = test::random_rotation<T>(rng);
    const Sym6<T> a = ice.stress_increment(from_matrix<T>(Q * to_matrix(e) * Q.transpose()));
    const Sym6<T> b = from_matrix<T>(Q * to_matrix(ice.stress_increment(e)) * Q.transpose());
    CHECK((a - b).norm() <= 64 * eps<T> * a.norm());
    CHECK(ice.energy_density(ice.stress_increment(e)) >= T(0));
  }
}

TEMPLATE_TEST_CASE("bad elastic parameters are refused with the parameter's name", "[elastic][errors]", float, double) {
  using T = TestType;
  using E = IsotropicElastic<T>;
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  CHECK_THROWS_WITH(E::from_young_poisson(T(0), T(0.3)), Catch::Contains("'E'"));
  CHECK_THROWS_WITH(E::from_young_poisson(T(-1), T(0.3)), Catch::Contains("'E'"));
  CHECK_THROWS_WITH(E::from_young_poisson(inf, T(0.3)), Catch::Contains("'E'"));
  CHECK_THROWS_WITH(E::from_young_poisson(T(1e9), T(0.5)), Catch::Contains("'nu'") && Catch::Contains("(-1, 0.5)"));
  CHECK_THROWS_WITH(E::from_young_poisson(T(1e9), T(-1)), Catch::Contains("'nu'"));
  CHECK_THROWS_WITH(E::from_young_poisson(T(1e9), nan), Catch::Contains("'nu'"));
  CHECK_THROWS_WITH(E::from_bulk_shear(T(0), T(1e9)), Catch::Contains("'K'"));
  CHECK_THROWS_WITH(E::from_bulk_shear(T(1e9), T(-1)), Catch::Contains("'G'"));
  CHECK_THROWS_WITH(E::from_bulk_shear(nan, T(1e9)), Catch::Contains("'K'"));
  CHECK_THROWS_AS(E::from_bulk_shear(T(1e9), inf), ParameterError);
}

TEMPLATE_TEST_CASE("moduli outside their physical range, given or derived, name themselves", "[elastic][errors]", float,
                   double) {
  using T = TestType;
  // core/range.hpp: E in [1e3, 1e12] Pa; K and G, given or derived, in [1e2, 1e15] Pa
  test::require_parameter_error([] { IsotropicElastic<T>::from_young_poisson(T(1e30), T(0.3)); }, "E");
  test::require_parameter_error([] { IsotropicElastic<T>::from_young_poisson(T(1), T(0.3)); }, "E");
  test::require_parameter_error([] { IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.5)); }, "nu");
  // nu legal but so close to 0.5 that K = E / (3 (1 - 2 nu)) leaves its range (1.6e16 Pa)
  test::require_parameter_error([] { IsotropicElastic<T>::from_young_poisson(T(1e12), T(0.49999)); }, "K (from E and nu)");
  // nu legal but so close to -1 that G = E / (2 (1 + nu)) does (5e15 Pa)
  test::require_parameter_error([] { IsotropicElastic<T>::from_young_poisson(T(1e12), T(-0.9999)); }, "G (from E and nu)");
  test::require_parameter_error([] { IsotropicElastic<T>::from_bulk_shear(T(1e16), T(3.6e9)); }, "K");
  test::require_parameter_error([] { IsotropicElastic<T>::from_bulk_shear(T(7.9e9), T(0)); }, "G");
  // K and G each in range, but the E they give (9 K G / (3K + G), about 3 G) is above 1e12 Pa
  test::require_parameter_error([] { IsotropicElastic<T>::from_bulk_shear(T(1e15), T(1e15)); }, "E (from K and G)");
}
