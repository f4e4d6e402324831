#pragma once
// The Abaqus/Standard UMAT entry point around any Material<> (also what CalculiX, MOOSE's
// AbaqusUMATStress and code_aster's UMAT interface call). One call is one increment of one
// integration point:
//   umat(material, STRESS, STATEV, DDSDDE, ..., KINC, CMNAME_length)   a material the host built
//   umat_from_props<Props>(STRESS, ..., KINC, CMNAME_length)           the material built from PROPS
// with Abaqus's argument list, every argument by pointer as Fortran passes it, and Abaqus's
// conventions:
//   - components in the order 11, 22, 33, 12, 13, 23; NDI = 3 with NSHR = 3 (3D) or NSHR = 1
//     (plane strain, axisymmetric: 11, 22, 33, 12; the 13 and 23 strains are zero, their
//     stresses are not returned). Plane stress (NDI = 2) is refused: wrap the material in
//     PlaneStress and map it yourself.
//   - STRAN, DSTRAN hold engineering shear strains (gamma_12 = 2 eps_12), STRESS tensor components;
//     the conversions are core/tensor.hpp's abaqus:: ones.
//   - DDSDDE(i, j) = d STRESS(i) / d DSTRAN(j), NTENS x NTENS, column-major (Fortran):
//     DDSDDE[i + j * NTENS]; the material's consistent tangent (the elastic one after an elastic
//     step).
//   - a return that does not converge (or NaN/Inf input) leaves STRESS and STATEV as they came,
//     writes the elastic stiffness to DDSDDE (so a host assembling before it reads PNEWDT sees
//     finite numbers) and asks for a smaller increment: PNEWDT = min(PNEWDT, cutback).
//   - SSE = the elastic energy density at the new stress [J/m^3]; the step's dissipation
//     sigma : d eps_vp is added to SCD (creep) for a rate-dependent (Perzyna) law and to SPD for
//     a rate-independent one. RPL, DDSDDT, DRPLDE, DRPLDT are zero (no thermal coupling).
//   - TIME, TEMP, DTEMP, PREDEF, DPRED, CMNAME, COORDS, CELENT, DFGRD0, DFGRD1, NOEL, NPT, LAYER,
//     KSPT, JSTEP, KINC are not read. DTIME is the step dt [s] of the rate law.
//
// STATEV (NSTATV >= statev_count_of<M>: 13 plus the yield surface's internal variables, DEPVAR
// 13 for a perfectly plastic law) is the material state packed by adapters/pack.hpp, 1-based as
// the deck sees it:
//   STATEV(1..6)   the stress in Mandel order (11, 22, 33, sqrt2 23, sqrt2 13, sqrt2 12) [Pa]:
//                  written at the end of the increment for output and restart only; on entry
//                  the host's STRESS is the stress (Abaqus has already rotated it for NLGEOM).
//   STATEV(7..12)  the viscoplastic strain eps_vp, Mandel order [-]; on entry it is rotated by
//                  DROT (eps_vp <- DROT eps_vp DROT^T, skipped when DROT is the identity, as in
//                  a small-strain step), as Abaqus leaves tensor state variables to the UMAT.
//   STATEV(13)     the equivalent viscoplastic strain int sqrt(2/3 d eps_vp : d eps_vp) [-].
//   STATEV(14..)   a hardening surface's internal variables q (SofteningMohrCoulomb: kappa [-]).
// Slots beyond those are left alone.
//
// Thread safety: the material is const and holds no scratch; a call reads and writes only its
// arguments, so a host may call it from many threads at once for different points.
//
// Bad input that is not a hot-update matter (NDI, NSHR, NTENS, NSTATV, PROPS) throws
// ParameterError naming it. A Fortran host cannot catch it: the exported umat_ of examples/umat
// prints the message and exits non-zero, as Abaqus' own XIT would.
#include "icefrac/adapters/pack.hpp"
#include "icefrac/concepts/material.hpp"
#include "icefrac/concepts/tangent_material.hpp"
#include "icefrac/core/angle.hpp"
#include "icefrac/core/error.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/elastic/isotropic.hpp"
#include "icefrac/material.hpp"
#include "icefrac/viscoplastic/perzyna.hpp"
#include "icefrac/yield/mohr_coulomb.hpp"
#include "icefrac/yield/tension_cutoff.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <span>
#include <string>
#include <type_traits>

