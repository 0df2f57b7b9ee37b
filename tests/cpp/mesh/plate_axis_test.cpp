// Tests of the plate method of the wire-frame (src/mesh/plate_axis_internal.hpp). Needs the library's src/ on the
// include path. The test plates are 2-D regions extruded by the library's ExtrudeRegion() (shapes.hpp).
#include "mesh/plate_axis_internal.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "bestpick/mesh/topology.hpp"
#include "test_util.hpp"

namespace bestpick::mesh::internal {
namespace {

using testing::MakeBox;
using Point2 = Eigen::Vector2d;

constexpr double kMm = 1e-3;
constexpr double kHalfThickness = 0.9 * kMm;

// ------------------------------------------------------------------------------------------------------------------
// Test plates: 2-D regions extruded along z.

// The region extruded from z = -0.9 to 0.9 mm, boundary edges and cap triangles of about `max_edge`.
TriangleMesh Plate(const Region2& region, double max_edge = 10 * kMm) {
  return ExtrudeRegion(region, -kHalfThickness, kHalfThickness, max_edge);
}
TriangleMesh Plate(const Polygon2& outline, double max_edge = 10 * kMm) {
  return Plate(Region2{outline, {}}, max_edge);
}

// Millimetre coordinates to metres.
Polygon2 Mm(std::initializer_list<std::array<double, 2>> points) {
  Polygon2 loop;
  for (const auto& p : points) loop.emplace_back(p[0] * kMm, p[1] * kMm);
  return loop;
}

// A regular polygon inscribed in the circle, in millimetres.
Polygon2 Circle(double cx, double cy, double r, int segments) {
  return CirclePolygon(Point2(cx, cy) * kMm, r * kMm, segments);
}

// 127 × 38 mm, centred.
Polygon2 Rectangle() { return Mm({{-63.5, -19}, {63.5, -19}, {63.5, 19}, {-63.5, 19}}); }
// [x0, x1] × [y0, y1] in millimetres.
Polygon2 Rectangle(double x0, double y0, double x1, double y1) { return Mm({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}); }
// Bar 127 × 38 (y in [0, 38]), stem 38 wide (x in [-19, 19]) down to y = -89: 127 × 127 overall.
Polygon2 TOutline() {
  return Mm({{-19, -89}, {19, -89}, {19, 0}, {63.5, 0}, {63.5, 38}, {-63.5, 38}, {-63.5, 0}, {-19, 0}});
}
// Two arms 38 wide, 127 long, meeting at the origin corner.
Polygon2 LOutline() { return Mm({{0, 0}, {127, 0}, {127, 38}, {38, 38}, {38, 127}, {0, 127}}); }

// The T with 8 mm holes, by default one in each arm.
Region2 TWithHolesRegion(int hole_segments, const std::vector<Point2>& centres = {{-40, 19}, {40, 19}, {0, -50}}) {
  Region2 region{TOutline(), {}};
  for (const Point2& c : centres) region.holes.push_back(Circle(c.x(), c.y(), 4, hole_segments));
  return region;
}
TriangleMesh TWithHoles(double max_edge, int hole_segments,
                        const std::vector<Point2>& centres = {{-40, 19}, {40, 19}, {0, -50}}) {
  return Plate(TWithHolesRegion(hole_segments, centres), max_edge);
}

// The mesh without the faces for which `drop` holds (vertices kept).
TriangleMesh Without(const TriangleMesh& mesh, const std::function<bool(int)>& drop) {
  std::vector<int> kept;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (!drop(f)) kept.push_back(f);
  Faces faces(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) faces.row(static_cast<Eigen::Index>(k)) = mesh.faces().row(kept[k]);
  return TriangleMesh(mesh.vertices(), faces);
}

// The plate with its side walls in two bands and a ring of vertices on the mid-plane z = 0: the lower and the upper
// half extruded separately, without their caps at z = 0, and welded there. The halves' caps and walls match because
// ExtrudeRegion()'s x, y coordinates and cap triangulation depend on the region and max_edge alone.
TriangleMesh PlateWithSplitWalls(const Region2& region, double max_edge) {
  const auto without_mid_cap = [](const TriangleMesh& half) {
    return Without(half, [&](int f) {
      return half.corner(f, 0).z() == 0 && half.corner(f, 1).z() == 0 && half.corner(f, 2).z() == 0;
    });
  };
  return WeldVertices(CombineShells({without_mid_cap(ExtrudeRegion(region, -kHalfThickness, 0, max_edge)),
                                     without_mid_cap(ExtrudeRegion(region, 0, kHalfThickness, max_edge))}));
}

PlateFrame FrameOf(const TriangleMesh& mesh) {
  const std::optional<PlateFrame> frame = FindPlateFrame(mesh);
  EXPECT_TRUE(frame.has_value());
  return frame.value_or(PlateFrame{});
}

// ------------------------------------------------------------------------------------------------------------------
// Graph checks.

int NumEdges(const MedialGraph& g) {
  int twice = 0;
  for (const auto& list : g.neighbours) twice += static_cast<int>(list.size());
  return twice / 2;
}

int NumComponents(const MedialGraph& g) {
  const int n = static_cast<int>(g.points.size());
  std::vector<int> label(n, -1);
  int count = 0;
  for (int s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    std::vector<int> stack{s};
    label[s] = count;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const int w : g.neighbours[v])
        if (label[w] < 0) {
          label[w] = count;
          stack.push_back(w);
        }
    }
    ++count;
  }
  return count;
}

