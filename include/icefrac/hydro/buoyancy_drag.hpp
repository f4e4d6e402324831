#pragma once
// Buoyancy, drag and gravity on a floating ice element, seed 001 eq 18-20 (the discrete
// mass-spring-dashpot of its Fig 11), per hexahedron node or per DEM particle.
//
//   F_b = rho_w g (L_ex L_ey L_ez)/8 * f         seed 001 eq 18, f = submerged fraction in [0, 1]
//   F_d = -1/2 rho_w C_D (L_ex L_ey)/8 |V| V     seed 001 eq 19, opposing the vertical velocity V
//   F_T = F_b + F_d - rho_r g (L_ex L_ey L_ez)/8 seed 001 eq 20
// z is up; the paper's eq 20 adds magnitudes, here gravity enters with its sign. Eq 18 is the
// fully submerged value; partial submergence follows Fig 11 b-c: zero while the element's part
// is above the waterline, growing linearly as it goes under, constant once it is submerged.
// A hexahedron node carries one eighth of the element: a top-face node the upper half of the
// element's height below it, a bottom-face node the lower half above it, so that the 8 nodes
// together carry exactly the buoyancy of the element. Drag acts once the part touches the water
// (its bottom face is wetted), with C_D = 1.05, the drag coefficient of a cube (seed 001).
#include "icefrac/core/lanes.hpp"
#include "icefrac/core/range.hpp"
#include "icefrac/core/status.hpp"
#include "icefrac/core/tensor.hpp"

#include <cmath>

