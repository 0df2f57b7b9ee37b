// Solid preparation through CGAL (Polygon Mesh Processing: self-intersections, hole filling, corefinement; and the
// 3-D alpha wrap). Every CGAL type stays in this file: the public header is double-only.
#include "bestpick/mesh/solid_preparation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <utility>

#include <Eigen/Eigenvalues>
#include <boost/iterator/function_output_iterator.hpp>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/exceptions.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/core/units.hpp"
#include "bestpick/mesh/plausibility.hpp"
#include "bestpick/mesh/repair.hpp"
#include "bestpick/mesh/topology.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "hole_fill_budget_internal.hpp"
#include "shells_internal.hpp"

namespace bestpick::mesh {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Polygon = std::array<std::size_t, 3>;
using FacePair = std::pair<int, int>;

namespace {

// Automatic wrap parameters (see SolidPreparationOptions). Measured with CGAL 5.5 on one core: ~1.6–2.4 · area /
// alpha² output triangles, at 0.04 ms each on a box, 0.1 on the hex nut, 0.4 on the CAD con-rod and 3–5 on a
// 20,000-triangle con-rod (the cost grows with the input triangles an alpha-ball meets); the budget keeps a typical
// part at a few seconds.
constexpr double kDefaultAlpha = 1e-3;               // [m] well below the contact tolerance ε = 3 mm
constexpr double kAlphaPerDiagonal = 1.0 / 40;       // small parts: alpha relative to the bounding-box diagonal
constexpr double kTrianglesPerArea = 2.0;            // wrap triangles ≈ kTrianglesPerArea · area / alpha²
constexpr double kTriangleBudget = 20000;            // automatic alpha
constexpr double kTriangleLimit = 2e6;               // explicit alpha: refuse beyond this (memory, minutes)
constexpr double kOffsetPerAlpha = 1.0 / 30;         // CGAL's own default
constexpr double kHoleAlphaMargin = 1.2;             // alpha over a hole's half-width so that the ball cannot pass
constexpr std::size_t kMaxPairs = 100000;            // self-intersecting pairs PrepareSolid lists before it stops
constexpr double kMaxBoxPairs = 3e8;                 // candidate pairs of the self-intersection test (about 20 s)
constexpr int kBoxPairSamples = 64;                  // faces sampled to estimate them
constexpr std::size_t kMaxNestingTests = 1000000;    // shell-in-shell containment tests (rays) before wrapping instead
constexpr std::size_t kMaxNestingSweep = 200000000;  // box comparisons to find them (about a second)
// The wrap is stopped when its Steiner points exceed kSteinerPointMargin times the triangles its area predicts
// (4 · area / alpha², 2.5 times the points of the con-rods) plus kSteinerPointSlack. Most meshes wrap smaller than
// their area predicts (inner layers and folds add area, not wrap); an open sheet wrapped on both sides reaches twice
// the prediction.
constexpr double kSteinerPointMargin = 2.0;
constexpr double kWrapPointsPerArea = 1.6;  // wrap vertices ≈ kWrapPointsPerArea · area / alpha² (progress)
constexpr std::int64_t kSteinerPointSlack = 10000;

std::string Plural(long n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}
std::string Plural(long n, const std::string& one) { return Plural(n, one, one + "s"); }

// A large count in two or three significant figures: "4.2 billion", "380 million", "8400".
std::string ShortCount(double n) {
  char text[32];
  if (n >= 1e9) {
    std::snprintf(text, sizeof text, "%.2g billion", n / 1e9);
  } else if (n >= 1e6) {
    std::snprintf(text, sizeof text, "%.3g million", n / 1e6);
  } else {
    std::snprintf(text, sizeof text, "%.0f", n);
  }
  return text;
}

// ---- conversions ----------------------------------------------------------------------------------------------

std::vector<Point> Points(const TriangleMesh& mesh) {
  std::vector<Point> points;
  points.reserve(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i)
    points.emplace_back(mesh.vertices()(i, 0), mesh.vertices()(i, 1), mesh.vertices()(i, 2));
  return points;
}

// A Surface_mesh whose face i is polygons[i] and, when `same_vertices`, whose vertex i is points[i]. Built directly
// when the faces form an oriented manifold; otherwise through CGAL's soup orientation, which duplicates the
// vertices of non-manifold edges and vertices and reverses faces as needed (then `same_vertices` is false).
SurfaceMesh MakeSurfaceMesh(const std::vector<Point>& points, const std::vector<Polygon>& polygons,
                            bool* same_vertices = nullptr) {
  SurfaceMesh sm;
  sm.reserve(points.size(), 3 * polygons.size() / 2, polygons.size());
  for (const Point& p : points) sm.add_vertex(p);
  bool direct = true;
  for (const Polygon& f : polygons)
    if (sm.add_face(SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(f[0])),
                    SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(f[1])),
                    SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(f[2]))) == SurfaceMesh::null_face()) {
      direct = false;
      break;
    }
  if (same_vertices) *same_vertices = direct;
  if (direct) return sm;
  sm.clear();
  std::vector<Point> soup_points = points;
  std::vector<Polygon> soup = polygons;
  PMP::orient_polygon_soup(soup_points, soup);
  PMP::polygon_soup_to_polygon_mesh(soup_points, soup, sm);
  BESTPICK_DEMAND(sm.number_of_faces() == polygons.size(), "the soup conversion must keep every face");
  return sm;
}

std::vector<Polygon> Polygons(const TriangleMesh& mesh) {
  std::vector<Polygon> polygons;
  polygons.reserve(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f)
    polygons.push_back({static_cast<std::size_t>(mesh.faces()(f, 0)), static_cast<std::size_t>(mesh.faces()(f, 1)),
                        static_cast<std::size_t>(mesh.faces()(f, 2))});
  return polygons;
}

