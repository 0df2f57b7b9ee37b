// Extrusions, revolutions and multi-shell meshes. The loop checks use CGAL's exact predicates so that a touching
// or crossing loop is refused however close to degenerate it is; the triangulation is planar_extrusion.cpp's.

#include "bestpick/mesh/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/intersections.h>

#include "bestpick/core/error.hpp"
#include "mesh/planar_extrusion_internal.hpp"
#include "mesh/shells_internal.hpp"

namespace bestpick::mesh {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Eigen::Vector2d;

constexpr int kMaxSegments = 1 << 16;
// Far beyond any part a test or a user needs; keeps a typo in max_edge (mm given as m) from exhausting memory.
constexpr double kMaxPoints = 2'000'000;
// Lattice points closer than this (× max_edge) to the boundary would make slivers against the boundary points.
constexpr double kLatticeClearance = 0.6;

std::string Num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);
  return buffer;
}
std::string Str(const Point2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

K::Point_2 ToCgal(const Point2& p) { return K::Point_2(p.x(), p.y()); }

double SignedArea(const Polygon2& loop) {
  double twice = 0;
  for (size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++)
    twice += loop[j].x() * loop[i].y() - loop[i].x() * loop[j].y();
  return twice / 2;
}

// A loop to check and the name the user knows it by ("the outer loop", "hole 2", "the profile").
struct NamedLoop {
  const Polygon2* points;
  std::string name;
};

std::string EdgeText(const NamedLoop& loop, size_t i) {
  const Polygon2& p = *loop.points;
  return "edge " + std::to_string(i) + " " + Str(p[i]) + " → " + Str(p[(i + 1) % p.size()]);
}

// What is wrong with the loops as a Region2 (the first problem found, in the user's terms), or "" when nothing is.
std::string FindLoopProblem(const std::vector<NamedLoop>& loops) {
  for (const NamedLoop& loop : loops) {
    const Polygon2& p = *loop.points;
    if (p.size() < 3) return loop.name + " has " + std::to_string(p.size()) + " points, expected at least 3";
    for (size_t i = 0; i < p.size(); ++i)
      if (!p[i].allFinite()) return loop.name + ": point " + std::to_string(i) + " " + Str(p[i]) + " is not finite";
    for (size_t i = 0; i + 1 < p.size(); ++i)
      if (p[i] == p[i + 1])
        return loop.name + ": points " + std::to_string(i) + " and " + std::to_string(i + 1) + " coincide at " +
               Str(p[i]);
    if (p.back() == p.front())
      return loop.name + ": its last point repeats the first " + Str(p.front()) +
             "; give each point once, the loop closes by itself";
  }

  // Every pair of edges whose x ranges overlap, by a sweep over x: two edges may share only the point between
  // neighbours, and neighbours must not fold back onto each other.
  struct Edge {
    double xmin, xmax, ymin, ymax;
    int loop;
    int index;
  };
  std::vector<Edge> edges;
  for (size_t l = 0; l < loops.size(); ++l) {
    const Polygon2& p = *loops[l].points;
    for (size_t i = 0; i < p.size(); ++i) {
      const Point2& a = p[i];
      const Point2& b = p[(i + 1) % p.size()];
      edges.push_back({std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y()),
                       static_cast<int>(l), static_cast<int>(i)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& e, const Edge& f) {
    if (e.xmin != f.xmin) return e.xmin < f.xmin;
    return e.loop != f.loop ? e.loop < f.loop : e.index < f.index;
  });
  const auto point = [&](int loop, size_t i) -> const Point2& {
    const Polygon2& p = *loops[loop].points;
    return p[i % p.size()];
  };
  // Neighbouring edges prev → at → next fold back when collinear with `at` not strictly between the others.
  const auto folds_back = [&](int loop, size_t at) {
    const size_t n = loops[loop].points->size();
    const K::Point_2 a = ToCgal(point(loop, at + n - 1)), b = ToCgal(point(loop, at)), c = ToCgal(point(loop, at + 1));
    return CGAL::collinear(a, b, c) && !CGAL::collinear_are_strictly_ordered_along_line(a, b, c);
  };
  for (size_t s = 0; s < edges.size(); ++s) {
    const Edge& e = edges[s];
    for (size_t t = s + 1; t < edges.size() && edges[t].xmin <= e.xmax; ++t) {
      const Edge& f = edges[t];
      if (f.ymin > e.ymax || f.ymax < e.ymin) continue;
      const NamedLoop& le = loops[e.loop];
      const NamedLoop& lf = loops[f.loop];
      if (e.loop == f.loop) {
        const int n = static_cast<int>(le.points->size());
        int shared = -1;  // the point two neighbouring edges share
        if (f.index == (e.index + 1) % n) shared = f.index;
        if (e.index == (f.index + 1) % n) shared = e.index;
        if (shared >= 0) {
          if (folds_back(e.loop, shared))
            return le.name + " doubles back on itself at point " + std::to_string(shared) + " " +
                   Str(point(e.loop, shared));
          continue;
        }
      }
      const K::Segment_2 se(ToCgal(point(e.loop, e.index)), ToCgal(point(e.loop, e.index + 1)));
      const K::Segment_2 sf(ToCgal(point(f.loop, f.index)), ToCgal(point(f.loop, f.index + 1)));
      if (!CGAL::do_intersect(se, sf)) continue;
      const int first = std::min(e.index, f.index), second = std::max(e.index, f.index);
      if (e.loop == f.loop)
        return le.name + " crosses or touches itself: " + EdgeText(le, first) + " meets " + EdgeText(le, second);
      const bool e_first = e.loop < f.loop;
      const NamedLoop& l1 = e_first ? le : lf;
      const NamedLoop& l2 = e_first ? lf : le;
      return l1.name + " and " + l2.name + " cross or touch: " + l1.name + " " +
             EdgeText(l1, e_first ? e.index : f.index) + " meets " + l2.name + " " +
             EdgeText(l2, e_first ? f.index : e.index);
    }
  }
  // A simple polygon always has area; this only guards the arithmetic.
  for (const NamedLoop& loop : loops)
    if (!(std::fabs(SignedArea(*loop.points)) > 0)) return loop.name + " encloses no area";
  return "";
}

// Where the holes lie (precondition: FindLoopProblem found nothing, so no loop touches another and one point of a
// hole tells where the whole hole is).
std::string FindNestingProblem(const std::vector<NamedLoop>& loops) {
  std::vector<std::vector<K::Point_2>> cgal(loops.size());
  for (size_t l = 0; l < loops.size(); ++l)
    for (const Point2& p : *loops[l].points) cgal[l].push_back(ToCgal(p));
  const auto inside = [&](size_t hole, size_t loop) {
    return CGAL::bounded_side_2(cgal[loop].begin(), cgal[loop].end(), cgal[hole].front(), K()) == CGAL::ON_BOUNDED_SIDE;
  };
  for (size_t h = 1; h < loops.size(); ++h) {
    if (!inside(h, 0))
      return loops[h].name + " lies outside the outer loop (its point 0 is " + Str(loops[h].points->front()) + ")";
    for (size_t other = 1; other < loops.size(); ++other)
      if (other != h && inside(h, other))
        return loops[h].name + " lies inside " + loops[other].name +
               ": holes must not nest (an island in a hole is a separate part)";
  }
  return "";
}

// The loop with every edge longer than max_edge split into equal pieces.
Polygon2 SplitEdges(const Polygon2& loop, double max_edge) {
  Polygon2 out;
  for (size_t i = 0; i < loop.size(); ++i) {
    out.push_back(loop[i]);
    internal::AppendSegmentInterior(loop[i], loop[(i + 1) % loop.size()], max_edge, &out);
  }
  return out;
}

double PointSegmentDistance(const Point2& q, const Point2& a, const Point2& b) {
  const Point2 d = b - a;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0 ? std::clamp((q - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (q - (a + t * d)).norm();
}

// Interior points of the region on a triangular lattice of spacing h (rows h·√3/2 apart, every other row shifted
// by h/2, a point of row 0 at the box centre, so a region symmetric about its box's centre lines gets a symmetric
// lattice), at least kLatticeClearance · h from every boundary edge. `loops` are the split loops: edges <= h.
Polygon2 InteriorLattice(const std::vector<Polygon2>& loops, double h) {
  Eigen::AlignedBox2d box;
  for (const Point2& p : loops.front()) box.extend(p);
  const Point2 center = box.center(), lo = box.min();
  const double dy = h * std::sqrt(3.0) / 2, clearance = kLatticeClearance * h;

  // Boundary edges bucketed by cells of size h: an edge within `clearance` < h of a point passes through the
  // point's cell or one of its 8 neighbours, and is listed in every cell its bounding box meets.
  const int nx = static_cast<int>(std::floor(box.sizes().x() / h)) + 1;
  const int ny = static_cast<int>(std::floor(box.sizes().y() / h)) + 1;
  const auto cell_x = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - lo.x()) / h)), 0, nx - 1); };
  const auto cell_y = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - lo.y()) / h)), 0, ny - 1); };
  struct Seg {
    Point2 a, b;
  };
  std::vector<Seg> segs;
  for (const Polygon2& loop : loops)
    for (size_t i = 0; i < loop.size(); ++i) segs.push_back({loop[i], loop[(i + 1) % loop.size()]});
  std::vector<int> start(static_cast<size_t>(nx) * ny + 1, 0), members;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill(start.begin(), start.end() - 1);
    if (pass == 1) members.assign(start.back(), 0);
    for (size_t s = 0; s < segs.size(); ++s) {
      const Point2 &a = segs[s].a, &b = segs[s].b;
      const int x0 = cell_x(std::min(a.x(), b.x())), x1 = cell_x(std::max(a.x(), b.x()));
      const int y0 = cell_y(std::min(a.y(), b.y())), y1 = cell_y(std::max(a.y(), b.y()));
      for (int cy = y0; cy <= y1; ++cy)
        for (int cx = x0; cx <= x1; ++cx) {
          const size_t c = static_cast<size_t>(cy) * nx + cx;
          if (pass == 0)
            ++start[c + 1];
          else
            members[fill[c]++] = static_cast<int>(s);
        }
    }
    if (pass == 0)
      for (size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  }
  const auto clear_of_boundary = [&](const Point2& q) {
    const int qx = cell_x(q.x()), qy = cell_y(q.y());
    for (int cy = std::max(qy - 1, 0); cy <= std::min(qy + 1, ny - 1); ++cy)
      for (int cx = std::max(qx - 1, 0); cx <= std::min(qx + 1, nx - 1); ++cx) {
        const size_t c = static_cast<size_t>(cy) * nx + cx;
        for (int m = start[c]; m < start[c + 1]; ++m)
          if (PointSegmentDistance(q, segs[members[m]].a, segs[members[m]].b) < clearance) return false;
      }
    return true;
  };

  // Row by row: the intervals inside the region are between alternate crossings of the row with the boundary
  // (half-open in y, so a row through a vertex counts it once). Points near a crossing fall to the clearance test,
  // so the crossings' rounding never matters.
  Polygon2 lattice;
  const long j0 = static_cast<long>(std::ceil((box.min().y() - center.y()) / dy));
  const long j1 = static_cast<long>(std::floor((box.max().y() - center.y()) / dy));
  std::vector<double> crossings;
  for (long j = j0; j <= j1; ++j) {
    const double y = center.y() + static_cast<double>(j) * dy;
    const double shift = (j % 2 != 0) ? 0.5 : 0.0;
    crossings.clear();
    for (const Seg& s : segs)
      if ((s.a.y() > y) != (s.b.y() > y))
        crossings.push_back(s.a.x() + (y - s.a.y()) * (s.b.x() - s.a.x()) / (s.b.y() - s.a.y()));
    std::sort(crossings.begin(), crossings.end());
    for (size_t c = 0; c + 1 < crossings.size(); c += 2) {
      const long i0 = static_cast<long>(std::ceil((crossings[c] - center.x()) / h - shift));
      const long i1 = static_cast<long>(std::floor((crossings[c + 1] - center.x()) / h - shift));
      for (long i = i0; i <= i1; ++i) {
        const Point2 q(center.x() + (static_cast<double>(i) + shift) * h, y);
        if (clear_of_boundary(q)) lattice.push_back(q);
      }
    }
  }
  return lattice;
}

}  // namespace

