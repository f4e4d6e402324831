#pragma once
// W values of T side by side (std::experimental::simd), and 3-vectors of them, for kernels that
// run W bonds or points at once and must give each lane the bits the scalar Vec3 code gives:
// every operation here is the one Eigen's Vec3 makes, in the same order (a sum of three terms,
// as in a dot product, in Eigen's order for that T: see sum3; a cross product y z' - z y', ...),
// IEEE operations lane by lane, so a lane path built from them matches its scalar path exactly
// (no FMA contraction: the baseline x86-64 build has none).
#include "icefrac/core/tensor.hpp"

#include <experimental/simd>

#include <cstddef>

namespace icefrac {

namespace stdx = std::experimental;

// the target's own vector type where it has one of W lanes (fixed_size's generic loops cost
// about twice the instructions)
template <class T, int W> using Lanes = stdx::simd<T, stdx::simd_abi::deduce_t<T, W>>;
template <class T, int W> using LaneMask = typename Lanes<T, W>::mask_type;

/// a < b ? b : a lane by lane: std::max(a, b)'s result, NaN included (stdx::max may differ there).
template <class V>
  requires stdx::is_simd_v<V>
[[gnu::always_inline]] inline V scalar_max(const V& a, const V& b) noexcept {
  V r = a;
  stdx::where(a < b, r) = b;
  return r;
}

/// m ? a : b lane by lane.
template <class V>
  requires stdx::is_simd_v<V>
[[gnu::always_inline]] inline V select(const typename V::mask_type& m, const V& a, const V& b) noexcept {
  V r = b;
  stdx::where(m, r) = a;
  return r;
}

namespace detail {
/// Whether Eigen sums the three terms of a Vec3<T> reduction (sum, dot, squaredNorm) as
/// (a + b) + c: where it takes a packet of two T for a 3-vector (double on SSE2 and wider), the
/// first two in that packet, then the third. Otherwise (float: its smallest packet holds four, too
/// many for three; or no vectorization at all) its unrolled halves give a + (b + c).
template <class T> constexpr bool eigen_sum3_first_two() noexcept {
  using Traits = Eigen::internal::redux_traits<Eigen::internal::scalar_sum_op<T, T>, Eigen::internal::redux_evaluator<Vec3<T>>>;
  return int(Traits::Traversal) == int(Eigen::LinearVectorizedTraversal) && int(Traits::Unrolling) == int(Eigen::CompleteUnrolling) &&
         int(Traits::PacketSize) == 2;
}
} // namespace detail

/// a + b + c in the order Eigen sums a Vec3<T>'s three terms (detail::eigen_sum3_first_two).
template <class T, class V> [[gnu::always_inline]] inline V sum3(const V& a, const V& b, const V& c) noexcept {
  if constexpr (detail::eigen_sum3_first_two<T>())
    return (a + b) + c;
  else
    return a + (b + c);
}

/// W 3-vectors, one per lane, component by component.
template <class T, int W> struct LaneVec3 {
  using V = Lanes<T, W>;
  V x, y, z;

  [[gnu::always_inline]] static LaneVec3 zero() noexcept { return {V(T(0)), V(T(0)), V(T(0))}; }

  /// Lane l from v(l), a callable returning a Vec3<T>.
  template <class F> [[gnu::always_inline]] static LaneVec3 gather(F&& v) noexcept {
    return {V([&](auto l) { return v(int(l))[0]; }), V([&](auto l) { return v(int(l))[1]; }),
            V([&](auto l) { return v(int(l))[2]; })};
  }
  /// Lane l as a Vec3.
  [[gnu::always_inline]] Vec3<T> lane(int l) const noexcept { return {x[l], y[l], z[l]}; }

  [[gnu::always_inline]] friend LaneVec3 operator+(const LaneVec3& a, const LaneVec3& b) noexcept { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  [[gnu::always_inline]] friend LaneVec3 operator-(const LaneVec3& a, const LaneVec3& b) noexcept { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  [[gnu::always_inline]] friend LaneVec3 operator*(const LaneVec3& a, const V& s) noexcept { return {a.x * s, a.y * s, a.z * s}; }
  [[gnu::always_inline]] friend LaneVec3 operator*(const V& s, const LaneVec3& a) noexcept { return {s * a.x, s * a.y, s * a.z}; }
  [[gnu::always_inline]] LaneVec3& operator+=(const LaneVec3& b) noexcept { return *this = *this + b; }
  [[gnu::always_inline]] LaneVec3& operator-=(const LaneVec3& b) noexcept { return *this = *this - b; }

  [[gnu::always_inline]] V dot(const LaneVec3& b) const noexcept { return sum3<T>(x * b.x, y * b.y, z * b.z); }
  [[gnu::always_inline]] V squared_norm() const noexcept { return sum3<T>(x * x, y * y, z * z); }
  [[gnu::always_inline]] V sum() const noexcept { return sum3<T>(x, y, z); }
  [[gnu::always_inline]] LaneVec3 cross(const LaneVec3& b) const noexcept { return {y * b.z - z * b.y, z * b.x - x * b.z, x * b.y - y * b.x}; }

  /// m ? a : b, component by component.
  [[gnu::always_inline]] friend LaneVec3 select(const LaneMask<T, W>& m, const LaneVec3& a, const LaneVec3& b) noexcept {
    return {icefrac::select(m, a.x, b.x), icefrac::select(m, a.y, b.y), icefrac::select(m, a.z, b.z)};
  }
};

} // namespace icefrac
