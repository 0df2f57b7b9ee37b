// Triangulating nested loops by CGAL's constrained Delaunay triangulation (CGAL stays in this file) and extruding
// the result into terraces, for shapes.cpp and conrod.cpp.

#include "mesh/planar_extrusion_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "bestpick/core/error.hpp"
#include "core/constants_internal.hpp"

namespace bestpick::mesh::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, K>;  // info: index in insertion order
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, K, CGAL::Constrained_triangulation_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// The caller's loops never cross: a crossing means points closer than rounding, reported rather than resolved by
// inserting an intersection point that no loop has.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

constexpr int kUnvisited = -2;

using Triangle = std::array<int, 3>;

// The same triangle starting at its smallest key, so that sorting gives an order independent of the input's.
Triangle Canonical(Triangle t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

}  // namespace

Eigen::Vector2d UnitCirclePoint(long k, int n) {
  k %= n;
  if (k > n / 2) k -= n;
  if (k <= -n / 2) k += n;
  const long a = std::labs(k);
  Eigen::Vector2d q;
  if (a == 0) {
    q = {1.0, 0.0};
  } else if (4 * a == n) {
    q = {0.0, 1.0};
  } else if (2 * a == n) {
    q = {-1.0, 0.0};
  } else {
    const double theta = 2 * kPi * static_cast<double>(a) / n;
    q = {std::cos(theta), std::sin(theta)};
  }
  if (k < 0) q.y() = -q.y();
  return q;
}

void AppendSegmentInterior(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double max_length,
                           std::vector<Eigen::Vector2d>* out) {
  if (!(max_length > 0)) return;
  const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / max_length)));
  for (int i = 1; i < pieces; ++i) out->push_back(a + (b - a) * (static_cast<double>(i) / pieces));
}

PlanarTriangulation TriangulateLoops(const std::vector<std::vector<Eigen::Vector2d>>& loops,
                                     const std::vector<Eigen::Vector2d>& free_points, const char* what) {
  PlanarTriangulation result;
  std::vector<int> loop_of_point;  // by point index; −1 for a free point
  for (size_t l = 0; l < loops.size(); ++l) {
    BESTPICK_DEMAND(loops[l].size() >= 3, std::string(what) + ": a loop of fewer than 3 points");
    result.points.insert(result.points.end(), loops[l].begin(), loops[l].end());
    loop_of_point.insert(loop_of_point.end(), loops[l].size(), static_cast<int>(l));
  }
  result.points.insert(result.points.end(), free_points.begin(), free_points.end());
  loop_of_point.insert(loop_of_point.end(), free_points.size(), -1);

  Cdt cdt;
  int num_points = 0;
  const auto insert_points = [&](const std::vector<Eigen::Vector2d>& polygon) {
    std::vector<Cdt::Vertex_handle> handles;
    Cdt::Face_handle hint;
    for (const Eigen::Vector2d& q : polygon) {
      Cdt::Vertex_handle v = cdt.insert(K::Point_2(q.x(), q.y()), hint);
      if (cdt.number_of_vertices() != static_cast<size_t>(num_points) + 1) {
        char at[64];
        std::snprintf(at, sizeof at, "(%.9g, %.9g)", q.x(), q.y());
        throw InputError(std::string(what) + ": two points coincide at " + at +
                         ": the shape has features below the coordinates' resolution");
      }
      v->info() = num_points++;
      hint = v->face();
      handles.push_back(v);
    }
    return handles;
  };
  try {
    for (const std::vector<Eigen::Vector2d>& loop : loops) {
      const std::vector<Cdt::Vertex_handle> handles = insert_points(loop);
      for (size_t i = 0; i < handles.size(); ++i) cdt.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
    }
    insert_points(free_points);
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    throw InputError(std::string(what) +
                     ": boundary edges cross after subdivision: two loops (or two parts of "
                     "one) cross, or are closer than the coordinates' resolution");
  }
  BESTPICK_DEMAND(static_cast<int>(result.points.size()) == num_points, std::string(what) + ": vertex count");

  // Flood fill from the infinite face. Crossing a constraint of loop L from a face whose innermost loop is L leaves
  // L (to the loop that contains it); from any other face it enters L. That holds because the loops nest without
  // touching, and it classifies every face exactly, with no point-in-polygon test.
  std::vector<int> parent(loops.size(), kUnvisited);
  for (Cdt::Face_handle f : cdt.all_face_handles()) f->info() = kUnvisited;
  std::vector<Cdt::Face_handle> stack{cdt.infinite_face()};
  cdt.infinite_face()->info() = -1;
  while (!stack.empty()) {
    const Cdt::Face_handle f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const Cdt::Face_handle g = f->neighbor(i);
      if (g->info() != kUnvisited) continue;
      int inner = f->info();
      if (f->is_constrained(i)) {
        const int u = f->vertex(Cdt::ccw(i))->info(), v = f->vertex(Cdt::cw(i))->info();
        const int loop = loop_of_point[u];
        BESTPICK_DEMAND(loop >= 0 && loop == loop_of_point[v], std::string(what) + ": a constraint between loops");
        if (loop == inner) {
          inner = parent[loop];
        } else {
          BESTPICK_DEMAND(parent[loop] == kUnvisited || parent[loop] == inner,
                          std::string(what) + ": loops that do not nest");
          parent[loop] = inner;
          inner = loop;
        }
      }
      g->info() = inner;
      stack.push_back(g);
    }
  }

  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    BESTPICK_DEMAND(f->info() != kUnvisited, std::string(what) + ": a face the flood fill missed");
    result.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    result.innermost_loop.push_back(f->info());
  }
  return result;
}

