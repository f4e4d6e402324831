#pragma once
// The return to a smooth surface (Abbo-Sloan) and planes in principal space: a Newton iteration
// per active set, started from the converged point of the largest subset already tried, each
// step solved by the Schur complement of its 3x3 stress block; the smooth surface alone, the
// most common set, on 4 unknowns in blocks.
#include "icefrac/concepts/material.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/viscoplastic/active_sets.hpp"
#include "icefrac/viscoplastic/small_solve.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace icefrac::detail {

/// The Newton system of return_to_smooth for the smooth surface alone, its most common active
/// set, kept in blocks: [A b; c d] (x, mu) with A = I + mu/2G D Hg, b = D g / 2G, c = Phi' n row,
/// d = -eta/2G row (the general loop's rows and scalings, so the same steps).
template <class T> struct SmoothAloneSystem {
  Mat3<T> A;
  Vec3<T> b, c;
  T d;
};

/// J dx = rhs for SmoothAloneSystem by the scalar Schur complement of active_set_solve (det A
/// kept out of A^-1), and its pivoted fallback when A is near singular or the complement is zero.
template <class T> bool smooth_alone_solve(const SmoothAloneSystem<T>& J, Eigen::Matrix<T, 4, 1>& x) noexcept {
  const Mat3<T>& A = J.A;
  const Mat3<T> Ai = adjugate3(A);
  const T det = A(0, 0) * Ai(0, 0) + A(0, 1) * Ai(1, 0) + A(0, 2) * Ai(2, 0);
  const T amax = A.cwiseAbs().maxCoeff();
  T S = T(0);
  Vec3<T> z, y; // det A^-1 b and det A^-1 x: two divisions below instead of ten
  if (std::abs(det) > T(1e-4) * amax * amax * amax) {
    z = Ai * J.b;
    y = Ai * x.template head<3>();
    S = det * J.d - J.c.dot(z); // det times the Schur complement
  }
  if (!(std::abs(S) > T(0))) { // near-singular A or a zero complement: pivoted elimination
    Eigen::Matrix<T, 4, 4> M;
    M << A, J.b, J.c.transpose(), J.d;
    return small_solve<T, 4, 1>(M, x, 4, 1);
  }
  const T dmu = (det * x[3] - J.c.dot(y)) / S;
  x.template head<3>() = (y - z * dmu) * (T(1) / det);
  x[3] = dmu;
  return true;
}

/// The return to a smooth part that is a hyperbola around the trial point (SmoothHyperbola): the
/// stress moves along D 1 and D l_g only, sigma = trial - mu (d1 + t dl) with t = q/sqrt(q^2 + b_g^2)
/// and q = l_g . sigma, so Newton runs on (mu, q) alone: q + mu (l_g.d1 + t l_g.dl) = l_g.trial
/// and Phi(f(sigma)) = eta mu/2G. True when it converged (sig and mu set): smooth_alone_newton's
/// start, which its first test then accepts unless sigma left the zone.
template <class Inelastic, class T>
bool hyperbola_return(const SmoothHyperbola<T>& h, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De,
                      T eta, T tol_f, Vec3<T>& sig, T& mu, int& iterations) noexcept {
  const T ls = De(0, 0) - De(0, 1);
  const Vec3<T> d1 = De * Vec3<T>::Constant(h.s_g / (T(3) * ls)), dl = De * h.l_g / ls;
  const T q_tr = h.l_g.dot(trial), e = h.l_g.dot(d1), c = h.l_g.dot(dl);
  const T L_tr = h.l.dot(trial), eL = h.l.dot(d1), cL = h.l.dot(dl);
  const T m_tr = trial.mean(), em = d1.mean(), cm = dl.mean();
  T m = 0, q = q_tr;
  for (int it = 0; it < 12; ++it) {
    ++iterations;
    const T rho_g = std::sqrt(q * q + h.b_g * h.b_g);
    if (!(rho_g > T(0))) return false;
    const T t = q / rho_g, dt = h.b_g * h.b_g / (rho_g * rho_g * rho_g);
    const T L = L_tr - m * (eL + cL * t), mean = m_tr - m * (em + cm * t);
    const T rho = std::sqrt(L * L + h.b * h.b);
    const T f = h.s * mean + rho - h.k;
    const T r1 = q + m * (e + c * t) - q_tr;
    const T r2 = (f < T(0) ? f : inel.overstress(f)) - eta * m / ls;
    const bool last = std::max(std::abs(r1), std::abs(r2)) <= tol_f / T(4); // one step more: to rounding
    const T dPhi = f < T(0) ? T(1) : inel.overstress_derivative(f);
    const T nL = rho > T(0) ? L / rho : T(0);
    const T a11 = e + c * t, a12 = T(1) + m * c * dt;
    const T a21 = dPhi * (-h.s * (em + cm * t) - nL * (eL + cL * t)) - eta / ls;
    const T a22 = dPhi * m * dt * (-h.s * cm - nL * cL);
    const T det = a11 * a22 - a12 * a21;
    if (!(std::abs(det) > T(0))) return false;
    m -= (a22 * r1 - a12 * r2) / det;
    q -= (a11 * r2 - a21 * r1) / det;
    if (last) {
      if (!(m >= T(0))) return false;
      sig = trial - m * (d1 + (q / std::sqrt(q * q + h.b_g * h.b_g)) * dl);
      mu = m;
      return all_finite(sig);
    }
  }
  return false;
}

