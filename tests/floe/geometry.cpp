// Floe geometry: polygon area, centroid and polar moment against closed forms; a cut conserves
// area and first moment; convex overlaps and half-plane overlaps against hand results; the
// largest singular value of a 2x2 matrix against Eigen's SVD; the Voronoi disc tiles the rim
// polygon exactly and its faces come in twins.
#include "support.hpp"

#include <floe/polygon.hpp>
#include <floe/voronoi.hpp>

#include <Eigen/SVD>

#include <map>
#include <numbers>
#include <random>

using namespace icefrac;
using namespace icefrac::floe;
using icefrac::test::eps;

namespace {
template <class T> Polygon<T> rectangle(T x0, T y0, T a, T b) {
  Polygon<T> p;
  p.push(Vec2<T>(x0, y0), rim_tag);
  p.push(Vec2<T>(x0 + a, y0), rim_tag);
  p.push(Vec2<T>(x0 + a, y0 + b), rim_tag);
  p.push(Vec2<T>(x0, y0 + b), rim_tag);
  return p;
}
} // namespace

TEMPLATE_TEST_CASE("polygon: area, centroid, polar moment", "[floe][geometry]", float, double) {
  using T = TestType;
  const T tol = T(64) * eps<T>;
  const Polygon<T> r = rectangle<T>(T(1), T(-2), T(3), T(0.5));
  CHECK(area(r) == Approx(T(1.5)).epsilon(tol));
  CHECK(centroid(r)[0] == Approx(T(2.5)).epsilon(tol));
  CHECK(centroid(r)[1] == Approx(T(-1.75)).epsilon(tol));
  // J = a b (a^2 + b^2) / 12 for a rectangle about its centroid
  CHECK(polar_moment(r) == Approx(T(3 * 0.5 * (9 + 0.25) / 12)).epsilon(tol));
  // a regular n-gon: area n/2 R^2 sin(2 pi / n), J -> pi R^4 / 2 as n grows (the disc)
  const int n = 40;
  const Polygon<T> g = regular_polygon<T>(Vec2<T>(T(0.3), T(0.2)), T(2), n);
  CHECK(area(g) == Approx(T(n) / T(2) * T(4) * std::sin(T(2) * std::numbers::pi_v<T> / T(n))).epsilon(tol));
  CHECK((centroid(g) - Vec2<T>(T(0.3), T(0.2))).norm() <= T(16) * eps<T> * T(2));
  // J of a regular n-gon: n R^4 sin(2pi/n) (2 + cos(2pi/n)) / 12
  const T c = std::cos(T(2) * std::numbers::pi_v<T> / T(n)), s = std::sin(T(2) * std::numbers::pi_v<T> / T(n));
  CHECK(polar_moment(g) == Approx(T(n) * T(16) * s * (T(2) + c) / T(12)).epsilon(tol));
}

TEMPLATE_TEST_CASE("polygon: a cut conserves area and first moment", "[floe][geometry]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Polygon<T> g = regular_polygon<T>(Vec2<T>(T(1), T(-1)), T(0.7), 9);
  const T A = area(g);
  const Vec2<T> C = centroid(g);
  for (int k = 0; k < 200; ++k) {
    const T a = T(u(rng) * 3.2);
    const Vec2<T> n(std::cos(a), std::sin(a));
    const Vec2<T> through = C + T(0.3) * Vec2<T>(T(u(rng)), T(u(rng)));
    const auto [m, p] = split(g, through, n);
    const T am = m.n ? area(m) : T(0), ap = p.n ? area(p) : T(0);
    CHECK(am >= T(0));
    CHECK(ap >= T(0));
    // rounding of sums of cross products of coordinates of order 1
    CHECK(am + ap == Approx(A).epsilon(T(256) * eps<T>));
    if (m.n && p.n) {
      const Vec2<T> c = (am * centroid(m) + ap * centroid(p)) / (am + ap);
      CHECK((c - C).norm() <= T(512) * eps<T>);
      // the cut edge is tagged and lies on the line
      for (int i = 0; i < m.n; ++i)
        if (m.tag[std::size_t(i)] == crack_tag) {
          CHECK(std::abs(n.dot(m[i] - through)) <= T(64) * eps<T>);
          CHECK(std::abs(n.dot(m.next(i) - through)) <= T(64) * eps<T>);
        }
    }
    // a line through the centroid leaves each side at least 4/9 of a convex area (Winternitz)
    if (k % 4 == 0) {
      const auto [m2, p2] = split(g, C, n);
      CHECK(area(m2) >= T(4) / T(9) * A * (T(1) - T(1e-3)));
      CHECK(area(p2) >= T(4) / T(9) * A * (T(1) - T(1e-3)));
    }
  }
}

