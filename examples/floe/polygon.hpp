#pragma once
// Convex polygons in the x-y plane for the floe driver: area, centroid, second moment,
// clipping by a line (the fragmentation cut), convex-convex overlap and the contact geometry
// derived from it (overlap area, depth, normal, contact point).
//
// A polygon is a fixed-capacity array of counter-clockwise vertices, so a split or an overlap
// never allocates. Every edge carries a tag (who made it: the floe rim, a Voronoi neighbour, a
// crack, the other body of an overlap), which is how shared faces and contact chords are found.
#include <icefrac/core/tensor.hpp>
#include <icefrac/fracture/fragmentation.hpp> // icefrac::Vec2, Mat2 (core/tensor.hpp)

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <numbers>
#include <utility>

namespace icefrac::floe {


/// z-component of a x b.
template <class T> T cross(const Vec2<T>& a, const Vec2<T>& b) noexcept { return a[0] * b[1] - a[1] * b[0]; }
/// a turned by +90 degrees.
template <class T> Vec2<T> perp(const Vec2<T>& a) noexcept { return Vec2<T>(-a[1], a[0]); }

inline constexpr int polygon_capacity = 40;
inline constexpr int rim_tag = -1;   ///< edge on the floe boundary
inline constexpr int crack_tag = -2; ///< edge made by a fragmentation cut
inline constexpr int other_tag = -3; ///< edge of the other body in an overlap polygon

template <class T> struct Polygon {
  std::array<Vec2<T>, polygon_capacity> v{}; ///< vertices [m], counter-clockwise
  std::array<int, polygon_capacity> tag{};   ///< tag[k]: edge from v[k] to v[k+1]
  int n = 0;

  void push(const Vec2<T>& p, int t) noexcept {
    if (n < polygon_capacity) {
      v[std::size_t(n)] = p;
      tag[std::size_t(n)] = t;
      ++n;
    }
  }
  const Vec2<T>& operator[](int k) const noexcept { return v[std::size_t(k)]; }
  const Vec2<T>& next(int k) const noexcept { return v[std::size_t(k + 1 == n ? 0 : k + 1)]; }
};

/// A regular n-gon of radius r [m] about c (counter-clockwise, first vertex at angle phase).
template <class T> Polygon<T> regular_polygon(const Vec2<T>& c, T r, int sides, int tag = rim_tag, T phase = T(0)) {
  Polygon<T> p;
  for (int k = 0; k < sides && k < polygon_capacity; ++k) {
    const T a = phase + T(2) * std::numbers::pi_v<T> * T(k) / T(sides);
    p.push(c + r * Vec2<T>(std::cos(a), std::sin(a)), tag);
  }
  return p;
}

/// Signed area (> 0 counter-clockwise) [m^2], shoelace formula.
template <class T> T area(const Polygon<T>& p) noexcept {
  T a = 0;
  for (int k = 0; k < p.n; ++k) a += cross(p[k], p.next(k));
  return a / T(2);
}

/// Centroid [m]; a degenerate polygon gives its vertex mean.
template <class T> Vec2<T> centroid(const Polygon<T>& p) noexcept {
  Vec2<T> c = Vec2<T>::Zero();
  if (p.n == 0) return c;
  const Vec2<T> o = p[0]; // about the first vertex, for rounding
  T a2 = 0;
  for (int k = 0; k < p.n; ++k) {
    const Vec2<T> x0 = p[k] - o, x1 = p.next(k) - o;
    const T w = cross(x0, x1);
    a2 += w;
    c += w * (x0 + x1);
  }
  if (!(std::abs(a2) > T(0))) {
    for (int k = 0; k < p.n; ++k) c += p[k] - o;
    return o + c / T(p.n);
  }
  return o + c / (T(3) * a2);
}

/// Polar second moment of area about the centroid, J = int |x - c|^2 dA [m^4] (times
/// density and thickness, the rotational inertia of a prism).
template <class T> T polar_moment(const Polygon<T>& p) noexcept {
  const Vec2<T> c = centroid(p);
  T j = 0;
  for (int k = 0; k < p.n; ++k) {
    const Vec2<T> a = p[k] - c, b = p.next(k) - c;
    j += cross(a, b) * (a.squaredNorm() + a.dot(b) + b.squaredNorm());
  }
  return j / T(12);
}

/// The largest singular value of a 2x2 matrix, sigma_max = (sqrt(p) + sqrt(q)) / 2 with
/// p = (m00 + m11)^2 + (m01 - m10)^2, q = (m00 - m11)^2 + (m01 + m10)^2: M is a rotation-scale
/// of size sqrt(p)/2 plus a reflection-scale of size sqrt(q)/2. Sums of squares, so it keeps
/// full precision where (|M|_F^2 + sqrt(|M|_F^4 - 4 det^2)) / 2 cancels (M near a rotation).
template <class T> T max_stretch(const Mat2<T>& M) noexcept {
  const T p = (M(0, 0) + M(1, 1)) * (M(0, 0) + M(1, 1)) + (M(0, 1) - M(1, 0)) * (M(0, 1) - M(1, 0));
  const T q = (M(0, 0) - M(1, 1)) * (M(0, 0) - M(1, 1)) + (M(0, 1) + M(1, 0)) * (M(0, 1) + M(1, 0));
  return (std::sqrt(p) + std::sqrt(q)) / T(2);
}

/// Largest vertex distance from x [m] (a bounding circle for the neighbour search).
template <class T> T bounding_radius(const Polygon<T>& p, const Vec2<T>& x) noexcept {
  T r = 0;
  for (int k = 0; k < p.n; ++k) r = std::max(r, (p[k] - x).norm());
  return r;
}

/// The part of p with normal . x <= offset (Sutherland-Hodgman against one line). The edge
/// the cut creates gets `cut_tag`; cut pieces of old edges keep their tag.
template <class T> Polygon<T> clip(const Polygon<T>& p, const Vec2<T>& normal, T offset, int cut_tag) noexcept {
  Polygon<T> out;
  if (p.n == 0) return out;
  for (int k = 0; k < p.n; ++k) {
    const Vec2<T>& a = p[k];
    const Vec2<T>& b = p.next(k);
    const T da = normal.dot(a) - offset, db = normal.dot(b) - offset;
    const bool ina = da <= T(0), inb = db <= T(0);
    if (ina) out.push(a, inb ? p.tag[std::size_t(k)] : p.tag[std::size_t(k)]);
    if (ina != inb) { // the edge crosses the line
      const T s = da / (da - db);
      const Vec2<T> x = a + s * (b - a);
      // leaving: the segment along the cut starts here; entering: the old edge resumes
      out.push(x, ina ? cut_tag : p.tag[std::size_t(k)]);
    }
  }
  if (out.n < 3) out.n = 0;
  return out;
}

/// p cut by the line through `point` with unit `normal`: {minus side, plus side}. Both new
/// edges are tagged `cut_tag`.
template <class T>
std::pair<Polygon<T>, Polygon<T>> split(const Polygon<T>& p, const Vec2<T>& point, const Vec2<T>& normal, int cut_tag = crack_tag) noexcept {
  const T offset = normal.dot(point);
  return {clip(p, normal, offset, cut_tag), clip(p, Vec2<T>(-normal), -offset, cut_tag)};
}

/// The overlap of two convex counter-clockwise polygons: a clipped by every edge line of b.
/// Edges that come from b are tagged other_tag; edges of a keep their tags.
template <class T> Polygon<T> intersection(const Polygon<T>& a, const Polygon<T>& b) noexcept {
  Polygon<T> r = a;
  for (int k = 0; k < b.n && r.n > 0; ++k) {
    const Vec2<T> e = b.next(k) - b[k];
    const Vec2<T> n(e[1], -e[0]); // outward normal of a ccw edge
    r = clip(r, n, n.dot(b[k]), other_tag);
  }
  return r;
}

/// Contact geometry of an overlap: area [m^2], the chord between the two points where the
/// boundaries cross (its length [m]), the unit normal (perpendicular to the chord, pointing
/// from body a into body b), the depth area / chord [m] and the contact point (the overlap's
/// centroid) [m].
template <class T> struct Overlap {
  bool touching = false;
  T area = T(0);
  T chord = T(0);
  T depth = T(0);
  Vec2<T> normal = Vec2<T>(1, 0);
  Vec2<T> point = Vec2<T>::Zero();
};

/// a_centre: a point inside a (its centroid), to orient the normal away from a. The crossing
/// points are the vertices where the overlap's boundary switches from a's edges to b's.
template <class T> Overlap<T> overlap(const Polygon<T>& a, const Polygon<T>& b, const Vec2<T>& a_centre) noexcept {
  Overlap<T> o;
  const Polygon<T> x = intersection(a, b);
  if (x.n < 3) return o;
  o.area = area(x);
  if (!(o.area > T(0))) return o;
  o.touching = true;
  o.point = centroid(x);
  Vec2<T> ends[2];
  int found = 0;
  for (int k = 0; k < x.n && found < 2; ++k) {
    const int prev = k == 0 ? x.n - 1 : k - 1;
    const bool from_b = x.tag[std::size_t(k)] == other_tag, prev_from_b = x.tag[std::size_t(prev)] == other_tag;
    if (from_b != prev_from_b) ends[found++] = x[k];
  }
  Vec2<T> n;
  if (found == 2 && (ends[1] - ends[0]).norm() > T(0)) {
    o.chord = (ends[1] - ends[0]).norm();
    n = perp<T>(ends[1] - ends[0]) / o.chord;
  } else { // one body inside the other: along the centres, depth from the area
    n = o.point - a_centre;
    o.chord = std::sqrt(o.area);
    if (!(n.norm() > T(0))) n = Vec2<T>(1, 0);
    n.normalize();
  }
  if (n.dot(o.point - a_centre) < T(0)) n = -n;
  o.normal = n;
  o.depth = o.area / o.chord;
  return o;
}

/// The overlap of a polygon with the half plane {x : normal . x >= offset} (a rigid flat face
/// whose material side is where normal . x >= offset); the contact normal is `normal`.
template <class T> Overlap<T> overlap_half_plane(const Polygon<T>& a, const Vec2<T>& normal, T offset) noexcept {
  Overlap<T> o;
  const Polygon<T> x = clip(a, Vec2<T>(-normal), -offset, other_tag);
  if (x.n < 3) return o;
  o.area = area(x);
  if (!(o.area > T(0))) return o;
  o.touching = true;
  o.point = centroid(x);
  for (int k = 0; k < x.n; ++k)
    if (x.tag[std::size_t(k)] == other_tag) o.chord += (x.next(k) - x[k]).norm();
  if (!(o.chord > T(0))) o.chord = std::sqrt(o.area);
  o.normal = normal;
  o.depth = o.area / o.chord;
  return o;
}

} // namespace icefrac::floe