// Independent cycles (the holes the graph goes around).
int CycleRank(const MedialGraph& g) { return NumEdges(g) - static_cast<int>(g.points.size()) + NumComponents(g); }

std::vector<int> NodesOfDegree(const MedialGraph& g, int degree) {
  std::vector<int> nodes;
  for (std::size_t v = 0; v < g.points.size(); ++v)
    if (static_cast<int>(g.neighbours[v].size()) == degree) nodes.push_back(static_cast<int>(v));
  return nodes;
}

// The invariants of every graph: sizes agree, neighbour lists sorted, symmetric, without repeats or self-loops,
// points in lexicographic order and distinct, radius positive.
void ExpectWellFormed(const MedialGraph& g) {
  ASSERT_EQ(g.radius.size(), g.points.size());
  ASSERT_EQ(g.neighbours.size(), g.points.size());
  for (std::size_t v = 0; v < g.points.size(); ++v) {
    const auto& list = g.neighbours[v];
    EXPECT_TRUE(std::is_sorted(list.begin(), list.end())) << v;
    EXPECT_EQ(std::adjacent_find(list.begin(), list.end()), list.end()) << v;
    for (const int w : list) {
      ASSERT_GE(w, 0);
      ASSERT_LT(w, static_cast<int>(g.points.size()));
      EXPECT_NE(w, static_cast<int>(v));
      EXPECT_TRUE(std::binary_search(g.neighbours[w].begin(), g.neighbours[w].end(), static_cast<int>(v)));
    }
    EXPECT_GT(g.radius[v], 0) << v;
    if (v > 0) {
      EXPECT_TRUE(std::lexicographical_compare(g.points[v - 1].data(), g.points[v - 1].data() + 3, g.points[v].data(),
                                               g.points[v].data() + 3))
          << v;
    }
  }
}

void ExpectIdentical(const MedialGraph& a, const MedialGraph& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t v = 0; v < a.points.size(); ++v) {
    EXPECT_EQ(a.points[v], b.points[v]) << v;
    EXPECT_EQ(a.radius[v], b.radius[v]) << v;
    EXPECT_EQ(a.neighbours[v], b.neighbours[v]) << v;
  }
}

// Distance from p to the nearest point or edge of g.
double DistanceToGraph(const MedialGraph& g, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < g.points.size(); ++v) {
    best = std::min(best, (g.points[v] - p).norm());
    for (const int w : g.neighbours[v]) {
      const Eigen::Vector3d a = g.points[v], ab = g.points[w] - a;
      const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * ab)).norm());
    }
  }
  return best;
}

