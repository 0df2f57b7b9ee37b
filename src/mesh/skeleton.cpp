// The only translation unit that includes CGAL's mean curvature flow skeleton (a heavy compile: Delaunay, exact
// kernel, Eigen's sparse solver).
#include "bestpick/mesh/skeleton.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

// The flow needs a sparse solver; CGAL offers Eigen's only when told that Eigen is there (it is: a public
// dependency of bestpick).
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED
#endif
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exceptions.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/topology.hpp"

namespace bestpick::mesh::internal_skeleton {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
// The kernel under a name of our own, so that the flow's internal mesh type is ours to give a std::less (below).
struct FlowTraits : Kernel {};
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh, FlowTraits>;
using FlowEdge = boost::graph_traits<Skeletonization::Meso_skeleton>::edge_descriptor;

}  // namespace bestpick::mesh::internal_skeleton

// Determinism: the flow collapses short edges in the order of a std::set<edge_descriptor>, and the edges of its
// internal Polyhedron_3 compare by address, so the skeleton would depend on the heap (it does: two runs in one
// process differ by a millimetre). During a collapse pass every halfedge of the meso-skeleton carries a unique id
// (CGAL numbers them all after each split pass and only removes halfedges while collapsing), so ordering edges by
// the smaller id of their two halfedges is a total order that follows the mesh, not the allocator.
template <>
struct std::less<bestpick::mesh::internal_skeleton::FlowEdge> {
  bool operator()(const bestpick::mesh::internal_skeleton::FlowEdge& a,
                  const bestpick::mesh::internal_skeleton::FlowEdge& b) const {
    const auto key = [](const bestpick::mesh::internal_skeleton::FlowEdge& e) {
      return std::min(e.halfedge()->id(), e.halfedge()->opposite()->id());
    };
    const auto ka = key(a), kb = key(b);
    if (ka != kb) return ka < kb;
    return a < b;  // the same edge (false), or stale ids: CGAL's own order
  }
};

namespace bestpick::mesh {

namespace {

using namespace internal_skeleton;

// The curve skeleton as plain data, in the normalised frame of the flow.
struct SkeletonGraph {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radius;  // mean distance to the surface vertices that contracted to the point
  std::vector<std::vector<int>> neighbours;  // sorted, no self-loops, no repeats
};

std::string Plural(int n, const std::string& what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); }

// The connected components of the faces (sharing a vertex joins them): a label per face, numbered in order of each
// component's first face.
std::vector<int> FaceComponents(const TriangleMesh& mesh, int* count) {
  std::vector<int> parent(mesh.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = root(mesh.faces()(f, c)), b = root(mesh.faces()(f, (c + 1) % 3));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> label_of_root(mesh.num_vertices(), -1), labels(mesh.num_faces());
  *count = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    int& label = label_of_root[root(mesh.faces()(f, 0))];
    if (label < 0) label = (*count)++;
    labels[f] = label;
  }
  return labels;
}

// The faces with the given label, their vertices renumbered in order of first use.
TriangleMesh Component(const TriangleMesh& mesh, const std::vector<int>& labels, int label) {
  std::vector<int> index(mesh.num_vertices(), -1);
  std::vector<int> order;
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (labels[f] != label) continue;
    std::array<int, 3> face{};
    for (int c = 0; c < 3; ++c) {
      int& i = index[mesh.faces()(f, c)];
      if (i < 0) {
        i = static_cast<int>(order.size());
        order.push_back(mesh.faces()(f, c));
      }
      face[c] = i;
    }
    faces.push_back(face);
  }
  Vertices v(static_cast<Eigen::Index>(order.size()), 3);
  for (size_t i = 0; i < order.size(); ++i) v.row(static_cast<Eigen::Index>(i)) = mesh.vertices().row(order[i]);
  Faces f(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i) f.row(static_cast<Eigen::Index>(i)) << faces[i][0], faces[i][1], faces[i][2];
  return TriangleMesh(std::move(v), std::move(f));
}