TriangleMesh ToTriangleMesh(const SurfaceMesh& sm) {
  std::vector<std::int32_t> index(sm.num_vertices(), -1);  // num_vertices() counts removed ones: a safe size
  Vertices v(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  std::int32_t next = 0;
  for (const auto vd : sm.vertices()) {
    const Point& p = sm.point(vd);
    v.row(next) << p.x(), p.y(), p.z();
    index[vd.idx()] = next++;
  }
  Faces f(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (const auto fd : sm.faces()) {
    int c = 0;
    for (const auto vd : CGAL::vertices_around_face(sm.halfedge(fd), sm)) {
      BESTPICK_DEMAND(c < 3, "CGAL produced a non-triangular face");
      f(row, c++) = index[vd.idx()];
    }
    BESTPICK_DEMAND(c == 3, "CGAL produced a non-triangular face");
    ++row;
  }
  return TriangleMesh(std::move(v), std::move(f));
}

// The mesh with every face of the marked shells reversed and the dropped shells left out; only faces f < face_limit
// are kept. Vertices no kept face uses are dropped, the others keep their order.
TriangleMesh Rebuild(const TriangleMesh& mesh, const std::vector<int>& labels, const std::vector<bool>& flip,
                     const std::vector<bool>& drop, int face_limit) {
  std::vector<std::int32_t> index(mesh.num_vertices(), -1);
  std::vector<std::array<std::int32_t, 3>> faces;
  for (int f = 0; f < face_limit; ++f) {
    if (drop[labels[f]]) continue;
    std::array<std::int32_t, 3> face{mesh.faces()(f, 0), mesh.faces()(f, 1), mesh.faces()(f, 2)};
    if (flip[labels[f]]) std::swap(face[1], face[2]);
    for (const std::int32_t v : face) index[v] = 0;
    faces.push_back(face);
  }
  std::int32_t next = 0;
  for (auto& i : index)
    if (i == 0) i = next++;
  Vertices v(next, 3);
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if (index[i] >= 0) v.row(index[i]) = mesh.vertices().row(i);
  Faces out(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t k = 0; k < faces.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) << index[faces[k][0]], index[faces[k][1]], index[faces[k][2]];
  return TriangleMesh(std::move(v), std::move(out));
}

// The mesh welded, without faces that repeat a vertex.
TriangleMesh UsableFaces(const TriangleMesh& mesh) {
  const TriangleMesh welded = WeldVertices(mesh);
  std::vector<int> labels(welded.num_faces(), 0);
  for (int f = 0; f < welded.num_faces(); ++f) {
    const auto a = welded.faces()(f, 0), b = welded.faces()(f, 1), c = welded.faces()(f, 2);
    if (a == b || b == c || a == c) labels[f] = 1;
  }
  return internal::SelectFaces(welded, labels, 0);
}

// The mesh with its vertices sorted by coordinates and its faces, each started at its smallest vertex, sorted: one
// numbering for one set of triangles. CGAL's corefinement builds the same triangles in a run-dependent order (its
// containers follow memory addresses), and bestpick's output must not depend on the run.
TriangleMesh Canonical(const TriangleMesh& mesh) {
  const Vertices& v = mesh.vertices();
  std::vector<std::int32_t> order(v.rows());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    for (int k = 0; k < 3; ++k)
      if (v(a, k) != v(b, k)) return v(a, k) < v(b, k);
    return a < b;
  });
  std::vector<std::int32_t> rank(v.rows());
  Vertices sorted(v.rows(), 3);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    rank[order[i]] = static_cast<std::int32_t>(i);
    sorted.row(i) = v.row(order[i]);
  }
  std::vector<std::array<std::int32_t, 3>> faces(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    std::array<std::int32_t, 3> face{rank[mesh.faces()(f, 0)], rank[mesh.faces()(f, 1)], rank[mesh.faces()(f, 2)]};
    std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());  // keeps the orientation
    faces[f] = face;
  }
  std::sort(faces.begin(), faces.end());
  Faces out(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) out.row(f) << faces[f][0], faces[f][1], faces[f][2];
  return TriangleMesh(std::move(sorted), std::move(out));
}

TriangleMesh Reversed(const TriangleMesh& mesh) {
  Faces faces = mesh.faces();
  faces.col(1).swap(faces.col(2));
  return TriangleMesh(mesh.vertices(), std::move(faces));
}

// ---- holes -----------------------------------------------------------------------------------------------------

struct Hole {
  int edges = 0;
  std::vector<int> vertices;
};

// Boundary loops: the edges with one face, joined where they share a vertex; in order of their smallest edge.
std::vector<Hole> FindHoles(const TriangleMesh& mesh) {
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  edges.reserve(3 * static_cast<size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const std::int32_t a = mesh.faces()(f, c), b = mesh.faces()(f, (c + 1) % 3);
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<std::int32_t, std::int32_t>> boundary;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) boundary.push_back(edges[i]);
    i = j;
  }
  std::vector<int> parent(mesh.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& [a, b] : boundary) {
    const int ra = root(a), rb = root(b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::vector<int> hole_of_root(mesh.num_vertices(), -1);
  std::vector<Hole> holes;
  std::vector<bool> listed(mesh.num_vertices(), false);
  for (const auto& [a, b] : boundary) {
    int& h = hole_of_root[root(a)];
    if (h < 0) {
      h = static_cast<int>(holes.size());
      holes.emplace_back();
    }
    ++holes[h].edges;
    for (const int v : {a, b})
      if (!listed[v]) {
        listed[v] = true;
        holes[h].vertices.push_back(v);
      }
  }
  return holes;
}

// Half the width of a hole: half its extent across its second principal axis. A disc of radius r fits through the
// hole only if the hole is at least 2r wide in every direction of its plane, so this bounds the radius of any ball
// that passes through it (exactly so for a planar hole).
double HoleHalfWidth(const TriangleMesh& mesh, const Hole& hole) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const int v : hole.vertices) mean += mesh.vertices().row(v).transpose();
  mean /= static_cast<double>(hole.vertices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const int v : hole.vertices) {
    const Eigen::Vector3d d = mesh.vertices().row(v).transpose() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d axis = solver.eigenvectors().col(1);  // eigenvalues ascending: col 1 is the middle one
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const int v : hole.vertices) {
    const double s = axis.dot(mesh.vertices().row(v).transpose() - mean);
    low = std::min(low, s);
    high = std::max(high, s);
  }
  return (high - low) / 2;
}

std::string DescribeHoles(const std::vector<int>& sizes) {
  if (sizes.size() == 1) return Plural(1, "hole") + " of " + Plural(sizes[0], "edge");
  const int total = std::accumulate(sizes.begin(), sizes.end(), 0);
  return Plural(static_cast<long>(sizes.size()), "hole") + " (" + Plural(total, "edge") + " in all)";
}

