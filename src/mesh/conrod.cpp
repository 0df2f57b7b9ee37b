// The demo con-rod: outline, bores and I-beam pocket polygonised in 2-D, meshed by a constrained Delaunay
// triangulation (CGAL stays in this file), then extruded level by level into a closed 2.5-D solid.

#include "bestpick/mesh/conrod.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "bestpick/core/error.hpp"

namespace bestpick::mesh {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, K>;  // info: index in insertion order
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, K, CGAL::Constrained_triangulation_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Constraints never cross by construction: a crossing is a bug and should throw rather than insert a point.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxCircleSegments = 1 << 16;

using Point2 = Eigen::Vector2d;
using Polygon = std::vector<Point2>;

// Every coordinate goes through float32 before it is used, so the triangulation, the classification and the
// mesh all see the coordinates that a saved and reloaded mesh has. The volatile is not decoration: GCC 12.2 at -O2
// SLP-vectorises a pair of double → float → double conversions (x and y) and then folds the vector pair away as
// if it were the identity, so that a plain static_cast round trip silently leaves the coordinates unrounded.
double RoundToFloat(double x) {
  volatile float rounded = static_cast<float>(x);
  return static_cast<double>(rounded);
}
Point2 RoundToFloat(const Point2& p) { return {RoundToFloat(p.x()), RoundToFloat(p.y())}; }

std::string Num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);
  return buffer;
}
std::string Named(const char* name, double value) { return std::string(name) + " = " + Num(value); }

// The derived 2-D layout that both the mesh and the wire-frame rest on (all in the xy-plane, upper half; the lower
// half is its mirror image in y = 0).
struct Layout {
  Point2 junction_big;    // where the top shank edge meets the big-end boss: y = shank_half_width_big, x > 0
  Point2 junction_small;  // where it meets the small-end boss: y = shank_half_width_small, x < center_distance
  double pocket_x0 = 0, pocket_x1 = 0;  // the pocket spans big_outer_radius .. center_distance − small_outer_radius
  double pocket_h0 = 0, pocket_h1 = 0;  // its half-heights at x0 and x1 (shank edge inset by flange_width)
};

