#pragma once
// Mohr-Coulomb (the sharp pyramid of yield/mohr_coulomb.hpp) whose cohesion hardens or softens
// with the equivalent plastic strain kappa, its one internal variable:
//   F(sigma, kappa) = (sigma_1 - sigma_3)/2 + (sigma_1 + sigma_3)/2 sin(phi) - c(kappa) cos(phi),
//   kappa_{n+1} = kappa_n + sqrt(2/3 d eps_p : d eps_p),
// the strain-softening Mohr-Coulomb FE codes use for crushing ice. c(kappa) is any HardeningCurve
// (yield/hardening_curve.hpp). Friction and dilation angles stay fixed, so kappa moves the planes
// and does not turn them (the HardeningSurface contract, concepts/material.hpp).
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/yield/hardening_curve.hpp"
#include "icefrac/yield/mohr_coulomb.hpp"

namespace icefrac {

template <class T, HardeningCurve Curve> class SofteningMohrCoulomb {
public:
  using scalar_type = T;
  using frozen_type = MohrCoulomb<T, SharpCorners>;
  using curve_type = Curve;
  static constexpr int internal_count = 1; ///< q[0] = kappa [-]
  using Internal = InternalVariables<T, 1>;

  /// c(kappa) [Pa] a HardeningCurve with c(kappa) >= 0, phi [rad] in [0, pi/2), psi [rad] in [0, phi].
  SofteningMohrCoulomb(Curve cohesion, T phi, T psi) : initial_(cohesion.value(T(0)), phi, psi), cohesion_(cohesion) {}
  SofteningMohrCoulomb(Curve cohesion, T phi) : SofteningMohrCoulomb(cohesion, phi, phi) {}

  /// The pyramid at kappa = q[0].
  frozen_type at(const Internal& q) const noexcept { return initial_.with_cohesion(cohesion_.value(q[0])); }
  /// kappa's backward-Euler increment for a plastic strain increment d.
  InternalEvolution<T, 1> evolve(const Internal&, const Sym6<T>& d) const noexcept {
    return equivalent_plastic_strain_increment(d);
  }
  /// dF/dkappa = -cos(phi) dc/dkappa, the same at every stress.
  Internal value_derivative(const Sym6<T>&, const Internal& q) const noexcept {
    return Internal::Constant(-initial_.cos_phi() * cohesion_.derivative(q[0]));
  }
  /// The three planes of the pyramid move alike: d f_i / dkappa = -cos(phi) dc/dkappa.
  Eigen::Matrix<T, 3, 1> part_derivatives(const Vec3<T>&, const Internal& q) const noexcept {
    return Eigen::Matrix<T, 3, 1>::Constant(-initial_.cos_phi() * cohesion_.derivative(q[0]));
  }

  const Curve& cohesion() const noexcept { return cohesion_; }
  /// The surface at kappa = 0.
  const frozen_type& initial() const noexcept { return initial_; }

private:
  frozen_type initial_;
  Curve cohesion_;
};

} // namespace icefrac
