// The only translation unit that includes CGAL's straight skeleton and 2-D Boolean operations (a heavy compile).
#include "mesh/plate_axis_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/create_straight_skeleton_from_polygon_with_holes_2.h>
#include <CGAL/exceptions.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"

namespace bestpick::mesh::internal {

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

using Point2 = Eigen::Vector2d;
using Ring = std::vector<Point2>;  // a closed polygon, the last vertex joined to the first

struct PolygonWithHoles {
  Ring outer;               // counter-clockwise
  std::vector<Ring> holes;  // clockwise
};

std::string Plural(std::size_t n, const std::string& one, const std::string& many = "") {
  return std::to_string(n) + " " + (n == 1 ? one : many.empty() ? one + "s" : many);
}

std::string FormatLength(double metres) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.3g mm", 1e3 * metres);
  return buffer;
}

std::string Format(const Eigen::Vector3d& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buffer;
}

bool LexLess(const Point2& a, const Point2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); }

bool LexLess3(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// Sign an axis so that its component of largest magnitude is positive (the first one on a tie): a deterministic
// choice between the two directions an eigen solver may return.
Eigen::Vector3d Canonical(const Eigen::Vector3d& axis) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(axis[i]) > std::abs(axis[k])) k = i;
  return axis[k] < 0 ? Eigen::Vector3d(-axis) : axis;
}

