// Branches of a medial graph and their chords (shared by every wire-frame method).
#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "bestpick/core/error.hpp"
#include "mesh/medial_graph_internal.hpp"

namespace bestpick::mesh::internal {

void MedialGraph::Append(const MedialGraph& other) {
  const int offset = static_cast<int>(points.size());
  points.insert(points.end(), other.points.begin(), other.points.end());
  radius.insert(radius.end(), other.radius.begin(), other.radius.end());
  for (auto list : other.neighbours) {
    for (int& w : list) w += offset;
    neighbours.push_back(std::move(list));
  }
}

namespace {

bool LexLess(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// A path of the skeleton between two nodes (degree != 2), or a cycle (front == back).
struct Branch {
  std::vector<int> path;
  double length = 0;
  bool alive = true;
  bool cycle() const { return path.front() == path.back(); }
};

// The skeleton cut into branches, with the operations that remove a branch and merge the two branches left at a node
// of degree 2.
class BranchGraph {
 public:
  explicit BranchGraph(const MedialGraph& g) : g_(g) {
    const int n = static_cast<int>(g.points.size());
    std::set<std::pair<int, int>> visited;
    const auto walk = [&](int from, int next) {
      std::vector<int> path{from};
      int previous = from, current = next;
      visited.insert(std::minmax(from, next));
      while (true) {
        path.push_back(current);
        if (g.neighbours[current].size() != 2 || current == from) break;
        const int after = g.neighbours[current][0] == previous ? g.neighbours[current][1] : g.neighbours[current][0];
        visited.insert(std::minmax(current, after));
        previous = current;
        current = after;
      }
      Add(std::move(path));
    };
    for (int v = 0; v < n; ++v)
      if (g.neighbours[v].size() != 2)
        for (const int w : g.neighbours[v])
          if (!visited.count(std::minmax(v, w))) walk(v, w);
    // What is left are free cycles (every point of degree 2): start each at its lexicographically smallest point.
    for (int v = 0; v < n; ++v) {
      if (g.neighbours[v].size() != 2 || visited.count(std::minmax(v, g.neighbours[v][0]))) continue;
      std::vector<int> ring{v};
      for (int previous = v, current = g.neighbours[v][0]; current != v;) {
        ring.push_back(current);
        const int after = g.neighbours[current][0] == previous ? g.neighbours[current][1] : g.neighbours[current][0];
        previous = current;
        current = after;
      }
      for (size_t i = 0; i < ring.size(); ++i) visited.insert(std::minmax(ring[i], ring[(i + 1) % ring.size()]));
      const auto start =
          std::min_element(ring.begin(), ring.end(), [&](int a, int b) { return LexLess(g.points[a], g.points[b]); });
      std::rotate(ring.begin(), start, ring.end());
      ring.push_back(ring.front());
      Add(std::move(ring));
    }
  }

  std::vector<Branch>& branches() { return branches_; }
  const Eigen::Vector3d& point(int v) const { return g_.points[v]; }

  int Degree(int node) const {
    int degree = 0;
    for (const Branch& b : branches_)
      if (b.alive) degree += (b.path.front() == node) + (b.path.back() == node);
    return degree;
  }
  int NumAlive() const {
    return static_cast<int>(std::count_if(branches_.begin(), branches_.end(), [](const Branch& b) { return b.alive; }));
  }

  // The node where a dead-end branch joins the rest, or -1 when `b` is not a dead end (a cycle, a branch between
  // two junctions, or an isolated path).
  int Junction(const Branch& b) const {
    if (b.cycle()) return -1;
    const int d0 = Degree(b.path.front()), d1 = Degree(b.path.back());
    if (d0 == 1 && d1 >= 3) return b.path.back();
    if (d1 == 1 && d0 >= 3) return b.path.front();
    return -1;
  }

  // The part's local radius at a node: the largest over the node and its skeleton neighbours (a junction point
  // itself may have few surface vertices).
  double Radius(int node) const {
    double r = g_.radius[node];
    for (const int w : g_.neighbours[node]) r = std::max(r, g_.radius[w]);
    return r;
  }

  void Remove(int index) {
    Branch& b = branches_[index];
    b.alive = false;
    const int front = b.path.front(), back = b.path.back();
    Merge(front);
    if (back != front) Merge(back);
  }

 private:
  void Add(std::vector<int> path) {
    Branch b;
    for (size_t i = 1; i < path.size(); ++i) b.length += (g_.points[path[i]] - g_.points[path[i - 1]]).norm();
    b.path = std::move(path);
    branches_.push_back(std::move(b));
  }

  // Joins the two branches that meet at a node of degree 2 into one.
  void Merge(int node) {
    std::vector<int> incident;
    for (size_t i = 0; i < branches_.size(); ++i) {
      const Branch& b = branches_[i];
      if (b.alive && (b.path.front() == node || b.path.back() == node)) incident.push_back(static_cast<int>(i));
    }
    // Not at a junction, a dead end, or a cycle through the node alone (or with one other branch: degree 3).
    if (incident.size() != 2 || Degree(node) != 2) return;
    std::vector<int> first = branches_[incident[0]].path, second = branches_[incident[1]].path;
    if (first.back() != node) std::reverse(first.begin(), first.end());
    if (second.front() != node) std::reverse(second.begin(), second.end());
    first.insert(first.end(), second.begin() + 1, second.end());
    branches_[incident[0]].alive = false;
    branches_[incident[1]].alive = false;
    Add(std::move(first));
  }

  const MedialGraph& g_;
  std::vector<Branch> branches_;
};

// A straight piece of a branch's polyline, from index i to j, and how far the polyline strays from it.
struct Span {
  int i = 0, j = 0;
  double deviation = -1;  // -1: no point between i and j, so it cannot be split
  int split = -1;         // the farthest point
};

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

Span MakeSpan(const std::vector<Eigen::Vector3d>& pts, int i, int j) {
  Span s{i, j, -1, -1};
  for (int k = i + 1; k < j; ++k) {
    const double d = DistanceToSegment(pts[k], pts[i], pts[j]);
    if (d > s.deviation) {
      s.deviation = d;
      s.split = k;
    }
  }
  return s;
}

// A branch's polyline and its current straight pieces.
struct Piece {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radius;  // the local radius at each point
  double length = 0;
  bool cycle = false;
  std::vector<Span> spans;
};

// The span that strays farthest from its chord among those `splittable` accepts, as (piece, span), or (-1, -1).
template <typename Accept>
std::pair<int, int> WorstSpan(const std::vector<Piece>& pieces, const Accept& splittable) {
  int best_piece = -1, best_span = -1;
  double best = -1;
  for (size_t pi = 0; pi < pieces.size(); ++pi)
    for (size_t si = 0; si < pieces[pi].spans.size(); ++si) {
      const Span& s = pieces[pi].spans[si];
      if (s.split >= 0 && s.deviation > best && splittable(pieces[pi], s)) {
        best = s.deviation;
        best_piece = static_cast<int>(pi);
        best_span = static_cast<int>(si);
      }
    }
  return {best_piece, best_span};
}

void Split(Piece& piece, int span) {
  const Span s = piece.spans[span];
  piece.spans[span] = MakeSpan(piece.points, s.i, s.split);
  piece.spans.insert(piece.spans.begin() + span + 1, MakeSpan(piece.points, s.split, s.j));
}

}  // namespace

std::vector<Segment> SimplifyMedialGraph(const MedialGraph& graph, const SimplifyOptions& options) {
  BESTPICK_DEMAND(graph.points.size() == graph.radius.size() && graph.points.size() == graph.neighbours.size(),
                  "a medial graph has a radius and a neighbour list per point");
  BranchGraph branches(graph);
  if (branches.NumAlive() == 0) return {};
  const bool budget = options.segments > 0;

  // Dead ends inside the part's local thickness are noise; then, with a budget of K segments, while there are more
  // branches than K, drop the shortest dead end (or the shortest branch of all when none is left).
  auto& all = branches.branches();
  const auto shortest = [&](bool spurs_only, bool dead_ends_only) {
    int best = -1;
    for (size_t i = 0; i < all.size(); ++i) {
      if (!all[i].alive) continue;
      const int junction = branches.Junction(all[i]);
      if (dead_ends_only && junction < 0) continue;
      if (spurs_only && !(all[i].length < options.spur_ratio * branches.Radius(junction))) continue;
      if (best < 0 || all[i].length < all[best].length) best = static_cast<int>(i);
    }
    return best;
  };
  for (int b; (b = shortest(true, true)) >= 0;) branches.Remove(b);
  while (budget && branches.NumAlive() > options.segments) {
    int b = shortest(false, true);
    if (b < 0) b = shortest(false, false);
    branches.Remove(b);
  }

  // Pieces in a canonical order: longest first; an open branch from its lexicographically smaller end; a cycle from
  // where it joins the rest, in the direction of its lexicographically smaller second point.
  std::vector<Piece> pieces;
  for (const Branch& b : all) {
    if (!b.alive) continue;
    Piece piece;
    for (const int v : b.path) {
      piece.points.push_back(branches.point(v));
      piece.radius.push_back(branches.Radius(v));
    }
    piece.length = b.length;
    piece.cycle = b.cycle();
    auto& p = piece.points;
    if (piece.cycle ? LexLess(p[p.size() - 2], p[1]) : LexLess(p.back(), p.front())) {
      std::reverse(p.begin(), p.end());
      std::reverse(piece.radius.begin(), piece.radius.end());
    }
    pieces.push_back(std::move(piece));
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
    if (a.length != b.length) return a.length > b.length;
    return LexLess(a.points.front(), b.points.front());
  });

