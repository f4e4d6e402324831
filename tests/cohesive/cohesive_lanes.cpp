// CohesiveLaw::update_rising and update_secant, W points at once on the curve's linear rise (and
// inside lambda_max), against update() point by point; each curve's rise_end(); update() at
// separations far from a physical size, where it leaves its unscaled path.
#include "support.hpp"

#include <icefrac/cohesive/cohesive_law.hpp>
#include <icefrac/cohesive/tslc.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <ios>
#include <limits>

using namespace icefrac;
using icefrac::test::eps;
using icefrac::test::Uniform;

namespace {

// modes far apart (so that a lane mixing up mode I and II cannot pass) and a penalty 1.5 E_N in
// compression (so that a lane taking kI for the closing cannot pass)
template <class T> CohesiveParameters<T> parameters() { return {T(0.8e6), T(0.3e6), T(5), T(40), T(0.5)}; }

// f(law) for each curve with a linear rise and each power-law exponent (1 and 2 have their own
// branches in the criterion, 1.5 goes through pow)
template <class T, class F> void for_each_law(F&& f) {
  for (const T xmu : {T(1), T(2), T(1.5)}) {
    const PowerLawMixedMode<T> mix(xmu);
    const auto p = parameters<T>();
    INFO("XMU = " << xmu);
    {
      INFO("ExponentialTslc::with_area(0.02, 0.3)");
      f(CohesiveLaw<T, ExponentialTslc<T>>(p, ExponentialTslc<T>::with_area(T(0.02), T(0.3)), mix));
    }
    {
      INFO("TabulatedTslc::knee_with_area(0.005, 0.1, 0.26827)");
      f(CohesiveLaw<T, TabulatedTslc<T>>(p, TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(0.26827)), mix));
    }
    {
      INFO("BilinearTslc(0.1)");
      f(CohesiveLaw<T, BilinearTslc<T>>(p, BilinearTslc<T>(T(0.1)), mix));
    }
  }
}

// A separation of normalized size about `target` (lambda = target to rounding, lambda being
// homogeneous of degree 1 in the separation): a random direction of one of five kinds, tension,
// shear, shear with compression, mixed opening, mixed of any sign, scaled by target / lambda.
template <class Law, class T = typename Law::scalar_type> Vec3<T> separation_at(const Law& law, Uniform& u, T target) {
  Vec3<T> d;
  for (;;) {
    Vec3<double> c(u(-1, 1), u(-1, 1), u(-1, 1));
    switch (int(u() * 5)) {
    case 0: c[0] = c[1] = 0; c[2] = std::abs(c[2]); break; // tension
    case 1: c[2] = 0; break;                               // shear
    case 2: c[2] = -std::abs(c[2]); break;                 // shear and closing
    case 3: c[2] = std::abs(c[2]); break;                  // mixed opening
    default: break;                                        // any
    }
    d = Vec3<T>(T(c[0]) * law.delta_II_F(), T(c[1]) * law.delta_II_F(), T(c[2]) * law.delta_I_F());
    const T lambda = law.update(CohesiveState<T>{}, d).lambda;
    if (lambda > T(1e-3) * target) return T(target / lambda) * d; // not pure closing (lambda = 0)
  }
}

template <class T, int W> using Lanes = Eigen::Array<T, W, 1>;

// the bits of a's storage equal b's (NaN lanes included)
template <class A> bool same_bits(const A& a, const A& b) { return std::memcmp(&a, &b, sizeof(A)) == 0; }

