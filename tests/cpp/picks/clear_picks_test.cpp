// The clear-pick sweep on a synthetic scene: a box part lying on a floor seen from above.
#include <algorithm>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/picks/clear_picks.hpp"
#include "bestpick/quality/generate.hpp"
#include "box_on_floor.hpp"
#include "grasp_set_for.hpp"
#include "test_util.hpp"

namespace bestpick::picks {
namespace {

using testing::FromAbove;

struct Scene {
  const mesh::TriangleMesh& part = testing::BoxPart();
  Eigen::Isometry3d camera_from_part = testing::CameraFromBox();

  pile::PileModel Pile(std::vector<Eigen::Isometry3d> candidates) const {
    const mesh::PartModel model(part);
    return testing::BoxOnMeasuredFloor(model, candidates);
  }
};

TEST(ClearPicks, AGraspAboveTheFloorIsClearAFingerBehindTheSurfaceIsNot) {
  const Scene scene;
  const pile::PileModel pile = scene.Pile({scene.camera_from_part});
  // Fingertips end 5 mm past Ψ_g: at mid-height they stop 5 mm above the floor; at the bottom, 5 mm below it.
  const quality::GraspSet set = testing::GraspSetFor(scene.part, {FromAbove(0, 0.010, 0.5), FromAbove(1, 0.0, 0.9)});
  const PickResult result = PlanPicks(set, pile, gripper::Gripper::Default());
  ASSERT_EQ(result.picks.size(), 1u);
  EXPECT_EQ(result.picks[0].grasp, 0);
  EXPECT_EQ(result.picks[0].clearance_level, 3);
  EXPECT_EQ(result.clear_per_candidate, std::vector<int>{1});
  EXPECT_EQ(result.checks, 3 + 1);  // the clear one at every level, the buried one at level 1 only
  const Eigen::Isometry3d expected = scene.camera_from_part * set.grasps[0].X_PG;
  EXPECT_LT((result.picks[0].camera_from_gripper.matrix() - expected.matrix()).norm(), 1e-12);
  // Turned 0.7 rad about its approach, the grasp pinches the box across 56 mm: still inside the 80 mm opening.
  const quality::GraspSet turned = testing::GraspSetFor(scene.part, {FromAbove(0, 0.01, 0.5, 0.7)});
  EXPECT_EQ(PlanPicks(turned, pile, gripper::Gripper::Default()).picks.size(), 1u);
}

TEST(ClearPicks, ClearanceLevelsAreMonotoneAndRankingIsDeterministic) {
  const Scene scene;
  std::vector<Eigen::Isometry3d> candidates = {scene.camera_from_part,
                                               Eigen::Translation3d(0.06, 0, 0) * scene.camera_from_part};
  const pile::PileModel pile = scene.Pile(candidates);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::vector<quality::Grasp> grasps;
  for (int i = 0; i < 150; ++i) {
    quality::Grasp g = FromAbove(i, 0.01 + 0.01 * uniform(rng), 0.5 + 0.25 * uniform(rng), M_PI * uniform(rng));
    g.X_PG = g.X_PG * Eigen::AngleAxisd(0.3 * uniform(rng), Eigen::Vector3d::UnitY());
    grasps.push_back(g);
  }
  grasps[7].Q = grasps[8].Q;  // a tie: broken by candidate, then grasp
  const quality::GraspSet set = testing::GraspSetFor(scene.part, grasps);
  PickOptions options;
  options.eta = 0;
  SetNumThreads(1);
  const PickResult one = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  SetNumThreads(2);
  const PickResult two = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  ASSERT_EQ(one.picks.size(), two.picks.size());
  for (size_t i = 0; i < one.picks.size(); ++i) {
    EXPECT_EQ(one.picks[i].candidate, two.picks[i].candidate);
    EXPECT_EQ(one.picks[i].grasp, two.picks[i].grasp);
    EXPECT_EQ(one.picks[i].clearance_level, two.picks[i].clearance_level);
  }
  EXPECT_EQ(one.checks, two.checks);
  for (size_t i = 1; i < one.picks.size(); ++i) {
    const Pick &a = one.picks[i - 1], &b = one.picks[i];
    EXPECT_TRUE(a.Q > b.Q ||
                (a.Q == b.Q && (a.candidate < b.candidate || (a.candidate == b.candidate && a.grasp < b.grasp))));
  }
  // Monotone: the picks clear at level 3 alone are those the full sweep found clear up to level 3, and they are
  // among those clear at level 2 alone.
  auto clear_at = [&](int level) {
    PickOptions only = options;
    only.clearance_levels = {level};
    std::set<std::pair<int, int>> out;
    for (const Pick& p : PlanPicks(set, pile, gripper::Gripper::Default(), only).picks)
      out.insert({p.candidate, p.grasp});
    return out;
  };
  std::set<std::pair<int, int>> level3;
  for (const Pick& p : one.picks) {
    if (p.clearance_level == 3) level3.insert({p.candidate, p.grasp});
  }
  const auto alone3 = clear_at(3), alone2 = clear_at(2);
  EXPECT_EQ(alone3, level3);
  EXPECT_TRUE(std::includes(alone2.begin(), alone2.end(), alone3.begin(), alone3.end()));
  EXPECT_GT(one.picks.size(), 10u);
  EXPECT_LT(one.picks.size(), 300u);  // some grasps collide
}

TEST(ClearPicks, FiltersAndPosesOutsideTheImage) {
  const Scene scene;
  const Eigen::Isometry3d far_away = Eigen::Translation3d(3.0, -2.0, 0) * scene.camera_from_part;
  const pile::PileModel pile = scene.Pile({scene.camera_from_part, far_away});
  const quality::GraspSet set = testing::GraspSetFor(scene.part, {FromAbove(0, 0.010, 0.5)});
  const PickResult result = PlanPicks(set, pile, gripper::Gripper::Default());
  EXPECT_EQ(result.clear_per_candidate, (std::vector<int>{1, 1}));  // outside the view: nothing but its own part
  PickOptions options;
  options.approach_axis = Eigen::Vector3d(1, 0, 0);  // the grasp approaches along camera +z: outside a 30° cone
  options.approach_half_angle = 0.5;
  EXPECT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), options).filtered_per_candidate,
            (std::vector<int>{1, 1}));
  options = PickOptions();
  options.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-0.5, -0.5, 0), Eigen::Vector3d(0.5, 0.5, 2));
  const PickResult in_box = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(in_box.filtered_per_candidate, (std::vector<int>{0, 1}));
  EXPECT_EQ(in_box.picks.size(), 1u);
}

