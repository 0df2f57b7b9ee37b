// Why a candidate has no pick: what the first-level gripper of each swept grasp met first (the surface, the bin,
// another instance, at the grasp or at its pre-grasp), and the one-line reason of a candidate without a pick, each
// kind made to happen on purpose.
#include <cmath>
#include <limits>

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

const mesh::TriangleMesh& Part() { return testing::BoxPart(); }

pile::PileModel MeasuredFloor(const mesh::PartModel& model) {
  return testing::BoxOnMeasuredFloor(model, {testing::CameraFromBox()});
}

// Known parts on the floor of the default bin (no surface): instances at part-frame offsets `at`, bottoms on z = 0.
pile::PileModel InTheBin(const mesh::PartModel& model, const std::vector<Eigen::Vector3d>& at) {
  std::vector<Eigen::Isometry3d> poses;
  for (const Eigen::Vector3d& offset : at) poses.emplace_back(Eigen::Translation3d(offset));
  return pile::PileModel::FromParts(model, poses, pile::Bin{});
}

TEST(PickReasons, FingersThroughTheMeasuredFloorHitTheSurface) {
  const mesh::PartModel model(Part());
  const pile::PileModel pile = MeasuredFloor(model);
  const quality::GraspSet set = testing::GraspSetFor(Part(), {FromAbove(0, 0.0, 0.9), FromAbove(1, 0.002, 0.8)});
  const PickResult result = PlanPicks(set, pile, gripper::Gripper::Default());
  ASSERT_EQ(result.clear_per_candidate, std::vector<int>{0});
  ASSERT_EQ(result.blocked_per_candidate.size(), 1u);
  const Blockers& blocked = result.blocked_per_candidate[0];
  EXPECT_EQ(blocked.surface, 2);
  EXPECT_EQ(blocked.bin, 0);
  EXPECT_TRUE(blocked.instances.empty());
  EXPECT_EQ(blocked.total(), 2);
  EXPECT_EQ(result.swept_per_candidate, std::vector<int>{2});
  EXPECT_EQ(result.reason_per_candidate[0],
            "every grasp swept collides at clearance level 1: 2 with the measured surface");
}

TEST(PickReasons, FingersThroughTheBinFloorHitTheBinAndANeighbourIsNamed) {
  const mesh::PartModel model(Part());
  // Instance 1 lies where the +x finger of instance 0's grasps goes down (part x 0.06 to 0.07).
  const pile::PileModel pile = InTheBin(model, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.05, 0, 0)});
  const quality::GraspSet set = testing::GraspSetFor(Part(), {FromAbove(0, 0.01, 0.9), FromAbove(1, 0.0, 0.8)});
  PickOptions options;
  options.candidates = {0};
  const PickResult beside = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(beside.clear_per_candidate, (std::vector<int>{0, 0}));
  const Blockers& blocked = beside.blocked_per_candidate[0];
  EXPECT_EQ(blocked.surface, 0);
  EXPECT_EQ(blocked.bin, 0);  // the neighbour is met first: instances before the bin
  EXPECT_EQ(blocked.instances, (std::vector<std::pair<int, int>>{{1, 2}}));
  EXPECT_EQ(beside.reason_per_candidate[0], "every grasp swept collides at clearance level 1: 2 with instance 1");
  EXPECT_EQ(beside.reason_per_candidate[1], "");  // not a candidate: no reason
  EXPECT_EQ(beside.swept_per_candidate, (std::vector<int>{2, 0}));

  // Alone in the bin: the grasp 10 mm up is clear, the one at the bottom puts its fingertips into the bin's floor.
  const pile::PileModel alone = InTheBin(model, {Eigen::Vector3d(0, 0, 0)});
  const PickResult one = PlanPicks(set, alone, gripper::Gripper::Default());
  EXPECT_EQ(one.clear_per_candidate, std::vector<int>{1});
  EXPECT_EQ(one.blocked_per_candidate[0].bin, 1);
  EXPECT_EQ(one.reason_per_candidate[0], "");  // it has a pick
  const quality::GraspSet low = testing::GraspSetFor(Part(), {FromAbove(1, 0.0, 0.8)});
  EXPECT_EQ(PlanPicks(low, alone, gripper::Gripper::Default()).reason_per_candidate[0],
            "every grasp swept collides at clearance level 1: 1 with the bin");
  // A label per instance names the neighbour as the caller knows it (a scene's candidate id).
  const PickResult labelled = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(NoPickReason(labelled, 0, options, {"candidate 7", "candidate 9"}),
            "every grasp swept collides at clearance level 1: 2 with candidate 9");
}

