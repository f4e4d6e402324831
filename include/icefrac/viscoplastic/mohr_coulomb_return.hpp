#pragma once
// The return to the sharp Mohr-Coulomb pyramid, alone or with the Rankine cap, by regions
// (Clausen, Damkilde and Andersen 2006, 2007): which plane, edge line, apex or cap corner the
// trial stress returns to follows from sign tests, not from the enumeration of
// plane_return.hpp. The boundary between the region of a set of planes and that of a larger
// set is where the set's return reaches the larger set's edge, so the tests are the set's own
// return: its order against the sextant edges (sigma_1 >= sigma_2 >= sigma_3), the planes outside
// the set it violates, its multipliers' signs. region_guess applies them to the closed-form
// one-plane returns (the main plane's, the cap's) and names the region, whose set is solved
// first. Where that set fails the walk runs: starting from the violated main plane (or the
// sigma_1 cap), each failed test names the plane to add or drop; at most five closed-form solves,
// then the enumeration takes over (ties at rounding level, flow beyond the apex, a region the
// tests miss). A set is solved and tested by the enumeration's own try_active_set, with its
// planes fixed at compile time for the common regions, so the return equals the enumeration's
// bit for bit whenever both find the same set.
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/viscoplastic/active_sets.hpp"
#include "icefrac/viscoplastic/plane_return.hpp"
#include "icefrac/viscoplastic/small_solve.hpp"

#include <algorithm>
#include <array>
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

/// The Mohr-Coulomb planes (and the cap) at a trial point, from the main plane's two entries:
/// plane 0 is a sigma_1 + b sigma_3, plane 1 a sigma_2 + b sigma_3, plane 2 a sigma_1 + b sigma_2,
/// plane 3 + i sigma_i. PlaneSet's values bit for bit: the products with a normal's zero entries
/// add exact zeros, so they are left out; the normals and D g are formed where a set reads them,
/// not stored, but for the main plane's D g, which every return reads; each inlined, so that a
/// set's planes fold.
template <class T, int n> struct MohrCoulombPlanes {
  static constexpr int count = n;
  T a = 0, b = 0, ga = 0, gb = 0; // the main plane's normal and flow entries
  T k = 0, cut = 0;               // its offset and the cap's [Pa]
  const Mat3<T>* D = nullptr;     // the principal stiffness
  Vec3<T> Dg0;                    // D times the main plane's flow
  std::array<T, n> f;             // f at the trial [Pa]
  T tol_f, tol_l;                 // tolerances on f [Pa] and on the multipliers
  [[gnu::always_inline]] T dot(int i, const Vec3<T>& v) const noexcept { ///< normal i . v
    switch (i) {
    case 0: return a * v[0] + b * v[2];
    case 1: return a * v[1] + b * v[2];
    case 2: return a * v[0] + b * v[1];
    default: return v[i - 3];
    }
  }
  [[gnu::always_inline]] Vec3<T> normal(int i) const noexcept {
    switch (i) {
    case 0: return Vec3<T>(a, 0, b);
    case 1: return Vec3<T>(0, a, b);
    case 2: return Vec3<T>(a, b, 0);
    default: return Vec3<T>::Unit(i - 3);
    }
  }
  [[gnu::always_inline]] Vec3<T> D_flow(int i) const noexcept { ///< D times flow i
    switch (i) {
    case 0: return Dg0;
    case 1: return D->col(1) * ga + D->col(2) * gb;
    case 2: return D->col(0) * ga + D->col(1) * gb;
    default: return D->col(i - 3);
    }
  }
  [[gnu::always_inline]] std::array<T, n> values(const Vec3<T>& sig) const noexcept { ///< every plane's f at sig
    std::array<T, n> fs;
    for (int i = 0; i < 3; ++i) fs[i] = dot(i, sig) - k;
    for (int i = 3; i < n; ++i) fs[i] = sig[i - 3] - cut;
    return fs;
  }
};

/// The planes of a surface with has_mohr_coulomb_regions at a trial point (De outlives them).
template <class Y, class T>
MohrCoulombPlanes<T, Y::plane_count> mohr_coulomb_planes(const Y& y, const Vec3<T>& trial, const Mat3<T>& De) noexcept {
  constexpr int n = Y::plane_count;
  MohrCoulombPlanes<T, n> s;
  const auto p0 = yield_traits<Y>::plane(y, 0);
  s.a = p0.normal[0];
  s.b = p0.normal[2];
  s.ga = p0.flow[0];
  s.gb = p0.flow[2];
  s.k = p0.offset;
  s.D = &De;
  s.Dg0 = De.col(0) * s.ga + De.col(2) * s.gb;
  for (int i = 0; i < 3; ++i) s.f[i] = s.dot(i, trial) - s.k;
  T scale = std::max(trial.cwiseAbs().maxCoeff(), std::abs(s.k));
  if constexpr (n > 3) {
    s.cut = yield_traits<Y>::plane(y, 3).offset;
    for (int i = 0; i < 3; ++i) s.f[3 + i] = trial[i] - s.cut;
    scale = std::max(scale, std::abs(s.cut));
  }
  s.tol_f = T(256) * std::numeric_limits<T>::epsilon() * scale;
  s.tol_l = s.tol_f / De.cwiseAbs().maxCoeff();
  return s;
}