// Closes every hole of `mesh` by CGAL's triangulation (no new vertices, no degenerate or non-manifold faces). The
// result keeps mesh's vertices and faces, in order, and appends the fills. False when a hole cannot be closed.
bool CloseHoles(const TriangleMesh& mesh, TriangleMesh& closed, std::vector<int>& hole_edges) {
  bool same_vertices = false;
  SurfaceMesh sm = MakeSurfaceMesh(Points(mesh), Polygons(mesh), &same_vertices);
  if (!same_vertices) return false;  // not a manifold: the fills could not be mapped back
  std::vector<SurfaceMesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
  std::vector<SurfaceMesh::Face_index> added;
  internal::CubicHoleBudget budget;
  ProgressReporter progress("closing holes", static_cast<std::int64_t>(cycles.size()));
  for (const auto h : cycles) {
    progress.Advance();
    int length = 0;
    for (const auto he : CGAL::halfedges_around_face(h, sm)) {
      (void)he;
      ++length;
    }
    const size_t before = added.size();
    PMP::triangulate_hole(sm, h, std::back_inserter(added),
                          CGAL::parameters::do_not_use_cubic_algorithm(!budget.Allow(length)));
    if (added.size() == before) return false;
    hole_edges.push_back(length);
  }
  if (!CGAL::is_closed(sm)) return false;
  Faces faces(mesh.num_faces() + static_cast<Eigen::Index>(added.size()), 3);
  faces.topRows(mesh.num_faces()) = mesh.faces();
  Eigen::Index row = mesh.num_faces();
  for (const auto fd : added) {
    int c = 0;
    for (const auto vd : CGAL::vertices_around_face(sm.halfedge(fd), sm))
      faces(row, c++) = static_cast<std::int32_t>(vd.idx());
    ++row;
  }
  closed = TriangleMesh(mesh.vertices(), std::move(faces));
  return true;
}

// ---- self-intersections ----------------------------------------------------------------------------------------

struct EnoughPairs {};

// The pairs of faces whose bounding boxes overlap: CGAL's self-intersection test checks each (about 70 ns a pair),
// so its time is O(n log n) plus their number. Estimated from a fixed sample of faces, each compared with all:
// n / (2 · samples) times the overlaps the samples have. A part's mesh has tens per face; faces that join far
// vertices (a damaged index) overlap most of the mesh each.
double EstimateOverlappingBoxPairs(const TriangleMesh& mesh) {
  const int n = mesh.num_faces();
  if (n < 2) return 0;
  std::vector<Eigen::AlignedBox3f> boxes(n);
  for (int f = 0; f < n; ++f)
    for (int c = 0; c < 3; ++c) boxes[f].extend(mesh.corner(f, c).cast<float>());
  const int samples = std::min(n, kBoxPairSamples);
  double overlaps = 0;
  for (int k = 0; k < samples; ++k) {
    const Eigen::AlignedBox3f& a = boxes[static_cast<std::size_t>(k) * n / samples];
    for (const Eigen::AlignedBox3f& b : boxes) overlaps += a.intersects(b);
    overlaps -= 1;  // itself
  }
  return overlaps * n / (2.0 * samples);
}

// Sorted pairs (f < g) of faces of `mesh` that intersect other than along what they share, up to `limit`.
// Throws InputError, before the test, when it would compare more than kMaxBoxPairs pairs of faces.
std::vector<FacePair> SelfIntersectingPairs(const TriangleMesh& mesh, std::size_t limit) {
  const double box_pairs = EstimateOverlappingBoxPairs(mesh);
  if (box_pairs > kMaxBoxPairs)
    throw InputError("the part mesh's triangles overlap in about " + ShortCount(box_pairs) +
                     " pairs of bounding boxes (" + ShortCount(2 * box_pairs / mesh.num_faces()) +
                     " a triangle, where a part's mesh has tens), too many to test for self-intersections in "
                     "reasonable time: a damaged file (faces joining far vertices)?");
  const TriangleMesh welded = WeldVertices(mesh);
  std::vector<int> original;  // polygon -> face of mesh
  std::vector<Polygon> polygons;
  for (int f = 0; f < welded.num_faces(); ++f) {
    const auto a = welded.faces()(f, 0), b = welded.faces()(f, 1), c = welded.faces()(f, 2);
    if (a == b || b == c || a == c) continue;  // not a triangle: no halfedge mesh holds it
    polygons.push_back({static_cast<std::size_t>(a), static_cast<std::size_t>(b), static_cast<std::size_t>(c)});
    original.push_back(f);
  }
  std::vector<FacePair> pairs;
  if (polygons.empty()) return pairs;
  const SurfaceMesh sm = MakeSurfaceMesh(Points(welded), polygons);
  const auto collect = [&](const std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>& p) {
    if (p.first == p.second) return;  // CGAL's report of a degenerate face, not an intersection
    const int f = original[p.first.idx()], g = original[p.second.idx()];
    pairs.emplace_back(std::min(f, g), std::max(f, g));
    if (pairs.size() >= limit) throw EnoughPairs();
  };
  try {
    PMP::self_intersections(CGAL::faces(sm), sm, boost::make_function_output_iterator(collect));
  } catch (const EnoughPairs&) {
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

// ---- shells: nesting and orientation -----------------------------------------------------------------------------

// What to do with each shell of a mesh of closed shells whose surfaces do not meet (see the header's file comment).
struct ShellPlan {
  std::vector<bool> flip, drop;
  int flipped = 0, dropped = 0;
  /// The nesting was not worked out, as it would cost more than kMaxNestingTests containment tests or
  /// kMaxNestingSweep box comparisons: the plan is empty and the mesh must be wrapped (which sees the outside only).
  bool too_costly = false;
  bool nothing() const { return flipped == 0 && dropped == 0 && !too_costly; }
};

ShellPlan PlanShells(const TriangleMesh& mesh, const std::vector<int>& labels, int count) {
  ShellPlan plan;
  plan.flip.assign(count, false);
  plan.drop.assign(count, false);
  // Signed volumes about one origin: a closed shell's volume does not depend on it.
  const Eigen::Vector3d origin = mesh.bounds().center();
  std::vector<double> volume(count, 0.0);
  std::vector<Eigen::AlignedBox3d> box(count);
  std::vector<int> some_vertex(count, -1);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int s = labels[f];
    const Eigen::Vector3d a = mesh.corner(f, 0) - origin, b = mesh.corner(f, 1) - origin,
                          c = mesh.corner(f, 2) - origin;
    volume[s] += a.dot(b.cross(c)) / 6;
    for (int k = 0; k < 3; ++k) box[s].extend(mesh.corner(f, k));
    if (some_vertex[s] < 0) some_vertex[s] = mesh.faces()(f, 0);
  }

  // The pairs (t, s) where t's box contains s's: only there can s lie inside t. Found in a sweep along the axis on
  // which the shells spread most, over their boxes sorted by lower end, and counted first: each costs a containment
  // test (a ray through t's tree), and a mesh of many shells nested in one another has count² of them. The sweep
  // itself is bounded too (shells lined up across the axis all overlap on it).
  int axis = 0;
  {
    Eigen::Vector3d mean_extent = Eigen::Vector3d::Zero();
    for (const auto& b : box) mean_extent += b.sizes() / count;
    const Eigen::Vector3d spread = mesh.bounds().sizes().cwiseQuotient(mean_extent.cwiseMax(1e-300));
    spread.maxCoeff(&axis);
  }
  std::vector<int> by_low(count);
  std::iota(by_low.begin(), by_low.end(), 0);
  std::stable_sort(by_low.begin(), by_low.end(), [&](int a, int b) { return box[a].min()[axis] < box[b].min()[axis]; });
  std::vector<std::pair<int, int>> nested;  // (t, s): box[t] contains box[s]
  std::size_t compared = 0;
  for (const int t : by_low) {
    const auto from = std::lower_bound(by_low.begin(), by_low.end(), box[t].min()[axis],
                                       [&](int s, double low) { return box[s].min()[axis] < low; });
    for (auto it = from; it != by_low.end() && box[*it].min()[axis] <= box[t].max()[axis]; ++it) {
      if (*it != t && box[t].contains(box[*it])) nested.emplace_back(t, *it);
      if (nested.size() > kMaxNestingTests || ++compared > kMaxNestingSweep) {
        plan.too_costly = true;
        return plan;
      }
    }
  }
  std::sort(nested.begin(), nested.end());

  // containers[s]: the shells s lies inside. Surfaces do not meet, so one vertex decides, and the containers of a
  // shell are nested in one another: the one with the most containers is its immediate parent.
  std::vector<std::vector<int>> containers(count);
  if (!nested.empty()) {
    const std::vector<TriangleMesh> shells = internal::SplitByLabel(mesh, labels, count);
    std::unique_ptr<TriangleBvh> bvh;
    for (std::size_t k = 0; k < nested.size(); ++k) {
      const auto [t, s] = nested[k];
      if (k == 0 || nested[k - 1].first != t) bvh = std::make_unique<TriangleBvh>(shells[t]);
      if (bvh->Contains(mesh.vertices().row(some_vertex[s]).transpose())) containers[s].push_back(t);
    }
  }
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return containers[a].size() < containers[b].size(); });

  // Top-down: the region around a shell is material or void according to its innermost kept container; the shell
  // is kept when it toggles that (outward around void, inward around material). A root facing inward turns its
  // whole tree around.
  std::vector<bool> material_inside(count, false), root_flipped(count, false);
  for (const int s : order) {
    int root = s, parent = -1;
    for (const int t : containers[s]) {
      if (containers[t].empty()) root = t;
      if (!plan.drop[t] && (parent < 0 || containers[t].size() > containers[parent].size())) parent = t;
    }
    if (root == s) root_flipped[s] = volume[s] < 0;
    plan.flip[s] = root_flipped[root];
    const double sign = (plan.flip[s] ? -1.0 : 1.0) * volume[s];
    const bool material_around = parent >= 0 && material_inside[parent];
    plan.drop[s] = !((!material_around && sign > 0) || (material_around && sign < 0));
    material_inside[s] = sign > 0;
    if (plan.drop[s]) {
      plan.flip[s] = false;
      ++plan.dropped;
    } else if (plan.flip[s]) {
      ++plan.flipped;
    }
  }
  return plan;
}

