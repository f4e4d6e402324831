#pragma once
// Fragmentation: an element whose stress meets the criterion is cut along the plane it
// selects; the pieces share the parent's bonds by side, and every element whose bonds changed
// refits its stencil (or turns rigid when it cannot). The elastic energy a step's cuts release
// is booked as fracture dissipation.
#include "floe.hpp"

#include <numeric>

namespace icefrac::floe {

template <class T> std::vector<int> Floe<T>::fragment_ids() const {
  std::vector<int> parent(elements_.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[std::size_t(a)] != a) a = parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
    return a;
  };
  for (const auto& b : bonds_)
    if (b.alive) {
      const int ra = find(b.a), rb = find(b.b);
      if (ra != rb) parent[std::size_t(std::max(ra, rb))] = std::min(ra, rb);
    }
  std::vector<int> id(elements_.size());
  for (std::size_t k = 0; k < elements_.size(); ++k) id[k] = find(int(k));
  return id;
}

template <class T> int Floe<T>::count_fragments() const {
  const auto id = fragment_ids();
  int n = 0;
  for (std::size_t k = 0; k < id.size(); ++k) n += id[k] == int(k);
  return n;
}

/// Serial, in element order: the conjugate-plane draws are reproducible.
template <class T> void Floe<T>::fragment() {
  std::vector<int> touched;
  T before = 0;
  bool any = false;
  const std::size_t n0 = elements_.size();
  strength_.resize(n0);
  strength_area_.resize(n0, T(-1));
  for (std::size_t k = 0; k < n0; ++k) {
    Element<T>& e = elements_[k];
    if (e.mode != Mode::continuum) continue;
    if (strength_area_[k] != e.area) { // the strength is a power of the size: only a cut changes it
      strength_[k] = size_law_.evaluate(e.size());
      strength_area_[k] = e.area;
    }
    const SizeStrength<T>& ss = strength_[k];
    if (!ss.may_split) continue;
    Sym6<T> sig = e.state.stress; // Cauchy in the x-y block, sigma_zz as is
    const Eigen::Matrix<T, 3, 1> c = cauchy(k);
    sig[0] = c[0];
    sig[1] = c[1];
    sig[5] = sqrt2<T> * c[2];
    const FragmentationCheck<T> chk = criterion_.check(sig, ss.tensile_strength);
    if (!chk.fires()) continue;
    if (!any) { // energy before the first cut of this step
      before = internal_energy();
      any = true;
    }
    const T u = std::uniform_real_distribution<T>(T(0), T(1))(rng_);
    const InPlaneStress<T> s2{c[0], c[1], c[2]};
    const FracturePlane2<T> plane = criterion_.plane(s2, chk.mode, conjugate_from_uniform(u));
    if (cut(int(k), plane.normal, touched)) {
      ++cuts_;
      if (first_cut_ < T(0)) first_cut_ = t_;
    }
  }
  if (!any) return;
  stencil_.resize(elements_.size());
  fbuf_.resize(elements_.size());
  rebuild(touched);
  fragments_ = count_fragments();
  candidates_valid_ = false; // new elements, and pairs that were bonded are not any more
  std::sort(fresh_.begin(), fresh_.end());
  const T after = internal_energy();
  e_.fracture += before - after;
  dt_ = std::min(dt_, stable_step());
}

/// Cuts element k by the line through its centroid with world normal n. Returns false (and
/// changes nothing) when a piece would be a sliver.
template <class T> bool Floe<T>::cut(int k, const Vec2<T>& n_world, std::vector<int>& touched) {
  Element<T>& e = elements_[std::size_t(k)];
  Vec2<T> n = (e.F + e.G).transpose() * n_world; // the line x_e + M (X - X_e), pulled back
  if (!(n.norm() > T(0))) return false;
  n.normalize();
  const auto [minus, plus] = split(e.shape, e.X, n, crack_tag);
  const T am = area(minus), ap = area(plus);
  if (!(am > T(0.05) * e.area && ap > T(0.05) * e.area)) return false;
  Element<T> q = e; // the plus piece: velocity, stress and internal variables inherited
  const Vec2<T> X0 = e.X, x0 = e.x;
  const T m0 = e.mass;
  e.shape = minus;
  e.area = am;
  e.X = centroid(minus);
  q.shape = plus;
  q.area = ap;
  q.X = centroid(plus);
  // masses in proportion to the areas: they sum to m exactly
  e.mass = m0 * am / (am + ap);
  q.mass = m0 - e.mass;
  const Mat2<T> M0 = e.F + e.G; // the pieces are the parts of the parent's current shape
  e.x = x0 + M0 * (e.X - X0);
  q.x = x0 + M0 * (q.X - X0);
  e.generation += 1;
  q.generation = e.generation;
  e.cut_this_step = q.cut_this_step = true;
  const int kq = int(elements_.size());
  elements_.push_back(q);
  adjacency_.push_back({});
  rewire(k, kq, n, n.dot(X0), touched);
  return true;
}

