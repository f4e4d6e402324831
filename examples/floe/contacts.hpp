#pragma once
// Contact between unbonded elements and with the structure (README, "Contact"): convex overlap,
// the area laws of area_contact.hpp, Coulomb friction with friction decay, viscous damping. A
// force at a point of a deforming element is shared between its node and its stencil with the
// weights that interpolate the point's motion, so momentum and angular momentum stay exact.
// Histories (tangential spring, overlap allowance) are kept sorted by pair key.
#include "floe.hpp"

#include "../scene/parallel.hpp"

namespace icefrac::floe {

template <class T>
auto Floe<T>::weights(int k, const Vec2<T>& point, std::vector<T>& w) const -> Weights {
  const Element<T>& e = elements_[std::size_t(k)];
  Weights r;
  w.clear();
  if (e.mode != Mode::continuum) return r;
  // p = x_e + M (P - X_e) and M = F + G with F = sum_j d_j (x) a_j: dp = dx_e + dF (P - X_e),
  // so the node weights are a_j . (P - X_e) and 1 - their sum
  const Mat2<T> M = e.F + e.G;
  const T det = M.determinant();
  const Vec2<T> Xp = det > T(0) ? Vec2<T>(M.inverse() * (point - e.x)) : Vec2<T>(point - e.x);
  for (const auto& en : stencil_[std::size_t(k)]) {
    const T s = en.a.dot(Xp);
    w.push_back(s);
    r.own -= s;
  }
  r.count = int(w.size());
  return r;
}

template <class T>
Vec2<T> Floe<T>::point_velocity(int k, const Vec2<T>& point, const Weights& wt, const std::vector<T>& w) const {
  const Element<T>& e = elements_[std::size_t(k)];
  if (e.mode == Mode::rigid) return e.v + e.omega * perp<T>(point - e.x);
  Vec2<T> v = wt.own * e.v;
  const auto& st = stencil_[std::size_t(k)];
  for (int i = 0; i < wt.count; ++i) v += w[std::size_t(i)] * elements_[std::size_t(st[std::size_t(i)].j)].v;
  return v;
}

template <class T>
void Floe<T>::apply(int k, const Vec2<T>& point, const Vec2<T>& f, const Weights& wt, const std::vector<T>& w) {
  Element<T>& e = elements_[std::size_t(k)];
  if (e.mode == Mode::rigid) {
    e.f += f;
    e.torque += cross<T>(point - e.x, f);
    return;
  }
  e.f += wt.own * f;
  const auto& st = stencil_[std::size_t(k)];
  for (int i = 0; i < wt.count; ++i) elements_[std::size_t(st[std::size_t(i)].j)].f += w[std::size_t(i)] * f;
}

template <class T> bool Floe<T>::bonded(int a, int b) const noexcept {
  for (const auto& en : stencil_[std::size_t(a)])
    if (en.j == b) return true;
  for (int bd : adjacency_[std::size_t(a)])
    if (bonds_[std::size_t(bd)].alive && other(bonds_[std::size_t(bd)], a) == b) return true;
  return false;
}

template <class T> auto Floe<T>::previous(PairKey key) const noexcept -> History {
  auto it = std::lower_bound(history_.begin(), history_.end(), key, [](const History& h, PairKey k) { return h.key < k; });
  if (it != history_.end() && it->key == key) {
    History h = *it;
    h.found = true;
    return h;
  }
  return History{key, Spring{}, T(0), false};
}

template <class T> void Floe<T>::contacts() {
  const std::size_t n = elements_.size();
  if (!candidates_valid_ || body_radius_.size() != n) { // a cut changed shapes: new body radii
    body_radius_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Element<T>& e = elements_[k];
      body_radius_[k] = bounding_radius(e.shape, e.mode == Mode::continuum ? e.X : Vec2<T>(Vec2<T>::Zero()));
    }
    candidates_valid_ = false;
  }
  shapes_.resize(n);
  xs_.resize(n);
  rs_.resize(n);
  rb_.resize(n);
  shape_ready_.assign(n, 0);
  scene::parallel_for(std::ptrdiff_t(n), [&](std::ptrdiff_t k) {
    xs_[std::size_t(k)] = Vec3<T>(elements_[std::size_t(k)].x[0], elements_[std::size_t(k)].x[1], T(0));
    rb_[std::size_t(k)] = radius_bound(std::size_t(k));
  });
  std::vector<History> next;
  structure_force_ = T(0);
  reaction_.setZero();
  contact_width_ = T(0);
  touching_.clear();
  e_.contact = T(0);
  element_contacts(next);
  structure_contacts(next);
  std::sort(next.begin(), next.end(), [](const History& a, const History& b) { return a.key < b.key; });
  history_.swap(next);
}

