#pragma once
// Symmetric second-order tensors as Mandel 6-vectors, order (xx, yy, zz, yz, zx, xy), shear
// terms scaled by sqrt(2): a.dot(b) is the double contraction a:b and a fourth-order tensor
// with minor symmetries is a 6x6 matrix whose products are tensor contractions.
// Engineering-shear Voigt vectors (factor 2 on strain shears, 1 on stress shears) are only for
// talking to other codes, and the Abaqus UMAT order (11, 22, 33, 12, 13, 23) is one of them.
#include <Eigen/Core>
#include <Eigen/Geometry> // cross products
#include <cmath>
#include <numbers>

namespace icefrac {

template <class T> using Sym6 = Eigen::Matrix<T, 6, 1>;
template <class T> using Mat6 = Eigen::Matrix<T, 6, 6>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;
template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Mat2 = Eigen::Matrix<T, 2, 2>; ///< 2D geometry (the x-y plane of a floe)
template <class T> using Vec2 = Eigen::Matrix<T, 2, 1>;

template <class T> inline constexpr T sqrt2 = std::numbers::sqrt2_v<T>;
template <class T> inline constexpr T inv_sqrt2 = T(1) / std::numbers::sqrt2_v<T>;

/// Mandel index of the tensor component (i, j), i, j in {0, 1, 2}.
constexpr int mandel_index(int i, int j) noexcept {
  if (i == j) return i;
  return 6 - i - j; // (1,2)->3 yz, (0,2)->4 zx, (0,1)->5 xy
}

template <class T> Sym6<T> identity2() noexcept {
  Sym6<T> m;
  m << T(1), T(1), T(1), T(0), T(0), T(0);
  return m;
}

template <class T> T trace(const Sym6<T>& m) noexcept { return m[0] + m[1] + m[2]; }

template <class T> Sym6<T> deviator(const Sym6<T>& m) noexcept {
  Sym6<T> s = m;
  const T p = trace(m) / T(3);
  s[0] -= p;
  s[1] -= p;
  s[2] -= p;
  return s;
}

/// 1 (x) 1 / 3: maps a tensor onto its spherical part.
template <class T> Mat6<T> volumetric_projector() noexcept {
  Mat6<T> P = Mat6<T>::Zero();
  P.template topLeftCorner<3, 3>().setConstant(T(1) / T(3));
  return P;
}

/// I - 1 (x) 1 / 3: maps a tensor onto its deviator (Mandel identity is the 6x6 identity).
template <class T> Mat6<T> deviatoric_projector() noexcept {
  return Mat6<T>::Identity() - volumetric_projector<T>();
}

template <class T> Mat3<T> to_matrix(const Sym6<T>& m) noexcept {
  const T r = inv_sqrt2<T>;
  Mat3<T> A;
  A << m[0], r * m[5], r * m[4], //
      r * m[5], m[1], r * m[3],  //
      r * m[4], r * m[3], m[2];
  return A;
}

/// The symmetric part of A as a Mandel vector.
template <class T> Sym6<T> from_matrix(const Mat3<T>& A) noexcept {
  const T h = inv_sqrt2<T>; // sqrt2 * (a + b) / 2
  Sym6<T> m;
  m << A(0, 0), A(1, 1), A(2, 2), h * (A(1, 2) + A(2, 1)), h * (A(0, 2) + A(2, 0)), h * (A(0, 1) + A(1, 0));
  return m;
}

/// sum_k values[k] v_k (x) v_k, with v_k the columns of `directions`.
template <class T> Sym6<T> from_principal(const Vec3<T>& values, const Mat3<T>& directions) noexcept {
  return from_matrix<T>(directions * values.asDiagonal() * directions.transpose());
}

/// Every coefficient finite: one branch-free sum of m_i * 0, which is NaN when a coefficient is
/// NaN or infinite and 0 otherwise. Eigen's allFinite() is not always inlined; on the rubble
/// bond loop its out-of-line calls cost 4 % of the step (callgrind).
template <class Derived> bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  using T = typename Derived::Scalar;
  T s(0);
  for (Eigen::Index i = 0; i < m.size(); ++i) s += m.coeff(i) * T(0);
  return s == s;
}

/// v (x) v as a Mandel vector (for a unit principal direction v: d sigma_v / d sigma).
template <class T> Sym6<T> mandel_dyad(const Vec3<T>& v) noexcept {
  const T r = sqrt2<T>;
  Sym6<T> m;
  m << v[0] * v[0], v[1] * v[1], v[2] * v[2], r * v[1] * v[2], r * v[2] * v[0], r * v[0] * v[1];
  return m;
}

/// mandel_shear's six entries, each handed to put(i, value) as it is formed: a caller that
/// scatters them (spectral_tangent's columns) keeps them in registers, where a Sym6 built first
/// was read back from the stack straddling its own stores.
template <class T, class Put> void mandel_shear_entries(const Vec3<T>& a, const Vec3<T>& b, Put&& put) noexcept {
  const T r = sqrt2<T>;
  put(0, r * a[0] * b[0]);
  put(1, r * a[1] * b[1]);
  put(2, r * a[2] * b[2]);
  put(3, a[1] * b[2] + a[2] * b[1]);
  put(4, a[2] * b[0] + a[0] * b[2]);
  put(5, a[0] * b[1] + a[1] * b[0]);
}

