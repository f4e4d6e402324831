#pragma once
// Stress invariants, the Lode angle and principal values/directions of a Mandel tensor.
// Conventions (docs/conventions.md, "Signs" and "Lode angle"): tension positive; J2 = s:s/2;
// J3 = det(s); Lode angle in the sine convention, sin(3 theta) = -3 sqrt(3) J3 / (2 J2^(3/2)),
// theta in [-pi/6, pi/6], +pi/6 triaxial compression (sigma_1 = sigma_2 > sigma_3),
// -pi/6 triaxial extension (sigma_1 > sigma_2 = sigma_3). Seed 000 eq 5 prints J2 and J3
// wrongly (docs/references.md lists the misprint); these are the standard invariants it means.
#include "icefrac/core/angle.hpp"
#include "icefrac/core/tensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace icefrac {

template <class T> T I1(const Sym6<T>& m) noexcept { return trace(m); }

namespace detail {
// J2 and J3 of the Mandel components m[0..5], T a scalar or a SIMD vector of E (the lanes of
// material/batch.hpp), with the same operations for both.
// Products with 1/6 and 1/3 rather than quotients: a division's latency (13 cycles and more) would
// sit on the chain every principal solve waits for, and the product costs at most one more rounding.
template <class T, class E = T, class M> T j2_of(const M& m) noexcept {
  const T a = m[0] - m[1], b = m[1] - m[2], c = m[2] - m[0];
  return (a * a + b * b + c * c) * T(E(1) / E(6)) + (m[3] * m[3] + m[4] * m[4] + m[5] * m[5]) / T(E(2));
}
template <class T, class E = T, class M> T j3_of(const M& m) noexcept {
  const T p = (m[0] + m[1] + m[2]) * T(E(1) / E(3)); // the deviator's normal part
  const T s0 = m[0] - p, s1 = m[1] - p, s2 = m[2] - p;
  return s0 * s1 * s2 + m[3] * m[4] * m[5] * T(inv_sqrt2<E>) - (s0 * m[3] * m[3] + s1 * m[4] * m[4] + s2 * m[5] * m[5]) / T(E(2));
}
} // namespace detail

/// J2 = s:s / 2, written with differences of normal components so that a large mean stress
/// does not cancel away the deviator.
template <class T> T J2(const Sym6<T>& m) noexcept { return detail::j2_of<T>(m); }

/// J3 = det(s) of the deviator, with Mandel shears (s_yz = m3 / sqrt 2, ...).
template <class T> T J3(const Sym6<T>& m) noexcept { return detail::j3_of<T>(m); }

/// sin(3 theta) from J2 and J3, clamped to [-1, 1]; 0 on the hydrostatic axis (J2 = 0), where
/// the Lode angle is undefined and icefrac, like MOOSE, takes theta = 0.
template <class T> T sin3_lode_from(T j2, T j3) noexcept {
  if (!(j2 > T(0))) return T(0);
  const T s3 = T(-1.5) * std::sqrt(T(3)) * j3 / (j2 * std::sqrt(j2));
  return std::clamp(s3, T(-1), T(1));
}

template <class T> T lode_from(T j2, T j3) noexcept { return std::asin(sin3_lode_from(j2, j3)) / T(3); }

namespace detail {
/// The deviator divided by its largest component: J3/J2^(3/2) is scale-free, and this keeps it
/// representable from the smallest denormal to max/64 in float as in double. Below about
/// min/4 (a deviator of denormals: tiny shears on no mean stress) 1/scale overflows to inf and
/// would turn the scaled deviator into inf and NaN, so there each entry is divided instead.
///
/// A large mean with a much smaller deviator can leave m - tr(m)/3 with a rounding "mean" of its
/// own: (d, d, d) from a hydrostatic 1e-71 Pa, far above shears of 1e-225 Pa. Scaled by that d the
/// true deviator's J2 underflows in J2^(3/2) and sin 3 theta became 0/0. Such a deviator is not
/// traceless (|tr s| is near 3 max|s_ii| instead of a few eps of it), and then its normal part is
/// rebuilt from differences, ((m0 - m1) + (m0 - m2)) / 3, which are exact for equal components.
template <class T> [[gnu::always_inline]] inline Sym6<T> scaled_deviator(const Sym6<T>& m, T& scale) noexcept {
  Sym6<T> s = m;
  s.template head<3>().array() -= trace(m) * (T(1) / T(3)); // the mean by a product, as in j3_of
  scale = s.cwiseAbs().maxCoeff();
  if (std::abs(s[0] + s[1] + s[2]) > T(0.5) * scale) { // rare: off the hot path
    const T a = m[0] - m[1], b = m[1] - m[2], c = m[2] - m[0];
    s[0] = (a - c) / T(3);
    s[1] = (b - a) / T(3);
    s[2] = (c - b) / T(3);
    scale = s.cwiseAbs().maxCoeff();
  }
  if (scale >= std::numeric_limits<T>::min()) s *= T(1) / scale;
  else if (scale > T(0)) s /= scale; // rare: off the hot path
  return s;
}
} // namespace detail

