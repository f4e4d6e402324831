#pragma once
// What one material point carries between steps, and what one update returns (docs/conventions.md,
// "State and purity"): the state belongs to the caller, the update returns a new one with a
// Status (docs/conventions.md, "Errors and Status"). No yield surface or integrator is needed to
// read this header, so the elastic-only Material and the plane-stress adapter include it alone.
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <cmath>
#include <type_traits>

namespace icefrac {

/// A yield surface's internal variables q (hardening, softening): N of them, a compile-time size.
template <class T, int N> using InternalVariables = Eigen::Matrix<T, N, 1>;

namespace detail {
/// MaterialState's q for N = 0: an empty member that takes no bytes ([[no_unique_address]]), so
/// a perfectly plastic or elastic point keeps its size and layout.
struct NoInternalVariables {};
} // namespace detail

/// What a material point carries between steps; owned by the caller. N is the number of the
/// yield surface's internal variables (0: none, the perfectly plastic and elastic laws).
template <class T, int N = 0> struct MaterialState {
  static constexpr int internal_count = N;
  Sym6<T> stress = Sym6<T>::Zero();         ///< sigma [Pa]
  Sym6<T> plastic_strain = Sym6<T>::Zero(); ///< accumulated viscoplastic strain eps_vp [-]
  T equivalent_plastic_strain = T(0);       ///< int sqrt(2/3 d eps_vp : d eps_vp) [-]
  /// q, as the yield surface defines them (concepts/material.hpp, HardeningSurface)
  [[no_unique_address]] std::conditional_t<N == 0, detail::NoInternalVariables, InternalVariables<T, N>> internal =
      make_internal();

private:
  static auto make_internal() noexcept {
    if constexpr (N == 0) return detail::NoInternalVariables{};
    else return InternalVariables<T, N>::Zero().eval();
  }
};

/// The work an update took, one counter per kind of work (0 where it does not apply).
struct UpdateWork {
  int active_sets = 0;       ///< active sets of the principal return tried (ImplicitReturn)
  int newton_iterations = 0; ///< Newton iterations: the smooth return's, the overstress equation's and
                             ///< a hardening surface's on its internal variables
  int substeps = 0;          ///< forward-Euler sub-steps taken (ExplicitEuler)
  friend bool operator==(const UpdateWork&, const UpdateWork&) = default;
};

template <class T, int N = 0> struct UpdateResult {
  MaterialState<T, N> state;
  Status status = Status::ok;
  UpdateWork work{};    ///< what the update took (active sets, Newton iterations, sub-steps)
  T dissipation = 0;    ///< sigma : d eps_vp over the step [J/m^3]
  bool plastic = false; ///< viscoplastic flow happened in the step
};

template <class T, int N = 0> struct UpdateResultWithTangent : UpdateResult<T, N> {
  Mat6<T> tangent = Mat6<T>::Zero(); ///< d sigma_{n+1} / d (strain increment) [Pa]
};

namespace detail {
/// Every input finite and dt >= 0. x - x is exactly 0 for finite x and NaN for Inf or NaN, and a
/// NaN survives the sum: one branch-free reduction instead of four allFinite scans.
/// Inlined: every update starts with it, and out of line it costs a call and the spills around it.
template <class T, int N>
[[gnu::always_inline]] inline bool finite_input(const MaterialState<T, N>& s, const Sym6<T>& de, T dt) noexcept {
  const Sym6<T> z = (s.stress - s.stress) + (s.plastic_strain - s.plastic_strain) + (de - de);
  T e = s.equivalent_plastic_strain;
  if constexpr (N > 0) e += s.internal.sum();
  return z.sum() + (e - e) + (dt - dt) == T(0) && dt >= T(0);
}
} // namespace detail

} // namespace icefrac
