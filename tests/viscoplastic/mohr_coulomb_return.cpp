// The return to the sharp Mohr-Coulomb pyramid by regions (viscoplastic/mohr_coulomb_return.hpp)
// against the enumeration of every active set it replaces (return_to_planes), on random trial
// stresses across phi, psi, the cap and the overstress: the same status, the same stress and
// tangent block to rounding, and in most trials the same bits.
#include "support.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/material.hpp>
#include <icefrac/viscoplastic/mohr_coulomb_return.hpp>
#include <icefrac/viscoplastic/perzyna.hpp>
#include <icefrac/yield/mohr_coulomb.hpp>
#include <icefrac/yield/tension_cutoff.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <map>
#include <sstream>
#include <random>

using namespace icefrac;
using icefrac::test::eps;

namespace {
/// The return by regions and the enumeration of active sets at one trial; the same status, and
/// both elastic or both plastic.
template <class T, class Y, class N>
auto both_returns(const Y& y, const N& inel, const Vec3<T>& p, const Mat3<T>& De, T eta) {
  auto regions = detail::return_to_mohr_coulomb(y, inel, p, De, eta, true);
  auto all = detail::return_to_planes(y, inel, p, De, eta, true);
  REQUIRE(regions.status == all.status);
  if (all.active == 0u) CHECK(regions.active == 0u);
  return std::pair{regions, all};
}

struct Tally {
  int plastic = 0, identical = 0, fallback = 0;
};

template <class T, class Y, class N> void compare(const Y& y, const N& inel, T eta, std::mt19937_64& rng, Tally& tally) {
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const Mat3<T> De = detail::principal_stiffness(el.bulk(), el.shear());
  std::normal_distribution<double> deviator(0.0, 3e6);
  std::uniform_real_distribution<double> mean(-8e6, 2e6);
  for (int i = 0; i < 400; ++i) {
    const double m = mean(rng);
    Vec3<T> p;
    for (int k = 0; k < 3; ++k) p[k] = T(m + deviator(rng));
    std::sort(p.data(), p.data() + 3, std::greater<T>());
    const auto [regions, all] = both_returns(y, inel, p, De, eta);
    if (all.active == 0u) continue;
    ++tally.plastic;
    if (regions.work.active_sets > 5) ++tally.fallback; // the guess and five regions, or the enumeration
    const T size = p.cwiseAbs().maxCoeff() + T(1e6);
    // two sets can both pass the tests at a tie (an edge that is also a cap corner): the returns
    // then agree to the tests' rounding, 256 eps of the size amplified by the solve
    const T tol = std::is_same_v<T, double> ? T(1e-11) : T(1e3) * eps<T>;
    CHECK((regions.stress - all.stress).norm() <= tol * size);
    CHECK((regions.Q - all.Q).norm() <= tol * (T(1) + all.Q.norm()));
    CHECK(std::abs(regions.overstress - all.overstress) <= tol * size);
    if (regions.stress == all.stress && regions.Q == all.Q && regions.overstress == all.overstress) ++tally.identical;
  }
}
} // namespace

TEMPLATE_TEST_CASE("the return by regions equals the enumeration of active sets", "[return][regions]", float, double) {
  using T = TestType;
  std::mt19937_64 rng(17);
  Tally tally;
  for (double phi_deg : {1e-6, 10.0, 30.0, 60.0, 89.0})
    for (double psi_share : {1.0, 0.5, 0.0}) {
      const MohrCoulomb<T> mc(T(0.5e6), deg(T(phi_deg)), deg(T(phi_deg * psi_share)));
      const auto capped = WithTensionCutoff(mc, std::min(T(0.6e6), T(0.5) * mc.apex_mean_stress()));
      for (T eta : {T(0), T(1e-3), T(1e3)}) { // rate-independent, Perzyna's gamma dt = 1e3 and 1e-3 1/Pa
        compare<T>(mc, Perzyna(mc, T(1e-7)), eta, rng, tally);
        compare<T>(capped, Perzyna(capped, T(1e-7)), eta, rng, tally);
      }
    }
  // a power law: the overstress by Newton, the same in both
  const MohrCoulomb<T> mc(T(0.5e6), deg(T(30)));
  compare<T>(mc, Perzyna(mc, T(1e-7), NormalizedPowerLaw<T>(T(1e6), T(3))), T(1e-3), rng, tally);
  CHECK(tally.plastic > 20000);
  if constexpr (std::is_same_v<T, double>) CHECK(tally.identical >= 0.99 * tally.plastic);
  WARN("regions: " << tally.plastic << " returns, " << tally.identical << " bit-identical, " << tally.fallback
                    << " with more than five sets tried");
}

TEST_CASE("the mixed batch's sharp returns take at most six sets, bit for bit the enumeration's", "[return][regions]") {
  // ice with the cap, as bench/mc_batch.hpp: the trial stresses of its plastic points
  using T = double;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const auto y = WithTensionCutoff(MohrCoulomb<T>(T(0.5e6), deg(T(30))), T(0.6e6));
  const Perzyna inel(y, T(1e-7));
  const T eta = inel.eta(T(1e-3));
  const Mat3<T> De = detail::principal_stiffness(el.bulk(), el.shear());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3e6, 3e6);
  int plastic = 0;
  for (int i = 0; i < 2000; ++i) {
    Vec3<T> p(T(u(rng)), T(u(rng)), T(u(rng)));
    std::sort(p.data(), p.data() + 3, std::greater<T>());
    const auto regions = detail::return_to_mohr_coulomb(y, inel, p, De, eta, true);
    const auto all = detail::return_to_planes(y, inel, p, De, eta, true);
    if (all.active == 0u) continue;
    ++plastic;
    CHECK(regions.work.active_sets <= 6); // the guess, then at most five regions of the walk
    CHECK(regions.stress == all.stress);
    CHECK(regions.Q == all.Q);
  }
  CHECK(plastic > 1000);
}

