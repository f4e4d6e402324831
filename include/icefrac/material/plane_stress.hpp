#pragma once
// Plane stress around any 3D material point update: the adapter finds the out-of-plane strain
// increment that makes sigma_zz zero after the step, by Newton's method on
//   r(d eps_zz) = sigma_zz(state, d eps with its zz entry = d eps_zz, dt) = 0,
// with slope d sigma_zz / d eps_zz, the (zz, zz) entry of the material's own tangent (the
// consistent tangent of an implicit return, so Newton converges quadratically; one step for
// an elastic law). A floe loaded in its own plane is in plane stress (seed 000's floe,
// docs/conventions.md "2D"); plane strain needs no adapter (call the material with d eps_zz = 0).
//
// Out-of-plane shears: the increment's yz and zx entries are passed to the material as given
// (zero for a membrane). For a material symmetric under z -> -z (isotropic elasticity,
// Mohr-Coulomb, Rankine) zero yz, zx strains and stresses stay zero, so sigma_zz = 0 is the only
// condition to solve.
//
// The returned tangent is the plane-stress (statically condensed) one,
//   C_ps = C - C e_zz (x) e_zz C / C_zzzz, with its zz row and column zero,
// which for isotropic elasticity gives E/(1 - nu^2) and nu E/(1 - nu^2) in the x-y block.
// Failure (NaN input, a tangent whose C_zzzz is not positive, no convergence in
// max_iterations, a condensed tangent that overflows: out_of_range): the input state back and a
// Status that says why.
#include "icefrac/concepts/state.hpp"
#include "icefrac/concepts/tangent_material.hpp"
#include "icefrac/core/error.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace icefrac {

template <class T, int N = 0> struct PlaneStressResult : UpdateResultWithTangent<T, N> {
  T strain_zz = T(0);  ///< the out-of-plane strain increment found [-]
  int newton = 0;      ///< material updates the solve took (>= 1)
};

template <TangentMaterial M> class PlaneStress {
public:
  using scalar_type = typename M::scalar_type;
  using T = scalar_type;
  using State = typename M::State;
  static constexpr int internal_count = State::internal_count;
  using Result = PlaneStressResult<T, internal_count>;

  /// max_iterations >= 1 material updates per step; tolerance [-] in (0, 1): |sigma_zz| <=
  /// tolerance * (the largest stress component, before or after the step) counts as zero.
  explicit PlaneStress(M material, int max_iterations = 25, T tolerance = T(256) * std::numeric_limits<T>::epsilon())
      : material_(material), max_iterations_(max_iterations), tolerance_(tolerance) {
    check::require(max_iterations >= 1, "max_iterations", T(max_iterations), "[1, inf)");
    check::open("tolerance", tolerance, T(0), T(1), "(0, 1)");
  }

  /// One plane-stress step: `strain_increment`'s zz entry is ignored (it is the unknown);
  /// dt [s] >= 0. The input state should itself have sigma_zz = 0.
  Result update(const State& s, const Sym6<T>& strain_increment, T dt) const noexcept {
    Result out;
    out.state = s;
    if (!detail::finite_input(s, strain_increment, dt)) {
      out.status = Status::non_finite_input;
      return out;
    }
    Sym6<T> de = strain_increment;
    de[2] = T(0);
    const T scale0 = s.stress.cwiseAbs().maxCoeff();
    UpdateWork total{};
    for (int k = 0; k < max_iterations_; ++k) {
      const UpdateResultWithTangent<T, internal_count> r = material_.update_with_tangent(s, de, dt);
      total.active_sets += r.work.active_sets;
      total.newton_iterations += r.work.newton_iterations;
      total.substeps += r.work.substeps;
      if (!succeeded(r.status)) {
        out.status = r.status;
        out.newton = k + 1;
        return out;
      }
      const T residual = r.state.stress[2];
      const T scale = std::max(scale0, r.state.stress.cwiseAbs().maxCoeff());
      const T slope = r.tangent(2, 2);
      if (std::abs(residual) <= tolerance_ * scale) { // sigma_zz = 0 to rounding
        const Mat6<T> tangent = condensed(r.tangent);
        if (!tangent.allFinite()) { // C e_zz (x) e_zz C overflowed: a tangent the scalar cannot hold
          out.status = Status::out_of_range;
          out.newton = k + 1;
          return out;
        }
        static_cast<UpdateResultWithTangent<T, internal_count>&>(out) = r;
        out.tangent = tangent;
        out.state.stress[2] = T(0); // the rounding residual, removed
        out.strain_zz = de[2];
        out.newton = k + 1;
        out.work = total; // summed over the material updates
        return out;
      }
      if (!(slope > T(0)) || !std::isfinite(slope)) break; // no descent direction
      de[2] -= residual / slope;
    }
    out.status = Status::not_converged;
    out.newton = max_iterations_;
    return out;
  }

  /// C - C e_zz (x) e_zz C / C_zzzz with zz row and column zeroed [Pa].
  static Mat6<T> condensed(const Mat6<T>& C) noexcept {
    Mat6<T> P = C - C.col(2) * C.row(2) / C(2, 2);
    P.row(2).setZero();
    P.col(2).setZero();
    return P;
  }

  const M& material() const noexcept { return material_; }

private:
  M material_;
  int max_iterations_;
  T tolerance_; ///< [-]
};

} // namespace icefrac
