#pragma once
// The extension contract: every policy slot of Material<Elastic, Inelastic, Scheme>, and every
// member a policy calls on another, on one page (docs/extending.md walks through adding one).
// A type that does not fit fails to compile with the concept's name in the message. Members a
// policy may leave out have a default in yield_traits<Y>, and every caller goes through it.
// This page depends on core/ and concepts/state.hpp only, so any kernel may include it.
//
// Notation below: T the scalar type (float or double), s a Sym6<T> stress [Pa] (Mandel, tension
// positive, docs/conventions.md), p a Vec3<T> of sorted principal stresses p[0] >= p[1] >= p[2]
// [Pa], i an int, x a Sym6<T> strain, F a T overstress [Pa], dt a T time step [s].
//
// ElasticLaw<E>                               (IsotropicElastic)
//   E::scalar_type                T
//   e.stress_increment(x)         Sym6<T>      D : x [Pa]
//   e.strain_rate(s)              Sym6<T>      D^-1 : s [-] (compliance)
//   e.stiffness()                 Mat6<T>      D [Pa]
//   e.bulk(), e.shear()           T            K, G [Pa]: the principal-space return assumes
//                                              isotropy, D = (K - 2G/3) 1 (x) 1 + 2G I
//   e.energy_density(s)           T            s : D^-1 : s / 2 [J/m^3] (the UMAT's SSE)
//
// YieldSurface<Y>                             (MohrCoulomb, WithTensionCutoff, TensionCutoff)
//   Y::scalar_type                T
//   y.value(s)                    T            F [Pa]; > 0 outside the elastic domain
//   y.value_gradient(s)           ValueGradient<T>         F, dF/dsigma
//   y.value_gradient_hessian(s)   ValueGradientHessian<T>  F, dF/dsigma, d2F/dsigma2
//  optional (yield_traits<Y>, the default in brackets):
//   y.potential_gradient(s)           Sym6<T>   dG/dsigma          [dF/dsigma: associated]
//   y.potential_gradient_hessian(s)   ValueGradientHessian<T> of G [that of F]
//   y.associated()                    bool      G = F + const      [true iff no potential_*]
//   y.upper_bound(s)                  T         >= F, cheap: <= 0 proves a point elastic
//                                               without an eigen-solve [F itself]
//   y.apex_mean_stress()              T         mean stress of the apex [Pa], where F = 0 on the
//                                               hydrostatic axis [+inf: no apex]; the default
//                                               only serves the return's fallback: the tension
//                                               cut-off requires the member (ApexSurface)
//
// PrincipalYieldSurface<Y>: a YieldSurface the implicit return can solve in principal space
// (isotropic surfaces), F = max(smooth part, planes):
//   Y::plane_count                int          number of planes f_i = n_i . p - offset_i (>= 0)
//   Y::has_smooth_part            bool         one smooth isotropic part besides the planes
//   y.plane(i)                    PrincipalPlane<T>        required when plane_count > 0
//   y.smooth_yield(p)             PrincipalDerivatives<T>  F, dF/dp, d2F/dp2; required when
//                                                          has_smooth_part
//  optional (yield_traits<Y>):
//   y.smooth_potential(p)         PrincipalDerivatives<T>  G's [smooth_yield(p)]
//   y.smooth_yield_value(p)       T            smooth_yield(p).value alone [that]
//   y.smooth_hyperbola(p)         SmoothHyperbola<T>  the smooth part as a hyperbola of linear
//                                                     functions around p, if it is one [not valid]
//   Y::plausible_active_set(m)    bool, constexpr  false for active sets (bit mask over the
//                                                  smooth part, then the planes) that cannot
//                                                  occur: the return skips them [true]
//   y.principal_value(p)          T            F at sorted principal values [max over parts]
//  limits of the implicit return (static_asserts in viscoplastic/plane_return.hpp and
//  smooth_return.hpp): at most 4 surfaces active at once (3 principal stresses and the overstress
//  fix a point); planes alone at most 16 surfaces; a smooth part and planes at most 8 in all (a
//  warm start per active set, 2^(1 + plane_count) of them, on the stack).
//
// ApexSurface<Y>: a PrincipalYieldSurface that says where its apex is (WithTensionCutoff needs it
// to check sigma_T, and states +inf for a surface with none, such as von Mises):
//   y.apex_mean_stress()          T            [Pa]
//
// HardeningSurface<H>: a surface that hardens or softens with N internal variables q
// (InternalVariables<T, N>, carried in MaterialState<T, N>::internal; SofteningMohrCoulomb):
//   H::scalar_type                T
//   H::internal_count             int          N >= 1
//   H::frozen_type                             the surface at fixed q: a YieldSurface (a
//                                              PrincipalYieldSurface for ImplicitReturn)
//   h.at(q)                       frozen_type  F(., q)
//   h.evolve(q, d)                InternalEvolution<T, N>  q_{n+1} - q_n for a plastic strain
//                                              increment d (Sym6), with its derivatives by d and
//                                              by q; isotropic in d (a function of its principal
//                                              values), evaluated at q_{n+1} (backward Euler)
//   h.value_derivative(s, q)      InternalVariables<T, N>  dF/dq at a stress
//  for ImplicitReturn (PrincipalHardeningSurface<H>):
//   h.part_derivatives(p, q)      Eigen::Matrix<T, parts, N>  d f_part / dq at sorted principal
//                                              stresses, the parts in the return's order (the
//                                              smooth part, then the planes)
//  q moves the surface but does not turn the flow: dG/dsigma must not depend on q (cohesion
//  hardening; a friction angle that changes with q would need the flow's derivative too).
//  Every surface goes through hardening_traits<Y>: internal_count 0 and at(q) = the surface
//  itself for a perfectly plastic one, so one integrator serves both.
//
// HardeningCurve<C>                           (LinearHardening, ExponentialHardening, TabulatedHardening)
//   C::scalar_type                T
//   c.value(kappa), c.derivative(kappa)  T     a strength [Pa] and its slope [Pa] against kappa [-]
//
// FlowFunction<P>                             (LinearOverstress, NormalizedPowerLaw)
//   P::scalar_type                T
//   phi(F), phi.derivative(F)     T            Phi(F) [Pa] increasing, Phi(0) = 0; dPhi/dF [-]
//
// InelasticLaw<N>                             (Perzyna, RateIndependent)
//   N::scalar_type, N::yield_type              Y models YieldSurface
//   N::rate_independent           bool
//   n.yield()                     const Y&
//   n.eta(dt)                     T            1/(gamma dt) [Pa]: 0 rate-independent, +inf elastic
//   n.overstress(F)               T            Phi(F) [Pa]
//   n.overstress_derivative(F)    T            dPhi/dF [-]
// ViscoplasticLaw<N>: an InelasticLaw with a rate (what forward Euler integrates):
//   n.fluidity()                  T            gamma [1/(Pa s)]
//   n.rate(F)                     T            gamma <Phi(F)> [1/s]
//
// Integrator<I, E, N>                         (ImplicitReturn, ExplicitEuler)
//   i.integrate(e, n, state, x, dt, C)  UpdateResult<T, N>  one step from MaterialState<T, N>
//                                       state (N = hardening_traits<yield_type>::internal_count);
//                                       C: Mat6<T>* (nullptr, or where the tangent goes; a
//                                       step that succeeds writes all of *C)
//   an integrator states what it needs of N in integrate's constraint, so that Material<E, N, I>
//   is refused where it is named: ImplicitReturn needs N::yield_type to model
//   PrincipalYieldSurface, ExplicitEuler needs N to model ViscoplasticLaw.
#include "icefrac/concepts/state.hpp"
#include "icefrac/core/tensor.hpp"

