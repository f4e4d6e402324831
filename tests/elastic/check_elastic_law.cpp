// testing::check_elastic_law on the built-in law (ice, a soft and a nearly incompressible
// solid), and on laws broken on purpose: a stiffness, a compliance and a bulk modulus that are off
// by one percent must each be caught, and an anisotropic law refused as the isotropic return needs.
#include "support.hpp"

#include <icefrac/elastic/isotropic.hpp>
#include <icefrac/testing/check_elastic_law.hpp>

#include <string>

namespace check_elastic_test {
using namespace icefrac;

template <class E> void require_passes(const E& e) {
  const auto r = testing::check_elastic_law(e);
  INFO(r.text());
  CHECK(r.ok());
  CHECK(r.checks > 2000); // 50 strains and stresses, each checked many ways
  CHECK(r.skipped == 0);  // the energy is quadratic: no kink anywhere
}

/// stiffness() with one off-diagonal entry 1 percent off (stress_increment still right).
template <class T> struct WrongStiffness : IsotropicElastic<T> {
  explicit WrongStiffness(const IsotropicElastic<T>& e) : IsotropicElastic<T>(e) {}
  Mat6<T> stiffness() const noexcept {
    Mat6<T> D = IsotropicElastic<T>::stiffness();
    D(0, 1) *= T(1.01);
    return D;
  }
};

/// strain_rate() with a shear modulus 1 percent high: no longer the inverse of the stiffness.
template <class T> struct WrongCompliance : IsotropicElastic<T> {
  explicit WrongCompliance(const IsotropicElastic<T>& e) : IsotropicElastic<T>(e) {}
  Sym6<T> strain_rate(const Sym6<T>& s) const noexcept {
    const auto off = IsotropicElastic<T>::from_bulk_shear(this->bulk(), T(1.01) * this->shear());
    return off.strain_rate(s);
  }
};

/// bulk() 1 percent high: the principal-space return would use another stiffness than D.
template <class T> struct WrongBulk : IsotropicElastic<T> {
  explicit WrongBulk(const IsotropicElastic<T>& e) : IsotropicElastic<T>(e) {}
  T bulk() const noexcept { return T(1.01) * IsotropicElastic<T>::bulk(); }
};

/// A consistent law that is stiffer along x than across: right for itself, not isotropic.
template <class T> struct Orthotropic : IsotropicElastic<T> {
  explicit Orthotropic(const IsotropicElastic<T>& e) : IsotropicElastic<T>(e) {
    D_ = IsotropicElastic<T>::stiffness();
    D_(0, 0) *= T(1.2);
  }
  Sym6<T> stress_increment(const Sym6<T>& x) const noexcept { return D_ * x; }
  Sym6<T> strain_rate(const Sym6<T>& s) const noexcept { return D_.llt().solve(s); }
  Mat6<T> stiffness() const noexcept { return D_; }
  T energy_density(const Sym6<T>& s) const noexcept { return s.dot(strain_rate(s)) / T(2); }
  Mat6<T> D_;
};

bool mentions(const testing::CheckReport& r, const std::string& what) {
  for (const auto& f : r.failures)
    if (f.find(what) != std::string::npos) return true;
  return false;
}

TEMPLATE_TEST_CASE("the built-in elastic law passes check_elastic_law", "[elastic][testing]", float, double) {
  using T = TestType;
  require_passes(IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33))); // ice
  require_passes(IsotropicElastic<T>::from_young_poisson(T(1e4), T(-0.5)));   // soft, auxetic
  require_passes(IsotropicElastic<T>::from_young_poisson(T(1e11), T(0.49)));  // cond(D) = K/G ~ 50
  require_passes(IsotropicElastic<T>::from_bulk_shear(T(1e3), T(1e6)));       // K << G: soft in volume
}

TEMPLATE_TEST_CASE("check_elastic_law catches a wrong stiffness, compliance, bulk modulus or isotropy", "[elastic][testing]", float, double) {
  using T = TestType;
  const auto ice = IsotropicElastic<T>::from_young_poisson(T(9.5e9), T(0.33));
  const auto d = testing::check_elastic_law(WrongStiffness<T>(ice));
  CHECK_FALSE(d.ok());
  CHECK(mentions(d, "stress_increment(x) against stiffness() x"));
  CHECK(mentions(d, "stiffness() not symmetric"));
  const auto s = testing::check_elastic_law(WrongCompliance<T>(ice));
  CHECK_FALSE(s.ok());
  CHECK(mentions(s, "strain_rate(stress_increment(x)) against x"));
  CHECK(mentions(s, "strain_rate(s) against stiffness()^-1 s"));
  const auto k = testing::check_elastic_law(WrongBulk<T>(ice));
  CHECK_FALSE(k.ok());
  CHECK(mentions(k, "stiffness() against (K - 2G/3) 1 (x) 1 + 2G I of bulk() and shear()"));
  CHECK(k.failed < 40); // the bulk modulus alone: the stiffness, not every stress
  const Orthotropic<T> o(ice);
  const auto a = testing::check_elastic_law(o);
  CHECK_FALSE(a.ok());
  CHECK(mentions(a, "stress_increment does not turn with the strain"));
  testing::ElasticCheckOptions anisotropic;
  anisotropic.isotropic = false;
  const auto b = testing::check_elastic_law(o, anisotropic);
  INFO(b.text());
  CHECK(b.ok()); // consistent with itself
}

} // namespace check_elastic_test