TEMPLATE_TEST_CASE("polygon: overlap geometry", "[floe][geometry]", float, double) {
  using T = TestType;
  const T tol = T(256) * eps<T>;
  // two unit squares, b shifted by (0.9, 0.25): overlap 0.1 x 0.75, chord vertical, normal +x
  const Polygon<T> a = rectangle<T>(T(0), T(0), T(1), T(1));
  const Polygon<T> b = rectangle<T>(T(0.9), T(0.25), T(1), T(1));
  const Overlap<T> o = overlap(a, b, centroid(a));
  REQUIRE(o.touching);
  CHECK(o.area == Approx(T(0.075)).epsilon(tol));
  // the chord joins the two boundary crossings (1, 0.25) and (0.9, 1); the normal is
  // perpendicular to it, (0.75, 0.1) / |.|, pointing from a into b
  const T L = std::hypot(T(0.1), T(0.75));
  CHECK(o.chord == Approx(L).epsilon(tol));
  CHECK(o.normal[0] == Approx(T(0.75) / L).epsilon(tol));
  CHECK(o.normal[1] == Approx(T(0.1) / L).epsilon(tol));
  CHECK(o.point[0] == Approx(T(0.95)).epsilon(tol));
  CHECK(o.point[1] == Approx(T(0.625)).epsilon(tol));
  // apart: no contact
  CHECK_FALSE(overlap(a, rectangle<T>(T(1.01), T(0), T(1), T(1)), centroid(a)).touching);
  // the normal points from a into b whichever is first
  const Overlap<T> ob = overlap(b, a, centroid(b));
  CHECK(ob.normal[0] == Approx(-T(0.75) / L).epsilon(tol));
  CHECK(ob.area == Approx(o.area).epsilon(tol));
  // a square corner poking a wall x >= 0.8 after a 45 degree turn: triangle of depth d
  Polygon<T> diamond;
  const T h = T(0.5);
  diamond.push(Vec2<T>(T(0), -h), rim_tag);
  diamond.push(Vec2<T>(h, T(0)), rim_tag);
  diamond.push(Vec2<T>(T(0), h), rim_tag);
  diamond.push(Vec2<T>(-h, T(0)), rim_tag);
  const T d = T(0.1);
  const Overlap<T> w = overlap_half_plane(diamond, Vec2<T>(1, 0), h - d);
  REQUIRE(w.touching);
  CHECK(w.area == Approx(d * d).epsilon(tol)); // half of (2d) x d
  CHECK(w.chord == Approx(T(2) * d).epsilon(tol));
  CHECK(w.depth == Approx(d / T(2)).epsilon(tol));
  CHECK(w.point[0] == Approx(h - d + d / T(3)).epsilon(tol));
  CHECK(w.normal[0] == T(1));
}

TEMPLATE_TEST_CASE("polygon: max_stretch is the largest singular value, also near a rotation", "[floe][geometry]", float, double) {
  using T = TestType;
  // a closed form of sums of squares and two square roots: a few rounding errors relative
  const T tol = T(16) * eps<T>;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<T> u(T(-1), T(1));
  for (int trial = 0; trial < 200; ++trial) {
    Mat2<T> M;
    if (trial % 2 == 0) {
      M << u(rng), u(rng), u(rng), u(rng);
    } else { // a rotation times a stretch of order 1e-4: where the det formula cancels
      const T a = T(3) * u(rng), s = T(1) + T(1e-4) * u(rng);
      Mat2<T> Q;
      Q << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
      Mat2<T> D = Mat2<T>::Identity();
      D(0, 0) = s;
      D(1, 1) = T(1) + T(1e-4) * u(rng);
      D(0, 1) = T(1e-4) * u(rng);
      M = Q * D;
    }
    const T sigma = Eigen::JacobiSVD<Mat2<T>>(M).singularValues()[0];
    CHECK(std::abs(max_stretch<T>(M) - sigma) <= tol * sigma);
  }
  // the closed forms: a rotation stretches by 1, diag(3, -2) by 3, a shear [[1, 1], [0, 1]] by the golden ratio
  Mat2<T> R;
  R << std::cos(T(0.7)), -std::sin(T(0.7)), std::sin(T(0.7)), std::cos(T(0.7));
  CHECK(max_stretch<T>(R) == Approx(T(1)).epsilon(tol));
  CHECK(max_stretch<T>((Mat2<T>() << T(3), T(0), T(0), T(-2)).finished()) == Approx(T(3)).epsilon(tol));
  CHECK(max_stretch<T>((Mat2<T>() << T(1), T(1), T(0), T(1)).finished()) == Approx(std::numbers::phi_v<T>).epsilon(tol));
}

TEMPLATE_TEST_CASE("voronoi: the disc is tiled exactly, faces have twins", "[floe][geometry]", float, double) {
  using T = TestType;
  const T R = T(2), h = T(0.35);
  const auto t = voronoi_disc<T>(R, h, 5, 96);
  REQUIRE(t.cells.size() > 50);
  T total = 0;
  for (const auto& c : t.cells) {
    const T a = area(c);
    CHECK(a > T(0.2) * h * h); // no slivers: the rim ring keeps rim cells full size
    total += a;
    for (int k = 0; k < c.n; ++k) CHECK(cross<T>(c.next(k) - c[k], c.next(k + 1 < c.n ? k + 1 : 0) - c.next(k)) >= -T(64) * eps<T>); // convex
  }
  const T rim = T(96) / T(2) * R * R * std::sin(T(2) * std::numbers::pi_v<T> / T(96));
  CHECK(total == Approx(rim).epsilon(T(4096) * eps<T>));
  // every face of a (tagged b) has the twin edge in b (tagged a) of the same length
  std::map<std::pair<int, int>, T> len;
  for (std::size_t a = 0; a < t.cells.size(); ++a)
    for (int k = 0; k < t.cells[a].n; ++k) {
      const int b = t.cells[a].tag[std::size_t(k)];
      if (b >= 0) len[{int(a), b}] += (t.cells[a].next(k) - t.cells[a][k]).norm();
    }
  for (const auto& f : t.faces) {
    REQUIRE(len.count({f.b, f.a}) == 1);
    CHECK(len[{f.b, f.a}] == Approx(len[{f.a, f.b}]).epsilon(T(1e4) * eps<T>).margin(T(1e3) * eps<T> * h));
  }
  CHECK_THROWS_AS(voronoi_disc<T>(R, R, 1), ParameterError);
}