// W lanes through update_rising and each lane through update(): when update_rising says true,
// each lane's traction and lambda_max equal update()'s exactly. The claim is exact because the
// lanes do update()'s operations in update()'s order (unscaled squares, one division for the
// direction, the criterion, q2, its root, the select, the stiffness products), and IEEE 754
// rounds +, *, / and sqrt correctly whatever the vector width. Returns update_rising's answer.
template <int W, class Law, class T = typename Law::scalar_type>
bool matches_update(const Law& law, const std::array<Vec3<T>, W>& d, const std::array<T, W>& history) {
  std::array<Lanes<T, W>, 3> sep, traction;
  Lanes<T, W> lmax;
  for (int k = 0; k < W; ++k) {
    for (int c = 0; c < 3; ++c) sep[std::size_t(c)][k] = d[std::size_t(k)][c];
    lmax[k] = history[std::size_t(k)];
  }
  const bool rising = law.update_rising(lmax, sep, traction);
  if (!rising) return false;
  for (int k = 0; k < W; ++k) {
    const auto r = law.update(CohesiveState<T>{history[std::size_t(k)], false}, d[std::size_t(k)]);
    INFO("lane " << k << " of " << W << ", separation " << d[std::size_t(k)].transpose() << ", lambda_max "
                 << history[std::size_t(k)]);
    REQUIRE(r.status == Status::ok);
    REQUIRE(!r.state.failed);
    REQUIRE(r.dissipated == T(0)); // the rise dissipates nothing: update() agrees it was on it
    INFO(std::hexfloat << "update_rising: traction (" << traction[0][k] << ", " << traction[1][k] << ", " << traction[2][k]
                       << "), lambda_max " << lmax[k] << "; update(): traction (" << r.traction[0] << ", " << r.traction[1]
                       << ", " << r.traction[2] << "), lambda_max " << r.state.lambda_max);
    REQUIRE(traction[0][k] == r.traction[0]);
    REQUIRE(traction[1][k] == r.traction[1]);
    REQUIRE(traction[2][k] == r.traction[2]);
    REQUIRE(lmax[k] == r.state.lambda_max);
  }
  return true;
}

template <class T> constexpr T tiny_separation() { return sizeof(T) >= sizeof(double) ? T(1e-120) : T(1e-20); } // below the direct range
template <class T> constexpr T huge_separation() { return sizeof(T) >= sizeof(double) ? T(1e120) : T(1e20); }  // above it

} // namespace

TEMPLATE_TEST_CASE("update_rising equals update() lane by lane, bit for bit, on and around the rise",
                   "[cohesive][lanes]", float, double) {
  using T = TestType;
  Uniform u(20261224);
  for_each_law<T>([&](const auto& law) {
    const T end = law.curve().rise_end();
    // around the rise: each lane's lambda uniform in [0, 1.25 rise_end], so about a fifth of
    // the lanes leave it; histories below rise_end, zero for about a third of the lanes
    int accepted = 0, groups = 0;
    const auto around = [&]<int W>() {
      for (int g = 0; g < 96; ++g, ++groups) {
        std::array<Vec3<T>, W> d;
        std::array<T, W> history;
        bool any_leaves = false;
        for (int k = 0; k < W; ++k) {
          d[std::size_t(k)] = separation_at(law, u, T(u(1e-3, 1.25)) * end);
          history[std::size_t(k)] = u() < 0.3 ? T(0) : T(u()) * end;
          any_leaves = any_leaves || law.update(CohesiveState<T>{history[std::size_t(k)], false}, d[std::size_t(k)]).state.lambda_max > end;
        }
        const bool rising = matches_update<W>(law, d, history);
        accepted += rising;
        // finite, in the direct range and never pure closing: only leaving the rise refuses
        CHECK(rising == !any_leaves);
      }
    };
    around.template operator()<4>();
    around.template operator()<8>();
    CHECK(accepted >= groups / 10); // 0.8^4 of the groups of 4 and 0.8^8 of those of 8 expected
    // well inside: lambda and the history at most half the rise's end, every group taken
    for (int g = 0; g < 64; ++g) {
      std::array<Vec3<T>, 4> d;
      std::array<T, 4> history;
      for (std::size_t k = 0; k < 4; ++k) {
        d[k] = separation_at(law, u, T(u(1e-3, 0.5)) * end);
        history[k] = T(u(0, 0.5)) * end;
      }
      REQUIRE(matches_update<4>(law, d, history));
    }
  });
}