// Reachability before η: η counts the best grasps that pass the approach cone, so a cone that removes the best
// grasps of the set leaves the candidate the next best ones instead of nothing.
TEST(ClearPicks, EtaCountsTheGraspsThatPassTheApproachCone) {
  const Scene scene;
  const pile::PileModel pile = scene.Pile({scene.camera_from_part});
  quality::Grasp tilted = FromAbove(0, 0.010, 0.9);
  tilted.X_PG = tilted.X_PG * Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX());  // approach 69° off the view axis
  const quality::GraspSet set = testing::GraspSetFor(scene.part, {tilted, FromAbove(1, 0.010, 0.5)});
  PickOptions options;
  options.eta = 1;
  options.approach_axis = Eigen::Vector3d(0, 0, 2);  // the camera's view, into the bin (normalised)
  options.approach_half_angle = 0.5;
  const PickResult coned = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(coned.filtered_per_candidate, (std::vector<int>{1}));
  EXPECT_EQ(coned.reachable_per_candidate, (std::vector<int>{1}));
  ASSERT_EQ(coned.picks.size(), 1u);
  EXPECT_EQ(coned.picks[0].grasp, 1);  // the best reachable grasp, not the best of the set
  // Without a filter: the paper's top η of the set, the tilted grasp alone.
  options.approach_axis.reset();
  const PickResult top = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(top.filtered_per_candidate, (std::vector<int>{0}));
  EXPECT_EQ(top.reachable_per_candidate, (std::vector<int>{2}));
  for (const Pick& p : top.picks) EXPECT_EQ(p.grasp, 0);
  EXPECT_LE(top.checks, 3);  // one grasp swept, at most three levels
}

// The pre-grasp is checked like the grasp: a part 100 mm above the candidate leaves the grasp clear (the palm ends
// about 80 mm up) but not a pre-grasp 50 mm back along the approach.
TEST(ClearPicks, APreGraspThatCollidesRemovesItsPick) {
  const Scene scene;
  const Eigen::Isometry3d above = scene.camera_from_part * Eigen::Translation3d(0, 0, 0.10);
  const pile::PileModel pile = scene.Pile({scene.camera_from_part, above});
  const quality::GraspSet set = testing::GraspSetFor(scene.part, {FromAbove(0, 0.010, 0.5)});
  PickOptions options;
  options.candidates = {0};
  options.clearance_levels = {1};
  ASSERT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), options).picks.size(), 1u);
  options.pregrasp_distance = 0.005;
  const PickResult near = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  ASSERT_EQ(near.picks.size(), 1u);
  const Pick& pick = near.picks[0];
  const Eigen::Vector3d approach = pick.camera_from_gripper.linear().col(2);
  EXPECT_LT(
      (pick.camera_from_pregrasp.translation() - (pick.camera_from_gripper.translation() - 0.005 * approach)).norm(),
      1e-12);
  EXPECT_TRUE(pick.camera_from_pregrasp.linear().isApprox(pick.camera_from_gripper.linear(), 1e-12));
  options.pregrasp_distance = 0.05;
  EXPECT_TRUE(PlanPicks(set, pile, gripper::Gripper::Default(), options).picks.empty());
  options.pregrasp_distance = -0.01;
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(set, pile, gripper::Gripper::Default(), options), InputError,
                                 "pregrasp_distance: expected metres in \\[0, 1\\]");
}

TEST(ClearPicks, RefusesAGraspSetOfAnotherPartOrGripperAndBadOptions) {
  const Scene scene;
  const pile::PileModel pile = scene.Pile({scene.camera_from_part});
  quality::GraspSet set = testing::GraspSetFor(testing::MakeBox(0.05, 0.04, 0.02), {FromAbove(0, 0.01, 0.5)});
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(set, pile, gripper::Gripper::Default()), InputError,
                                 "not for the pile's part");
  // The explicit override plans with it anyway.
  PickOptions unchecked;
  unchecked.check_hashes = false;
  EXPECT_NO_THROW(PlanPicks(set, pile, gripper::Gripper::Default(), unchecked));
  set = testing::GraspSetFor(scene.part, {FromAbove(0, 0.01, 0.5)});
  gripper::ParallelGripperParams wide;
  wide.opening = 0.1;
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(set, pile, gripper::Gripper::Parallel(wide)), InputError,
                                 "made for gripper");
  PickOptions options;
  options.clearance_levels = {2, 1};
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(set, pile, gripper::Gripper::Default(), options), InputError, "ascending");
  options = PickOptions();
  options.eta = -2;  // -1 is kEtaAuto
  BESTPICK_EXPECT_THROWS_MESSAGE(options.Validate(), InputError, "eta");
}

}  // namespace
}  // namespace bestpick::picks
