#pragma once
// Building the floe scene: the tessellated disc to elements and bonds, the first stencils, the
// contact laws, the structure and the time step.
#include "floe.hpp"
#include "voronoi.hpp"

#include <icefrac/contact/hertz.hpp>

#include <numeric>

namespace icefrac::floe {

template <class T>
Floe<T>::Floe(const Params<T>& p)
    : p_(p), elastic_(Elastic::from_young_poisson(p.young, p.poisson)),
      material_(elastic_, Perzyna<Yield>{Yield{MohrCoulomb<T>{p.cohesion, p.friction_angle}, p.tension_cutoff}, p.fluidity}),
      plane_(material_), criterion_(FragmentationCriterion<T>::make(p.cohesion, p.friction_angle, p.strength_ref)),
      size_law_(SizeDependentStrength<PowerLawStrength<T>>::make(
          PowerLawStrength<T>::make(p.strength_ref, p.strength_size, p.strength_exponent, T(0.01) * p.min_fragment),
          p.min_fragment)),
      ice_ice_(make_law<AreaSquaredNormal<T>>(p, T(2), p.friction_ice_static, p.friction_ice_dynamic, p.friction_ice_decay)),
      ice_wall_(make_law<AreaNormal<T>>(p, T(1), p.friction_wall_static, p.friction_wall_dynamic, p.friction_wall_decay)),
      rng_(p.seed ^ 0x9e3779b97f4a7c15ULL) {
  check_params(p);
  const Tessellation<T> tess = voronoi_disc<T>(p.radius, p.element_size, p.seed, 0, p.lloyd);
  const Vec2<T> shift(-p.radius - p.gap, T(0)); // leading edge at x = -gap, structure face at x = 0
  for (const auto& c : tess.cells) {
    Element<T> e;
    e.shape = c;
    for (int k = 0; k < e.shape.n; ++k) e.shape.v[std::size_t(k)] += shift;
    e.area = area(e.shape);
    e.X = centroid(e.shape);
    e.x = e.X;
    e.v = Vec2<T>(p.speed, T(0));
    e.mass = p.density * p.thickness * e.area;
    elements_.push_back(e);
  }
  for (const auto& f : tess.faces) bonds_.push_back({f.a, f.b, f.p0 + shift, f.p1 + shift, true});
  adjacency_.assign(elements_.size(), {});
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    adjacency_[std::size_t(bonds_[b].a)].push_back(int(b));
    adjacency_[std::size_t(bonds_[b].b)].push_back(int(b));
  }
  stencil_.assign(elements_.size(), {});
  fbuf_.assign(elements_.size(), {});
  std::vector<int> all(elements_.size());
  std::iota(all.begin(), all.end(), 0);
  rebuild(all);
  fragments_ = count_fragments();
  if (p.structure == Structure::pier) // a flat edge faces the floe
    pier_ = regular_polygon<T>(Vec2<T>(p.pier_radius, T(0)), p.pier_radius, 32, rim_tag, std::numbers::pi_v<T> / T(32));
  wave_speed_ = std::sqrt(p.young / (p.density * (T(1) - p.poisson * p.poisson)));
  dt_ = stable_step();
  energy0_ = kinetic_energy();
  e_.kinetic = energy0_;
}

template <class T>
template <class Normal>
Contact<Normal, typename Floe<T>::Friction, ViscousDamping<T>> Floe<T>::make_law(const Params<T>& p, T modulus_factor, T mu_s,
                                                                                 T mu_d, T decay) {
  // E* of ice on ice is E/(2(1 - nu^2)), ice on a rigid face E/(1 - nu^2) (contact/normal.hpp)
  const T E_star = p.young / (modulus_factor * (T(1) - p.poisson * p.poisson));
  const T k_line = HertzLineNormal<T>::make(E_star, p.thickness).stiffness();
  return {Normal::make(k_line, p.element_size),
          Friction::make(FrictionDecay<T>::make(mu_s, mu_d, decay), mindlin_stiffness_ratio(p.poisson)),
          ViscousDamping<T>::make(p.contact_damping)};
}

/// The smallest element's equivalent diameter [m]: it sets the time step.
template <class T> T Floe<T>::min_size() const noexcept {
  T d = std::numeric_limits<T>::infinity();
  for (const auto& e : elements_) d = std::min(d, e.size());
  return d;
}

} // namespace icefrac::floe