#include <algorithm>
#include <concepts>
#include <limits>
#include <type_traits>

namespace icefrac {

template <class T> struct ValueGradient {
  T value;           ///< F [Pa]
  Sym6<T> gradient;  ///< dF/dsigma [-]
};

template <class T> struct ValueGradientHessian {
  T value;           ///< F [Pa]
  Sym6<T> gradient;  ///< dF/dsigma [-]
  Mat6<T> hessian;   ///< d2F/dsigma2 [1/Pa]
};

/// One plane in principal stress space (sigma_1 >= sigma_2 >= sigma_3):
/// f = normal . sigma_p - offset, flow direction (potential gradient) `flow`.
template <class T> struct PrincipalPlane {
  Vec3<T> normal; ///< df/dsigma_p [-]
  Vec3<T> flow;   ///< dg/dsigma_p [-]
  T offset;       ///< [Pa]
};

/// A smooth isotropic function in principal space.
template <class T> struct PrincipalDerivatives {
  T value;          ///< [Pa]
  Vec3<T> gradient; ///< [-]
  Mat3<T> hessian;  ///< [1/Pa]
};

/// A smooth part that is, around a point, a hyperbola over linear functions of the principal
/// stresses: f = s mean(p) + sqrt((l . p)^2 + b^2) - k, its potential likewise with (s_g, l_g,
/// b_g). There the return solves for two scalars instead of the stress (smooth_return.hpp).
template <class T> struct SmoothHyperbola {
  bool valid = false;                               ///< the point is in such a zone
  Vec3<T> l = Vec3<T>::Zero(), l_g = Vec3<T>::Zero(); ///< deviatoric directions [-]
  T s = 0, b = 0, k = 0;                            ///< slope on the mean [-], apex term [Pa], constant [Pa]
  T s_g = 0, b_g = 0;                               ///< the potential's slope [-] and apex term [Pa]
};

template <class E>
concept ElasticLaw = requires(const E& e, const Sym6<typename E::scalar_type>& x) {
  typename E::scalar_type;
  { e.stress_increment(x) } noexcept -> std::same_as<Sym6<typename E::scalar_type>>;
  { e.strain_rate(x) } noexcept -> std::same_as<Sym6<typename E::scalar_type>>;
  { e.stiffness() } noexcept -> std::same_as<Mat6<typename E::scalar_type>>;
  { e.bulk() } noexcept -> std::convertible_to<typename E::scalar_type>;
  { e.shear() } noexcept -> std::convertible_to<typename E::scalar_type>;
  { e.energy_density(x) } noexcept -> std::convertible_to<typename E::scalar_type>;
};

template <class Y>
concept YieldSurface = requires(const Y& y, const Sym6<typename Y::scalar_type>& s) {
  typename Y::scalar_type;
  { y.value(s) } noexcept -> std::convertible_to<typename Y::scalar_type>;
  { y.value_gradient(s) } noexcept -> std::same_as<ValueGradient<typename Y::scalar_type>>;
  { y.value_gradient_hessian(s) } noexcept -> std::same_as<ValueGradientHessian<typename Y::scalar_type>>;
};

namespace detail {
template <class Y>
concept HasPlanes = requires(const Y& y, int i) {
  { y.plane(i) } noexcept -> std::same_as<PrincipalPlane<typename Y::scalar_type>>;
};
template <class Y>
concept HasSmoothPart = requires(const Y& y, const Vec3<typename Y::scalar_type>& p) {
  { y.smooth_yield(p) } noexcept -> std::same_as<PrincipalDerivatives<typename Y::scalar_type>>;
};
} // namespace detail

template <class Y>
concept PrincipalYieldSurface = YieldSurface<Y> && requires {
  { Y::plane_count } -> std::convertible_to<int>;
  { Y::has_smooth_part } -> std::convertible_to<bool>;
} && (Y::plane_count == 0 || detail::HasPlanes<Y>) && (!Y::has_smooth_part || detail::HasSmoothPart<Y>);

template <class Y>
concept ApexSurface = PrincipalYieldSurface<Y> && requires(const Y& y) {
  { y.apex_mean_stress() } noexcept -> std::convertible_to<typename Y::scalar_type>;
};

/// What HardeningSurface::evolve returns: the increment of q and its derivatives.
template <class T, int N> struct InternalEvolution {
  InternalVariables<T, N> increment;   ///< q_{n+1} - q_n [unit of q]
  Eigen::Matrix<T, N, 6> by_strain;    ///< d increment / d (plastic strain increment), Mandel [-]
  Eigen::Matrix<T, N, N> by_internal;  ///< d increment / d q_{n+1} [-]
};

template <class H>
concept HardeningSurface = requires {
  typename H::scalar_type;
  typename H::frozen_type;
  { H::internal_count } -> std::convertible_to<int>;
} && (H::internal_count >= 1) && YieldSurface<typename H::frozen_type> &&
    std::same_as<typename H::frozen_type::scalar_type, typename H::scalar_type> &&
    requires(const H& h, const InternalVariables<typename H::scalar_type, H::internal_count>& q,
             const Sym6<typename H::scalar_type>& s) {
      { h.at(q) } noexcept -> std::same_as<typename H::frozen_type>;
      { h.evolve(q, s) } noexcept -> std::same_as<InternalEvolution<typename H::scalar_type, H::internal_count>>;
      { h.value_derivative(s, q) } noexcept -> std::same_as<InternalVariables<typename H::scalar_type, H::internal_count>>;
    };

namespace detail {
template <class Y> constexpr int part_count() noexcept { return int(Y::has_smooth_part) + Y::plane_count; }
} // namespace detail

template <class H>
concept PrincipalHardeningSurface = HardeningSurface<H> && PrincipalYieldSurface<typename H::frozen_type> &&
    requires(const H& h, const Vec3<typename H::scalar_type>& p,
             const InternalVariables<typename H::scalar_type, H::internal_count>& q) {
      { h.part_derivatives(p, q) } noexcept
          -> std::same_as<Eigen::Matrix<typename H::scalar_type, detail::part_count<typename H::frozen_type>(),
                                        H::internal_count>>;
    };

/// A yield surface with or without internal variables, as the integrators see it: q's count,
/// and the perfectly plastic surface at q (the surface itself when it has none).
template <class Y> struct hardening_traits {
  static constexpr bool hardens = HardeningSurface<Y>;
  static constexpr int internal_count = [] {
    if constexpr (HardeningSurface<Y>) return int(Y::internal_count);
    else return 0;
  }();
  using frozen_type = typename decltype([] {
    if constexpr (HardeningSurface<Y>) return std::type_identity<typename Y::frozen_type>{};
    else return std::type_identity<Y>{};
  }())::type;
};

/// The perfectly plastic surface at q: the surface itself when it has no internal variables.
template <class Y, class Q> decltype(auto) surface_at(const Y& y, const Q& q) noexcept {
  if constexpr (HardeningSurface<Y>) return y.at(q);
  else return (y); // a reference, no copy
}

/// A strength [Pa] as a function of an internal variable kappa (LinearHardening,
/// ExponentialHardening, TabulatedHardening): c.value(kappa) and c.derivative(kappa) = dc/dkappa.
template <class C>
concept HardeningCurve = requires(const C& c, typename C::scalar_type kappa) {
  typename C::scalar_type;
  { c.value(kappa) } noexcept -> std::convertible_to<typename C::scalar_type>;
  { c.derivative(kappa) } noexcept -> std::convertible_to<typename C::scalar_type>;
};

/// A yield surface or a hardening one: what an InelasticLaw may hold.
template <class Y>
concept AnyYieldSurface = YieldSurface<Y> || HardeningSurface<Y>;

/// The optional members of a yield surface, with their defaults (see the table above). Every
/// policy calls these, never the member directly; a user may also specialise this class for a
/// surface whose members cannot be changed.
template <class Y> struct yield_traits {
  using T = typename Y::scalar_type;

  static constexpr bool has_potential = requires(const Y& y, const Sym6<T>& s) { y.potential_gradient(s); };
  /// y.principal_value(p) exists: F from principal values alone (one eigen-solve for a cap too)
  static constexpr bool has_principal_value = requires(const Y& y, const Vec3<T>& p) { y.principal_value(p); };

  static bool associated(const Y& y) noexcept {
    if constexpr (requires { y.associated(); }) return y.associated();
    else return !has_potential;
  }
  static Sym6<T> potential_gradient(const Y& y, const Sym6<T>& s) noexcept {
    if constexpr (has_potential) return y.potential_gradient(s);
    else return y.value_gradient(s).gradient;
  }
  static ValueGradientHessian<T> potential_gradient_hessian(const Y& y, const Sym6<T>& s) noexcept {
    if constexpr (requires { y.potential_gradient_hessian(s); }) return y.potential_gradient_hessian(s);
    else return y.value_gradient_hessian(s);
  }
  static T upper_bound(const Y& y, const Sym6<T>& s) noexcept {
    if constexpr (requires { y.upper_bound(s); }) return y.upper_bound(s);
    else return y.value(s);
  }
  static T apex_mean_stress(const Y& y) noexcept {
    if constexpr (requires { y.apex_mean_stress(); }) return y.apex_mean_stress();
    else return std::numeric_limits<T>::infinity();
  }

  // ---- principal space (PrincipalYieldSurface) ----
  static PrincipalPlane<T> plane(const Y& y, int i) noexcept {
    if constexpr (Y::plane_count > 0) return y.plane(i);
    else return {Vec3<T>::Zero(), Vec3<T>::Zero(), T(0)}; // never called: no planes
  }
  static PrincipalDerivatives<T> smooth_potential(const Y& y, const Vec3<T>& p) noexcept {
    if constexpr (requires { y.smooth_potential(p); }) return y.smooth_potential(p);
    else return y.smooth_yield(p);
  }
  static T smooth_yield_value(const Y& y, const Vec3<T>& p) noexcept {
    if constexpr (requires { y.smooth_yield_value(p); }) return y.smooth_yield_value(p);
    else return y.smooth_yield(p).value;
  }
  static SmoothHyperbola<T> smooth_hyperbola(const Y& y, const Vec3<T>& p) noexcept {
    if constexpr (requires { y.smooth_hyperbola(p); }) return y.smooth_hyperbola(p);
    else return {};
  }
  static constexpr bool plausible_active_set(unsigned mask) noexcept {
    if constexpr (requires { Y::plausible_active_set(0u); }) return Y::plausible_active_set(mask);
    else return true;
  }
  /// F at sorted principal values: the member, else the largest of the smooth part and planes.
  static T principal_value(const Y& y, const Vec3<T>& p) noexcept {
    if constexpr (has_principal_value) return y.principal_value(p);
    else return max_over_parts(y, p);
  }
  /// max(smooth part, planes) at sorted principal values p (what the implicit return solves);
  /// the smooth part's value alone in *smooth if given (for the return, which needs it too).
  static T max_over_parts(const Y& y, const Vec3<T>& p, T* smooth = nullptr) noexcept {
    T F = -std::numeric_limits<T>::infinity();
    if constexpr (Y::has_smooth_part) {
      F = smooth_yield_value(y, p);
      if (smooth) *smooth = F;
    }
    for (int i = 0; i < Y::plane_count; ++i) {
      const auto pl = plane(y, i);
      F = std::max(F, pl.normal.dot(p) - pl.offset);
    }
    return F;
  }
};

template <class P>
concept FlowFunction = requires(const P& p, typename P::scalar_type F) {
  typename P::scalar_type;
  { p(F) } noexcept -> std::convertible_to<typename P::scalar_type>;
  { p.derivative(F) } noexcept -> std::convertible_to<typename P::scalar_type>;
};

template <class N>
concept InelasticLaw = requires(const N& n, typename N::scalar_type t) {
  typename N::scalar_type;
  typename N::yield_type;
  { N::rate_independent } -> std::convertible_to<bool>;
  { n.yield() } noexcept -> std::same_as<const typename N::yield_type&>;
  { n.eta(t) } noexcept -> std::convertible_to<typename N::scalar_type>;
  { n.overstress(t) } noexcept -> std::convertible_to<typename N::scalar_type>;
  { n.overstress_derivative(t) } noexcept -> std::convertible_to<typename N::scalar_type>;
} && AnyYieldSurface<typename N::yield_type>;

template <class N>
concept ViscoplasticLaw = InelasticLaw<N> && !N::rate_independent && requires(const N& n, typename N::scalar_type F) {
  { n.fluidity() } noexcept -> std::convertible_to<typename N::scalar_type>;
  { n.rate(F) } noexcept -> std::convertible_to<typename N::scalar_type>;
};

template <class I, class E, class N>
concept Integrator = ElasticLaw<E> && InelasticLaw<N> &&
    requires(const I& i, const E& e, const N& n,
             const MaterialState<typename E::scalar_type, hardening_traits<typename N::yield_type>::internal_count>& s,
             const Sym6<typename E::scalar_type>& x, typename E::scalar_type dt, Mat6<typename E::scalar_type>* C) {
      { i.integrate(e, n, s, x, dt, C) } noexcept
          -> std::same_as<UpdateResult<typename E::scalar_type, hardening_traits<typename N::yield_type>::internal_count>>;
    };

} // namespace icefrac
