#pragma once
// principal() (core/invariants.hpp) over SIMD lanes, bit for bit: the closed form away from the
// Lode corners and its directions, with Eigen's own operation order for the sums it takes over
// 3-vectors (dot products, squared norms, the rows of 3x3 products). A lane whose tensor would
// take one of principal()'s rare branches (a deviator that is not traceless after subtracting
// the mean, below the smallest normal number, hydrostatic, or near a Lode corner, where
// principal() deflates) is reported as not resolved; its outputs are then meaningless. The
// sums' order is Eigen's with 16-byte vectors (SSE2, the release build); for other vector
// widths it is not known here and no lane is resolved (principal_lanes_exact).
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/lanes.hpp"

#include <experimental/simd>

#include <cmath>
#include <limits>

namespace icefrac::detail {

namespace stdx = std::experimental;

/// Eigen's summation orders are the ones below: 16-byte packets, no wider.
#if defined(EIGEN_VECTORIZE_SSE2) && !defined(EIGEN_VECTORIZE_AVX) && !defined(EIGEN_DONT_VECTORIZE)
inline constexpr bool principal_lanes_exact = true;
#else
inline constexpr bool principal_lanes_exact = false;
#endif

/// Row `row` of a 3x3 product (matrix times vector or matrix): rows 0 and 1 of a double
/// product are one packet accumulated term by term, row 2 is a reduction from the right.
template <class E, class V> [[gnu::always_inline]] inline V eigen_row3(int row, const V& x0, const V& x1, const V& x2) noexcept {
  if constexpr (sizeof(E) == 8)
    if (row < 2) return (x0 + x1) + x2;
  return x0 + (x1 + x2);
}
/// The sum of 6 terms as Eigen reduces a 6-vector (Sym6 dot, squaredNorm, sum).
template <class E, class V> [[gnu::always_inline]] inline V eigen_sum6(const V (&x)[6]) noexcept {
  if constexpr (sizeof(E) == 8) return (x[0] + (x[2] + x[4])) + (x[1] + (x[3] + x[5]));
  else return ((x[0] + x[2]) + (x[1] + x[3])) + (x[4] + x[5]);
}

/// Principal values (sorted, values[0] the largest) and directions, dirs[i][a] component i of
/// direction a, as principal() returns them.
template <class V> struct PrincipalLanes {
  V values[3];
  V dirs[3][3];
};

template <class V> [[gnu::always_inline]] inline void cross_lanes(const V (&a)[3], const V (&b)[3], V (&c)[3]) noexcept {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/// detail::null_direction in every lane: v, the unit null direction of A - lambda I; the mask of
/// the lanes whose largest cross product is not zero (elsewhere v is that product unscaled).
template <class V>
[[gnu::always_inline]] inline typename V::mask_type null_direction_lanes(const V (&A)[3][3], const V& lam, V (&v)[3]) noexcept {
  using T = typename V::value_type;
  using Mask = typename V::mask_type;
  const V M[3][3] = {{A[0][0] - lam, A[0][1], A[0][2]}, {A[1][0], A[1][1] - lam, A[1][2]}, {A[2][0], A[2][1], A[2][2] - lam}};
  V c01[3], c02[3], c12[3];
  cross_lanes(M[0], M[1], c01);
  cross_lanes(M[0], M[2], c02);
  cross_lanes(M[1], M[2], c12);
  const V n01 = icefrac::sum3<T>(c01[0] * c01[0], c01[1] * c01[1], c01[2] * c01[2]);
  const V n02 = icefrac::sum3<T>(c02[0] * c02[0], c02[1] * c02[1], c02[2] * c02[2]);
  const V n12 = icefrac::sum3<T>(c12[0] * c12[0], c12[1] * c12[1], c12[2] * c12[2]);
  const Mask take01 = n01 >= n02 && n01 >= n12, take02 = !(n01 >= n02) && n02 >= n12;
  const V n = icefrac::select(take01, n01, icefrac::select(take02, n02, n12));
  const Mask positive = n > V(T(0));
  const V root = stdx::sqrt(icefrac::select(positive, n, V(T(1))));
  for (int i = 0; i < 3; ++i) v[i] = icefrac::select(take01, c01[i], icefrac::select(take02, c02[i], c12[i])) / root;
  return positive;
}

/// principal()'s deflation near a Lode corner (detail::near_corner) in every lane, from the
/// scaled deviator s, its scale and mean p and the roots of its cubic; the mask of the lanes
/// that took its main branch.
template <class V>
typename V::mask_type near_corner_lanes(const V (&s)[6], const V& scale, const V& p, const typename V::mask_type& iso_min,
                                        const TrigRoots<V, typename V::value_type>& roots, PrincipalLanes<V>& out) noexcept {
  using T = typename V::value_type;
  using Mask = typename V::mask_type;
  Mask ok(true);
  const V lam_iso = icefrac::select(iso_min, -roots.mu, roots.mu);

  const V r2 = V(inv_sqrt2<T>);
  const V A[3][3] = {{s[0], r2 * s[5], r2 * s[4]}, {r2 * s[5], s[1], r2 * s[3]}, {r2 * s[4], r2 * s[3], s[2]}};
  V v[3];
  ok = ok && null_direction_lanes(A, lam_iso, v);
  // the orthonormal basis (u, w) of the plane normal to v that near_corner builds
  const V sgn = icefrac::select(v[2] < V(T(0)), V(T(-1)), V(T(1))); // not stdx::copysign: clang cannot build libstdc++'s
  const V inv = V(T(-1)) / (sgn + v[2]), xy = v[0] * v[1] * inv;
  const V u[3] = {V(T(1)) + sgn * v[0] * v[0] * inv, sgn * xy, -sgn * v[0]};
  const V w[3] = {xy, sgn + v[1] * v[1] * inv, -v[1]};
  V Au[3], Aw[3];
  for (int i = 0; i < 3; ++i) {
    Au[i] = eigen_row3<T>(i, A[i][0] * u[0], A[i][1] * u[1], A[i][2] * u[2]);
    Aw[i] = eigen_row3<T>(i, A[i][0] * w[0], A[i][1] * w[1], A[i][2] * w[2]);
  }
  const V b00 = icefrac::sum3<T>(u[0] * Au[0], u[1] * Au[1], u[2] * Au[2]);
  const V b11 = icefrac::sum3<T>(w[0] * Aw[0], w[1] * Aw[1], w[2] * Aw[2]);
  const V b01 = icefrac::sum3<T>(u[0] * Aw[0], u[1] * Aw[1], u[2] * Aw[2]);
  const V mean = (b00 + b11) / V(T(2)), hd = (b00 - b11) / V(T(2));
  // principal() rescales a pair below sqrt(min): such lanes are not resolved here
  ok = ok && stdx::max(stdx::abs(hd), stdx::abs(b01)) >= V(std::sqrt(std::numeric_limits<T>::min()));
  const V r = stdx::sqrt(hd * hd + b01 * b01);
  V val[3] = {mean + r, mean - r, lam_iso};
  const Mask hd_pos = hd >= V(T(0));
  V cu = icefrac::select(hd_pos, hd + r, b01), cw = icefrac::select(hd_pos, b01, r - hd);
  const V len = stdx::sqrt(cu * cu + cw * cw);
  ok = ok && len > V(T(0));
  cu = cu / len;
  cw = cw / len;
  V d[3][3]; // d[i][a]: component i of column a
  for (int i = 0; i < 3; ++i) {
    d[i][0] = cu * u[i] + cw * w[i];
    d[i][1] = -cw * u[i] + cu * w[i];
    d[i][2] = v[i];
  }
  { // the isolated value is sigma_1 where J3 > 0: rotate it to the front
    const Mask rot = !iso_min;
    const V t0 = val[0], t1 = val[1], t2 = val[2];
    val[0] = icefrac::select(rot, t2, t0);
    val[1] = icefrac::select(rot, t0, t1);
    val[2] = icefrac::select(rot, t1, t2);
    for (int i = 0; i < 3; ++i) {
      const V x0 = d[i][0], x1 = d[i][1], x2 = d[i][2];
      d[i][0] = icefrac::select(rot, x2, x0);
      d[i][1] = icefrac::select(rot, x0, x1);
      d[i][2] = icefrac::select(rot, x1, x2);
    }
  }
  auto swap_cols = [&](int a, int b) { // sort3_descending's swap where val[a] < val[b]
    const Mask c = val[a] < val[b];
    const V x = val[a];
    stdx::where(c, val[a]) = val[b];
    stdx::where(c, val[b]) = x;
    for (int i = 0; i < 3; ++i) {
      const V y = d[i][a];
      stdx::where(c, d[i][a]) = d[i][b];
      stdx::where(c, d[i][b]) = y;
    }
  };
  swap_cols(0, 1);
  swap_cols(1, 2);
  swap_cols(0, 1);
  for (int a = 0; a < 3; ++a) out.values[a] = val[a] * scale + p;
  for (int i = 0; i < 3; ++i) {
    out.dirs[i][0] = d[i][0];
    out.dirs[i][1] = d[i][1];
  }
  const V c0[3] = {d[0][0], d[1][0], d[2][0]}, c1[3] = {d[0][1], d[1][1], d[2][1]};
  V c2[3];
  cross_lanes(c0, c1, c2); // a proper rotation
  for (int i = 0; i < 3; ++i) out.dirs[i][2] = c2[i];
  return ok;
}

/// principal()'s scaled deviator in every lane (detail::scaled_deviator's main branch): s, its
/// scale and the mean p that principal() adds back; the mask of the lanes where that branch
/// holds (a traceless deviator whose scale is a normal number).
template <class V> struct ScaledDeviatorLanes {
  V s[6], scale, p;
  typename V::mask_type main_branch;
};
template <class V> [[gnu::always_inline]] inline ScaledDeviatorLanes<V> scaled_deviator_lanes(const V (&m)[6]) noexcept {
  using T = typename V::value_type;
  ScaledDeviatorLanes<V> d;
  const V sum = m[0] + m[1] + m[2];
  d.p = sum / V(T(3));
  const V mean = sum * V(T(1) / T(3)); // scaled_deviator's product
  d.s[0] = m[0] - mean;
  d.s[1] = m[1] - mean;
  d.s[2] = m[2] - mean;
  for (int k = 3; k < 6; ++k) d.s[k] = m[k];
  d.scale = stdx::abs(d.s[0]);
  for (int k = 1; k < 6; ++k) d.scale = stdx::max(d.scale, stdx::abs(d.s[k]));
  d.main_branch = !(stdx::abs(d.s[0] + d.s[1] + d.s[2]) > V(T(0.5)) * d.scale) && d.scale >= V(std::numeric_limits<T>::min());
  const V inv_scale = V(T(1)) / stdx::max(d.scale, V(std::numeric_limits<T>::min()));
  for (int k = 0; k < 6; ++k) d.s[k] *= inv_scale;
  return d;
}

/// principal(m) in every lane; the mask of the lanes that took its main branch.
template <class V> typename V::mask_type principal_lanes(const V (&m)[6], PrincipalLanes<V>& out) noexcept {
  using T = typename V::value_type;
  using Mask = typename V::mask_type;
  auto [s, scale, p, ok] = scaled_deviator_lanes(m);
  const V j2 = j2_of<V, T>(s), j3 = j3_of<V, T>(s);
  ok = ok && j2 > V(T(0));
  const Mask iso_min = j3 <= V(T(0));
  const auto roots = trig_roots<V, T>(icefrac::select(j2 > V(T(0)), j2, V(T(1))), j3);
  const Mask corner = !(roots.sin2a >= V(separated_pair<T>)); // where principal() deflates
  const V half_gap = roots.sq * stdx::sqrt(stdx::max(roots.sin2a, V(T(0))));
  const V half_mu = V(T(0.5)) * roots.mu;
  const V val[3] = {icefrac::select(iso_min, half_mu + half_gap, roots.mu), icefrac::select(iso_min, half_mu - half_gap, half_gap - half_mu),
                    icefrac::select(iso_min, -roots.mu, -half_mu - half_gap)};

  const V r2 = V(inv_sqrt2<T>);
  const V q = (s[0] + s[1] + s[2]) / V(T(3)); // the trace left in s, as principal() removes it
  const V A[3][3] = {{s[0] - q, r2 * s[5], r2 * s[4]}, {r2 * s[5], s[1] - q, r2 * s[3]}, {r2 * s[4], r2 * s[3], s[2] - q}};
  V d0[3], d1[3], d2[3];
  ok = ok && (corner || (null_direction_lanes(A, val[0], d0) && null_direction_lanes(A, val[2], d2)));
  cross_lanes(d2, d0, d1); // a proper rotation
  for (int a = 0; a < 3; ++a) out.values[a] = val[a] * scale + p;
  for (int i = 0; i < 3; ++i) {
    out.dirs[i][0] = d0[i];
    out.dirs[i][1] = d1[i];
    out.dirs[i][2] = d2[i];
  }
  if (stdx::any_of(ok && corner)) {
    PrincipalLanes<V> c;
    ok = ok && (!corner || near_corner_lanes(s, scale, p, iso_min, roots, c));
    for (int a = 0; a < 3; ++a) {
      stdx::where(corner, out.values[a]) = c.values[a];
      for (int i = 0; i < 3; ++i) stdx::where(corner, out.dirs[i][a]) = c.dirs[i][a];
    }
  }
  return ok;
}

/// from_principal(values, dirs) over lanes, bit for bit: the symmetric part of
/// dirs diag(values) dirs^T as a Mandel vector, each entry of the product summed as Eigen does.
template <class V> void from_principal_lanes(const V (&values)[3], const V (&dirs)[3][3], V (&m)[6]) noexcept {
  using T = typename V::value_type;
  V X[3][3];
  for (int i = 0; i < 3; ++i) {
    const V di[3] = {dirs[i][0] * values[0], dirs[i][1] * values[1], dirs[i][2] * values[2]};
    for (int j = 0; j < 3; ++j) X[i][j] = eigen_row3<T>(i, di[0] * dirs[j][0], di[1] * dirs[j][1], di[2] * dirs[j][2]);
  }
  const V h(inv_sqrt2<T>);
  m[0] = X[0][0];
  m[1] = X[1][1];
  m[2] = X[2][2];
  m[3] = h * (X[1][2] + X[2][1]);
  m[4] = h * (X[0][2] + X[2][0]);
  m[5] = h * (X[0][1] + X[1][0]);
}

} // namespace icefrac::detail
