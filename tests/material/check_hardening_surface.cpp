// testing::check_hardening_surface on the library's softening Mohr-Coulomb (each curve) and on
// the user's softening Drucker-Prager, and against surfaces with one thing wrong: a sign flipped
// in part_derivatives, an evolution whose derivative is off, a flow that turns with q.
#include "material/softening_drucker_prager.hpp"
#include "support.hpp"

#include <icefrac/testing/check_hardening_surface.hpp>
#include <icefrac/yield/softening_mohr_coulomb.hpp>

namespace check_hardening_test {
using namespace icefrac;

template <class T> using Q1 = InternalVariables<T, 1>;

TEMPLATE_TEST_CASE("every built-in hardening surface and the user's pass check_hardening_surface", "[material][testing][hardening]",
                   float, double) {
  using T = TestType;
  const Q1<T> kappa_scale = Q1<T>::Constant(T(5e-3));
  auto check = [&](const auto& h, const char* name) {
    INFO(name);
    const auto r = testing::check_hardening_surface(h, T(1e6), kappa_scale);
    INFO(r.text());
    CHECK(r.ok());
    CHECK(r.checks > 1000);
  };
  check(SofteningMohrCoulomb<T, LinearHardening<T>>({T(1e6), T(-5e7), T(2e5)}, deg(T(30)), deg(T(10))), "linear");
  check(SofteningMohrCoulomb<T, ExponentialHardening<T>>({T(1e6), T(3e5), T(2e-3)}, deg(T(30)), deg(T(10))), "exponential");
  check(SofteningMohrCoulomb<T, TabulatedHardening<T>>(
            TabulatedHardening<T>{{T(0), T(1e6)}, {T(1e-3), T(1.2e6)}, {T(3e-3), T(5e5)}}, deg(T(30)), deg(T(10))),
        "tabulated");
  check(user_hardening_test::SofteningDruckerPrager<T>{T(0.1), T(1e6), T(-2e8)}, "user's Drucker-Prager");
}

/// The user's cone with one thing wrong, chosen by `what`.
template <class T> struct Wrong : user_hardening_test::SofteningDruckerPrager<T> {
  using Base = user_hardening_test::SofteningDruckerPrager<T>;
  int what = 0;
  Wrong(Base b, int w) : Base(b), what(w) {}
  using frozen_type = typename Base::Cone;
  typename Base::Cone at(const Q1<T>& q) const noexcept {
    auto c = Base::at(q);
    if (what == 2) c.alpha *= T(1) + T(10) * q[0]; // the friction (and so the flow) turns with kappa
    return c;
  }
  Eigen::Matrix<T, 1, 1> part_derivatives(const Vec3<T>& p, const Q1<T>& q) const noexcept {
    const auto d = Base::part_derivatives(p, q);
    return what == 0 ? Eigen::Matrix<T, 1, 1>(-d) : d; // a sign flipped
  }
  InternalEvolution<T, 1> evolve(const Q1<T>& q, const Sym6<T>& d) const noexcept {
    auto e = Base::evolve(q, d);
    if (what == 1) e.by_strain *= T(1.01); // a derivative one percent off
    return e;
  }
};

TEMPLATE_TEST_CASE("check_hardening_surface catches a wrong part derivative, evolution or a turning flow",
                   "[material][testing][hardening]", float, double) {
  using T = TestType;
  const user_hardening_test::SofteningDruckerPrager<T> dp{T(0.1), T(1e6), T(-2e8)};
  const char* expect[] = {"part_derivatives", "by_strain", "potential gradient independent of q"};
  for (int what = 0; what < 3; ++what) {
    const auto r = testing::check_hardening_surface(Wrong<T>(dp, what), T(1e6), Q1<T>::Constant(T(5e-3)));
    INFO(r.text());
    CHECK_FALSE(r.ok());
    bool named = false;
    for (const auto& f : r.failures) named = named || f.find(expect[what]) != std::string::npos;
    CHECK(named);
  }
}

} // namespace check_hardening_test
