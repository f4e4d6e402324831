// update_batch against Material::update point by point: every output bit for bit (the SIMD
// lanes replicate the scalar elastic predictor's operation sequence and only declare a point
// elastic when its F is far below rounding; all other points run the scalar update), on a mixed
// batch of elastic, plastic, Lode-corner, near-surface, hydrostatic and non-finite points, with
// a point count that is not a multiple of the SIMD width, with and without the tangent, in place
// and out of place (in place with a padded tangent stride), for the sharp surface with the cap
// (vectorised; also cohesionless), the rounded surface and explicit Euler (scalar), and the
// elastic law alone. The points include huge stresses, whose J2 overflows in the SIMD check, and
// tiny ones, whose J2 underflows. The lanes that return to the main Mohr-Coulomb plane or to one
// of its edges (or, after it, the cap) are also compared with the scalar update directly, and must
// take nearly every point whose return is that plane alone or that edge or cap after it.
#include "support.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material/batch.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

using namespace icefrac;

namespace {
template <class T> struct SoA {
  std::vector<T> data;
  std::size_t n;
  explicit SoA(std::size_t n_, int fields) : data(n_ * std::size_t(fields)), n(n_) {}
  T* field(int k) { return data.data() + std::size_t(k) * n; }
};

/// Points like the benchmarks' mixed batch, plus the edge cases of the yield check.
template <class T> void batch_points(std::size_t n, std::vector<MaterialState<T>>& states, std::vector<Sym6<T>>& incs,
                                     const WithTensionCutoff<MohrCoulomb<T>>& y) {
  std::mt19937_64 rng(97);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  states.assign(n, MaterialState<T>{});
  incs.assign(n, Sym6<T>::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const double kind = u01(rng);
    Sym6<T>& s = states[i].stress;
    Sym6<T>& de = incs[i];
    de = test::random_sym6<T>(rng, T(1e-5));
    states[i].plastic_strain = test::random_sym6<T>(rng, T(1e-4));
    states[i].equivalent_plastic_strain = T(u01(rng) * 1e-3);
    if (kind < 0.35) { // elastic
      s = test::random_sym6<T>(rng, T(0.2e6));
      s.template head<3>().array() -= T(1e6);
      de *= T(0.05);
    } else if (kind < 0.55) { // general, mostly plastic
      s = test::random_sym6<T>(rng, T(3e6));
    } else if (kind < 0.75) { // a Lode corner inside or outside the surface, rotated
      const double p = -u01(rng) * 3e6, q = u01(rng) * 4e6;
      const Vec3<T> v = kind < 0.65 ? Vec3<T>(T(p), T(p), T(p - q)) : Vec3<T>(T(p + q), T(p), T(p));
      s = from_principal<T>(v, test::random_rotation<T>(rng));
      de *= T(0.01);
    } else if (kind < 0.9) { // within a few roundings of the surface: scale a state onto F = 0
      Sym6<T> d = test::random_sym6<T>(rng, T(1e6));
      d.template head<3>().array() -= T(2e6);
      // F(t d) is increasing along t past the apex side: bisect F(t d) = 0 for t in [0, 50]
      T lo = 0, hi = 50;
      for (int it = 0; it < 200; ++it) {
        const T mid = (lo + hi) / 2;
        (y.value(Sym6<T>(mid * d)) > T(0) ? hi : lo) = mid;
      }
      s = lo * d;
      de.setZero();
    } else if (kind < 0.93) { // the magnitudes' ends: J2 overflows, or underflows
      const double r = u01(rng);
      const T big = std::numeric_limits<T>::max() / T(r < 0.25 ? 8 : r < 0.5 ? 64 : 1024), tiny = std::numeric_limits<T>::min();
      s = test::random_sym6<T>(rng, T(1));
      s *= r < 0.5 ? big : r < 0.75 ? T(4) * tiny : T(1e6) * tiny / std::numeric_limits<T>::epsilon();
      de.setZero();
      if (r < 0.75) states[i].plastic_strain.setZero();
    } else if (kind < 0.95) { // hydrostatic
      s = Sym6<T>::Zero();
      s.template head<3>().setConstant(T(-u01(rng) * 1e7));
      if (kind < 0.92) de.setZero();
    } else { // non-finite input in one field
      const T bad = kind < 0.97 ? std::numeric_limits<T>::quiet_NaN() : std::numeric_limits<T>::infinity();
      const int where = int(u01(rng) * 4);
      if (where == 0) s[3] = bad;
      if (where == 1) de[1] = bad;
      if (where == 2) states[i].plastic_strain[0] = bad;
      if (where == 3) states[i].equivalent_plastic_strain = bad;
    }
  }
}

template <class T> bool same_bits(T a, T b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }
template <class R, class T> bool same_bits(const R& lane, T b) { return same_bits(T(lane), b); } // a SIMD lane

/// Runs update_batch and compares with the scalar update, point by point and bit for bit.
template <class T, class M> void check_batch(const M& mat, const std::vector<MaterialState<T>>& states,
                                              const std::vector<Sym6<T>>& incs, const std::vector<T>& dts, bool tangent,
                                              bool in_place) {
  const std::size_t n = states.size();
  // the in-place runs also take a padded tangent stride (ResultArrays::tangent_stride)
  const std::size_t tangent_stride = in_place ? n + 3 : n;
  SoA<T> in(n, 13), out(n, 13), de(n, 6), tan(tangent_stride, 36);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 6; ++k) {
      in.field(k)[i] = states[i].stress[k];
      in.field(6 + k)[i] = states[i].plastic_strain[k];
      de.field(k)[i] = incs[i][k];
    }
    in.field(12)[i] = states[i].equivalent_plastic_strain;
  }
  auto arrays = [](SoA<T>& a) {
    StateArrays<T> s;
    for (int k = 0; k < 6; ++k) {
      s.stress[k] = a.field(k);
      s.plastic_strain[k] = a.field(6 + k);
    }
    s.equivalent_plastic_strain = a.field(12);
    return s;
  };
  const StateArrays<T> sin = arrays(in), sout = in_place ? sin : arrays(out);
  IncrementArrays<T> inc;
  for (int k = 0; k < 6; ++k) inc.strain[k] = de.field(k);
  // one value for all points: IncrementArrays::dt_all (update_batch decides gamma dt = 0 once)
  const bool one_dt = std::all_of(dts.begin(), dts.end(), [&](T dt) { return same_bits(dt, dts[0]); });
  if (one_dt)
    inc.dt_all = dts[0];
  else
    inc.dt = dts.data();
  std::vector<Status> status(n);
  std::vector<UpdateWork> work(n, UpdateWork{-1, -1, -1});
  std::vector<T> diss(n);
  std::unique_ptr<bool[]> plastic(new bool[n]);
  ResultArrays<T> res{status.data(), work.data(), diss.data(), plastic.get(), tangent ? tan.field(0) : nullptr, in_place ? tangent_stride : 0};
  update_batch(mat, n, sin, inc, sout, res);
  int mismatches = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = mat.update_with_tangent(states[i], incs[i], dts[i]);
    const bool same_work = work[i].active_sets == r.work.active_sets && work[i].newton_iterations == r.work.newton_iterations &&
                           work[i].substeps == r.work.substeps;
    bool ok = status[i] == r.status && same_work && same_bits(diss[i], r.dissipation) &&
              plastic[i] == r.plastic && same_bits(sout.equivalent_plastic_strain[i], r.state.equivalent_plastic_strain);
    for (int k = 0; k < 6; ++k)
      ok = ok && same_bits(sout.stress[k][i], r.state.stress[k]) && same_bits(sout.plastic_strain[k][i], r.state.plastic_strain[k]);
    if (tangent)
      for (int rc = 0; rc < 36; ++rc) ok = ok && same_bits(tan.field(rc)[i], r.tangent(rc / 6, rc % 6));
    if (!ok) ++mismatches;
  }
  CHECK(mismatches == 0);
}
} // namespace

