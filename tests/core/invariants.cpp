// Invariants, Lode angle and closed-form principal values against named states, definitions,
// rotation invariance and Eigen's iterative SelfAdjointEigenSolver.
#include "support.hpp"

#include <icefrac/core/invariants.hpp>

#include <Eigen/Eigenvalues>

#include <cstring>

using namespace icefrac;
using icefrac::test::eps;

namespace {
using icefrac::test::diag;
template <class T> Sym6<T> from_row(const test::Table& t, size_t r) {
  Mat3<T> A;
  A << T(t.num(r, "sxx")), T(t.num(r, "sxy")), T(t.num(r, "sxz")), //
      T(t.num(r, "sxy")), T(t.num(r, "syy")), T(t.num(r, "syz")),  //
      T(t.num(r, "sxz")), T(t.num(r, "syz")), T(t.num(r, "szz"));
  return from_matrix(A);
}
} // namespace

TEMPLATE_TEST_CASE("invariants of the named states (tests/data/mc)", "[invariants]", float, double) {
  using T = TestType;
  const auto t = test::read_csv("mc/invariants_named_states.csv");
  REQUIRE(t.rows.size() >= 7);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    INFO(t.str(r, "name"));
    const Sym6<T> m = from_row<T>(t, r);
    const auto inv = invariants(m);
    const T scale = T(std::abs(t.num(r, "s_max")) + std::abs(t.num(r, "s_min")) + 1); // MPa
    // J2 and J3 are sums of products of O(scale) terms: tolerance a few eps times scale^k
    CHECK(inv.I1 == Approx(t.num(r, "I1")).margin(8 * eps<T> * scale));
    CHECK(inv.J2 == Approx(t.num(r, "J2")).margin(16 * eps<T> * scale * scale));
    CHECK(inv.J3 == Approx(t.num(r, "J3")).margin(32 * eps<T> * scale * scale * scale));
    // the Lode angle at a corner is an asin at +-1: its error is sqrt(eps)
    CHECK(to_deg(inv.lode) == Approx(t.num(r, "Theta_deg")).margin(to_deg(4 * std::sqrt(eps<T>))));
    const Vec3<T> p = principal_values(m);
    CHECK(p[0] == Approx(t.num(r, "s_max")).margin(16 * eps<T> * scale));
    CHECK(p[1] == Approx(t.num(r, "s_mid")).margin(16 * eps<T> * scale));
    CHECK(p[2] == Approx(t.num(r, "s_min")).margin(16 * eps<T> * scale));
  }
}

TEMPLATE_TEST_CASE("J2 and J3 match their definitions, the Lode formula gives the principal values", "[invariants]",
                   float, double) {
  using T = TestType;
  std::mt19937_64 rng(11);
  for (int n = 0; n < 2000; ++n) {
    const Sym6<T> m = test::random_sym6<T>(rng, T(10));
    const Mat3<T> s = to_matrix(deviator(m));
    const T sn = s.norm();
    CHECK(std::abs(J2(m) - (s.array() * s.array()).sum() / 2) <= 16 * eps<T> * sn * sn);
    CHECK(std::abs(J3(m) - s.determinant()) <= 32 * eps<T> * sn * sn * sn);
    const auto inv = invariants(m);
    CHECK(std::abs(inv.lode) <= pi<T> / 6);
    // sigma_k = I1/3 + 2/sqrt3 sqrt(J2) sin(theta + 2pi/3, theta, theta - 2pi/3)
    const Vec3<T> p = principal_values(m);
    const T r = 2 / std::sqrt(T(3)) * std::sqrt(inv.J2);
    const Vec3<T> lode_form(inv.I1 / 3 + r * std::sin(inv.lode + 2 * pi<T> / 3), inv.I1 / 3 + r * std::sin(inv.lode),
                            inv.I1 / 3 + r * std::sin(inv.lode - 2 * pi<T> / 3));
    // the Lode form inherits the asin's sqrt(eps) conditioning near the corners
    CHECK((p - lode_form).norm() <= 16 * std::sqrt(eps<T>) * m.norm());
  }
}

