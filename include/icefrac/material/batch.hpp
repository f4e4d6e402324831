#pragma once
// update_batch: Material::update (or update_with_tangent) over N material points held by the
// caller as structure-of-arrays, vectorised across points with std::experimental::simd (GCC 12,
// the native width: 2 doubles or 4 floats with SSE2). What runs in SIMD lanes is what most
// points of a host's step do: the elastic predictor sigma_tr = sigma + D d eps (seed 000 eq 1),
// the NaN/Inf guard, and the yield check F(sigma_tr) <= 0 (seed 000 eq 4 with the cap), first
// by the circumscribed cone of every plane, then, for the lanes between it and the inscribed
// cone that lie nearer the inside, exactly from the principal values of the trigonometric
// closed form (core/invariants.hpp). A lane is declared elastic only when its F is
// below -tol, tol far above the rounding of either path's F; every other lane (plastic, near the
// surface, near a Lode corner where the closed form deflates, non-finite, explicit integrators,
// rounded surfaces) runs the scalar update, except the plastic lanes that return to the main
// plane of the sharp Mohr-Coulomb pyramid, to one of its edges or to the cap after it, which stay
// in lanes without the tangent (material/batch_plane.hpp). So every result is the scalar path's, bit for bit: lanes compute
// with the scalar operation sequence (tests/material/batch.cpp).
// Per block of 64 points, a SIMD pass writes every lane as elastic and marks the others, then a
// scalar pass overwrites the marked points, read from and written to their arrays directly (no
// result buffer, no tangent built unless asked): the batch costs the scalar update of those
// points plus the SIMD pass (bench/batch_profile.cpp, docs/performance.md).
#include "icefrac/core/invariants.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/elastic/isotropic.hpp"
#include "icefrac/material.hpp"
#include "icefrac/material/batch_plane.hpp"

#include <experimental/simd>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