TEMPLATE_TEST_CASE("update_batch equals Material::update bit for bit", "[material][batch]", float, double) {
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const auto sharp = WithTensionCutoff(MohrCoulomb<T>(T(0.5e6), deg(T(30))), T(0.6e6));
  const auto round = WithTensionCutoff(MohrCoulomb<T, AbboSloan>(T(0.5e6), deg(T(30)), Rounding<T>{deg(T(25)), T(0.05e6)}), T(0.6e6));
  std::vector<MaterialState<T>> states;
  std::vector<Sym6<T>> incs;
  const std::size_t n = 1003; // not a multiple of any SIMD width
  batch_points<T>(n, states, incs, sharp);
  std::mt19937_64 rng(5);
  std::vector<T> dts(n);
  for (auto& dt : dts) { // mostly 1 ms; some 0 (gamma dt = 0: elastic), some negative (refused)
    const double r = std::uniform_real_distribution<double>(0, 1)(rng);
    dt = r < 0.9 ? T(1e-3) : r < 0.97 ? T(0) : T(-1);
  }
  for (bool tangent : {false, true})
    for (bool in_place : {false, true}) {
      INFO("tangent " << tangent << " in place " << in_place);
      check_batch<T>(Material(el, Perzyna(sharp, T(1e-7))), states, incs, dts, tangent, in_place);
      check_batch<T>(Material(el, RateIndependent(sharp)), states, incs, dts, tangent, in_place);
      check_batch<T>(Material(el, Perzyna(MohrCoulomb<T>(T(0.5e6), deg(T(30))), T(1e-7))), states, incs, dts, tangent, in_place);
      // cohesionless (no offset in the yield check's tolerance, only the stress)
      check_batch<T>(Material(el, Perzyna(MohrCoulomb<T>(T(0), deg(T(30))), T(1e-7))), states, incs, dts, tangent, in_place);
      check_batch<T>(Material(el, Perzyna(round, T(1e-7))), states, incs, dts, tangent, in_place);
      check_batch<T>(Material(el, Perzyna(sharp, T(1e-7)), ExplicitEuler{4}), states, incs, dts, tangent, in_place);
      check_batch<T>(Material(el), states, incs, dts, tangent, in_place);
      for (const T dt : {T(1e-3), T(0), T(-1), std::numeric_limits<T>::quiet_NaN()}) { // one dt for all
        INFO("dt_all " << dt);
        const std::vector<T> one(n, dt);
        check_batch<T>(Material(el, Perzyna(sharp, T(1e-7))), states, incs, one, tangent, in_place);
        check_batch<T>(Material(el), states, incs, one, tangent, in_place);
      }
    }
}