TEMPLATE_TEST_CASE("Lode angle at the corners, in shear and on the hydrostatic axis", "[invariants]", float, double) {
  using T = TestType;
  const T corner_tol = 4 * std::sqrt(eps<T>);
  CHECK(lode_angle(diag<T>(-1, -1, -5)) == Approx(pi<T> / 6).margin(corner_tol));  // TC
  CHECK(lode_angle(diag<T>(0, 0, -2)) == Approx(pi<T> / 6).margin(corner_tol));    // uniaxial compression
  CHECK(lode_angle(diag<T>(-1, -5, -5)) == Approx(-pi<T> / 6).margin(corner_tol)); // TE
  CHECK(lode_angle(diag<T>(1, 0, 0)) == Approx(-pi<T> / 6).margin(corner_tol));    // uniaxial tension
  CHECK(lode_angle(diag<T>(1, 0, -1)) == Approx(0).margin(4 * eps<T>));           // pure shear
  for (T p : {T(0), T(-3e6), T(1e9), T(1e-30)}) {
    CHECK(lode_angle(diag<T>(p, p, p)) == T(0));
    const auto inv = invariants(diag<T>(p, p, p));
    CHECK(inv.J2 == T(0));
    CHECK(inv.lode == T(0));
    const Principal<T> pr = principal(diag<T>(p, p, p));
    CHECK((pr.values - Vec3<T>::Constant(p)).norm() == T(0));
    CHECK((pr.directions - Mat3<T>::Identity()).norm() == T(0));
  }
  // tiny and huge magnitudes keep the angle: J3/J2^(3/2) is evaluated on a scaled deviator
  for (T scale : {T(1e-30), T(1e-6), T(1e9), T(1e30)}) CHECK(lode_angle(Sym6<T>(diag<T>(1, 0, -1) * scale)) == Approx(0).margin(8 * eps<T>));
  for (T scale : {T(1e-30), T(1e30)}) CHECK(lode_angle(Sym6<T>(diag<T>(-1, -1, -5) * scale)) == Approx(pi<T> / 6).margin(corner_tol));
}

TEMPLATE_TEST_CASE("invariants are rotation invariant", "[invariants]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(12);
  for (int n = 0; n < 500; ++n) {
    const Sym6<T> m = test::random_sym6<T>(rng, T(1));
    const Mat3<T> Q = test::random_rotation<T>(rng);
    const Sym6<T> mr = from_matrix<T>(Q * to_matrix(m) * Q.transpose());
    const auto a = invariants(m), b = invariants(mr);
    const T sn = m.norm();
    CHECK(std::abs(a.I1 - b.I1) <= 32 * eps<T> * sn);
    CHECK(std::abs(a.J2 - b.J2) <= 64 * eps<T> * sn * sn);
    CHECK(std::abs(a.J3 - b.J3) <= 128 * eps<T> * sn * sn * sn);
    CHECK((principal_values(m) - principal_values(mr)).norm() <= 64 * eps<T> * sn);
  }
}

namespace {
// Builds Q diag(lam) Q^T in double, rounds it to T: that rounded tensor is the ground truth,
// and Eigen's iterative solver in double gives its eigenvalues to ~1e-16 relative.
template <class T> void check_against_eigen(const Vec3<double>& lam, std::mt19937_64& rng) {
  const Eigen::Matrix3d Q = test::random_rotation<double>(rng);
  const Sym6<T> m = from_matrix<double>(Q * lam.asDiagonal() * Q.transpose()).template cast<T>();
  const Eigen::Matrix3d A = to_matrix<double>(m.template cast<double>());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  const Vec3<double> expected = es.eigenvalues().reverse(); // Eigen sorts ascending
  const Principal<T> pr = principal(m);
  const double norm = A.norm();
  // a backward-stable closed form: errors of a few tens of roundings of the tensor's size
  const double tol = 64.0 * double(eps<T>) * norm;
  INFO("lambda = " << lam.transpose() << "  got " << pr.values.transpose().template cast<double>());
  CHECK((pr.values.template cast<double>() - expected).cwiseAbs().maxCoeff() <= tol);
  CHECK((principal_values(m).template cast<double>() - expected).cwiseAbs().maxCoeff() <= tol);
  const Eigen::Matrix3d V = pr.directions.template cast<double>();
  CHECK((V.transpose() * V - Eigen::Matrix3d::Identity()).norm() <= 32.0 * double(eps<T>));
  CHECK(V.determinant() == Approx(1.0).margin(32.0 * double(eps<T>)));
  for (int k = 0; k < 3; ++k) CHECK((A * V.col(k) - double(pr.values[k]) * V.col(k)).norm() <= tol);
}
} // namespace