void DescribePlan(const ShellPlan& plan, int count, std::vector<std::string>& actions) {
  if (plan.flipped == count) {
    actions.push_back("flipped every face outward");
  } else if (plan.flipped) {
    actions.push_back("turned " + Plural(plan.flipped, "shell") + " of " + std::to_string(count) + " outward");
  }
  if (plan.dropped)
    actions.push_back("dropped " + Plural(plan.dropped, "shell") +
                      " nested in another that adds no volume (a solid in a solid or a cavity in a cavity)");
}

// ---- union -------------------------------------------------------------------------------------------------------

// Reports a union's progress: CGAL's corefinement filters the candidate face pairs (the first half here), then
// splits the faces that intersect (the second half). Derived from CGAL's default visitor, which has every hook.
class UnionVisitor : public PMP::Corefinement::Default_visitor<SurfaceMesh> {
 public:
  explicit UnionVisitor(std::shared_ptr<ProgressReporter> progress) : progress_(std::move(progress)) {}

  void progress_filtering_intersections(double fraction) const { Reach(static_cast<std::int64_t>(500 * fraction)); }
  void start_triangulating_faces(std::size_t faces) const {
    *faces_ = std::max<std::size_t>(faces, 1);
    *done_ = 0;
    Reach(500);
  }
  void triangulating_faces_step() const { Reach(500 + static_cast<std::int64_t>(500 * ++*done_ / *faces_)); }

 private:
  void Reach(std::int64_t at) const {
    if (at > progress_->done() && at <= progress_->total()) progress_->Advance(at - progress_->done());
  }
  std::shared_ptr<ProgressReporter> progress_;  // shared: CGAL copies the visitor
  std::shared_ptr<std::size_t> faces_ = std::make_shared<std::size_t>(1);
  std::shared_ptr<std::size_t> done_ = std::make_shared<std::size_t>(0);
};

// The boolean union of closed, individually intersection-free shells, each taken outward. False when CGAL cannot
// make it (a union that would not be manifold, e.g. shells that touch along an edge only).
bool Unite(const std::vector<TriangleMesh>& shells, TriangleMesh& united) {
  try {
    const auto outward = [](const TriangleMesh& shell) {
      const TriangleMesh oriented = AnalyzeTopology(shell).signed_volume < 0 ? Reversed(shell) : shell;
      return MakeSurfaceMesh(Points(oriented), Polygons(oriented));
    };
    SurfaceMesh result = outward(shells[0]);
    for (size_t i = 1; i < shells.size(); ++i) {
      SurfaceMesh next = outward(shells[i]), out;
      const auto progress = std::make_shared<ProgressReporter>("uniting shells", 1000);
      if (!PMP::corefine_and_compute_union(result, next, out, CGAL::parameters::visitor(UnionVisitor(progress))))
        return false;
      result = std::move(out);
    }
    united = Canonical(ToTriangleMesh(result));
    return true;
  } catch (const CGAL::Failure_exception& e) {
    Log(LogLevel::kDebug, std::string("boolean union of shells failed: ") + e.what());
    return false;
  }
}

// ---- progress and bounds of the wrap ------------------------------------------------------------------------------

struct WrapTooLarge {};

