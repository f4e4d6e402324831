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
#include "icefrac/viscoplastic/principal_return.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

namespace icefrac {

namespace detail {

/// The tangent of an isotropic map sigma(sigma_tr) that keeps the trial eigenvectors:
/// C = sum_ab (Q D)_ab N_a (x) N_b + sum_{a<b} 2G (sigma_a - sigma_b)/(tr_a - tr_b) M_ab (x) M_ab,
/// the ratio replaced by its limit (Q_aa - Q_ab + Q_bb - Q_ba)/2 for (nearly) equal trial values.
/// Written into C, which the product fills directly (no 6x6 temporary and copy).
template <class T>
void spectral_tangent(const Vec3<T>& sig, const Vec3<T>& tr, const Mat3<T>& dirs, const Mat3<T>& Q, const Mat3<T>& De, T G,
                      Mat6<T>& C) noexcept {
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
      const T f = T(2) * G * ratio;
      mandel_shear_entries(Vec3<T>(dirs.col(a)), Vec3<T>(dirs.col(b)), [&](int i, T v) {
        P(i, col) = v;
        W(i, col) = f * v;
      });
    }
  C.noalias() = W * P.transpose();
}

/// The return in principal space at the trial's eigenvectors: the principal stresses, Q (the
/// whole d sigma_p / d sigma_tr_p, hardening included) and, for a hardening surface, q_{n+1}.
template <class T, int N> struct FrozenReturn {
  Vec3<T> stress = Vec3<T>::Zero();
  Mat3<T> Q = Mat3<T>::Identity();
  [[no_unique_address]] std::conditional_t<N == 0, NoInternalVariables, InternalVariables<T, N>> internal{};
  UpdateWork work{};
  unsigned active = 0;
  Status status = Status::ok;
};

/// principal_return at a surface without internal variables, with its documented fallback: where
/// no active set of the planes is consistent (psi = 0 beyond the apex), the hydrostatic point below
/// the apex (Status::degenerate). The smooth return sets its own fallback. The principal return
/// itself, not a FrozenReturn: without internal variables that would be a copy of it.
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> frozen_return(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                 bool want_Q, Sens* sens = nullptr, const T* smooth_trial = nullptr) noexcept {
  auto ret = principal_return(y, inel, trial, De, eta, want_Q, sens, smooth_trial);
  if (ret.status == Status::degenerate) {
    if constexpr (!Y::has_smooth_part) {
      const T p = std::min(trial.mean(), yield_traits<Y>::apex_mean_stress(y));
      ret.stress.setConstant(p);
      ret.Q.setZero();
      if constexpr (!std::is_same_v<Sens, NoSensitivity>) sens->stress_by_internal.setZero();
    }
  }
  return ret;
}

/// Backward Euler on the internal variables: q_{n+1} solves R(q) = q - q_n - evolve(q, d eps_p(q)) = 0,
/// d eps_p(q) = D^-1 (sigma_tr - sigma(q)) from the return at fixed q. Newton, with
/// dR/dq = I - d evolve/dq + (d evolve/d eps_p) D^-1 (d sigma/dq), the last factor from the
/// return's sensitivity (StressSensitivity, active_sets.hpp). The tangent adds the path through q:
/// d sigma/d sigma_tr = Q + (d sigma/dq) (dR/dq)^-1 (d evolve/d eps_p) D^-1 (I - Q).
template <class H, class Inelastic, class T, int N>
FrozenReturn<T, N> hardening_return(const H& h, const Inelastic& inel, const InternalVariables<T, N>& q_n,
                                    const Principal<T>& pr, const Mat3<T>& De, T eta, bool want_Q, int max_iterations) noexcept {
  using Vq = InternalVariables<T, N>;
  using Mq = Eigen::Matrix<T, N, N>;
  const Mat3<T> Dinv = De.inverse(); // isotropic: (K, G) never singular after validation
  Eigen::Matrix<T, 6, 3> dyad; // d (Mandel tensor) / d (principal value a) = n_a (x) n_a
  for (int a = 0; a < 3; ++a) dyad.col(a) = mandel_dyad<T>(pr.directions.col(a));
  Vq q = q_n;
  auto parts = [&](const Vec3<T>& p) { return h.part_derivatives(p, q); };
  StressSensitivity<T, N, decltype(parts)> sens{parts};
  FrozenReturn<T, N> out;
  const T strain_scale = (Dinv * pr.values).cwiseAbs().maxCoeff();
  T lo = -std::numeric_limits<T>::infinity(), hi = std::numeric_limits<T>::infinity(); // N = 1: R(lo) < 0 < R(hi)
  for (int it = 0; it < max_iterations; ++it) {
    const auto ret = frozen_return(h.at(q), inel, pr.values, De, eta, want_Q, &sens);
    out.work.active_sets += ret.work.active_sets;
    out.work.newton_iterations += ret.work.newton_iterations + 1;
    if (ret.status == Status::not_converged) break;
    if (ret.status == Status::ok && ret.active == 0u && it == 0) {
      out.active = 0u; // on the surface at q_n to rounding: no flow
      return out;
    }
    const Vec3<T> dep_p = Dinv * (pr.values - ret.stress);
    const auto ev = h.evolve(q, from_principal<T>(dep_p, pr.directions));
    const Vq R = q - q_n - ev.increment;
    const Eigen::Matrix<T, N, 3> B = ev.by_strain * dyad * Dinv; // d increment / d (sigma_tr_p - sigma_p)
    const Mq J = Mq::Identity() - ev.by_internal + B * sens.stress_by_internal;
    const T noise = T(64) * std::numeric_limits<T>::epsilon() *
                    (q.cwiseAbs().maxCoeff() + ev.increment.cwiseAbs().maxCoeff() +
                     ev.by_strain.cwiseAbs().maxCoeff() * strain_scale);
    if (R.cwiseAbs().maxCoeff() <= noise) {
      out.stress = ret.stress;
      out.internal = q;
      out.active = ret.active == 0u ? 1u : ret.active;
      out.status = ret.status;
      out.Q = ret.Q;
      if (want_Q) {
        const Eigen::Matrix<T, N, 3> dq = J.partialPivLu().solve(B * (Mat3<T>::Identity() - ret.Q));
        out.Q += sens.stress_by_internal * dq;
      }
      return out;
    }
    Vq step;
    if constexpr (N == 1) {
      if (!(J(0, 0) > T(0))) break; // softening steeper than the elastic unloading: no unique q_{n+1}
      // R is increasing in q: keep the root bracketed, and bisect where Newton leaves the bracket
      // (a kink of a piecewise curve between the iterate and the root)
      (R[0] < T(0) ? lo : hi) = q[0];
      step[0] = R[0] / J(0, 0);
      const T next = q[0] - step[0];
      if (!(next > lo && next < hi) && hi < std::numeric_limits<T>::infinity()) step[0] = q[0] - (lo + hi) / T(2);
    } else {
      step = J.partialPivLu().solve(R);
    }
    if (!(step.cwiseAbs().maxCoeff() < std::numeric_limits<T>::infinity())) break;
    q -= step;
  }
  out.status = Status::not_converged;
  return out;
}

} // namespace detail