void CheckMesh(const TriangleMesh& mesh, const TopologyReport& topology) {
  if (mesh.empty()) throw InputError("skeleton needs a closed mesh; this one has no faces");
  if (topology.non_manifold_edges)
    throw InputError("skeleton needs a closed, manifold mesh; this one has " +
                     Plural(topology.non_manifold_edges, "non-manifold edge"));
  if (topology.boundary_edges)
    throw InputError("skeleton needs a closed mesh; this one is open (" +
                     Plural(topology.boundary_edges, "boundary edge") + "; RepairMesh() fills small holes)");
  if (topology.inconsistent_edges)
    throw InputError("skeleton needs a consistently oriented mesh; this one has " +
                     Plural(topology.inconsistent_edges, "edge") +
                     " whose faces disagree (RepairMesh() orients them)");
  if (topology.degenerate_faces || topology.duplicate_faces)
    throw InputError("skeleton needs a mesh without degenerate or duplicate faces; this one has " +
                     Plural(topology.degenerate_faces, "degenerate face") + " and " +
                     Plural(topology.duplicate_faces, "duplicate face") + " (RepairMesh() removes them)");
}

// Runs the flow on the mesh mapped by p -> (p - center) / scale, outward oriented.
SkeletonGraph RunFlow(const TriangleMesh& mesh, bool flip, const Eigen::Vector3d& center, double scale,
                      int max_iterations) {
  SurfaceMesh sm;
  sm.reserve(mesh.num_vertices(), 3 * mesh.num_faces() / 2, mesh.num_faces());
  std::vector<SurfaceMesh::Vertex_index> vertex(mesh.num_vertices());
  std::vector<Eigen::Vector3d> surface(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    surface[i] = (mesh.vertices().row(i).transpose() - center) / scale;
    vertex[i] = sm.add_vertex(Point(surface[i].x(), surface[i].y(), surface[i].z()));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto a = vertex[mesh.faces()(f, 0)], b = vertex[mesh.faces()(f, flip ? 2 : 1)],
               c = vertex[mesh.faces()(f, flip ? 1 : 2)];
    if (sm.add_face(a, b, c) == SurfaceMesh::null_face())
      throw InputError("skeleton needs a manifold mesh; face " + std::to_string(f) +
                       " meets the others at a non-manifold vertex");
  }

  Skeletonization flow(sm);
  flow.set_max_iterations(static_cast<std::size_t>(max_iterations));
  Skeletonization::Skeleton skeleton;
  flow(skeleton);

  SkeletonGraph graph;
  const auto n = boost::num_vertices(skeleton);
  graph.points.resize(n);
  graph.radius.assign(n, 0.0);
  graph.neighbours.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Point& p = skeleton[v].point;
    graph.points[v] = Eigen::Vector3d(p.x(), p.y(), p.z());
    double sum = 0;
    for (const auto vd : skeleton[v].vertices) sum += (surface[static_cast<std::size_t>(vd)] - graph.points[v]).norm();
    if (!skeleton[v].vertices.empty()) graph.radius[v] = sum / static_cast<double>(skeleton[v].vertices.size());
  }
  for (const auto e : CGAL::make_range(boost::edges(skeleton))) {
    const int a = static_cast<int>(boost::source(e, skeleton)), b = static_cast<int>(boost::target(e, skeleton));
    if (a == b) continue;
    graph.neighbours[a].push_back(b);
    graph.neighbours[b].push_back(a);
  }
  for (auto& list : graph.neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return graph;
}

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
  explicit BranchGraph(const SkeletonGraph& g) : g_(g) {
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
      const auto start = std::min_element(ring.begin(), ring.end(),
                                          [&](int a, int b) { return LexLess(g.points[a], g.points[b]); });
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

  const SkeletonGraph& g_;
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
  double length = 0;
  bool cycle = false;
  std::vector<Span> spans;
};

}  // namespace