double SignedArea(const Ring& ring) {
  double twice = 0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point2& a = ring[i];
    const Point2& b = ring[(i + 1) % n];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

double DistanceToSegment(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Rotates a ring to start at its lexicographically smallest vertex.
void RotateToSmallest(Ring& ring) {
  std::rotate(ring.begin(), std::min_element(ring.begin(), ring.end(), LexLess), ring.end());
}

// Douglas–Peucker on a closed ring, anchored at its lexicographically smallest vertex and the vertex farthest from
// it: both are extreme points of the ring's convex hull, so never the middle of a straight run, and the result does
// not depend on where the ring started.
Ring Simplify(Ring ring, double tolerance) {
  if (ring.size() < 3) return ring;
  RotateToSmallest(ring);
  const int n = static_cast<int>(ring.size());
  int far = 0;
  for (int i = 1; i < n; ++i)
    if ((ring[i] - ring[0]).squaredNorm() > (ring[far] - ring[0]).squaredNorm()) far = i;
  if (far == 0) return {};  // every vertex on one point
  std::vector<char> keep(n, 0);
  keep[0] = keep[far] = 1;
  const auto at = [&](int i) -> const Point2& { return ring[i % n]; };
  std::vector<std::pair<int, int>> stack{{0, far}, {far, n}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    double worst = -1;
    int split = -1;
    for (int k = i + 1; k < j; ++k) {
      const double d = DistanceToSegment(at(k), at(i), at(j));
      if (d > worst) {
        worst = d;
        split = k;
      }
    }
    if (split >= 0 && worst > tolerance) {
      keep[split] = 1;
      stack.push_back({i, split});
      stack.push_back({split, j});
    }
  }
  Ring out;
  for (int i = 0; i < n; ++i)
    if (keep[i]) out.push_back(ring[i]);
  // The anchors of Douglas–Peucker (the smallest vertex, the one farthest from it) can fall inside a straight run
  // when rounding decides which vertex is smallest or farthest (a rotated plate's straight edge): drop every kept
  // vertex within the tolerance of the chord between its kept neighbours, until none is.
  for (bool dropped = true; dropped && out.size() > 3;) {
    dropped = false;
    for (size_t k = 0; k < out.size() && out.size() > 3; ++k) {
      const Point2& before = out[(k + out.size() - 1) % out.size()];
      const Point2& after = out[(k + 1) % out.size()];
      if (DistanceToSegment(out[k], before, after) <= tolerance) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(k));
        dropped = true;
        break;
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
// Shells: the faces connected through vertices of equal coordinates (so a triangle soup, whose faces share no vertex
// index, falls into the shells it was cut from). A shell is named by the rank of its lexicographically smallest
// vertex, so the names do not depend on how the mesh numbers its vertices.

std::vector<int> ShellOfFace(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  std::vector<int> order(nv);
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](int a, int b) {
    const auto pa = mesh.vertices().row(a), pb = mesh.vertices().row(b);
    return std::lexicographical_compare(pa.data(), pa.data() + 3, pb.data(), pb.data() + 3);
  };
  std::stable_sort(order.begin(), order.end(), less);
  std::vector<int> weld(nv);  // vertex -> rank of the first vertex of its coordinates
  for (int k = 0; k < nv; ++k) weld[order[k]] = (k > 0 && !less(order[k - 1], order[k])) ? weld[order[k - 1]] : k;

  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 1; c < 3; ++c) {
      const int a = root(weld[mesh.faces()(f, 0)]), b = root(weld[mesh.faces()(f, c)]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> shell(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) shell[f] = root(weld[mesh.faces()(f, 0)]);
  return shell;
}

// ---------------------------------------------------------------------------------------------------------------
// Section of the mesh by the mid-plane, welded into a graph of points.

struct Section {
  std::vector<Point2> nodes;               // in lexicographic order
  std::vector<std::array<int, 3>> pieces;  // node a < node b, shell; sorted, no repeats
};

Section CutMesh(const TriangleMesh& mesh, const PlateFrame& frame, double weld_tolerance) {
  const int nv = mesh.num_vertices();
  // Plane coordinates of every vertex: (s, t) in the plane, d along the normal. They depend on the coordinates
  // alone, so equal vertices of a soup get equal values.
  std::vector<Eigen::Vector3d> local(nv);
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d p = mesh.vertices().row(i).transpose() - frame.origin;
    local[i] = Eigen::Vector3d(p.dot(frame.u), p.dot(frame.v), p.dot(frame.normal));
  }
  // A vertex on the plane counts as above it (simulation of simplicity): every edge then crosses at most once and
  // a closed surface still gives closed chains.
  const auto above = [&](int i) { return local[i].z() >= 0; };
  const auto crossing = [&](int i, int j) {
    const auto pi = mesh.vertices().row(i), pj = mesh.vertices().row(j);
    if (std::lexicographical_compare(pj.data(), pj.data() + 3, pi.data(), pi.data() + 3)) std::swap(i, j);
    const Eigen::Vector3d& a = local[i];
    const Eigen::Vector3d& b = local[j];
    const double t = a.z() / (a.z() - b.z());
    return Point2(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()));
  };

  const std::vector<int> shell = ShellOfFace(mesh);
  std::vector<Point2> ends;
  std::vector<int> end_shell;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const std::array<int, 3> v{mesh.faces()(f, 0), mesh.faces()(f, 1), mesh.faces()(f, 2)};
    const int count = above(v[0]) + above(v[1]) + above(v[2]);
    if (count == 0 || count == 3) continue;
    // The lone vertex (the one on its own side) and the two edges from it.
    int lone = 0;
    for (int c = 0; c < 3; ++c)
      if (above(v[c]) == (count == 1)) lone = c;
    ends.push_back(crossing(v[lone], v[(lone + 1) % 3]));
    ends.push_back(crossing(v[lone], v[(lone + 2) % 3]));
    end_shell.push_back(shell[f]);
  }

  // Weld in lexicographic order through a grid of cells of the tolerance; a cluster is named by its smallest point,
  // so the nodes do not depend on the order of the faces.
  const int m = static_cast<int>(ends.size());
  std::vector<int> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return LexLess(ends[a], ends[b]); });
  std::vector<int> rank(m);
  for (int k = 0; k < m; ++k) rank[order[k]] = k;
  std::vector<int> parent(m);
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  const auto cell_of = [&](const Point2& p) {
    return std::pair<std::int64_t, std::int64_t>(static_cast<std::int64_t>(std::floor(p.x() / weld_tolerance)),
                                                 static_cast<std::int64_t>(std::floor(p.y() / weld_tolerance)));
  };
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<int>> grid;  // cell -> ranks
  for (int k = 0; k < m; ++k) {
    const Point2& p = ends[order[k]];
    const auto [cx, cy] = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find({cx + dx, cy + dy});
        if (it == grid.end()) continue;
        for (const int other : it->second) {
          if ((ends[order[other]] - p).norm() > weld_tolerance) continue;
          const int a = root(other), b = root(k);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    grid[{cx, cy}].push_back(k);
  }
  Section section;
  std::vector<int> node_of_root(m, -1);
  for (int k = 0; k < m; ++k) {
    const int r = root(k);
    if (node_of_root[r] < 0) {
      node_of_root[r] = static_cast<int>(section.nodes.size());
      section.nodes.push_back(ends[order[r]]);
    }
  }
  for (int s = 0; s < m / 2; ++s) {
    int a = node_of_root[root(rank[2 * s])], b = node_of_root[root(rank[2 * s + 1])];
    if (a == b) continue;  // shorter than the tolerance: the chain goes through the node
    if (a > b) std::swap(a, b);
    section.pieces.push_back({a, b, end_shell[s]});
  }
  std::sort(section.pieces.begin(), section.pieces.end(),
            [](const auto& x, const auto& y) { return std::tie(x[2], x[0], x[1]) < std::tie(y[2], y[0], y[1]); });
  section.pieces.erase(std::unique(section.pieces.begin(), section.pieces.end()), section.pieces.end());
  return section;
}