/// The plane indices of a mask known at compile time, lowest first, as try_active_set reads them
/// (so that every plane's entries are constants of the solve).
template <unsigned mask> struct Members {
  static constexpr std::array<int, set_size(mask)> idx = [] {
    std::array<int, set_size(mask)> out{};
    int k = 0;
    for (int i = 0; i < 32; ++i)
      if ((mask >> i) & 1u) out[k++] = i;
    return out;
  }();
  constexpr int operator[](int r) const noexcept { return idx[r]; }
};

/// The regions the walk below meets most (the main plane, its two edges, the sigma_1 cap, the
/// cap with the main plane, the sigma_1 = sigma_2 cap edge, an edge with the cap), each solved
/// with its planes fixed at compile time; any other set by the run-time mask. The same solve.
template <unsigned... common, class Planes, class Inelastic, class T, class Sens>
PlaneSetTest try_region(const Planes& s, unsigned mask, const Inelastic& inel, T eta, const Vec3<T>& trial, bool want_Q,
                        PrincipalReturn<T>& out, Sens* sens) noexcept {
  PlaneSetTest t;
  // the first of `common` equal to mask, solved by its own instance
  const bool fixed = ((mask == common && (t = try_active_set<set_size(common)>(s, Members<common>{}, common, inel, eta, trial,
                                                                                want_Q, out, sens),
                                          true)) ||
                      ...);
  if (!fixed) t = try_plane_set(s, inel, eta, trial, mask, want_Q, out, sens);
  return t;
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
  if (next == mask || set_size(next) > max_active_surfaces || !yield_traits<Y>::plausible_active_set(next)) return 0u;
  return next;
}

/// The region of the trial, by sign tests (Clausen, Damkilde and Andersen): where one plane's
/// return lands against the sextant edges and the other planes. With Phi = F, backward Euler on
/// one plane is lambda = f / (a.Dg + eta) in closed form (phi = eta lambda), so the tests are on
/// that return: above the sextant's upper edge the triaxial-compression edge (3), below its lower
/// edge the triaxial-extension edge (5), beyond the cap the cap's own return decides: the sigma_1
/// cap alone (8), with the sigma_2 cap where it leaves the sextant (24), with the main plane (9)
/// and its edges (11, 13) where it violates the main plane. A guess: the set it names is solved
/// and tested as any other, and the walk below runs where it fails (another Phi, rounding ties).
template <class T, int n>
[[gnu::always_inline]] inline unsigned region_guess(const MohrCoulombPlanes<T, n>& s, const Vec3<T>& trial, T eta) noexcept {
  bool below = false;
  if (s.f[0] > s.tol_f) {
    const Vec3<T>& Dg = s.Dg0;
    const T lam = s.f[0] / (s.dot(0, Dg) + eta);
    const Vec3<T> sig = trial - lam * Dg;
    below = sig[1] < sig[2];
    if (n == 3 || !(sig[0] - s.cut > eta * lam)) return sig[0] < sig[1] ? 3u : (below ? 5u : 1u);
  }
  if constexpr (n > 3) {
    const T lam = s.f[3] / ((*s.D)(0, 0) + eta);
    const Vec3<T> sig = trial - lam * s.D->col(0);
    const bool main_violated = s.dot(0, sig) - s.k > eta * lam;
    if (sig[0] < sig[1]) return main_violated ? 11u : 24u;
    return main_violated ? (below ? 13u : 9u) : 8u;
  }
  return 0u;
}

/// Return to the sharp Mohr-Coulomb pyramid (and cap) by regions; the enumeration as fallback.
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> return_to_mohr_coulomb(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                          bool want_Q, Sens* sens = nullptr) noexcept {
  constexpr int n = Y::plane_count;
  const auto s = mohr_coulomb_planes(y, trial, De);
  PrincipalReturn<T> out;
  out.stress = trial;
  if (*std::max_element(s.f.begin(), s.f.end()) <= s.tol_f) return out; // on the surface to rounding: no flow
  // the first region: the main plane where it is violated, else the sigma_1 cap
  const bool cap_violated = n > 3 && s.f[3 % n] > s.tol_f;
  unsigned mask = s.f[0] > s.tol_f ? 1u : (cap_violated ? 8u : 0u);
  auto try_set = [&](unsigned m) {
    if constexpr (n > 3) return try_region<1u, 3u, 5u, 8u, 9u, 11u, 13u, 24u>(s, m, inel, eta, trial, want_Q, out, sens);
    else return try_region<1u, 3u, 5u>(s, m, inel, eta, trial, want_Q, out, sens);
  };
  // the guessed region first (mostly the one the walk ends on); the walk from the start otherwise
  const unsigned guess = region_guess(s, trial, eta);
  if (guess != mask && guess != 0u && try_set(guess).accepted) return out;
  PlaneSetTest main_plane;
  for (int region = 0; region < 5 && mask; ++region) {
    PlaneSetTest t = try_set(mask);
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
