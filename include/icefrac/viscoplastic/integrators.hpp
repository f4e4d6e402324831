#pragma once
// Time integrators of seed 000 eq 1-3 (elastic rate law + Perzyna flow) over one strain increment:
//   ImplicitReturn: backward Euler, elastic predictor then the principal-space return of
//                   principal_return.hpp (closed form for sharp planes and Phi = F, Newton for
//                   the rounded surface), with the consistent (algorithmic) 6x6 tangent.
//                   With RateIndependent<Y> it is the classical return mapping.
//   ExplicitEuler:  forward Euler in a chosen number of sub-steps. Beyond its stability limit,
//                   dt_sub > 1/(gamma Phi'(F) n:D:g) (ExplicitEuler::critical_step;
//                   docs/derivations.md, "Forward Euler's critical step": between 1 and
//                   2 times that limit it fails silently, past 2 it diverges), it sub-steps
//                   further (Status::substepped) up to max_substeps, else refuses the step
//                   (Status::unstable_step, input state returned).
#include "icefrac/concepts/material.hpp"
#include "icefrac/concepts/state.hpp"
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/viscoplastic/mohr_coulomb_return.hpp"

#include <cmath>
#include <limits>

namespace icefrac {

namespace detail {

/// The tangent of an isotropic map sigma(sigma_tr) that keeps the trial eigenvectors:
/// C = sum_ab (Q D)_ab N_a (x) N_b + sum_{a<b} 2G (sigma_a - sigma_b)/(tr_a - tr_b) M_ab (x) M_ab,
/// the ratio replaced by its limit (Q_aa - Q_ab + Q_bb - Q_ba)/2 for (nearly) equal trial values.
template <class T>
Mat6<T> spectral_tangent(const Vec3<T>& sig, const Vec3<T>& tr, const Mat3<T>& dirs, const Mat3<T>& Q, const Mat3<T>& De,
                         T G) noexcept {
  // C = P Cp P^T with P = [N_1 N_2 N_3 M_12 M_13 M_23] (the Mandel rotation to the principal
  // frame) and Cp = diag(Q D, 2G r_12, 2G r_13, 2G r_23): one 6x6 product instead of nine
  // 6x6 dyads, since the tangent is block diagonal in principal space.
  Mat6<T> P;
  for (int a = 0; a < 3; ++a) P.col(a) = mandel_dyad<T>(dirs.col(a));
  const Mat3<T> QD = Q * De;
  const T scale = tr.cwiseAbs().maxCoeff();
  const T tie = std::sqrt(std::numeric_limits<T>::epsilon()) * scale;
  Mat6<T> W;
  W.template leftCols<3>() = P.template leftCols<3>() * QD;
  int col = 3;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b, ++col) {
      const T gap = tr[a] - tr[b];
      const T ratio = std::abs(gap) > tie ? (sig[a] - sig[b]) / gap : (Q(a, a) - Q(a, b) + Q(b, b) - Q(b, a)) / T(2);
      P.col(col) = mandel_shear<T>(dirs.col(a), dirs.col(b));
      W.col(col) = (T(2) * G * ratio) * P.col(col);
    }
  return W * P.transpose();
}

} // namespace detail

/// Backward Euler with the principal-space return; the consistent tangent on request. The
/// constraint makes the requirement part of Integrator<ImplicitReturn, E, N>, so Material refuses
/// a surface without a principal form where it is named.
struct ImplicitReturn {
  template <class Elastic, class Inelastic, class T>
    requires PrincipalYieldSurface<typename Inelastic::yield_type>
  UpdateResult<T> integrate(const Elastic& el, const Inelastic& inel, const MaterialState<T>& s, const Sym6<T>& de, T dt,
                            Mat6<T>* tangent) const noexcept {
    using Y = typename Inelastic::yield_type;
    using traits = yield_traits<Y>;
    UpdateResult<T> r;
    r.state = s;
    if (!detail::finite_input(s, de, dt)) {
      r.status = Status::non_finite_input;
      return r;
    }
    const Y& y = inel.yield();
    const Sym6<T> trial = s.stress + el.stress_increment(de);
    const T eta = inel.eta(dt);
    auto elastic = [&]() {
      r.state.stress = trial;
      if (tangent) *tangent = el.stiffness();
      return r;
    };
    if (!(eta < std::numeric_limits<T>::infinity()) || traits::upper_bound(y, trial) <= T(0)) return elastic();
    const auto pr = principal(trial);
    if (traits::max_over_parts(y, pr.values) <= T(0)) return elastic();

    const T K = el.bulk(), G = el.shear();
    const Mat3<T> De = detail::principal_stiffness(K, G);
    auto ret = detail::implicit_principal_return(y, inel, pr.values, De, eta, tangent != nullptr);
    r.work = ret.work;
    if (ret.status == Status::ok && ret.active == 0u) return elastic(); // on the surface to rounding
    if (ret.status == Status::not_converged) {
      r.status = Status::not_converged; // input state returned
      return r;
    }
    if (ret.status == Status::degenerate) {
      r.status = Status::degenerate;
      if constexpr (!Y::has_smooth_part) {
        // no consistent active set (psi = 0 beyond the apex): the hydrostatic point below the apex
        const T p = std::min(pr.values.mean(), traits::apex_mean_stress(y));
        ret.stress.setConstant(p);
        ret.Q.setZero();
      } // (the smooth return already set its fallback: the deviator removed)
    }
    const Sym6<T> sig = from_principal<T>(ret.stress, pr.directions);
    if (!sig.allFinite()) {
      r.status = Status::not_converged;
      return r;
    }
    const Sym6<T> dep = el.strain_rate(trial - sig); // D^-1 (sigma_tr - sigma)
    r.state.stress = sig;
    r.state.plastic_strain += dep;
    r.state.equivalent_plastic_strain += std::sqrt(T(2) / T(3) * dep.squaredNorm());
    r.dissipation = sig.dot(dep);
    r.plastic = true;
    if (tangent) *tangent = detail::spectral_tangent(ret.stress, pr.values, pr.directions, ret.Q, De, G);
    return r;
  }
};

