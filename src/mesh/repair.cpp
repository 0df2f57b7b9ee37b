// The only translation unit that includes CGAL's Polygon Mesh Processing (a heavy compile).
#include "bestpick/mesh/repair.hpp"

#include <algorithm>
#include <array>
#include <map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exceptions.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/mesh/topology.hpp"
#include "hole_fill_budget_internal.hpp"

namespace bestpick::mesh {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<std::size_t>;

std::string RepairReport::Summary() const {
  std::vector<std::string> parts;
  auto add = [&](int n, const std::string& what) {
    if (n) parts.push_back(what + " " + std::to_string(n));
  };
  add(welded_vertices, "welded vertices:");
  add(removed_faces, "removed faces:");
  add(reoriented_faces, "reoriented faces:");
  add(stitched_edges, "stitched edges:");
  add(filled_holes, "filled holes:");
  if (flipped_to_outward) parts.push_back("flipped all faces outwards");
  if (parts.empty()) return "nothing to repair";
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : ", ") + p;
  return s;
}

bool RepairReport::changed() const {
  return welded_vertices || removed_faces || reoriented_faces || stitched_edges || filled_holes || flipped_to_outward;
}

namespace {

// Counts polygons whose cyclic order was reversed (same vertices, other direction).
int CountReversed(const std::vector<Polygon>& before, const std::vector<Polygon>& after) {
  int reversed = 0;
  for (size_t i = 0; i < std::min(before.size(), after.size()); ++i) {
    const Polygon& a = before[i];
    const Polygon& b = after[i];
    if (a.size() != 3 || b.size() != 3) continue;
    // b is a reversed a when b's rotation equals (a0, a2, a1).
    const std::array<size_t, 3> rev{a[0], a[2], a[1]};
    for (int r = 0; r < 3; ++r)
      if (b[r] == rev[0] && b[(r + 1) % 3] == rev[1] && b[(r + 2) % 3] == rev[2]) ++reversed;
  }
  return reversed;
}

TriangleMesh ToTriangleMesh(const SurfaceMesh& sm) {
  Vertices v(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  std::map<SurfaceMesh::Vertex_index, std::int32_t> index;
  std::int32_t next = 0;
  for (const auto vd : sm.vertices()) {
    const Point& p = sm.point(vd);
    v.row(next) << p.x(), p.y(), p.z();
    index[vd] = next++;
  }
  Faces f(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (const auto fd : sm.faces()) {
    int c = 0;
    for (const auto vd : CGAL::vertices_around_face(sm.halfedge(fd), sm)) {
      if (c < 3) f(row, c) = index.at(vd);
      ++c;
    }
    BESTPICK_DEMAND(c == 3, "repair produced a non-triangular face");
    ++row;
  }
  return TriangleMesh(std::move(v), std::move(f));
}

}  // namespace

TriangleMesh RepairMesh(const TriangleMesh& input, const RepairOptions& options, RepairReport* report_out) {
  BESTPICK_CHECK_ARG(options.max_hole_edges >= 0, "max_hole_edges must be >= 0");
  RepairReport report;
  TriangleMesh mesh = WeldVertices(input, options.weld_tolerance, &report.welded_vertices);

  const TopologyReport before = AnalyzeTopology(mesh);
  if (before.is_solid() && report.welded_vertices == 0) {
    if (report_out) *report_out = report;
    return input;  // nothing to do: keep the caller's data as it is
  }

  try {
    std::vector<Point> points;
    points.reserve(mesh.num_vertices());
    for (int i = 0; i < mesh.num_vertices(); ++i)
      points.emplace_back(mesh.vertices()(i, 0), mesh.vertices()(i, 1), mesh.vertices()(i, 2));
    std::vector<Polygon> polygons;
    polygons.reserve(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f)
      polygons.push_back({static_cast<size_t>(mesh.faces()(f, 0)), static_cast<size_t>(mesh.faces()(f, 1)),
                          static_cast<size_t>(mesh.faces()(f, 2))});

    // A second or more each on a million triangles; CGAL reports nothing meanwhile.
    ProgressReporter steps("repairing the part mesh", 3);
    const size_t faces_before = polygons.size();
    RunWhileReporting(steps, [&] { PMP::repair_polygon_soup(points, polygons); });
    report.removed_faces = static_cast<int>(faces_before - polygons.size());
    steps.Advance();

    const std::vector<Polygon> unoriented = polygons;
    RunWhileReporting(steps, [&] { PMP::orient_polygon_soup(points, polygons); });
    report.reoriented_faces = CountReversed(unoriented, polygons);
    steps.Advance();

    SurfaceMesh sm;
    RunWhileReporting(steps, [&] {
      PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
      report.stitched_edges = static_cast<int>(PMP::stitch_borders(sm));
    });
    steps.Advance();

    if (options.max_hole_edges > 0 && !CGAL::is_closed(sm)) {
      std::vector<SurfaceMesh::Halfedge_index> cycles;
      PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
      internal::CubicHoleBudget budget;
      ProgressReporter holes("filling holes", static_cast<std::int64_t>(cycles.size()));
      for (const auto h : cycles) {
        holes.Advance();
        int length = 0;
        for (auto it = h;;) {
          ++length;
          it = sm.next(it);
          if (it == h || length > options.max_hole_edges) break;
        }
        if (length > options.max_hole_edges) continue;
        std::vector<SurfaceMesh::Face_index> added;
        PMP::triangulate_hole(sm, h, std::back_inserter(added),
                              CGAL::parameters::do_not_use_cubic_algorithm(!budget.Allow(length)));
        if (!added.empty()) {
          ++report.filled_holes;
          report.added_faces += static_cast<int>(added.size());
        }
      }
    }
    sm.collect_garbage();

    if (CGAL::is_closed(sm) && !PMP::is_outward_oriented(sm)) {
      PMP::reverse_face_orientations(sm);
      report.flipped_to_outward = true;
    }
    TriangleMesh repaired = ToTriangleMesh(sm);
    if (report_out) *report_out = report;
    return repaired;
  } catch (const CGAL::Failure_exception& e) {
    throw InputError(std::string("mesh repair failed (CGAL: ") + e.what() + ")");
  }
}

}  // namespace bestpick::mesh
