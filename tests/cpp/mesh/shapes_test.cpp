#include "bestpick/mesh/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/example_parts.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/shells.hpp"
#include "bestpick/mesh/topology.hpp"
#include "mesh/zoo.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::MakeBox;

constexpr double kPi = 3.14159265358979323846;
constexpr double mm = 1e-3;

// The area of the regular n-gon inscribed in a circle of radius r (what CirclePolygon() gives).
double PolygonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2 * kPi / n); }

double Volume(const TriangleMesh& m) { return ComputeMassProperties(m).volume; }

void ExpectSolid(const TriangleMesh& m) {
  const TopologyReport report = AnalyzeTopology(m);
  EXPECT_TRUE(report.is_solid()) << report.Summary();
}

void ExpectBitIdentical(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  EXPECT_EQ(std::memcmp(a.vertices().data(), b.vertices().data(), sizeof(double) * a.vertices().size()), 0);
  EXPECT_EQ(std::memcmp(a.faces().data(), b.faces().data(), sizeof(std::int32_t) * a.faces().size()), 0);
}

double LongestEdge(const TriangleMesh& m) {
  double longest = 0;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) longest = std::max(longest, (m.corner(f, c) - m.corner(f, (c + 1) % 3)).norm());
  return longest;
}

// Longest edge over shortest altitude: 2/√3 ≈ 1.15 for an equilateral triangle, large for a needle.
// Over the faces facing ±z only when caps_only (walls are as tall as the part is thick).
double WorstAspect(const TriangleMesh& m, bool caps_only = false) {
  double worst = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    if (caps_only && std::fabs(m.face_normal(f).z()) < 0.5) continue;
    double longest = 0;
    for (int c = 0; c < 3; ++c) longest = std::max(longest, (m.corner(f, c) - m.corner(f, (c + 1) % 3)).norm());
    worst = std::max(worst, longest * longest / (2 * m.face_area(f)));
  }
  return worst;
}

Region2 Rectangle(double x0, double y0, double x1, double y1) {
  Region2 r;
  r.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return r;
}

// ---------------------------------------------------------------------------------------------------------------
// ExtrudeRegion