// ---------------------------------------------------------------------------------------------------------------
// Chaining into loops.

struct Loop {
  Ring ring;
  int shell = 0;
};

// A chain of section nodes that does not close (an open mesh), from one end to the other.
struct Chain {
  std::vector<int> nodes;
  int shell = 0;
};

// Walks the pieces of each shell into closed loops. A walk that comes back to a point it has visited closes the
// loop behind it (so a point where four pieces meet splits into two loops); a walk that gets stuck leaves an open
// chain. Walks start at the nodes of odd degree first (the ends of open chains, so that a chain is walked whole).
void ChainLoops(const Section& section, std::vector<Loop>* loops, std::vector<Chain>* open) {
  const auto& pieces = section.pieces;
  for (std::size_t begin = 0; begin < pieces.size();) {
    std::size_t end = begin;
    while (end < pieces.size() && pieces[end][2] == pieces[begin][2]) ++end;
    const int shell = pieces[begin][2];

    // Adjacency of this shell's nodes: node -> (neighbour, piece), sorted by neighbour.
    std::map<int, std::vector<std::pair<int, int>>> adjacency;
    for (std::size_t p = begin; p < end; ++p) {
      adjacency[pieces[p][0]].push_back({pieces[p][1], static_cast<int>(p)});
      adjacency[pieces[p][1]].push_back({pieces[p][0], static_cast<int>(p)});
    }
    std::vector<int> starts;
    for (auto& [node, list] : adjacency) {
      std::sort(list.begin(), list.end());
      if (list.size() % 2 == 1) starts.push_back(node);
    }
    for (const auto& entry : adjacency)
      if (entry.second.size() % 2 == 0) starts.push_back(entry.first);

    std::vector<char> used(pieces.size(), 0);
    std::map<int, std::size_t> next_free;  // node -> first adjacency entry that may be unused
    const auto take = [&](int node) {
      auto& list = adjacency[node];
      std::size_t& k = next_free[node];
      while (k < list.size() && used[list[k].second]) ++k;
      if (k == list.size()) return -1;
      used[list[k].second] = 1;
      return list[k].first;
    };

    for (const int start : starts) {
      while (true) {  // until every piece at `start` is used
        std::vector<int> path{start};
        std::map<int, std::size_t> position{{start, 0}};
        bool moved = false;
        for (int next; (next = take(path.back())) >= 0;) {
          moved = true;
          const auto seen = position.find(next);
          if (seen == position.end()) {
            position[next] = path.size();
            path.push_back(next);
            continue;
          }
          Loop loop;
          loop.shell = shell;
          for (std::size_t k = seen->second; k < path.size(); ++k) loop.ring.push_back(section.nodes[path[k]]);
          for (std::size_t k = seen->second + 1; k < path.size(); ++k) position.erase(path[k]);
          path.resize(seen->second + 1);
          if (loop.ring.size() >= 3) loops->push_back(std::move(loop));
        }
        if (path.size() > 1) open->push_back({std::move(path), shell});
        if (!moved) break;
      }
    }
    begin = end;
  }
}