namespace icefrac {

/// Material states of n points as arrays (component k of point i at stress[k][i]), caller-owned.
template <class T> struct StateArrays {
  T* stress[6]{};                          ///< sigma, Mandel [Pa]
  T* plastic_strain[6]{};                  ///< eps_vp, Mandel [-]
  T* equivalent_plastic_strain = nullptr; ///< [-]
};

/// Strain increments and time steps of n points.
template <class T> struct IncrementArrays {
  const T* strain[6]{};   ///< d eps, Mandel [-]
  const T* dt = nullptr;  ///< per point [s]; nullptr: every point uses `dt_all`
  T dt_all = T(0);        ///< [s]
};

/// Outputs of n points; nullptr fields are not written (status is required).
template <class T> struct ResultArrays {
  Status* status = nullptr;
  UpdateWork* work = nullptr;
  T* dissipation = nullptr; ///< [J/m^3]
  bool* plastic = nullptr;
  T* tangent = nullptr; ///< entry (r, c) of point i at tangent[(6 r + c) stride + i] [Pa]
  /// stride of the tangent's entries [values], >= n; 0: n. Where n sizeof(T) is a multiple of
  /// 4 KiB a stride of n puts the 36 entries of one point into one L1 cache set (so do component
  /// arrays of the state laid out back to back): pad by a cache line, 64 / sizeof(T) values.
  std::size_t tangent_stride = 0;
};

namespace detail {

namespace stdx = std::experimental;

/// What the SIMD lanes replicate: isotropic elasticity, and either no inelastic part or the
/// implicit return to a surface of planes only.
template <class Elastic, class Inelastic, class Integrator> constexpr bool batch_vectorised() noexcept {
  using T = typename Elastic::scalar_type;
  if constexpr (!std::is_same_v<Elastic, IsotropicElastic<T>>) return false;
  else if constexpr (std::is_void_v<Inelastic>) return true;
  else if constexpr (!std::is_same_v<Integrator, ImplicitReturn>) return false;
  else return !Inelastic::yield_type::has_smooth_part;
}

/// Whether plastic lanes that return to the main Mohr-Coulomb plane or an edge stay in SIMD lanes
/// (material/batch_plane.hpp): the sharp pyramid, with or without the cap, and Phi = F. With the
/// main plane alone, 2 lanes (double in 16-byte vectors) cost more than they saved; with the
/// edges and the cap too (444 of the 512 plastic points of the benchmarks' mixed batch return
/// to one of them by the scalar path's own count) 2 lanes save as well (docs/performance.md).
template <class Elastic, class Inelastic, class Integrator> constexpr bool batch_plane_lanes() noexcept {
  using T = typename Elastic::scalar_type;
  if constexpr (!batch_vectorised<Elastic, Inelastic, Integrator>() || std::is_void_v<Inelastic>) return false;
  else
    return principal_lanes_exact && std::experimental::native_simd<T>::size() >= 2 &&
           has_mohr_coulomb_regions<typename Inelastic::yield_type> && linear_overstress<Inelastic>;
}

/// The planes of a principal surface with their cones about the hydrostatic axis, as SIMD
/// constants. With p the sorted principal values, n . p = mean(n) I1 + dev n . dev p and
/// |dev p| = sqrt(2 J2), so F <= max_i (mean(n_i) I1 + |dev n_i| sqrt(2 J2) - offset_i) (the
/// circumscribed cone); and for a plane whose normal is itself sorted (n_1 >= n_2 >= n_3, dev n
/// inside the sextant of p) the angle between dev n and dev p is below 60 degrees, so dev n .
/// dev p is at least its value at the nearer sextant edge, the triaxial compression (1, 1, -2)
/// or extension (2, -1, -1) direction: F >= mean(n) I1 + min(n . e_TC, n . e_TE) sqrt(2 J2) -
/// offset (the inscribed cone). Planes that differ by a permutation share a cone: the lists
/// keep each cone once (Mohr-Coulomb with the cap: 2 of 6).
template <class V, int N> struct BatchPlanes {
  using T = typename V::value_type;
  struct Cone {
    V mean, radius, offset; // bound = mean * I1/3 + radius * sqrt(J2) - offset
  };
  Cone outer[N], inner[N];
  int outer_count = 0, inner_count = 0;
  V normal[N][3], offset[N];
  T offset_max = 0;
  template <class Y> explicit BatchPlanes(const Y& y) noexcept {
    const Vec3<T> e_tc = Vec3<T>(1, 1, -2) / std::sqrt(T(6)), e_te = Vec3<T>(2, -1, -1) / std::sqrt(T(6));
    T outer_seen[N][3], inner_seen[N][3];
    auto add = [](Cone* list, T (*seen)[3], int& count, T m, T r, T o) {
      for (int c = 0; c < count; ++c)
        if (seen[c][0] == m && seen[c][1] == r && seen[c][2] == o) return;
      seen[count][0] = m;
      seen[count][1] = r;
      seen[count][2] = o;
      list[count++] = Cone{V(m), V(r), V(o)};
    };
    for (int i = 0; i < N; ++i) {
      const auto pl = yield_traits<Y>::plane(y, i);
      for (int k = 0; k < 3; ++k) normal[i][k] = V(pl.normal[k]);
      offset[i] = V(pl.offset);
      offset_max = std::max(offset_max, std::abs(pl.offset));
      const T m = pl.normal.sum();
      add(outer, outer_seen, outer_count, m, (pl.normal - Vec3<T>::Constant(pl.normal.mean())).norm() * sqrt2<T>, pl.offset);
      if (pl.normal[0] >= pl.normal[1] && pl.normal[1] >= pl.normal[2])
        add(inner, inner_seen, inner_count, m, std::min(pl.normal.dot(e_tc), pl.normal.dot(e_te)) * sqrt2<T>, pl.offset);
    }
  }
  /// max over the cones of a list at mean stress I1/3 and sqrt(J2)
  [[gnu::always_inline]] static V max_cone(const Cone* list, int count, const V& mean, const V& sq) noexcept {
    V b = V(-std::numeric_limits<T>::infinity());
    for (int c = 0; c < count; ++c) b = stdx::max(b, list[c].mean * mean + list[c].radius * sq - list[c].offset);
    return b;
  }
};

template <class V> struct BatchPlanes<V, 0> {
  template <class Y> explicit BatchPlanes(const Y&) noexcept {}
};

/// Entry (r, c) of m to t[(6 r + c) n], the strided tangent layout of ResultArrays (n its stride).
template <class T> void store_tangent(T* t, std::size_t n, const Mat6<T>& m) noexcept {
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c, t += n) *t = m(r, c);
}

/// batch_elastic's lanes near the surface: F <= -tol from the closed-form principal values, by
/// principal_values' own code on the lanes (core/invariants.hpp: j2_of, j3_of, trig_roots on the
/// deviator scaled by its largest component). Lanes where principal_values takes another branch
/// (the pair near a Lode corner, a deviator below the smallest normal number or one rebuilt from
/// differences) are left to the scalar update unless the cone decides them.
template <class V, int N>
[[gnu::noinline]] typename V::mask_type near_elastic(const BatchPlanes<V, N>& planes, const V (&trial)[6], const V& mean, const V& tol,
                                                     const typename V::mask_type& near) noexcept {
  using T = typename V::value_type;
  using Mask = typename V::mask_type;
  using P = BatchPlanes<V, N>;
  const auto [s, scale, p, scaled] = scaled_deviator_lanes(trial);
  const V j2 = j2_of<V, T>(s);
  // the cone again, from the scaled J2 (tiny and hydrostatic lanes)
  const V bound = P::max_cone(planes.outer, planes.outer_count, mean, stdx::sqrt(j2) * scale);
  Mask decided = near && bound <= -tol;
  const V j3 = j3_of<V, T>(s);
  const Mask has_dev = scale > V(T(0)) && j2 > V(T(0));
  const auto r = trig_roots<V, T>(stdx::max(j2, V(std::numeric_limits<T>::min())), j3);
  const V half_gap = r.sq * stdx::sqrt(stdx::max(r.sin2a, V(T(0))));
  const Mask iso_min = j3 <= V(T(0));
  V p0 = V(T(0.5)) * r.mu + half_gap, p1 = V(T(0.5)) * r.mu - half_gap, p2 = -r.mu;
  stdx::where(!iso_min, p0) = r.mu;
  stdx::where(!iso_min, p1) = half_gap - V(T(0.5)) * r.mu;
  stdx::where(!iso_min, p2) = -V(T(0.5)) * r.mu - half_gap;
  p0 = p0 * scale + p;
  p1 = p1 * scale + p;
  p2 = p2 * scale + p;
  V F = V(-std::numeric_limits<T>::infinity());
  for (int i = 0; i < N; ++i)
    F = stdx::max(F, planes.normal[i][0] * p0 + planes.normal[i][1] * p1 + planes.normal[i][2] * p2 - planes.offset[i]);
  const Mask closed_form = has_dev && scaled && r.sin2a >= V(separated_pair<T>);
  decided = decided || (near && closed_form && F <= -tol);
  return decided;
}

/// The lanes whose trial stress is proven elastic, F(trial) <= -tol with tol = 1024 eps (sum |trial_k|
/// + max |offset|), far above the rounding of either path's F, so that the scalar update would
/// call them elastic too. First the circumscribed cone, from the unscaled J2: an overflow (J2 =
/// +inf) or an underflow (J2 < min/eps, where the terms lost could exceed eps J2) leaves the lane
/// undecided. Lanes the cones place nearer the outside (mid-point of the inscribed and the
/// circumscribed bound > 0) go to the scalar update as they are. Only the others, near the
/// surface (or tiny, or hydrostatic), take the exact F from the principal values of the trigonometric closed form (core/invariants.hpp) of the
/// deviator scaled by its largest component; near a Lode corner, where the closed form
/// deflates, they are left to the scalar update, which decides with its own principal solve.
template <class V, int N>
[[gnu::always_inline]] inline typename V::mask_type batch_elastic(const BatchPlanes<V, N>& planes, const V (&trial)[6],
                                                                  const V& stress_magnitude) noexcept {
  using T = typename V::value_type;
  using Mask = typename V::mask_type;
  using P = BatchPlanes<V, N>;
  // with S = sum |trial_k| finite (lanes where it is not are refused by the caller's mask), the
  // deviator's components and their differences are at most S: finite; squares may reach +inf
  const V mean = (trial[0] + trial[1] + trial[2]) * V(T(1) / T(3));
  const V d0 = trial[0] - mean, d1 = trial[1] - mean, d2 = trial[2] - mean;
  const V a = d0 - d1, b = d1 - d2, c = d2 - d0;
  const V j2 = (a * a + b * b + c * c) * V(T(1) / T(6)) + (trial[3] * trial[3] + trial[4] * trial[4] + trial[5] * trial[5]) * V(T(0.5));
  const V sq = stdx::sqrt(j2); // sqrt(J2) [Pa]
  const V tol = V(T(1024) * std::numeric_limits<T>::epsilon()) * (stress_magnitude + V(planes.offset_max));
  const Mask resolved = j2 >= V(std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon()) && j2 <= V(std::numeric_limits<T>::max());
  V bound = P::max_cone(planes.outer, planes.outer_count, mean, sq);
  const Mask elastic = resolved && bound <= -tol;
  if (stdx::all_of(elastic)) return elastic;
  // between the cones: the closed form below costs about what the scalar update of one near
  // point does, so it runs only for lanes likely elastic, the mid-point of the cones <= 0
  // (routing only: a lane left to the scalar update gets the same result)
  const V lower = P::max_cone(planes.inner, planes.inner_count, mean, sq);
  const Mask near = !elastic && !(resolved && (lower + bound) > V(T(0)));
  if (stdx::none_of(near)) return elastic;
  return elastic || near_elastic(planes, trial, mean, tol, near);
}

} // namespace detail