/// Lode angle [rad] in [-pi/6, pi/6]; 0 on the hydrostatic axis.
template <class T> T lode_angle(const Sym6<T>& m) noexcept {
  T scale;
  const Sym6<T> s = detail::scaled_deviator(m, scale);
  if (!(scale > T(0))) return T(0);
  return lode_from(J2(s), J3(s));
}

template <class T> struct Invariants {
  T I1;   ///< tr sigma [Pa]
  T J2;   ///< s:s/2 [Pa^2]
  T J3;   ///< det s [Pa^3]
  T lode; ///< Lode angle [rad], sine convention
};

template <class T> Invariants<T> invariants(const Sym6<T>& m) noexcept {
  T scale;
  const Sym6<T> s = detail::scaled_deviator(m, scale);
  const T j2 = J2(s), j3 = J3(s);
  return {trace(m), j2 * scale * scale, j3 * scale * scale * scale, scale > T(0) ? lode_from(j2, j3) : T(0)};
}

/// Principal values sorted sigma_1 >= sigma_2 >= sigma_3 (values[0] most tensile) and the
/// matching unit directions as the columns of a proper rotation (det = +1).
template <class T> struct Principal {
  Vec3<T> values;
  Mat3<T> directions;
};

namespace detail {
template <class T> [[gnu::always_inline]] inline void sort3_descending(Vec3<T>& v, Mat3<T>* dirs) noexcept {
  auto swap_cols = [&](int i, int j) {
    std::swap(v[i], v[j]);
    if (dirs) dirs->col(i).swap(dirs->col(j));
  };
  if (v[0] < v[1]) swap_cols(0, 1);
  if (v[1] < v[2]) swap_cols(1, 2);
  if (v[0] < v[1]) swap_cols(0, 1);
}

/// y = mu / (2 sqrt(J2/3)) of the isolated root: the root in [cos(pi/6), 1] of the normalised
/// cubic 4 y^3 - 3 y = x, x = |sin 3 theta| in [0, 1], i.e. y = cos(acos(x)/3) without the acos
/// (whose slope is infinite at the corners x = 1, where y(x) itself has slope 1/9). A degree-5
/// near-minimax polynomial in x (error 6.6e-7, Chebyshev interpolation) and one Halley step
/// (double: cubic convergence to below 1.1e-16) or one Newton step (float: 7.5e-13) are a
/// fixed, branch-free sequence, also across SIMD lanes (T a SIMD vector of E).
template <class T, class E = T> T isolated_root(T x) noexcept {
  auto c = [](double v) { return T(E(v)); };
  // Estrin's scheme: three independent pairs, then x^2 and x^4, a shorter chain than Horner's
  const T x2 = x * x;
  T y = (c(0.8660260610588331) + x * c(0.16661885651503522)) +
        x2 * ((c(-0.047525013932433864) + x * c(0.02189962734514233)) +
              x2 * (c(-0.008966451200155465) + x * c(0.0019473016104158958)));
  const T f = (c(4) * y * y - c(3)) * y - x, f1 = c(12) * y * y - c(3);
  if constexpr (sizeof(E) >= sizeof(double))
    y -= c(2) * f * f1 / (c(2) * f1 * f1 - f * c(24) * y);
  else
    y -= f / f1;
  return y;
}

/// sin^2 of the angular distance a = acos(x)/3 from the nearest Lode corner, below which the
/// pair is resolved by deflation: above it the pair's half gap sqrt(J2 (1 - y^2)) carries an
/// error of about eps sqrt(J2) / sqrt(1 - y^2), at most 16 eps sqrt(J2) (6.4 eps |sigma| was the
/// largest seen on 4e5 random spectra with gaps down to 1e-8, float and double); below it the
/// cancellation in 1 - y^2 would cost up to sqrt(eps) at the corners.
template <class T> inline constexpr T separated_pair = T(1) / T(256);

/// The trigonometric closed form at J2 > 0 and J3 of a deviator scaled by its largest component:
/// sqrt(J2), the isolated root's magnitude mu (sigma_3 = -mu when J3 <= 0, else sigma_1 = mu)
/// and sin^2 a of the distance to the Lode corner (the pair -mu/2 +- sqrt(J2 sin^2 a) is accurate
/// where sin^2 a >= separated_pair). T a scalar or a SIMD vector of E, the same operations.
template <class T, class E = T> struct TrigRoots {
  T sq, mu, sin2a;
};
template <class T, class E = T> [[gnu::always_inline]] inline TrigRoots<T, E> trig_roots(const T& j2, const T& j3) noexcept {
  using std::abs, std::min, std::sqrt;
  const T sq = sqrt(j2);
  // |sin 3 theta| = c |J3| / J2^(3/2) as (c |J3| / J2^2) sqrt(J2): the division need not wait
  // for the square root (J2 = O(1) after scaling: no overflow in J2^2)
  const T x = min(T(E(1.5) * std::sqrt(E(3))) * abs(j3) / (j2 * j2) * sq, T(E(1)));
  const T y = isolated_root<T, E>(x);
  return {sq, T(E(2) / std::sqrt(E(3))) * sq * y, (T(E(1)) - y) * (T(E(1)) + y)};
}

/// The unit null direction of A - lambda I, a symmetric 3x3 whose other two eigenvalues lie
/// away from 0: the largest of the three cross products of its rows, normalised. Its error is
/// about eps |A|^2 / (g1 g2), g1 and g2 the distances of lambda from the other eigenvalues.
template <class T> [[gnu::always_inline]] inline Vec3<T> null_direction(const Mat3<T>& A, T lambda) noexcept {
  Mat3<T> M = A;
  M.diagonal().array() -= lambda;
  const Vec3<T> c01 = M.row(0).transpose().cross(M.row(1).transpose());
  const Vec3<T> c02 = M.row(0).transpose().cross(M.row(2).transpose());
  const Vec3<T> c12 = M.row(1).transpose().cross(M.row(2).transpose());
  const T n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
  const bool take01 = n01 >= n02 && n01 >= n12, take02 = !(n01 >= n02) && n02 >= n12;
  const Vec3<T>& c = take01 ? c01 : take02 ? c02 : c12;
  return c / std::sqrt(take01 ? n01 : take02 ? n02 : n12);
}

/// principal_closed_form near a Lode corner, by deflation: the isolated value lam_iso of the
/// scaled deviator s (sigma_3 when isolated_is_min, else sigma_1), its direction, and the exact
/// 2x2 problem of the pair in the plane normal to it. Out of line: it is rare, and inlined it
/// would crowd the main path's registers.
template <class T, bool with_directions>
[[gnu::noinline]] void near_corner(const Sym6<T>& s, T scale, T p, bool isolated_is_min, T lam_iso, Vec3<T>& values,
                                   Mat3<T>& dirs) noexcept {
  const Mat3<T> A = to_matrix(s);
  const Vec3<T> v = null_direction(A, lam_iso);

  // an orthonormal basis (u, w) of the plane normal to v with one division and no square root
  // (Duff et al., "Building an orthonormal basis, revisited", JCGT 2017)
  const T sgn = v[2] < T(0) ? T(-1) : T(1); // |sgn + v_z| >= 1: no cancellation below
  const T inv = T(-1) / (sgn + v[2]), xy = v[0] * v[1] * inv;
  const Vec3<T> u(T(1) + sgn * v[0] * v[0] * inv, sgn * xy, -sgn * v[0]);
  const Vec3<T> w(xy, sgn + v[1] * v[1] * inv, -v[1]);
  const Vec3<T> Au = A * u, Aw = A * w;
  const T b00 = u.dot(Au), b11 = w.dot(Aw), b01 = u.dot(Aw);
  const T mean = (b00 + b11) / T(2), half_diff = (b00 - b11) / T(2);
  // the pair's entries are O(1) after scaling unless the pair is nearly equal and nearly
  // uncoupled: then their squares would underflow and lose the direction, so rescale them
  T hd = half_diff, od = b01, pair_scale = T(1);
  const T pair = std::max(std::abs(half_diff), std::abs(b01));
  if (pair < std::sqrt(std::numeric_limits<T>::min()) && pair > T(0)) { // rare: off the hot path
    pair_scale = pair;
    hd /= pair;
    od /= pair;
  }
  const T r = std::sqrt(hd * hd + od * od); // the pair's half gap in units of pair_scale
  const T rad = pair_scale * r;

  values << mean + rad, mean - rad, lam_iso;
  if constexpr (with_directions) {
    // eigenvector of mean + rad, from whichever row of the 2x2 avoids cancellation
    T cu = hd >= T(0) ? hd + r : od;
    T cw = hd >= T(0) ? od : r - hd;
    const T len = std::sqrt(cu * cu + cw * cw);
    if (len > T(0)) {
      cu /= len;
      cw /= len;
    } else { // b is a multiple of the identity: any basis is principal
      cu = T(1);
      cw = T(0);
    }
    dirs.col(0) = cu * u + cw * w;
    dirs.col(1) = -cw * u + cu * w;
    dirs.col(2) = v;
  }
  if (!isolated_is_min) { // the isolated value is sigma_1: rotate it to the front
    values = Vec3<T>(values[2], values[0], values[1]);
    if constexpr (with_directions) {
      const Mat3<T> d = dirs;
      dirs << d.col(2), d.col(0), d.col(1);
    }
  }
  sort3_descending(values, with_directions ? &dirs : nullptr); // rounding can swap a near tie
  values = values * scale + Vec3<T>::Constant(p);
  if constexpr (with_directions) dirs.col(2) = dirs.col(0).cross(dirs.col(1)); // proper rotation
}

/// Closed-form eigen-decomposition of a symmetric 3x3. The eigenvalue isolated from the other
/// two (sigma_3 when J3 <= 0, i.e. theta >= 0; sigma_1 otherwise) is the largest root in
/// magnitude of the deviator's characteristic cubic mu^3 - J2 mu - |J3| = 0, a simple root with
/// slope >= 1.5 J2 even at the Lode corners (isolated_root). Away from the corners
/// (1 - y^2 >= separated_pair) the other two follow from the trigonometric identity
/// -mu/2 +- sqrt(J2 (1 - y^2)), so every gap is at least sqrt(J2)/8, and the directions of
/// sigma_1 and sigma_3 are null directions of A - sigma I (null_direction), two independent
/// solves, the third their cross product. Near a corner the isolated direction is that null
/// direction and the remaining pair the exact 2x2 problem in the plane normal to it (deflation),
/// so nearly equal eigenvalues keep full absolute accuracy and orthogonal directions.
template <class T, bool with_directions> void principal_closed_form(const Sym6<T>& m, Vec3<T>& values, Mat3<T>& dirs) noexcept {
  const T p = trace(m) / T(3);
  T scale;
  const Sym6<T> s = scaled_deviator(m, scale);
  const T j2 = J2(s), j3 = J3(s);
  // hydrostatic: every direction is principal. J2 = 0 with scale > 0 is a rounding deviator
  // (d, d, d, 0, 0, 0) of equal normal components, e.g. diag(sqrt3, sqrt3, sqrt3).
  if (!(scale > T(0)) || !(j2 > T(0))) {
    values.setConstant(p);
    if constexpr (with_directions) dirs.setIdentity();
    return;
  }
  const bool isolated_is_min = j3 <= T(0);
  const auto [sq, mu, sin2a] = trig_roots(j2, j3);
  if (sin2a >= separated_pair<T>) {
    const T half_gap = sq * std::sqrt(sin2a);
    if (isolated_is_min)
      values << T(0.5) * mu + half_gap, T(0.5) * mu - half_gap, -mu;
    else
      values << mu, half_gap - T(0.5) * mu, -T(0.5) * mu - half_gap;
    if constexpr (with_directions) {
      // the deviator of s, whose eigenvalues these are: s keeps a trace of a few roundings of
      // the mean, far above its own size when the mean is much larger than the deviator
      Mat3<T> A = to_matrix(s);
      A.diagonal().array() -= (s[0] + s[1] + s[2]) / T(3);
      dirs.col(0) = null_direction(A, values[0]);
      dirs.col(2) = null_direction(A, values[2]);
      dirs.col(1) = dirs.col(2).cross(dirs.col(0)); // a proper rotation
    }
    values = values * scale + Vec3<T>::Constant(p);
    return;
  }
  near_corner<T, with_directions>(s, scale, p, isolated_is_min, isolated_is_min ? -mu : mu, values, dirs);
}
} // namespace detail

/// Principal values, sigma_1 >= sigma_2 >= sigma_3 [Pa].
template <class T> Vec3<T> principal_values(const Sym6<T>& m) noexcept {
  Vec3<T> v;
  Mat3<T> unused;
  detail::principal_closed_form<T, false>(m, v, unused);
  return v;
}

/// In-plane principal values of the x-y block (xx, yy [Pa], tensor shear xy [Pa]), sorted
/// sigma_1 >= sigma_2: the centre (xx + yy)/2 plus and minus Mohr's radius hypot((xx - yy)/2, xy).
template <class T> Vec2<T> principal_values_2d(T xx, T yy, T xy) noexcept {
  const T mean = (xx + yy) / T(2), radius = std::hypot((xx - yy) / T(2), xy);
  return Vec2<T>(mean + radius, mean - radius);
}

/// Principal values and directions (columns, matching values).
template <class T> Principal<T> principal(const Sym6<T>& m) noexcept {
  Principal<T> r;
  detail::principal_closed_form<T, true>(m, r.values, r.directions);
  return r;
}

} // namespace icefrac