// Closes open chains into loops by straight bridges between their ends: greedily, the closest two free ends first
// (ties by index; a chain's two ends may be bridged to each other). A missing wall of a plate is usually a straight
// piece of the outline, which the bridge restores. Returns the longest bridge through `longest`. Quadratic in the
// number of open chains, which is small unless the mesh is in tatters.
std::vector<Loop> BridgeChains(const Section& section, const std::vector<Chain>& chains, double* longest) {
  *longest = 0;
  const int m = static_cast<int>(chains.size());
  const auto end_node = [&](int e) { return e % 2 == 0 ? chains[e / 2].nodes.front() : chains[e / 2].nodes.back(); };
  std::vector<std::tuple<double, int, int>> pairs;
  for (int a = 0; a < 2 * m; ++a)
    for (int b = a + 1; b < 2 * m; ++b)
      pairs.emplace_back((section.nodes[end_node(a)] - section.nodes[end_node(b)]).norm(), a, b);
  std::sort(pairs.begin(), pairs.end());

  // Any pairing of the ends closes every chain into some loop (chains bridged so far form paths with two free ends,
  // and bridging those two closes the path), so the greedy pairing needs no other check.
  std::vector<int> partner(2 * m, -1);
  for (const auto& [distance, a, b] : pairs) {
    if (partner[a] >= 0 || partner[b] >= 0) continue;
    partner[a] = b;
    partner[b] = a;
    *longest = std::max(*longest, distance);
  }

  std::vector<Loop> loops;
  std::vector<char> visited(m, 0);
  for (int first = 0; first < m; ++first) {
    if (visited[first]) continue;
    Loop loop;
    loop.shell = chains[first].shell;
    for (int e = 2 * first;;) {  // enter chain e / 2 at end e
      const int c = e / 2;
      visited[c] = 1;
      const auto& nodes = chains[c].nodes;
      if (e % 2 == 0) {
        for (const int v : nodes) loop.ring.push_back(section.nodes[v]);
      } else {
        for (auto it = nodes.rbegin(); it != nodes.rend(); ++it) loop.ring.push_back(section.nodes[*it]);
      }
      e = partner[e ^ 1];  // across the bridge from the chain's other end
      if (e / 2 == first) break;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

// ---------------------------------------------------------------------------------------------------------------
// Regions.

struct Box2 {
  Point2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Point2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  void Extend(const Point2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool Overlaps(const Box2& o) const {
    return min.x() <= o.max.x() && o.min.x() <= max.x() && min.y() <= o.max.y() && o.min.y() <= max.y();
  }
  bool Contains(const Point2& p) const {
    return min.x() <= p.x() && p.x() <= max.x() && min.y() <= p.y() && p.y() <= max.y();
  }
};

Box2 BoundsOf(const Ring& ring) {
  Box2 box;
  for (const Point2& p : ring) box.Extend(p);
  return box;
}

Epick::Point_2 ToEpick(const Point2& p) { return {p.x(), p.y()}; }

// Whether two edges of the loops meet (exact predicates), apart from consecutive edges of one loop at their common
// vertex. A sweep over x: only edges whose x ranges overlap are compared.
bool AnyEdgesMeet(const std::vector<Loop>& loops) {
  struct Edge {
    int loop, index;
    Box2 box;
  };
  std::vector<Edge> edges;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const Ring& r = loops[l].ring;
    for (std::size_t i = 0; i < r.size(); ++i) {
      Edge e{static_cast<int>(l), static_cast<int>(i), {}};
      e.box.Extend(r[i]);
      e.box.Extend(r[(i + 1) % r.size()]);
      edges.push_back(e);
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return std::tie(a.box.min.x(), a.loop, a.index) < std::tie(b.box.min.x(), b.loop, b.index);
  });
  const auto segment = [&](const Edge& e) {
    const Ring& r = loops[e.loop].ring;
    return Epick::Segment_2(ToEpick(r[e.index]), ToEpick(r[(e.index + 1) % r.size()]));
  };
  std::vector<Edge> active;
  for (const Edge& e : edges) {
    active.erase(
        std::remove_if(active.begin(), active.end(), [&](const Edge& a) { return a.box.max.x() < e.box.min.x(); }),
        active.end());
    for (const Edge& a : active) {
      if (!a.box.Overlaps(e.box)) continue;
      if (a.loop == e.loop) {
        const int n = static_cast<int>(loops[e.loop].ring.size());
        const int gap = (a.index - e.index + n) % n;
        if (gap == 1 || gap == n - 1) continue;  // consecutive: they share a vertex by construction
      }
      if (CGAL::do_intersect(segment(a), segment(e))) return true;
    }
    active.push_back(e);
  }
  return false;
}

// Orients (outer counter-clockwise, holes clockwise), starts every ring at its smallest vertex and sorts holes and
// polygons by it, so that the skeleton's input (and so its output) does not depend on how the outline was found.
void Canonicalize(std::vector<PolygonWithHoles>& polygons) {
  const auto orient = [](Ring& ring, bool ccw) {
    if ((SignedArea(ring) > 0) != ccw) std::reverse(ring.begin(), ring.end());
    RotateToSmallest(ring);
  };
  const auto by_start = [](const Ring& a, const Ring& b) { return LexLess(a.front(), b.front()); };
  for (PolygonWithHoles& p : polygons) {
    orient(p.outer, true);
    for (Ring& h : p.holes) orient(h, false);
    std::sort(p.holes.begin(), p.holes.end(), by_start);
  }
  std::sort(polygons.begin(), polygons.end(),
            [&](const PolygonWithHoles& a, const PolygonWithHoles& b) { return by_start(a.outer, b.outer); });
}

// Loops that neither cross nor touch: a loop inside an even number of others bounds a region, inside an odd number a
// hole of the innermost loop around it.
std::vector<PolygonWithHoles> NestLoops(const std::vector<Loop>& loops) {
  const int n = static_cast<int>(loops.size());
  std::vector<Box2> boxes(n);
  std::vector<std::vector<Epick::Point_2>> rings(n);
  for (int i = 0; i < n; ++i) {
    boxes[i] = BoundsOf(loops[i].ring);
    for (const Point2& p : loops[i].ring) rings[i].push_back(ToEpick(p));
  }
  std::vector<std::vector<int>> around(n);
  for (int i = 0; i < n; ++i) {
    const Point2& probe = loops[i].ring.front();
    for (int j = 0; j < n; ++j) {
      if (j == i || !boxes[j].Contains(probe)) continue;
      if (CGAL::bounded_side_2(rings[j].begin(), rings[j].end(), ToEpick(probe), Epick()) == CGAL::ON_BOUNDED_SIDE)
        around[i].push_back(j);
    }
  }
  std::vector<PolygonWithHoles> polygons;
  std::vector<int> polygon_of(n, -1);
  for (int i = 0; i < n; ++i)
    if (around[i].size() % 2 == 0) {
      polygon_of[i] = static_cast<int>(polygons.size());
      polygons.push_back({loops[i].ring, {}});
    }
  for (int i = 0; i < n; ++i) {
    if (around[i].size() % 2 == 0) continue;
    int parent = -1;
    for (const int j : around[i])
      if (around[j].size() + 1 == around[i].size()) parent = j;
    BESTPICK_DEMAND(parent >= 0 && polygon_of[parent] >= 0,
                    "a loop inside an odd number of disjoint loops has an innermost one, at even depth");
    polygons[polygon_of[parent]].holes.push_back(loops[i].ring);
  }
  return polygons;
}

Epeck::Point_2 ToEpeck(const Point2& p) { return {p.x(), p.y()}; }

Ring FromEpeck(const CGAL::Polygon_2<Epeck>& polygon) {
  Ring ring;
  for (auto it = polygon.vertices_begin(); it != polygon.vertices_end(); ++it)
    ring.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
  return ring;
}

// Overlapping shells: each shell's region is the symmetric difference of its loops (parity, as in NestLoops(), but
// valid when loops cross), the part's region the union of the shells'.
std::vector<PolygonWithHoles> UniteLoops(const std::vector<Loop>& loops, double tolerance) {
  std::map<int, CGAL::Polygon_set_2<Epeck>> shells;
  for (const Loop& loop : loops) {
    CGAL::Polygon_2<Epeck> polygon;
    for (const Point2& p : loop.ring) polygon.push_back(ToEpeck(p));
    if (!polygon.is_simple())
      throw InputError("plate wire-frame: a loop of the mid-plane section (" +
                       Plural(loop.ring.size(), "vertex", "vertices") +
                       ") crosses itself; expected a mesh whose section is made of simple outlines (a "
                       "self-intersecting mesh: repair it)");
    if (polygon.orientation() == CGAL::CLOCKWISE) polygon.reverse_orientation();
    shells[loop.shell].symmetric_difference(polygon);
  }
  CGAL::Polygon_set_2<Epeck> region;
  for (const auto& [shell, set] : shells) region.join(set);
  std::vector<CGAL::Polygon_with_holes_2<Epeck>> united;
  region.polygons_with_holes(std::back_inserter(united));

  // The union leaves vertices where outlines crossed or ran along one another: clean again.
  std::vector<PolygonWithHoles> polygons;
  for (const auto& pwh : united) {
    if (pwh.is_unbounded()) continue;
    PolygonWithHoles p{Simplify(FromEpeck(pwh.outer_boundary()), tolerance), {}};
    if (p.outer.size() < 3) continue;
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) {
      Ring ring = Simplify(FromEpeck(*h), tolerance);
      if (ring.size() >= 3) p.holes.push_back(std::move(ring));
    }
    polygons.push_back(std::move(p));
  }
  return polygons;
}

// ---------------------------------------------------------------------------------------------------------------
// Straight skeleton.

std::uint64_t Mix(std::uint64_t z) {  // splitmix64's finaliser: every input bit affects every output bit
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// p moved by at most `amount` in each coordinate, pseudo-randomly but as a function of p's bits alone: equal
// points (a vertex shared by two loops) stay equal, and the same outline is perturbed the same way every time.
Point2 Perturbed(const Point2& p, double amount) {
  std::uint64_t bx = 0, by = 0;
  const double x = p.x() + 0.0, y = p.y() + 0.0;  // -0 and +0 alike
  std::memcpy(&bx, &x, sizeof bx);
  std::memcpy(&by, &y, sizeof by);
  const std::uint64_t h1 = Mix(bx ^ Mix(by)), h2 = Mix(h1);
  const auto unit = [](std::uint64_t h) { return 2 * (static_cast<double>(h >> 11) * 0x1p-53) - 1; };
  return {p.x() + amount * unit(h1), p.y() + amount * unit(h2)};
}

struct Node {
  Point2 p;
  double time = 0;
  int polygon = 0;
};

// The inner bisectors of polygon number `index`, appended to nodes/edges; returns its deepest node (the one of
// largest offset time), which stands for the polygon when it has no inner bisector.
int AddSkeleton(const PolygonWithHoles& polygon, int index, double perturbation, std::vector<Node>& nodes,
                std::vector<std::pair<int, int>>& edges) {
  CGAL::Polygon_with_holes_2<Epick> input;
  for (const Point2& p : polygon.outer) input.outer_boundary().push_back(ToEpick(Perturbed(p, perturbation)));
  for (const Ring& ring : polygon.holes) {
    CGAL::Polygon_2<Epick> hole;
    for (const Point2& p : ring) hole.push_back(ToEpick(Perturbed(p, perturbation)));
    input.add_hole(std::move(hole));
  }
  const auto skeleton = CGAL::create_interior_straight_skeleton_2(input, Epick());
  if (!skeleton)
    throw InputError("plate wire-frame: the straight skeleton of the mid-plane outline (" +
                     Plural(polygon.outer.size(), "vertex", "vertices") + ", " + Plural(polygon.holes.size(), "hole") +
                     ") failed; expected a simple outline with holes inside it");

  std::map<int, int> node_of_vertex;  // skeleton vertex id -> node
  const auto node = [&](const auto& vertex) {
    const auto [it, added] = node_of_vertex.emplace(vertex->id(), static_cast<int>(nodes.size()));
    if (added) nodes.push_back({Point2(vertex->point().x(), vertex->point().y()), vertex->time(), index});
    return it->second;
  };
  for (auto h = skeleton->halfedges_begin(); h != skeleton->halfedges_end(); ++h) {
    if (!h->is_inner_bisector()) continue;
    const auto a = h->opposite()->vertex(), b = h->vertex();
    if (a->id() > b->id() || a->has_infinite_time() || b->has_infinite_time()) continue;  // each edge once
    edges.push_back({node(a), node(b)});
  }
  auto deepest = skeleton->vertices_end();
  for (auto v = skeleton->vertices_begin(); v != skeleton->vertices_end(); ++v)
    if (v->is_skeleton() && !v->has_infinite_time() &&
        (deepest == skeleton->vertices_end() || v->time() > deepest->time()))
      deepest = v;
  BESTPICK_DEMAND(deepest != skeleton->vertices_end(), "the skeleton of a polygon with area has a node");
  return node(deepest);
}

// Merges nodes within the tolerance (into the lexicographically smallest of each cluster), drops self-loops,
// repeated edges and nodes without edges, except the deepest node of a polygon that has no edge left (a square, a
// disk: all its bisectors meet in a point, or in a cluster the merge makes one), and orders the rest
// lexicographically in 3-D.
MedialGraph MakeGraph(const std::vector<Node>& nodes, const std::vector<std::pair<int, int>>& edges,
                      const std::vector<int>& deepest, const PlateFrame& frame, double tolerance) {
  const int n = static_cast<int>(nodes.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return LexLess(nodes[a].p, nodes[b].p); });
  std::vector<int> rank(n);
  for (int k = 0; k < n; ++k) rank[order[k]] = k;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  // Sorted by x, and two points within the tolerance are within it in x: a sliding window finds every such pair.
  for (int k = 0; k < n; ++k)
    for (int j = k + 1; j < n && nodes[order[j]].p.x() - nodes[order[k]].p.x() <= tolerance; ++j)
      if ((nodes[order[j]].p - nodes[order[k]].p).norm() <= tolerance) {
        const int a = root(k), b = root(j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }

  std::vector<std::pair<int, int>> merged;  // by cluster root (rank)
  for (const auto& [a, b] : edges) {
    int ra = root(rank[a]), rb = root(rank[b]);
    if (ra == rb) continue;
    if (ra > rb) std::swap(ra, rb);
    merged.push_back({ra, rb});
  }
  std::sort(merged.begin(), merged.end());
  merged.erase(std::unique(merged.begin(), merged.end()), merged.end());

  std::vector<char> kept(n, 0), has_edge(deepest.size(), 0);
  for (const auto& [a, b] : merged) {
    kept[a] = kept[b] = 1;
    has_edge[nodes[order[a]].polygon] = has_edge[nodes[order[b]].polygon] = 1;
  }
  for (std::size_t p = 0; p < deepest.size(); ++p)
    if (!has_edge[p]) kept[root(rank[deepest[p]])] = 1;

  const auto to_3d = [&](const Point2& p) -> Eigen::Vector3d {
    return frame.origin + p.x() * frame.u + p.y() * frame.v;
  };
  std::vector<int> roots;
  for (int k = 0; k < n; ++k)
    if (kept[k]) roots.push_back(k);
  std::vector<Eigen::Vector3d> points3(n);
  for (const int r : roots) points3[r] = to_3d(nodes[order[r]].p);
  std::stable_sort(roots.begin(), roots.end(), [&](int a, int b) { return LexLess3(points3[a], points3[b]); });
  std::vector<int> index(n, -1);
  MedialGraph graph;
  for (const int r : roots) {
    index[r] = static_cast<int>(graph.points.size());
    graph.points.push_back(points3[r]);
    graph.radius.push_back(nodes[order[r]].time);
  }
  graph.neighbours.resize(graph.points.size());
  for (const auto& [a, b] : merged) {
    graph.neighbours[index[a]].push_back(index[b]);
    graph.neighbours[index[b]].push_back(index[a]);
  }
  for (auto& list : graph.neighbours) std::sort(list.begin(), list.end());
  return graph;
}

void CheckFrame(const PlateFrame& f) {
  const bool finite = f.origin.allFinite() && f.u.allFinite() && f.v.allFinite() && f.normal.allFinite();
  BESTPICK_CHECK_ARG(finite, "the plate frame must have finite origin and axes, got origin " + Format(f.origin) +
                                 ", u " + Format(f.u) + ", v " + Format(f.v) + ", normal " + Format(f.normal));
  constexpr double kTol = 1e-6;
  const bool unit =
      std::abs(f.u.norm() - 1) < kTol && std::abs(f.v.norm() - 1) < kTol && std::abs(f.normal.norm() - 1) < kTol;
  const bool orthonormal = unit && std::abs(f.u.dot(f.v)) < kTol && (f.u.cross(f.v) - f.normal).norm() < kTol;
  BESTPICK_CHECK_ARG(orthonormal, "the plate frame must have unit, orthogonal u and v and normal = u x v, got u " +
                                      Format(f.u) + ", v " + Format(f.v) + ", normal " + Format(f.normal));
}

}  // namespace

std::optional<PlateFrame> FindPlateFrame(const TriangleMesh& mesh, double max_thickness_ratio) {
  BESTPICK_CHECK_ARG(std::isfinite(max_thickness_ratio) && max_thickness_ratio > 0,
                     "max_thickness_ratio must be finite and > 0, got " + std::to_string(max_thickness_ratio));
  if (mesh.empty()) throw InputError("plate frame: expected a mesh with faces, this one has none");

  // Moments of the surface about the box centre (for round-off): the second moment of a triangle of area A is
  // A/12 (aaᵀ + bbᵀ + ccᵀ + ssᵀ), s = a + b + c.
  const Eigen::Vector3d center = mesh.bounds().center();
  double area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0) - center, b = mesh.corner(f, 1) - center,
                          c = mesh.corner(f, 2) - center;
    const double af = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d s = a + b + c;
    area += af;
    first += af / 3 * s;
    second += af / 12 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(area > 0)) throw InputError("plate frame: expected a mesh with area, every face of this one is degenerate");
  const Eigen::Vector3d mean = first / area;
  const Eigen::Matrix3d covariance = second / area - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  BESTPICK_DEMAND(solver.info() == Eigen::Success, "the eigen solver converges on a finite symmetric 3 x 3 matrix");

  const auto extent = [&](const Eigen::Vector3d& axis) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int c = 0; c < 3; ++c) {
        const double x = (mesh.corner(f, c) - center).dot(axis);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    return std::pair<double, double>(lo, hi);
  };
  // The axes by extent (ties keep the eigenvalue order, smallest variance first).
  std::array<int, 3> axes{0, 1, 2};
  std::array<double, 3> size{};
  for (int k = 0; k < 3; ++k) {
    const auto [lo, hi] = extent(solver.eigenvectors().col(k));
    size[k] = hi - lo;
  }
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return size[a] < size[b]; });
  if (!(size[axes[1]] > 0) || size[axes[0]] > max_thickness_ratio * size[axes[1]]) return std::nullopt;

  PlateFrame frame;
  frame.normal = Canonical(solver.eigenvectors().col(axes[0]));
  frame.u = Canonical(solver.eigenvectors().col(axes[2]));
  frame.v = frame.normal.cross(frame.u);
  frame.origin = center;
  const auto measure = [&](const Eigen::Vector3d& axis, double* length) {
    const auto [lo, hi] = extent(axis);
    *length = hi - lo;
    frame.origin += 0.5 * (lo + hi) * axis;
  };
  measure(frame.normal, &frame.thickness);
  measure(frame.u, &frame.length);
  measure(frame.v, &frame.width);
  return frame;
}