TEMPLATE_TEST_CASE("update_rising refuses, writing nothing, when one lane leaves the rise or the direct range",
                   "[cohesive][lanes]", float, double) {
  using T = TestType;
  using V = Lanes<T, 4>;
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  Uniform u(7);
  for_each_law<T>([&](const auto& law) {
    const T end = law.curve().rise_end();
    std::array<Vec3<T>, 4> good;
    std::array<T, 4> history;
    for (std::size_t k = 0; k < 4; ++k) {
      good[k] = separation_at(law, u, T(u(0.1, 0.5)) * end);
      history[k] = T(u(0, 0.5)) * end;
    }
    // one bad lane k (none for k = -1), the others well inside the rise; a sentinel in every
    // output, which a refusal must leave as it was
    const auto rising = [&](int k, const Vec3<T>& bad, T bad_history) {
      std::array<V, 3> sep, traction;
      V lmax;
      for (int l = 0; l < 4; ++l) {
        const Vec3<T>& d = l == k ? bad : good[std::size_t(l)];
        for (int c = 0; c < 3; ++c) sep[std::size_t(c)][l] = d[c];
        lmax[l] = l == k ? bad_history : history[std::size_t(l)];
      }
      for (V& t : traction) t = V::Constant(T(-12345));
      const V lmax_before = lmax;
      const auto traction_before = traction;
      const bool taken = law.update_rising(lmax, sep, traction);
      if (!taken) {
        CHECK(same_bits(lmax, lmax_before));
        CHECK(same_bits(traction, traction_before));
      }
      return taken;
    };
    const auto refuses = [&](int k, const Vec3<T>& bad, T bad_history, const char* what) {
      INFO(what << ", lane " << k);
      CHECK_FALSE(rising(k, bad, bad_history));
    };
    REQUIRE(rising(-1, Vec3<T>::Zero(), T(0))); // the control: without a bad lane it is taken
    for (int k = 0; k < 4; ++k) {
      const Vec3<T> d = good[std::size_t(k)];
      const T h = history[std::size_t(k)];
      // leaving the rise: just beyond its end by separation, or by history
      const Vec3<T> beyond = separation_at(law, u, T(1.01) * end);
      REQUIRE(law.update(CohesiveState<T>{}, beyond).lambda > end);
      refuses(k, beyond, h, "lambda beyond rise_end");
      refuses(k, d, end + (T(1) - end) / T(2), "lambda_max beyond rise_end");
      // not finite
      for (int c = 0; c < 3; ++c)
        for (const T bad : {nan, inf, -inf}) {
          Vec3<T> v = d;
          v[c] = bad;
          INFO("component " << c << " = " << bad);
          refuses(k, v, h, "non-finite separation");
        }
      // a history no update can have made
      refuses(k, d, -end / T(2), "lambda_max < 0");
      refuses(k, d, -std::numeric_limits<T>::denorm_min(), "lambda_max = -denorm_min");
      refuses(k, d, nan, "lambda_max NaN");
      // outside the range where update() squares the separation unscaled (it scales there)
      const T tiny = tiny_separation<T>(), huge = huge_separation<T>();
      refuses(k, Vec3<T>(tiny, -tiny, tiny), h, "separation below the direct range");
      refuses(k, Vec3<T>(T(0), T(0), tiny), h, "opening below the direct range");
      refuses(k, Vec3<T>(huge, T(0), T(0)), h, "separation above the direct range");
      refuses(k, Vec3<T>(d[0], d[1], -huge), h, "closing above the direct range");
      // pure closing: no direction to normalize (update() takes the scaled path's zero direction)
      refuses(k, Vec3<T>(T(0), T(0), -std::abs(d[2]) - law.delta_I_F() * end / T(4)), h, "pure closing, zero shear");
    }
  });
}