/// An upper bound of element k's bounding radius without its polygon. A continuum element's
/// vertices are x + M (P - X) with M = F + G, and |M (P - X)| <= sigma_max(M) |P - X|; a rigid
/// one's are its body polygon turned. Padded by rounding, so the polygon's computed radius
/// never exceeds it.
template <class T> T Floe<T>::radius_bound(std::size_t k) const noexcept {
  const Element<T>& e = elements_[k];
  const T s = e.mode == Mode::continuum ? max_stretch<T>(e.F + e.G) : T(1);
  const T eps = T(64) * std::numeric_limits<T>::epsilon();
  return s * body_radius_[k] * (T(1) + eps) + eps * e.x.cwiseAbs().maxCoeff();
}

/// The polygon and bounding radius of element k now, computed once a step for the elements
/// a contact test needs.
template <class T> void Floe<T>::need_shape(std::size_t k) {
  if (shape_ready_[k]) return;
  shapes_[k] = current_shape(k);
  rs_[k] = bounding_radius(shapes_[k], elements_[k].x);
  shape_ready_[k] = 1;
}

/// Verlet list: the search runs with a skin s and keeps the unbonded pairs within
/// r_i + r_j + s, r the radius bound. While every element has moved by |x - x_0| and its bound
/// grown by r - r_0 less than s/2 in all since then, a pair left out is still farther apart
/// than r_i + r_j, so the list holds every pair whose bounding circles overlap. Bonds change only
/// in fragment(), which invalidates the list. A non-finite position fails the check, and the
/// search then reports it.
template <class T> void Floe<T>::update_candidates() {
  const std::size_t n = elements_.size();
  const T skin = p_.contact_skin * p_.element_size; // 0: never valid, a search every step
  bool valid = candidates_valid_ && built_x_.size() == n;
  for (std::size_t k = 0; valid && k < n; ++k)
    valid = (elements_[k].x - built_x_[k]).norm() + std::max(rb_[k] - built_r_[k], T(0)) < skin / T(2);
  if (valid) return;
  const auto& pairs = search_.find(xs_, rb_, T(1), skin);
  candidates_.clear();
  for (const auto& pr : pairs)
    if (!bonded(pr.i, pr.j)) candidates_.push_back(pr);
  built_x_.resize(n);
  for (std::size_t k = 0; k < n; ++k) built_x_[k] = elements_[k].x;
  built_r_ = rb_;
  candidates_valid_ = true;
  ++searches_;
}

/// Unbonded element pairs whose bounding circles overlap, in (i, j) order (the candidates
/// are sorted): the same pairs in the same order as a search without skin every step.
template <class T> void Floe<T>::element_contacts(std::vector<History>& next) {
  update_candidates();
  std::vector<T> wa, wb;
  for (const auto& pr : candidates_) {
    const Vec3<T> d = xs_[std::size_t(pr.j)] - xs_[std::size_t(pr.i)];
    const T bound = rb_[std::size_t(pr.i)] + rb_[std::size_t(pr.j)];
    if (!(d.squaredNorm() < bound * bound)) continue; // then the exact test fails too
    need_shape(std::size_t(pr.i));
    need_shape(std::size_t(pr.j));
    const T reach = rs_[std::size_t(pr.i)] + rs_[std::size_t(pr.j)];
    if (!(d.squaredNorm() < reach * reach)) continue; // the search's own test, without skin
    const Overlap<T> o = overlap(shapes_[std::size_t(pr.i)], shapes_[std::size_t(pr.j)], elements_[std::size_t(pr.i)].x);
    if (!o.touching) continue;
    const Weights ta = weights(pr.i, o.point, wa), tb = weights(pr.j, o.point, wb);
    const Vec2<T> vrel = point_velocity(pr.i, o.point, ta, wa) - point_velocity(pr.j, o.point, tb, wb);
    const PairKey key = PairKey::between(pr.i, pr.j);
    const T m = effective_mass(elements_[std::size_t(pr.i)].mass, elements_[std::size_t(pr.j)].mass);
    const bool fresh = std::binary_search(fresh_.begin(), fresh_.end(), key);
    const Vec2<T> f = contact_force(ice_ice_, key, o, vrel, m, fresh, next);
    apply(pr.i, o.point, f, ta, wa);
    apply(pr.j, o.point, Vec2<T>(-f), tb, wb);
  }
}