TriangleMesh ExtrudeRegion(const Region2& region, double z0, double z1, double max_edge) {
  BESTPICK_CHECK_ARG(std::isfinite(z0) && std::isfinite(z1) && z0 < z1,
                     "expected finite z0 < z1 [m], got z0 = " + Num(z0) + ", z1 = " + Num(z1));
  BESTPICK_CHECK_ARG(std::isfinite(max_edge) && max_edge >= 0,
                     "max_edge must be finite and >= 0 [m] (0: no subdivision), got " + Num(max_edge));
  std::vector<NamedLoop> named{{&region.outer, "the outer loop"}};
  for (size_t h = 0; h < region.holes.size(); ++h) named.push_back({&region.holes[h], "hole " + std::to_string(h)});
  const std::string problem = FindLoopProblem(named);
  BESTPICK_CHECK_ARG(problem.empty(), problem);
  const std::string nesting = FindNestingProblem(named);
  BESTPICK_CHECK_ARG(nesting.empty(), nesting);

  if (max_edge > 0) {
    double pieces = 0;
    for (const NamedLoop& loop : named)
      for (size_t i = 0; i < loop.points->size(); ++i)
        pieces += std::ceil(((*loop.points)[(i + 1) % loop.points->size()] - (*loop.points)[i]).norm() / max_edge);
    Eigen::AlignedBox2d box;
    for (const Point2& p : region.outer) box.extend(p);
    const double lattice = (box.sizes().x() / max_edge + 2) * (box.sizes().y() / (max_edge * 0.8660254) + 2);
    BESTPICK_CHECK_ARG(pieces + lattice <= kMaxPoints,
                       "max_edge = " + Num(max_edge) + " m would need about " + Num(pieces + lattice) +
                           " points for a region of " + Num(box.sizes().x()) + " × " + Num(box.sizes().y()) +
                           " m (at most " + Num(kMaxPoints) + "): is max_edge in metres?");
  }
  std::vector<Polygon2> loops;
  for (const NamedLoop& loop : named) loops.push_back(SplitEdges(*loop.points, max_edge));
  const Polygon2 lattice = max_edge > 0 ? InteriorLattice(loops, max_edge) : Polygon2{};

  const internal::PlanarTriangulation plane = internal::TriangulateLoops(loops, lattice, "ExtrudeRegion");
  std::vector<internal::TerraceFace> faces;
  for (size_t t = 0; t < plane.triangles.size(); ++t)
    if (plane.innermost_loop[t] == 0) faces.push_back({plane.triangles[t], 0, 1});
  BESTPICK_DEMAND(!faces.empty(), "ExtrudeRegion: a region with area gave no triangles");
  return internal::ExtrudeTerraces(plane.points, faces, {z0, z1});
}