  // Open branches start as one chord, cycles as a triangle on the points at 0, 1/3 and 2/3 of their arc length.
  int total = 0;
  for (Piece& piece : pieces) {
    const auto& p = piece.points;
    const int last = static_cast<int>(p.size()) - 1;
    if (!piece.cycle || last < 3) {
      piece.spans.push_back(MakeSpan(p, 0, last));
    } else {
      std::vector<double> arc(p.size(), 0.0);
      for (size_t k = 1; k < p.size(); ++k) arc[k] = arc[k - 1] + (p[k] - p[k - 1]).norm();
      const auto at = [&](double fraction, int lo, int hi) {
        const int k = static_cast<int>(std::lower_bound(arc.begin(), arc.end(), fraction * arc.back()) - arc.begin());
        return std::clamp(k, lo, hi);
      };
      const int i1 = at(1.0 / 3, 1, last - 2);
      const int i2 = at(2.0 / 3, i1 + 1, last - 1);
      piece.spans = {MakeSpan(p, 0, i1), MakeSpan(p, i1, i2), MakeSpan(p, i2, last)};
    }
    total += static_cast<int>(piece.spans.size());
  }

  // Too many for the budget: open the shortest cycles, dropping the chords at their junction first (the rest of
  // the part covers the junction). Every cycle can go down to one chord and there are at most K branches.
  for (auto it = pieces.rbegin(); budget && it != pieces.rend() && total > options.segments; ++it) {
    if (!it->cycle) continue;
    auto& spans = it->spans;
    for (int drop = 0; drop < 2 && spans.size() > 1 && total > options.segments; ++drop) {
      // Drop the shorter of the first and last chord (they touch the junction); on a tie, the last.
      const auto chord = [&](const Span& s) { return (it->points[s.j] - it->points[s.i]).norm(); };
      if (spans.size() == 3 ? chord(spans.front()) < chord(spans.back()) : spans.front().i == 0)
        spans.erase(spans.begin());
      else
        spans.pop_back();
      --total;
    }
  }