/// Forward Euler in `substeps` equal sub-steps, refined automatically past the stability limit.
struct ExplicitEuler {
  int substeps = 1;          ///< sub-steps per update, >= 1
  int max_substeps = 100000; ///< refinement limit; beyond it the step is refused

  /// The largest stable sub-step at a stress [s]: 1/(gamma Phi'(F) n:D:g), with n = dF/dsigma and
  /// g = dG/dsigma there (docs/derivations.md, "Forward Euler's critical step"); +inf where the
  /// point does not flow (F <= 0, gamma = 0). A sub-step beyond it is refined or refused.
  template <class Elastic, class Inelastic, class T>
  static T critical_step(const Elastic& el, const Inelastic& inel, const Sym6<T>& stress) noexcept {
    static_assert(ViscoplasticLaw<Inelastic>, "critical_step: Inelastic must model ViscoplasticLaw");
    const auto& y = inel.yield();
    const auto vg = y.value_gradient(stress);
    if (!(vg.value > T(0))) return std::numeric_limits<T>::infinity();
    const Sym6<T> g = yield_traits<typename Inelastic::yield_type>::potential_gradient(y, stress);
    const T stiff = inel.fluidity() * inel.overstress_derivative(vg.value) * vg.gradient.dot(el.stress_increment(g));
    return stiff > T(0) ? T(1) / stiff : std::numeric_limits<T>::infinity();
  }

  /// Perzyna flow (a ViscoplasticLaw) only: the rate-independent limit has no rate to integrate.
  template <class Elastic, class Inelastic, class T>
    requires ViscoplasticLaw<Inelastic>
  UpdateResult<T> integrate(const Elastic& el, const Inelastic& inel, const MaterialState<T>& s, const Sym6<T>& de, T dt,
                            Mat6<T>* tangent) const noexcept {
    using traits = yield_traits<typename Inelastic::yield_type>;
    UpdateResult<T> r;
    r.state = s;
    if (!detail::finite_input(s, de, dt)) {
      r.status = Status::non_finite_input;
      return r;
    }
    if (tangent) *tangent = el.stiffness(); // explicit: the elastic tangent
    const auto& y = inel.yield();
    const T gamma = inel.fluidity();
    if (!(gamma * dt > T(0))) {
      r.state.stress += el.stress_increment(de);
      return r;
    }
    int n = std::max(substeps, 1);
    for (int attempt = 0; attempt < 8; ++attempt) {
      const T h = dt / T(n);
      const Sym6<T> dsig_e = el.stress_increment(de) / T(n);
      MaterialState<T> st = s;
      T dissipation = 0;
      bool plastic = false;
      T worst = 0; // largest h gamma Phi'(F) n:D:g seen
      for (int k = 0; k < n; ++k) {
        const auto vg = y.value_gradient(st.stress);
        Sym6<T> dep = Sym6<T>::Zero();
        if (vg.value > T(0)) {
          const Sym6<T> g = traits::potential_gradient(y, st.stress);
          const T stiff = gamma * inel.overstress_derivative(vg.value) * vg.gradient.dot(el.stress_increment(g));
          worst = std::max(worst, h * stiff);
          if (h * stiff > T(1)) break;
          dep = (h * inel.rate(vg.value)) * g;
          plastic = true;
        }
        st.stress += dsig_e - el.stress_increment(dep);
        st.plastic_strain += dep;
        st.equivalent_plastic_strain += std::sqrt(T(2) / T(3) * dep.squaredNorm());
        dissipation += st.stress.dot(dep);
      }
      if (!(worst > T(1))) {
        if (!st.stress.allFinite()) break;
        r.state = st;
        r.dissipation = dissipation;
        r.plastic = plastic;
        r.work.substeps = n;
        r.status = n > std::max(substeps, 1) ? Status::substepped : Status::ok;
        return r;
      }
      // refine so that the worst sub-step is at the limit, with a margin
      const T want = std::ceil(T(n) * worst * T(1.25));
      if (!(want <= T(max_substeps))) break;
      n = std::max(2 * n, int(want));
      if (n > max_substeps) n = max_substeps;
    }
    r.state = s;
    r.status = Status::unstable_step;
    return r;
  }
};

} // namespace icefrac