namespace icefrac {

template <class T> struct HydroForce {
  T buoyancy = T(0);  ///< [N], >= 0 (up)
  T drag = T(0);      ///< [N], opposite to the vertical velocity
  T gravity = T(0);   ///< [N], <= 0 (down)
  T total = T(0);     ///< buoyancy + drag + gravity [N], seed 001 eq 20
  T submerged = T(0); ///< submerged fraction f [-] in [0, 1]
  Status status = Status::ok;
};

/// column() for many nodes of one geometry (a block's 8 corners): the constants of eq 18-20 once,
/// then per node the submerged fraction, two products and a select, with column()'s operations
/// in column()'s order (the same bits). No status per node: non-finite input gives a non-finite
/// total, which the caller checks once for the body.
template <class T> struct PreparedColumn {
  T waterline; ///< z_w [m]
  T height;    ///< [m] > 0
  T buoyancy;  ///< rho_w g V [N], fully submerged
  T drag;      ///< -1/2 rho_w C_D A [kg/m]
  T gravity;   ///< -rho_e g V [N]

  T total(T z_bottom, T vz) const noexcept {
    const T f = (waterline - z_bottom) / height;
    const T submerged = f < T(0) ? T(0) : (f > T(1) ? T(1) : f);
    return (buoyancy * submerged + (submerged > T(0) ? drag * std::abs(vz) * vz : T(0))) + gravity;
  }
  /// total() for the columns in the coefficients of an Eigen array (a body's 8 corners at once),
  /// with the same operations, in the machine's SIMD lanes where W is a multiple of their number:
  /// the clamp and the wetted test as lane masks, not branches (Eigen's select() runs lane by
  /// lane), so the same bits, NaN included.
  template <int W>
  Eigen::Array<T, W, 1> total(const Eigen::Array<T, W, 1>& z_bottom, const Eigen::Array<T, W, 1>& vz) const noexcept {
    using S = stdx::native_simd<T>;
    constexpr int L = int(S::size());
    Eigen::Array<T, W, 1> r;
    if constexpr (W % L == 0) {
      for (int i = 0; i < W; i += L) {
        const S z(z_bottom.data() + i, stdx::element_aligned), v(vz.data() + i, stdx::element_aligned);
        const S f = (S(waterline) - z) / S(height);
        S submerged = f; // f < 0 ? 0 : (f > 1 ? 1 : f)
        stdx::where(f < S(T(0)), submerged) = S(T(0));
        stdx::where(f > S(T(1)), submerged) = S(T(1));
        S wet = S(drag) * stdx::abs(v) * v;
        stdx::where(!(submerged > S(T(0))), wet) = S(T(0));
        const S t = (S(buoyancy) * submerged + wet) + S(gravity);
        t.copy_to(r.data() + i, stdx::element_aligned);
      }
    } else {
      for (int i = 0; i < W; ++i) r[i] = total(z_bottom[i], vz[i]);
    }
    return r;
  }
};

/// Which face of a hexahedron a node sits on (Fig 11 b: top, Fig 11 c: bottom).
enum class HexFace { top, bottom };

template <class T> class BuoyancyDrag {
public:
  using scalar_type = T;

  /// rho_water [kg/m^3] (seed 001: 1005), rho_element [kg/m^3] (rubble 700), both in [1, 1e5];
  /// drag_coefficient C_D [-] in [0, 100] (1.05); gravity g [m/s^2] in [1e-3, 1e3] (a small moon
  /// to a centrifuge); waterline z_w [m] in [-1e7, 1e7]. Ranges: core/range.hpp.
  BuoyancyDrag(T rho_water, T rho_element, T drag_coefficient = T(1.05), T gravity = T(9.81), T waterline = T(0))
      : rho_w_(rho_water), rho_e_(rho_element), C_D_(drag_coefficient), g_(gravity), z_w_(waterline) {
    range::density("rho_water", rho_water);
    range::density("rho_element", rho_element);
    check::closed("C_D", drag_coefficient, T(0), T(100), "[0, 100]");
    check::closed("g", gravity, T(1e-3), T(1e3), "[1e-3, 1e3] m/s^2");
    check::closed("waterline", waterline, T(-1e7), T(1e7), "[-1e7, 1e7] m");
  }

  T water_density() const noexcept { return rho_w_; }   ///< [kg/m^3]
  T element_density() const noexcept { return rho_e_; } ///< [kg/m^3]
  T drag_coefficient() const noexcept { return C_D_; }  ///< [-]
  T gravity() const noexcept { return g_; }             ///< [m/s^2]
  T waterline() const noexcept { return z_w_; }         ///< [m]

  /// Fraction [-] of a vertical column [z_bottom, z_bottom + height] below the waterline
  /// (height [m] > 0; a zero height is a point: 0 or 1).
  T submerged_fraction(T z_bottom, T height) const noexcept {
    const T depth = z_w_ - z_bottom;
    if (!(height > T(0))) return depth > T(0) ? T(1) : T(0);
    const T f = depth / height;
    return f < T(0) ? T(0) : (f > T(1) ? T(1) : f);
  }

  /// The forces on a vertical column of ice: bottom at z_bottom [m], height [m], volume [m^3],
  /// horizontal footprint [m^2] (the area that meets the water in drag), vertical velocity vz [m/s].
  HydroForce<T> column(T z_bottom, T height, T volume, T footprint, T vz) const noexcept {
    HydroForce<T> r;
    if (!std::isfinite(z_bottom) || !std::isfinite(height) || !std::isfinite(volume) || !std::isfinite(footprint) ||
        !std::isfinite(vz)) {
      r.status = Status::non_finite_input;
      return r;
    }
    r.submerged = submerged_fraction(z_bottom, height);
    r.buoyancy = rho_w_ * g_ * volume * r.submerged;                                              // seed 001 eq 18
    r.drag = r.submerged > T(0) ? -T(0.5) * rho_w_ * C_D_ * footprint * std::abs(vz) * vz : T(0); // seed 001 eq 19
    r.gravity = -rho_e_ * g_ * volume;
    r.total = r.buoyancy + r.drag + r.gravity; // seed 001 eq 20
    if (!(std::isfinite(r.total) && std::isfinite(r.buoyancy) && std::isfinite(r.drag) && std::isfinite(r.gravity))) {
      r = HydroForce<T>{}; // a volume or speed whose forces overflow: nothing, said so
      r.status = Status::out_of_range;
      return r;
    }
    if (!(height > T(0))) r.status = Status::degenerate;
    return r;
  }

  /// The columns of height [m] > 0, volume [m^3] >= 0 and footprint [m^2] >= 0, all finite
  /// (ParameterError otherwise), prepared for PreparedColumn::total.
  PreparedColumn<T> prepare(T height, T volume, T footprint) const {
    check::require(std::isfinite(height) && height > T(0), "height", height, "(0, inf) m");
    check::require(std::isfinite(volume) && volume >= T(0), "volume", volume, "[0, inf) m^3");
    check::require(std::isfinite(footprint) && footprint >= T(0), "footprint", footprint, "[0, inf) m^2");
    return {z_w_, height, rho_w_ * g_ * volume, -T(0.5) * rho_w_ * C_D_ * footprint, -rho_e_ * g_ * volume};
  }

  /// One node of a hexahedron of edge lengths L_ex, L_ey, L_ez [m] (seed 001 eq 18-20 per node):
  /// the node at height z_node [m] on the given face, vertical velocity vz [m/s].
  HydroForce<T> hex_node(HexFace face, T z_node, T L_ex, T L_ey, T L_ez, T vz) const noexcept {
    const T half = L_ez / T(2);
    const T z_bottom = face == HexFace::top ? z_node - half : z_node;
    return column(z_bottom, half, L_ex * L_ey * L_ez / T(8), L_ex * L_ey / T(8), vz);
  }

  /// A DEM particle (block) centred at z_centre [m], of the given height [m], volume [m^3] and
  /// footprint [m^2], vertical velocity vz [m/s].
  HydroForce<T> particle(T z_centre, T height, T volume, T footprint, T vz) const noexcept {
    return column(z_centre - height / T(2), height, volume, footprint, vz);
  }

  /// Draft of a freely floating element [m]: submerged depth at rest, f = rho_element / rho_water
  /// of its height (capped at the height: an element denser than water sinks).
  T draft(T height) const noexcept {
    const T f = rho_e_ / rho_w_;
    return (f < T(1) ? f : T(1)) * height;
  }

  /// dF_b/d(depth) [N/m] = rho_w g volume/height while partly submerged: the hydrostatic spring of
  /// Fig 11, for the stable time step of an explicit scheme.
  T spring_stiffness(T height, T volume) const noexcept { return rho_w_ * g_ * volume / height; }

private:
  T rho_w_, rho_e_, C_D_, g_, z_w_;
};

} // namespace icefrac