// The same graph up to `tolerance` [m] and up to nodes of degree 2 on straight edges (the straight skeleton may
// split an edge where an event nearly happens): each graph's points lie on the other, the nodes of other degrees
// (ends, junctions) match one to one with their radius, and the topology agrees.
void ExpectSameGraph(const MedialGraph& a, const MedialGraph& b, double tolerance) {
  for (const auto& [x, y] : {std::pair(&a, &b), std::pair(&b, &a)}) {
    for (std::size_t v = 0; v < x->points.size(); ++v)
      EXPECT_LT(DistanceToGraph(*y, x->points[v]), tolerance) << "point " << v << " at " << x->points[v].transpose();
    for (std::size_t v = 0; v < x->points.size(); ++v) {
      if (x->neighbours[v].size() == 2) continue;
      int match = -1;
      for (std::size_t w = 0; w < y->points.size(); ++w)
        if ((y->points[w] - x->points[v]).norm() < tolerance) match = static_cast<int>(w);
      ASSERT_GE(match, 0) << "node " << v << " of degree " << x->neighbours[v].size() << " at "
                          << x->points[v].transpose();
      EXPECT_EQ(y->neighbours[match].size(), x->neighbours[v].size()) << v;
      EXPECT_NEAR(y->radius[match], x->radius[v], tolerance) << v;
    }
  }
  EXPECT_EQ(NumComponents(a), NumComponents(b));
  EXPECT_EQ(CycleRank(a), CycleRank(b));
}

TEST(PlateTestMeshes, AreClosedOutwardAndManifold) {
  const TriangleMesh split = PlateWithSplitWalls(Region2{TOutline(), {}}, 6 * kMm);
  for (const TriangleMesh& mesh : {Plate(TOutline()), TWithHoles(6 * kMm, 32), split}) {
    const TopologyReport report = AnalyzeTopology(mesh);
    EXPECT_EQ(report.boundary_edges, 0);
    EXPECT_EQ(report.non_manifold_edges, 0);
    EXPECT_EQ(report.inconsistent_edges, 0);
    EXPECT_EQ(report.degenerate_faces, 0);
    EXPECT_GT(report.signed_volume, 0);
  }
  const double area = (127 * 38 + 38 * 89) * kMm * kMm;
  EXPECT_NEAR(AnalyzeTopology(Plate(TOutline())).signed_volume, area * 2 * kHalfThickness, 1e-15);
  EXPECT_NEAR(AnalyzeTopology(split).signed_volume, area * 2 * kHalfThickness, 1e-15);
  // The split walls' ring on the mid-plane: one vertex for each of the plain plate's boundary points.
  const TriangleMesh plain = Plate(TOutline(), 6 * kMm);
  int on_mid_plane = 0, on_boundary = 0;
  for (int i = 0; i < split.num_vertices(); ++i) on_mid_plane += split.vertices()(i, 2) == 0;
  for (int f = 0; f < plain.num_faces(); ++f) on_boundary += std::abs(plain.face_normal(f).z()) < 0.5;
  EXPECT_EQ(2 * on_mid_plane, on_boundary);  // two wall triangles per boundary edge
  EXPECT_EQ(split.num_vertices(), plain.num_vertices() + on_mid_plane);
}

// ------------------------------------------------------------------------------------------------------------------
// FindPlateFrame

