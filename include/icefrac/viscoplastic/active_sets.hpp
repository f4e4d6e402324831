#pragma once
// What the principal-space returns share (plane_return.hpp, smooth_return.hpp,
// mohr_coulomb_return.hpp): the result and its limits, the sensitivity to internal variables,
// the order in which active sets are tried, D in principal space and the overstress equation.
#include "icefrac/concepts/material.hpp"
#include "icefrac/concepts/state.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

namespace icefrac::detail {

/// Surfaces active at once: 3 principal stresses and the overstress fix a point, so a fifth
/// active surface adds no unknown; the active-set solves below are sized for this many.
inline constexpr int max_active_surfaces = 4;
/// Surfaces of a return to planes alone: a bit mask per active set, and a table of the sets
/// tried (all of 1..4 members) built at compile time.
inline constexpr int max_plane_return_surfaces = 16;
/// Surfaces (the smooth part and the planes) of the smooth return: it keeps a warm start per
/// active set, 2^surfaces of them on the stack (about 22 kB in double at this limit).
inline constexpr int max_smooth_return_surfaces = 8;

template <class T> struct PrincipalReturn {
  Vec3<T> stress = Vec3<T>::Zero(); ///< returned principal stresses [Pa]
  Mat3<T> Q = Mat3<T>::Identity();  ///< d sigma_p / d sigma_tr_p [-]
  T overstress = T(0);              ///< phi = F at the returned stress [Pa]
  UpdateWork work{};                ///< active sets tried, Newton iterations (smooth part, overstress)
  unsigned active = 0;              ///< bit mask of the active surfaces
  Status status = Status::ok;
};

/// What a hardening surface's return needs beside Q: d sigma_p / dq at fixed trial, from
/// part_derivatives(p) = d f_part / dq at the returned point (the parts in the return's order).
/// Differentiating the active-set equations f_i(sigma, q) = phi, Phi(phi) = eta Lambda at the
/// converged point gives the same matrices as Q, with df/dq as the right-hand side.
template <class T, int N, class PartDerivatives> struct StressSensitivity {
  PartDerivatives part_derivatives;                                   ///< p -> d f_part / dq
  Eigen::Matrix<T, 3, N> stress_by_internal = Eigen::Matrix<T, 3, N>::Zero(); ///< d sigma_p / dq [Pa per unit q]
};
/// No sensitivity asked (a surface without internal variables).
struct NoSensitivity {};

/// The members of a mask (std::popcount, inline: without -mpopcnt that is a library call).
constexpr int set_size(unsigned m) noexcept {
  m = m - ((m >> 1) & 0x55555555u);
  m = (m & 0x33333333u) + ((m >> 2) & 0x33333333u);
  return int((((m + (m >> 4)) & 0x0F0F0F0Fu) * 0x01010101u) >> 24);
}

/// All masks of n bits with 1..max_active_surfaces members, by size, then value.
template <int n> constexpr auto active_set_order() noexcept {
  constexpr int count = [] {
    int c = 0;
    for (unsigned m = 1; m < (1u << n); ++m)
      if (set_size(m) <= max_active_surfaces) ++c;
    return c;
  }();
  std::array<unsigned, count> out{};
  int k = 0;
  for (int size = 1; size <= max_active_surfaces; ++size)
    for (unsigned m = 1; m < (1u << n); ++m)
      if (set_size(m) == size) out[k++] = m;
  return out;
}

/// The bit mask of the surfaces violated at the trial point (f_i > tol_f).
template <class Values, class T> constexpr unsigned violated_mask(const Values& f, T tol_f, int n) noexcept {
  unsigned v = 0u;
  for (int i = 0; i < n; ++i)
    if (f[i] > tol_f) v |= 1u << i;
  return v;
}

/// Which pass tries an active set: first the sets whose surfaces all are violated at the trial
/// point, then those with at least one violated and one not.
constexpr bool tried_in_pass(unsigned mask, unsigned violated, int pass) noexcept {
  const bool all_violated = (mask & ~violated) == 0u, any_violated = (mask & violated) != 0u;
  return pass == 0 ? all_violated : (any_violated && !all_violated);
}

/// The enumeration of active sets, once for every return: the masks of active_set_order in two
/// passes (tried_in_pass), those the surface allows, until try_set(mask) accepts one (true).
template <class Y, int n, class TrySet> bool for_each_active_set(unsigned violated, TrySet&& try_set) noexcept {
  static constexpr auto order = active_set_order<n>();
  for (int pass = 0; pass < 2; ++pass)
    for (const unsigned mask : order)
      if (tried_in_pass(mask, violated, pass) && yield_traits<Y>::plausible_active_set(mask) && try_set(mask)) return true;
  return false;
}

/// D in principal space: (K - 2G/3) 1 1^T + 2G I.
template <class T> Mat3<T> principal_stiffness(T K, T G) noexcept {
  Mat3<T> D = Mat3<T>::Constant(K - T(2) * G / T(3));
  D.diagonal().array() += T(2) * G;
  return D;
}

/// The scalar equation Phi(phi) = eta (u - w phi) for the overstress phi of a linear active set
/// (Lambda = u - w phi is the multiplier sum); closed form for Phi = F, else safeguarded Newton.
/// Inlined: every active set's solve ends in it, and for Phi = F it is a few operations.
template <class T, class Inelastic> [[gnu::always_inline]] inline T solve_overstress(const Inelastic& inel, T eta, T u, T w, T tol, int& iters) noexcept {
  if (eta == T(0)) return T(0);
  T phi = eta * u / (T(1) + eta * w); // exact for Phi = F
  const T hi = u / w;
  T lo = T(0), up = hi;
  for (int it = 0; it < 60; ++it) {
    const T h = inel.overstress(phi) - eta * (u - w * phi);
    if (std::abs(h) <= tol) break;
    ++iters;
    if (h > T(0)) up = phi; else lo = phi;
    const T d = inel.overstress_derivative(phi) + eta * w;
    T next = phi - h / d;
    if (!(next > lo && next < up)) next = (lo + up) / T(2);
    phi = next;
  }
  return std::clamp(phi, T(0), hi);
}

/// d sigma_p / dq of a hydrostatic (apex) return p 1 on part `part`: sf dp + df/dq = d phi and
/// d phi = kappa d Lambda, dp = -K tr(g) d Lambda, so dp/dq = -(df/dq) / (sf + kappa / (K tr g)).
template <class Sens, class Inelastic, class T>
void apex_sensitivity(Sens& sens, const Inelastic& inel, const Vec3<T>& sig, T phi, T eta, T sf, T Ktg, int part) noexcept {
  T kappa = T(0);
  if (eta > T(0)) {
    const T d = inel.overstress_derivative(phi);
    kappa = d > T(0) ? eta / d : eta / std::numeric_limits<T>::epsilon();
  }
  const auto dp = (-sens.part_derivatives(sig).row(part) / (sf + kappa / Ktg)).eval();
  for (int a = 0; a < 3; ++a) sens.stress_by_internal.row(a) = dp;
}

} // namespace icefrac::detail