TEMPLATE_TEST_CASE("update_secant equals update() lane by lane, bit for bit, on the rise and inside lambda_max",
                   "[cohesive][lanes]", float, double) {
  using T = TestType;
  Uniform u(20261225);
  for_each_law<T>([&](const auto& law) {
    const T end = law.curve().rise_end();
    int accepted = 0, refused = 0;
    const auto group = [&]<int W>() {
      std::array<Vec3<T>, W> d;
      std::array<T, W> history;
      bool any_damaged = false; // a lane whose lambda_max grows beyond the rise
      for (int k = 0; k < W; ++k) {
        // a third of the lanes on the rise, the others damaged up to 0.9 and reloaded to at
        // most 1.1 times their lambda_max (so about one lane in eleven is damaged further)
        const T h = u() < 0.33 ? T(u()) * end : end + T(u(0.01, 1)) * (T(0.9) - end);
        history[std::size_t(k)] = h;
        d[std::size_t(k)] = separation_at(law, u, T(u(1e-3, 1.1)) * std::max(h, end));
        any_damaged = any_damaged || law.update(CohesiveState<T>{h, false}, d[std::size_t(k)]).state.lambda_max > std::max(h, end);
      }
      std::array<Lanes<T, W>, 3> sep, traction;
      Lanes<T, W> lmax, secant;
      for (int k = 0; k < W; ++k) {
        for (int c = 0; c < 3; ++c) sep[std::size_t(c)][k] = d[std::size_t(k)][c];
        lmax[k] = history[std::size_t(k)];
        secant[k] = law.secant(history[std::size_t(k)]);
      }
      for (auto& t : traction) t.setConstant(T(-12345)); // a sentinel a refusal must leave
      const auto lmax_before = lmax;
      const auto traction_before = traction;
      const bool taken = law.update_secant(lmax, secant, sep, traction);
      CHECK(taken == !any_damaged); // finite, in the direct range: only further damage refuses
      if (!taken) {
        CHECK(same_bits(lmax, lmax_before));
        CHECK(same_bits(traction, traction_before));
        ++refused;
        return;
      }
      ++accepted;
      for (int k = 0; k < W; ++k) {
        const auto r = law.update(CohesiveState<T>{history[std::size_t(k)], false}, d[std::size_t(k)]);
        INFO("lane " << k << " of " << W << std::hexfloat << ", lambda_max " << history[std::size_t(k)]);
        REQUIRE(r.status == Status::ok);
        REQUIRE(r.dissipated == T(0)); // nothing dissipated: update() agrees no damage was done
        REQUIRE(traction[0][k] == r.traction[0]);
        REQUIRE(traction[1][k] == r.traction[1]);
        REQUIRE(traction[2][k] == r.traction[2]);
        REQUIRE(lmax[k] == r.state.lambda_max);
        REQUIRE(law.secant(lmax[k]) == (lmax[k] <= end ? law.secant(T(0)) : secant[k])); // the kept secant stays valid
      }
    };
    for (int g = 0; g < 96; ++g) {
      group.template operator()<4>();
      group.template operator()<8>();
    }
    CHECK(accepted >= 40);
    CHECK(refused >= 10);
  });
}

TEMPLATE_TEST_CASE("rise_end: the curve is its initial line up to rise_end and not beyond", "[cohesive][tslc]", float, double) {
  using T = TestType;
  const auto check = [](const auto& c, const char* name) {
    INFO(name);
    const T end = c.rise_end(), m = c.initial_slope();
    REQUIRE(end > T(0));
    REQUIRE(end < T(1));
    CHECK(c.value(T(0)) == T(0));
    // on the rise: value() computes x / lambda_1 (or y_0 + m (x - x_0)), the line m x with
    // m = 1 / lambda_1 rounded: the two differ by at most a few roundings, 4 eps
    for (int i = 1; i <= 64; ++i) {
      const T x = i == 64 ? end : end * T(i) / T(64);
      INFO("x = " << x);
      CHECK(std::abs(c.value(x) - m * x) <= T(4) * eps<T> * m * x);
    }
    // just beyond, the curve falls below the line by far more than rounding
    for (const T f : {T(1e-3), T(1e-2), T(0.1), T(0.5)}) {
      const T x = end + f * (T(1) - end);
      INFO("x = " << x);
      CHECK(c.value(x) < m * x * (T(1) - T(64) * eps<T>));
    }
  };
  check(BilinearTslc<T>(T(0.1)), "BilinearTslc(0.1)");
  check(TrapezoidalTslc<T>(T(0.05), T(0.3)), "TrapezoidalTslc(0.05, 0.3)");
  check(ExponentialTslc<T>(T(0.02), T(5)), "ExponentialTslc(0.02, 5)");
  check(ExponentialTslc<T>::with_area(T(0.02), T(0.3)), "ExponentialTslc::with_area(0.02, 0.3)");
  check(TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(0.26827)), "TabulatedTslc::knee_with_area");
  // a table that bends below its peak: the rise ends at the bend, not at the onset
  const TabulatedTslc<T> bent({T(0), T(0.01), T(0.02), T(1)}, {T(0), T(0.6), T(1), T(0)});
  check(bent, "TabulatedTslc bent at 0.01 below its peak at 0.02");
  CHECK(bent.rise_end() == T(0.01));
  CHECK(bent.onset() == T(0.02));
}

