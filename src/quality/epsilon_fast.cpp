// The production epsilon quality: an exact expanding polytope
// (docs/design-decisions.md, "The epsilon quality's fast path").
//
// P_k = conv(some wrenches) ⊂ GWS, kept as a simplicial incremental hull. Each step takes the facet F of P_k nearest
// the origin (offset δ, unit normal u, the min-heap top) and the support point s = argmax_j u·w_j over ALL wrenches.
//  - u·s <= tol_boundary: the hyperplane u·x = u·s has the whole GWS on one side and the origin within tolerance of
//    it or beyond: not force-closed (q_true <= h(u) for every unit u).
//  - u·s <= δ + tol_support: F's hyperplane supports the GWS within tol_support, so q_true <= δ + tol_support; and
//    since P_k ⊂ GWS and F is P_k's nearest facet, q_true >= δ. This bound only needs the facets' planes to pass
//    through their own vertices (which the QR normal guarantees to rounding), not a well-conditioned normal.
//  - else s lies beyond F: add it (beneath-beyond: the facets s sees, found by BFS from F, are replaced by the cone
//    from s over their horizon) and repeat. Every step adds a new wrench, so it ends within M steps; in practice
//    only the facets near the origin are ever refined.
// Any inconsistency (a degenerate facet, a broken adjacency, a support point already in P_k) is reported, and the
// caller then uses the qhull reference, so the result is the same on any input.
#include <algorithm>
#include <cmath>
#include <functional>

#include "bestpick/core/error.hpp"
#include "epsilon_internal.hpp"