TEST(FindPlateFrame, RectanglePlate) {
  const TriangleMesh mesh = Plate(Rectangle());
  const PlateFrame frame = FrameOf(mesh);
  EXPECT_NEAR((frame.normal - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR((frame.u - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((frame.v - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  EXPECT_NEAR(frame.origin.norm(), 0, 1e-12);
  EXPECT_NEAR(frame.thickness, 1.8 * kMm, 1e-12);
  EXPECT_NEAR(frame.length, 127 * kMm, 1e-12);
  EXPECT_NEAR(frame.width, 38 * kMm, 1e-12);
}

TEST(FindPlateFrame, RotatedPlateFindsItsNormal) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  const TriangleMesh mesh = Plate(TOutline()).Transformed(X);
  const PlateFrame frame = FrameOf(mesh);
  EXPECT_NEAR(std::abs(frame.normal.dot(X.linear().col(2))), 1, 1e-12);
  EXPECT_NEAR(frame.u.cross(frame.v).dot(frame.normal), 1, 1e-12);
  EXPECT_NEAR((frame.origin - X.translation()).dot(frame.normal), 0, 1e-12);  // on the mid-plane
  EXPECT_NEAR(frame.thickness, 1.8 * kMm, 1e-12);
  EXPECT_GT(frame.width, 100 * kMm);
}

TEST(FindPlateFrame, NothingForACubeOrABar) {
  EXPECT_FALSE(FindPlateFrame(MakeBox(0.05, 0.05, 0.05)).has_value());
  const TriangleMesh bar = MakeBox(0.150, 0.062, 0.022);  // 22 / 62 = 0.35
  EXPECT_FALSE(FindPlateFrame(bar).has_value());
  const std::optional<PlateFrame> loose = FindPlateFrame(bar, 0.4);
  ASSERT_TRUE(loose.has_value());
  EXPECT_NEAR(std::abs(loose->normal.z()), 1, 1e-12);
  EXPECT_NEAR(loose->thickness, 0.022, 1e-12);
}

TEST(FindPlateFrame, Errors) {
  BESTPICK_EXPECT_THROWS_MESSAGE(FindPlateFrame(TriangleMesh()), InputError, "expected a mesh with faces");
  BESTPICK_EXPECT_THROWS_MESSAGE(FindPlateFrame(MakeBox(), 0), InputError,
                                 "max_thickness_ratio must be finite and > 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(FindPlateFrame(MakeBox(), std::nan("")), InputError, "max_thickness_ratio");
}

// ------------------------------------------------------------------------------------------------------------------
// PlateMedialAxis

TEST(PlateMedialAxis, RectangleGivesItsCentreLine) {
  const TriangleMesh mesh = Plate(Rectangle(), 5 * kMm);  // side walls subdivided: collinear section points
  const MedialGraph g = PlateMedialAxis(mesh, FrameOf(mesh));
  ExpectWellFormed(g);
  ASSERT_GE(g.points.size(), 2u);
  const double end = (127 - 38) / 2.0 * kMm;
  for (std::size_t v = 0; v < g.points.size(); ++v) {
    EXPECT_NEAR(g.points[v].y(), 0, 1e-9) << v;
    EXPECT_NEAR(g.points[v].z(), 0, 1e-9) << v;
    EXPECT_LE(std::abs(g.points[v].x()), end + 1e-9) << v;
    EXPECT_NEAR(g.radius[v], 19 * kMm, 1e-9) << v;
  }
  EXPECT_NEAR(g.points.front().x(), -end, 1e-9);
  EXPECT_NEAR(g.points.back().x(), end, 1e-9);
  EXPECT_EQ(NumComponents(g), 1);
  EXPECT_EQ(CycleRank(g), 0);
  EXPECT_EQ(NodesOfDegree(g, 1).size(), 2u);
}

// Every point of the graph on one of the segments (within `tolerance`).
void ExpectOnSegments(const MedialGraph& g, const std::vector<std::pair<Point2, Point2>>& segments, double tolerance) {
  for (std::size_t v = 0; v < g.points.size(); ++v) {
    const Point2 p = g.points[v].head<2>();
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : segments) {
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * (b - a))).norm());
    }
    EXPECT_LT(best, tolerance) << "point " << v << " at " << g.points[v].transpose();
  }
}

// The end (degree-1) nodes, matched to the expected points, within `tolerance`.
void ExpectEnds(const MedialGraph& g, const std::vector<Point2>& expected, double tolerance) {
  const std::vector<int> ends = NodesOfDegree(g, 1);
  ASSERT_EQ(ends.size(), expected.size());
  for (const Point2& e : expected) {
    double best = std::numeric_limits<double>::infinity();
    for (const int v : ends) best = std::min(best, (g.points[v].head<2>() - e).norm());
    EXPECT_LT(best, tolerance) << "no end near " << e.transpose();
  }
}

TEST(PlateMedialAxis, TShapeGivesThreeBranchesFromOneJunction) {
  const TriangleMesh mesh = Plate(TOutline());
  const MedialGraph g = PlateMedialAxis(mesh, FrameOf(mesh));
  ExpectWellFormed(g);
  EXPECT_EQ(NumComponents(g), 1);
  EXPECT_EQ(CycleRank(g), 0);
  // Arm ends 19 mm (the half-width) in from the outline's ends.
  ExpectEnds(g, {Point2(-44.5, 19) * kMm, Point2(44.5, 19) * kMm, Point2(0, -70) * kMm}, 1e-6);
  const Point2 junction = Point2(0, 19) * kMm;
  ExpectOnSegments(g, {{Point2(-44.5, 19) * kMm, Point2(44.5, 19) * kMm}, {Point2(0, -70) * kMm, junction}}, 1e-9);
  for (const int v : NodesOfDegree(g, 3)) EXPECT_LT((g.points[v].head<2>() - junction).norm(), 1e-6);
  EXPECT_TRUE(NodesOfDegree(g, 4).empty());
  for (const int v : NodesOfDegree(g, 1)) EXPECT_NEAR(g.radius[v], 19 * kMm, 1e-9);
}

TEST(PlateMedialAxis, TShapeWithHolesKeepsAllArmsAndLoopsAroundHoles) {
  const TriangleMesh mesh = TWithHoles(6 * kMm, 32);
  const MedialGraph g = PlateMedialAxis(mesh, FrameOf(mesh));
  ExpectWellFormed(g);
  EXPECT_EQ(NumComponents(g), 1);
  EXPECT_EQ(CycleRank(g), 3);  // one loop around each hole
  // Branches along all three arms, reaching to within the half-width (and a little) of each arm end.
  double min_x = 1, max_x = -1, min_y = 1;
  for (const Eigen::Vector3d& p : g.points) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    EXPECT_NEAR(p.z(), 0, 1e-9);
  }
  EXPECT_LT(min_x, (-63.5 + 19 + 2) * kMm);
  EXPECT_GT(max_x, (63.5 - 19 - 2) * kMm);
  EXPECT_LT(min_y, (-89 + 19 + 2) * kMm);
  // The three arms still meet at the T's junction, on the bar's centre line.
  bool junction = false;
  for (const int v : NodesOfDegree(g, 3)) junction |= (g.points[v].head<2>() - Point2(0, 19) * kMm).norm() < 1e-6;
  EXPECT_TRUE(junction);
  for (std::size_t v = 0; v < g.points.size(); ++v) EXPECT_LE(g.radius[v], 19 * kMm + 1e-9) << v;
}

TEST(PlateMedialAxis, LShape) {
  const TriangleMesh mesh = Plate(LOutline());
  const MedialGraph g = PlateMedialAxis(mesh, FrameOf(mesh));
  ExpectWellFormed(g);
  EXPECT_EQ(NumComponents(g), 1);
  EXPECT_EQ(CycleRank(g), 0);
  ExpectEnds(g, {Point2(108, 19) * kMm, Point2(19, 108) * kMm}, 1e-6);
  ExpectOnSegments(g, {{Point2(19, 19) * kMm, Point2(108, 19) * kMm}, {Point2(19, 19) * kMm, Point2(19, 108) * kMm}},
                   1e-9);
}

TEST(PlateMedialAxis, SquareAndDiskGiveTheirCentre) {
  const TriangleMesh square = Plate(Mm({{-50, -50}, {50, -50}, {50, 50}, {-50, 50}}));
  const MedialGraph g = PlateMedialAxis(square, FrameOf(square));
  ASSERT_EQ(g.points.size(), 1u);
  EXPECT_LT(g.points[0].norm(), 1e-9);
  EXPECT_NEAR(g.radius[0], 50 * kMm, 1e-9);
  EXPECT_TRUE(g.neighbours[0].empty());

  const TriangleMesh disk = Plate(Circle(0, 0, 50, 96));
  const MedialGraph d = PlateMedialAxis(disk, FrameOf(disk));
  ASSERT_EQ(d.points.size(), 1u);  // the perturbation's cluster of nodes at the centre, merged
  EXPECT_LT(d.points[0].norm(), 1e-6);
  EXPECT_NEAR(d.radius[0], 50 * kMm, 0.1 * kMm);  // the apothem of the simplified polygon
  EXPECT_TRUE(d.neighbours[0].empty());
}

TEST(PlateMedialAxis, RotatedPlateGraphLiesOnItsMidPlane) {
  const TriangleMesh flat = TWithHoles(6 * kMm, 32);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(2.1, Eigen::Vector3d(-0.3, 0.5, 0.8).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.25, 0.1, -0.4);
  const TriangleMesh mesh = flat.Transformed(X);
  const PlateFrame frame = FrameOf(mesh);
  const MedialGraph g = PlateMedialAxis(mesh, frame);
  ExpectWellFormed(g);
  const Eigen::Vector3d normal = X.linear().col(2);
  for (std::size_t v = 0; v < g.points.size(); ++v)
    EXPECT_NEAR((g.points[v] - X.translation()).dot(normal), 0, 1e-9) << v;
  // The same graph as the unrotated plate's, moved.
  MedialGraph back = g;
  for (Eigen::Vector3d& p : back.points) p = X.inverse() * p;
  ExpectSameGraph(back, PlateMedialAxis(flat, FrameOf(flat)), 1e-7);
}

TEST(PlateMedialAxis, OverlappingShellsAreUnited) {
  // The T as two boxes that were never united: the bar and a stem that runs 10 mm into it.
  const TriangleMesh boxes =
      CombineShells({Plate(Rectangle(-63.5, 0, 63.5, 38), 0), Plate(Rectangle(-19, -89, 19, 10), 0)});
  const TriangleMesh single = Plate(TOutline());
  const PlateFrame frame = FrameOf(single);
  ExpectIdentical(PlateMedialAxis(boxes, frame), PlateMedialAxis(single, frame));
}

TEST(PlateMedialAxis, OverlappingShellsWithHolesAreUnited) {
  // The bar with its two holes and the stem with its hole as separate plates, overlapping by 10 mm.
  const TriangleMesh bar =
      Plate(Region2{Rectangle(-63.5, 0, 63.5, 38), {Circle(-40, 19, 4, 32), Circle(40, 19, 4, 32)}}, 6 * kMm);
  const TriangleMesh stem = Plate(Region2{Rectangle(-19, -89, 19, 10), {Circle(0, -50, 4, 32)}}, 6 * kMm);
  const TriangleMesh single = TWithHoles(6 * kMm, 32);
  const PlateFrame frame = FrameOf(single);
  const MedialGraph united = PlateMedialAxis(CombineShells({bar, stem}), frame);
  ExpectWellFormed(united);
  ExpectSameGraph(united, PlateMedialAxis(single, frame), 1e-6);
}

TEST(PlateMedialAxis, RepeatedShellsAndTriangleSoupsGiveTheSameGraph) {
  const TriangleMesh mesh = TWithHoles(6 * kMm, 32);
  const PlateFrame frame = FrameOf(mesh);
  const MedialGraph reference = PlateMedialAxis(mesh, frame);
  // Twice the same shell.
  ExpectIdentical(PlateMedialAxis(CombineShells({mesh, mesh}), frame), reference);
  // Every triangle with its own three vertices.
  Vertices v(3 * mesh.num_faces(), 3);
  Faces f(mesh.num_faces(), 3);
  for (int t = 0; t < mesh.num_faces(); ++t)
    for (int c = 0; c < 3; ++c) {
      v.row(3 * t + c) = mesh.corner(t, c).transpose();
      f(t, c) = 3 * t + c;
    }
  ExpectIdentical(PlateMedialAxis(TriangleMesh(v, f), frame), reference);
}

TEST(PlateMedialAxis, OpenMeshesAreBridged) {
  const TriangleMesh mesh = TWithHoles(6 * kMm, 32);
  const PlateFrame frame = FrameOf(mesh);
  const MedialGraph closed = PlateMedialAxis(mesh, frame);
  const auto wall = [&](int f) { return std::abs(mesh.face_normal(f).z()) < 0.5; };
  const auto centroid = [&](int f) -> Eigen::Vector3d {
    return (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3;
  };
  std::vector<std::string> warnings;
  SetLogHandler([&](LogLevel level, const std::string& message) {
    if (level == LogLevel::kWarning) warnings.push_back(message);
  });
  // The whole end wall of the right arm (straight, 38 mm) and a few faces of the stem's side wall.
  const TriangleMesh open = Without(mesh, [&](int f) {
    const Eigen::Vector3d c = centroid(f);
    return wall(f) && (c.x() > 63 * kMm || (c.x() < -18 * kMm && c.y() > -60 * kMm && c.y() < -40 * kMm));
  });
  ASSERT_LT(open.num_faces(), mesh.num_faces());
  const MedialGraph bridged = PlateMedialAxis(open, frame);
  SetLogHandler(nullptr);
  ExpectSameGraph(bridged, closed, 1e-9);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(std::regex_search(warnings[0], std::regex("2 open chains.*straight pieces of up to 38 mm")))
      << warnings[0];
}

TEST(PlateMedialAxis, MidPlaneThroughVertices) {
  // Side walls with a ring of vertices on the mid-plane: the section runs through vertices and along edges.
  const Region2 region = TWithHolesRegion(32);
  const TriangleMesh split = PlateWithSplitWalls(region, 6 * kMm);
  const TriangleMesh plain = Plate(region, 6 * kMm);
  const PlateFrame frame = FrameOf(plain);
  ASSERT_EQ(FrameOf(split).origin.z(), 0.0);
  const MedialGraph through = PlateMedialAxis(split, frame);
  ExpectWellFormed(through);
  // The same graph to ~1e-9 m, no longer to the bit (as with the former test-local CGAL bands): with ExtrudeRegion's
  // walls, the section's crossing of a wall diagonal that ends on a ring vertex (t = 1, computed as a + (b - a)) can
  // miss that vertex by a rounding error, and the outline's perturbation (a function of the coordinates' bits, see
  // kPlatePerturbation) turns that into node differences of ~1e-10 to 1e-9 m.
  ExpectSameGraph(through, PlateMedialAxis(plain, frame), 1e-8);
}

TEST(PlateMedialAxis, DisjointPlatesGiveDisjointGraphs) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0.06, 0);
  const TriangleMesh two = CombineShells({Plate(Rectangle()), Plate(Rectangle()).Transformed(X)});
  const MedialGraph g = PlateMedialAxis(two, FrameOf(two));
  ExpectWellFormed(g);
  EXPECT_EQ(NumComponents(g), 2);
  EXPECT_EQ(NodesOfDegree(g, 1).size(), 4u);
  const double end = 44.5 * kMm;
  ExpectOnSegments(g, {{Point2(-end, 0), Point2(end, 0)}, {Point2(-end, 0.06), Point2(end, 0.06)}}, 1e-9);
}