/// return_to_smooth's Newton (same steps, line search, stall and convergence tests) for the
/// smooth surface alone, on 4 unknowns instead of the general loop's 7x7 of runtime size.
/// sig and mu hold the start and, when it returns true, the converged point; J is the system there.
template <class Y, class Inelastic, class T>
bool smooth_alone_newton(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta, T tol_f,
                         Vec3<T>& sig, T& mu, T& f0_last, SmoothAloneSystem<T>& J, int& iterations) noexcept {
  using Vec4 = Eigen::Matrix<T, 4, 1>;
  const bool associated = yield_traits<Y>::associated(y);
  const T ls = De(0, 0) - De(0, 1);
  const T row = T(1) / (T(1) + eta / ls);
  auto system = [&](const Vec3<T>& sg, T m, Vec4& rr, SmoothAloneSystem<T>& JJ) {
    const auto F = y.smooth_yield(sg);
    Vec3<T> Dg;
    if (associated) {
      Dg = De * F.gradient;
      JJ.A = Mat3<T>::Identity() + (m / ls) * (De * F.hessian);
    } else {
      const auto G = yield_traits<Y>::smooth_potential(y, sg);
      Dg = De * G.gradient;
      JJ.A = Mat3<T>::Identity() + (m / ls) * (De * G.hessian);
    }
    JJ.b = Dg / ls;
    rr.template head<3>() = sg - trial + (m / ls) * Dg;
    const T f0 = F.value;
    rr[3] = ((f0 < T(0) ? f0 : inel.overstress(f0)) - eta * (m / ls)) * row;
    JJ.c = ((f0 < T(0) ? T(1) : inel.overstress_derivative(f0)) * row) * F.gradient;
    JJ.d = -(eta / ls) * row;
    f0_last = f0;
    return std::pair<T, T>(rr.squaredNorm(), rr.cwiseAbs().maxCoeff());
  };
  SmoothAloneSystem<T> Jn;
  Vec4 r, r_new;
  auto [merit, res] = system(sig, mu, r, J);
  int stalled = 0;
  for (int it = 0; it < 30; ++it) {
    ++iterations;
    if (res <= tol_f) return true;
    Vec4 dx = -r;
    if (!smooth_alone_solve(J, dx)) return false;
    T alpha = 1, mu_new = mu;
    Vec3<T> sig_new;
    std::pair<T, T> mr{};
    for (int backtrack = 0; backtrack < 12; ++backtrack) {
      sig_new = sig + alpha * dx.template head<3>();
      mu_new = mu + alpha * dx[3];
      mr = system(sig_new, mu_new, r_new, Jn);
      if (mr.first <= (T(1) - T(1e-4) * alpha) * merit || mr.second <= tol_f) break;
      alpha /= T(2);
    }
    stalled = alpha < T(1e-3) ? stalled + 1 : 0;
    if (stalled >= 3 || !all_finite(sig_new)) return false;
    sig = sig_new;
    mu = mu_new;
    r = r_new;
    J = Jn;
    merit = mr.first;
    res = mr.second;
  }
  return false;
}

