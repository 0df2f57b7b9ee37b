// Grasp sets for the whole zoo of real-world-like parts with no hand-made input: the automatic wire-frame, the
// pad contact model (the default of `bestpick generate`), coverage and resting poses. Slow (about 40 s in a
// release build): the sanitizer run skips it (scripts/test-sanitizers.sh), the same code paths run there on the
// small parts of the other tests.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/example_parts.hpp"
#include "bestpick/quality/coverage.hpp"
#include "bestpick/quality/generate.hpp"
#include "mesh/zoo.hpp"
#include "test_util.hpp"

namespace bestpick::quality {
namespace {

// The coverage a grasp set must reach: 60 % of the part's surface within D = 10 % of its bounding-box diagonal
// (the default of ComputeCoverage()) of a robust grasp's grip. Every zoo part reaches at least 0.72 with the
// automatic wire-frame; a set confined to one region stays well below: the T-bracket's grasps within 20 mm of the
// junction, where the first version's curve skeleton put them all, cover 0.42 of it (ConfinedSetIsCaught).
constexpr double kMinCoverage = 0.6;

GenerateOptions Options() {
  GenerateOptions o;
  o.contact_model = ContactModel::kPad;
  return o;
}

TEST(ZooGrasps, EveryPartGetsRobustGraspsSpreadOverIt) {
  const auto gripper = gripper::Gripper::Default();
  for (const testing::ZooPart& part : testing::Zoo()) {
    SCOPED_TRACE(part.name);
    const GraspSet set = GenerateGrasps(part.mesh, gripper, Options());
    EXPECT_GT(set.funnel.robust, 0);
    ASSERT_FALSE(set.analysis.wireframe.empty());
    ASSERT_TRUE(set.analysis.coverage.has_value());
    EXPECT_GE(set.analysis.coverage->covered_fraction, kMinCoverage);
    EXPECT_EQ(set.analysis.coverage->num_grasps, static_cast<int>(set.grasps.size()));
    // A mesh that is not a solid says what was done to it.
    EXPECT_EQ(part.solid && part.name != "two-shells" && part.name != "conrod-cad", set.analysis.preparation.empty());
    // Resting poses: probabilities sum to 1, most probable first, and the best grasp of a pose is pickable.
    double total = 0;
    for (size_t i = 0; i < set.analysis.resting_poses.size(); ++i) {
      const RestingPoseSummary& r = set.analysis.resting_poses[i];
      total += r.pose.probability;
      if (i > 0) EXPECT_LE(r.pose.probability, set.analysis.resting_poses[i - 1].pose.probability + 1e-12);
      if (r.pickable.pickable > 0) {
        ASSERT_GE(r.pickable.best_grasp, 0);
        EXPECT_EQ(set.grasps[r.pickable.best_grasp].Q, r.pickable.best_Q);
      }
    }
    EXPECT_NEAR(total, 1, 1e-9);
  }
}

// Flat parts lying flat, their most likely pose, can be picked from above with the pads (the gripper stops short
// of the table): the brackets and the gear. With the paper's plane of contacts none can (the tilted neighbours of
// a pinch across a sheet cut it in a sliver), which is why the pads are the default for a user's part.
TEST(ZooGrasps, FlatPartsLyingFlatArePickableFromAboveWithThePads) {
  const auto gripper = gripper::Gripper::Default();
  for (const std::string name : {"t-bracket", "l-bracket", "gear"}) {
    SCOPED_TRACE(name);
    const mesh::TriangleMesh part = mesh::MakeExamplePart(name);
    const GraspSet pads = GenerateGrasps(part, gripper, Options());
    ASSERT_FALSE(pads.analysis.resting_poses.empty());
    const RestingPoseSummary& flat = pads.analysis.resting_poses.front();
    EXPECT_GT(flat.pose.probability, 0.4);
    EXPECT_GT(std::abs(flat.pose.down_P.z()), 0.99);  // lying on a big face
    EXPECT_GT(flat.pickable.pickable, 0);
    GenerateOptions plane = Options();
    plane.contact_model = ContactModel::kPlane;
    const GraspSet paper = GenerateGrasps(part, gripper, plane);
    EXPECT_EQ(paper.analysis.resting_poses.front().pickable.pickable, 0);
  }
}

// The coverage test has teeth: the first version's T-bracket set, every robust grasp within 20 mm of the
// junction (its curve skeleton was a star there), covers far less.
TEST(ZooGrasps, ConfinedSetIsCaught) {
  const mesh::TriangleMesh part = mesh::MakeExamplePart("t-bracket");
  const GraspSet set = GenerateGrasps(part, gripper::Gripper::Default(), Options());
  std::vector<Grasp> confined;
  for (const Grasp& g : set.grasps)
    if ((g.X_PG.translation() - Eigen::Vector3d(0, 0.0445, 0)).norm() < 0.02) confined.push_back(g);
  ASSERT_GT(confined.size(), 10u);
  const Coverage coverage = ComputeCoverage(part, confined);
  EXPECT_LT(coverage.covered_fraction, kMinCoverage);
  ASSERT_FALSE(coverage.uncovered.empty());
  EXPECT_GT(coverage.uncovered.front().area_fraction, 0.1);
}

// Bad input gives a reason, never 0 grasps without one.
TEST(ZooGrasps, RefusalsSayWhy) {
  const auto gripper = gripper::Gripper::Default();
  // Wider than the 80 mm opening in every direction.
  const mesh::TriangleMesh block = testing::MakeBox(0.1, 0.1, 0.1);
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(block, gripper, Options()), InputError,
                                 "the part is 100 mm across even along its thinnest axis, wider than the gripper's "
                                 "opening of 80 mm");
  // A wire-frame 1 m away from the part is refused before any work, naming the distance.
  const mesh::TriangleMesh ring = mesh::MakeExamplePart("ring");
  const mesh::Wireframe away({{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1.05, 0, 0)}});
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(ring, away, gripper, Options()), InputError,
                                 "wire-frame: segment 0 lies 9[0-9]+ mm from the part, beyond the 61 mm the gripper "
                                 "reaches");
  // One within that reach whose grasp regions still miss the part (59 mm beyond it; the pads reach 57 mm): every
  // section is empty.
  const double x = ring.bounds().max().x() + 0.059;
  const mesh::Wireframe beside({{Eigen::Vector3d(x, -0.02, 0), Eigen::Vector3d(x, 0.02, 0)}});
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(ring, beside, gripper, Options()), InputError,
                                 "every cross-section is empty");
  // Smaller than the step.
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(testing::MakeBox(0.002, 0.002, 0.002), gripper, Options()), InputError,
                                 "smaller than the grid step");
}

}  // namespace
}  // namespace bestpick::quality