TEST(PickReasons, APreGraspThatCollidesIsCountedAsSuch) {
  const mesh::PartModel model(Part());
  // A part 100 mm above the candidate: clear of the grasp (the palm ends about 80 mm up), not of a pre-grasp 50 mm
  // back along the approach.
  const pile::PileModel pile = InTheBin(model, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.10)});
  const quality::GraspSet set = testing::GraspSetFor(Part(), {FromAbove(0, 0.01, 0.9)});
  PickOptions options;
  options.candidates = {0};
  options.pregrasp_distance = 0.05;
  const PickResult result = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_TRUE(result.picks.empty());
  EXPECT_EQ(result.blocked_per_candidate[0].instances, (std::vector<std::pair<int, int>>{{1, 1}}));
  EXPECT_EQ(result.blocked_per_candidate[0].pregrasp, 1);
  EXPECT_EQ(result.reason_per_candidate[0],
            "every grasp swept collides at clearance level 1: 1 with instance 1 (1 of them at the pre-grasp)");
}

TEST(PickReasons, TheFiltersAndTheBurialSayWhatRemovedEveryGrasp) {
  const mesh::PartModel model(Part());
  const pile::PileModel pile = InTheBin(model, {Eigen::Vector3d(0, 0, 0)});
  const quality::GraspSet set = testing::GraspSetFor(Part(), {FromAbove(0, 0.01, 0.9)});
  PickOptions options;
  options.approach_axis = Eigen::Vector3d(1, 0, 0);  // the grasp approaches along −z: outside a 60° cone about x
  options.approach_half_angle = M_PI / 3;
  const PickResult coned = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(coned.reason_per_candidate[0], "no grasp within the 60° approach cone");
  EXPECT_EQ(coned.swept_per_candidate, std::vector<int>{0});
  options = PickOptions();
  options.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(0.6, 0.6, 0.6));
  EXPECT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), options).reason_per_candidate[0],
            "no grasp with its tool centre point inside the workspace");
  options.approach_axis = Eigen::Vector3d(1, 0, 0);
  options.approach_half_angle = M_PI / 3;
  EXPECT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), options).reason_per_candidate[0],
            "no grasp within the 60° approach cone and the workspace");
  const quality::GraspSet empty = testing::GraspSetFor(Part(), {});
  EXPECT_EQ(PlanPicks(empty, pile, gripper::Gripper::Default()).reason_per_candidate[0], "the grasp set is empty");
}

// What a robot programmer needs of a pick: the opening to command, and a lift pose checked like the grasp.
TEST(PickForTheRobot, TheOpeningIsTheWidthAtTheContactsPlusTheMargin) {
  const mesh::PartModel model(Part());
  const pile::PileModel pile = InTheBin(model, {Eigen::Vector3d(0, 0, 0)});
  quality::Grasp grasp = FromAbove(0, 0.01, 0.9);
  grasp.points.resize(2, 3);
  grasp.points << 0.0, 0.02, 0.01, 0.04, 0.02, 0.01;  // the box's two x faces: 40 mm apart along the closing
  grasp.normals.resize(2, 3);
  grasp.normals << -1, 0, 0, 1, 0, 0;
  const quality::GraspSet set = testing::GraspSetFor(Part(), {grasp});
  PickOptions options;
  ASSERT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), options).picks.size(), 1u);
  EXPECT_NEAR(PlanPicks(set, pile, gripper::Gripper::Default(), options).picks[0].opening, 0.050, 1e-12);
  options.opening_margin = 0.0;
  EXPECT_NEAR(PlanPicks(set, pile, gripper::Gripper::Default(), options).picks[0].opening, 0.040, 1e-12);
  options.opening_margin = 0.06;  // 100 mm: more than the gripper opens
  EXPECT_NEAR(PlanPicks(set, pile, gripper::Gripper::Default(), options).picks[0].opening, 0.080, 1e-12);
  options.opening_margin = -0.001;
  BESTPICK_EXPECT_THROWS_MESSAGE(options.Validate(), InputError, "opening_margin: expected metres in \\[0, 0.1\\]");
}

