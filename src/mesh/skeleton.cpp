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
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exceptions.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/plausibility.hpp"
#include "bestpick/mesh/topology.hpp"
#include "mesh/medial_graph_internal.hpp"
#include "mesh/shells_internal.hpp"
#include "mesh/wireframe_methods_internal.hpp"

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

std::string Plural(int n, const std::string& what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); }

void CheckMesh(const TriangleMesh& mesh, const TopologyReport& topology) {
  if (mesh.empty()) throw InputError("skeleton needs a closed mesh; this one has no faces");
  if (topology.non_manifold_edges)
    throw InputError("skeleton needs a closed, manifold mesh; this one has " +
                     Plural(topology.non_manifold_edges, "non-manifold edge"));
  if (topology.boundary_edges)
    throw InputError("skeleton needs a closed mesh; this one is open (" +
                     Plural(topology.boundary_edges, "boundary edge") +
                     "; repair it first: its small holes can be filled)");
  if (topology.inconsistent_edges)
    throw InputError("skeleton needs a consistently oriented mesh; this one has " +
                     Plural(topology.inconsistent_edges, "edge") +
                     " whose faces disagree (repair it first: its faces can be oriented)");
  if (topology.degenerate_faces || topology.duplicate_faces)
    throw InputError("skeleton needs a mesh without degenerate or duplicate faces; this one has " +
                     Plural(topology.degenerate_faces, "degenerate face") + " and " +
                     Plural(topology.duplicate_faces, "duplicate face") + " (repair it first: they can be removed)");
}

// Runs the flow on the mesh mapped by p -> (p - center) / scale, outward oriented.
// Runs the flow on the mesh mapped by p -> (p - center) / scale, outward oriented, remeshed isotropically to about
// `remesh_triangles` triangles first (0: as it is): the flow needs well-shaped triangles, and CAD exports have
// slivers that collapse a whole branch (the CAD con-rod's shank did).
internal::MedialGraph RunFlow(const TriangleMesh& mesh, bool flip, const Eigen::Vector3d& center, double scale,
                              int max_iterations, int remesh_triangles) {
  SurfaceMesh sm;
  sm.reserve(mesh.num_vertices(), 3 * mesh.num_faces() / 2, mesh.num_faces());
  std::vector<SurfaceMesh::Vertex_index> vertex(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const Eigen::Vector3d p = (mesh.vertices().row(i).transpose() - center) / scale;
    vertex[i] = sm.add_vertex(Point(p.x(), p.y(), p.z()));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto a = vertex[mesh.faces()(f, 0)], b = vertex[mesh.faces()(f, flip ? 2 : 1)],
               c = vertex[mesh.faces()(f, flip ? 1 : 2)];
    if (sm.add_face(a, b, c) == SurfaceMesh::null_face())
      throw InputError("skeleton needs a manifold mesh; face " + std::to_string(f) +
                       " meets the others at a non-manifold vertex");
  }
  if (remesh_triangles > 0) {
    // An equilateral triangle of side h has area √3/4 h².
    const double area = CGAL::Polygon_mesh_processing::area(sm);
    const double h = std::sqrt(4 * area / (std::sqrt(3.0) * remesh_triangles));
    CGAL::Polygon_mesh_processing::isotropic_remeshing(
        faces(sm), h, sm, CGAL::parameters::number_of_iterations(3).protect_constraints(false));
    sm.collect_garbage();
  }

  Skeletonization flow(sm);
  flow.set_max_iterations(static_cast<std::size_t>(max_iterations));
  Skeletonization::Skeleton skeleton;
  flow(skeleton);

  internal::MedialGraph graph;
  const auto n = boost::num_vertices(skeleton);
  graph.points.resize(n);
  graph.radius.assign(n, 0.0);
  graph.neighbours.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Point& p = skeleton[v].point;
    graph.points[v] = Eigen::Vector3d(p.x(), p.y(), p.z());
    double sum = 0;
    for (const auto vd : skeleton[v].vertices) {
      const Point& q = sm.point(vd);
      sum += (Eigen::Vector3d(q.x(), q.y(), q.z()) - graph.points[v]).norm();
    }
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
  for (size_t v = 0; v < n; ++v) {
    graph.points[v] = center + scale * graph.points[v];
    graph.radius[v] *= scale;
  }
  return graph;
}

}  // namespace

namespace internal {

MedialGraph CurveSkeletonGraph(const TriangleMesh& mesh, int max_iterations, int remesh_triangles) {
  // Normalise so that the flow's absolute thresholds (CGAL's zero tolerance is 1e-7) mean the same for a 1 cm part
  // as for a 50 cm one.
  const Eigen::AlignedBox3d box = mesh.bounds();
  const Eigen::Vector3d center = box.center();
  const double scale = box.diagonal().norm();
  BESTPICK_DEMAND(scale > 0, "a mesh without degenerate faces has a non-empty bounding box");

  // The flow wants one component: contract each on its own (a CAD export may hold a part as several shells) and
  // pool their skeletons.
  int num_components = 0;
  const std::vector<int> labels = ShellLabels(mesh, &num_components);
  const std::vector<TriangleMesh> components =
      num_components == 1 ? std::vector<TriangleMesh>{mesh} : SplitByLabel(mesh, labels, num_components);
  MedialGraph graph;
  try {
    for (const TriangleMesh& component : components) {
      const bool inward = AnalyzeTopology(component).signed_volume < 0;
      graph.Append(RunFlow(component, inward, center, scale, max_iterations, remesh_triangles));
    }
  } catch (const CGAL::Failure_exception& e) {
    throw InputError(std::string("skeleton: the mean curvature flow failed on the mesh (") + e.what() + ")");
  }
  return graph;
}

}  // namespace internal

Wireframe ComputeSkeleton(const TriangleMesh& mesh, const SkeletonOptions& options) {
  BESTPICK_CHECK_ARG(options.segments >= 1, "segments must be >= 1, got " + std::to_string(options.segments));
  BESTPICK_CHECK_ARG(std::isfinite(options.spur_ratio) && options.spur_ratio >= 0,
                     "spur_ratio must be finite and >= 0, got " + std::to_string(options.spur_ratio));
  BESTPICK_CHECK_ARG(options.max_iterations >= 1,
                     "max_iterations must be >= 1, got " + std::to_string(options.max_iterations));
  BESTPICK_CHECK_ARG(options.remesh_triangles >= 0,
                     "remesh_triangles must be >= 0, got " + std::to_string(options.remesh_triangles));
  CheckMesh(mesh, AnalyzeTopology(mesh));
  CheckPartPlausible(mesh);
  const internal::MedialGraph graph =
      internal::CurveSkeletonGraph(mesh, options.max_iterations, options.remesh_triangles);
  internal::SimplifyOptions simplify;
  simplify.segments = options.segments;
  simplify.spur_ratio = options.spur_ratio;
  std::vector<Segment> segments = internal::SimplifyMedialGraph(graph, simplify);
  if (segments.empty())
    throw InputError(
        "skeleton: the mean curvature flow skeleton of this mesh is a single point (a compact part); "
        "give a wire-frame instead");
  return Wireframe(std::move(segments));
}

}  // namespace bestpick::mesh
