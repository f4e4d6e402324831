#pragma once
// CohesiveLaw::update_secant for W points that may each have their own law, in SIMD lanes
// (core/lanes.hpp): a scene's bonds taken W at a time, each lane a bond's point with its law's
// constants. Lane by lane the operations of update_secant (and so the tractions and lambda_max
// of update()), in the same order: the same bits. For the power-law mixed mode with XMU = 1 (the
// linear interaction), the only criterion without a root or a power: CohesiveLaneConstants::of
// says whether a law has it.
#include "icefrac/cohesive/cohesive_law.hpp"
#include "icefrac/core/lanes.hpp"

#include <array>
#include <limits>
#include <optional>

namespace icefrac {

/// What the lanes read of one law (CohesiveLaw with PowerLawMixedMode, XMU = 1).
template <class T> struct CohesiveLaneConstants {
  T normal_ratio, shear_ratio, area; ///< T/G_I, S/G_II [1/m], A_TSLC [-]: the inverse lengths
  T normal_strength, shear_strength; ///< T, S [Pa]
  T slope, rise_end;                 ///< t'(0) [-] and the end of the linear rise [-]
  T penalty;                         ///< (1 + STFSF) E_N [Pa/m]

  /// The constants of `law`, or nothing when its criterion is not the linear one.
  template <class Curve>
  static std::optional<CohesiveLaneConstants> of(const CohesiveLaw<T, Curve, PowerLawMixedMode<T>>& law) noexcept {
    if (law.mixed_mode().exponent() != T(1)) return std::nullopt;
    const CohesiveModes<T>& m = law.modes();
    return CohesiveLaneConstants{m.normal_ratio, m.shear_ratio, m.area, m.normal_strength, m.shear_strength,
                                 law.initial_slope(), law.rise_end(), law.compression_stiffness()};
  }
};

/// W lanes' CohesiveLaneConstants, lane l gathered from c(l).
template <class T, int W> struct CohesiveLaneLaw {
  using V = Lanes<T, W>;
  V normal_ratio, shear_ratio, area, normal_strength, shear_strength, slope, rise_end, penalty;

  template <class F> [[gnu::always_inline]] static CohesiveLaneLaw gather(F&& c) noexcept {
    return {V([&](auto l) { return c(int(l)).normal_ratio; }),    V([&](auto l) { return c(int(l)).shear_ratio; }),
            V([&](auto l) { return c(int(l)).area; }),            V([&](auto l) { return c(int(l)).normal_strength; }),
            V([&](auto l) { return c(int(l)).shear_strength; }),  V([&](auto l) { return c(int(l)).slope; }),
            V([&](auto l) { return c(int(l)).rise_end; }),        V([&](auto l) { return c(int(l)).penalty; })};
  }
};

/// update_secant on W lanes of separations (delta_1, delta_2, delta_3) [m] of points that have
/// not failed, whose law's secant at their lambda_max is `secant`. Returns the lanes it did: on
/// the rise or back inside lambda_max, in the unscaled range and finite. For those, `traction`
/// [Pa] and `lambda_max_out` are update()'s; the other lanes' values are to be discarded (the
/// caller runs update() on them).
template <class T, int W>
[[gnu::always_inline]] inline LaneMask<T, W> cohesive_secant_lanes(const CohesiveLaneLaw<T, W>& c, const Lanes<T, W>& lambda_max,
                                                                  const Lanes<T, W>& secant, const std::array<Lanes<T, W>, 3>& separation,
                                                                  std::array<Lanes<T, W>, 3>& traction, Lanes<T, W>& lambda_max_out) noexcept {
  using V = Lanes<T, W>;
  using Law = CohesiveLaw<T, ExponentialTslc<T>, PowerLawMixedMode<T>>; // for its range constants (the same for every curve)
  const V zero(T(0));
  const V& d1 = separation[0];
  const V& d2 = separation[1];
  const V& d3 = separation[2];
  const V dI = scalar_max(d3, zero); // seed 001 eq 10
  const V largest = scalar_max(scalar_max(dI, V(stdx::abs(d1))), V(stdx::abs(d2)));
  const V a2 = dI * dI, b2 = d1 * d1 + d2 * d2;
  const V inv_n2 = V(T(1)) / (a2 + b2);
  const V inv = c.area * (V(a2 * inv_n2) * c.normal_ratio + V(b2 * inv_n2) * c.shear_ratio); // PowerLawMixedMode, XMU = 1
  const V q2 = a2 * inv * inv + b2 * inv * inv;
  const V lambda = stdx::sqrt(q2);
  const V lmax = select(lambda > lambda_max, lambda, lambda_max);
  const auto rising = lmax <= c.rise_end;
  const auto done = (largest >= V(Law::direct_min)) && (largest <= V(Law::direct_max)) && (V(stdx::abs(d3)) <= V(Law::direct_max)) &&
                    (q2 >= V(std::numeric_limits<T>::min())) && (q2 <= V(std::numeric_limits<T>::max())) && (lambda_max >= zero) &&
                    (rising || ((lambda <= lambda_max) && (lambda_max < V(T(1)))));
  const V s = select(rising, c.slope, secant);
  const V kI = c.normal_strength * s * inv, kII = c.shear_strength * s * inv;
  traction[0] = kII * d1;
  traction[1] = kII * d2;
  traction[2] = select(d3 > zero, V(kI * d3), V(c.penalty * d3));
  lambda_max_out = lmax;
  return done;
}

} // namespace icefrac
