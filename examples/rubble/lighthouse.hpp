#pragma once
// The Norstromsgrund lighthouse at the waterline (seed 001 section 2, Fig 1): a rigid vertical
// cylinder of diameter D = 7.5 m on the z axis, carrying 9 load panels of 1.21 m that each
// cover alpha_0 = 18 degrees, 162 degrees in all, and measure the force normal to their face.
//
// Panel layout (eq 3-4 with theta = 45 degrees, n = 5): panel i's centre lies at the azimuth
// theta - (n - i) alpha_0 from North, so panel 5 faces the incoming ice. In the scene's frame
// (Y along the drift, the ice arriving from -Y) a point of the wall whose outward normal is
// (n_x, n_y) has the angle a = atan2(-n_x, -n_y) from the drift's upstream direction; panel i
// covers a in [(i - n) alpha_0 - alpha_0/2, (i - n) alpha_0 + alpha_0/2] (i = 1 on the +X side,
// which is north-west of the drift for theta = 45: panel 1 faces North-North-West, panel 9
// East-South-East). Points with |a| > 81 degrees load the structure but no panel.
#include "scene_data.hpp"

#include <icefrac/core/angle.hpp>
#include <icefrac/core/tensor.hpp>
#include <icefrac/measure/panels.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace icefrac::rubble {

template <class T> struct Lighthouse {
  /// Angle of a wall point from the upstream direction (-Y) [rad], positive toward -X.
  static T angle(const Vec3<T>& normal) noexcept { return std::atan2(-normal[0], -normal[1]); }

  /// The panel's own outward unit normal (0-based index): the direction its load cell measures.
  static Vec3<T> panel_normal(int index) noexcept {
    const T a = deg(T(panel_angle_deg)) * T(index + 1 - panel_facing_drift);
    return Vec3<T>(-std::sin(a), -std::cos(a), T(0));
  }
};

/// A block's horizontal footprint: a rectangle of centre (x, y) relative to the lighthouse
/// axis [m], unit axis u (its other axis is u turned +90 degrees) and half sides [m].
template <class T> struct Footprint {
  T x, y;
  T ux, uy;
  T half_u, half_w;
};

/// Where a footprint meets the wall: the wall's arc inside the rectangle.
template <class T> struct WallCrush {
  T depth = T(-1);  ///< R - distance from the axis to the rectangle [m], > 0 in contact
  T chord = T(0);   ///< between the ends of the arc inside the rectangle [m]: the crushed width
  T arc_from = T(0), arc_to = T(0); ///< the arc's ends, as angles from the upstream direction [rad] (Lighthouse::angle)
  T normal_x = T(0), normal_y = T(-1); ///< unit, from the axis toward the arc's middle
  T extent = T(0);  ///< the rectangle's extent along that normal [m]
  bool through = false; ///< the whole rectangle lies inside the wall: crushed through
};

/// The crushed width is the chord of the arc because a uniform pressure p on an arc of height H
/// has the resultant p H chord along the arc's middle normal: C_x H chord is the crushing force
/// of the part of a block the wall has entered (seed 001 eq 6-7 over the true contact area).
/// A rectangle much smaller than the wall holds one arc at most.
template <class T> WallCrush<T> crush_footprint(const Footprint<T>& f, T R) noexcept {
  WallCrush<T> c;
  const T wx = -f.uy, wy = f.ux;
  // distance from the axis (the origin) to the rectangle
  const T qu = -(f.x * f.ux + f.y * f.uy), qw = -(f.x * wx + f.y * wy);
  const T du = std::max(std::abs(qu) - f.half_u, T(0)), dw = std::max(std::abs(qw) - f.half_w, T(0));
  c.depth = R - std::hypot(du, dw);
  if (!(c.depth > T(0))) return c;
  const std::array<T, 4> cu{-f.half_u, f.half_u, f.half_u, -f.half_u}, cw{-f.half_w, -f.half_w, f.half_w, f.half_w};
  std::array<T, 4> px{}, py{};
  bool inside = true;
  for (int k = 0; k < 4; ++k) {
    px[std::size_t(k)] = f.x + cu[std::size_t(k)] * f.ux + cw[std::size_t(k)] * wx;
    py[std::size_t(k)] = f.y + cu[std::size_t(k)] * f.uy + cw[std::size_t(k)] * wy;
    inside = inside && std::hypot(px[std::size_t(k)], py[std::size_t(k)]) < R;
  }
  const T centre = std::atan2(f.y, f.x);
  T lo = std::numeric_limits<T>::infinity(), hi = -lo;
  for (int k = 0; k < 4; ++k) { // the circle against each edge P0 + s (P1 - P0), s in [0, 1]
    const std::size_t a = std::size_t(k), b = std::size_t((k + 1) % 4);
    const T ex = px[b] - px[a], ey = py[b] - py[a];
    const T A = ex * ex + ey * ey, B = T(2) * (px[a] * ex + py[a] * ey), C = px[a] * px[a] + py[a] * py[a] - R * R;
    const T disc = B * B - T(4) * A * C;
    if (!(disc >= T(0))) continue;
    for (const T sign : {T(-1), T(1)}) {
      const T s = (-B + sign * std::sqrt(disc)) / (T(2) * A);
      if (!(s >= T(0) && s <= T(1))) continue;
      T d = std::atan2(py[a] + s * ey, px[a] + s * ex) - centre;
      d = std::remainder(d, T(2) * T(std::numbers::pi));
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  }
  T mid = centre;
  if (hi > lo) {
    c.chord = T(2) * R * std::sin((hi - lo) / T(2));
    mid = centre + (lo + hi) / T(2);
  } else {
    c.through = inside;
  }
  c.normal_x = std::cos(mid);
  c.normal_y = std::sin(mid);
  c.extent = T(2) * (f.half_u * std::abs(c.normal_x * f.ux + c.normal_y * f.uy) + f.half_w * std::abs(c.normal_x * wx + c.normal_y * wy));
  // the arc as panel angles (Lighthouse::angle turns the other way round, by the same amount)
  const T a = Lighthouse<T>::angle(Vec3<T>(c.normal_x, c.normal_y, T(0))), half_arc = hi > lo ? (hi - lo) / T(2) : T(0);
  c.arc_from = a - half_arc;
  c.arc_to = a + half_arc;
  return c;
}

/// The share [-] of the arc [from, to] (Lighthouse::angle units, rad) that lies on panel `index`
/// (0-based); a point arc counts whole on the panel that holds it.
template <class T> T panel_share(int index, T from, T to) noexcept {
  const T w = deg(T(panel_angle_deg));
  const T lo = (T(index + 1 - panel_facing_drift) - T(0.5)) * w, hi = lo + w;
  if (!(to > from)) return from >= lo && from < hi ? T(1) : T(0);
  return std::max(T(0), std::min(hi, to) - std::max(lo, from)) / (to - from);
}

/// The panels as the library's layout (icefrac/measure/panels.hpp): panel i centred at the
/// azimuth theta - (n - i) alpha_0 (eq 3-4), for ice drifting from theta [rad]. Its resolve(p,
/// theta, 0) is the global load: P_y along e(theta), towards the oncoming ice (a head-on load is
/// negative, as eq 2 gives it), P_x across, P_t (mu = 0: ice-structure friction is measured by no
/// panel).
template <class T> PanelLayout<T> panel_layout(T theta) {
  const T a0 = deg(T(panel_angle_deg));
  return PanelLayout<T>(panel_count, a0, theta - T(panel_facing_drift - 1) * a0);
}

} // namespace icefrac::rubble