/// Return to a smooth surface (index 0) plus the planes of Y (indices 1..), Newton per active set.
/// smooth_trial, if given, is the smooth part's value at the trial (the caller's yield check has it).
template <class Y, class Inelastic, class T, class Sens = NoSensitivity>
PrincipalReturn<T> return_to_smooth(const Y& y, const Inelastic& inel, const Vec3<T>& trial, const Mat3<T>& De, T eta,
                                    bool want_Q, Sens* sens = nullptr, const T* smooth_trial = nullptr) noexcept {
  constexpr bool sensitivity = !std::is_same_v<Sens, NoSensitivity>;
  constexpr int np = Y::plane_count;
  constexpr int n = 1 + np;
  static_assert(n <= max_smooth_return_surfaces,
                "ImplicitReturn: a surface with a smooth part may have at most 7 planes besides it "
                "(max_smooth_return_surfaces: a warm start per active set, 2^(1 + plane_count), on the stack)");
  T scale = trial.cwiseAbs().maxCoeff();
  std::array<T, n> f_tr;
  f_tr[0] = smooth_trial ? *smooth_trial : yield_traits<Y>::smooth_yield_value(y, trial);
  for (int i = 0; i < np; ++i) {
    const auto p = yield_traits<Y>::plane(y, i);
    f_tr[1 + i] = p.normal.dot(trial) - p.offset;
    scale = std::max(scale, std::abs(p.offset));
  }
  scale = std::max(scale, std::abs(f_tr[0]));
  const T tol_f = T(256) * std::numeric_limits<T>::epsilon() * scale;
  const T tol_l = tol_f / De.cwiseAbs().maxCoeff();
  PrincipalReturn<T> out;
  out.stress = trial;
  if (*std::max_element(f_tr.begin(), f_tr.end()) <= tol_f) return out; // on the surface to rounding: no flow
  using MatN = Eigen::Matrix<T, 3 + n, 3 + n>;
  using VecN = Eigen::Matrix<T, 3 + n, 1>;

  const bool associated = yield_traits<Y>::associated(y);
  // values, normals, flows and flow Hessians of surface i at sigma
  auto eval = [&](int i, const Vec3<T>& s, T& fv, Vec3<T>& nv, Vec3<T>& gv, Mat3<T>& Hg) {
    if (i == 0) {
      const auto F = y.smooth_yield(s);
      fv = F.value;
      nv = F.gradient;
      if (associated) { // G = F + const: one evaluation
        gv = F.gradient;
        Hg = F.hessian;
      } else {
        const auto G = yield_traits<Y>::smooth_potential(y, s);
        gv = G.gradient;
        Hg = G.hessian;
      }
    } else {
      const auto p = yield_traits<Y>::plane(y, i - 1);
      fv = p.normal.dot(s) - p.offset;
      nv = p.normal;
      gv = p.flow;
      Hg.setZero();
    }
  };

  // Converged points of the active sets tried so far (even those that failed the KKT checks):
  // a larger set starts its Newton from the largest converged subset, not from the trial. Where
  // two surfaces are nearly parallel (the rounded cone at phi -> 90 deg against the cap), the
  // Newton from a trial far outside diverges, from a subset's return it is a small correction.
  static constexpr unsigned mask_count = 1u << n;
  std::array<Vec3<T>, mask_count> warm_sig;
  std::array<std::array<T, n>, mask_count> warm_lam; // by surface index, mu = lambda 2G
  std::array<bool, mask_count> warm{};
  // one active set's Newton and tests: true when it is accepted (out filled)
  auto try_set = [&](unsigned mask) {
      ++out.work.active_sets;
      int idx[max_active_surfaces], k = 0;
      for (int i = 0; i < n; ++i)
        if (mask & (1u << i)) idx[k++] = i;
      const int m = 3 + k;
      Vec3<T> sig = trial;
      T lam[4] = {0, 0, 0, 0};
      {
        unsigned from = 0u;
        for (unsigned sub = (mask - 1u) & mask; sub != 0u; sub = (sub - 1u) & mask)
          if (warm[sub] && set_size(sub) > set_size(from)) from = sub;
        if (from != 0u) {
          sig = warm_sig[from];
          for (int c = 0; c < k; ++c) lam[c] = (from & (1u << idx[c])) ? warm_lam[from][idx[c]] : T(0);
        }
      }
      bool converged = false;
      MatN Jbuf[2]; // the Jacobian at the current point and at the line search's trial point
      int cur = 0;
      VecN r;
      // residual (and Jacobian) of the active-set system at (sig, mu); the unknown multipliers are
      // mu = lambda 2G [Pa], so that every column of the Jacobian is O(1)
      const T ls = De(0, 0) - De(0, 1);
      T f0_last = T(0); // f of the first active surface at the last point evaluated (the current one)
      auto system = [&](const Vec3<T>& sg, const T* lm, VecN& rr, MatN* JJ) {
        Vec3<T> rs = sg - trial;
        if (JJ) { // every entry of the leading m x m block is written below but the zero block
          JJ->template topLeftCorner<3, 3>().setIdentity();  // of the multipliers in rows 4.. (f_c - f_0 has no mu)
          for (int rw = 4; rw < m; ++rw)
            for (int cl = 3; cl < m; ++cl) (*JJ)(rw, cl) = T(0);
        }
        T f0 = 0, Lam = 0;
        Vec3<T> n0 = Vec3<T>::Zero();
        for (int c = 0; c < k && c < n; ++c) {
          T fv;
          Vec3<T> nv, gv;
          Mat3<T> Hg;
          eval(idx[c], sg, fv, nv, gv, Hg);
          const Vec3<T> Dg = De * gv;
          rs += (lm[c] / ls) * Dg;
          Lam += lm[c] / ls;
          if (JJ) {
            if (idx[c] == 0) JJ->template topLeftCorner<3, 3>() += (lm[c] / ls) * (De * Hg); // planes: Hg = 0
            JJ->template block<3, 1>(0, 3 + c) = Dg / ls;
          }
          if (c == 0) {
            f0 = fv;
            n0 = nv;
          } else {
            rr[3 + c] = fv - f0;
            if (JJ) JJ->template block<1, 3>(3 + c, 0) = (nv - n0).transpose();
          }
        }
        // first active surface: Phi(f0) = eta Lambda (Phi extended by F below 0 for Newton), the row
        // divided by 1 + eta/2G so that a tiny gamma dt (huge eta) leaves it O(1)
        const T row = T(1) / (T(1) + eta / ls);
        rr[3] = ((f0 < T(0) ? f0 : inel.overstress(f0)) - eta * Lam) * row;
        if (JJ) {
          const T dPhi = f0 < T(0) ? T(1) : inel.overstress_derivative(f0);
          JJ->template block<1, 3>(3, 0) = (dPhi * row) * n0.transpose();
          for (int c = 0; c < k; ++c) (*JJ)(3, 3 + c) = -(eta / ls) * row;
        }
        rr.template head<3>() = rs;
        f0_last = f0;
        T sq = 0, mx = 0;
        for (int i = 0; i < m; ++i) {
          sq += rr[i] * rr[i];
          mx = std::max(mx, std::abs(rr[i]));
        }
        return std::pair<T, T>(sq, mx);
      };
      if (mask == 1u) { // the smooth surface alone
        SmoothAloneSystem<T> Js;
        const auto hyp = yield_traits<Y>::smooth_hyperbola(y, trial);
        if (hyp.valid) {
          Vec3<T> s_h;
          T mu_h;
          if (hyperbola_return(hyp, inel, trial, De, eta, tol_f, s_h, mu_h, out.work.newton_iterations)) {
            sig = s_h; // the solution if still in the trial's zone, else a start close to it
            lam[0] = mu_h;
          }
        }
        converged = smooth_alone_newton(y, inel, trial, De, eta, tol_f, sig, lam[0], f0_last, Js, out.work.newton_iterations);
        if (converged && (want_Q || sensitivity)) { // the general system at sig for Q below
          Jbuf[cur].template topLeftCorner<3, 3>() = Js.A;
          Jbuf[cur].template block<3, 1>(0, 3) = Js.b;
          Jbuf[cur].template block<1, 3>(3, 0) = Js.c.transpose();
          Jbuf[cur](3, 3) = Js.d;
        }
      }
      bool solved = mask == 1u; // no Newton below
      if (k == 1 && idx[0] != 0) { // one plane alone: linear, solve_overstress in closed form
        const auto pl = yield_traits<Y>::plane(y, idx[0] - 1);
        const Vec3<T> Dg = De * pl.flow;
        const T nDg = pl.normal.dot(Dg), f = pl.normal.dot(trial) - pl.offset;
        if (nDg > T(0) && f > T(0)) {
          const T phi = solve_overstress(inel, eta, f / nDg, T(1) / nDg, tol_f, out.work.newton_iterations);
          const T Lam = (f - phi) / nDg;
          sig = trial - Lam * Dg;
          lam[0] = Lam * ls;
          if (want_Q || sensitivity) system(sig, lam, r, &Jbuf[cur]); // J there, not a test
          f0_last = pl.normal.dot(sig) - pl.offset;
          converged = solved = true;
        }
      }
      auto [merit, res] = solved ? std::pair<T, T>(T(0), T(0)) : system(sig, lam, r, &Jbuf[cur]);
      int stalled = 0;
      for (int it = 0; it < 30 && !solved; ++it) {
        ++out.work.newton_iterations;
        if (res <= tol_f) {
          converged = true;
          break;
        }
        VecN dx = -r;
        if (!active_set_solve<T, 3 + n, 1>(Jbuf[cur], dx, m, 1)) break;
        // backtracking on |r|^2: the hyperbolic apex and the rounded corners curve strongly
        T alpha = 1;
        Vec3<T> sig_new;
        T lam_new[4] = {0, 0, 0, 0};
        VecN r_new;
        std::pair<T, T> mr{};
        for (int backtrack = 0; backtrack < 12; ++backtrack) {
          sig_new = sig + alpha * dx.template head<3>();
          for (int c = 0; c < k; ++c) lam_new[c] = lam[c] + alpha * dx[3 + c];
          mr = system(sig_new, lam_new, r_new, &Jbuf[1 - cur]);
          if (mr.first <= (T(1) - T(1e-4) * alpha) * merit || mr.second <= tol_f) break;
          alpha /= T(2);
        }
        // an active set without a solution stalls the line search: give it up early
        stalled = alpha < T(1e-3) ? stalled + 1 : 0;
        if (stalled >= 3 || !all_finite(sig_new)) break;
        sig = sig_new;
        for (int c = 0; c < k; ++c) lam[c] = lam_new[c];
        r = r_new;
        cur = 1 - cur;
        merit = mr.first;
        res = mr.second;
      }
      if (!converged) return false;
      warm[mask] = true;
      warm_sig[mask] = sig;
      for (int c = 0; c < k; ++c) warm_lam[mask][idx[c]] = lam[c];
      bool ok = sig[0] >= sig[1] - tol_f && sig[1] >= sig[2] - tol_f;
      for (int c = 0; c < k; ++c)
        if (lam[c] < -tol_l * ls) ok = false;
      const T phi = std::max(f0_last, T(0)); // the last system() call was at sig
      for (int i = 0; i < n && ok; ++i)
        if (!(mask & (1u << i))) {
          T fi;
          if (i == 0) {
            fi = yield_traits<Y>::smooth_yield_value(y, sig);
          } else {
            const auto p = yield_traits<Y>::plane(y, i - 1);
            fi = p.normal.dot(sig) - p.offset;
          }
          if (fi > phi + tol_f) ok = false;
        }
      if (!ok) return false;
      out.stress = sig;
      out.overstress = phi;
      out.active = mask;
      if (want_Q) {
        // d x / d sigma_tr = J^-1 [I; 0]: the top block is Q
        Eigen::Matrix<T, 3 + n, 3> X = Eigen::Matrix<T, 3 + n, 3>::Zero();
        X.template topRows<3>().setIdentity();
        if (active_set_solve<T, 3 + n, 3>(Jbuf[cur], X, m, 3)) out.Q = X.template topRows<3>();
      }
      if constexpr (sensitivity) {
        // d x / dq = -J^-1 dr/dq: the flow does not depend on q, so only the f rows have a term
        constexpr int nq = decltype(sens->stress_by_internal)::ColsAtCompileTime;
        const auto dfdq = sens->part_derivatives(sig);
        const T dPhi = f0_last < T(0) ? T(1) : inel.overstress_derivative(f0_last);
        Eigen::Matrix<T, 3 + n, nq> X = Eigen::Matrix<T, 3 + n, nq>::Zero();
        X.row(3) = -(dPhi / (T(1) + eta / ls)) * dfdq.row(idx[0]);
        for (int c = 1; c < k && c < n; ++c) X.row(3 + c) = dfdq.row(idx[0]) - dfdq.row(idx[c]);
        sens->stress_by_internal.setZero();
        if (active_set_solve<T, 3 + n, nq>(Jbuf[cur], X, m, nq)) sens->stress_by_internal = X.template topRows<3>();
      }
      return true;
  };
  if (for_each_active_set<Y, n>(violated_mask(f_tr, tol_f, n), try_set)) return out;
  // The apex (a = 0 leaves the rounded cone a sharp tip that Newton cannot reach): a hydrostatic
  // return p = p_tr - K tr(g) Lambda with f(p, p, p) = phi, Phi(phi) = eta Lambda.
  {
    const auto F0 = y.smooth_yield(Vec3<T>::Zero());
    const T sf = F0.gradient.sum(), tg = yield_traits<Y>::smooth_potential(y, Vec3<T>::Zero()).gradient.sum();
    const T K = De.sum() / T(9);
    const T p_tr = trial.mean();
    if (sf > T(0) && tg > T(0)) {
      const T u = (p_tr + F0.value / sf) / (K * tg), w = T(1) / (sf * K * tg);
      if (u > T(0)) {
        const T phi = solve_overstress(inel, eta, u, w, tol_f, out.work.newton_iterations);
        const Vec3<T> sig = Vec3<T>::Constant((phi - F0.value) / sf);
        bool ok = true;
        for (int i = 0; i < np && ok; ++i) {
          const auto pl = yield_traits<Y>::plane(y, i);
          if (pl.normal.dot(sig) - pl.offset > phi + tol_f) ok = false;
        }
        if (ok) {
          out.stress = sig;
          out.overstress = phi;
          out.active = 1u;
          if (want_Q) {
            const T beta = eta > T(0) ? eta / (K * tg * sf * (inel.overstress_derivative(phi) + eta * w)) : T(0);
            out.Q = Mat3<T>::Constant(beta / T(3));
          }
          if constexpr (sensitivity) apex_sensitivity(*sens, inel, sig, phi, eta, sf, K * tg, 0);
          out.status = Status::ok;
          return out;
        }
      }
    }
  }
  // No strength at all on the hydrostatic axis (phi = 0 and c = 0 rounded to a line): the
  // deviator is removed, a documented fallback; the mean stress is lowered onto the planes (the
  // cap) where they cut the axis below it, if the surface is still a line there.
  {
    T p_fb = trial.mean();
    for (int i = 0; i < np; ++i) {
      const auto pl = yield_traits<Y>::plane(y, i);
      if (pl.normal.sum() > T(0)) p_fb = std::min(p_fb, pl.offset / pl.normal.sum());
    }
    const auto F0 = y.smooth_yield(Vec3<T>::Constant(p_fb));
    if (F0.value <= tol_f && (p_fb == trial.mean() || F0.value >= -tol_f)) {
      out.stress = Vec3<T>::Constant(p_fb);
      out.overstress = T(0);
      out.active = 1u;
      if (want_Q) out.Q = Mat3<T>::Constant(p_fb == trial.mean() ? T(1) / T(3) : T(0)); // on the cap: p fixed
      out.status = Status::degenerate;
      bool ok = true;
      for (int i = 0; i < np && ok; ++i) {
        const auto pl = yield_traits<Y>::plane(y, i);
        if (pl.normal.dot(out.stress) - pl.offset > tol_f) ok = false;
      }
      if (ok) return out;
    }
  }
  out.status = Status::not_converged;
  return out;
}

} // namespace icefrac::detail
