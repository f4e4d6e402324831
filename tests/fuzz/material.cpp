// libFuzzer harness: one Material update (sharp or rounded Mohr-Coulomb, with or without the
// tension cut-off, Perzyna or rate-independent, implicit or explicit, in 3D or through the plane-
// stress adapter; then a softening Mohr-Coulomb with its internal variable), parameters and
// inputs from the fuzzer's bytes, extremes included. Construction
// may refuse parameters (ParameterError); an update must keep the contract of contract.hpp.
#include "contract.hpp"
#include "input.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/material/plane_stress.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/softening_mohr_coulomb.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

#include <cmath>

using namespace icefrac;

namespace {
template <class T, int N> bool finite(const MaterialState<T, N>& s) {
  bool q = true;
  if constexpr (N > 0) q = s.internal.allFinite();
  return s.stress.allFinite() && s.plastic_strain.allFinite() && std::isfinite(s.equivalent_plastic_strain) && q;
}
template <class T> bool same_bits(T a, T b) { return a == b || (std::isnan(a) && std::isnan(b)); }
template <class T, int R> bool same_bits(const Eigen::Matrix<T, R, 1>& a, const Eigen::Matrix<T, R, 1>& b) {
  for (int k = 0; k < R; ++k)
    if (!same_bits(a[k], b[k])) return false;
  return true;
}
template <class T, int N> bool same(const MaterialState<T, N>& a, const MaterialState<T, N>& b) {
  bool q = true;
  if constexpr (N > 0) q = same_bits(a.internal, b.internal);
  return same_bits(a.stress, b.stress) && same_bits(a.plastic_strain, b.plastic_strain) &&
         same_bits(a.equivalent_plastic_strain, b.equivalent_plastic_strain) && q;
}

template <class T, class M> void drive(const M& mat, fuzz::Input& in, bool plane_stress) {
  typename M::State s;
  for (int k = 0; k < 6; ++k) s.stress[k] = T(in.decade(-3, 9));
  if (in.flag())
    for (int k = 0; k < 6; ++k) s.plastic_strain[k] = T(in.decade(-12, 0));
  if constexpr (M::State::internal_count > 0) s.internal[0] = T(in.decade(-12, 1));
  Sym6<T> de;
  for (int k = 0; k < 6; ++k) de[k] = T(in.decade(-14, 0));
  const T dt = T(in.flag() ? in.decade(-12, 6) : in.any());
  if (plane_stress) {
    s.stress[2] = s.stress[3] = s.stress[4] = T(0);
    const PlaneStress ps{mat};
    const auto r = ps.update(s, de, dt);
    if (succeeded(r.status)) {
      ICEFRAC_FUZZ_REQUIRE(finite(r.state) && r.tangent.allFinite() && std::isfinite(r.dissipation),
                           "plane stress: ok with non-finite output");
    } else {
      ICEFRAC_FUZZ_REQUIRE(same(r.state, s), "plane stress: refused step changed the state");
    }
    return;
  }
  if (in.flag()) {
    const auto r = mat.update_with_tangent(s, de, dt);
    if (succeeded(r.status)) {
      ICEFRAC_FUZZ_REQUIRE(finite(r.state) && r.tangent.allFinite() && std::isfinite(r.dissipation),
                           "update_with_tangent: ok with non-finite output");
    } else {
      ICEFRAC_FUZZ_REQUIRE(same(r.state, s), "update_with_tangent: refused step changed the state");
    }
  } else {
    const auto r = mat.update(s, de, dt);
    if (succeeded(r.status)) {
      ICEFRAC_FUZZ_REQUIRE(finite(r.state) && std::isfinite(r.dissipation), "update: ok with non-finite output");
    } else {
      ICEFRAC_FUZZ_REQUIRE(same(r.state, s), "update: refused step changed the state");
    }
  }
}

template <class T, class Y> void with_flow(const IsotropicElastic<T>& el, const Y& y, fuzz::Input& in, bool ps) {
  switch (in.choice(3)) {
  case 0: drive<T>(Material(el, Perzyna(y, T(in.decade(-20, 20)))), in, ps); break;
  case 1: drive<T>(Material(el, Perzyna(y, T(in.decade(-20, 20))), ExplicitEuler{1 + in.choice(20)}), in, ps); break;
  default: drive<T>(Material(el, RateIndependent(y)), in, ps); break;
  }
}

template <class T, class Y> void with_cutoff(const IsotropicElastic<T>& el, const Y& y, fuzz::Input& in, bool ps) {
  if (in.flag()) with_flow<T>(el, WithTensionCutoff(y, T(in.in(0.0, 5e6))), in, ps);
  else with_flow<T>(el, y, in, ps);
}

template <class T> void run(fuzz::Input& in) {
  // one read per statement: argument evaluation order differs between compilers, and a finding
  // must replay the same under GCC as under clang
  const T E = T(in.in(1e6, 2e10));
  const T nu = T(in.in(0.0, 0.49));
  const auto el = IsotropicElastic<T>::from_young_poisson(E, nu);
  const T c = T(in.in(0.0, 5e6));
  const T phi = T(in.in(0.0, 1.5));
  const bool ps = in.choice(4) == 0;
  if (in.flag()) {
    with_cutoff<T>(el, MohrCoulomb<T>(c, phi), in, ps);
  } else {
    const Rounding<T> r{T(in.in(0.0, 0.52)), T(in.in(0.0, 1e6))};
    with_cutoff<T>(el, MohrCoulomb<T, AbboSloan>(c, phi, r), in, ps);
  }
  if (ps) return;
  drive<T>(Material(el), in, false);
  // a softening pyramid: the Newton on kappa around the return, any slope the bytes give
  const T modulus = T(in.in(-1e10, 1e9));
  const T bound = modulus < T(0) ? T(in.in(0.0, 1.0)) * c : c;
  const SofteningMohrCoulomb<T, LinearHardening<T>> soft(LinearHardening<T>(c, modulus, bound), phi);
  with_flow<T>(el, soft, in, in.choice(4) == 0);
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::for_scalar(data, size, [](auto scalar, fuzz::Input& in) { run<decltype(scalar)>(in); });
}