TriangleMesh RevolveProfile(const Polygon2& input, int segments) {
  BESTPICK_CHECK_ARG(
      segments >= 3 && segments <= kMaxSegments,
      "segments = " + std::to_string(segments) + " must be in [3, " + std::to_string(kMaxSegments) + "]");
  const std::string problem = FindLoopProblem({{&input, "the profile"}});
  BESTPICK_CHECK_ARG(problem.empty(), problem);
  for (size_t i = 0; i < input.size(); ++i)
    BESTPICK_CHECK_ARG(input[i].x() >= 0, "the profile's point " + std::to_string(i) + " " + Str(input[i]) +
                                              " has r < 0: the profile must lie in the half-plane r >= 0");
  // Counter-clockwise in (r, h), so that the outward side of every edge is on its right.
  Polygon2 profile = input;
  if (SignedArea(profile) < 0) std::reverse(profile.begin(), profile.end());
  const size_t n = profile.size();
  const auto on_axis = [&](size_t i) { return profile[i % n].x() == 0; };
  for (size_t i = 0; i < n; ++i)
    BESTPICK_CHECK_ARG(!on_axis(i) || on_axis(i + n - 1) || on_axis(i + 1),
                       "the profile's point " + Str(profile[i]) +
                           " is on the axis but neither of its edges runs along it: the solid would pinch to a "
                           "point there (move the point off the axis, or split the profile)");

  // Vertex numbers: a ring of `segments` per off-axis point, one vertex per on-axis point that an off-axis edge
  // uses (an on-axis point between two on-axis edges is in no face).
  std::vector<std::int64_t> first(n, -1);
  std::int64_t num_vertices = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!on_axis(i)) {
      first[i] = num_vertices;
      num_vertices += segments;
    } else if (!on_axis(i + n - 1) || !on_axis(i + 1)) {
      first[i] = num_vertices++;
    }
  }
  BESTPICK_CHECK_ARG(num_vertices < INT32_MAX, "a profile of " + std::to_string(n) + " points with " +
                                                   std::to_string(segments) + " segments gives " +
                                                   std::to_string(num_vertices) + " vertices, more than int32 holds");
  std::vector<Point2> circle(segments);
  for (int k = 0; k < segments; ++k) circle[k] = internal::UnitCirclePoint(k, segments);
  Vertices vertices(num_vertices, 3);
  for (size_t i = 0; i < n; ++i) {
    if (first[i] < 0) continue;
    const double r = profile[i].x(), h = profile[i].y();
    if (on_axis(i)) {
      vertices.row(first[i]) << 0.0, 0.0, h;
      continue;
    }
    for (int k = 0; k < segments; ++k) vertices.row(first[i] + k) << r * circle[k].x(), r * circle[k].y(), h;
  }

  // Edge a → b of the counter-clockwise profile sweeps towards +y at angle 0: (a_k, b_k+1, b_k) and
  // (a_k, a_k+1, b_k+1) then face outwards, to the right of a → b.
  std::vector<std::array<std::int64_t, 3>> triangles;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    if (on_axis(i) && on_axis(j)) continue;
    for (int k = 0; k < segments; ++k) {
      const int k1 = (k + 1) % segments;
      if (on_axis(i)) {
        triangles.push_back({first[i], first[j] + k1, first[j] + k});
      } else if (on_axis(j)) {
        triangles.push_back({first[i] + k, first[i] + k1, first[j]});
      } else {
        triangles.push_back({first[i] + k, first[j] + k1, first[j] + k});
        triangles.push_back({first[i] + k, first[i] + k1, first[j] + k1});
      }
    }
  }
  Faces faces(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t)
    faces.row(static_cast<Eigen::Index>(t)) << static_cast<std::int32_t>(triangles[t][0]),
        static_cast<std::int32_t>(triangles[t][1]), static_cast<std::int32_t>(triangles[t][2]);
  return TriangleMesh(std::move(vertices), std::move(faces));
}

TriangleMesh CombineShells(const std::vector<TriangleMesh>& shells) {
  std::int64_t num_vertices = 0;
  for (const TriangleMesh& shell : shells) num_vertices += shell.num_vertices();
  BESTPICK_CHECK_ARG(num_vertices <= INT32_MAX, std::to_string(shells.size()) + " shells have " +
                                                    std::to_string(num_vertices) +
                                                    " vertices together, more than int32 indices hold");
  return internal::Concatenate(shells);
}

Polygon2 CirclePolygon(const Eigen::Vector2d& center, double radius, int segments) {
  BESTPICK_CHECK_ARG(center.allFinite(), "center " + Str(center) + " must be finite");
  BESTPICK_CHECK_ARG(std::isfinite(radius) && radius > 0, "radius must be finite and > 0 [m], got " + Num(radius));
  BESTPICK_CHECK_ARG(
      segments >= 3 && segments <= kMaxSegments,
      "segments = " + std::to_string(segments) + " must be in [3, " + std::to_string(kMaxSegments) + "]");
  Polygon2 polygon(segments);
  for (int k = 0; k < segments; ++k) polygon[k] = center + radius * internal::UnitCirclePoint(k, segments);
  return polygon;
}

}  // namespace bestpick::mesh
