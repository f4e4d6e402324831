#pragma once
// One material point update composed from policies (the contract of each slot is
// concepts/material.hpp, explained in docs/extending.md):
//   Material<Elastic>                          the elastic rate law alone (seed 000 eq 1),
//                                              material/elastic_material.hpp
//   Material<Elastic, Inelastic, Scheme>       elastic + Perzyna (or rate-independent) flow,
//                                              integrated by ImplicitReturn or ExplicitEuler.
// update(state, strain_increment, dt) returns the new state, a Status, the work it took and
// the dissipation; update_with_tangent also returns d sigma / d strain_increment (6x6 Mandel).
// A NaN/Inf input gives Status::non_finite_input and the input state back.
#include "icefrac/concepts/material.hpp"
#include "icefrac/concepts/state.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"
#include "icefrac/material/elastic_material.hpp"
#include "icefrac/viscoplastic/integrators.hpp"

#include <type_traits>

namespace icefrac {

template <class Elastic, class Inelastic, class Scheme> class Material {
public:
  using scalar_type = typename Elastic::scalar_type;
  using T = scalar_type;
  /// the yield surface's internal variables (0 for a perfectly plastic one)
  static constexpr int internal_count = hardening_traits<typename Inelastic::yield_type>::internal_count;
  using State = MaterialState<T, internal_count>;
  using Result = UpdateResult<T, internal_count>;
  using ResultWithTangent = UpdateResultWithTangent<T, internal_count>;
  static_assert(ElasticLaw<Elastic>, "Material: Elastic must model ElasticLaw (concepts/material.hpp)");
  static_assert(InelasticLaw<Inelastic>, "Material: Inelastic must model InelasticLaw (Perzyna, RateIndependent)");
  static_assert(std::is_same_v<typename Inelastic::scalar_type, T>, "Material: one scalar type");
  static_assert(Integrator<Scheme, Elastic, Inelastic>,
                "Material: Scheme must model Integrator for these laws (ImplicitReturn needs a PrincipalYieldSurface, "
                "ExplicitEuler a ViscoplasticLaw; concepts/material.hpp)");

  Material(Elastic elastic, Inelastic inelastic, Scheme integrator = {})
      : elastic_(elastic), inelastic_(inelastic), integrator_(integrator) {}

  /// strain_increment [-] over dt [s] >= 0.
  Result update(const State& s, const Sym6<T>& strain_increment, T dt) const noexcept {
    Result r = integrator_.integrate(elastic_, inelastic_, s, strain_increment, dt, static_cast<Mat6<T>*>(nullptr));
    refuse_non_finite(s, r, true);
    return r;
  }
  ResultWithTangent update_with_tangent(const State& s, const Sym6<T>& strain_increment, T dt) const noexcept {
    // the tangent is not zeroed first: a step that succeeds writes it (Integrator), and every
    // other one gets the elastic stiffness below, so it is read only once written. The step's
    // result is built in place and the two joined at the end: writing the step into a
    // ResultWithTangent made it zero all its 430 bytes first (a rep stos per update)
    Mat6<T> C;
    Result base = integrator_.integrate(elastic_, inelastic_, s, strain_increment, dt, &C);
    if (succeeded(base.status)) {
      const T tangent_sum = C.sum(); // NaN or Inf anywhere reaches it: one pass, no early-exit scan
      refuse_non_finite(s, base, tangent_sum - tangent_sum == T(0));
    }
    if (!succeeded(base.status)) C = elastic_.stiffness();
    return ResultWithTangent{base, C};
  }
  /// F at a stress [Pa] (> 0: viscoplastic flow), for a surface without internal variables.
  T yield_value(const Sym6<T>& stress) const noexcept
    requires(internal_count == 0)
  {
    return inelastic_.yield().value(stress);
  }
  /// F at a state's stress and internal variables [Pa].
  T yield_value(const State& s) const noexcept { return surface_at(inelastic_.yield(), s.internal).value(s.stress); }

  const Elastic& elastic() const noexcept { return elastic_; }
  const Inelastic& inelastic() const noexcept { return inelastic_; }
  const Scheme& integrator() const noexcept { return integrator_; }

private:
  /// The output check every update ends with: finite inputs can still overflow on the way (a huge
  /// increment, a plastic strain near T's max), and a step taken must never hand back NaN or Inf.
  /// Such a step is refused: the input state, Status::out_of_range.
  static void refuse_non_finite(const State& s, Result& r, bool tangent_finite) noexcept {
    if (!succeeded(r.status)) return;
    T sum = r.state.stress.sum() + r.state.plastic_strain.sum() + r.state.equivalent_plastic_strain + r.dissipation;
    if constexpr (internal_count > 0) sum += r.state.internal.sum();
    if (sum - sum == T(0) && tangent_finite) return; // NaN or Inf anywhere reaches the sum
    r = Result{};
    r.state = s;
    r.status = Status::out_of_range;
  }

  Elastic elastic_;
  Inelastic inelastic_;
  Scheme integrator_;
};

template <class Elastic, class Inelastic> Material(Elastic, Inelastic) -> Material<Elastic, Inelastic, ImplicitReturn>;
template <class Elastic, class Inelastic, class Scheme>
Material(Elastic, Inelastic, Scheme) -> Material<Elastic, Inelastic, Scheme>;

} // namespace icefrac