/// Element k was cut into k (side n.X < off) and kq: each of k's live faces goes to the piece
/// on its side, a face the cut crosses is split between both. Every pair involved is fresh.
template <class T> void Floe<T>::rewire(int k, int kq, const Vec2<T>& n, T off, std::vector<int>& touched) {
  const Element<T>& em = elements_[std::size_t(k)];
  const Element<T>& q = elements_[std::size_t(kq)];
  std::vector<int> old = adjacency_[std::size_t(k)];
  adjacency_[std::size_t(k)].clear();
  touched.push_back(k);
  touched.push_back(kq);
  fresh_.push_back(PairKey::between(k, kq)); // the two pieces: they touch along the crack
  for (int b : old) {
    if (!bonds_[std::size_t(b)].alive) continue;
    Bond<T> bd = bonds_[std::size_t(b)];
    const int j = other(bd, k);
    touched.push_back(j);
    fresh_.push_back(PairKey::between(j, k));
    fresh_.push_back(PairKey::between(j, kq));
    const T s0 = n.dot(bd.p0) - off, s1 = n.dot(bd.p1) - off;
    const T tol = T(1e-9) * std::sqrt(em.area + q.area);
    if (s0 <= tol && s1 <= tol) {
      adjacency_[std::size_t(k)].push_back(b);
    } else if (s0 >= -tol && s1 >= -tol) {
      Bond<T>& moved = bonds_[std::size_t(b)];
      (moved.a == k ? moved.a : moved.b) = kq;
      adjacency_[std::size_t(kq)].push_back(b);
    } else {
      const Vec2<T> xc = bd.p0 + (s0 / (s0 - s1)) * (bd.p1 - bd.p0);
      Bond<T>& keep = bonds_[std::size_t(b)];
      Bond<T> other_half = keep;
      (other_half.a == k ? other_half.a : other_half.b) = kq;
      if (s0 < T(0)) {
        keep.p1 = xc;
        other_half.p0 = xc;
      } else {
        keep.p0 = xc;
        other_half.p1 = xc;
      }
      adjacency_[std::size_t(k)].push_back(b);
      bonds_.push_back(other_half);
      const int nb = int(bonds_.size()) - 1;
      adjacency_[std::size_t(kq)].push_back(nb);
      adjacency_[std::size_t(j)].push_back(nb);
    }
  }
}

/// Stencils of the given elements from their live bonds; an element that cannot define a
/// strain becomes rigid and its neighbours are rebuilt in turn.
template <class T> void Floe<T>::rebuild(std::vector<int> pending) {
  while (!pending.empty()) {
    std::sort(pending.begin(), pending.end());
    pending.erase(std::unique(pending.begin(), pending.end()), pending.end());
    std::vector<int> next;
    for (int k : pending) {
      Element<T>& e = elements_[std::size_t(k)];
      e.cut_this_step = true; // its shape follows a new F from now on
      auto& st = stencil_[std::size_t(k)];
      st.clear();
      auto& adj = adjacency_[std::size_t(k)];
      adj.erase(std::remove_if(adj.begin(), adj.end(), [&](int b) { return !bonds_[std::size_t(b)].alive; }), adj.end());
      if (e.mode == Mode::rigid) continue;
      if (!fit_stencil(k, elements_, bonds_, adj, st)) {
        make_rigid(k);
        release_bonds(k, next);
        st.clear();
        continue;
      }
      // the strain with the new stencil now: the next increment starts from it (no jump)
      const Mat2<T> M = e.F + e.G;
      e.F = deformation(k);
      e.G = M - e.F;
      e.green = green_strain(e.F);
      fbuf_[std::size_t(k)].assign(st.size() + 1, Vec2<T>::Zero());
    }
    pending.swap(next);
  }
}

/// Element k keeps its current polygon as a rigid body: own rotation and inertia, no stress.
template <class T> void Floe<T>::make_rigid(int k) {
  Element<T>& e = elements_[std::size_t(k)];
  const Polygon<T> now = current_shape(std::size_t(k));
  const Vec2<T> c = centroid(now);
  e.shape = now;
  for (int i = 0; i < e.shape.n; ++i) e.shape.v[std::size_t(i)] -= c;
  e.x = c; // = x_e + F (centroid_ref - X) = x_e for an affine map
  e.theta = T(0);
  e.omega = T(0);
  e.inertia = p_.density * p_.thickness * polar_moment(e.shape);
  e.mode = Mode::rigid;
  e.state = MaterialState<T>{};
  e.F = Mat2<T>::Identity();
  e.G = Mat2<T>::Zero();
  e.green.setZero();
}

/// The bonds of element k die; its former neighbours go to `neighbours` (to refit) and the
/// pairs become fresh contacts.
template <class T> void Floe<T>::release_bonds(int k, std::vector<int>& neighbours) {
  auto& adj = adjacency_[std::size_t(k)];
  for (int b : adj) {
    bonds_[std::size_t(b)].alive = false;
    const int j = other(bonds_[std::size_t(b)], k);
    neighbours.push_back(j);
    fresh_.push_back(PairKey::between(j, k));
  }
  adj.clear();
}

} // namespace icefrac::floe