Layout CheckConrodParams(const ConrodParams& p) {
  const std::array<std::pair<const char*, double>, 10> dimensions = {{
      {"center_distance", p.center_distance},
      {"big_bore_radius", p.big_bore_radius},
      {"big_outer_radius", p.big_outer_radius},
      {"small_bore_radius", p.small_bore_radius},
      {"small_outer_radius", p.small_outer_radius},
      {"thickness", p.thickness},
      {"shank_half_width_big", p.shank_half_width_big},
      {"shank_half_width_small", p.shank_half_width_small},
      {"flange_width", p.flange_width},
      {"web_thickness", p.web_thickness},
  }};
  for (const auto& [name, value] : dimensions)
    BESTPICK_CHECK_ARG(std::isfinite(value) && value > 0,
                       "con-rod: " + Named(name, value) + " must be finite and > 0 [m]");
  BESTPICK_CHECK_ARG(p.circle_segments >= 8 && p.circle_segments <= kMaxCircleSegments,
                     "con-rod: circle_segments = " + std::to_string(p.circle_segments) + " must be in [8, " +
                         std::to_string(kMaxCircleSegments) + "]");

  const double lc = p.center_distance, r1 = p.big_outer_radius, r2 = p.small_outer_radius;
  const double hw1 = p.shank_half_width_big, hw2 = p.shank_half_width_small, fw = p.flange_width;
  BESTPICK_CHECK_ARG(p.big_bore_radius < r1, "con-rod: " + Named("big_bore_radius", p.big_bore_radius) +
                                                 " must be < " + Named("big_outer_radius", r1));
  BESTPICK_CHECK_ARG(p.small_bore_radius < r2, "con-rod: " + Named("small_bore_radius", p.small_bore_radius) +
                                                   " must be < " + Named("small_outer_radius", r2));
  BESTPICK_CHECK_ARG(hw1 < r1, "con-rod: " + Named("shank_half_width_big", hw1) + " must be < " +
                                   Named("big_outer_radius", r1));
  BESTPICK_CHECK_ARG(hw2 < r2, "con-rod: " + Named("shank_half_width_small", hw2) + " must be < " +
                                   Named("small_outer_radius", r2));
  BESTPICK_CHECK_ARG(hw1 > fw, "con-rod: " + Named("shank_half_width_big", hw1) + " must be > " +
                                   Named("flange_width", fw) + " to leave room for the pocket");
  BESTPICK_CHECK_ARG(hw2 > fw, "con-rod: " + Named("shank_half_width_small", hw2) + " must be > " +
                                   Named("flange_width", fw) + " to leave room for the pocket");
  BESTPICK_CHECK_ARG(p.web_thickness < p.thickness, "con-rod: " + Named("web_thickness", p.web_thickness) +
                                                        " must be < " + Named("thickness", p.thickness));
  // The bosses must stay apart by more than the pocket's rim on both ends, or the pocket degenerates to a slot.
  BESTPICK_CHECK_ARG(lc > r1 + r2 + 2 * fw,
                     "con-rod: " + Named("center_distance", lc) + " must exceed big_outer_radius + " +
                         "small_outer_radius + 2·flange_width = " + Num(r1 + r2 + 2 * fw) +
                         " so that the pocket fits between the bosses");

  Layout layout;
  layout.junction_big = {std::sqrt(r1 * r1 - hw1 * hw1), hw1};
  layout.junction_small = {lc - std::sqrt(r2 * r2 - hw2 * hw2), hw2};
  const Point2 d = layout.junction_small - layout.junction_big;  // d.x() > 0: the junctions lie inside x0 .. x1
  // The straight edge must leave the big boss outwards and enter the small one inwards; otherwise it cuts through
  // a boss and the outline crosses itself.
  BESTPICK_CHECK_ARG(d.dot(layout.junction_big) > 0,
                     "con-rod: the shank edge cuts into the big-end boss: " + Named("shank_half_width_big", hw1) +
                         " is too close to " + Named("big_outer_radius", r1) + " for " +
                         Named("shank_half_width_small", hw2));
  BESTPICK_CHECK_ARG(d.dot(layout.junction_small - Point2(lc, 0)) < 0,
                     "con-rod: the shank edge cuts into the small-end boss: " +
                         Named("shank_half_width_small", hw2) + " is too close to " +
                         Named("small_outer_radius", r2) + " for " + Named("shank_half_width_big", hw1));

  layout.pocket_x0 = r1;
  layout.pocket_x1 = lc - r2;
  const double slope = d.y() / d.x(), inset = fw * d.norm() / d.x();  // perpendicular inset → vertical offset
  const auto pocket_half_height = [&](double x) {
    return layout.junction_big.y() + (x - layout.junction_big.x()) * slope - inset;
  };
  layout.pocket_h0 = pocket_half_height(layout.pocket_x0);
  layout.pocket_h1 = pocket_half_height(layout.pocket_x1);
  BESTPICK_CHECK_ARG(layout.pocket_h0 > 0 && layout.pocket_h1 > 0,
                     "con-rod: no room for the pocket: with " + Named("flange_width", fw) +
                         " its half-heights would be " + Num(layout.pocket_h0) + " and " + Num(layout.pocket_h1) +
                         " (shank_half_width_big = " + Num(hw1) + ", shank_half_width_small = " + Num(hw2) + ")");
  return layout;
}

