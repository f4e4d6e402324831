// Flat pack / unpack of every kernel state: the size is a compile-time constant, pack writes
// exactly that many slots in the documented order, and state -> slots -> state is bit-exact
// (also for a float state in a double buffer, as Abaqus' STATEV holds it).
#include "support.hpp"

#include <icefrac/adapters/pack.hpp>

#include <array>
#include <bit>
#include <cstdint>
#include <limits>

using namespace icefrac;

namespace {

template <class T> auto bits_of(T x) {
  if constexpr (sizeof(T) == 4) return std::bit_cast<std::uint32_t>(x);
  else return std::bit_cast<std::uint64_t>(x);
}
template <class T> bool same_bits(T a, T b) { return bits_of(a) == bits_of(b); }
template <class T, int N> bool same_bits(const Eigen::Matrix<T, N, 1>& a, const Eigen::Matrix<T, N, 1>& b) {
  for (int k = 0; k < N; ++k)
    if (!same_bits(a[k], b[k])) return false;
  return true;
}

template <class T, int N> bool same(const MaterialState<T, N>& a, const MaterialState<T, N>& b) {
  bool internal = true;
  if constexpr (N > 0) internal = same_bits(a.internal, b.internal);
  return same_bits(a.stress, b.stress) && same_bits(a.plastic_strain, b.plastic_strain) &&
         same_bits(a.equivalent_plastic_strain, b.equivalent_plastic_strain) && internal;
}
template <class T> bool same(const CpmState<T>& a, const CpmState<T>& b) {
  return same_bits(a.kappa, b.kappa) && same_bits(a.omega, b.omega) && same_bits(a.eps_n_pl, b.eps_n_pl) &&
         same_bits(a.eps_t_pl, b.eps_t_pl);
}
template <class T> bool same(const CohesiveState<T>& a, const CohesiveState<T>& b) {
  return same_bits(a.lambda_max, b.lambda_max) && a.failed == b.failed;
}
template <class T> bool same(const LogisticDamageState<T>& a, const LogisticDamageState<T>& b) {
  return same_bits(a.damage, b.damage);
}
template <class T, int D> bool same(const TangentialSpring<T, D>& a, const TangentialSpring<T, D>& b) {
  return same_bits(a.displacement, b.displacement);
}
template <class T> bool same(const BeamState<T>& a, const BeamState<T>& b) {
  return same_bits(a.normal_force, b.normal_force) && same_bits(a.shear_force, b.shear_force) &&
         same_bits(a.twisting_moment, b.twisting_moment) && same_bits(a.bending_moment, b.bending_moment);
}

/// Values that a lossy or reordered copy would change: signed zero, subnormal, infinities,
/// the extremes, and ordinary numbers with all mantissa bits in use.
template <class T> struct Awkward {
  std::mt19937_64 rng;
  int k = 0;
  T operator()() {
    using L = std::numeric_limits<T>;
    constexpr T special[] = {T(-0.0), L::denorm_min(), L::infinity(), -L::infinity(), L::max(), L::lowest(), L::min()};
    if (k < 7) return special[k++];
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    return T(u(rng)) * T(1.0e6);
  }
};

template <class T, int N> MaterialState<T, N> make_state(Awkward<T>& g, MaterialState<T, N>*) {
  MaterialState<T, N> s;
  for (int k = 0; k < 6; ++k) s.stress[k] = g();
  for (int k = 0; k < 6; ++k) s.plastic_strain[k] = g();
  s.equivalent_plastic_strain = g();
  if constexpr (N > 0)
    for (int k = 0; k < N; ++k) s.internal[k] = g();
  return s;
}
template <class T> CpmState<T> make_state(Awkward<T>& g, CpmState<T>*) {
  CpmState<T> s;
  s.kappa = g(), s.omega = g(), s.eps_n_pl = g();
  for (int k = 0; k < 3; ++k) s.eps_t_pl[k] = g();
  return s;
}
template <class T> CohesiveState<T> make_state(Awkward<T>& g, CohesiveState<T>*) {
  CohesiveState<T> s;
  s.lambda_max = g();
  s.failed = g.k % 2 == 1;
  return s;
}
template <class T> LogisticDamageState<T> make_state(Awkward<T>& g, LogisticDamageState<T>*) { return {g()}; }
template <class T> TangentialSpring<T, 2> make_state(Awkward<T>& g, TangentialSpring<T, 2>*) {
  TangentialSpring<T, 2> s;
  s.displacement << g(), g();
  return s;
}
template <class T> TangentialSpring<T, 3> make_state(Awkward<T>& g, TangentialSpring<T, 3>*) {
  TangentialSpring<T, 3> s;
  s.displacement << g(), g(), g();
  return s;
}
template <class T> BeamState<T> make_state(Awkward<T>& g, BeamState<T>*) {
  BeamState<T> s;
  s.normal_force = g();
  for (int k = 0; k < 3; ++k) s.shear_force[k] = g();
  s.twisting_moment = g();
  for (int k = 0; k < 3; ++k) s.bending_moment[k] = g();
  return s;
}

/// pack writes exactly N slots (a NaN sentinel in each slot and in a guard behind them: after
/// packing a NaN-free state no slot is NaN and the guard is), and unpack(pack(s)) == s bit for bit.
template <class State, class U> void check_round_trip(std::uint64_t seed) {
  using T = typename StateFields<State>::scalar_type;
  constexpr std::size_t N = packed_size<State>;
  Awkward<T> g{std::mt19937_64(seed)};
  for (int trial = 0; trial < 50; ++trial) {
    const State s = make_state(g, static_cast<State*>(nullptr));
    std::array<U, N + 1> buffer;
    buffer.fill(std::numeric_limits<U>::quiet_NaN());
    pack(s, std::span<U, N>(buffer.data(), N));
    for (std::size_t k = 0; k < N; ++k) CHECK_FALSE(std::isnan(buffer[k]));
    CHECK(std::isnan(buffer[N]));
    const State back = unpack<State>(std::span<const U, N>(buffer.data(), N));
    CHECK(same(s, back));
    // and slots -> state -> slots reproduces the slots
    std::array<U, N> again;
    pack(back, std::span<U, N>(again));
    for (std::size_t k = 0; k < N; ++k) CHECK(same_bits(again[k], buffer[k]));
  }
}

template <class T, class U> void check_all_states() {
  check_round_trip<MaterialState<T>, U>(1);
  check_round_trip<MaterialState<T, 1>, U>(8); // a hardening surface's kappa
  check_round_trip<MaterialState<T, 3>, U>(9);
  check_round_trip<CpmState<T>, U>(2);
  check_round_trip<CohesiveState<T>, U>(3);
  check_round_trip<LogisticDamageState<T>, U>(4);
  check_round_trip<TangentialSpring<T, 2>, U>(5);
  check_round_trip<TangentialSpring<T, 3>, U>(6);
  check_round_trip<BeamState<T>, U>(7);
}

} // namespace