TEMPLATE_TEST_CASE("update_batch with one dt for every point and a single point", "[material][batch]", float, double) {
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const Material mat(el, Perzyna(WithTensionCutoff(MohrCoulomb<T>(T(0.5e6), deg(T(30))), T(0.6e6)), T(1e-7)));
  MaterialState<T> s;
  s.stress << T(-1e6), T(-1.1e6), T(-0.9e6), T(1e4), T(0), T(0);
  const Sym6<T> d = Sym6<T>::Constant(T(1e-7));
  T st[6], pe[6] = {}, eq = 0, de[6];
  for (int k = 0; k < 6; ++k) {
    st[k] = s.stress[k];
    de[k] = d[k];
  }
  StateArrays<T> a;
  IncrementArrays<T> inc;
  for (int k = 0; k < 6; ++k) {
    a.stress[k] = st + k;
    a.plastic_strain[k] = pe + k;
    inc.strain[k] = de + k;
  }
  a.equivalent_plastic_strain = &eq;
  inc.dt_all = T(1e-3);
  Status status = Status::not_converged;
  update_batch(mat, 1, a, inc, a, ResultArrays<T>{&status});
  const auto r = mat.update(s, d, T(1e-3));
  CHECK(status == r.status);
  for (int k = 0; k < 6; ++k) CHECK(same_bits(st[k], r.state.stress[k]));
}