namespace bestpick::quality::internal {

bool ExpandingPolytope::InitialSimplex(const WrenchesRef& w, double scale, std::array<int, 7>* simplex) {
  // Greedy large simplex: the wrench farthest from the mean, then each time the one farthest from the affine span
  // of those chosen (Gram–Schmidt on the residuals).
  const Wrench mean = w.rowwise().mean();
  Eigen::Index first = 0;
  (w.colwise() - mean).colwise().squaredNorm().maxCoeff(&first);
  residual_ = w.colwise() - w.col(first);
  (*simplex)[0] = static_cast<int>(first);
  for (int k = 1; k < 7; ++k) {
    Eigen::Index best = 0;
    const double height2 = residual_.colwise().squaredNorm().maxCoeff(&best);
    if (!(height2 > (1e-6 * scale) * (1e-6 * scale))) return false;  // the rank test passed: a poor pick, not flat
    (*simplex)[k] = static_cast<int>(best);
    const Wrench b = residual_.col(best) / std::sqrt(height2);
    residual_ -= b * (b.transpose() * residual_);
  }
  return true;
}

bool ExpandingPolytope::SetPlane(const WrenchesRef& w, Facet* f) const {
  Eigen::Matrix<double, 6, 5> edges;
  const auto p0 = w.col(f->vertex[0]);
  for (int k = 1; k < 6; ++k) edges.col(k - 1) = w.col(f->vertex[k]) - p0;
  const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 5>> qr(edges);
  if (!(qr.matrixQR().diagonal().cwiseAbs().minCoeff() > degenerate_)) return false;
  // The last column of Q is orthogonal to the edges; the offset from all six vertices (rounding averages out).
  f->normal = qr.householderQ() * Wrench::Unit(5);
  double offset = 0;
  for (int k = 0; k < 6; ++k) offset += f->normal.dot(w.col(f->vertex[k]));
  offset /= 6;
  const double side = f->normal.dot(interior_) - offset;
  if (!(std::abs(side) > degenerate_)) return false;
  if (side > 0) {
    f->normal = -f->normal;
    offset = -offset;
  }
  f->offset = offset;
  return true;
}

bool ExpandingPolytope::PencilPlane(const WrenchesRef& w, const Facet& seen, const Facet& hidden, const Wrench& p,
                                    Facet* f) const {
  // The new facet contains the horizon ridge, and so does every hyperplane of the pencil of `seen` and `hidden`:
  // the one through p is a combination of their normals (6 flops instead of a QR). Kept only when its plane
  // passes through its own six vertices to rounding; the caller then falls back to SetPlane().
  const double a = seen.normal.dot(p) - seen.offset, b = hidden.normal.dot(p) - hidden.offset;
  Wrench normal = a * hidden.normal - b * seen.normal;
  const double length = normal.norm();
  if (!(length > 0)) return false;
  normal /= length;
  std::array<double, 6> heights;
  double offset = 0;
  for (int k = 0; k < 6; ++k) offset += (heights[k] = normal.dot(w.col(f->vertex[k])));
  offset /= 6;
  for (const double h : heights)
    if (!(std::abs(h - offset) <= residual_tolerance_)) return false;
  const double side = normal.dot(interior_) - offset;
  if (!(side < -degenerate_)) return false;
  f->normal = normal;
  f->offset = offset;
  return true;
}

bool ExpandingPolytope::AddPoint(const WrenchesRef& w, int point, int start) {
  ++stamp_;
  const int visible = 2 * stamp_, hidden = 2 * stamp_ + 1;
  const Wrench p = w.col(point);
  stack_.clear();
  visible_.clear();
  created_.clear();
  facets_[start].mark = visible;
  stack_.push_back(start);
  while (!stack_.empty()) {
    const int f = stack_.back();
    stack_.pop_back();
    visible_.push_back(f);
    for (int k = 0; k < 6; ++k) {
      Facet& g = facets_[facets_[f].neighbor[k]];
      if (g.mark == visible || g.mark == hidden) continue;
      if (g.normal.dot(p) - g.offset > visibility_) {
        g.mark = visible;
        stack_.push_back(facets_[f].neighbor[k]);
      } else {
        g.mark = hidden;
      }
    }
  }
  // The cone from the new point over the horizon: one facet per (visible, hidden) ridge, recorded in the visible
  // facet's `cone` slot.
  for (const int f : visible_) {
    for (int k = 0; k < 6; ++k) {
      const int across = facets_[f].neighbor[k];
      facets_[f].cone[k] = -1;
      if (facets_[across].mark == visible) continue;
      Facet g;
      g.vertex = facets_[f].vertex;
      g.vertex[k] = point;
      g.neighbor.fill(-1);
      g.neighbor[k] = across;
      if (!PencilPlane(w, facets_[f], facets_[across], p, &g) && !SetPlane(w, &g)) return false;
      const int id = static_cast<int>(facets_.size());
      facets_.push_back(g);
      auto& links = facets_[across].neighbor;
      auto it = std::find(links.begin(), links.end(), f);
      if (it == links.end()) return false;
      *it = id;
      facets_[f].cone[k] = id;
      created_.push_back(id);
      cone_origin_.resize(facets_.size());
      cone_origin_[id] = {f, k};
    }
  }
  // The new facets meet across the ridges through the new point. For the new facet of (V, k) and its slot j, the
  // ridge is p + F3 with F3 = V minus vertices j and k; rotate about F3 through the visible facets, starting across
  // V's ridge opposite vertex j, until a hidden facet: the new facet of that last horizon ridge is the neighbour.
  const int limit = static_cast<int>(facets_.size());
  for (const int id : created_) {
    const auto [v, k] = cone_origin_[id];
    for (int j = 0; j < 6; ++j) {
      if (j == k) continue;
      std::array<int, 4> f3;
      for (int t = 0, n = 0; t < 6; ++t)
        if (t != j && t != k) f3[n++] = facets_[v].vertex[t];
      int x = v, entry = facets_[v].vertex[j], steps = 0;
      for (;;) {
        const Facet& fx = facets_[x];
        const int slot = static_cast<int>(std::find(fx.vertex.begin(), fx.vertex.end(), entry) - fx.vertex.begin());
        if (slot == 6) return false;
        const int next = fx.neighbor[slot];
        if (facets_[next].mark != visible) {
          const int neighbour = fx.cone[slot];
          if (neighbour < 0) return false;
          facets_[id].neighbor[j] = neighbour;
          break;
        }
        int other = -1;
        for (int t = 0; t < 6; ++t) {
          const int u = fx.vertex[t];
          if (u != entry && std::find(f3.begin(), f3.end(), u) == f3.end()) {
            other = u;
            break;
          }
        }
        if (other < 0 || ++steps > limit) return false;
        x = next;
        entry = other;
      }
    }
  }
  for (const int f : visible_) facets_[f].alive = false;
  for (const int id : created_) {
    heap_.emplace_back(facets_[id].offset, id);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  }
  in_hull_[point] = 1;
  ++num_points_;
  return true;
}

PolytopeOutcome ExpandingPolytope::Run(const WrenchesRef& w, double scale, double* q) {
  const int count = static_cast<int>(w.cols());
  facets_.clear();
  heap_.clear();
  in_hull_.assign(count, 0);
  num_points_ = 0;
  stamp_ = 0;
  degenerate_ = 1e-14 * scale;
  residual_tolerance_ = 1e-14 * scale;
  visibility_ = kSupportTolerance * scale;
  const double boundary = kBoundaryTolerance * scale;

  std::array<int, 7> simplex;
  if (count < 7 || !InitialSimplex(w, scale, &simplex)) return PolytopeOutcome::kInconsistent;
  interior_.setZero();
  for (const int v : simplex) {
    interior_ += w.col(v);
    in_hull_[v] = 1;
  }
  interior_ /= 7;
  num_points_ = 7;
  // Facet i omits simplex vertex i; across the ridge opposite vertex simplex[j] lies facet j.
  for (int i = 0; i < 7; ++i) {
    Facet f;
    int n = 0;
    for (int j = 0; j < 7; ++j) {
      if (j == i) continue;
      f.vertex[n] = simplex[j];
      f.neighbor[n] = j;
      ++n;
    }
    if (!SetPlane(w, &f)) return PolytopeOutcome::kInconsistent;
    facets_.push_back(f);
    heap_.emplace_back(f.offset, i);
  }
  std::make_heap(heap_.begin(), heap_.end(), std::greater<>());

  for (int step = 0; step <= count; ++step) {
    while (!heap_.empty() && !facets_[heap_.front().second].alive) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      heap_.pop_back();
    }
    if (heap_.empty()) return PolytopeOutcome::kInconsistent;
    const int nearest = heap_.front().second;
    const Wrench u = facets_[nearest].normal;
    const double delta = facets_[nearest].offset;
    Eigen::Index best = 0;
    const double support = (u.transpose() * w).maxCoeff(&best);
    if (support <= boundary) return PolytopeOutcome::kNotClosed;
    if (support <= delta + visibility_) {
      *q = delta;
      return delta > boundary ? PolytopeOutcome::kClosed : PolytopeOutcome::kNotClosed;
    }
    if (in_hull_[best]) return PolytopeOutcome::kInconsistent;
    if (!AddPoint(w, static_cast<int>(best), nearest)) return PolytopeOutcome::kInconsistent;
  }
  return PolytopeOutcome::kInconsistent;
}

}  // namespace bestpick::quality::internal