TEST(PickForTheRobot, ALiftIsCheckedLikeTheGraspAndMovesAlongItsAxis) {
  const mesh::PartModel model(Part());
  // A part 200 mm above the candidate: clear of the grasp and of a short lift, not of a 150 mm one.
  const pile::PileModel pile = InTheBin(model, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.20)});
  const quality::GraspSet set = testing::GraspSetFor(Part(), {FromAbove(0, 0.01, 0.9)});
  PickOptions options;
  options.candidates = {0};
  options.lift_distance = 0.03;
  const PickResult short_lift = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  ASSERT_EQ(short_lift.picks.size(), 1u);
  const Pick& pick = short_lift.picks[0];
  const Eigen::Vector3d approach = pick.camera_from_gripper.linear().col(2);
  EXPECT_LT((pick.camera_from_lift.translation() - (pick.camera_from_gripper.translation() - 0.03 * approach)).norm(),
            1e-12);
  options.lift_distance = 0.15;
  const PickResult long_lift = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_TRUE(long_lift.picks.empty());
  EXPECT_EQ(long_lift.blocked_per_candidate[0].lift, 1);
  EXPECT_EQ(long_lift.blocked_per_candidate[0].pregrasp, 0);
  EXPECT_EQ(long_lift.reason_per_candidate[0],
            "every grasp swept collides at clearance level 1: 1 with instance 1 (1 of them at the lift)");
  // 100 mm sideways along −x instead: clear of the part above and of the bin's wall, and moved along that axis.
  options.lift_distance = 0.10;
  options.lift_axis = Eigen::Vector3d(-2, 0, 0);
  const PickResult sideways = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  ASSERT_EQ(sideways.picks.size(), 1u);
  EXPECT_LT((sideways.picks[0].camera_from_lift.translation() - sideways.picks[0].camera_from_gripper.translation() -
             Eigen::Vector3d(-0.10, 0, 0))
                .norm(),
            1e-12);
  options.lift_distance = 1.5;
  BESTPICK_EXPECT_THROWS_MESSAGE(options.Validate(), InputError, "lift_distance: expected metres in \\[0, 1\\]");
  options.lift_distance = 0.1;
  options.lift_axis = Eigen::Vector3d::Zero();
  BESTPICK_EXPECT_THROWS_MESSAGE(options.Validate(), InputError, "lift_axis: expected a finite non-zero direction");
}

// η by budget: the whole set when its sweep fits, else the most grasps per candidate that fit, chosen from the
// count of checks (never a clock).
std::vector<quality::Grasp> ManyGrasps(int n) {
  std::vector<quality::Grasp> grasps;
  for (int i = 0; i < n; ++i) grasps.push_back(FromAbove(i, 0.004 + 0.012 * i / n, 0.9 - 0.5 * i / n));
  return grasps;
}