TEMPLATE_TEST_CASE("update() far below and far above a physical separation, and in pure closing", "[cohesive][extremes]",
                   float, double) {
  using T = TestType;
  const auto p = parameters<T>();
  for (const T xmu : {T(1), T(2), T(1.5)}) {
    INFO("XMU = " << xmu);
    const CohesiveLaw<T, TabulatedTslc<T>> law(p, TabulatedTslc<T>::knee_with_area(T(0.005), T(0.1), T(0.26827)),
                                               PowerLawMixedMode<T>(xmu));
    const T end = law.curve().rise_end();
    const CohesiveState<T> held{T(0.5) * end, false};
    // exactly zero, with a history: nothing, the history kept
    const auto z = law.update(held, Vec3<T>::Zero());
    CHECK(z.status == Status::ok);
    CHECK(z.traction == Vec3<T>::Zero());
    CHECK(z.lambda == T(0));
    CHECK(z.state.lambda_max == held.lambda_max);
    CHECK(z.stored == T(0));
    CHECK(z.dissipated == T(0));
    // tiny but normal separations (double 2^-664 = 1e-200, float 2^-60 = 9e-19, of a separation of
    // about 1e-7 m: normal numbers either way): below the direct range, so update() scales by 1/m. The law is linear on the rise, so the answer is that of
    // the separation 2^s times larger, scaled back by a power of 2. The two paths round the
    // direction differently (u = d/m, a few roundings in the squares, the criterion, q2 and its
    // root): 16 eps covers both chains' errors.
    const int s = sizeof(T) >= sizeof(double) ? 664 : 60;
    Uniform u(11);
    for (int i = 0; i < 20; ++i) {
      const Vec3<T> d = separation_at(law, u, T(0.5) * end);
      Vec3<T> small;
      for (int c = 0; c < 3; ++c) small[c] = std::ldexp(d[c], -s);
      const auto ref = law.update({}, d);
      const auto r = law.update({}, small);
      INFO("separation " << d.transpose() << " times 2^-" << s);
      REQUIRE(r.status == Status::ok);
      CHECK(std::ldexp(r.lambda, s) == Approx(ref.lambda).epsilon(16 * eps<T>));
      for (int c = 0; c < 3; ++c)
        CHECK(std::ldexp(r.traction[c], s) == Approx(ref.traction[c]).epsilon(16 * eps<T>).margin(16 * eps<T> * ref.traction.norm()));
    }
    // far above (double 2^664, float 2^60 = 1e18): failed in one step, in pure modes with all of G
    // dissipated at once (energy scale T L_I, times A_TSLC: G_I; S L_II A_TSLC = G_II)
    const T far = std::ldexp(T(1), s);
    const auto rI = law.update({}, Vec3<T>(T(0), T(0), far));
    const auto rII = law.update({}, Vec3<T>(far, T(0), T(0)));
    const auto rmix = law.update({}, Vec3<T>(far, -far / T(3), far / T(2)));
    for (const auto* r : {&rI, &rII, &rmix}) {
      CHECK(r->status == Status::ok);
      CHECK(r->state.failed);
      CHECK(r->state.lambda_max == T(1));
      CHECK(r->traction == Vec3<T>::Zero());
      CHECK(std::isfinite(r->lambda));
      CHECK(std::isfinite(r->dissipated));
      CHECK(r->dissipated > T(0));
    }
    // the power law's pure-mode lengths are exact only to the rounding of pow's round trip
    CHECK(rI.dissipated == Approx(p.G_I).epsilon(16 * eps<T>));
    CHECK(rII.dissipated == Approx(p.G_II).epsilon(16 * eps<T>));
    // pure closing, zero shear: no direction, lambda 0, the penalty (1 + STFSF) E_N alone
    for (const T close : {T(1e-7), std::ldexp(T(1), -s), T(sizeof(T) >= sizeof(double) ? 1e100 : 1e6)}) {
      INFO("closing " << close);
      const auto c = law.update(held, Vec3<T>(T(0), T(0), -close));
      CHECK(c.status == Status::ok);
      CHECK(c.lambda == T(0));
      CHECK(c.state.lambda_max == held.lambda_max);
      CHECK(c.traction[0] == T(0));
      CHECK(c.traction[1] == T(0));
      CHECK(c.traction[2] == law.compression_stiffness() * -close); // one product
      CHECK(c.dissipated == T(0));
    }
    // a closing whose stored energy (1 + STFSF) E_N d^2/2 overflows though its traction does
    // not (double 1e200: traction 1e213 N/m^2, energy 1e413): refused, state kept
    const T deep = T(sizeof(T) >= sizeof(double) ? 1e200 : 1e20);
    REQUIRE(std::isfinite(law.compression_stiffness() * deep));
    const auto o = law.update(held, Vec3<T>(T(0), T(0), -deep));
    CHECK(o.status == Status::out_of_range);
    CHECK(o.state.lambda_max == held.lambda_max);
    CHECK(o.traction == Vec3<T>::Zero());
  }
}