// Reports the wrap's progress (Steiner points inserted against those its surface area predicts) and stops it when
// it grows far past that prediction, which bounds its memory. Derived from CGAL's default visitor
// so that hooks this code does not use keep their empty defaults.
class WrapVisitor : public CGAL::Alpha_wraps_3::internal::Wrapping_default_visitor {
 public:
  WrapVisitor(std::int64_t expected_points, std::int64_t max_points)
      : progress_(std::make_shared<ProgressReporter>("wrapping the part mesh", expected_points)),
        max_points_(max_points) {}

  template <typename Wrapper, typename Gate>
  void before_facet_treatment(const Wrapper&, const Gate&) {
    progress_->Advance(0);  // a gate is treated many times per point: keeps the report going
  }
  template <typename Wrapper, typename VertexHandle>
  void after_Steiner_point_insertion(const Wrapper&, VertexHandle) {
    if (++points_ > max_points_) throw WrapTooLarge();
    if (points_ < progress_->total()) progress_->Advance();
  }

  std::int64_t max_points() const { return max_points_; }
  std::int64_t expected_points() const { return progress_->total(); }

 private:
  std::shared_ptr<ProgressReporter> progress_;  // shared: CGAL may copy the visitor
  std::int64_t max_points_;
  std::int64_t points_ = 0;
};

// ---- surface orientation against a wrap -------------------------------------------------------------------------

// Turns each shell of `surface` so that its faces agree, by area-weighted vote, with the normal of the nearest face
// of the wrap (which lies about `offset` outside the surface). Returns the number of shells turned.
int OrientAgainst(TriangleMesh& surface, const TriangleMesh& wrap) {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  const SurfaceMesh sm = MakeSurfaceMesh(Points(wrap), Polygons(wrap));
  Tree tree(CGAL::faces(sm).first, CGAL::faces(sm).second, sm);
  tree.accelerate_distance_queries();
  int count = 0;
  const std::vector<int> labels = internal::ShellLabels(surface, &count);
  std::vector<double> vote(count, 0.0);
  for (int f = 0; f < surface.num_faces(); ++f) {
    const Eigen::Vector3d c = (surface.corner(f, 0) + surface.corner(f, 1) + surface.corner(f, 2)) / 3;
    const auto nearest = tree.closest_point_and_primitive(Point(c.x(), c.y(), c.z()));
    std::array<Eigen::Vector3d, 3> q;
    int k = 0;
    for (const auto vd : CGAL::vertices_around_face(sm.halfedge(nearest.second), sm)) {
      const Point& p = sm.point(vd);
      q[k++] = Eigen::Vector3d(p.x(), p.y(), p.z());
    }
    const Eigen::Vector3d n_wrap = (q[1] - q[0]).cross(q[2] - q[0]).normalized();
    vote[labels[f]] += surface.face_area(f) * surface.face_normal(f).dot(n_wrap);
  }
  std::vector<bool> flip(count, false), drop(count, false);
  int turned = 0;
  for (int s = 0; s < count; ++s)
    if (vote[s] < 0) {
      flip[s] = true;
      ++turned;
    }
  if (turned) surface = Rebuild(surface, labels, flip, drop, surface.num_faces());
  return turned;
}

// ---- repair report in the user's terms ---------------------------------------------------------------------------

void DescribeRepair(const RepairReport& r, std::vector<std::string>& actions) {
  if (r.welded_vertices)
    actions.push_back("merged " +
                      Plural(r.welded_vertices, "duplicate or unused vertex", "duplicate or unused vertices"));
  if (r.removed_faces) actions.push_back("removed " + Plural(r.removed_faces, "degenerate or duplicate face"));
  if (r.reoriented_faces)
    actions.push_back("turned " + Plural(r.reoriented_faces, "face") + " to agree with " +
                      (r.reoriented_faces == 1 ? "its" : "their") + " neighbours");
  if (r.stitched_edges)
    actions.push_back("stitched " + Plural(r.stitched_edges, "pair") + " of coincident border edges");
  if (r.filled_holes) {
    // A hole of n edges is closed by n − 2 triangles (no new vertices).
    const int edges = r.added_faces + 2 * r.filled_holes;
    actions.push_back(r.filled_holes == 1
                          ? "filled 1 hole of " + Plural(edges, "edge")
                          : "filled " + Plural(r.filled_holes, "hole") + " (" + Plural(edges, "edge") + " in all)");
  }
  if (r.flipped_to_outward) actions.push_back("flipped every face outward");
}

void CheckOptions(const SolidPreparationOptions& o) {
  BESTPICK_CHECK_ARG(std::isfinite(o.wrap_alpha) && o.wrap_alpha >= 0,
                     "wrap_alpha must be finite and >= 0 [m] (0: automatic), got " + std::to_string(o.wrap_alpha));
  BESTPICK_CHECK_ARG(std::isfinite(o.wrap_offset) && o.wrap_offset >= 0,
                     "wrap_offset must be finite and >= 0 [m] (0: automatic), got " + std::to_string(o.wrap_offset));
  BESTPICK_CHECK_ARG(o.max_hole_edges >= 0, "max_hole_edges must be >= 0, got " + std::to_string(o.max_hole_edges));
}

std::string TooManyShells(int count) { return Plural(count, "shell") + ", too many nested in one another to sort out"; }

std::string PairCount(std::size_t pairs) {
  return pairs >= kMaxPairs ? "at least " + std::to_string(kMaxPairs) + " self-intersecting face pairs"
                            : Plural(static_cast<long>(pairs), "self-intersecting face pair");
}

}  // namespace

// ---- public --------------------------------------------------------------------------------------------------------

const char* SolidSourceName(SolidSource source) {
  switch (source) {
    case SolidSource::kAsGiven: return "as given";
    case SolidSource::kRepaired: return "repaired";
    case SolidSource::kFilled: return "filled";
    case SolidSource::kUnited: return "united";
    case SolidSource::kWrapped: return "wrapped";
  }
  return "unknown";
}

std::string PreparedSolid::Summary() const {
  if (actions.empty()) return "nothing to repair";
  std::string s;
  for (const std::string& a : actions) s += (s.empty() ? "" : "; ") + a;
  return s;
}

std::string SolidDiagnosis::Summary() const {
  std::vector<std::string> found;
  if (holes) found.push_back(Plural(holes, "hole") + " (" + Plural(boundary_edges, "boundary edge") + ")");
  if (non_manifold_edges) found.push_back(Plural(non_manifold_edges, "non-manifold edge"));
  if (self_intersections)
    found.push_back(self_intersections >= 1000 ? "at least 1000 self-intersecting face pairs"
                                               : Plural(self_intersections, "self-intersecting face pair"));
  if (inward) found.push_back("faces pointing inward");
  std::string s = Plural(shells, "shell");
  for (const std::string& f : found) s += ", " + f;
  if (planned.empty()) return "solid as given (" + s + ")";
  s += "; would ";
  for (size_t i = 0; i < planned.size(); ++i) s += (i ? ", " : "") + planned[i];
  return s;
}