/// Element k against the structure; for the pier, its depth field d(x) (the least distance to
/// its edges) at the contact point goes to pier_depth, and the normal to the nearest edge.
template <class T> Overlap<T> Floe<T>::structure_overlap(std::size_t k, T& pier_depth) const {
  const Element<T>& e = elements_[k];
  Overlap<T> o;
  if (p_.structure == Structure::wall) {
    if (e.x[0] + rs_[k] < T(0)) return o;
    return overlap_half_plane(shapes_[k], Vec2<T>(1, 0), T(0));
  }
  if ((e.x - Vec2<T>(p_.pier_radius, T(0))).norm() > rs_[k] + p_.pier_radius) return o;
  o = overlap(shapes_[k], pier_, e.x);
  if (!o.touching) return o;
  T best = std::numeric_limits<T>::infinity();
  for (int i = 0; i < pier_.n; ++i) {
    const Vec2<T> ed = pier_.next(i) - pier_[i];
    const Vec2<T> out(ed[1] / ed.norm(), -ed[0] / ed.norm()); // outward normal of a ccw edge
    const T d = out.dot(pier_[i] - o.point);
    if (d < best) {
      best = d;
      o.normal = -out; // from the element into the pier
    }
  }
  pier_depth = std::max(best, T(0));
  return o;
}

/// Every element against the structure, in element order; the structure's force, reaction and
/// contact width are summed here.
template <class T> void Floe<T>::structure_contacts(std::vector<History>& next) {
  std::vector<T> wa;
  const Vec2<T> pier_centre(p_.pier_radius, T(0));
  for (std::size_t k = 0; k < elements_.size(); ++k) {
    const Vec2<T>& x = elements_[k].x; // far from the structure by the radius bound: skipped below too
    if (p_.structure == Structure::wall ? x[0] + rb_[k] < T(0) : (x - pier_centre).norm() > rb_[k] + p_.pier_radius) continue;
    need_shape(k);
    T pier_depth = T(0);
    const Overlap<T> o = structure_overlap(k, pier_depth);
    if (!o.touching) continue;
    const Weights ta = weights(int(k), o.point, wa);
    const Vec2<T> vrel = point_velocity(int(k), o.point, ta, wa);
    const T before = e_.contact;
    const Vec2<T> f = contact_force(ice_wall_, PairKey::with_structure(int(k)), o, vrel, elements_[k].mass, false, next);
    if (e_.contact > before) {
      // exact potential of the flat face instead of F delta / 2 (area_contact.hpp)
      const auto law_normal = ice_wall_.normal().response(o.depth, o.chord);
      const T depth = p_.structure == Structure::wall ? o.point[0] : pier_depth;
      e_.contact += ice_wall_.normal().wall_energy(o.area, std::max(depth, T(0))) - law_normal.energy;
    }
    apply(int(k), o.point, f, ta, wa);
    reaction_ -= f;
    structure_force_ -= f[0];
    contact_width_ += o.chord;
    touching_.push_back(int(k));
  }
}

/// Force on body 1 [N]; books energies.
template <class T>
template <class Law>
Vec2<T> Floe<T>::contact_force(const Law& law, PairKey key, const Overlap<T>& o, const Vec2<T>& vrel, T m, bool fresh,
                               std::vector<History>& next) {
  ContactKinematics<T, 2> kin;
  kin.overlap = o.depth;
  kin.effective_radius = o.chord;
  kin.normal_speed = vrel.dot(o.normal);
  kin.tangential_velocity = vrel - kin.normal_speed * o.normal;
  kin.effective_mass = m;
  const History h = previous(key);
  T allowance = h.allowance;
  if (!h.found && fresh) allowance = o.depth; // first touch right after a cut
  allowance = std::min(allowance, o.depth);
  kin.overlap = o.depth - allowance;
  const Spring s0 = project_spring(h.spring, o.normal);
  const auto r = law.update(s0, kin, dt_);
  if (!succeeded(r.status)) return Vec2<T>::Zero();
  e_.friction += r.friction_dissipated;
  e_.damping += r.damping_dissipated;
  e_.contact += r.elastic_energy;
  next.push_back({key, r.spring, allowance, true});
  return -r.normal_force * o.normal + r.tangential_force;
}

} // namespace icefrac::floe