TEST(ExtrudeRegionTest, BoxIsExact) {
  const TriangleMesh box = ExtrudeRegion(Rectangle(0, 0, 0.2, 0.1), 0, 0.05);
  ExpectSolid(box);
  EXPECT_EQ(box.num_vertices(), 8);
  EXPECT_EQ(box.num_faces(), 12);
  EXPECT_NEAR(Volume(box), 0.2 * 0.1 * 0.05, 1e-17);
  EXPECT_EQ(box.bounds().min(), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(box.bounds().max(), Eigen::Vector3d(0.2, 0.1, 0.05));

  // Subdivided, with a lattice inside: the same solid in small, well-shaped triangles.
  const double max_edge = 0.01;
  const TriangleMesh fine = ExtrudeRegion(Rectangle(0, 0, 0.2, 0.1), 0, 0.05, max_edge);
  ExpectSolid(fine);
  EXPECT_NEAR(Volume(fine), 0.2 * 0.1 * 0.05, 1e-15);
  EXPECT_EQ(fine.bounds().max(), Eigen::Vector3d(0.2, 0.1, 0.05));
  EXPECT_GT(fine.num_faces(), 2 * (0.2 * 0.1) / (max_edge * max_edge));  // caps are not two big triangles
  for (int f = 0; f < fine.num_faces(); ++f) {
    if (std::fabs(fine.face_normal(f).z()) < 0.5) continue;  // walls span z
    for (int c = 0; c < 3; ++c)
      EXPECT_LE((fine.corner(f, c) - fine.corner(f, (c + 1) % 3)).norm(), 1.7 * max_edge) << "cap face " << f;
  }
  EXPECT_LT(WorstAspect(fine, true), 4);
  // Genus 0: V − E + F = 2 with E = 3F/2 (no T-junction between a wall and a cap).
  EXPECT_EQ(fine.num_vertices() - fine.num_faces() / 2, 2);
}

TEST(ExtrudeRegionTest, DiscWithHoleHasThePolygonsArea) {
  Region2 region;
  region.outer = CirclePolygon({0, 0}, 0.05, 64);
  region.holes.push_back(CirclePolygon({0.01, 0.005}, 0.02, 32));
  const double h = 0.02;
  const double polygon_volume = (PolygonArea(0.05, 64) - PolygonArea(0.02, 32)) * h;
  for (double max_edge : {0.0, 0.004}) {
    SCOPED_TRACE("max_edge " + std::to_string(max_edge));
    const TriangleMesh m = ExtrudeRegion(region, -h / 2, h / 2, max_edge);
    ExpectSolid(m);
    EXPECT_NEAR(Volume(m), polygon_volume, 1e-12 * polygon_volume);
    // Against the true circles: the inscribed polygons lose less than π r² (2π/n)² / 6 each.
    const double exact = kPi * (0.05 * 0.05 - 0.02 * 0.02) * h;
    const double outer_loss = kPi * 0.05 * 0.05 * std::pow(2 * kPi / 64, 2) / 6 * h;
    const double hole_loss = kPi * 0.02 * 0.02 * std::pow(2 * kPi / 32, 2) / 6 * h;
    EXPECT_GT(Volume(m), exact - outer_loss);
    EXPECT_LT(Volume(m), exact + hole_loss);
    // One through-hole: genus 1, V − F/2 = 0.
    EXPECT_EQ(m.num_vertices() - m.num_faces() / 2, 0);
  }
}

TEST(ExtrudeRegionTest, LoopOrientationDoesNotMatter) {
  Region2 ccw;
  ccw.outer = CirclePolygon({0, 0}, 0.03, 40);
  ccw.holes = {CirclePolygon({-0.01, 0}, 0.005, 16), CirclePolygon({0.012, 0.004}, 0.006, 20)};
  Region2 cw = ccw;
  std::reverse(cw.outer.begin(), cw.outer.end());
  std::reverse(cw.holes[1].begin(), cw.holes[1].end());  // one hole each way
  const TriangleMesh a = ExtrudeRegion(ccw, 0, 0.01, 0.003), b = ExtrudeRegion(cw, 0, 0.01, 0.003);
  ExpectSolid(a);
  ExpectSolid(b);
  EXPECT_EQ(a.num_faces(), b.num_faces());
  EXPECT_NEAR(Volume(a), Volume(b), 1e-12 * Volume(a));
  EXPECT_EQ(a.num_vertices() - a.num_faces() / 2, -2);  // two through-holes: genus 2
}

TEST(ExtrudeRegionTest, NonConvexOutlineWithCollinearPoints) {
  // A U shape with a point in the middle of an edge (collinear neighbours are fine) and a notch.
  Region2 u;
  u.outer = {{0, 0},       {0.05, 0},    {0.1, 0},     {0.1, 0.08}, {0.07, 0.08},
             {0.07, 0.02}, {0.03, 0.02}, {0.03, 0.08}, {0, 0.08}};
  const double area = 0.1 * 0.08 - 0.04 * 0.06;
  for (double max_edge : {0.0, 0.005}) {
    const TriangleMesh m = ExtrudeRegion(u, -0.001, 0.002, max_edge);
    ExpectSolid(m);
    EXPECT_NEAR(Volume(m), area * 0.003, 1e-12 * area * 0.003);
  }
}

TEST(ExtrudeRegionTest, Deterministic) {
  Region2 region;
  region.outer = CirclePolygon({0.001, -0.002}, 0.04, 52);
  region.holes.push_back(CirclePolygon({0, 0}, 0.01, 24));
  ExpectBitIdentical(ExtrudeRegion(region, 0, 0.01, 0.002), ExtrudeRegion(region, 0, 0.01, 0.002));
}

TEST(ExtrudeRegionTest, RefusesBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Region2 square = Rectangle(0, 0, 1, 1);
  const auto with_hole = [&](Polygon2 hole) {
    Region2 r = square;
    r.holes.push_back(std::move(hole));
    return r;
  };
  const auto check = [](const Region2& region, const std::string& pattern) {
    BESTPICK_EXPECT_THROWS_MESSAGE(ExtrudeRegion(region, 0, 1), InputError, pattern);
  };
  check(Region2{{{0, 0}, {1, 0}}, {}}, "^the outer loop has 2 points, expected at least 3");
  check(with_hole({{0.2, 0.2}, {0.3, 0.2}}), "hole 0 has 2 points, expected at least 3");
  check(Region2{{{0, 0}, {1, nan}, {0, 1}}, {}}, "the outer loop: point 1 \\(1, nan\\) is not finite");
  check(Region2{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}, {}}, "points 1 and 2 coincide at \\(1, 0\\)");
  check(Region2{{{0, 0}, {1, 0}, {0, 1}, {0, 0}}, {}}, "its last point repeats the first \\(0, 0\\); give each");
  // A bow tie.
  check(Region2{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, {}},
        "the outer loop crosses or touches itself: edge 0 \\(0, 0\\) → \\(1, 1\\) meets edge 2 \\(1, 0\\) → "
        "\\(0, 1\\)");
  // A vertex on another edge of the same loop, and a loop folding back along itself.
  check(Region2{{{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}, {}}, "the outer loop crosses or touches itself");
  check(Region2{{{0, 0}, {2, 0}, {1, 0}, {1, 1}}, {}}, "the outer loop doubles back on itself at point 1 \\(2, 0\\)");
  check(Region2{{{0, 0}, {1, 0}, {2, 0}}, {}}, "the outer loop doubles back on itself");
  // Holes: touching the outer loop at a point, crossing it, outside, overlapping, nested.
  check(with_hole({{0, 0.5}, {0.5, 0.4}, {0.5, 0.6}}),
        "the outer loop and hole 0 cross or touch: the outer loop edge 3 \\(0, 1\\) → \\(0, 0\\) meets hole 0 "
        "edge 0");
  check(with_hole({{0.5, 0.5}, {1.5, 0.5}, {1.5, 0.6}}), "the outer loop and hole 0 cross or touch");
  check(with_hole({{2, 2}, {3, 2}, {3, 3}}), "hole 0 lies outside the outer loop \\(its point 0 is \\(2, 2\\)\\)");
  Region2 overlapping = with_hole(CirclePolygon({0.4, 0.5}, 0.2, 16));
  overlapping.holes.push_back(CirclePolygon({0.6, 0.5}, 0.2, 16));
  check(overlapping, "hole 0 and hole 1 cross or touch");
  Region2 nested = with_hole(CirclePolygon({0.5, 0.5}, 0.3, 16));
  nested.holes.push_back(CirclePolygon({0.5, 0.5}, 0.1, 16));
  check(nested, "hole 1 lies inside hole 0: holes must not nest");

  BESTPICK_EXPECT_THROWS_MESSAGE(ExtrudeRegion(square, 1, 1), InputError, "expected finite z0 < z1 .m., got z0 = 1");
  BESTPICK_EXPECT_THROWS_MESSAGE(ExtrudeRegion(square, 2, 1), InputError, "z0 < z1");
  BESTPICK_EXPECT_THROWS_MESSAGE(ExtrudeRegion(square, nan, 1), InputError, "z0 < z1");
  BESTPICK_EXPECT_THROWS_MESSAGE(ExtrudeRegion(square, 0, 1, -1), InputError, "max_edge must be finite and >= 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(ExtrudeRegion(square, 0, 1, nan), InputError, "max_edge must be finite");
  BESTPICK_EXPECT_THROWS_MESSAGE(ExtrudeRegion(square, 0, 1, 1e-5), InputError,
                                 "max_edge = 1e-05 m would need about .* points .* is max_edge in metres\\?");
}

// ---------------------------------------------------------------------------------------------------------------
// RevolveProfile, CirclePolygon, CombineShells

TEST(RevolveProfileTest, CylinderAndCone) {
  const double r = 0.02, h = 0.05;
  const int n = 48;
  const TriangleMesh cylinder = RevolveProfile({{0, 0}, {r, 0}, {r, h}, {0, h}}, n);
  ExpectSolid(cylinder);
  EXPECT_EQ(cylinder.num_vertices(), 2 * n + 2);  // the axis points are single vertices
  EXPECT_EQ(cylinder.num_faces(), 4 * n);         // two fans and a band
  const double polygon_volume = PolygonArea(r, n) * h;
  EXPECT_NEAR(Volume(cylinder), polygon_volume, 1e-12 * polygon_volume);
  // π r² h within the inscribed polygon's loss (relative (2π/n)² / 6).
  const double exact = kPi * r * r * h;
  EXPECT_LT(Volume(cylinder), exact);
  EXPECT_GT(Volume(cylinder), exact * (1 - std::pow(2 * kPi / n, 2) / 6));
  // n a multiple of 4: the extremes are vertices, exactly.
  EXPECT_EQ(cylinder.bounds().min(), Eigen::Vector3d(-r, -r, 0));
  EXPECT_EQ(cylinder.bounds().max(), Eigen::Vector3d(r, r, h));

  const TriangleMesh cone = RevolveProfile({{0, 0}, {r, 0}, {0, h}}, n);
  ExpectSolid(cone);
  EXPECT_EQ(cone.num_vertices(), n + 2);
  EXPECT_NEAR(Volume(cone), polygon_volume / 3, 1e-12 * polygon_volume);
}

TEST(RevolveProfileTest, OffAxisSectionInEitherOrientation) {
  // A rectangle off the axis: a tube. Clockwise gives the same solid.
  const Polygon2 ccw = {{0.02, -0.01}, {0.03, -0.01}, {0.03, 0.01}, {0.02, 0.01}};
  const Polygon2 cw(ccw.rbegin(), ccw.rend());
  const int n = 37;  // not a multiple of 4 either
  const double expected = (PolygonArea(0.03, n) - PolygonArea(0.02, n)) * 0.02;
  for (const Polygon2& profile : {ccw, cw}) {
    const TriangleMesh tube = RevolveProfile(profile, n);
    ExpectSolid(tube);
    EXPECT_EQ(tube.num_vertices(), 4 * n);
    EXPECT_EQ(tube.num_vertices() - tube.num_faces() / 2, 0);  // genus 1
    EXPECT_NEAR(Volume(tube), expected, 1e-12 * expected);
  }
  // A triangle of revolution with a point on the axis in the middle of an axis edge, and a minimum of segments.
  const TriangleMesh spindle = RevolveProfile({{0, 0}, {0.01, 0.01}, {0, 0.02}, {0, 0.01}}, 3);
  ExpectSolid(spindle);
  EXPECT_EQ(spindle.num_vertices(), 3 + 2);  // the mid-axis point is in no face and gets no vertex
  EXPECT_NEAR(Volume(spindle), PolygonArea(0.01, 3) * 0.02 / 3, 1e-12 * PolygonArea(0.01, 3) * 0.02 / 3);
}

TEST(RevolveProfileTest, RefusesBadInput) {
  const double inf = std::numeric_limits<double>::infinity();
  const Polygon2 square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  BESTPICK_EXPECT_THROWS_MESSAGE(RevolveProfile(square, 2), InputError, "^segments = 2 must be in \\[3, 65536\\]");
  BESTPICK_EXPECT_THROWS_MESSAGE(RevolveProfile({{0, 0}, {1, 0}}, 8), InputError,
                                 "the profile has 2 points, expected at least 3");
  BESTPICK_EXPECT_THROWS_MESSAGE(RevolveProfile({{0, 0}, {1, inf}, {0, 1}}, 8), InputError,
                                 "the profile: point 1 \\(1, inf\\) is not finite");
  BESTPICK_EXPECT_THROWS_MESSAGE(RevolveProfile({{-0.5, 0}, {1, 0}, {1, 1}, {-0.5, 1}}, 8), InputError,
                                 "the profile's point 0 \\(-0.5, 0\\) has r < 0: the profile must lie in the "
                                 "half-plane r >= 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(RevolveProfile({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, 8), InputError,
                                 "the profile crosses or touches itself");
  BESTPICK_EXPECT_THROWS_MESSAGE(RevolveProfile({{0, 1}, {1, 0}, {1, 2}}, 8), InputError,
                                 "the profile's point \\(0, 1\\) is on the axis but neither of its edges runs "
                                 "along it: the solid would pinch");
}

TEST(CirclePolygonTest, VerticesOnTheCircleCounterClockwise) {
  const Eigen::Vector2d center(0.1, -0.2);
  const Polygon2 p = CirclePolygon(center, 0.05, 32);
  ASSERT_EQ(p.size(), 32u);
  EXPECT_EQ(p[0], center + Eigen::Vector2d(0.05, 0));
  EXPECT_EQ(p[8], center + Eigen::Vector2d(0, 0.05));  // exact at the quarter turns
  EXPECT_EQ(p[16], center + Eigen::Vector2d(-0.05, 0));
  EXPECT_EQ(p[24], center + Eigen::Vector2d(0, -0.05));
  double twice_area = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR((p[i] - center).norm(), 0.05, 1e-15);
    const Eigen::Vector2d& q = p[(i + 1) % p.size()];
    twice_area += (p[i] - center).x() * (q - center).y() - (q - center).x() * (p[i] - center).y();
  }
  EXPECT_NEAR(twice_area / 2, PolygonArea(0.05, 32), 1e-15);  // positive: counter-clockwise
  BESTPICK_EXPECT_THROWS_MESSAGE(CirclePolygon(center, 0, 8), InputError, "radius must be finite and > 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(CirclePolygon(center, 1, 2), InputError, "segments = 2 must be in");
  BESTPICK_EXPECT_THROWS_MESSAGE(CirclePolygon({0, std::nan("")}, 1, 8), InputError, "center .* must be finite");
}

TEST(CombineShellsTest, ShellsStaySeparate) {
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(0.5, 0, 0);  // overlapping the first box by half
  const TriangleMesh a = MakeBox(1, 1, 1), b = MakeBox(1, 2, 1).Transformed(shift);
  const TriangleMesh both = CombineShells({a, b});
  EXPECT_EQ(both.num_vertices(), 16);
  EXPECT_EQ(both.num_faces(), 24);
  ExpectSolid(both);
  EXPECT_NEAR(Volume(both), 3.0, 1e-12);  // the shells' volumes add up, overlap and all
  const std::vector<TriangleMesh> shells = SplitShells(both);
  ASSERT_EQ(shells.size(), 2u);
  EXPECT_EQ(shells[0].num_faces(), a.num_faces());
  EXPECT_EQ(shells[1].num_faces(), b.num_faces());
  EXPECT_NEAR(Volume(shells[0]), 1.0, 1e-12);
  EXPECT_NEAR(Volume(shells[1]), 2.0, 1e-12);
  EXPECT_TRUE(CombineShells({}).empty());
}

// ---------------------------------------------------------------------------------------------------------------
// Example parts

struct Expected {
  std::string name;
  Eigen::Vector3d min, max;           // [mm]
  double extent_tolerance;            // [mm]
  std::vector<double> shell_volumes;  // hand-computed from the drawing dimensions, true circles [mm³]
  double volume_tolerance;            // relative
  double longest_edge;                // [mm]
  double worst_aspect;                // WorstAspect(): a guard against needles
};

std::vector<Expected> ExpectedParts() {
  const double gear_tip_half = 2.2 * kPi / 180, gear_root_half = 5.5 * kPi / 180, rr = 32.5, rt = 39;
  // The gear outline as triangles from the centre: per tooth, the two flanks and the tip land, and one root land.
  const double gear_area =
      24 * 0.5 *
          (2 * rr * rt * std::sin(gear_root_half - gear_tip_half) + rt * rt * std::sin(2 * gear_tip_half) +
           rr * rr * std::sin(2 * kPi / 24 - 2 * gear_root_half)) -
      kPi * 10 * 10;
  const double gear_x = rt * std::cos(gear_tip_half);  // the tip lands are chords: their corners are the extremes
  return {
      {"t-bracket",
       {-63.5, -63.5, -0.9},
       {63.5, 63.5, 0.9},
       1e-9,
       {(127 * 38 + 38 * 89 - 3 * kPi * 4 * 4) * 1.8},
       2e-4,
       5,
       8},
      {"l-bracket", {-50, -40, -1}, {50, 40, 1}, 1e-9, {(100 * 30 + 30 * 50 - 4 * kPi * 3.25 * 3.25) * 2}, 2e-4, 5, 9},
      {"gear", {-gear_x, -gear_x, -6}, {gear_x, gear_x, 6}, 1e-9, {gear_area * 12}, 5e-4, 12.5, 10},
      {"ring", {-30, -30, -7.5}, {30, 30, 7.5}, 1e-9, {kPi * (30 * 30 - 22 * 22) * 15}, 1e-3, 4, 3},
      {"pulley",
       {-70, -70, -21.5},
       {70, 70, 21.5},
       1e-9,
       {kPi * ((70 * 70 - 62 * 62) * 43 + (62 * 62 - 22.5 * 22.5) * 10 + (22.5 * 22.5 - 10 * 10) * 43)},
       1e-3,
       6.5,
       7},
      {"shaft",
       {-75, -15, -15},
       {75, 15, 15},
       1e-9,
       {kPi * (10 * 10 * 50 + 15 * 15 * 50 + 10 * 10 * 50)},
       2e-3,
       4.5,
       11},
      {"two-shells", {-50, -20, -10}, {70, 20, 10}, 1e-9, {100 * 30 * 20, kPi * 20 * 20 * 20}, 2e-3, 20.5, 11},
  };
}

TEST(ExamplePartsTest, NamesAndDescriptions) {
  const std::vector<std::string> names = ExamplePartNames();
  ASSERT_EQ(names.size(), ExpectedParts().size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(names[i], ExpectedParts()[i].name);
    const std::string line = DescribeExamplePart(names[i]);
    EXPECT_EQ(line.rfind(names[i] + ": ", 0), 0u) << line;
    EXPECT_EQ(line.find('\n'), std::string::npos) << line;
    EXPECT_NE(line.find("mm"), std::string::npos) << line;
  }
  const std::string known =
      "unknown name 'bracket'; the known parts are t-bracket, l-bracket, gear, ring, pulley, shaft, two-shells";
  BESTPICK_EXPECT_THROWS_MESSAGE(MakeExamplePart("bracket"), InputError, known);
  BESTPICK_EXPECT_THROWS_MESSAGE(DescribeExamplePart("bracket"), InputError, known);
  BESTPICK_EXPECT_THROWS_MESSAGE(MakeExamplePart(""), InputError, "unknown name ''");
}

TEST(ExamplePartsTest, SolidsWithTheDocumentedExtentsAndVolumes) {
  for (const Expected& e : ExpectedParts()) {
    SCOPED_TRACE(e.name);
    const TriangleMesh part = MakeExamplePart(e.name);
    ExpectSolid(part);
    const std::vector<TriangleMesh> shells = SplitShells(part);
    ASSERT_EQ(shells.size(), e.shell_volumes.size());
    double total = 0;
    for (size_t s = 0; s < shells.size(); ++s) {
      SCOPED_TRACE("shell " + std::to_string(s));
      ExpectSolid(shells[s]);
      const double volume = Volume(shells[s]) / (mm * mm * mm);
      EXPECT_NEAR(volume, e.shell_volumes[s], e.volume_tolerance * e.shell_volumes[s]);
      total += volume;
    }
    EXPECT_NEAR(Volume(part) / (mm * mm * mm), total, 1e-9 * total);
    const Eigen::AlignedBox3d box = part.bounds();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(box.min()[k] / mm, e.min[k], e.extent_tolerance) << "axis " << k;
      EXPECT_NEAR(box.max()[k] / mm, e.max[k], e.extent_tolerance) << "axis " << k;
    }
    EXPECT_LT(part.num_faces(), 20000);
    EXPECT_LE(LongestEdge(part) / mm, e.longest_edge);
    EXPECT_LE(WorstAspect(part), e.worst_aspect);
  }
}

TEST(ExamplePartsTest, SheetMetalHolesAreWhereDocumented) {
  // A hole's centre is outside the plate; a point beside it, inside. Checked through the cap triangles at z = top.
  const auto covered = [](const TriangleMesh& m, const Eigen::Vector2d& q) {
    const double top = m.bounds().max().z();
    for (int f = 0; f < m.num_faces(); ++f) {
      if (m.corner(f, 0).z() != top || m.corner(f, 1).z() != top || m.corner(f, 2).z() != top) continue;
      const Eigen::Vector2d a = m.corner(f, 0).head<2>(), b = m.corner(f, 1).head<2>(), c = m.corner(f, 2).head<2>();
      const auto side = [&](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
        return (v - u).x() * (q - u).y() - (v - u).y() * (q - u).x();
      };
      if (side(a, b) >= 0 && side(b, c) >= 0 && side(c, a) >= 0) return true;
    }
    return false;
  };
  const TriangleMesh t = MakeExamplePart("t-bracket");
  for (const Eigen::Vector2d& c :
       {Eigen::Vector2d(-44.5, 44.5), Eigen::Vector2d(0, 44.5), Eigen::Vector2d(44.5, 44.5)}) {
    EXPECT_FALSE(covered(t, c * mm)) << c.transpose();
    EXPECT_FALSE(covered(t, (c + Eigen::Vector2d(3.8, 0)) * mm)) << c.transpose();
    EXPECT_TRUE(covered(t, (c + Eigen::Vector2d(4.2, 0)) * mm)) << c.transpose();
  }
  EXPECT_FALSE(covered(t, Eigen::Vector2d(30, 0) * mm));  // beside the stem
  EXPECT_TRUE(covered(t, Eigen::Vector2d(0, -60) * mm));  // its end
  const TriangleMesh l = MakeExamplePart("l-bracket");
  for (const Eigen::Vector2d& c :
       {Eigen::Vector2d(5, -25), Eigen::Vector2d(35, -25), Eigen::Vector2d(-35, 5), Eigen::Vector2d(-35, 25)}) {
    EXPECT_FALSE(covered(l, c * mm)) << c.transpose();
    EXPECT_TRUE(covered(l, (c + Eigen::Vector2d(0, 3.5)) * mm)) << c.transpose();
  }
  EXPECT_FALSE(covered(l, Eigen::Vector2d(20, 20) * mm));  // inside the L's corner
}

TEST(ExamplePartsTest, Deterministic) {
  for (const std::string& name : ExamplePartNames()) {
    SCOPED_TRACE(name);
    ExpectBitIdentical(MakeExamplePart(name), MakeExamplePart(name));
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The zoo

TEST(ZooTest, SolidFlagsHold) {
  const std::vector<testing::ZooPart> zoo = testing::Zoo();
  std::set<std::string> names;
  for (const testing::ZooPart& part : zoo) {
    SCOPED_TRACE(part.name);
    EXPECT_TRUE(names.insert(part.name).second) << "duplicate name";
    EXPECT_FALSE(part.mesh.empty());
    const TopologyReport report = AnalyzeTopology(part.mesh);
    EXPECT_EQ(report.is_solid(), part.solid) << report.Summary();
  }
  EXPECT_EQ(zoo.size(), ExamplePartNames().size() + 3);
}

TEST(ZooTest, TheFlawedParts) {
  std::map<std::string, TriangleMesh> zoo;
  for (testing::ZooPart& part : testing::Zoo()) zoo[part.name] = part.mesh;

  const TriangleMesh& punched = zoo.at("punched-t-bracket");
  const TopologyReport open = AnalyzeTopology(punched);
  EXPECT_GT(open.boundary_edges, 0);
  EXPECT_EQ(open.non_manifold_edges, 0);
  EXPECT_EQ(open.inconsistent_edges, 0);
  EXPECT_LT(punched.num_faces(), zoo.at("t-bracket").num_faces());
  // The punched faces are few and in three places: three boundary loops, each a few edges.
  EXPECT_GE(open.boundary_edges, 9);
  EXPECT_LE(open.boundary_edges, 3 * 12);
  EXPECT_LE(zoo.at("t-bracket").num_faces() - punched.num_faces(), 3 * 8);

  // The CAD con-rod: three overlapping closed shells, in inches (142.5 × 20 × 50 mm).
  const std::vector<TriangleMesh> shells = SplitShells(zoo.at("conrod-cad"));
  EXPECT_EQ(shells.size(), 3u);
  for (const TriangleMesh& shell : shells) ExpectSolid(shell);
  const Eigen::Vector3d conrod = zoo.at("conrod-cad").bounds().sizes() / mm;
  EXPECT_NEAR(conrod.x(), 142.5, 0.5);
  EXPECT_NEAR(conrod.y(), 20, 0.5);
  EXPECT_NEAR(conrod.z(), 50, 0.5);

  // The hex nut: closed and oriented, but inside out.
  const TopologyReport nut = AnalyzeTopology(zoo.at("hexnut-tn06"));
  EXPECT_TRUE(nut.is_closed());
  EXPECT_TRUE(nut.is_oriented());
  EXPECT_LT(nut.signed_volume, 0);
  const Eigen::Vector3d nut_size = zoo.at("hexnut-tn06").bounds().sizes() / mm;
  EXPECT_NEAR(nut_size.maxCoeff(), 24, 0.5);
}

TEST(ZooTest, PunchHolesRemovesTheFacesNearEachCentre) {
  const TriangleMesh box = MakeBox(1, 1, 1);
  // The centroid of face 0 (0, 2, 1) of the box is (2/3, 1/3, 0).
  const TriangleMesh punched = testing::PunchHoles(box, {Eigen::Vector3d(2.0 / 3, 1.0 / 3, 0)}, 0.01);
  EXPECT_EQ(punched.num_faces(), 11);
  EXPECT_EQ(punched.num_vertices(), 8);  // its corners are still used by other faces
  EXPECT_EQ(AnalyzeTopology(punched).boundary_edges, 3);
  EXPECT_EQ(testing::PunchHoles(box, {}, 1).num_faces(), 12);
  EXPECT_EQ(testing::PunchHoles(box, {Eigen::Vector3d(0.5, 0.5, 0.5)}, 10).num_faces(), 0);
}

}  // namespace
}  // namespace bestpick::mesh
