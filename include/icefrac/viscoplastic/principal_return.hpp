#pragma once
// Backward-Euler return in principal stress space (isotropic elasticity, isotropic surfaces: the
// returned stress shares the trial eigenvectors). The yield surface is F = max_i f_i over a few
// surfaces (the sharp Mohr-Coulomb planes near the sorted sextant, the Rankine planes, or one
// smooth rounded surface); Perzyna backward Euler with F = max is
//   sigma = sigma_tr - sum_{i in S} lambda_i D g_i,  f_i(sigma) = phi for i in S,
//   Phi(phi) = sum_i lambda_i / (gamma dt),          f_j(sigma) <= phi for j not in S,
// over the active set S (seed 000 eq 2-3 integrated implicitly). The rate-independent return
// (1/(gamma dt) = 0) is the same system with phi = 0 (Koiter's rule at edges and the apex).
// Which return solves it:
//   mohr_coulomb_return.hpp  the sharp Mohr-Coulomb pyramid and its cap, by regions (sign tests);
//   plane_return.hpp         any other surface of planes, by the enumeration of active sets;
//   smooth_return.hpp        a smooth part and planes, Newton per active set.
// active_sets.hpp holds what they share, small_solve.hpp their dense solves.
#include "icefrac/viscoplastic/active_sets.hpp"
#include "icefrac/viscoplastic/mohr_coulomb_return.hpp"
#include "icefrac/viscoplastic/plane_return.hpp"
#include "icefrac/viscoplastic/smooth_return.hpp"

namespace icefrac::detail {

/// The principal return of ImplicitReturn; `sens`, if given, receives d sigma_p / dq;
/// `smooth_trial`, if given, is the smooth part's value at the trial (return_to_smooth).
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> principal_return(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                    bool want_Q, Sens* sens = nullptr, const T* smooth_trial = nullptr) noexcept {
  if constexpr (Y::has_smooth_part)
    return return_to_smooth(y, inel, trial, De, eta, want_Q, sens, smooth_trial);
  else if constexpr (has_mohr_coulomb_regions<Y>)
    return return_to_mohr_coulomb(y, inel, trial, De, eta, want_Q, sens);
  else
    return return_to_planes(y, inel, trial, De, eta, want_Q, sens);
}

} // namespace icefrac::detail