TEST(PlateMedialAxis, Deterministic) {
  const TriangleMesh mesh = TWithHoles(6 * kMm, 32);
  const PlateFrame frame = FrameOf(mesh);
  const MedialGraph first = PlateMedialAxis(mesh, frame);
  ExpectIdentical(PlateMedialAxis(mesh, frame), first);
  // Faces in another order, with their corners rotated, and vertices renumbered: the same graph.
  std::mt19937 random(7);
  std::vector<int> face_order(mesh.num_faces()), vertex_order(mesh.num_vertices());
  std::iota(face_order.begin(), face_order.end(), 0);
  std::iota(vertex_order.begin(), vertex_order.end(), 0);
  std::shuffle(face_order.begin(), face_order.end(), random);
  std::shuffle(vertex_order.begin(), vertex_order.end(), random);
  Vertices v(mesh.num_vertices(), 3);
  for (int i = 0; i < mesh.num_vertices(); ++i) v.row(vertex_order[i]) = mesh.vertices().row(i);
  Faces f(mesh.num_faces(), 3);
  for (int t = 0; t < mesh.num_faces(); ++t)
    for (int c = 0; c < 3; ++c) f(t, c) = vertex_order[mesh.faces()(face_order[t], (c + t) % 3)];
  ExpectIdentical(PlateMedialAxis(TriangleMesh(v, f), frame), first);
}

