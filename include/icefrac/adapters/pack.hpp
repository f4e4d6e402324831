#pragma once
// Fixed-size flat pack / unpack of every kernel state, for a host that keeps per-point or
// per-bond history in arrays of numbers: restart files, MPI migration (LAMMPS' per-atom
// arrays, deal.II's cell-data transfer), Abaqus' STATEV.
//
//   packed_size<State>                       number of slots, a compile-time constant
//   pack(state, std::span<U, packed_size<State>>)   writes exactly packed_size<State> slots
//   unpack<State>(std::span<const U, packed_size<State>>) -> State
//
// U is the host's floating-point type; it must hold every value of the state's scalar T
// exactly (U = T, or a float state in a double buffer), so unpack(pack(s)) == s bit for bit
// for every finite value, subnormal, signed zero and infinity (a NaN comes back a NaN). The
// layout is the same on every rank, thread and build, so a packed state can move between them.
//
// Layout (slot: field), vectors in their own component order (Sym6: Mandel xx yy zz yz zx xy):
//   MaterialState<T, N>     13+N   0-5 stress [Pa], 6-11 plastic_strain [-],
//                                  12 equivalent_plastic_strain [-], 13.. the N internal
//                                  variables of a hardening surface (none for N = 0)
//   CpmState<T>                6   0 kappa, 1 omega, 2 eps_n_pl, 3-5 eps_t_pl [-]
//   CohesiveState<T>           2   0 lambda_max [-], 1 failed (0 or 1)
//   LogisticDamageState<T>     1   0 damage [-]
//   TangentialSpring<T, D>     D   0..D-1 displacement [m]
//   BeamState<T>               8   0 normal_force [N], 1-3 shear_force [N],
//                                  4 twisting_moment [N m], 5-7 bending_moment [N m]
// A bool is written as 0 or 1 and read back as (slot != 0).
//
// A new state type joins by specialising StateFields<State> with `size` and a `fields(s, f)`
// that calls f on each member in slot order (a scalar, a fixed-size Eigen vector or a bool);
// tests/adapters/pack.cpp checks every listed state for size and round trip.
#include "icefrac/bond/beam.hpp"
#include "icefrac/bond/cpm.hpp"
#include "icefrac/cohesive/cohesive_law.hpp"
#include "icefrac/cohesive/logistic_damage.hpp"
#include "icefrac/concepts/state.hpp"
#include "icefrac/contact/coulomb.hpp"

#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <type_traits>

namespace icefrac {

/// Which members a state packs, in slot order. Specialised once per state type below.
template <class State> struct StateFields;

template <class T, int N> struct StateFields<MaterialState<T, N>> {
  using scalar_type = T;
  static constexpr std::size_t size = 13 + N;
  template <class S, class F> static void fields(S& s, F&& f) {
    f(s.stress);
    f(s.plastic_strain);
    f(s.equivalent_plastic_strain);
    if constexpr (N > 0) f(s.internal);
  }
};

template <class T> struct StateFields<CpmState<T>> {
  using scalar_type = T;
  static constexpr std::size_t size = 6;
  template <class S, class F> static void fields(S& s, F&& f) {
    f(s.kappa);
    f(s.omega);
    f(s.eps_n_pl);
    f(s.eps_t_pl);
  }
};

template <class T> struct StateFields<CohesiveState<T>> {
  using scalar_type = T;
  static constexpr std::size_t size = 2;
  template <class S, class F> static void fields(S& s, F&& f) {
    f(s.lambda_max);
    f(s.failed);
  }
};

template <class T> struct StateFields<LogisticDamageState<T>> {
  using scalar_type = T;
  static constexpr std::size_t size = 1;
  template <class S, class F> static void fields(S& s, F&& f) { f(s.damage); }
};

template <class T, int D> struct StateFields<TangentialSpring<T, D>> {
  using scalar_type = T;
  static constexpr std::size_t size = D;
  template <class S, class F> static void fields(S& s, F&& f) { f(s.displacement); }
};

template <class T> struct StateFields<BeamState<T>> {
  using scalar_type = T;
  static constexpr std::size_t size = 8;
  template <class S, class F> static void fields(S& s, F&& f) {
    f(s.normal_force);
    f(s.shear_force);
    f(s.twisting_moment);
    f(s.bending_moment);
  }
};

/// A state with a flat layout.
template <class State>
concept Packable = requires { StateFields<State>::size; typename StateFields<State>::scalar_type; };

template <Packable State> inline constexpr std::size_t packed_size = StateFields<State>::size;

/// U stores every value of T exactly (same or more mantissa and exponent bits).
template <class U, class T>
concept ExactSlot = std::floating_point<U> && std::floating_point<T> &&
                    std::numeric_limits<U>::digits >= std::numeric_limits<T>::digits &&
                    std::numeric_limits<U>::max_exponent >= std::numeric_limits<T>::max_exponent &&
                    std::numeric_limits<U>::min_exponent <= std::numeric_limits<T>::min_exponent;

namespace detail {

template <class U> struct PackWriter {
  U* out;
  std::size_t at = 0;
  void operator()(bool b) noexcept { out[at++] = b ? U(1) : U(0); }
  template <std::floating_point T> void operator()(T x) noexcept { out[at++] = static_cast<U>(x); }
  template <class V> requires requires(const V& v) { V::SizeAtCompileTime; v[0]; }
  void operator()(const V& v) noexcept {
    static_assert(V::SizeAtCompileTime > 0, "pack: only fixed-size vectors have a fixed layout");
    for (Eigen::Index k = 0; k < V::SizeAtCompileTime; ++k) out[at++] = static_cast<U>(v[k]);
  }
};

template <class U> struct PackReader {
  const U* in;
  std::size_t at = 0;
  void operator()(bool& b) noexcept { b = in[at++] != U(0); }
  template <std::floating_point T> void operator()(T& x) noexcept { x = static_cast<T>(in[at++]); }
  template <class V> requires requires(V& v) { V::SizeAtCompileTime; v[0]; }
  void operator()(V& v) noexcept {
    static_assert(V::SizeAtCompileTime > 0, "unpack: only fixed-size vectors have a fixed layout");
    for (Eigen::Index k = 0; k < V::SizeAtCompileTime; ++k) v[k] = static_cast<typename V::Scalar>(in[at++]);
  }
};

} // namespace detail

/// Writes the state into exactly packed_size<State> slots of `out`.
template <Packable State, class U>
  requires ExactSlot<U, typename StateFields<State>::scalar_type>
void pack(const State& s, std::span<U, packed_size<State>> out) noexcept {
  detail::PackWriter<U> w{out.data()};
  StateFields<State>::fields(s, w);
}

/// The state stored in `in` by pack (U may be const or not).
template <Packable State, class U, std::size_t N>
  requires(N == packed_size<State> && ExactSlot<std::remove_const_t<U>, typename StateFields<State>::scalar_type>)
State unpack(std::span<U, N> in) noexcept {
  State s{};
  detail::PackReader<std::remove_const_t<U>> r{in.data()};
  StateFields<State>::fields(s, r);
  return s;
}

} // namespace icefrac