// The point at angle 2π·k/n on the unit circle, exact at the quarter turns and mirror-symmetric in y.
Point2 UnitCirclePoint(long k, int n) {
  k %= n;
  if (k > n / 2) k -= n;
  if (k <= -n / 2) k += n;
  const long a = std::labs(k);
  Point2 q;
  if (4 * a == n) {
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

// Appends the vertices of the grid angles 2πk/n strictly inside the arc (from, to), skipping any closer than half
// a grid step to either end so that no arc edge is shorter than half a step (nor longer than one and a half).
void AppendArcInterior(const Point2& center, double radius, double from, double to, int n, Polygon* out) {
  const double step = 2 * kPi / n;
  const long k0 = static_cast<long>(std::ceil((from + 0.5 * step) / step));
  const long k1 = static_cast<long>(std::floor((to - 0.5 * step) / step));
  for (long k = k0; k <= k1; ++k) out->push_back(center + radius * UnitCirclePoint(k, n));
}

// Appends the points dividing a → b into pieces no longer than `max_length` (without a and b).
void AppendSegmentInterior(const Point2& a, const Point2& b, double max_length, Polygon* out) {
  const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / max_length)));
  for (int i = 1; i < pieces; ++i) out->push_back(a + (b - a) * (static_cast<double>(i) / pieces));
}

Point2 MirrorY(const Point2& p) { return {p.x(), -p.y()}; }