/// Backward Euler with the principal-space return; the consistent tangent on request. The
/// constraint makes the requirement part of Integrator<ImplicitReturn, E, N>, so Material refuses
/// a surface without a principal form where it is named. A hardening surface adds an outer Newton
/// on its internal variables q around the return at fixed q (hardening_return below).
struct ImplicitReturn {
  int max_internal_iterations = 30; ///< Newton iterations on q (hardening surfaces only)

  template <class Elastic, class Inelastic, class T, int N>
    requires PrincipalYieldSurface<typename Inelastic::yield_type> ||
             PrincipalHardeningSurface<typename Inelastic::yield_type>
  UpdateResult<T, N> integrate(const Elastic& el, const Inelastic& inel, const MaterialState<T, N>& s, const Sym6<T>& de,
                               T dt, Mat6<T>* tangent) const noexcept {
    // a step each with and without the tangent: the one without keeps none of the tangent's
    // values alive and tests no pointer on its way (sharp update 8 % faster)
    if (tangent) return step<true>(el, inel, s, de, dt, tangent);
    return step<false>(el, inel, s, de, dt, static_cast<Mat6<T>*>(nullptr));
  }

private:
  template <bool with_tangent, class Elastic, class Inelastic, class T, int N>
  UpdateResult<T, N> step(const Elastic& el, const Inelastic& inel, const MaterialState<T, N>& s, const Sym6<T>& de, T dt,
                          Mat6<T>* tangent_out) const noexcept {
    Mat6<T>* const tangent = with_tangent ? tangent_out : nullptr;
    using H = typename Inelastic::yield_type;
    using Y = typename hardening_traits<H>::frozen_type;
    using traits = yield_traits<Y>;
    static_assert(N == hardening_traits<H>::internal_count, "ImplicitReturn: the state's internal variables are the surface's");
    UpdateResult<T, N> r;
    r.state = s;
    if (!detail::finite_input(s, de, dt)) {
      r.status = Status::non_finite_input;
      return r;
    }
    const Sym6<T> trial = s.stress + el.stress_increment(de);
    const T eta = inel.eta(dt);
    auto elastic = [&]() { // sets r only: every exit returns the one r, constructed in place
      r.state.stress = trial;
      if (tangent) *tangent = el.stiffness();
    };
    const auto& y = surface_at(inel.yield(), s.internal); // the surface at q_n decides the elastic step
    if (!(eta < std::numeric_limits<T>::infinity()) || traits::upper_bound(y, trial) <= T(0)) {
      elastic();
      return r;
    }
    const auto pr = principal(trial);
    T smooth_trial = T(0); // the smooth part's value at the trial: the return's too, not evaluated again
    if (traits::max_over_parts(y, pr.values, Y::has_smooth_part ? &smooth_trial : nullptr) <= T(0)) {
      elastic();
      return r;
    }

    const T K = el.bulk(), G = el.shear();
    const Mat3<T> De = detail::principal_stiffness(K, G);
    const auto ret = [&] { // constructed in place, not assigned over a default (a FrozenReturn for N > 0)
      if constexpr (N == 0)
        return detail::frozen_return(y, inel, pr.values, De, eta, tangent != nullptr,
                                     static_cast<detail::NoSensitivity*>(nullptr), Y::has_smooth_part ? &smooth_trial : nullptr);
      else return detail::hardening_return(inel.yield(), inel, s.internal, pr, De, eta, tangent != nullptr, max_internal_iterations);
    }();
    r.work = ret.work;
    if (ret.status == Status::ok && ret.active == 0u) { // on the surface to rounding
      elastic();
      return r;
    }
    if (ret.status == Status::not_converged) {
      r.status = Status::not_converged; // input state returned
      return r;
    }
    r.status = ret.status; // ok or degenerate
    const Sym6<T> sig = from_principal<T>(ret.stress, pr.directions);
    if (!((sig - sig).sum() == T(0))) { // x - x is NaN for NaN or Inf: one branch, not six
      r.status = Status::not_converged;
      return r;
    }
    const Sym6<T> dep = el.strain_rate(trial - sig); // D^-1 (sigma_tr - sigma)
    r.state.stress = sig;
    r.state.plastic_strain += dep;
    r.state.equivalent_plastic_strain += std::sqrt(T(2) / T(3) * dep.squaredNorm());
    if constexpr (N > 0) r.state.internal = ret.internal;
    r.dissipation = sig.dot(dep);
    r.plastic = true;
    if (tangent) detail::spectral_tangent(ret.stress, pr.values, pr.directions, ret.Q, De, G, *tangent);
    return r;
  }
};