  // Split the span that strays farthest from its chord at its farthest point (Douglas–Peucker), one at a time;
  // ties go to the earlier piece and span, so the result depends on nothing but the graph. With a budget, until
  // there are K; without one, while a chord strays beyond its tolerance. Neither makes a piece shorter than
  // min_length.
  const auto long_enough = [&](const Piece& piece, const Span& s) {
    return (piece.points[s.split] - piece.points[s.i]).norm() >= options.min_length &&
           (piece.points[s.j] - piece.points[s.split]).norm() >= options.min_length;
  };
  const auto strays = [&](const Piece& piece, const Span& s) {
    return long_enough(piece, s) &&
           s.deviation > std::max(options.min_deviation, options.deviation_ratio * piece.radius[s.split]);
  };
  while (budget ? total < options.segments : total < options.max_segments) {
    const auto [pi, si] = budget ? WorstSpan(pieces, long_enough) : WorstSpan(pieces, strays);
    if (pi < 0) break;
    Split(pieces[pi], si);
    ++total;
  }

  std::vector<Segment> segments;
  for (const Piece& piece : pieces)
    for (const Span& s : piece.spans) {
      const Eigen::Vector3d &a = piece.points[s.i], &b = piece.points[s.j];
      const double length = (b - a).norm();
      if (length > 0 && length >= options.min_length) segments.push_back({a, b});
    }
  return segments;
}

}  // namespace bestpick::mesh::internal
