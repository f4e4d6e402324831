#pragma once
// The return to the sharp Mohr-Coulomb pyramid, alone or with the Rankine cap, by regions
// (Clausen, Damkilde and Andersen 2006, 2007): which plane, edge line, apex or cap corner the
// trial stress returns to follows from sign tests, not from the enumeration of
// plane_return.hpp. The boundary between the region of a set of planes and that of a larger
// set is where the set's return reaches the larger set's edge, so the tests are the set's own
// return: its order against the sextant edges (sigma_1 >= sigma_2 >= sigma_3), the planes outside
// the set it violates, its multipliers' signs. Starting from the violated main plane (or the
// sigma_1 cap), each failed test names the plane to add or drop; at most five closed-form solves,
// then the enumeration takes over (ties at rounding level, flow beyond the apex, a region the
// tests miss). A set is solved and tested by the enumeration's own try_plane_set, so the return
// equals the enumeration's bit for bit whenever both find the same set.
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/viscoplastic/active_sets.hpp"
#include "icefrac/viscoplastic/plane_return.hpp"
#include "icefrac/viscoplastic/small_solve.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>

namespace icefrac {

struct SharpCorners;
template <class T, class Corners> class MohrCoulomb;
template <class Y> class WithTensionCutoff;

namespace detail {

/// Surfaces whose planes are Mohr-Coulomb's (0 the main plane, 1 the triaxial-compression edge
/// neighbour, 2 the triaxial-extension one), then, with the cap, sigma_1, sigma_2, sigma_3 <= sigma_T.
template <class Y> inline constexpr bool has_mohr_coulomb_regions = false;
template <class T> inline constexpr bool has_mohr_coulomb_regions<MohrCoulomb<T, SharpCorners>> = true;
template <class T> inline constexpr bool has_mohr_coulomb_regions<WithTensionCutoff<MohrCoulomb<T, SharpCorners>>> = true;

/// plane_set for the Mohr-Coulomb planes, bit for bit: the products with the zero entries of the
/// normals and flows add exact zeros, so they are left out.
template <class Y, class T> PlaneSet<T, Y::plane_count> mohr_coulomb_plane_set(const Y& y, const Vec3<T>& trial, const Mat3<T>& De) noexcept {
  constexpr int n = Y::plane_count;
  PlaneSet<T, n> s;
  const auto p0 = yield_traits<Y>::plane(y, 0);
  const T a = p0.normal[0], b = p0.normal[2], ga = p0.flow[0], gb = p0.flow[2], k = p0.offset;
  const Vec3<T> d0 = De.col(0), d1 = De.col(1), d2 = De.col(2);
  s.a[0] = Vec3<T>(a, 0, b);
  s.a[1] = Vec3<T>(0, a, b);
  s.a[2] = Vec3<T>(a, b, 0);
  s.Dg[0] = d0 * ga + d2 * gb;
  s.Dg[1] = d1 * ga + d2 * gb;
  s.Dg[2] = d0 * ga + d1 * gb;
  s.f[0] = (a * trial[0] + b * trial[2]) - k;
  s.f[1] = (a * trial[1] + b * trial[2]) - k;
  s.f[2] = (a * trial[0] + b * trial[1]) - k;
  s.offset[0] = s.offset[1] = s.offset[2] = k;
  T scale = std::max(trial.cwiseAbs().maxCoeff(), std::abs(k));
  if constexpr (n > 3) {
    const T cut = yield_traits<Y>::plane(y, 3).offset;
    for (int i = 0; i < 3; ++i) {
      s.a[3 + i] = Vec3<T>::Unit(i);
      s.Dg[3 + i] = De.col(i);
      s.f[3 + i] = trial[i] - cut;
      s.offset[3 + i] = cut;
    }
    scale = std::max(scale, std::abs(cut));
  }
  s.tol_f = T(256) * std::numeric_limits<T>::epsilon() * scale;
  s.tol_l = s.tol_f / De.cwiseAbs().maxCoeff();
  return s;
}

/// The next region after a failed set: a return above the sextant's upper edge (sigma_2 >
/// sigma_1) adds the triaxial-compression edge plane when the main plane is active, else the
/// sigma_2 cap; below its lower edge, the triaxial-extension plane or the sigma_3 cap; a return
/// inside the sextant adds the plane it violates most, and one inside every plane drops the plane of
/// its most negative multiplier. 0 when the set has no successor (a singular set, more than 4
/// planes, or a set the surface rules out).
template <class Y> constexpr unsigned next_region(unsigned mask, const PlaneSetTest& t) noexcept {
  if (!t.solved) return 0u;
  unsigned next = mask;
  if (t.above) next |= (mask & 1u) ? 2u : 16u;
  if (t.below) next |= (mask & 1u) ? 4u : 32u;
  if (next == mask && t.worst >= 0) { // (outside the sextant f_i means nothing)
    next |= 1u << t.worst;
    // a tie of the pair it adds to (sigma_2 = sigma_1 on the compression edge meets both caps
    // at once): the first violated plane the surface allows
    for (int i = 0; i < Y::plane_count && !yield_traits<Y>::plausible_active_set(next); ++i)
      if (t.outside & (1u << i)) next = mask | (1u << i);
  }
  if (next == mask && t.negative >= 0) {
    next &= ~(1u << t.negative);
    // where sigma_1 = sigma_2 = sigma_T on the main plane, the compression edge and the sigma_2 cap
    // are the same constraint: exchange them rather than drop one the other needs
    if (!yield_traits<Y>::plausible_active_set(next) && (mask & 8u) && ((mask & 2u) || (mask & 16u))) next = mask ^ 2u ^ 16u;
  }
  next &= (1u << Y::plane_count) - 1u;
  if (next == mask || std::popcount(next) > max_active_surfaces || !yield_traits<Y>::plausible_active_set(next)) return 0u;
  return next;
}

/// Return to the sharp Mohr-Coulomb pyramid (and cap) by regions; the enumeration as fallback.
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> return_to_mohr_coulomb(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                          bool want_Q, Sens* sens = nullptr) noexcept {
  constexpr int n = Y::plane_count;
  const auto s = mohr_coulomb_plane_set(y, trial, De);
  PrincipalReturn<T> out;
  out.stress = trial;
  if (*std::max_element(s.f.begin(), s.f.end()) <= s.tol_f) return out; // on the surface to rounding: no flow
  // the first region: the main plane where it is violated, else the sigma_1 cap
  const bool cap_violated = n > 3 && s.f[3 % n] > s.tol_f;
  unsigned mask = s.f[0] > s.tol_f ? 1u : (cap_violated ? 8u : 0u);
  PlaneSetTest main_plane;
  for (int region = 0; region < 5 && mask; ++region) {
    PlaneSetTest t = try_plane_set<true>(s, inel, eta, trial, mask, want_Q, out, sens);
    if (t.accepted) return out;
    if (mask == 1u && cap_violated && (t.outside & 8u)) { // beyond the cap: the cap's own return next
      main_plane = t;
      mask = 8u;
      continue;
    }
    // the cap's return violates the main plane: the main plane stays active, go on from its return
    if (mask == 8u && main_plane.solved && (t.outside & 1u)) {
      t = main_plane;
      mask = 1u;
    }
    mask = next_region<Y>(mask, t);
  }
  const int tried = out.work.active_sets, iterations = out.work.newton_iterations;
  out = return_to_planes(y, inel, trial, De, eta, want_Q, sens);
  out.work.active_sets += tried;
  out.work.newton_iterations += iterations;
  return out;
}

} // namespace detail
} // namespace icefrac
