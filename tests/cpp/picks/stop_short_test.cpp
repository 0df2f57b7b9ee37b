// Stopping short: a gripper whose fingertips meet what the part lies on at the grasp's pose backs off along its
// approach, in 1 mm steps, while its contacts stay on the pads (the sweep's PickOptions::max_stop_short).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/picks/clear_picks.hpp"
#include "box_on_floor.hpp"
#include "grasp_set_for.hpp"
#include "test_util.hpp"

namespace bestpick::picks {
namespace {

using testing::FromAbove;

// A grasp from above whose centre is `height` above the box's bottom (its fingertips end 5 mm below the centre),
// with two contacts on the box's sides at part height `contact_height`.
quality::Grasp Pinch(int id, double height, double contact_height, double Q) {
  quality::Grasp grasp = FromAbove(id, height, Q);
  grasp.points.resize(2, 3);
  grasp.points << 0.0, 0.02, contact_height, 0.04, 0.02, contact_height;
  grasp.normals.resize(2, 3);
  grasp.normals << -1, 0, 0, 1, 0, 0;
  return grasp;
}

quality::GraspSet PadSet(std::vector<quality::Grasp> grasps) {
  quality::GraspSet set = testing::GraspSetFor(testing::BoxPart(), std::move(grasps));
  set.parameters.contact_model = quality::ContactModel::kPad;
  return set;
}

struct Floor {
  mesh::PartModel model{testing::BoxPart()};
  pile::PileModel pile = testing::BoxOnMeasuredFloor(model, {testing::CameraFromBox()});
};

TEST(StopShort, AGraspWhoseTipsGoIntoTheFloorStopsShortOfIt) {
  const Floor floor;
  // Centre 2.5 mm above the floor: the tips 2.5 mm into it. The contacts at the centre's height: 5 mm to spare.
  const quality::GraspSet set = PadSet({Pinch(0, 0.0025, 0.0025, 0.5)});
  const PickResult result = PlanPicks(set, floor.pile, gripper::Gripper::Default());
  EXPECT_DOUBLE_EQ(result.max_stop_short, gripper::Gripper::Default().params().tip);
  ASSERT_EQ(result.picks.size(), 1u);
  const Pick& pick = result.picks[0];
  // 3 mm is the first step that clears the floor (by 0.5 mm); the gripper stops 1 mm further back.
  EXPECT_NEAR(pick.stop_short, 0.003 + PickOptions::kStopShortClearance, 1e-12);
  const Eigen::Isometry3d at_grasp = testing::CameraFromBox() * set.grasps[0].X_PG;
  const Eigen::Isometry3d stopped = at_grasp * Eigen::Translation3d(0, 0, -pick.stop_short);
  EXPECT_LT((pick.camera_from_gripper.matrix() - stopped.matrix()).norm(), 1e-12);
  // The checks: the grasp's pose, the 3 steps back to the clear one, the stop 1 mm further, then the higher levels
  // from there (one more when level 2 fails, two when it passes).
  EXPECT_EQ(result.checks, 1 + 3 + 1 + (pick.clearance_level == 1 ? 1 : 2));
  EXPECT_TRUE(result.reason_per_candidate[0].empty());
}

TEST(StopShort, NotFarEnoughOrNotAtAllForPlaneContactsTheFloorBlocks) {
  const Floor floor;
  PickOptions at_most_2mm;
  at_most_2mm.max_stop_short = 0.002;
  const PickResult short_of_it =
      PlanPicks(PadSet({Pinch(0, 0.002, 0.002, 0.5)}), floor.pile, gripper::Gripper::Default(), at_most_2mm);
  EXPECT_TRUE(short_of_it.picks.empty());
  EXPECT_EQ(short_of_it.blocked_per_candidate[0].surface, 1);
  EXPECT_EQ(short_of_it.checks, 1 + 1);  // the pose and 1 mm: 2 mm would leave no clearance
  EXPECT_EQ(short_of_it.reason_per_candidate[0],
            "every grasp swept collides at clearance level 1, also stopped short (up to 2 mm): 1 with the measured "
            "surface");
  // The plane's contacts lie in Ψ_g only: auto does not stop short.
  quality::GraspSet plane = PadSet({Pinch(0, 0.002, 0.002, 0.5)});
  plane.parameters.contact_model = quality::ContactModel::kPlane;
  const PickResult at_pose = PlanPicks(plane, floor.pile, gripper::Gripper::Default());
  EXPECT_EQ(at_pose.max_stop_short, 0.0);
  EXPECT_TRUE(at_pose.picks.empty());
  EXPECT_EQ(at_pose.checks, 1);
}

TEST(StopShort, ContactsThatWouldLeaveThePadsKeepTheGripperAtThePose) {
  const Floor floor;
  // A contact 2 mm below the centre may back off only 3 mm before it leaves the pads' tips; the tips are 3.5 mm
  // into the floor (centre 1.5 mm above it), so no step up to 2 mm (3 less the clearance) clears.
  const PickResult result =
      PlanPicks(PadSet({Pinch(0, 0.0015, -0.0005, 0.5)}), floor.pile, gripper::Gripper::Default());
  EXPECT_TRUE(result.picks.empty());
  EXPECT_EQ(result.checks, 1 + 2);
  // The same pinch with its contacts at the centre's height may back off the whole tip, 5 mm: clear at 4, stopped
  // at 5.
  const PickResult higher = PlanPicks(PadSet({Pinch(0, 0.0015, 0.0015, 0.5)}), floor.pile, gripper::Gripper::Default());
  ASSERT_EQ(higher.picks.size(), 1u);
  EXPECT_NEAR(higher.picks[0].stop_short, 0.005, 1e-12);
}

TEST(StopShort, TheBudgetCountsTheStepsAndThreadsDoNotChangeThePicks) {
  const Floor floor;
  std::vector<quality::Grasp> grasps;
  for (int g = 0; g < 10; ++g) grasps.push_back(Pinch(g, 0.002 + 0.0005 * g, 0.002 + 0.0005 * g, 1.0 - 0.01 * g));
  PickOptions options;
  options.sweep_budget = 40 / PickOptions::kBudgetChecksPerSecond;  // 40 checks
  options.spread = 0;
  // A pair costs its 3 levels, 4 steps and the stop 1 mm beyond: 5 grasps fit. The plane's set costs 3 a pair: all 10
  // fit.
  const PickResult pad = PlanPicks(PadSet(grasps), floor.pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(pad.eta, 5);
  EXPECT_FALSE(pad.whole_set);
  quality::GraspSet plane = PadSet(grasps);
  plane.parameters.contact_model = quality::ContactModel::kPlane;
  EXPECT_EQ(PlanPicks(plane, floor.pile, gripper::Gripper::Default(), options).eta, 10);

  options.eta = 0;
  SetNumThreads(1);
  const PickResult one = PlanPicks(PadSet(grasps), floor.pile, gripper::Gripper::Default(), options);
  SetNumThreads(2);
  const PickResult two = PlanPicks(PadSet(grasps), floor.pile, gripper::Gripper::Default(), options);
  ASSERT_EQ(one.picks.size(), two.picks.size());
  EXPECT_GE(one.picks.size(), 5u);
  for (size_t i = 0; i < one.picks.size(); ++i) {
    EXPECT_EQ(one.picks[i].grasp, two.picks[i].grasp);
    EXPECT_EQ(one.picks[i].stop_short, two.picks[i].stop_short);
    EXPECT_EQ(one.picks[i].clearance_level, two.picks[i].clearance_level);
  }
  EXPECT_EQ(one.checks, two.checks);
}

TEST(StopShort, RefusesABadMaximum) {
  const Floor floor;
  for (const double bad : {-0.5, 0.051, std::nan("")}) {
    PickOptions options;
    options.max_stop_short = bad;
    BESTPICK_EXPECT_THROWS_MESSAGE(
        PlanPicks(PadSet({Pinch(0, 0.002, 0.002, 0.5)}), floor.pile, gripper::Gripper::Default(), options), InputError,
        "max_stop_short");
  }
}

}  // namespace
}  // namespace bestpick::picks