/// Updates points [0, n): out = mat.update(in, increment, dt) point by point, with the tangent
/// when res.tangent is set. A field of `out` may alias the same field of `in` (in-place update;
/// an aliased plastic strain is then rewritten at elastic points only with its own value); fields must not overlap
/// otherwise.
template <class Elastic, class Inelastic, class Integrator>
void update_batch(const Material<Elastic, Inelastic, Integrator>& mat, std::size_t n, const StateArrays<typename Elastic::scalar_type>& in,
                  const IncrementArrays<typename Elastic::scalar_type>& inc, const StateArrays<typename Elastic::scalar_type>& out,
                  const ResultArrays<typename Elastic::scalar_type>& res) noexcept {
  using T = typename Elastic::scalar_type;
  using M = Material<Elastic, Inelastic, Integrator>;
  static_assert(M::State::internal_count == 0,
                "update_batch: StateArrays hold no internal variables; a hardening material updates point by point");
  constexpr bool is_elastic_only = std::is_void_v<Inelastic>;

  const std::size_t tangent_stride = res.tangent_stride ? res.tangent_stride : n;
  // one point through the scalar update, read and written in place of its arrays
  auto scalar_point = [&](std::size_t i) {
    typename M::State s;
    for (int k = 0; k < 6; ++k) {
      s.stress[k] = in.stress[k][i];
      s.plastic_strain[k] = in.plastic_strain[k][i];
    }
    s.equivalent_plastic_strain = in.equivalent_plastic_strain[i];
    Sym6<T> de;
    for (int k = 0; k < 6; ++k) de[k] = inc.strain[k][i];
    const T dt = inc.dt ? inc.dt[i] : inc.dt_all;
    auto store = [&](const UpdateResult<T>& r) {
      for (int k = 0; k < 6; ++k) {
        out.stress[k][i] = r.state.stress[k];
        out.plastic_strain[k][i] = r.state.plastic_strain[k];
      }
      out.equivalent_plastic_strain[i] = r.state.equivalent_plastic_strain;
      res.status[i] = r.status;
      if (res.work) res.work[i] = r.work;
      if (res.dissipation) res.dissipation[i] = r.dissipation;
      if (res.plastic) res.plastic[i] = r.plastic;
    };
    if (res.tangent) {
      const auto r = mat.update_with_tangent(s, de, dt);
      store(r);
      detail::store_tangent(res.tangent + i, tangent_stride, r.tangent);
    } else {
      store(mat.update(s, de, dt)); // no tangent built or zeroed
    }
  };

  std::size_t i0 = 0;
  if constexpr (detail::batch_vectorised<Elastic, Inelastic, Integrator>()) {
    namespace stdx = detail::stdx;
    using V = stdx::native_simd<T>;
    using Mask = typename V::mask_type;
    constexpr int W = int(V::size());
    const auto& el = mat.elastic();
    const T two_G = T(2) * el.shear(), lame = el.bulk() - T(2) * el.shear() / T(3); // as IsotropicElastic::stress_rate
    const Mat6<T> D = el.stiffness();
    T D_rows[36]; // entry (r, c) at 6 r + c, the tangent layout
    for (int rc = 0; rc < 36; ++rc) D_rows[rc] = D(rc / 6, rc % 6);
    constexpr int np = [] {
      if constexpr (is_elastic_only) return 0;
      else return Inelastic::yield_type::plane_count;
    }();
    const auto planes = [&] {
      if constexpr (is_elastic_only) return detail::BatchPlanes<V, 0>(0);
      else return detail::BatchPlanes<V, np>(mat.inelastic().yield());
    }();
    // the return to the main plane or an edge in lanes: not with the tangent (those lanes run the scalar update)
    constexpr bool plane_lanes = detail::batch_plane_lanes<Elastic, Inelastic, Integrator>();
    const auto plane_consts = [&] {
      if constexpr (plane_lanes) return detail::PlaneLanes<V, np>(mat.inelastic().yield(), mat.elastic());
      else return 0;
    }();
    const bool plane_usable = [&] {
      if constexpr (plane_lanes) return plane_consts.usable && !res.tangent;
      else return false;
    }();
    const V eta_all = [&] {
      if constexpr (is_elastic_only) return V(T(0));
      else return V(mat.inelastic().eta(inc.dt_all));
    }();
    // one dt for all: gamma dt = 0 (eta = inf) makes every finite point elastic, as in the scalar
    // update; per-point dt: such points go to the scalar update, which says so itself
    const bool rate_elastic = [&] {
      if constexpr (is_elastic_only) return false;
      else return !inc.dt && !(mat.inelastic().eta(inc.dt_all) < std::numeric_limits<T>::infinity());
    }();
    const bool aliased_plastic = out.plastic_strain[0] == in.plastic_strain[0] && out.plastic_strain[1] == in.plastic_strain[1] &&
                                 out.plastic_strain[2] == in.plastic_strain[2] && out.plastic_strain[3] == in.plastic_strain[3] &&
                                 out.plastic_strain[4] == in.plastic_strain[4] && out.plastic_strain[5] == in.plastic_strain[5] &&
                                 out.equivalent_plastic_strain == in.equivalent_plastic_strain;
    // the outputs in locals: stores through them cannot change where they point
    Status* const status_out = res.status;
    UpdateWork* const work_out = res.work;
    T* const dissipation_out = res.dissipation;
    bool* const plastic_out = res.plastic;
    T* const tangent_out = res.tangent;
    const bool aliased_stress = out.stress[0] == in.stress[0] || out.stress[1] == in.stress[1] || out.stress[2] == in.stress[2] ||
                                out.stress[3] == in.stress[3] || out.stress[4] == in.stress[4] || out.stress[5] == in.stress[5];
    // one dt for all that the scalar update refuses: every point goes there
    const bool dt_all_ok = inc.dt || (inc.dt_all - inc.dt_all == T(0) && (is_elastic_only || inc.dt_all >= T(0)));
    // Blocks of 64 points in two passes: the SIMD pass writes every lane as elastic (the stress
    // of a lane only where it is elastic when the stress is updated in place: a scalar lane still
    // has to read it) and marks the others, then the scalar pass overwrites the marked points.
    constexpr std::size_t block = 64;
    const std::size_t n_vector = dt_all_ok ? n - n % std::size_t(W) : 0;
    for (; i0 < n_vector;) {
      const std::size_t b0 = i0, b1 = std::min(b0 + block, n_vector);
      std::uint64_t scalar_points = 0; // bit i - b0
      for (; i0 < b1; i0 += std::size_t(W)) {
        const std::size_t i = i0;
        V trial[6];
        { // sigma_tr = sigma + (2G d eps + lambda tr(d eps) 1), the scalar operation order
          V de[6];
          for (int k = 0; k < 6; ++k) de[k].copy_from(inc.strain[k] + i, stdx::element_aligned);
          const V tr = de[0] + de[1] + de[2];
          for (int k = 0; k < 6; ++k) {
            V sig;
            sig.copy_from(in.stress[k] + i, stdx::element_aligned);
            V inc_k = V(two_G) * de[k];
            if (k < 3) inc_k += V(lame) * tr;
            trial[k] = sig + inc_k;
          }
        }
        // a finite sum of magnitudes: no NaN or Inf, and no overflow in Material's own output check
        // (the sum of the new state in any order); dt only needs to be finite. The plastic strains
        // too: even Material<Elastic>, which carries them unread, refuses them non-finite.
        V stress_magnitude = stdx::abs(trial[0]);
        for (int k = 1; k < 6; ++k) stress_magnitude += stdx::abs(trial[k]);
        V magnitude = stress_magnitude;
        V pe[6], eq;
        for (int k = 0; k < 6; ++k) {
          pe[k].copy_from(in.plastic_strain[k] + i, stdx::element_aligned);
          magnitude += stdx::abs(pe[k]);
        }
        eq.copy_from(in.equivalent_plastic_strain + i, stdx::element_aligned);
        magnitude += stdx::abs(eq);
        V eta = eta_all;
        if (inc.dt) {
          V dt;
          dt.copy_from(inc.dt + i, stdx::element_aligned);
          magnitude += dt - dt;
          if constexpr (!is_elastic_only) {
            stdx::where(dt < V(T(0)), magnitude) = V(std::numeric_limits<T>::quiet_NaN());
            if constexpr (plane_lanes) { // Perzyna::eta per lane; RateIndependent's is 0
              if constexpr (!Inelastic::rate_independent) {
                const V gdt = V(mat.inelastic().fluidity()) * dt;
                eta = V(std::numeric_limits<T>::infinity());
                stdx::where(gdt > V(T(0)), eta) = V(T(1)) / gdt;
              }
            }
          }
        }
        const Mask finite = magnitude - magnitude == V(T(0)); // trial stress finite: stress and increment finite
        Mask elastic = finite;
        if constexpr (!is_elastic_only) {
          if (!rate_elastic && stdx::any_of(elastic)) elastic = elastic && detail::batch_elastic(planes, trial, stress_magnitude);
        }
        // lanes returned to the main plane or an edge: their stress replaces the trial, their plastic strain the input's
        Mask plane = Mask(false);
        detail::LaneSets<Mask> sets;
        V plane_diss(T(0));
        if constexpr (plane_lanes) {
          const Mask candidates = finite && !elastic;
          if (plane_usable && stdx::any_of(candidates)) {
            V sig[6], pe_new[6], eq_new, diss;
            plane = detail::plane_lanes(plane_consts, candidates, trial, eta, pe, eq, sig, pe_new, eq_new, diss, &sets);
            if (stdx::any_of(plane)) {
              stdx::where(plane, plane_diss) = diss;
              for (int k = 0; k < 6; ++k) {
                stdx::where(plane, trial[k]) = sig[k];
                stdx::where(plane, pe[k]) = pe_new[k];
              }
              stdx::where(plane, eq) = eq_new;
            }
          }
        }
        if (!aliased_plastic || stdx::any_of(plane)) {
          for (int k = 0; k < 6; ++k) pe[k].copy_to(out.plastic_strain[k] + i, stdx::element_aligned);
          eq.copy_to(out.equivalent_plastic_strain + i, stdx::element_aligned);
        }
        const Mask done = elastic || plane;
        const bool all_done = stdx::all_of(done);
        if (all_done || !aliased_stress) {
          for (int k = 0; k < 6; ++k) trial[k].copy_to(out.stress[k] + i, stdx::element_aligned);
        } else {
          for (int l = 0; l < W; ++l)
            if (done[l])
              for (int k = 0; k < 6; ++k) out.stress[k][i + std::size_t(l)] = trial[k][l];
        }
        std::fill_n(status_out + i, W, Status::ok);
        if (work_out) std::fill_n(work_out + i, W, UpdateWork{});
        if (dissipation_out) plane_diss.copy_to(dissipation_out + i, stdx::element_aligned);
        if (plastic_out) std::fill_n(plastic_out + i, W, false);
        if (stdx::any_of(plane))
          for (int l = 0; l < W; ++l)
            if (plane[l]) {
              // the sets the scalar return tries (the guess, the main plane, an edge or the cap), no Newton step
              if (work_out) work_out[i + std::size_t(l)] = UpdateWork{sets.tried(l), 0, 0};
              if (plastic_out) plastic_out[i + std::size_t(l)] = true;
            }
        if (tangent_out)
          for (int rc = 0; rc < 36; ++rc) V(D_rows[rc]).copy_to(tangent_out + std::size_t(rc) * tangent_stride + i, stdx::element_aligned);
        if (!all_done)
          for (int l = 0; l < W; ++l)
            if (!done[l]) scalar_points |= std::uint64_t(1) << (i - b0 + std::size_t(l));
      }
      for (; scalar_points; scalar_points &= scalar_points - 1) scalar_point(b0 + std::size_t(std::countr_zero(scalar_points)));
    }
  }
  for (std::size_t i = i0; i < n; ++i) scalar_point(i); // the tail, and every point of a scalar-only material
}

} // namespace icefrac