TriangleMesh ExtrudeTerraces(const std::vector<Eigen::Vector2d>& points, const std::vector<TerraceFace>& faces,
                             const std::vector<double>& z_levels) {
  const int num_points = static_cast<int>(points.size());
  const int num_levels = static_cast<int>(z_levels.size());
  BESTPICK_DEMAND(static_cast<std::int64_t>(num_points) * num_levels < INT32_MAX, "terraces: too many vertices");

  // Each directed edge u → v of a face, to find the face across it (which runs v → u).
  struct HalfEdge {
    int u, v, face;
    bool operator<(const HalfEdge& o) const { return u != o.u ? u < o.u : v < o.v; }
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const TerraceFace& face = faces[f];
    BESTPICK_DEMAND(face.bottom >= 0 && face.bottom < face.top && face.top < num_levels, "terraces: face levels");
    for (int i = 0; i < 3; ++i) {
      const int u = face.corners[i], v = face.corners[(i + 1) % 3];
      BESTPICK_DEMAND(u >= 0 && u < num_points && v >= 0 && v < num_points && u != v, "terraces: face corners");
      half_edges.push_back({u, v, static_cast<int>(f)});
    }
  }
  std::sort(half_edges.begin(), half_edges.end());
  const auto face_across = [&](int u, int v) {  // the face that has v → u, or −1
    const auto it = std::lower_bound(half_edges.begin(), half_edges.end(), HalfEdge{v, u, 0});
    return it != half_edges.end() && it->u == v && it->v == u ? it->face : -1;
  };

  const auto key = [num_points](int level, int point) { return level * num_points + point; };
  std::vector<Triangle> tops, bottoms, walls;
  const auto add_wall = [&](int u, int v, int lo, int hi) {  // edge u → v with the solid on its left
    walls.push_back(Canonical({key(lo, u), key(lo, v), key(hi, v)}));
    walls.push_back(Canonical({key(lo, u), key(hi, v), key(hi, u)}));
  };
  for (const TerraceFace& face : faces) {
    const auto [a, b, c] = face.corners;
    tops.push_back(Canonical({key(face.top, a), key(face.top, b), key(face.top, c)}));
    bottoms.push_back(Canonical({key(face.bottom, a), key(face.bottom, c), key(face.bottom, b)}));
    for (int i = 0; i < 3; ++i) {
      const int u = face.corners[i], v = face.corners[(i + 1) % 3];
      const int g = face_across(u, v);
      if (g < 0) {
        add_wall(u, v, face.bottom, face.top);
        continue;
      }
      // Only the face that sticks out beyond its neighbour owns the step, so each wall is made once.
      const TerraceFace& other = faces[g];
      if (face.top > other.top) add_wall(u, v, std::max(other.top, face.bottom), face.top);
      if (face.bottom < other.bottom) add_wall(u, v, face.bottom, std::min(other.bottom, face.top));
    }
  }
  for (std::vector<Triangle>* group : {&tops, &bottoms, &walls}) std::sort(group->begin(), group->end());

  // Number the used (level, point) pairs in key order: bottom level first, points in input order.
  std::vector<int> index(static_cast<size_t>(num_levels) * num_points, -1);
  for (const std::vector<Triangle>* group : {&tops, &bottoms, &walls})
    for (const Triangle& t : *group)
      for (int k : t) index[k] = 0;
  const auto num_vertices = std::count(index.begin(), index.end(), 0);
  Vertices vertices(num_vertices, 3);
  int next = 0;
  for (size_t k = 0; k < index.size(); ++k) {
    if (index[k] < 0) continue;
    const int level = static_cast<int>(k) / num_points, point = static_cast<int>(k) % num_points;
    vertices.row(next) << points[point].x(), points[point].y(), z_levels[level];
    index[k] = next++;
  }
  Faces mesh_faces(tops.size() + bottoms.size() + walls.size(), 3);
  int row = 0;
  for (const std::vector<Triangle>* group : {&tops, &bottoms, &walls})
    for (const Triangle& t : *group) mesh_faces.row(row++) << index[t[0]], index[t[1]], index[t[2]];
  return TriangleMesh(std::move(vertices), std::move(mesh_faces));
}

}  // namespace bestpick::mesh::internal
