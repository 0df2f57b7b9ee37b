#include "bestpick/mesh/auto_wireframe.hpp"

#include <map>
#include <string>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/example_parts.hpp"
#include "mesh/zoo.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

// What the shape analysis must pick for each part of the zoo.
const std::map<std::string, WireframeMethod>& ExpectedMethods() {
  static const std::map<std::string, WireframeMethod> methods = {
      {"t-bracket", WireframeMethod::kPlate},
      {"l-bracket", WireframeMethod::kPlate},
      {"punched-t-bracket", WireframeMethod::kPlate},
      {"gear", WireframeMethod::kRing},
      {"ring", WireframeMethod::kRing},
      {"pulley", WireframeMethod::kRing},
      {"hexnut-tn06", WireframeMethod::kRing},
      {"shaft", WireframeMethod::kCurve},
      {"two-shells", WireframeMethod::kCurve},
      {"conrod-cad", WireframeMethod::kCurve},
  };
  return methods;
}

// Every zoo part gets a wire-frame from the method its shape calls for, never degenerate: every segment at least
// Δd long, at least a third of the part's largest extent in all, one solid per part (overlapping shells united),
// and the same segments every time.
TEST(AutoWireframe, EveryZooPartGetsTheMethodOfItsShapeAndNoDegenerateSegment) {
  const double step = 0.003;
  for (const testing::ZooPart& part : testing::Zoo()) {
    SCOPED_TRACE(part.name);
    AutoWireframeOptions options;
    options.step = step;
    const AutoWireframe w = ComputeWireframe(part.mesh, options);
    ASSERT_EQ(w.solids.size(), 1u);
    EXPECT_EQ(w.solids[0].method, ExpectedMethods().at(part.name)) << w.Describe()[0];
    ASSERT_GT(w.wireframe.num_segments(), 0);
    for (const Segment& s : w.wireframe.segments()) EXPECT_GE(s.length(), step);
    EXPECT_GE(w.wireframe.total_length(), part.mesh.bounds().sizes().maxCoeff() / 3);
    EXPECT_EQ(w.solids[0].num_segments, w.wireframe.num_segments());
    EXPECT_NEAR(w.solids[0].length, w.wireframe.total_length(), 1e-12);
    const AutoWireframe again = ComputeWireframe(part.mesh, options);
    ASSERT_EQ(again.wireframe.num_segments(), w.wireframe.num_segments());
    for (int i = 0; i < w.wireframe.num_segments(); ++i) {
      EXPECT_EQ(again.wireframe.segments()[i].a, w.wireframe.segments()[i].a);
      EXPECT_EQ(again.wireframe.segments()[i].b, w.wireframe.segments()[i].b);
    }
  }
}

// The plate method follows the T-bracket's three arms (the curve skeleton gave a star of 24 mm at the junction),
// and the ring method puts rings around the pulley's hub, web and rim.
TEST(AutoWireframe, PlateReachesEveryArmAndRingsFollowTheAnnuli) {
  const TriangleMesh bracket = MakeExamplePart("t-bracket");
  const AutoWireframe w = ComputeWireframe(bracket);
  // Arm ends (mm): the bar's at x = ±63.5 (y = 44.5), the stem's at y = −63.5 (x = 0); the medial axis stops half
  // an arm's width (19 mm) short of each.
  const auto reaches = [&](const Eigen::Vector3d& p) {
    for (const Segment& s : w.wireframe.segments())
      if ((s.a - p).norm() < 0.012 || (s.b - p).norm() < 0.012) return true;
    return false;
  };
  EXPECT_TRUE(reaches(Eigen::Vector3d(0.0445, 0.0445, 0)));
  EXPECT_TRUE(reaches(Eigen::Vector3d(-0.0445, 0.0445, 0)));
  EXPECT_TRUE(reaches(Eigen::Vector3d(0, -0.0445, 0)));
  for (const Segment& s : w.wireframe.segments()) {
    EXPECT_NEAR(s.a.z(), 0, 1e-9);  // on the mid-plane
    EXPECT_NEAR(s.b.z(), 0, 1e-9);
  }
  const AutoWireframe pulley = ComputeWireframe(MakeExamplePart("pulley"));
  ASSERT_EQ(pulley.solids[0].notes.size(), 1u);
  EXPECT_EQ(pulley.solids[0].notes[0], "annuli (radius, mm): 9.9-22.5, 22.5-62.1, 62.1-70.0");
  // Bands (radius): hub 10-22.5 mm, web 22.5-62 mm, rim 62-70 mm; a ring of chords at the middle of each.
  std::vector<double> radii;
  for (const Segment& s : pulley.wireframe.segments()) {
    const double r = s.a.head<2>().norm();
    if (std::abs(s.b.head<2>().norm() - r) < 1e-9 && r > 0.005) radii.push_back(r);
  }
  const auto has_ring = [&](double r) {
    return std::any_of(radii.begin(), radii.end(), [&](double x) { return std::abs(x - r) < 0.0015; });
  };
  EXPECT_TRUE(has_ring(0.01625));
  EXPECT_TRUE(has_ring(0.04225));
  EXPECT_TRUE(has_ring(0.066));
}

TEST(AutoWireframe, RefusesWhatNoMethodFits) {
  // A method given explicitly must fit: the con-rod is neither a plate nor rotational.
  AutoWireframeOptions plate;
  plate.method = WireframeMethod::kPlate;
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeWireframe(MakeConrod(), plate), InputError,
                                 "plate wire-frame method does not fit this part: it is not a plate: its thinnest "
                                 "extent is 35 % of the middle one");
  AutoWireframeOptions ring;
  ring.method = WireframeMethod::kRing;
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeWireframe(MakeConrod(), ring), InputError, "it is not rotational");
  // A part smaller than the grid step.
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeWireframe(testing::MakeBox(0.002, 0.001, 0.001)), InputError,
                                 "the part is 2.0 mm across, smaller than the grid step of 3.0 mm");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeWireframe(TriangleMesh()), InputError, "no triangles");
  AutoWireframeOptions bad;
  bad.step = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeWireframe(MakeConrod(), bad), InputError, "step must be finite and > 0");
  EXPECT_EQ(ParseWireframeMethod("plate"), WireframeMethod::kPlate);
  BESTPICK_EXPECT_THROWS_MESSAGE(ParseWireframeMethod("star"), InputError, "expected auto, curve, plate or ring");
}

// A compact part (a cube) has a curve skeleton of a point: the principal axes stand in.
TEST(AutoWireframe, CompactPartFallsBackToItsPrincipalAxes) {
  const AutoWireframe w = ComputeWireframe(testing::MakeBox(0.04, 0.04, 0.04));
  ASSERT_EQ(w.solids.size(), 1u);
  EXPECT_EQ(w.wireframe.num_segments(), 3);
  for (const Segment& s : w.wireframe.segments()) {
    EXPECT_NEAR(s.length(), 0.6 * 0.04, 1e-9);
    EXPECT_LT(((s.a + s.b) / 2 - Eigen::Vector3d(0.02, 0.02, 0.02)).norm(), 1e-9);
  }
  EXPECT_FALSE(w.solids[0].notes.empty());
}

}  // namespace
}  // namespace bestpick::mesh
