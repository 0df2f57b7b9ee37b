// PickOptions::candidates on a pile of known parts (PileModel::FromParts, Section 4.2.1 of the paper): picks on a
// subset of the instances, every instance an obstacle, the candidate's own one included.
#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/picks/clear_picks.hpp"
#include "bestpick/quality/generate.hpp"
#include "grasp_set_for.hpp"
#include "test_util.hpp"

namespace bestpick::picks {
namespace {

// A box part (its frame at a corner) lying on the bin floor with its x range starting at x0, centred on y = 0.
Eigen::Isometry3d OnFloor(double x0, double sy) { return Eigen::Isometry3d(Eigen::Translation3d(x0, -sy / 2, 0.0)); }

// A grasp from above (approach = part −z) at the centre of an sx × sy box, pinching along x, 10 mm up.
quality::Grasp FromAbove(int id, double sx, double sy, double Q) {
  quality::Grasp g;
  g.id = id;
  g.X_PG = Eigen::Translation3d(sx / 2, sy / 2, 0.01) * Eigen::Isometry3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  g.q = g.Q = Q;
  g.r = 1;
  return g;
}

TEST(PickCandidates, OnlyTheCandidatesArePlannedAndEveryOtherPartBlocks) {
  const mesh::TriangleMesh box = testing::MakeBox(0.04, 0.04, 0.02);
  const mesh::PartModel part(box);
  // Part 0 lies 15 mm left of part 1: inside the swept −x finger of a grasp on part 1 (its inner face 20 mm left
  // of part 1), so part 1 can be picked alone but not beside it. Part 2 lies far away.
  const std::vector<Eigen::Isometry3d> poses = {OnFloor(-0.055, 0.04), OnFloor(0.0, 0.04), OnFloor(0.11, 0.04)};
  const pile::PileModel pile = pile::PileModel::FromParts(part, poses, pile::Bin());
  const quality::GraspSet set = testing::GraspSetFor(box, {FromAbove(0, 0.04, 0.04, 0.5)});
  const gripper::Gripper gripper = gripper::Gripper::Default();

  PickOptions options;
  options.candidates = {1};
  PickResult result = PlanPicks(set, pile, gripper, options);
  EXPECT_TRUE(result.picks.empty());
  EXPECT_EQ(result.clear_per_candidate, (std::vector<int>{0, 0, 0}));  // one entry per instance
  EXPECT_EQ(result.checks, 1);
  // Alone (the same pose), part 1 is clear at every level: its own instance blocks nothing.
  const pile::PileModel alone = pile::PileModel::FromParts(part, {poses[1]}, pile::Bin());
  result = PlanPicks(set, alone, gripper);
  ASSERT_EQ(result.picks.size(), 1u);
  EXPECT_EQ(result.picks[0].clearance_level, 3);

  options.candidates = {2, 1};
  result = PlanPicks(set, pile, gripper, options);
  ASSERT_EQ(result.picks.size(), 1u);
  EXPECT_EQ(result.picks[0].candidate, 2);  // an instance index, not a position in the list
  EXPECT_EQ(result.clear_per_candidate, (std::vector<int>{0, 0, 1}));
  const Eigen::Isometry3d expected = poses[2] * set.grasps[0].X_PG;
  EXPECT_LT((result.picks[0].camera_from_gripper.matrix() - expected.matrix()).norm(), 1e-12);
  // Part 0 is blocked by part 1 the same way.
  options.candidates = {};
  const PickResult all = PlanPicks(set, pile, gripper, options);
  options.candidates = {0, 1, 2};
  const PickResult listed = PlanPicks(set, pile, gripper, options);
  EXPECT_EQ(all.clear_per_candidate, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(listed.clear_per_candidate, all.clear_per_candidate);
  EXPECT_EQ(listed.checks, all.checks);
}

TEST(PickCandidates, TheEnlargedFingersMustClearTheTargetPartToo) {
  // A 77 mm wide box in the 80 mm opening: 1.5 mm on each side. Level 2 thickens each 10 mm finger by 1 mm on
  // each side, level 3 by 2 mm: level 3 touches the part being picked.
  const mesh::TriangleMesh box = testing::MakeBox(0.077, 0.02, 0.02);
  const mesh::PartModel part(box);
  const pile::PileModel pile = pile::PileModel::FromParts(part, {OnFloor(-0.0385, 0.02)}, pile::Bin());
  const quality::GraspSet set = testing::GraspSetFor(box, {FromAbove(0, 0.077, 0.02, 0.5)});
  const PickResult result = PlanPicks(set, pile, gripper::Gripper::Default());
  ASSERT_EQ(result.picks.size(), 1u);
  EXPECT_EQ(result.picks[0].clearance_level, 2);
  EXPECT_EQ(result.checks, 3);
}

TEST(PickCandidates, RefusesIndicesOutsideThePileAndRepeats) {
  const mesh::TriangleMesh box = testing::MakeBox(0.04, 0.04, 0.02);
  const mesh::PartModel part(box);
  const pile::PileModel pile = pile::PileModel::FromParts(part, {OnFloor(0.0, 0.04), OnFloor(0.1, 0.04)});
  const quality::GraspSet set = testing::GraspSetFor(box, {FromAbove(0, 0.04, 0.04, 0.5)});
  PickOptions options;
  options.candidates = {2};
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(set, pile, gripper::Gripper::Default(), options), InputError,
                                 "instance 2 does not exist .*2 instances");
  options.candidates = {1, 1};
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(set, pile, gripper::Gripper::Default(), options), InputError,
                                 "instance 1 given twice");
  options.candidates = {-1};
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(set, pile, gripper::Gripper::Default(), options), InputError,
                                 "candidates: expected instance indices >= 0");
  // A grasp set for another part is refused on a pile of parts too.
  const quality::GraspSet other =
      testing::GraspSetFor(testing::MakeBox(0.05, 0.04, 0.02), {FromAbove(0, 0.05, 0.04, 0.5)});
  BESTPICK_EXPECT_THROWS_MESSAGE(PlanPicks(other, pile, gripper::Gripper::Default()), InputError,
                                 "not for the pile.s part");
}

}  // namespace
}  // namespace bestpick::picks