TEMPLATE_TEST_CASE("pack: sizes are compile-time constants equal to the documented table", "[pack]", float, double) {
  using T = TestType;
  STATIC_REQUIRE(packed_size<MaterialState<T>> == 13);
  STATIC_REQUIRE(packed_size<MaterialState<T, 2>> == 15);
  STATIC_REQUIRE(packed_size<CpmState<T>> == 6);
  STATIC_REQUIRE(packed_size<CohesiveState<T>> == 2);
  STATIC_REQUIRE(packed_size<LogisticDamageState<T>> == 1);
  STATIC_REQUIRE(packed_size<TangentialSpring<T, 2>> == 2);
  STATIC_REQUIRE(packed_size<TangentialSpring<T, 3>> == 3);
  STATIC_REQUIRE(packed_size<BeamState<T>> == 8);
  // a double buffer holds float states exactly; a float buffer cannot hold a double state
  STATIC_REQUIRE(ExactSlot<double, float> && ExactSlot<T, T> && !ExactSlot<float, double>);
}

TEMPLATE_TEST_CASE("pack: every state round trips bit-exactly in a buffer of its own scalar", "[pack]", float, double) {
  check_all_states<TestType, TestType>();
}

TEST_CASE("pack: a float state round trips bit-exactly through a double buffer (STATEV)", "[pack]") {
  check_all_states<float, double>();
}

TEMPLATE_TEST_CASE("pack: slots follow the documented layout", "[pack]", float, double) {
  using T = TestType;
  MaterialState<T> m;
  for (int k = 0; k < 6; ++k) m.stress[k] = T(k + 1), m.plastic_strain[k] = T(-(k + 1));
  m.equivalent_plastic_strain = T(42);
  std::array<T, 13> a;
  pack(m, std::span<T, 13>(a));
  for (int k = 0; k < 6; ++k) {
    CHECK(a[k] == T(k + 1));      // 0-5 stress, Mandel order
    CHECK(a[6 + k] == T(-(k + 1))); // 6-11 plastic strain
  }
  CHECK(a[12] == T(42));
  MaterialState<T, 2> q;
  q.equivalent_plastic_strain = T(42);
  q.internal << T(7), T(8);
  std::array<T, 15> qa;
  pack(q, std::span<T, 15>(qa));
  CHECK(qa[12] == T(42));
  CHECK(qa[13] == T(7)); // 13.. the internal variables, in order
  CHECK(qa[14] == T(8));

  CpmState<T> c{T(1), T(2), T(3), Vec3<T>(T(4), T(5), T(6))};
  std::array<T, 6> b;
  pack(c, std::span<T, 6>(b));
  for (int k = 0; k < 6; ++k) CHECK(b[k] == T(k + 1));

  std::array<T, 2> h;
  pack(CohesiveState<T>{T(0.5), true}, std::span<T, 2>(h));
  CHECK(h[0] == T(0.5));
  CHECK(h[1] == T(1)); // a bool is 0 or 1
  h[1] = T(7);         // and any non-zero slot reads back as true
  CHECK(unpack<CohesiveState<T>>(std::span<T, 2>(h)).failed);

  BeamState<T> s{T(1), Vec3<T>(T(2), T(3), T(4)), T(5), Vec3<T>(T(6), T(7), T(8))};
  std::array<T, 8> d;
  pack(s, std::span<T, 8>(d));
  for (int k = 0; k < 8; ++k) CHECK(d[k] == T(k + 1));
}