bool InsidePolygon(const Polygon& polygon, const Point2& q) {
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Point2& a = polygon[i];
    const Point2& b = polygon[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside;
}

// Z levels, bottom to top: −thickness/2, −web/2, +web/2, +thickness/2.
enum Level { kBottomFull = 0, kBottomWeb = 1, kTopWeb = 2, kTopFull = 3, kNumLevels = 4 };
// What a 2-D face becomes: nothing (outside or in a bore), the web (in the pocket) or the full thickness.
enum Region { kEmpty = 0, kWeb = 1, kFull = 2 };
int TopLevel(int region) { return region == kFull ? kTopFull : kTopWeb; }
int BottomLevel(int region) { return region == kFull ? kBottomFull : kBottomWeb; }

using Triangle = std::array<int, 3>;  // keys level · num_points + point index

// The same triangle starting at its smallest key, so that sorting gives an order independent of CGAL's.
Triangle Canonical(Triangle t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

}  // namespace

TriangleMesh MakeConrod(const ConrodParams& params) {
  const Layout layout = CheckConrodParams(params);
  const int n = params.circle_segments;
  const double lc = params.center_distance, r1 = params.big_outer_radius, r2 = params.small_outer_radius;
  const Point2 big_center(0, 0), small_center(lc, 0);
  const std::array<double, kNumLevels> z = {
      RoundToFloat(-params.thickness / 2), RoundToFloat(-params.web_thickness / 2),
      RoundToFloat(params.web_thickness / 2), RoundToFloat(params.thickness / 2)};
  BESTPICK_CHECK_ARG(z[kBottomFull] < z[kBottomWeb] && z[kBottomWeb] < 0 && z[kTopWeb] < z[kTopFull],
                     "con-rod: " + Named("web_thickness", params.web_thickness) + " and " +
                         Named("thickness", params.thickness) + " do not give four distinct float32 levels");
  // Straight edges are split to about the flange width (or a big-end arc step) so that no triangle spans the
  // whole shank.
  const double max_edge = std::max(params.flange_width, 2 * kPi * r1 / n);

  // Outline, counter-clockwise: top junction of the big end, around its back, the lower shank edge, around the
  // small end's front, the upper shank edge back.
  const Point2 jb = layout.junction_big, js = layout.junction_small;
  Polygon upper_edge;  // interior points of the upper shank edge, big end → small end
  AppendSegmentInterior(jb, js, max_edge, &upper_edge);
  Polygon outline;
  outline.push_back(jb);
  const double beta_big = std::atan2(jb.y(), jb.x());               // in (0, π/2)
  const double beta_small = std::atan2(js.y(), js.x() - lc);        // in (π/2, π)
  AppendArcInterior(big_center, r1, beta_big, 2 * kPi - beta_big, n, &outline);
  outline.push_back(MirrorY(jb));
  for (const Point2& q : upper_edge) outline.push_back(MirrorY(q));
  outline.push_back(MirrorY(js));
  AppendArcInterior(small_center, r2, -beta_small, beta_small, n, &outline);
  outline.push_back(js);
  for (auto it = upper_edge.rbegin(); it != upper_edge.rend(); ++it) outline.push_back(*it);

  // Bores clockwise, so that the solid is on the left of every boundary edge as for the outline.
  Polygon big_bore, small_bore;
  for (int k = 0; k < n; ++k) {
    big_bore.push_back(big_center + params.big_bore_radius * UnitCirclePoint(-k, n));
    small_bore.push_back(small_center + params.small_bore_radius * UnitCirclePoint(-k, n));
  }

  // Pocket counter-clockwise, its edges split like the shank's.
  const Point2 pa(layout.pocket_x0, -layout.pocket_h0), pb(layout.pocket_x1, -layout.pocket_h1);
  const Point2 pc(layout.pocket_x1, layout.pocket_h1), pd(layout.pocket_x0, layout.pocket_h0);
  Polygon pocket_top;  // interior points of the upper pocket edge, d → c
  AppendSegmentInterior(pd, pc, max_edge, &pocket_top);
  Polygon pocket{pa};
  for (const Point2& q : pocket_top) pocket.push_back(MirrorY(q));
  pocket.push_back(pb);
  AppendSegmentInterior(pb, pc, max_edge, &pocket);
  pocket.push_back(pc);
  for (auto it = pocket_top.rbegin(); it != pocket_top.rend(); ++it) pocket.push_back(*it);
  pocket.push_back(pd);
  AppendSegmentInterior(pd, pa, max_edge, &pocket);
  // A row of free points along the pocket's axis keeps its floor from being spanned by long slivers.
  Polygon pocket_axis;
  AppendSegmentInterior(Point2(layout.pocket_x0, 0), Point2(layout.pocket_x1, 0), max_edge, &pocket_axis);

  for (Polygon* polygon : {&outline, &big_bore, &small_bore, &pocket, &pocket_axis})
    for (Point2& q : *polygon) q = RoundToFloat(q);

  // Triangulate. Vertices are numbered in insertion order (outline, bores, pocket, axis points): that numbering,
  // not CGAL's storage order, decides the output order.
  Cdt cdt;
  int num_points = 0;
  const auto insert_points = [&](const Polygon& polygon) {
    std::vector<Cdt::Vertex_handle> handles;
    Cdt::Face_handle hint;
    for (const Point2& q : polygon) {
      Cdt::Vertex_handle v = cdt.insert(K::Point_2(q.x(), q.y()), hint);
      // Two points equal after rounding: only dimensions near float32 resolution get here.
      BESTPICK_CHECK_ARG(cdt.number_of_vertices() == static_cast<size_t>(num_points) + 1,
                         "con-rod: dimensions too small to mesh in float32 coordinates (two vertices coincide)");
      v->info() = num_points++;
      hint = v->face();
      handles.push_back(v);
    }
    return handles;
  };
  const auto insert_loop = [&](const Polygon& polygon) {
    const std::vector<Cdt::Vertex_handle> handles = insert_points(polygon);
    for (size_t i = 0; i < handles.size(); ++i) cdt.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
  };
  std::vector<Point2> points;  // by vertex info
  for (const Polygon* polygon : {&outline, &big_bore, &small_bore, &pocket, &pocket_axis})
    points.insert(points.end(), polygon->begin(), polygon->end());
  try {
    insert_loop(outline);
    insert_loop(big_bore);
    insert_loop(small_bore);
    insert_loop(pocket);
    insert_points(pocket_axis);
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    BESTPICK_DEMAND(false, "con-rod: boundary polygons intersect although the parameters passed the checks");
  }
  BESTPICK_DEMAND(static_cast<int>(points.size()) == num_points, "con-rod: vertex count mismatch");

  // Classify each face by its centroid: a face never crosses a constraint, so its centroid is strictly inside
  // one region.
  for (Cdt::Face_handle f : cdt.all_face_handles()) f->info() = kEmpty;
  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    const Point2 centroid = (points[f->vertex(0)->info()] + points[f->vertex(1)->info()] +
                             points[f->vertex(2)->info()]) / 3.0;
    if (!InsidePolygon(outline, centroid) || InsidePolygon(big_bore, centroid) ||
        InsidePolygon(small_bore, centroid))
      f->info() = kEmpty;
    else
      f->info() = InsidePolygon(pocket, centroid) ? kWeb : kFull;
  }

  // Caps (counter-clockwise faces seen from +z on top, reversed below) and walls: wherever a face is higher than
  // its neighbour, the step between them, facing the neighbour.
  const auto key = [num_points](int level, int point) { return level * num_points + point; };
  std::vector<Triangle> tops, bottoms, walls;
  const auto add_wall = [&](int u, int v, int lo, int hi) {  // edge u → v with the solid on its left
    walls.push_back(Canonical({key(lo, u), key(lo, v), key(hi, v)}));
    walls.push_back(Canonical({key(lo, u), key(hi, v), key(hi, u)}));
  };
  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    const int region = f->info();
    if (region == kEmpty) continue;
    const int a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
    tops.push_back(Canonical({key(TopLevel(region), a), key(TopLevel(region), b), key(TopLevel(region), c)}));
    bottoms.push_back(
        Canonical({key(BottomLevel(region), a), key(BottomLevel(region), c), key(BottomLevel(region), b)}));
    for (int i = 0; i < 3; ++i) {
      const Cdt::Face_handle g = f->neighbor(i);
      const int other = cdt.is_infinite(g) ? kEmpty : g->info();
      if (other >= region) continue;
      // The edge opposite vertex i runs counter-clockwise around f: f is on its left.
      const int u = f->vertex(Cdt::ccw(i))->info(), v = f->vertex(Cdt::cw(i))->info();
      if (other == kEmpty) {
        add_wall(u, v, BottomLevel(region), TopLevel(region));
      } else {
        add_wall(u, v, TopLevel(other), TopLevel(region));
        add_wall(u, v, BottomLevel(region), BottomLevel(other));
      }
    }
  }
  for (std::vector<Triangle>* group : {&tops, &bottoms, &walls}) std::sort(group->begin(), group->end());

  // Number the used (level, point) pairs in key order: bottom level first, points in insertion order.
  std::vector<int> index(static_cast<size_t>(kNumLevels) * num_points, -1);
  for (const std::vector<Triangle>* group : {&tops, &bottoms, &walls})
    for (const Triangle& t : *group)
      for (int k : t) index[k] = 0;
  const auto num_vertices = std::count(index.begin(), index.end(), 0);
  Vertices vertices(num_vertices, 3);
  int next = 0;
  for (size_t k = 0; k < index.size(); ++k) {
    if (index[k] < 0) continue;
    const int level = static_cast<int>(k) / num_points, point = static_cast<int>(k) % num_points;
    vertices.row(next) << points[point].x(), points[point].y(), z[level];
    index[k] = next++;
  }

  Faces faces(tops.size() + bottoms.size() + walls.size(), 3);
  int row = 0;
  for (const std::vector<Triangle>* group : {&tops, &bottoms, &walls})
    for (const Triangle& t : *group) faces.row(row++) << index[t[0]], index[t[1]], index[t[2]];
  return TriangleMesh(std::move(vertices), std::move(faces));
}

Wireframe ConrodWireframe(const ConrodParams& params) {
  CheckConrodParams(params);
  const double lc = params.center_distance;
  const double r_big = 0.5 * (params.big_bore_radius + params.big_outer_radius);
  const double r_small = 0.5 * (params.small_bore_radius + params.small_outer_radius);
  const auto on_circle = [](double cx, double r, double degrees) {
    const double theta = degrees * kPi / 180;
    return Eigen::Vector3d(cx + r * std::cos(theta), r * std::sin(theta), 0);
  };
  std::vector<Segment> segments;
  segments.push_back({Eigen::Vector3d(r_big, 0, 0), Eigen::Vector3d(lc - r_small, 0, 0)});  // shank axis
  for (double from : {45.0, 135.0, 225.0})  // big-end ring, around the back
    segments.push_back({on_circle(0, r_big, from), on_circle(0, r_big, from + 90)});
  segments.push_back({on_circle(lc, r_small, 60), on_circle(lc, r_small, -60)});  // across the small-end tip
  return Wireframe(std::move(segments));
}

}  // namespace bestpick::mesh
