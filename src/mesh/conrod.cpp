// The demo con-rod. Sharp style: outline, bores and I-beam pocket polygonised in 2-D, meshed by a constrained
// Delaunay triangulation and extruded level by level into a closed 2.5-D solid (both by planar_extrusion.cpp).
// Filleted style: every boundary (outline, bores, pockets) is a smooth closed curve sampled with its normals, and its
// wall a structured strip of offset copies of that curve, one per point of a profile in the (offset, z) plane (the
// fillets' arcs and the drafted straight walls); the flat faces between the strips' first and last rows are
// constrained Delaunay triangulations of those rows.

#include "bestpick/mesh/conrod.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "bestpick/core/error.hpp"
#include "core/constants_internal.hpp"
#include "mesh/planar_extrusion_internal.hpp"

namespace bestpick::mesh {
namespace {

using internal::AppendSegmentInterior;
using internal::UnitCirclePoint;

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
  BESTPICK_CHECK_ARG(p.big_bore_radius < r1, "con-rod: " + Named("big_bore_radius", p.big_bore_radius) + " must be < " +
                                                 Named("big_outer_radius", r1));
  BESTPICK_CHECK_ARG(p.small_bore_radius < r2, "con-rod: " + Named("small_bore_radius", p.small_bore_radius) +
                                                   " must be < " + Named("small_outer_radius", r2));
  BESTPICK_CHECK_ARG(hw1 < r1,
                     "con-rod: " + Named("shank_half_width_big", hw1) + " must be < " + Named("big_outer_radius", r1));
  BESTPICK_CHECK_ARG(
      hw2 < r2, "con-rod: " + Named("shank_half_width_small", hw2) + " must be < " + Named("small_outer_radius", r2));
  BESTPICK_CHECK_ARG(hw1 > fw, "con-rod: " + Named("shank_half_width_big", hw1) + " must be > " +
                                   Named("flange_width", fw) + " to leave room for the pocket");
  BESTPICK_CHECK_ARG(hw2 > fw, "con-rod: " + Named("shank_half_width_small", hw2) + " must be > " +
                                   Named("flange_width", fw) + " to leave room for the pocket");
  BESTPICK_CHECK_ARG(p.web_thickness < p.thickness, "con-rod: " + Named("web_thickness", p.web_thickness) +
                                                        " must be < " + Named("thickness", p.thickness));
  // The bosses must stay apart by more than the pocket's rim on both ends, or the pocket degenerates to a slot.
  BESTPICK_CHECK_ARG(lc > r1 + r2 + 2 * fw, "con-rod: " + Named("center_distance", lc) +
                                                " must exceed big_outer_radius + " +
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
                     "con-rod: the shank edge cuts into the small-end boss: " + Named("shank_half_width_small", hw2) +
                         " is too close to " + Named("small_outer_radius", r2) + " for " +
                         Named("shank_half_width_big", hw1));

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

// ---------------------------------------------------------------------------------------------------------------
// Filleted style

// A point of a boundary curve at the parting plane (or, for a pocket, at the top face) with its unit normal, which
// points from the material into the void.
struct CurvePoint {
  Point2 p, n;
};
using Curve = std::vector<CurvePoint>;

// A row of a wall: the curve offset by u into the material (along −n) at height z.
struct ProfilePoint {
  double u = 0, z = 0;
};
using Profile = std::vector<ProfilePoint>;

int Pieces(double length, double step, int at_least) {
  return std::max(at_least, static_cast<int>(std::ceil(length / step - 1e-9)));
}

Point2 Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }
Point2 Left(const Point2& t) { return {-t.y(), t.x()}; }

// The sweep from angle a0 to a1 counter-clockwise (> 0) or clockwise (< 0), in (0, 2π) or (−2π, 0).
double Sweep(double a0, double a1, bool counter_clockwise) {
  double d = a1 - a0;
  if (counter_clockwise) {
    while (d <= 0) d += 2 * kPi;
    while (d > 2 * kPi) d -= 2 * kPi;
  } else {
    while (d >= 0) d -= 2 * kPi;
    while (d < -2 * kPi) d += 2 * kPi;
  }
  return d;
}

// Appends the arc about `center` from angle a0 over `sweep` radians, without its end point. A convex arc has the
// material inside the circle (normal outwards), a concave one outside (normal towards the centre).
void AppendArc(const Point2& center, double radius, double a0, double sweep, double step, int at_least, bool convex,
               Curve* out) {
  const int pieces = Pieces(std::abs(sweep) * radius, step, at_least);
  for (int i = 0; i < pieces; ++i) {
    const Point2 d = Direction(a0 + sweep * i / pieces);
    out->push_back({center + radius * d, convex ? d : Point2(-d)});
  }
}

// The same, the arc split at every quarter turn it passes, so that its extremes in x and y are vertices.
void AppendArcByQuarters(const Point2& center, double radius, double a0, double sweep, double step, int at_least,
                         bool convex, Curve* out) {
  const double quarter = 0.5 * kPi, a1 = a0 + sweep;
  std::vector<double> cuts = {a0};
  if (sweep > 0) {
    for (double a = std::floor(a0 / quarter + 1) * quarter; a < a1 - 1e-12; a += quarter)
      if (a > a0 + 1e-12) cuts.push_back(a);
  } else {
    for (double a = std::ceil(a0 / quarter - 1) * quarter; a > a1 + 1e-12; a -= quarter)
      if (a < a0 - 1e-12) cuts.push_back(a);
  }
  cuts.push_back(a1);
  for (size_t i = 0; i + 1 < cuts.size(); ++i)
    AppendArc(center, radius, cuts[i], cuts[i + 1] - cuts[i], step, at_least, convex, out);
}

// Appends the segment a → b with normal n, without b.
void AppendLine(const Point2& a, const Point2& b, const Point2& n, double step, Curve* out) {
  const int pieces = Pieces((b - a).norm(), step, 1);
  for (int i = 0; i < pieces; ++i) out->push_back({a + (b - a) * (static_cast<double>(i) / pieces), n});
}

// The closed curve of an upper half (from a point on y = 0 over y > 0 to another point on y = 0, counter-clockwise
// about the region it bounds, both end points included) and its mirror image in y = 0.
Curve MirrorClosed(const Curve& upper) {
  Curve loop = upper;
  for (size_t i = upper.size() - 2; i >= 1; --i) loop.push_back({MirrorY(upper[i].p), MirrorY(upper[i].n)});
  return loop;
}

// The profile of a drafted side rounded into a flat face, from the face (z = h) down to the parting plane (z = 0,
// u = 0), then mirrored down to z = −h: an arc of `radius` tangent to the face and to the side, whose offset into the
// material grows as |z| tan(draft) away from z = 0.
Profile EdgeProfile(double h, double radius, double draft, int fillet_segments, double step) {
  const double zc = h - radius, uc = zc * std::tan(draft) + radius / std::cos(draft);
  Profile upper;
  for (int j = 0; j <= fillet_segments; ++j) {
    const double beta = (0.5 * kPi - draft) * j / fillet_segments;
    upper.push_back({uc - radius * std::sin(beta), zc + radius * std::cos(beta)});
  }
  const ProfilePoint t = upper.back();  // the tangent point on the side
  const int pieces = Pieces(t.z / std::cos(draft), step, 1);
  for (int i = 1; i <= pieces; ++i) {
    const double f = 1.0 - static_cast<double>(i) / pieces;
    upper.push_back({t.u * f, t.z * f});
  }
  Profile full = upper;
  for (size_t k = upper.size() - 1; k-- > 0;) full.push_back({upper[k].u, -upper[k].z});
  return full;
}

// The profile of a pocket's wall on the upper face, from the flange top (z = h) down to the web (z = w): the rim's
// convex arc, the drafted wall (the pocket narrows downwards), the floor's concave arc. u = 0 is where the sharp,
// drafted wall would meet the top face; u < 0 is inside the pocket.
Profile PocketProfile(double h, double w, double rim, double floor, double draft, int fillet_segments, double step) {
  const double ta = std::tan(draft), ca = std::cos(draft), sa = std::sin(draft);
  const double zc1 = h - rim, uc1 = -rim * ta + rim / ca;
  const double zc2 = w + floor, uc2 = -(h - zc2) * ta - floor / ca;
  Profile out;
  for (int j = 0; j <= fillet_segments; ++j) {
    const double beta = (0.5 * kPi - draft) * j / fillet_segments;
    out.push_back({uc1 - rim * std::sin(beta), zc1 + rim * std::cos(beta)});
  }
  const ProfilePoint a = out.back(), b{uc2 + floor * ca, zc2 - floor * sa};
  const int pieces = Pieces(std::hypot(b.u - a.u, b.z - a.z), step, 1);
  for (int i = 1; i < pieces; ++i) {
    const double f = static_cast<double>(i) / pieces;
    out.push_back({a.u + (b.u - a.u) * f, a.z + (b.z - a.z) * f});
  }
  for (int j = 0; j <= fillet_segments; ++j) {
    const double gamma = (0.5 * kPi - draft) * (1.0 - static_cast<double>(j) / fillet_segments);
    out.push_back({uc2 + floor * std::sin(gamma), zc2 - floor * std::cos(gamma)});
  }
  return out;
}

void CheckFilleted(const ConrodParams& p) {
  const std::array<std::pair<const char*, double>, 8> lengths = {{
      {"edge_radius", p.edge_radius},
      {"bore_edge_radius", p.bore_edge_radius},
      {"blend_radius", p.blend_radius},
      {"pocket_corner_radius", p.pocket_corner_radius},
      {"pocket_rim_radius", p.pocket_rim_radius},
      {"pocket_floor_radius", p.pocket_floor_radius},
      {"mesh_step", p.mesh_step},
      {"draft_angle", p.draft_angle},
  }};
  for (const auto& [name, value] : lengths)
    BESTPICK_CHECK_ARG(std::isfinite(value), "con-rod: " + Named(name, value) + " must be finite");
  for (int i = 0; i < 6; ++i)
    BESTPICK_CHECK_ARG(lengths[i].second > 0,
                       "con-rod: " + Named(lengths[i].first, lengths[i].second) + " must be > 0 [m]");
  BESTPICK_CHECK_ARG(p.draft_angle >= 0 && p.draft_angle <= 15 * kPi / 180,
                     "con-rod: " + Named("draft_angle", p.draft_angle) + " must be in [0, 15°] = [0, " +
                         Num(15 * kPi / 180) + "] rad");
  BESTPICK_CHECK_ARG(p.mesh_step >= 1e-4 && p.mesh_step <= 5e-3,
                     "con-rod: " + Named("mesh_step", p.mesh_step) + " must be in [0.0001, 0.005] m");
  BESTPICK_CHECK_ARG(p.fillet_segments >= 2 && p.fillet_segments <= 64,
                     "con-rod: fillet_segments = " + std::to_string(p.fillet_segments) + " must be in [2, 64]");
}

// The outline at the parting plane, counter-clockwise: each boss's circle, the straight shank edges, and between
// them concave arcs of blend_radius tangent to both.
Curve FilletedOutline(const ConrodParams& p, const Layout& layout) {
  const double lc = p.center_distance, r1 = p.big_outer_radius, r2 = p.small_outer_radius, rb = p.blend_radius;
  const Point2 o1(0, 0), o2(lc, 0), p0 = layout.junction_big;
  const Point2 t = (layout.junction_small - layout.junction_big).normalized(), m = Left(t);  // m: outwards (+y)
  // The blend's centre lies rb outside the edge and r + rb from the boss's centre: p0 + s t + rb m.
  const auto blend = [&](const Point2& o, double r, bool larger, const char* boss) {
    const Point2 d = p0 + rb * m - o;
    const double b = d.dot(t), disc = b * b - d.squaredNorm() + (r + rb) * (r + rb);
    BESTPICK_CHECK_ARG(disc > 0, std::string("con-rod: no blend of the shank into the ") + boss + " boss with " +
                                     Named("blend_radius", rb));
    return -b + (larger ? 1 : -1) * std::sqrt(disc);
  };
  const double s_big = blend(o1, r1, true, "big-end"), s_small = blend(o2, r2, false, "small-end");
  const Point2 c_big = p0 + s_big * t + rb * m, c_small = p0 + s_small * t + rb * m;
  const Point2 line_big = p0 + s_big * t, line_small = p0 + s_small * t;
  const Point2 circle_big = r1 * (c_big - o1).normalized(), circle_small = o2 + r2 * (c_small - o2).normalized();
  BESTPICK_CHECK_ARG(s_big > 0 && s_small > s_big + p.mesh_step && circle_big.y() > 0 && circle_small.y() > 0,
                     "con-rod: " + Named("blend_radius", rb) + " leaves no straight shank edge between the blends");
  const auto angle = [](const Point2& v) { return std::atan2(v.y(), v.x()); };
  const double step = p.mesh_step;
  Curve upper;  // from the small end's tip (lc + r2, 0) over the top to the big end's back (−r1, 0)
  const double a_small = angle(circle_small - o2);
  AppendArcByQuarters(o2, r2, 0, a_small, step, 2, true, &upper);
  const double b0 = angle(circle_small - c_small), b1 = angle(line_small - c_small);
  AppendArc(c_small, rb, b0, Sweep(b0, b1, false), step, 4, false, &upper);
  AppendLine(line_small, line_big, m, step, &upper);
  const double d0 = angle(line_big - c_big), d1 = angle(circle_big - c_big);
  AppendArc(c_big, rb, d0, Sweep(d0, d1, false), step, 4, false, &upper);
  const double a_big = angle(circle_big);
  AppendArcByQuarters(o1, r1, a_big, kPi - a_big, step, 2, true, &upper);
  upper.push_back({Point2(-r1, 0), Point2(-1, 0)});
  return MirrorClosed(upper);
}

// A bore, clockwise (the material on the left), normals towards its centre; a multiple of 4 points.
Curve FilletedBore(const Point2& center, double radius, double step) {
  const int quarter = std::max(2, static_cast<int>(std::ceil(0.5 * kPi * radius / step - 1e-9)));
  Curve out;
  for (int k = 0; k < 4 * quarter; ++k) {
    const Point2 d = UnitCirclePoint(-k, 4 * quarter);
    out.push_back({center + radius * d, -d});
  }
  return out;
}

// The pocket's outline at the top face (the sharp style's pocket, its corners rounded), clockwise seen from +z (so
// that its wall faces into the pocket), normals into the pocket.
Curve FilletedPocket(const ConrodParams& p, const Layout& layout) {
  const double x0 = layout.pocket_x0, x1 = layout.pocket_x1, h0 = layout.pocket_h0, h1 = layout.pocket_h1;
  const double rc = p.pocket_corner_radius, step = p.mesh_step;
  const Point2 c(x1, h1), d(x0, h0);
  const Point2 up(0, 1), top = (d - c).normalized(), down(0, -1);
  // A corner's arc centre lies rc inside both of its edges (inward normal = left of a counter-clockwise edge).
  const auto corner = [&](const Point2& v, const Point2& t_in, const Point2& t_out) {
    Eigen::Matrix2d a;
    a.row(0) = Left(t_in).transpose();
    a.row(1) = Left(t_out).transpose();
    const Point2 q = v + a.inverse() * Point2(rc, rc);
    return std::array<Point2, 3>{q, q - rc * Left(t_in), q - rc * Left(t_out)};
  };
  const auto [qc, c_in, c_out] = corner(c, up, top);
  const auto [qd, d_in, d_out] = corner(d, top, down);
  BESTPICK_CHECK_ARG(c_in.y() > p.mesh_step && d_out.y() > p.mesh_step && (d_in - c_out).dot(top) > p.mesh_step,
                     "con-rod: " + Named("pocket_corner_radius", rc) + " does not fit the pocket (half-heights " +
                         Num(h0) + " and " + Num(h1) + ")");
  const auto angle = [](const Point2& v) { return std::atan2(v.y(), v.x()); };
  const auto right = [](const Point2& t) { return Point2(t.y(), -t.x()); };
  Curve upper;  // counter-clockwise, outward normals, from (x1, 0) to (x0, 0)
  AppendLine(Point2(x1, 0), c_in, right(up), step, &upper);
  AppendArc(qc, rc, angle(c_in - qc), Sweep(angle(c_in - qc), angle(c_out - qc), true), step, 4, true, &upper);
  AppendLine(c_out, d_in, right(top), step, &upper);
  AppendArc(qd, rc, angle(d_in - qd), Sweep(angle(d_in - qd), angle(d_out - qd), true), step, 4, true, &upper);
  AppendLine(d_out, Point2(x0, 0), right(down), step, &upper);
  upper.push_back({Point2(x0, 0), right(down)});
  const Curve ccw = MirrorClosed(upper);
  Curve out;
  for (auto it = ccw.rbegin(); it != ccw.rend(); ++it) out.push_back({it->p, -it->n});
  return out;
}

// A wall: `curve` offset along the rows of `profile` (z times z_sign), vertices row by row.
struct Strip {
  const Curve* curve = nullptr;
  Profile profile;
  double z_sign = 1;
  int base = 0;  // index of its first vertex
  int rows() const { return static_cast<int>(profile.size()); }
  int size() const { return static_cast<int>(curve->size()); }
  int vertex(int row, int i) const { return base + row * size() + (i % size()); }
};

TriangleMesh MakeFilletedConrod(const ConrodParams& p, const Layout& layout) {
  CheckFilleted(p);
  const double h = 0.5 * p.thickness, w = 0.5 * p.web_thickness, step = p.mesh_step;
  const int segments = p.fillet_segments;
  BESTPICK_CHECK_ARG(p.edge_radius * (1 + std::sin(p.draft_angle)) < h - step && p.bore_edge_radius < h - step,
                     "con-rod: " + Named("edge_radius", p.edge_radius) + " and " +
                         Named("bore_edge_radius", p.bore_edge_radius) + " must leave a straight side below " +
                         Named("thickness", p.thickness) + " / 2");
  const Profile outer_profile = EdgeProfile(h, p.edge_radius, p.draft_angle, segments, step);
  const Profile bore_profile = EdgeProfile(h, p.bore_edge_radius, 0.0, segments, step);
  const Profile pocket_profile =
      PocketProfile(h, w, p.pocket_rim_radius, p.pocket_floor_radius, p.draft_angle, segments, step);
  BESTPICK_CHECK_ARG(pocket_profile[segments].z > pocket_profile[pocket_profile.size() - 1 - segments].z,
                     "con-rod: the pocket (depth " + Num(h - w) + ") is too shallow for " +
                         Named("pocket_rim_radius", p.pocket_rim_radius) + " and " +
                         Named("pocket_floor_radius", p.pocket_floor_radius));
  // The flat tops left between the strips' first rows: on the flanges, around both rings, at the pockets' ends.
  const double u_outer = outer_profile.front().u, u_bore = bore_profile.front().u, u_rim = pocket_profile.front().u;
  const double u_floor = -pocket_profile.back().u;
  const double min_flat = 0.2e-3;
  const std::array<std::pair<const char*, double>, 5> flats = {{
      {"on the flanges", p.flange_width - u_outer - u_rim},
      {"around the big end", p.big_outer_radius - u_outer - p.big_bore_radius - u_bore},
      {"around the small end", p.small_outer_radius - u_outer - p.small_bore_radius - u_bore},
      {"between the pocket and the big bore", layout.pocket_x0 - p.big_bore_radius - u_bore - u_rim},
      {"between the pocket and the small bore",
       p.center_distance - p.small_bore_radius - layout.pocket_x1 - u_bore - u_rim},
  }};
  for (const auto& [where, width] : flats)
    BESTPICK_CHECK_ARG(width > min_flat, std::string("con-rod: the fillets leave no flat top ") + where + " (" +
                                             Num(width) + " m wide; edge_radius = " + Num(p.edge_radius) +
                                             ", pocket_rim_radius = " + Num(p.pocket_rim_radius) +
                                             ", bore_edge_radius = " + Num(p.bore_edge_radius) + ")");
  BESTPICK_CHECK_ARG(
      u_floor < p.pocket_corner_radius && u_floor < std::min(layout.pocket_h0, layout.pocket_h1) - min_flat,
      "con-rod: the pockets' floors vanish: the drafted, filleted walls move them in by " + Num(u_floor) + " m (" +
          Named("pocket_corner_radius", p.pocket_corner_radius) + ")");

  const Curve outline = FilletedOutline(p, layout);
  const Curve big_bore = FilletedBore(Point2(0, 0), p.big_bore_radius, step);
  const Curve small_bore = FilletedBore(Point2(p.center_distance, 0), p.small_bore_radius, step);
  const Curve pocket = FilletedPocket(p, layout);

  // Strips: the outline, the two bores (top to bottom), the upper pocket (down to its floor), the lower pocket
  // (its mirror image, up to its floor).
  std::vector<Strip> strips = {{&outline, outer_profile, 1},
                               {&big_bore, bore_profile, 1},
                               {&small_bore, bore_profile, 1},
                               {&pocket, pocket_profile, 1},
                               {&pocket, pocket_profile, -1}};
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<Point2>> rows_2d;  // per strip, the rounded 2-D points of its first row
  for (Strip& s : strips) {
    s.base = static_cast<int>(vertices.size());
    for (int k = 0; k < s.rows(); ++k) {
      const double z = RoundToFloat(s.z_sign * s.profile[k].z);
      for (const CurvePoint& c : *s.curve) {
        const Point2 q = RoundToFloat(Point2(c.p - s.profile[k].u * c.n));
        vertices.emplace_back(q.x(), q.y(), z);
      }
    }
  }
  const auto row_2d = [&](const Strip& s, int row) {
    std::vector<Point2> out;
    for (int i = 0; i < s.size(); ++i) out.push_back(vertices[s.vertex(row, i)].head<2>());
    return out;
  };

  std::vector<std::array<int, 3>> faces;
  // Walls: rows run downwards (z decreasing) for the first four strips, upwards for the lower pocket; with the
  // material on the left of each curve, (row k, i) → (k + 1, i) → (k + 1, i + 1) faces into the void.
  for (const Strip& s : strips) {
    const bool flip = s.z_sign < 0;
    for (int k = 0; k + 1 < s.rows(); ++k)
      for (int i = 0; i < s.size(); ++i) {
        const int a = s.vertex(k, i), b = s.vertex(k + 1, i), c = s.vertex(k + 1, i + 1), d = s.vertex(k, i + 1);
        if (!flip) {
          faces.push_back({a, b, c});
          faces.push_back({a, c, d});
        } else {
          faces.push_back({a, c, b});
          faces.push_back({a, d, c});
        }
      }
  }
  // The flat faces. Top: inside the outline's first row, outside the bores' and the upper pocket's; the bottom is
  // its mirror image (the same 2-D rows: the profiles are symmetric in z).
  const auto cap = [&](const std::vector<std::pair<const Strip*, int>>& loops_rows,
                       const std::vector<std::pair<const Strip*, int>>& mirror_rows, const char* what) {
    std::vector<std::vector<Point2>> loops;
    for (const auto& [strip, row] : loops_rows) loops.push_back(row_2d(*strip, row));
    const internal::PlanarTriangulation plane = internal::TriangulateLoops(loops, {}, what);
    std::vector<int> index_top, index_bottom;
    for (size_t l = 0; l < loops_rows.size(); ++l)
      for (int i = 0; i < loops_rows[l].first->size(); ++i) {
        index_top.push_back(loops_rows[l].first->vertex(loops_rows[l].second, i));
        index_bottom.push_back(mirror_rows[l].first->vertex(mirror_rows[l].second, i));
      }
    BESTPICK_DEMAND(plane.points.size() == index_top.size(), "con-rod: the triangulation added points");
    for (size_t t = 0; t < plane.triangles.size(); ++t) {
      if (plane.innermost_loop[t] != 0) continue;
      const auto& tri = plane.triangles[t];
      faces.push_back({index_top[tri[0]], index_top[tri[1]], index_top[tri[2]]});
      faces.push_back({index_bottom[tri[0]], index_bottom[tri[2]], index_bottom[tri[1]]});
    }
  };
  const Strip &outer = strips[0], &bore1 = strips[1], &bore2 = strips[2], &pocket_up = strips[3],
              &pocket_down = strips[4];
  const int last = outer.rows() - 1, bore_last = bore1.rows() - 1, floor = pocket_up.rows() - 1;
  cap({{&outer, 0}, {&bore1, 0}, {&bore2, 0}, {&pocket_up, 0}},
      {{&outer, last}, {&bore1, bore_last}, {&bore2, bore_last}, {&pocket_down, 0}}, "con-rod faces");
  cap({{&pocket_up, floor}}, {{&pocket_down, floor}}, "con-rod pocket floors");

  Vertices v(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) v.row(static_cast<Eigen::Index>(i)) = vertices[i].transpose();
  Faces f(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    f.row(static_cast<Eigen::Index>(i)) << faces[i][0], faces[i][1], faces[i][2];
  return TriangleMesh(std::move(v), std::move(f));
}

}  // namespace

TriangleMesh MakeConrod(const ConrodParams& params) {
  const Layout layout = CheckConrodParams(params);
  if (params.style == ConrodStyle::kFilleted) return MakeFilletedConrod(params, layout);
  const int n = params.circle_segments;
  const double lc = params.center_distance, r1 = params.big_outer_radius, r2 = params.small_outer_radius;
  const Point2 big_center(0, 0), small_center(lc, 0);
  const std::array<double, kNumLevels> z = {RoundToFloat(-params.thickness / 2),
                                            RoundToFloat(-params.web_thickness / 2),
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
  const double beta_big = std::atan2(jb.y(), jb.x());         // in (0, π/2)
  const double beta_small = std::atan2(js.y(), js.x() - lc);  // in (π/2, π)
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
  if (params.style == ConrodStyle::kFilleted)  // the whole rod axis, through both bore centres
    segments.push_back(
        {Eigen::Vector3d(-params.big_bore_radius, 0, 0), Eigen::Vector3d(lc + params.small_bore_radius, 0, 0)});
  else
    segments.push_back({Eigen::Vector3d(r_big, 0, 0), Eigen::Vector3d(lc - r_small, 0, 0)});  // shank axis
  for (double from : {45.0, 135.0, 225.0})  // big-end ring, around the back
    segments.push_back({on_circle(0, r_big, from), on_circle(0, r_big, from + 90)});
  segments.push_back({on_circle(lc, r_small, 60), on_circle(lc, r_small, -60)});  // across the small-end tip
  return Wireframe(std::move(segments));
}

}  // namespace bestpick::mesh
