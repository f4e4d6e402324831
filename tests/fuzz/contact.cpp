// libFuzzer harness: the composed contact law (contact/contact.hpp), Hertz or linear normal,
// Coulomb friction with decay, viscous damping, 2D and 3D. Contract: an ok update returns a
// finite, non-negative normal force, a finite tangential force within the Coulomb limit and a
// finite spring; any other Status returns the spring as it was.
#include "contract.hpp"
#include "input.hpp"

#include <icefrac/contact/contact.hpp>
#include <icefrac/contact/friction.hpp>
#include <icefrac/contact/hertz.hpp>

#include <cmath>
#include <limits>

using namespace icefrac;

namespace {
template <class T, int D, class C> void drive(const C& c, T mu_max, fuzz::Input& in) {
  TangentialSpring<T, D> s;
  for (int k = 0; k < D; ++k) s.displacement[k] = T(in.decade(-12, 0));
  ContactKinematics<T, D> k;
  k.overlap = T(in.decade(-12, 0));
  k.normal_speed = T(in.decade(-6, 2));
  for (int j = 0; j < D; ++j) k.tangential_velocity[j] = T(in.decade(-6, 2));
  k.effective_radius = T(in.decade(-4, 2));
  k.effective_mass = T(in.decade(-3, 6));
  const T dt = T(in.decade(-9, -1));
  const auto r = c.update(s, k, dt);
  if (r.status == Status::ok) {
    ICEFRAC_FUZZ_REQUIRE(std::isfinite(r.normal_force) && r.normal_force >= T(0) && r.tangential_force.allFinite() &&
                             r.spring.displacement.allFinite(),
                         "contact: ok with non-finite or pulling force");
    // stableNorm: the squares of a force near 1e-22 N are subnormal in float, and norm() loses bits
    ICEFRAC_FUZZ_REQUIRE(r.tangential_force.stableNorm() <= mu_max * r.normal_force * (T(1) + T(64) * std::numeric_limits<T>::epsilon()) +
                             std::numeric_limits<T>::min(),
                         "contact: tangential force beyond the Coulomb limit");
  } else {
    bool kept = true;
    for (int j = 0; j < D; ++j)
      kept = kept && (r.spring.displacement[j] == s.displacement[j] ||
                      (std::isnan(r.spring.displacement[j]) && std::isnan(s.displacement[j])));
    ICEFRAC_FUZZ_REQUIRE(kept, "contact: refused step changed the spring");
  }
}

template <class T, int D> void run(fuzz::Input& in) {
  const T mu_s = T(in.in(0.01, 1.0)); // one read per statement: argument order differs between compilers
  const T mu_d = T(in.in(0.01, 1.0));
  const T d_c = T(in.in(0.01, 10.0));
  const T ratio = T(in.in(0.1, 1.0));
  const auto fr = CoulombFriction<T>::make(FrictionDecay<T>::make(mu_s, mu_d, d_c), ratio);
  const T mu_max = std::max(mu_s, mu_d);
  if (in.flag()) {
    const Contact<HertzNormal<T>, CoulombFriction<T>, ViscousDamping<T>> c{HertzNormal<T>::make(T(in.in(1e6, 1e11))), fr,
                                                                            ViscousDamping<T>::make(T(in.in(0.0, 1.0)))};
    drive<T, D>(c, mu_max, in);
  } else {
    const Contact<LinearNormal<T>, CoulombFriction<T>, ViscousDamping<T>> c{LinearNormal<T>::make(T(in.in(1e3, 1e10))), fr,
                                                                             ViscousDamping<T>::make(T(in.in(0.0, 1.0)))};
    drive<T, D>(c, mu_max, in);
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  try {
    const int which = in.choice(4);
    if (which == 0) run<float, 2>(in);
    else if (which == 1) run<float, 3>(in);
    else if (which == 2) run<double, 2>(in);
    else run<double, 3>(in);
  } catch (const ParameterError&) {
  }
  return 0;
}