TEMPLATE_TEST_CASE("update_batch main-plane, edge and cap lanes equal the scalar return bit for bit", "[material][batch]", float, double) {
  using T = TestType;
  using V = std::experimental::native_simd<T>;
  constexpr int W = int(V::size());
  if constexpr (!detail::principal_lanes_exact) {
    WARN("Eigen's summation order of this vector width is not the one the lanes replicate: the lanes are off");
  } else {
    const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
    const auto y = WithTensionCutoff(MohrCoulomb<T>(T(0.5e6), deg(T(30))), T(0.6e6));
    const MohrCoulomb<T> shear(T(0.5e6), deg(T(30))); // y's main plane
    const Mat3<T> De = detail::principal_stiffness(el.bulk(), el.shear());
    auto check = [&](const auto& inel, const char* what) {
      INFO(what);
      const Material mat(el, inel);
      const detail::PlaneLanes<V, 6> c(y, el);
      REQUIRE(c.usable);
      REQUIRE(c.edge[0].usable);
      REQUIRE(c.edge[1].usable);
      REQUIRE(c.cap_usable);
      std::vector<MaterialState<T>> states;
      std::vector<Sym6<T>> incs;
      batch_points<T>(4096, states, incs, y);
      const T dt = T(1e-3);
      const T eta = inel.eta(dt);
      int taken = 0, one_plane = 0, second = 0, taken_second = 0, wrong = 0, taken_other = 0, wrong_kind = 0;
      for (std::size_t i0 = 0; i0 + W <= states.size(); i0 += W) {
        V trial[6], pe[6], eq, sig[6], pe_new[6], eq_new, diss;
        typename V::mask_type candidates(true);
        detail::LaneSets<typename V::mask_type> sets;
        bool main_violated[W];
        Sym6<T> trials[W];
        for (int l = 0; l < W; ++l) {
          const auto& s = states[i0 + l];
          const Sym6<T> t = s.stress + el.stress_increment(incs[i0 + l]);
          trials[l] = t;
          for (int k = 0; k < 6; ++k) {
            trial[k][l] = t[k];
            pe[k][l] = s.plastic_strain[k];
          }
          eq[l] = s.equivalent_plastic_strain;
          candidates[l] = t.allFinite() && s.plastic_strain.allFinite() && std::isfinite(s.equivalent_plastic_strain);
          main_violated[l] = candidates[l] && shear.principal_value(principal_values(t)) > T(0);
        }
        const auto take = detail::plane_lanes(c, candidates, trial, V(eta), pe, eq, sig, pe_new, eq_new, diss, &sets);
        for (int l = 0; l < W; ++l) {
          if (!candidates[l]) continue;
          const auto r = mat.update(states[i0 + l], incs[i0 + l], dt);
          // the set the scalar return ends on, and how it got there
          unsigned active = 0u;
          if (main_violated[l] && r.plastic && r.status == Status::ok) {
            const auto ret = detail::return_to_mohr_coulomb(y, inel, principal(trials[l]).values, De, eta, false);
            active = ret.work.newton_iterations == 0 ? ret.active : 0u;
          }
          const bool main_plane = active == 1u && r.work.newton_iterations == 0;
          // the walk's second set: an edge after the main plane, or the sigma_1 cap
          const bool on_second = (active == 3u || active == 5u || active == 8u) && r.work.newton_iterations == 0;
          one_plane += main_plane;
          second += on_second;
          if (!take[l]) continue;
          ++taken;
          taken_second += on_second;
          taken_other += !main_plane && !on_second;
          // update_batch's UpdateWork: the sets the scalar return tries, the guess among them
          wrong_kind += bool(sets.second[l]) != on_second || sets.tried(l) != r.work.active_sets;
          bool same = same_bits(eq_new[l], r.state.equivalent_plastic_strain) && same_bits(diss[l], r.dissipation);
          for (int k = 0; k < 6; ++k)
            same = same && same_bits(sig[k][l], r.state.stress[k]) && same_bits(pe_new[k][l], r.state.plastic_strain[k]);
          wrong += !same;
        }
      }
      CHECK(wrong == 0);
      CHECK(taken_other == 0);
      CHECK(wrong_kind == 0);
      // the lanes take nearly every point that returns to the main plane alone or, after it, to an
      // edge or the cap (not those at principal()'s rare branches)
      CHECK(taken - taken_second > 200);
      CHECK(taken - taken_second >= one_plane * 9 / 10);
      CHECK(taken_second > 100);
      CHECK(taken_second >= second * 9 / 10);
    };
    check(Perzyna(y, T(1e-7)), "Perzyna");
    check(RateIndependent(y), "rate independent");
  }
}
