// The demo con-rod: outline, bores and I-beam pocket polygonised in 2-D, meshed by a constrained Delaunay
// triangulation and extruded level by level into a closed 2.5-D solid (both by planar_extrusion.cpp).

#include "bestpick/mesh/conrod.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "bestpick/core/error.hpp"
#include "mesh/planar_extrusion_internal.hpp"

namespace bestpick::mesh {
namespace {

using internal::AppendSegmentInterior;
using internal::UnitCirclePoint;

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

// Appends the vertices of the grid angles 2πk/n strictly inside the arc (from, to), skipping any closer than half
// a grid step to either end so that no arc edge is shorter than half a step (nor longer than one and a half).
void AppendArcInterior(const Point2& center, double radius, double from, double to, int n, Polygon* out) {
  const double step = 2 * kPi / n;
  const long k0 = static_cast<long>(std::ceil((from + 0.5 * step) / step));
  const long k1 = static_cast<long>(std::floor((to - 0.5 * step) / step));
  for (long k = k0; k <= k1; ++k) out->push_back(center + radius * UnitCirclePoint(k, n));
}

Point2 MirrorY(const Point2& p) { return {p.x(), -p.y()}; }

// Z levels, bottom to top: −thickness/2, −web/2, +web/2, +thickness/2.
enum Level { kBottomFull = 0, kBottomWeb = 1, kTopWeb = 2, kTopFull = 3, kNumLevels = 4 };
// What a 2-D face becomes: nothing (outside or in a bore), the web (in the pocket) or the full thickness.
enum Region { kEmpty = 0, kWeb = 1, kFull = 2 };
int TopLevel(int region) { return region == kFull ? kTopFull : kTopWeb; }
int BottomLevel(int region) { return region == kFull ? kBottomFull : kBottomWeb; }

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
  // not CGAL's storage order, decides the output order. The loops nest without touching, so a face's innermost
  // loop says what it becomes: the outline's inside is full, a bore's empty, the pocket's web.
  // TODO: CheckConrodParams does not check that the coarse outline's chords at the shank junctions clear the bores
  // (a bore almost as wide as its boss, few circle segments); TriangulateLoops reports that crossing instead.
  const std::vector<Polygon> loops = {outline, big_bore, small_bore, pocket};
  const std::array<Region, 4> inside = {kFull, kEmpty, kEmpty, kWeb};
  const internal::PlanarTriangulation plane = internal::TriangulateLoops(loops, pocket_axis, "con-rod");
  std::vector<internal::TerraceFace> faces;
  for (size_t t = 0; t < plane.triangles.size(); ++t) {
    const int loop = plane.innermost_loop[t];
    const Region region = loop < 0 ? kEmpty : inside[loop];
    if (region != kEmpty) faces.push_back({plane.triangles[t], BottomLevel(region), TopLevel(region)});
  }
  return internal::ExtrudeTerraces(plane.points, faces, std::vector<double>(z.begin(), z.end()));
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