TEST(PlateMedialAxis, Errors) {
  const TriangleMesh mesh = Plate(TOutline());
  const PlateFrame frame = FrameOf(mesh);

  PlateFrame away = frame;
  away.origin += 0.01 * frame.normal;
  BESTPICK_EXPECT_THROWS_MESSAGE(PlateMedialAxis(mesh, away), InputError, "cuts no face of the mesh");

  // One wall triangle of the T: its section is a single piece, which closes nothing.
  int wall = 0;
  while (std::abs(mesh.face_normal(wall).z()) > 0.5) ++wall;
  const TriangleMesh one = Without(mesh, [&](int f) { return f != wall; });
  ASSERT_EQ(one.num_faces(), 1);
  SetLogHandler([](LogLevel, const std::string&) {});  // the open chain's warning
  BESTPICK_EXPECT_THROWS_MESSAGE(PlateMedialAxis(one, frame), InputError, "encloses no area.*1 piece, 1 open chain");
  SetLogHandler(nullptr);

  PlateFrame skew = frame;
  skew.v = Eigen::Vector3d(0.1, 1, 0).normalized();
  BESTPICK_EXPECT_THROWS_MESSAGE(PlateMedialAxis(mesh, skew), InputError, "unit, orthogonal u and v");
  PlateFrame left = frame;
  left.normal = -frame.normal;
  BESTPICK_EXPECT_THROWS_MESSAGE(PlateMedialAxis(mesh, left), InputError, "normal = u x v");
  PlateFrame nan = frame;
  nan.origin.x() = std::nan("");
  BESTPICK_EXPECT_THROWS_MESSAGE(PlateMedialAxis(mesh, nan), InputError, "finite origin and axes");
  BESTPICK_EXPECT_THROWS_MESSAGE(PlateMedialAxis(TriangleMesh(), frame), InputError, "expected a mesh with faces");
}