/// (a (x) b + b (x) a) / sqrt2: for orthonormal a, b the unit Mandel vector of the a-b shear.
template <class T> Sym6<T> mandel_shear(const Vec3<T>& a, const Vec3<T>& b) noexcept {
  Sym6<T> m;
  mandel_shear_entries(a, b, [&](int i, T v) { m[i] = v; });
  return m;
}

/// s.s (the tensor square) as a Mandel vector.
template <class T> Sym6<T> mandel_square(const Sym6<T>& s) noexcept {
  const Mat3<T> A = to_matrix(s);
  return from_matrix<T>(A * A);
}

/// d(dev(s.s))/dsigma = P_dev S(s) P_dev as a 6x6 Mandel matrix, S(s) dX = s dX + dX s
/// (the derivative of the deviator of the square, for d J3 / d sigma chains).
template <class T> Mat6<T> deviator_square_derivative(const Sym6<T>& s) noexcept {
  const Mat3<T> A = to_matrix(s);
  Mat6<T> S;
  for (int k = 0; k < 6; ++k) {
    const Mat3<T> E = to_matrix<T>(Sym6<T>::Unit(k));
    S.col(k) = from_matrix<T>(A * E + E * A);
  }
  const Mat6<T> P = deviatoric_projector<T>();
  return P * S * P;
}

namespace voigt {
// Voigt order (xx, yy, zz, yz, zx, xy), as Mandel.

/// Stress components, shears unscaled: (s_xx, ..., s_yz, s_zx, s_xy).
template <class T> Sym6<T> to_stress(const Sym6<T>& m) noexcept {
  Sym6<T> v = m;
  v.template tail<3>() *= inv_sqrt2<T>;
  return v;
}
template <class T> Sym6<T> from_stress(const Sym6<T>& v) noexcept {
  Sym6<T> m = v;
  m.template tail<3>() *= sqrt2<T>;
  return m;
}
/// Strain with engineering shears: (e_xx, ..., 2 e_yz, 2 e_zx, 2 e_xy).
template <class T> Sym6<T> to_strain(const Sym6<T>& m) noexcept {
  Sym6<T> v = m;
  v.template tail<3>() *= sqrt2<T>;
  return v;
}
template <class T> Sym6<T> from_strain(const Sym6<T>& v) noexcept {
  Sym6<T> m = v;
  m.template tail<3>() *= inv_sqrt2<T>;
  return m;
}
/// The 6x6 C_V with sigma_voigt = C_V eps_voigt (engineering shear) from the Mandel C.
template <class T> Mat6<T> to_stiffness(const Mat6<T>& C) noexcept {
  Sym6<T> s = Sym6<T>::Ones();
  s.template tail<3>().setConstant(inv_sqrt2<T>);
  return s.asDiagonal() * C * s.asDiagonal();
}
template <class T> Mat6<T> from_stiffness(const Mat6<T>& CV) noexcept {
  Sym6<T> s = Sym6<T>::Ones();
  s.template tail<3>().setConstant(sqrt2<T>);
  return s.asDiagonal() * CV * s.asDiagonal();
}
} // namespace voigt

namespace abaqus {
// Abaqus UMAT order (11, 22, 33, 12, 13, 23), engineering shear strains (STRAN, DSTRAN),
// tensor stress components (STRESS), DDSDDE = d STRESS / d DSTRAN.
inline constexpr int from_voigt_slot[6] = {0, 1, 2, 5, 4, 3}; // abaqus slot k holds voigt slot [k]

template <class T> Sym6<T> permute(const Sym6<T>& v) noexcept {
  Sym6<T> a;
  for (int k = 0; k < 6; ++k) a[k] = v[from_voigt_slot[k]];
  return a;
}
template <class T> Sym6<T> unpermute(const Sym6<T>& a) noexcept {
  Sym6<T> v;
  for (int k = 0; k < 6; ++k) v[from_voigt_slot[k]] = a[k];
  return v;
}
template <class T> Sym6<T> to_stress(const Sym6<T>& m) noexcept { return permute<T>(voigt::to_stress<T>(m)); }
template <class T> Sym6<T> from_stress(const Sym6<T>& a) noexcept { return voigt::from_stress<T>(unpermute<T>(a)); }
template <class T> Sym6<T> to_strain(const Sym6<T>& m) noexcept { return permute<T>(voigt::to_strain<T>(m)); }
template <class T> Sym6<T> from_strain(const Sym6<T>& a) noexcept { return voigt::from_strain<T>(unpermute<T>(a)); }
template <class T> Mat6<T> to_stiffness(const Mat6<T>& C) noexcept {
  const Mat6<T> CV = voigt::to_stiffness<T>(C);
  Mat6<T> A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = CV(from_voigt_slot[i], from_voigt_slot[j]);
  return A;
}
template <class T> Mat6<T> from_stiffness(const Mat6<T>& A) noexcept {
  Mat6<T> CV;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) CV(from_voigt_slot[i], from_voigt_slot[j]) = A(i, j);
  return voigt::from_stiffness<T>(CV);
}
} // namespace abaqus

} // namespace icefrac
