#pragma once
// CpmBond::update for W cohesive bonds at once, in SIMD lanes (core/lanes.hpp): the same
// operations in the same order, so every lane's result is update()'s, bit for bit, status
// included (tests/bond/cpm_lanes.cpp). What a scene's bonds do on most steps runs in the lanes:
// the damage test, the normal stress, the shear trial and its radial return (a square root and a
// division for every lane, kept only where it slides). The rare parts run lane by lane with the
// scalar code: the exponential of a bond whose kappa grew past the onset this step, and Yade's
// compressive softening (epsSoft < 0).
#include "icefrac/bond/cpm.hpp"
#include "icefrac/core/lanes.hpp"

namespace icefrac {

/// W bonds' CpmState, component by component.
template <class T, int W> struct CpmStateLanes {
  Lanes<T, W> kappa, omega, eps_n_pl;
  LaneVec3<T, W> eps_t_pl;

  /// Lane l from state(l), a callable returning a CpmState<T> (a bond's, wherever it is kept).
  template <class F> [[gnu::always_inline]] static CpmStateLanes gather(F&& state) noexcept {
    return {Lanes<T, W>([&](auto l) { return state(int(l)).kappa; }), Lanes<T, W>([&](auto l) { return state(int(l)).omega; }),
            Lanes<T, W>([&](auto l) { return state(int(l)).eps_n_pl; }),
            LaneVec3<T, W>::gather([&](int l) -> const Vec3<T>& { return state(l).eps_t_pl; })};
  }
  /// Lane l as a CpmState.
  [[gnu::always_inline]] CpmState<T> lane(int l) const noexcept { return {kappa[l], omega[l], eps_n_pl[l], eps_t_pl.lane(l)}; }
};

/// W bonds' CpmResult: `state` is the input state in every lane whose status is not ok, as
/// update() returns it.
template <class T, int W> struct CpmResultLanes {
  CpmStateLanes<T, W> state;
  Lanes<T, W> sigma_n;     ///< [Pa], after isoPrestress (0 where not ok)
  LaneVec3<T, W> sigma_t;  ///< [Pa] (0 where not ok)
  LaneMask<T, W> ok;       ///< Status::ok
  LaneMask<T, W> finite;   ///< false: Status::non_finite_input; true and not ok: out_of_range
  LaneMask<T, W> broken;   ///< Yade would delete the bond (CpmResult::broken)
  LaneMask<T, W> sliding;  ///< returned to the yield circle (CpmResult::sliding)

  Status status(int l) const noexcept {
    return ok[l] ? Status::ok : finite[l] ? Status::out_of_range : Status::non_finite_input;
  }
};

template <class T, class Damage, class Plastic> struct CpmLaneLaw<CpmBond<T, Damage, Plastic>> {
  using Bond = CpmBond<T, Damage, Plastic>;

  template <int W>
  [[gnu::always_inline]] static CpmResultLanes<T, W> update(const Bond& b, const CpmStateLanes<T, W>& s, const Lanes<T, W>& eps_n_in,
                                     const LaneVec3<T, W>& eps_t) noexcept {
    using V = Lanes<T, W>;
    using M = LaneMask<T, W>;
    CpmResultLanes<T, W> r;
    CpmStateLanes<T, W>& n = r.state;
    const V zero(T(0)), one(T(1));
    const V eps_n = eps_n_in + V(b.prestress_strain_);
    // damage_step: kappa, then omega where kappa grew past the onset
    const V pos = scalar_max(eps_n - s.eps_n_pl, zero);
    V candidate = pos;
    if (b.xi2_ != T(0)) candidate = stdx::sqrt(pos * pos + V(b.xi2_) * eps_t.squared_norm());
    n.kappa = scalar_max(s.kappa, candidate);
    const M past_onset = n.kappa >= V(b.onset_);
    const M grew = past_onset && n.kappa > s.kappa;
    V integrity = select(past_onset, one - s.omega, one);
    V omega = select(past_onset, s.omega, zero);
    if (stdx::any_of(grew))
      for (int l = 0; l < W; ++l)
        if (grew[l]) {
          integrity[l] = Damage::integrity(T(n.kappa[l]), b.dc_);
          omega[l] = T(1) - T(integrity[l]);
        }
    n.omega = omega;
    n.eps_n_pl = s.eps_n_pl;
    n.eps_t_pl = s.eps_t_pl;
    // stress_step
    const V en = eps_n - s.eps_n_pl;
    const V factor = select(en > zero, integrity, one);
    V sigma_n = V(b.E_) * (factor * en);
    const M soft = en < V(b.eps_soft_);
    if (stdx::any_of(soft))
      for (int l = 0; l < W; ++l)
        if (soft[l]) {
          const T e = en[l], sn = sigma_n[l];
          const T sigma_soft = b.E_ * b.options_.eps_soft + b.E_soft_ * (e - b.options_.eps_soft);
          if (sigma_soft > sn) {
            n.eps_n_pl[l] = T(n.eps_n_pl[l]) + (sn - sigma_soft) * b.inv_E_;
            sigma_n[l] = sigma_soft;
          }
        }
    const LaneVec3<T, W> trial = V(b.G_) * (eps_t - s.eps_t_pl);
    const V y = scalar_max(zero, V(b.c0_) * (one - omega) - sigma_n * V(b.tan_phi_));
    const V t2 = trial.squared_norm();
    r.sliding = t2 > y * y;
    const V scale = select(y > zero, y / stdx::sqrt(t2), zero);
    const LaneVec3<T, W> returned = trial * scale;
    r.sigma_t = select(r.sliding, returned, trial);
    n.eps_t_pl = select(r.sliding, n.eps_t_pl + Plastic::increment(returned, trial, scale, V(b.inv_G_)), n.eps_t_pl);
    r.sigma_n = sigma_n - V(b.prestress_);
    r.broken = eps_n > zero && omega > V(b.options_.omega_threshold);
    // the scalar finiteness test and domain, lane by lane
    const V check = r.sigma_n + r.sigma_t.sum() + n.kappa + n.omega + n.eps_n_pl + n.eps_t_pl.sum() + s.omega;
    M in_domain = s.omega >= zero && s.kappa >= zero;
    if constexpr (detail::omega_at_most_one<Damage>()) in_domain = in_domain && s.omega <= one;
    r.finite = check - check == zero;
    r.ok = r.finite && in_domain;
    if (!stdx::all_of(r.ok)) {
      const M bad = !r.ok;
      n.kappa = select(bad, s.kappa, n.kappa);
      n.omega = select(bad, s.omega, n.omega);
      n.eps_n_pl = select(bad, s.eps_n_pl, n.eps_n_pl);
      n.eps_t_pl = select(bad, s.eps_t_pl, n.eps_t_pl);
      r.sigma_n = select(bad, zero, r.sigma_n);
      r.sigma_t = select(bad, LaneVec3<T, W>::zero(), r.sigma_t);
      r.broken = r.broken && r.ok;
      r.sliding = r.sliding && r.ok;
    }
    return r;
  }
};

/// update() of W cohesive bonds of one law at once: lane l's result is
/// law.update({s.kappa[l], ...}, eps_n[l], eps_t.lane(l)), bit for bit.
template <int W, class T, class D, class P>
[[gnu::always_inline]] inline CpmResultLanes<T, W> update_lanes(const CpmBond<T, D, P>& law, const CpmStateLanes<T, W>& s, const Lanes<T, W>& eps_n,
                                  const LaneVec3<T, W>& eps_t) noexcept {
  static_assert(requires(const LaneVec3<T, W>& v, const Lanes<T, W>& x) { P::increment(v, v, x, x); },
                "the plastic-strain policy's increment must take W lanes (a template on the vector and the scalar)");
  return CpmLaneLaw<CpmBond<T, D, P>>::template update<W>(law, s, eps_n, eps_t);
}

} // namespace icefrac