namespace icefrac::umat {

inline constexpr int statev_count = 13; ///< DEPVAR of a perfectly plastic law: packed_size<MaterialState<T>>
/// DEPVAR of material M: its packed state, 13 plus the internal variables.
template <class M> inline constexpr int statev_count_of = int(packed_size<typename M::State>);
inline constexpr double cutback = 0.25; ///< PNEWDT on failure: Abaqus' own cutback after divergence

/// What a UMAT runs: a TangentMaterial whose elastic() law gives SSE and the fallback DDSDDE.
template <class M>
concept UmatMaterial = TangentMaterial<M> && requires(const M& m) {
  requires ElasticLaw<std::remove_cvref_t<decltype(m.elastic())>>;
};

/// What one call did, for hosts (and tests) that want more than PNEWDT says.
struct Outcome {
  Status status = Status::ok;
  UpdateWork work{}; ///< what the return took (active sets, Newton iterations, sub-steps)
  bool plastic = false;
};

namespace detail {

/// A rate-dependent inelastic law dissipates into SCD, a rate-independent one into SPD.
template <class M> constexpr bool creeps() {
  if constexpr (requires(const M& m) { m.inelastic(); })
    return !std::remove_cvref_t<decltype(std::declval<const M&>().inelastic())>::rate_independent;
  else
    return false;
}

/// NDI, NSHR, NTENS, NSTATV as this adapter supports them (ParameterError otherwise).
inline void check_sizes(int ndi, int nshr, int ntens, int nstatv, int needed) {
  check::require(ndi == 3, "NDI", ndi, "3 (3D, plane strain, axisymmetric; plane stress is not supported)");
  check::require(nshr == 3 || nshr == 1, "NSHR", nshr, "3 (3D) or 1 (plane strain, axisymmetric)");
  check::require(ntens == ndi + nshr, "NTENS", ntens, "NDI + NSHR");
  // snprintf, not std::to_string: libstdc++'s to_string brings a GNU-unique digit table, a second
  // global symbol of libicefrac_umat.so beside umat_ (examples/umat/check_exports.cmake)
  char range[96];
  std::snprintf(range, sizeof range, "[%d, inf) (DEPVAR %d: the packed material state)", needed, needed);
  check::require(nstatv >= needed, "NSTATV", nstatv, range);
}

/// The first n Abaqus components, the missing shears zero.
template <class T> Sym6<T> abaqus_vector(const double* v, int n) noexcept {
  Sym6<T> a = Sym6<T>::Zero();
  for (int k = 0; k < n; ++k) a[k] = static_cast<T>(v[k]);
  return a;
}

} // namespace detail

/// One increment of `material` with Abaqus's UMAT arguments (see the top of this header).
/// Throws ParameterError for unsupported NDI / NSHR / NTENS / NSTATV; never for the update itself.
template <UmatMaterial M>
Outcome umat(const M& material, double* STRESS, double* STATEV, double* DDSDDE, double* SSE, double* SPD, double* SCD,
             double* RPL, double* DDSDDT, double* DRPLDE, double* DRPLDT, const double* /*STRAN*/, const double* DSTRAN,
             const double* /*TIME*/, const double* DTIME, const double* /*TEMP*/, const double* /*DTEMP*/,
             const double* /*PREDEF*/, const double* /*DPRED*/, const char* /*CMNAME*/, const int* NDI, const int* NSHR,
             const int* NTENS, const int* NSTATV, const double* /*PROPS*/, const int* /*NPROPS*/,
             const double* /*COORDS*/, const double* DROT, double* PNEWDT, const double* /*CELENT*/,
             const double* /*DFGRD0*/, const double* /*DFGRD1*/, const int* /*NOEL*/, const int* /*NPT*/,
             const int* /*LAYER*/, const int* /*KSPT*/, const int* /*JSTEP*/, const int* /*KINC*/,
             std::size_t /*CMNAME_length*/) {
  using T = typename M::scalar_type;
  const int ntens = *NTENS;
  constexpr int nstatv = statev_count_of<M>;
  using State = typename M::State;
  detail::check_sizes(*NDI, *NSHR, ntens, *NSTATV, nstatv);

  // The state at the start of the increment: STRESS from the host, the rest from STATEV.
  State s = unpack<State>(std::span<const double, nstatv>(STATEV, nstatv));
  s.stress = abaqus::from_stress<T>(detail::abaqus_vector<T>(STRESS, ntens));
  const Mat3<T> R = Eigen::Map<const Eigen::Matrix3d>(DROT).cast<T>(); // DROT(3,3), column-major
  if (R != Mat3<T>::Identity()) // small strain: no rotation, and no rounding of the stored strain
    s.plastic_strain = from_matrix<T>(R * to_matrix<T>(s.plastic_strain) * R.transpose());
  const Sym6<T> de = abaqus::from_strain<T>(detail::abaqus_vector<T>(DSTRAN, ntens));

  const UpdateResultWithTangent<T, State::internal_count> r = material.update_with_tangent(s, de, static_cast<T>(*DTIME));

  *RPL = 0.0;
  *DRPLDT = 0.0;
  for (int k = 0; k < ntens; ++k) DDSDDT[k] = DRPLDE[k] = 0.0;
  const Mat6<T> C = abaqus::to_stiffness<T>(succeeded(r.status) ? r.tangent : material.elastic().stiffness());
  for (int j = 0; j < ntens; ++j)
    for (int i = 0; i < ntens; ++i) DDSDDE[i + j * ntens] = static_cast<double>(C(i, j));

  if (!succeeded(r.status)) { // STRESS, STATEV, SSE, SPD, SCD as they came
    *PNEWDT = std::min(*PNEWDT, cutback);
    return {r.status, r.work, false};
  }
  const Sym6<T> sigma = abaqus::to_stress<T>(r.state.stress);
  for (int k = 0; k < ntens; ++k) STRESS[k] = static_cast<double>(sigma[k]);
  pack(r.state, std::span<double, nstatv>(STATEV, nstatv));
  *SSE = static_cast<double>(material.elastic().energy_density(r.state.stress));
  (detail::creeps<M>() ? *SCD : *SPD) += static_cast<double>(r.dissipation);
  return {r.status, r.work, r.plastic};
}

/// A PROPS table: `count` constants, `names[k]` the meaning of PROPS(k + 1), and `make` the
/// material they build (ParameterError naming "PROPS(k) name" when one is out of range).
template <class P>
concept PropsTable = requires(const double* props, int n) {
  { P::count } -> std::convertible_to<int>;
  { P::names[0] } -> std::convertible_to<const char*>;
  { P::make(props, n) } -> UmatMaterial;
};

/// umat() with the material built from PROPS by the table P, on every call (the material is a
/// few numbers and their sines: building it costs far less than the return it then runs).
template <PropsTable P>
Outcome umat_from_props(double* STRESS, double* STATEV, double* DDSDDE, double* SSE, double* SPD, double* SCD,
                        double* RPL, double* DDSDDT, double* DRPLDE, double* DRPLDT, const double* STRAN,
                        const double* DSTRAN, const double* TIME, const double* DTIME, const double* TEMP,
                        const double* DTEMP, const double* PREDEF, const double* DPRED, const char* CMNAME,
                        const int* NDI, const int* NSHR, const int* NTENS, const int* NSTATV, const double* PROPS,
                        const int* NPROPS, const double* COORDS, const double* DROT, double* PNEWDT,
                        const double* CELENT, const double* DFGRD0, const double* DFGRD1, const int* NOEL,
                        const int* NPT, const int* LAYER, const int* KSPT, const int* JSTEP, const int* KINC,
                        std::size_t CMNAME_length) {
  const auto material = P::make(PROPS, *NPROPS);
  return umat(material, STRESS, STATEV, DDSDDE, SSE, SPD, SCD, RPL, DDSDDT, DRPLDE, DRPLDT, STRAN, DSTRAN, TIME,
              DTIME, TEMP, DTEMP, PREDEF, DPRED, CMNAME, NDI, NSHR, NTENS, NSTATV, PROPS, NPROPS, COORDS, DROT,
              PNEWDT, CELENT, DFGRD0, DFGRD1, NOEL, NPT, LAYER, KSPT, JSTEP, KINC, CMNAME_length);
}

/// PROPS of seed 000's ice, Material<IsotropicElastic, Perzyna<WithTensionCutoff<MohrCoulomb>>>
/// (the composition of the floe driver and the deal.II example), angles in degrees as Abaqus'
/// own *MOHR COULOMB takes them:
///   PROPS(1) E        [Pa]        Young's modulus, > 0
///   PROPS(2) nu       [-]         Poisson's ratio, in (-1, 0.5)
///   PROPS(3) c        [Pa]        cohesion, >= 0
///   PROPS(4) phi      [deg]       friction angle, in [0, 90)
///   PROPS(5) psi      [deg]       dilation angle, in [0, phi] (phi: associated flow)
///   PROPS(6) sigma_T  [Pa]        Rankine tension cut-off sigma_1 <= sigma_T, in [0, c cot(phi))
///   PROPS(7) gamma    [1/(Pa s)]  Perzyna fluidity, >= 0 (0: elastic; large: rate-independent limit)
/// and with AbboSloan corners also
///   PROPS(8) theta_T  [deg]       Lode transition angle, in (0, 30)
///   PROPS(9) a        [Pa]        apex rounding, in [0, c cot(phi)] (and sigma_T below the moved apex)
template <class T = double, class Corners = SharpCorners> struct IceProps {
  static constexpr bool rounded = std::is_same_v<Corners, AbboSloan>;
  static constexpr int count = rounded ? 9 : 7; // single digits: PROPS(k) names are built from one char
  static constexpr std::array<const char*, 9> names{"E", "nu", "c", "phi", "psi", "sigma_T", "gamma", "theta_T", "a"};
  using shear_type = MohrCoulomb<T, Corners>;
  using yield_type = WithTensionCutoff<shear_type>;
  using material_type = Material<IsotropicElastic<T>, Perzyna<yield_type>, ImplicitReturn>;

  static material_type make(const double* props, int nprops) {
    check::require(nprops == count, "NPROPS", nprops, rounded ? "9 (E nu c phi psi sigma_T gamma theta_T a)"
                                                              : "7 (E nu c phi psi sigma_T gamma)");
    const auto p = [&](int k) { return static_cast<T>(props[k]); };
    check::half_open("PROPS(4) phi", props[3], 0.0, 90.0, "[0, 90) deg");
    check::closed("PROPS(5) psi", props[4], 0.0, props[3], "[0, phi] deg");
    Rounding<T> r{};
    if constexpr (rounded) {
      check::open("PROPS(8) theta_T", props[7], 0.0, 30.0, "(0, 30) deg");
      r = {deg(p(7)), p(8)};
    }
    try {
      const auto elastic = IsotropicElastic<T>::from_young_poisson(p(0), p(1));
      const shear_type mc = [&] {
        if constexpr (rounded) return shear_type{p(2), deg(p(3)), deg(p(4)), r};
        else return shear_type{p(2), deg(p(3)), deg(p(4))}; // the sharp surface takes no rounding
      }();
      return material_type{elastic, Perzyna<yield_type>{yield_type{mc, p(5)}, p(6)}};
    } catch (const ParameterError& e) { // the kernel's name, as the deck numbers it
      for (int k = 0; k < count; ++k)
        if (e.parameter() == names[k] || (k == 8 && e.parameter() == "apex"))
          throw ParameterError(std::string("PROPS(") + char('1' + k) + ") " + names[k], e.value(), e.valid_range());
      throw;
    }
  }
};

} // namespace icefrac::umat