/// Forward Euler in `substeps` equal sub-steps, refined automatically past the stability limit.
struct ExplicitEuler {
  int substeps = 1;          ///< sub-steps per update, >= 1
  int max_substeps = 100000; ///< refinement limit; beyond it the step is refused

  /// The largest stable sub-step at a stress [s]: 1/(gamma Phi'(F) (n:D:g + h)), with n = dF/dsigma
  /// and g = dG/dsigma there (docs/derivations.md, "Forward Euler's critical step") and h the
  /// hardening modulus -dF/dq . d evolve/d eps_p . g of a hardening surface at q; +inf where the
  /// point does not flow (F <= 0, gamma = 0). A sub-step beyond it is refined or refused.
  template <class Elastic, class Inelastic, class T, class Q = detail::NoInternalVariables>
  static T critical_step(const Elastic& el, const Inelastic& inel, const Sym6<T>& stress, const Q& q = {}) noexcept {
    static_assert(ViscoplasticLaw<Inelastic>, "critical_step: Inelastic must model ViscoplasticLaw");
    const auto& y = surface_at(inel.yield(), q);
    const auto vg = y.value_gradient(stress);
    if (!(vg.value > T(0))) return std::numeric_limits<T>::infinity();
    const Sym6<T> g = yield_traits<std::decay_t<decltype(y)>>::potential_gradient(y, stress);
    const T stiff = inel.fluidity() * inel.overstress_derivative(vg.value) *
                    (vg.gradient.dot(el.stress_increment(g)) + hardening_modulus(inel.yield(), q, stress, g));
    return stiff > T(0) ? T(1) / stiff : std::numeric_limits<T>::infinity();
  }

