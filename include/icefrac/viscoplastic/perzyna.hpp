#pragma once
// Perzyna viscoplasticity, seed 000 eq 2-3: eps_vp_dot = gamma <Phi(F)> dG/dsigma, with the
// Macaulay bracket <Phi> = Phi for F >= 0 and 0 otherwise, and flow-function policies:
//   LinearOverstress:   Phi = F (the choice of seed 000),
//   NormalizedPowerLaw: Phi = F0 (F/F0)^N.
// For a sharp (multi-plane) F = max_i f_i, dG/dsigma is taken in the subdifferential at edges;
// the implicit integrator finds the element backward Euler selects (see integrators.hpp).
// RateIndependent<Y> is the limit gamma dt -> infinity (the classical return mapping).
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/range.hpp"

#include <cmath>
#include <limits>

namespace icefrac {

/// Phi = F (seed 000: "we have assumed that Phi = F").
template <class T> struct LinearOverstress {
  using scalar_type = T;
  T operator()(T F) const noexcept { return F; }
  T derivative(T) const noexcept { return T(1); }
};

/// Phi = F0 (F/F0)^N: F0 [Pa] > 0 reference overstress, N [-] >= 1 rate exponent.
template <class T> class NormalizedPowerLaw {
public:
  using scalar_type = T;
  NormalizedPowerLaw(T F0, T N) : F0_(F0), N_(N) {
    range::strength("F0", F0);
    check::closed("N", N, T(1), T(100), "[1, 100]"); // (F/F0)^N: beyond 100 a factor 2 is 1e30
  }
  T operator()(T F) const noexcept { return F > T(0) ? F0_ * std::pow(F / F0_, N_) : T(0); }
  T derivative(T F) const noexcept { return F > T(0) ? N_ * std::pow(F / F0_, N_ - T(1)) : (N_ == T(1) ? T(1) : T(0)); }
  T reference_overstress() const noexcept { return F0_; } ///< F0 [Pa]
  T exponent() const noexcept { return N_; }              ///< N [-]

private:
  T F0_, N_;
};

/// A fluidity printed in 1/(MPa s) as icefrac's 1/(Pa s): gamma [1/(Pa s)] = g [1/(MPa s)] / 1e6
/// (1e-3 1/(MPa s) is 1e-9 1/(Pa s)).
template <class T> constexpr T fluidity_from_per_MPa_s(T g) noexcept { return g * T(1e-6); }

/// seed 000 eq 2-3 with yield surface Y (also the flow potential through Y::potential_*).
template <class Y, class Flow = LinearOverstress<typename Y::scalar_type>> class Perzyna {
public:
  using scalar_type = typename Y::scalar_type;
  using T = scalar_type;
  using yield_type = Y;
  using flow_type = Flow;
  static constexpr bool rate_independent = false;
  static_assert(AnyYieldSurface<Y>, "Perzyna: Y must model YieldSurface or HardeningSurface");
  static_assert(FlowFunction<Flow>, "Perzyna: Flow must model FlowFunction");

  /// gamma [1/(Pa s)] fluidity >= 0 (0: no viscoplastic flow at all). SI like every icefrac
  /// parameter; tables that print gamma in 1/(MPa s) convert with fluidity_from_per_MPa_s().
  Perzyna(Y yield, T gamma, Flow flow = {}) : yield_(yield), flow_(flow), gamma_(gamma) {
    // no upper bound: gamma dt -> inf is the rate-independent limit, which the implicit
    // integrator reaches (tests/material "extremes matrix" drives gamma = 1e20 on purpose)
    check::non_negative("gamma", gamma, "[0, inf) 1/(Pa s)");
  }

  const Y& yield() const noexcept { return yield_; }
  const Flow& flow_function() const noexcept { return flow_; }
  T fluidity() const noexcept { return gamma_; } ///< gamma [1/(Pa s)]

  /// gamma <Phi(F)> [1/s], seed 000 eq 2-3.
  T rate(T F) const noexcept { return F > T(0) ? gamma_ * flow_(F) : T(0); }
  /// 1/(gamma dt) [Pa]: +inf when gamma dt = 0 (elastic step), 0 when it overflows.
  T eta(T dt) const noexcept {
    const T gdt = gamma_ * dt;
    return gdt > T(0) ? T(1) / gdt : std::numeric_limits<T>::infinity();
  }
  T overstress(T F) const noexcept { return flow_(F); }
  T overstress_derivative(T F) const noexcept { return flow_.derivative(F); }

private:
  Y yield_;
  Flow flow_;
  T gamma_; ///< [1/(Pa s)]
};

/// The rate-independent limit gamma dt -> infinity: stresses stay on or inside Y.
template <class Y> class RateIndependent {
public:
  using scalar_type = typename Y::scalar_type;
  using T = scalar_type;
  using yield_type = Y;
  static constexpr bool rate_independent = true;
  static_assert(AnyYieldSurface<Y>, "RateIndependent: Y must model YieldSurface or HardeningSurface");

  explicit RateIndependent(Y yield) : yield_(yield) {}
  const Y& yield() const noexcept { return yield_; }
  T eta(T) const noexcept { return T(0); }
  T overstress(T F) const noexcept { return F; }
  T overstress_derivative(T) const noexcept { return T(1); }

private:
  Y yield_;
};

} // namespace icefrac