MedialGraph PlateMedialAxis(const TriangleMesh& mesh, const PlateFrame& frame) {
  CheckFrame(frame);
  if (mesh.empty()) throw InputError("plate wire-frame: expected a mesh with faces, this one has none");
  const double size = mesh.bounds().diagonal().norm();
  if (!(size > 0)) throw InputError("plate wire-frame: expected a mesh with extent, all its vertices are one point");

  const Section section = CutMesh(mesh, frame, kPlateWeldTolerance * size);
  const std::string where = "the mid-plane through " + Format(frame.origin) + " with normal " + Format(frame.normal);
  if (section.pieces.empty())
    throw InputError("plate wire-frame: " + where +
                     " cuts no face of the mesh; expected a plate whose mid-plane "
                     "passes through its side walls");
  std::vector<Loop> loops;
  std::vector<Chain> open;
  ChainLoops(section, &loops, &open);
  if (!open.empty()) {
    double longest = 0;
    for (Loop& loop : BridgeChains(section, open, &longest)) loops.push_back(std::move(loop));
    LogWarning("plate wire-frame: the mid-plane section of the mesh has " + Plural(open.size(), "open chain") +
               " (the mesh is open): bridged the gaps with straight pieces of up to " + FormatLength(longest));
  }
  for (Loop& loop : loops) loop.ring = Simplify(std::move(loop.ring), kPlateOutlineTolerance * size);
  const double min_area = std::pow(kPlateOutlineTolerance * size, 2);
  const auto negligible = [&](const Loop& l) { return l.ring.size() < 3 || std::abs(SignedArea(l.ring)) <= min_area; };
  loops.erase(std::remove_if(loops.begin(), loops.end(), negligible), loops.end());
  if (loops.empty())
    throw InputError("plate wire-frame: the section of the mesh by " + where + " encloses no area (" +
                     Plural(section.pieces.size(), "piece") + ", " + Plural(open.size(), "open chain") +
                     "); expected a plate whose side walls run around its outline");

  // Shells whose outlines may overlap, or loops that meet, need the exact Boolean operations; otherwise parity.
  std::map<int, Box2> shell_box;
  for (const Loop& loop : loops)
    for (const Point2& p : loop.ring) shell_box[loop.shell].Extend(p);
  bool overlap = false;
  for (auto a = shell_box.begin(); a != shell_box.end() && !overlap; ++a)
    for (auto b = std::next(a); b != shell_box.end() && !overlap; ++b) overlap = a->second.Overlaps(b->second);

  MedialGraph graph;
  try {
    std::vector<PolygonWithHoles> polygons;
    if (overlap || AnyEdgesMeet(loops)) {
      LogInfo("plate wire-frame: uniting the mid-plane sections of " + Plural(shell_box.size(), "shell") +
              " (overlapping shells or touching loops)");
      polygons = UniteLoops(loops, kPlateOutlineTolerance * size);
    } else {
      polygons = NestLoops(loops);
    }
    if (polygons.empty())
      throw InputError("plate wire-frame: the section of the mesh by " + where +
                       " encloses no area; expected a plate whose outline bounds a region");
    Canonicalize(polygons);

    std::vector<Node> nodes;
    std::vector<std::pair<int, int>> edges;
    std::vector<int> deepest;
    for (std::size_t p = 0; p < polygons.size(); ++p)
      deepest.push_back(AddSkeleton(polygons[p], static_cast<int>(p), kPlatePerturbation * size, nodes, edges));
    graph = MakeGraph(nodes, edges, deepest, frame, kPlateNodeTolerance * size);
  } catch (const CGAL::Failure_exception& e) {
    throw InputError(std::string("plate wire-frame: CGAL failed on the mid-plane outline of the mesh (") + e.what() +
                     "); expected a simple outline with holes inside it");
  }
  BESTPICK_DEMAND(!graph.points.empty(), "every polygon with area has a skeleton node");
  return graph;
}

}  // namespace bestpick::mesh::internal