TEST(SweepBudget, TheWholeSetWhenItFitsTheBestThatFitOtherwise) {
  const mesh::PartModel model(Part());
  const pile::PileModel pile = InTheBin(model, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0, 0)});
  const quality::GraspSet set = testing::GraspSetFor(Part(), ManyGrasps(150));
  PickOptions all;
  all.eta = 0;
  const PickResult whole = PlanPicks(set, pile, gripper::Gripper::Default(), all);
  PickOptions automatic;
  ASSERT_EQ(automatic.eta, PickOptions::kEtaAuto);  // the default
  const PickResult fits = PlanPicks(set, pile, gripper::Gripper::Default(), automatic);
  EXPECT_TRUE(fits.whole_set);
  EXPECT_EQ(fits.eta, 150);
  EXPECT_EQ(fits.picks.size(), whole.picks.size());
  EXPECT_EQ(fits.checks, whole.checks);
  EXPECT_EQ(fits.swept_per_candidate, (std::vector<int>{150, 150}));

  // 300 checks: 2 candidates × 3 levels × 50 grasps.
  automatic.sweep_budget = 300 / PickOptions::kBudgetChecksPerSecond;
  const PickResult cut = PlanPicks(set, pile, gripper::Gripper::Default(), automatic);
  EXPECT_FALSE(cut.whole_set);
  EXPECT_EQ(cut.eta, 50);
  EXPECT_EQ(cut.swept_per_candidate, (std::vector<int>{50, 50}));
  EXPECT_LE(cut.checks, 300);
  // The budget's η grasps skip near-duplicates (the default spread under eta auto): those of η = 50 at that spread.
  EXPECT_EQ(cut.spread, PickOptions::kBudgetSpread);
  PickOptions fifty;
  fifty.eta = 50;
  EXPECT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), fifty).spread, 0);  // a given η: the top η by Q
  fifty.spread = PickOptions::kBudgetSpread;
  const PickResult top = PlanPicks(set, pile, gripper::Gripper::Default(), fifty);
  ASSERT_EQ(cut.picks.size(), top.picks.size());
  for (size_t i = 0; i < top.picks.size(); ++i) EXPECT_EQ(cut.picks[i].grasp, top.picks[i].grasp);

  // A pre-grasp doubles what a pair may cost: 25 grasps of each.
  automatic.pregrasp_distance = 0.01;
  EXPECT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), automatic).eta, 25);
  automatic.pregrasp_distance = 0;
  // A candidate the workspace leaves without a grasp gives its share to the other one.
  automatic.workspace = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.1, 1, 1));
  const PickResult shared = PlanPicks(set, pile, gripper::Gripper::Default(), automatic);
  EXPECT_EQ(shared.eta, 100);
  EXPECT_EQ(shared.swept_per_candidate, (std::vector<int>{100, 0}));
  // Too small a budget still sweeps the best grasp of each candidate.
  automatic.workspace.reset();
  automatic.sweep_budget = 1e-9;
  EXPECT_EQ(PlanPicks(set, pile, gripper::Gripper::Default(), automatic).swept_per_candidate, (std::vector<int>{1, 1}));
}