namespace {
/// Sorted trial stresses crowded at the places where regions meet: deviators at or a hair off the
/// triaxial compression and extension meridians (sigma_1 = sigma_2, sigma_2 = sigma_3), mean
/// stresses at the apex and the cap, and some general ones.
template <class T> Vec3<T> near_corner(std::mt19937_64& rng, double apex, double cut) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double base = u(rng) < 0.3 ? apex : (u(rng) < 0.5 && cut < apex ? cut : -8e6 + 1e7 * u(rng));
  const double q = std::pow(10.0, 2.0 + 4.7 * u(rng)); // deviator 100 Pa .. 5 MPa
  const double lode = u(rng);
  Vec3<double> dir = lode < 0.4 ? Vec3<double>(1, 1, -2) : (lode < 0.8 ? Vec3<double>(2, -1, -1) : Vec3<double>(u(rng), u(rng), u(rng)));
  dir /= dir.norm();
  const double hair = q * std::pow(10.0, -9.0 + 7.0 * u(rng)); // 1e-9 .. 1e-2 of the deviator off the meridian
  Vec3<double> p = Vec3<double>::Constant(base + (u(rng) - 0.5) * 1e3) + q * dir;
  for (int k = 0; k < 3; ++k) p[k] += hair * (u(rng) - 0.5);
  Vec3<T> out = p.cast<T>();
  std::sort(out.data(), out.data() + 3, std::greater<T>());
  return out;
}
} // namespace

TEMPLATE_TEST_CASE("the guessed regions and the walk equal the enumeration at edges, apex and cap corners", "[return][regions]",
                   float, double) {
  // Both solve an active set by the same try_active_set, so where they end on the same set the
  // bits agree; where two sets pass the tests at once (the trial within 256 eps of the size,
  // amplified by the solve's growth, of the boundary of their regions) the two stresses differ by
  // that tolerance, while Q, which jumps across a region boundary, is that of either set.
  using T = TestType;
  const auto el = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.3));
  const Mat3<T> De = detail::principal_stiffness(el.bulk(), el.shear());
  const T tol = std::is_same_v<T, double> ? T(1e-11) : T(1e3) * eps<T>;
  std::mt19937_64 rng(29);
  std::map<unsigned, int> plain_sets, capped_sets;
  int plastic = 0, identical = 0, ties = 0;
  // apex: the pyramid's; cut: the cap's sigma_T (above the apex where there is none)
  auto compare_at = [&](const auto& y, T eta, double apex, double cut, std::map<unsigned, int>& tally) {
    const Perzyna inel(y, T(1e-7));
    for (int i = 0; i < 1500; ++i) {
      const Vec3<T> p = near_corner<T>(rng, apex, cut);
      const auto [regions, all] = both_returns(y, inel, p, De, eta);
      if (all.active == 0u) continue;
      ++plastic;
      ++tally[regions.active];
      const T size = p.cwiseAbs().maxCoeff() + T(1e6);
      CHECK((regions.stress - all.stress).norm() <= tol * size);
      CHECK(std::abs(regions.overstress - all.overstress) <= tol * size);
      if (regions.active != all.active) {
        ++ties;
        continue;
      }
      CHECK((regions.Q - all.Q).norm() <= tol * (T(1) + all.Q.norm()));
      identical += regions.stress == all.stress && regions.Q == all.Q;
    }
  };
  for (double phi_deg : {10.0, 30.0, 50.0})
    for (double psi_share : {1.0, 0.3}) {
      const MohrCoulomb<T> mc(T(0.5e6), deg(T(phi_deg)), deg(T(phi_deg * psi_share)));
      const auto capped = WithTensionCutoff(mc, T(0.5) * mc.apex_mean_stress());
      for (T eta : {T(0), T(1e-3)}) {
        const double apex = double(mc.apex_mean_stress());
        compare_at(mc, eta, apex, 2 * apex, plain_sets);
        compare_at(capped, eta, apex, double(capped.cutoff_stress()), capped_sets);
      }
    }
  // every region of the pyramid (the main plane, both edges, the apex) and of the cap (alone, its
  // sigma_1 = sigma_2 edge, its corners with the main plane and with either edge)
  for (unsigned m : {1u, 3u, 5u, 7u}) CHECK(plain_sets[m] >= 5);
  for (unsigned m : {1u, 3u, 5u, 8u, 9u, 11u, 13u, 24u}) CHECK(capped_sets[m] >= 5);
  CHECK(ties <= plastic / 100);
  CHECK(identical >= (plastic - ties) * 9 / 10);
  std::ostringstream sets;
  for (const auto& [m, count] : capped_sets) sets << " " << m << ":" << count;
  WARN("near corners: " << plastic << " returns, " << ties << " at ties of two sets, " << identical
                        << " bit-identical; capped sets" << sets.str());
}