TEMPLATE_TEST_CASE("closed-form principal values against Eigen's SelfAdjointEigenSolver", "[principal]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double magnitude : {1e-6, 1.0, 1e3, 1e6, 1e9}) {
    for (int n = 0; n < 300; ++n) { // general
      check_against_eigen<T>(Vec3<double>(u(rng), u(rng), u(rng)) * magnitude, rng);
    }
    for (int n = 0; n < 100; ++n) { // exactly repeated: both corners, and hydrostatic offsets
      const double a = u(rng) * magnitude, b = u(rng) * magnitude;
      check_against_eigen<T>(Vec3<double>(a, a, b), rng);
      check_against_eigen<T>(Vec3<double>(a, b, b), rng);
    }
    for (double gap : {1e-2, 1e-4, 1e-7, 1e-10, 1e-13}) { // nearly repeated
      for (int n = 0; n < 30; ++n) {
        const double a = u(rng) * magnitude, b = u(rng) * magnitude;
        check_against_eigen<T>(Vec3<double>(a, a * (1 + gap), b), rng);
        check_against_eigen<T>(Vec3<double>(a, b, b + gap * magnitude), rng);
        check_against_eigen<T>(Vec3<double>(a, a + gap * magnitude, a - gap * magnitude), rng); // near hydrostatic
      }
    }
  }
}

// principal() takes the directions of sigma_1 and sigma_3 as null directions of A - sigma I
// where sin^2 of the Lode distance to a corner is at least 1/256, and deflates nearer: a pair
// (1, 1 - g) beside -2 + g, whose half gap is g/2 = sqrt(J2 sin^2 a), crosses that line at
// g = 0.1954 (g^2 = J2(g) / 64). On both sides the
// decomposition must stay backward stable, orthonormal and proper (the tolerances of
// check_against_eigen), and its values must be principal_values' own bits: both take the same
// closed form on each side.
TEMPLATE_TEST_CASE("principal() across the line between the null-direction and the deflation paths", "[principal]", float,
                   double) {
  using T = TestType;
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto same_bits = [](T a, T b) { return std::memcmp(&a, &b, sizeof(T)) == 0; };
  int both_sides[2] = {0, 0};
  for (int n = 0; n < 400; ++n) {
    const double g = 0.1954 * (1.0 + 0.5 * u(rng)), scale = std::pow(10.0, 9.0 * u(rng)), mean = u(rng) * scale;
    for (const Vec3<double>& lam : {Vec3<double>(1, 1 - g, -2 + g), Vec3<double>(2 - g, -1 + g, -1)}) {
      const Vec3<double> l = lam * scale + Vec3<double>::Constant(mean);
      check_against_eigen<T>(l, rng);
      const Eigen::Matrix3d Q = test::random_rotation<double>(rng);
      const Sym6<T> m = from_matrix<double>(Q * l.asDiagonal() * Q.transpose()).template cast<T>();
      const Vec3<T> a = principal(m).values, b = principal_values(m);
      CHECK((same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2])));
    }
    ++both_sides[g > 0.1954];
  }
  CHECK(both_sides[0] > 100);
  CHECK(both_sides[1] > 100);
}

TEMPLATE_TEST_CASE("principal directions of a separated spectrum match Eigen's up to sign", "[principal]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(14);
  for (int n = 0; n < 300; ++n) {
    const Eigen::Matrix3d Q = test::random_rotation<double>(rng);
    const Sym6<T> m = from_matrix<double>(Q * Vec3<double>(3.0, 0.5, -2.0).asDiagonal() * Q.transpose()).template cast<T>();
    const Principal<T> pr = principal(m);
    for (int k = 0; k < 3; ++k) {
      const double align = std::abs(pr.directions.col(k).template cast<double>().dot(Q.col(k)));
      CHECK(align == Approx(1.0).margin(64.0 * double(eps<T>)));
    }
  }
}

TEMPLATE_TEST_CASE("principal_values_2d: trace and determinant of the x-y block, sorted", "[invariants][2d]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1e6);
  for (int k = 0; k < 200; ++k) {
    const T xx = T(n(rng)), yy = T(n(rng)), xy = T(n(rng));
    const Vec2<T> p = principal_values_2d(xx, yy, xy);
    const T scale = std::abs(xx) + std::abs(yy) + std::abs(xy);
    CHECK(p[0] >= p[1]);
    // sigma_1 + sigma_2 = tr, sigma_1 sigma_2 = det: a few roundings of O(scale) terms
    CHECK(std::abs(p[0] + p[1] - (xx + yy)) <= 8 * eps<T> * scale);
    CHECK(std::abs(p[0] * p[1] - (xx * yy - xy * xy)) <= 16 * eps<T> * scale * scale);
  }
  const Vec2<T> u = principal_values_2d(T(3), T(-1), T(0)); // already principal
  CHECK(u[0] == T(3));
  CHECK(u[1] == T(-1));
}
