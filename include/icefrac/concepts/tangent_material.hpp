#pragma once
// What an adapter or driver needs of a composed material point (Material<...>, PlaneStress<M>):
// an update that also returns d sigma / d strain_increment. PlaneStress, the point driver and
// the UMAT wrap any type that models it.
#include "icefrac/concepts/state.hpp"
#include "icefrac/core/tensor.hpp"

#include <concepts>

namespace icefrac {

/// M::scalar_type T, M::State = MaterialState<T, N> (N internal variables, 0 for a perfectly
/// plastic law), and
///   m.update_with_tangent(state, strain_increment, dt)  noexcept, returning
///   UpdateResultWithTangent<T, N> (or a type derived from it): the new state, a Status, the
///   work, the tangent [Pa].
template <class M>
concept TangentMaterial = requires(const M& m, const typename M::State& s, const Sym6<typename M::scalar_type>& de,
                                   typename M::scalar_type dt) {
  typename M::scalar_type;
  requires std::same_as<typename M::State, MaterialState<typename M::scalar_type, M::State::internal_count>>;
  { m.update_with_tangent(s, de, dt) } noexcept
      -> std::derived_from<UpdateResultWithTangent<typename M::scalar_type, M::State::internal_count>>;
};

} // namespace icefrac