// CPU time [s] of FindPlateFrame() and PlateMedialAxis() (single-threaded, so this is the time on one core even when
// the machine is busy).
double TimeMedialAxis(const TriangleMesh& mesh, const char* what, MedialGraph* graph) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  *graph = PlateMedialAxis(mesh, FrameOf(mesh));
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ timing   ] %s, %d triangles: frame + medial graph (%zu nodes) in %.1f ms CPU (%.1f ms wall)\n", what,
              mesh.num_faces(), graph->points.size(), 1e3 * cpu, 1e3 * wall);
  return cpu;
}

TEST(PlateMedialAxis, TimingOfATBracket) {
  const TriangleMesh mesh = TWithHoles(2.5 * kMm, 64);
  ASSERT_GE(mesh.num_faces(), 5000);
  ASSERT_LE(mesh.num_faces(), 20000);
  MedialGraph g;
  const double seconds = TimeMedialAxis(mesh, "T-bracket with 3 holes", &g);
  EXPECT_EQ(CycleRank(g), 3);
  EXPECT_LT(seconds, 2.0);  // target well under 0.5 s in a release build; slack for debug and sanitizer builds

  // Perforated: three holes in each arm.
  const TriangleMesh perforated = TWithHoles(
      2.5 * kMm, 64, {{-50, 19}, {-35, 19}, {35, 19}, {50, 19}, {0, -75}, {0, -55}, {0, -35}, {-30, 30}, {30, 8}});
  EXPECT_LT(TimeMedialAxis(perforated, "T-bracket with 9 holes", &g), 2.0);
  EXPECT_EQ(CycleRank(g), 9);
}

}  // namespace
}  // namespace bestpick::mesh::internal