int CountSelfIntersections(const TriangleMesh& mesh, int max_pairs) {
  BESTPICK_CHECK_ARG(max_pairs >= 1, "max_pairs must be >= 1, got " + std::to_string(max_pairs));
  try {
    return static_cast<int>(SelfIntersectingPairs(mesh, static_cast<std::size_t>(max_pairs)).size());
  } catch (const CGAL::Failure_exception& e) {
    Log(LogLevel::kDebug, std::string("self-intersection test: ") + e.what());
    throw InputError(
        "self-intersection test: the mesh cannot be read as a surface (a geometric step failed inside "
        "CGAL)");
  }
}

double DefaultWrapAlpha(const TriangleMesh& mesh) {
  BESTPICK_CHECK_ARG(!mesh.empty(), "the mesh has no triangles");
  const double small_part = std::min(kDefaultAlpha, kAlphaPerDiagonal * mesh.bounds().diagonal().norm());
  const double budget = std::sqrt(kTrianglesPerArea * mesh.surface_area() / kTriangleBudget);
  return std::max(small_part, budget);
}

TriangleMesh AlphaWrap(const TriangleMesh& mesh, double alpha, double offset) {
  BESTPICK_CHECK_ARG(std::isfinite(alpha) && alpha > 0,
                     "alpha must be finite and > 0 [m], got " + std::to_string(alpha));
  BESTPICK_CHECK_ARG(std::isfinite(offset) && offset > 0,
                     "offset must be finite and > 0 [m], got " + std::to_string(offset));
  BESTPICK_CHECK_ARG(!mesh.empty(), "the mesh has no triangles to wrap");
  const double area = mesh.surface_area();
  BESTPICK_CHECK_ARG(area > 0, "the mesh has no surface area to wrap");
  const double triangles = kTrianglesPerArea * area / (alpha * alpha);
  if (triangles > kTriangleLimit)
    throw InputError("wrapping at " + FormatLength(alpha) + " would make about " +
                     std::to_string(static_cast<long>(triangles / 1e6 + 0.5)) + " million triangles (surface area " +
                     std::to_string(static_cast<long>(area * 1e4 + 0.5)) + " cm²); use a wrap alpha of at least " +
                     FormatLength(std::sqrt(kTrianglesPerArea * area / kTriangleLimit)));

  std::vector<Polygon> polygons;
  polygons.reserve(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (mesh.face_area(f) > 0)  // degenerate triangles carry nothing to wrap
      polygons.push_back({static_cast<std::size_t>(mesh.faces()(f, 0)), static_cast<std::size_t>(mesh.faces()(f, 1)),
                          static_cast<std::size_t>(mesh.faces()(f, 2))});
  SurfaceMesh wrap;
  // Almost every wrap vertex is a Steiner point: about 1.6 · area / alpha² of them on the con-rods (16,666 on the
  // 1 mm con-rod of 200,000 triangles, dented, at 1.4 mm), the progress report's total.
  WrapVisitor visitor(static_cast<std::int64_t>(kWrapPointsPerArea * area / (alpha * alpha)) + 1,
                      static_cast<std::int64_t>(kSteinerPointMargin * triangles) + kSteinerPointSlack);
  try {
    // CGAL 5.5 hands the wrapper the output's named parameters: the visitor goes there.
    CGAL::alpha_wrap_3(Points(mesh), polygons, alpha, offset, wrap, CGAL::parameters::default_values(),
                       CGAL::parameters::visitor(visitor));
  } catch (const WrapTooLarge&) {
    throw InputError("the alpha wrap at " + FormatLength(alpha) + " grew past " + std::to_string(visitor.max_points()) +
                     " points, where the mesh's surface area predicts about " +
                     std::to_string(visitor.expected_points()) +
                     ", and was stopped to bound its memory; repair the mesh in a mesh editor or give a larger wrap "
                     "alpha");
  } catch (const CGAL::Failure_exception& e) {
    Log(LogLevel::kDebug, std::string("alpha wrap failed: ") + e.what());
    throw InputError("the alpha wrap at " + FormatLength(alpha) +
                     " failed inside CGAL; try another wrap alpha, or "
                     "repair the mesh in a mesh editor");
  }
  if (wrap.is_empty() || wrap.number_of_faces() < 4)
    throw InputError("the alpha wrap at " + FormatLength(alpha) + " came out empty; try another wrap alpha");
  return ToTriangleMesh(wrap);
}

SolidDiagnosis DiagnoseSolid(const TriangleMesh& input, const SolidPreparationOptions& options) {
  CheckOptions(options);
  SolidDiagnosis d;
  if (input.empty()) {
    d.planned.push_back("refuse the mesh (it has no triangles)");
    return d;
  }
  ProgressReporter progress("checking the part mesh", 2);  // a few seconds on a million triangles
  int merged = 0;
  const TriangleMesh mesh = WeldVertices(input, 0.0, &merged);
  const TopologyReport t = AnalyzeTopology(mesh);
  const std::vector<Hole> holes = FindHoles(mesh);
  progress.Advance();
  std::vector<FacePair> pairs;
  try {
    pairs = RunWhileReporting(progress, [&] { return SelfIntersectingPairs(mesh, 1000); });
    progress.Advance();
  } catch (const InputError& e) {  // too costly to test: PrepareSolid would refuse the mesh
    d.self_intersections = -1;
    d.planned.push_back(std::string("refuse the mesh (") + e.what() + ")");
    return d;
  } catch (const CGAL::Failure_exception& e) {
    Log(LogLevel::kDebug, std::string("solid diagnosis: ") + e.what());
    throw InputError("solid diagnosis: the mesh cannot be read as a surface (a geometric step failed inside CGAL)");
  }
  int count = 0;
  const std::vector<int> labels = internal::ShellLabels(mesh, &count);
  d.holes = static_cast<int>(holes.size());
  d.boundary_edges = t.boundary_edges;
  d.non_manifold_edges = t.non_manifold_edges;
  d.self_intersections = static_cast<int>(pairs.size());
  d.shells = count;

  // Per shell: closed and oriented (for the orientation and union forecasts).
  std::vector<bool> sound(count);
  bool all_sound = true;
  std::vector<double> volume(count);
  const std::vector<TriangleMesh> shells =
      count == 1 ? std::vector<TriangleMesh>{mesh} : internal::SplitByLabel(mesh, labels, count);
  for (int s = 0; s < count; ++s) {
    const TopologyReport ts = AnalyzeTopology(shells[s]);
    sound[s] = ts.is_closed() && ts.is_oriented() && ts.degenerate_faces == 0 && ts.duplicate_faces == 0;
    volume[s] = ts.signed_volume;
    all_sound = all_sound && sound[s];
  }
  ShellPlan plan;
  if (all_sound && pairs.empty()) {
    plan = PlanShells(mesh, labels, count);
    for (int s = 0; s < count; ++s) d.inward = d.inward || (plan.flip[s] && volume[s] < 0);
    if (plan.too_costly) d.planned.push_back("wrap it (" + TooManyShells(count) + ")");
  } else {
    for (int s = 0; s < count; ++s) d.inward = d.inward || (sound[s] && volume[s] < 0);
  }

  if (merged)
    d.planned.push_back("merge " + Plural(merged, "duplicate or unused vertex", "duplicate or unused vertices"));
  if (t.degenerate_faces + t.duplicate_faces)
    d.planned.push_back("remove " + Plural(t.degenerate_faces + t.duplicate_faces, "degenerate or duplicate face"));
  if (t.inconsistent_edges) d.planned.push_back("turn the faces that disagree with their neighbours");
  std::vector<int> small, large;
  for (const Hole& h : holes) (h.edges <= options.max_hole_edges ? small : large).push_back(h.edges);
  if (!small.empty()) d.planned.push_back("fill " + DescribeHoles(small));
  if (!large.empty())
    d.planned.push_back("close " + DescribeHoles(large) + " in the solid only (more than max_hole_edges = " +
                        std::to_string(options.max_hole_edges) + ")");
  if (d.inward) d.planned.push_back("flip the faces outward");
  if (all_sound && pairs.empty() && plan.dropped)
    d.planned.push_back("drop " + Plural(plan.dropped, "redundant nested shell"));
  if (!pairs.empty() || t.non_manifold_edges) {
    bool between_shells = all_sound && t.non_manifold_edges == 0;
    for (const auto& [f, g] : pairs) between_shells = between_shells && labels[f] != labels[g];
    if (between_shells) {
      std::vector<bool> crossing(count, false);
      for (const auto& [f, g] : pairs) crossing[labels[f]] = crossing[labels[g]] = true;
      d.planned.push_back("unite " + Plural(std::count(crossing.begin(), crossing.end(), true), "overlapping shell"));
    } else {
      std::string why = t.non_manifold_edges ? Plural(t.non_manifold_edges, "non-manifold edge") : "";
      if (!pairs.empty()) why += (why.empty() ? "" : ", ") + PairCount(pairs.size());
      d.planned.push_back("wrap it (" + why + ")");
    }
  }
  return d;
}

PreparedSolid PrepareSolid(const TriangleMesh& input, const SolidPreparationOptions& options) {
  CheckOptions(options);
  if (input.empty())
    throw InputError(
        "the part mesh has no triangles, so there is no solid to make (check that the file holds a "
        "surface mesh, not points or lines)");
  CheckPartPlausible(input);  // on the mesh as read: a damaged coordinate would make the repair's work unbounded
  PreparedSolid result;
  // Steps without a report of their own (checks, the soup repair, the self-intersection test) advance this one:
  // on a mesh of a million triangles each takes a second or more.
  ProgressReporter progress("preparing the part mesh", 4);
  try {
    // 1. As given: solid, intersection-free, and (several shells) consistently nested.
    const TopologyReport given = AnalyzeTopology(input);
    if (given.is_solid() && RunWhileReporting(progress, [&] { return SelfIntersectingPairs(input, 1); }).empty()) {
      int count = 0;
      const std::vector<int> labels = internal::ShellLabels(input, &count);
      if (count == 1 || PlanShells(input, labels, count).nothing()) {
        result.surface = result.solid = input;
        result.source = SolidSource::kAsGiven;
        return result;
      }
    }

    progress.Advance();
    // 2. Exact repair of the surface.
    RepairReport report;
    RepairOptions repair_options;
    repair_options.max_hole_edges = options.max_hole_edges;
    TriangleMesh surface;
    try {
      surface = RepairMesh(input, repair_options, &report);
      DescribeRepair(report, result.actions);
    } catch (const InputError& e) {
      // CGAL could not read the faces as a surface: go on with what the checks below can use (they lead to a wrap).
      Log(LogLevel::kDebug, std::string("solid preparation: ") + e.what());
      surface = UsableFaces(input);
      result.actions.push_back("could not repair the mesh exactly");
    }
    if (surface.empty())
      throw InputError("the part mesh has no usable triangles: every face is degenerate or a duplicate");

    progress.Advance();
    TopologyReport t = AnalyzeTopology(surface);
    TriangleMesh candidate = surface;  // surface + the fills of the larger holes, when they work
    std::vector<int> closed_holes;
    bool filled = false;
    if (t.boundary_edges > 0 && t.non_manifold_edges == 0 && CloseHoles(surface, candidate, closed_holes)) {
      filled = true;
      t = AnalyzeTopology(candidate);
    }

    std::string why;  // why a wrap is needed
    std::vector<FacePair> pairs;
    bool closed = t.is_closed() && t.is_oriented() && t.degenerate_faces == 0 && t.duplicate_faces == 0;
    progress.Advance();
    if (closed) pairs = RunWhileReporting(progress, [&] { return SelfIntersectingPairs(candidate, kMaxPairs); });
    progress.Advance();
    if (closed && filled) {
      // A fill that crosses the mesh is a wrong guess (it would cut through material or another shell): drop the
      // fills and let the wrap close the holes instead.
      const int surface_faces = surface.num_faces();
      if (std::any_of(pairs.begin(), pairs.end(), [&](const FacePair& p) { return p.second >= surface_faces; })) {
        why = "closing " + DescribeHoles(closed_holes) + " would cut through the mesh";
        candidate = surface;
        filled = closed = false;
      }
    }
    if (closed) {
      int count = 0;
      const std::vector<int> labels = internal::ShellLabels(candidate, &count);
      const ShellPlan plan = pairs.empty() ? PlanShells(candidate, labels, count) : ShellPlan();
      if (plan.too_costly) {
        why = TooManyShells(count);
      } else if (pairs.empty()) {
        // 2b. Closed and intersection-free: orient the shells by their nesting, drop the redundant ones.
        const std::vector<std::string> before = result.actions;
        if (filled)
          result.actions.push_back(
              "closed " + DescribeHoles(closed_holes) +
              " in the solid only (more than max_hole_edges = " + std::to_string(options.max_hole_edges) +
              "; contacts see " + (closed_holes.size() == 1 ? "it" : "them") + " open)");
        DescribePlan(plan, count, result.actions);
        result.solid =
            plan.nothing() ? candidate : Rebuild(candidate, labels, plan.flip, plan.drop, candidate.num_faces());
        result.surface = !filled ? result.solid : Rebuild(candidate, labels, plan.flip, plan.drop, surface.num_faces());
        result.source = filled ? SolidSource::kFilled : plan.dropped ? SolidSource::kUnited : SolidSource::kRepaired;
        const TopologyReport solid = AnalyzeTopology(result.solid);
        if (solid.is_solid()) {
          LogWarning("part mesh: " + result.Summary());
          return result;
        }
        result.actions = before;  // e.g. shells that bound no volume
        why = "the repaired mesh is " + solid.Summary();
      } else {
        bool between_shells = !filled;
        for (const auto& [f, g] : pairs) between_shells = between_shells && labels[f] != labels[g];
        // A union's cost grows with the crossing pairs; past the listed maximum the count is unknown: wrap instead.
        if (between_shells && pairs.size() >= kMaxPairs) {
          why = "its " + Plural(count, "shell") + " cross in " + PairCount(pairs.size()) + ", too many to unite";
        } else if (between_shells) {
          // 3. Shells that cross one another: unite each group of crossing shells, keep the others as they are.
          std::vector<int> parent(count);
          std::iota(parent.begin(), parent.end(), 0);
          const auto root = [&](int s) {
            while (parent[s] != s) s = parent[s] = parent[parent[s]];
            return s;
          };
          for (const auto& [f, g] : pairs) {
            const int a = root(labels[f]), b = root(labels[g]);
            if (a != b) parent[std::max(a, b)] = std::min(a, b);
          }
          std::vector<std::vector<TriangleMesh>> groups(count);
          std::vector<TriangleMesh> shells = internal::SplitByLabel(candidate, labels, count);
          for (int s = 0; s < count; ++s) groups[root(s)].push_back(std::move(shells[s]));
          std::vector<TriangleMesh> parts;
          int united_shells = 0, unions = 0;
          bool ok = true;
          for (int s = 0; s < count && ok; ++s) {
            if (groups[s].empty()) continue;
            if (groups[s].size() == 1) {
              parts.push_back(std::move(groups[s][0]));
              continue;
            }
            TriangleMesh united;
            ok = Unite(groups[s], united);
            united_shells += static_cast<int>(groups[s].size());
            ++unions;
            parts.push_back(std::move(united));
          }
          if (ok) {
            const TriangleMesh merged = internal::Concatenate(parts);
            int merged_count = 0;
            const std::vector<int> merged_labels = internal::ShellLabels(merged, &merged_count);
            const ShellPlan plan = PlanShells(merged, merged_labels, merged_count);
            TriangleMesh solid =
                plan.nothing() ? merged : Rebuild(merged, merged_labels, plan.flip, plan.drop, merged.num_faces());
            if (!plan.too_costly && AnalyzeTopology(solid).is_solid() && SelfIntersectingPairs(solid, 1).empty()) {
              result.actions.push_back("united " + Plural(united_shells, "overlapping shell") + " into " +
                                       Plural(unions, "solid") + " (their surfaces cross in " +
                                       (pairs.size() >= kMaxPairs ? "at least " : "") +
                                       Plural(static_cast<long>(pairs.size()), "face pair") + ")");
              DescribePlan(plan, merged_count, result.actions);
              result.surface = result.solid = std::move(solid);
              result.source = SolidSource::kUnited;
              LogWarning("part mesh: " + result.Summary());
              return result;
            }
          }
          why = "its " + Plural(count, "shell") + " cross or touch in " + PairCount(pairs.size()) +
                " and cannot be united into a manifold solid";
        } else {
          why = "the mesh has " + PairCount(pairs.size());
        }
      }
    } else if (!why.empty()) {
      // said above
    } else if (t.non_manifold_edges) {
      why = "the mesh has " + Plural(t.non_manifold_edges, "non-manifold edge");
    } else if (t.boundary_edges) {
      why = Plural(static_cast<long>(FindHoles(candidate).size()), "hole") + " could not be closed";
    } else {
      why = "the repaired mesh is " + t.Summary();
    }

    // 4. The alpha wrap of what repair gave (with the larger holes closed when that worked).
    double alpha = options.wrap_alpha, offset = options.wrap_offset;
    if (alpha == 0) {
      alpha = DefaultWrapAlpha(candidate);
      if (offset == 0) offset = kOffsetPerAlpha * alpha;
      // An open hole wider than the ball lets the wrap in: it would wrap both sides of the open sheet, a shell of
      // thickness 2·offset instead of the part. Close it instead, as a solid part is meant. The offset stays that
      // of the finer alpha: it costs few triangles at a large alpha and keeps the wrap close to the surface.
      const double fine = alpha;
      const std::vector<Hole> holes = FindHoles(candidate);
      for (const Hole& hole : holes) alpha = std::max(alpha, kHoleAlphaMargin * HoleHalfWidth(candidate, hole));
      if (alpha > fine) why += "; alpha raised to close " + Plural(static_cast<long>(holes.size()), "open hole");
    }
    if (offset == 0) offset = kOffsetPerAlpha * alpha;
    TriangleMesh solid = AlphaWrap(candidate, alpha, offset);
    if (!AnalyzeTopology(solid).is_solid())
      throw InputError("the alpha wrap at " + FormatLength(alpha) + " came out degenerate (" +
                       AnalyzeTopology(solid).Summary() + "); try another wrap alpha");
    result.actions.push_back("wrapped at " + FormatLength(alpha) + ", offset " + FormatLength(offset) + " (" + why +
                             ")");
    const int turned = OrientAgainst(surface, solid);
    if (turned)
      result.actions.push_back("turned " + Plural(turned, "shell") + " of the surface to face the wrap's outside");
    result.surface = std::move(surface);
    result.solid = std::move(solid);
    result.source = SolidSource::kWrapped;
    LogWarning("part mesh: " + result.Summary());
    return result;
  } catch (const CGAL::Failure_exception& e) {
    Log(LogLevel::kDebug, std::string("solid preparation: CGAL failed: ") + e.what());
    throw InputError("the part mesh could not be made solid: a geometric step failed inside CGAL after " +
                     result.Summary() + "; repair the mesh in a mesh editor or give a wrap alpha");
  }
}

}  // namespace bestpick::mesh