TEST(SweepBudget, ASpreadSkipsNearDuplicatesOfABetterGrasp) {
  const mesh::PartModel model(Part());
  // The part alone in free space: every grasp swept is a pick, so the picks show which were swept.
  const pile::PileModel pile = pile::PileModel::FromParts(model, {Eigen::Isometry3d::Identity()});
  // Grasps 0-2 at one place (2 mm apart), grasp 3 turned about the approach, grasp 4 from the other side.
  std::vector<quality::Grasp> grasps = {FromAbove(0, 0.010, 0.9), FromAbove(1, 0.012, 0.8), FromAbove(2, 0.008, 0.7)};
  quality::Grasp turned = FromAbove(3, 0.010, 0.6);
  turned.X_PG = turned.X_PG * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());  // same TCP and approach
  quality::Grasp below = FromAbove(4, 0.010, 0.5);
  below.X_PG = below.X_PG * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());  // approach from below
  grasps.push_back(turned);
  grasps.push_back(below);
  const quality::GraspSet set = testing::GraspSetFor(Part(), grasps);
  const auto swept = [&](double spread) {
    PickOptions options;
    options.eta = 2;
    options.clearance_levels = {1};
    options.spread = spread;
    const PickResult result = PlanPicks(set, pile, gripper::Gripper::Default(), options);
    EXPECT_EQ(result.checks, 2);  // the same count of checks either way
    return result;
  };
  // The top 2 by Q: grasps 0 and 1. With a 5 mm spread, 1 and 2 (2 mm from 0, the same approach) and 3 (the
  // same TCP and approach) are near-duplicates of 0; 4 approaches from the other side.
  EXPECT_EQ(swept(0).swept_per_candidate, std::vector<int>{2});
  std::vector<int> top, spread;
  for (const Pick& p : swept(0).picks) top.push_back(p.grasp);
  for (const Pick& p : swept(0.005).picks) spread.push_back(p.grasp);
  std::sort(top.begin(), top.end());
  std::sort(spread.begin(), spread.end());
  EXPECT_EQ(top, (std::vector<int>{0, 1}));
  EXPECT_EQ(spread, (std::vector<int>{0, 4}));
  // The default spread: kBudgetSpread when the budget chooses η (two checks here: η = 2), none for a given η.
  PickOptions by_budget;
  by_budget.clearance_levels = {1};
  by_budget.sweep_budget = 2 / PickOptions::kBudgetChecksPerSecond;
  const PickResult budgeted = PlanPicks(set, pile, gripper::Gripper::Default(), by_budget);
  EXPECT_EQ(budgeted.eta, 2);
  EXPECT_EQ(budgeted.spread, PickOptions::kBudgetSpread);
  std::vector<int> chosen;
  for (const Pick& p : budgeted.picks) chosen.push_back(p.grasp);
  std::sort(chosen.begin(), chosen.end());
  EXPECT_EQ(chosen, (std::vector<int>{0, 4}));
  EXPECT_EQ(swept(PickOptions::kSpreadAuto).spread, 0);  // eta = 2 given
  PickOptions bad;
  bad.spread = 0.2;
  BESTPICK_EXPECT_THROWS_MESSAGE(bad.Validate(), InputError, "spread: expected metres in \\[0, 0.1\\]");
}

TEST(SweepBudget, TheSameChoiceOnAnyNumberOfThreads) {
  const mesh::PartModel model(Part());
  const pile::PileModel pile = InTheBin(model, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.05, 0, 0)});
  const quality::GraspSet set = testing::GraspSetFor(Part(), ManyGrasps(120));
  PickOptions options;
  options.sweep_budget = 200 / PickOptions::kBudgetChecksPerSecond;
  SetNumThreads(1);
  const PickResult one = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  SetNumThreads(2);
  const PickResult two = PlanPicks(set, pile, gripper::Gripper::Default(), options);
  EXPECT_EQ(one.eta, two.eta);
  EXPECT_EQ(one.checks, two.checks);
  EXPECT_EQ(one.swept_per_candidate, two.swept_per_candidate);
  EXPECT_EQ(one.reason_per_candidate, two.reason_per_candidate);
  ASSERT_EQ(one.picks.size(), two.picks.size());
  for (size_t i = 0; i < one.picks.size(); ++i) EXPECT_EQ(one.picks[i].grasp, two.picks[i].grasp);
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(one.blocked_per_candidate[c].instances, two.blocked_per_candidate[c].instances);
    EXPECT_EQ(one.blocked_per_candidate[c].bin, two.blocked_per_candidate[c].bin);
  }
}

TEST(SweepBudget, BadBudgetsAndEtasAreRefusedByName) {
  PickOptions options;
  for (const double budget : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(), 10.5}) {
    options.sweep_budget = budget;
    BESTPICK_EXPECT_THROWS_MESSAGE(options.Validate(), InputError, "sweep_budget: expected seconds in \\(0, 10\\]");
  }
  options = PickOptions();
  options.eta = -2;
  BESTPICK_EXPECT_THROWS_MESSAGE(options.Validate(), InputError, "eta: expected");
}

}  // namespace
}  // namespace bestpick::picks