  /// Perzyna flow (a ViscoplasticLaw) only: the rate-independent limit has no rate to integrate.
  template <class Elastic, class Inelastic, class T, int N>
    requires ViscoplasticLaw<Inelastic>
  UpdateResult<T, N> integrate(const Elastic& el, const Inelastic& inel, const MaterialState<T, N>& s, const Sym6<T>& de,
                               T dt, Mat6<T>* tangent) const noexcept {
    static_assert(N == hardening_traits<typename Inelastic::yield_type>::internal_count,
                  "ExplicitEuler: the state's internal variables are the surface's");
    UpdateResult<T, N> r;
    r.state = s;
    if (!detail::finite_input(s, de, dt)) {
      r.status = Status::non_finite_input;
      return r;
    }
    if (tangent) *tangent = el.stiffness(); // explicit: the elastic tangent
    const T gamma = inel.fluidity();
    if (!(gamma * dt > T(0))) {
      r.state.stress += el.stress_increment(de);
      return r;
    }
    int n = std::max(substeps, 1);
    for (int attempt = 0; attempt < 8; ++attempt) {
      const T h = dt / T(n);
      const Sym6<T> dsig_e = el.stress_increment(de) / T(n);
      MaterialState<T, N> st = s;
      T dissipation = 0;
      bool plastic = false;
      T worst = 0; // largest h gamma Phi'(F) (n:D:g + hardening) seen
      for (int k = 0; k < n; ++k) {
        const auto& y = surface_at(inel.yield(), st.internal); // the surface at the sub-step's q
        const auto vg = y.value_gradient(st.stress);
        Sym6<T> dep = Sym6<T>::Zero();
        const bool flows = vg.value > T(0);
        if (flows) {
          const Sym6<T> g = yield_traits<std::decay_t<decltype(y)>>::potential_gradient(y, st.stress);
          const T stiff = gamma * inel.overstress_derivative(vg.value) *
                          (vg.gradient.dot(el.stress_increment(g)) + hardening_modulus(inel.yield(), st.internal, st.stress, g));
          worst = std::max(worst, h * stiff);
          if (h * stiff > T(1)) break;
          dep = (h * inel.rate(vg.value)) * g;
          plastic = true;
        }
        st.stress += dsig_e - el.stress_increment(dep);
        st.plastic_strain += dep;
        st.equivalent_plastic_strain += std::sqrt(T(2) / T(3) * dep.squaredNorm());
        if constexpr (N > 0)
          if (flows) st.internal += inel.yield().evolve(st.internal, dep).increment; // forward Euler in q too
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

private:
  /// -dF/dq . (d evolve / d eps_p) . g: how much a unit of flow along g lowers F through q
  /// (negative for softening); 0 for a surface without internal variables. The derivative is
  /// taken at d eps_p = g, exact for an evolution of degree 1 in d eps_p (the equivalent plastic
  /// strain), an estimate otherwise: it only sets the sub-step.
  template <class Y, class Q, class T>
  static T hardening_modulus(const Y& y, const Q& q, const Sym6<T>& stress, const Sym6<T>& g) noexcept {
    if constexpr (HardeningSurface<Y>) return -y.value_derivative(stress, q).dot(y.evolve(q, g).by_strain * g);
    else return T(0);
  }
};

} // namespace icefrac