Wireframe ComputeSkeleton(const TriangleMesh& mesh, const SkeletonOptions& options) {
  BESTPICK_CHECK_ARG(options.segments >= 1, "segments must be >= 1, got " + std::to_string(options.segments));
  BESTPICK_CHECK_ARG(std::isfinite(options.spur_ratio) && options.spur_ratio >= 0,
                     "spur_ratio must be finite and >= 0, got " + std::to_string(options.spur_ratio));
  BESTPICK_CHECK_ARG(options.max_iterations >= 1,
                     "max_iterations must be >= 1, got " + std::to_string(options.max_iterations));
  const TopologyReport topology = AnalyzeTopology(mesh);
  CheckMesh(mesh, topology);

  // Normalise so that the flow's absolute thresholds (CGAL's zero tolerance is 1e-7) mean the same for a 1 cm part
  // as for a 50 cm one.
  const Eigen::AlignedBox3d box = mesh.bounds();
  const Eigen::Vector3d center = box.center();
  const double scale = box.diagonal().norm();
  BESTPICK_DEMAND(scale > 0, "a mesh without degenerate faces has a non-empty bounding box");

  // The flow wants one component: contract each on its own (a CAD export may hold a part as several shells) and
  // pool their skeletons.
  int num_components = 0;
  const std::vector<int> labels = FaceComponents(mesh, &num_components);
  SkeletonGraph graph;
  try {
    for (int c = 0; c < num_components; ++c) {
      const TriangleMesh component = num_components == 1 ? mesh : Component(mesh, labels, c);
      const bool inward = (num_components == 1 ? topology : AnalyzeTopology(component)).signed_volume < 0;
      const SkeletonGraph part = RunFlow(component, inward, center, scale, options.max_iterations);
      const int offset = static_cast<int>(graph.points.size());
      graph.points.insert(graph.points.end(), part.points.begin(), part.points.end());
      graph.radius.insert(graph.radius.end(), part.radius.begin(), part.radius.end());
      for (auto list : part.neighbours) {
        for (int& w : list) w += offset;
        graph.neighbours.push_back(std::move(list));
      }
    }
  } catch (const CGAL::Failure_exception& e) {
    throw InputError(std::string("skeleton: CGAL's mean curvature flow failed on the mesh (") + e.what() + ")");
  }

  BranchGraph branches(graph);
  if (branches.NumAlive() == 0)
    throw InputError("skeleton: the mean curvature flow skeleton of this mesh is a single point (a compact part); "
                     "give a wire-frame instead");

  // Dead ends inside the part's local thickness are noise of the flow; then, while there are more branches than
  // segments, drop the shortest dead end (or the shortest branch of all when none is left).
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
  while (branches.NumAlive() > options.segments) {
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
    for (const int v : b.path) piece.points.push_back(branches.point(v));
    piece.length = b.length;
    piece.cycle = b.cycle();
    auto& p = piece.points;
    if (piece.cycle ? LexLess(p[p.size() - 2], p[1]) : LexLess(p.back(), p.front())) std::reverse(p.begin(), p.end());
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
    if (!piece.cycle) {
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

  // Too many: open the shortest cycles, dropping the chords at their junction first (the rest of the part covers
  // the junction). Every cycle can go down to one chord and there are at most K branches, so this reaches K.
  for (auto it = pieces.rbegin(); it != pieces.rend() && total > options.segments; ++it) {
    if (!it->cycle) continue;
    auto& spans = it->spans;
    for (int drop = 0; drop < 2 && total > options.segments; ++drop) {
      // Drop the shorter of the first and last chord (they touch the junction); on a tie, the last.
      const auto chord = [&](const Span& s) { return (it->points[s.j] - it->points[s.i]).norm(); };
      if (spans.size() == 3 ? chord(spans.front()) < chord(spans.back()) : spans.front().i == 0)
        spans.erase(spans.begin());
      else
        spans.pop_back();
      --total;
    }
  }

  // Too few: split the span that strays farthest from its chord at its farthest point (Douglas–Peucker), one at a
  // time; ties go to the earlier piece and span, so the result does not depend on anything but the skeleton.
  while (total < options.segments) {
    int best_piece = -1, best_span = -1;
    double best = -1;
    for (size_t pi = 0; pi < pieces.size(); ++pi)
      for (size_t si = 0; si < pieces[pi].spans.size(); ++si)
        if (pieces[pi].spans[si].split >= 0 && pieces[pi].spans[si].deviation > best) {
          best = pieces[pi].spans[si].deviation;
          best_piece = static_cast<int>(pi);
          best_span = static_cast<int>(si);
        }
    if (best_piece < 0) break;  // every span is a single skeleton edge
    Piece& piece = pieces[best_piece];
    const Span s = piece.spans[best_span];
    piece.spans[best_span] = MakeSpan(piece.points, s.i, s.split);
    piece.spans.insert(piece.spans.begin() + best_span + 1, MakeSpan(piece.points, s.split, s.j));
    ++total;
  }

  std::vector<Segment> segments;
  for (const Piece& piece : pieces)
    for (const Span& s : piece.spans) {
      const Eigen::Vector3d a = center + scale * piece.points[s.i], b = center + scale * piece.points[s.j];
      if ((b - a).norm() > 1e-12 * scale) segments.push_back({a, b});
    }
  BESTPICK_DEMAND(!segments.empty(), "a skeleton with a branch gives at least one segment");
  return Wireframe(std::move(segments));
}

}  // namespace bestpick::mesh
