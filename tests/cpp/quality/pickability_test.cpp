#include "bestpick/quality/pickability.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/resting_poses.hpp"
#include "test_util.hpp"

namespace bestpick::quality {
namespace {

using testing::MakeBox;

constexpr double kPi = 3.14159265358979323846;

// The box part [0, 40] × [0, 30] × [0, 20] mm and its six resting poses.
struct BoxPart {
  mesh::TriangleMesh mesh = MakeBox(0.04, 0.03, 0.02);
  Eigen::Vector3d com{0.02, 0.015, 0.01};
  std::vector<mesh::RestingPose> poses = mesh::ComputeRestingPoses(mesh, com);

  // Index of the pose lying on the face whose outward normal is `down`.
  int Pose(const Eigen::Vector3d& down) const {
    for (size_t i = 0; i < poses.size(); ++i)
      if (poses[i].down_P.dot(down) > 1 - 1e-9) return static_cast<int>(i);
    ADD_FAILURE() << "no pose on " << down.transpose();
    return -1;
  }
};

// A grasp pinching across x with its TCP at `tcp` (part frame), approaching along `approach` (unit, ⊥ x).
Grasp PinchX(const Eigen::Vector3d& tcp, const Eigen::Vector3d& approach, double Q) {
  Grasp g;
  g.X_PG.linear().col(0) = Eigen::Vector3d::UnitX();
  g.X_PG.linear().col(2) = approach;
  g.X_PG.linear().col(1) = approach.cross(Eigen::Vector3d::UnitX());
  g.X_PG.translation() = tcp;
  g.Q = Q;
  g.q = Q;
  return g;
}

// Straight down onto the top face of the box lying on its bottom: the TCP `height` above the table.
Grasp FromAbove(double height, double Q) { return PinchX({0.02, 0.015, height}, {0, 0, -1}, Q); }

GraspSet SetOf(std::vector<Grasp> grasps) {
  GraspSet set;
  for (size_t i = 0; i < grasps.size(); ++i) grasps[i].id = static_cast<int>(i);
  set.grasps = std::move(grasps);
  return set;
}

TEST(Pickability, StraightDownOntoTheTopFace) {
  const BoxPart part;
  const auto gripper = gripper::Gripper::Default();  // fingertips 5 mm past the TCP
  const auto result = PickableFromAbove(SetOf({FromAbove(0.012, 0.8)}), gripper, part.poses);
  ASSERT_EQ(result.size(), part.poses.size());
  const int bottom = part.Pose({0, 0, -1});
  EXPECT_EQ(result[bottom].pickable, 1);
  EXPECT_EQ(result[bottom].best_grasp, 0);
  EXPECT_DOUBLE_EQ(result[bottom].best_Q, 0.8);
  // Lying on any other face the same grasp comes from the side (90°) or from below (180°).
  for (size_t i = 0; i < result.size(); ++i) {
    if (static_cast<int>(i) == bottom) continue;
    EXPECT_EQ(result[i].pickable, 0) << "pose " << i;
    EXPECT_EQ(result[i].best_grasp, -1) << "pose " << i;
    EXPECT_EQ(result[i].best_Q, -1) << "pose " << i;
  }
}

TEST(Pickability, TiltWithinTheCone) {
  const BoxPart part;
  const auto gripper = gripper::Gripper::Default();
  const int bottom = part.Pose({0, 0, -1});
  // Tilted about x (in the pinch plane's normal direction) by 30° and 60°, TCP high enough for the tips to clear.
  auto tilted = [](double angle) {
    return PinchX({0.02, 0.015, 0.03}, Eigen::Vector3d(0, std::sin(angle), -std::cos(angle)), 0.5);
  };
  const GraspSet set = SetOf({tilted(kPi / 6), tilted(kPi / 3)});
  auto result = PickableFromAbove(set, gripper, part.poses);
  EXPECT_EQ(result[bottom].pickable, 1);
  EXPECT_EQ(result[bottom].best_grasp, 0);
  PickabilityOptions wide;
  wide.max_tilt = kPi / 3 + 1e-9;
  result = PickableFromAbove(set, gripper, part.poses, wide);
  EXPECT_EQ(result[bottom].pickable, 2);
  PickabilityOptions vertical;
  vertical.max_tilt = 0;
  result = PickableFromAbove(SetOf({FromAbove(0.012, 0.8)}), gripper, part.poses, vertical);
  EXPECT_EQ(result[bottom].pickable, 1);  // exactly straight down passes a zero tilt
}

TEST(Pickability, FingertipsMustNotGoBelowTheTable) {
  const BoxPart part;
  const auto gripper = gripper::Gripper::Default();
  const double tip = gripper.params().tip;
  const int bottom = part.Pose({0, 0, -1});
  // TCP at tip: the fingertips touch the table (allowed); 1 µm lower they go through it.
  auto result = PickableFromAbove(SetOf({FromAbove(tip, 0.8)}), gripper, part.poses);
  EXPECT_EQ(result[bottom].pickable, 1);
  result = PickableFromAbove(SetOf({FromAbove(tip - 1e-6, 0.8)}), gripper, part.poses);
  EXPECT_EQ(result[bottom].pickable, 0);
  // Enlarged fingers (level 3 lengthens them by 7 % about their centres) reach deeper.
  PickabilityOptions level3;
  level3.clearance = gripper::Clearance::Level(3);
  result = PickableFromAbove(SetOf({FromAbove(tip + 1e-4, 0.8)}), gripper, part.poses, level3);
  EXPECT_EQ(result[bottom].pickable, 0);
  result = PickableFromAbove(SetOf({FromAbove(0.02, 0.8)}), gripper, part.poses, level3);
  EXPECT_EQ(result[bottom].pickable, 1);
  // Tilted by 30° within the pinch plane (about y): the TCP is 8 mm up, above the straight-down limit of 5 mm, but
  // the lower finger swings 22.5 mm down and goes through the table.
  Grasp tilted = FromAbove(0.008, 0.5);
  tilted.X_PG.linear() = Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitY()).toRotationMatrix() * tilted.X_PG.linear();
  result = PickableFromAbove(SetOf({tilted}), gripper, part.poses);
  EXPECT_EQ(result[bottom].pickable, 0);
  tilted.X_PG.translation().z() = 0.03;
  result = PickableFromAbove(SetOf({tilted}), gripper, part.poses);
  EXPECT_EQ(result[bottom].pickable, 1);
}

TEST(Pickability, BestGraspIsTheBestEligibleOne) {
  const BoxPart part;
  const auto gripper = gripper::Gripper::Default();
  const int bottom = part.Pose({0, 0, -1});
  Grasp unstable = FromAbove(0.012, -1);
  Grasp infeasible = FromAbove(0.012, 0.95);
  infeasible.feasible = false;
  const GraspSet set = SetOf({
      FromAbove(0.001, 0.9),  // the best Q, but its fingers go through the table
      infeasible,             // never usable
      FromAbove(0.012, 0.7),  // the best usable one ...
      FromAbove(0.015, 0.5),
      FromAbove(0.014, 0.7),  // ... and not this later one of equal Q
      unstable,
  });
  const auto result = PickableFromAbove(set, gripper, part.poses);
  EXPECT_EQ(result[bottom].pickable, 3);
  EXPECT_EQ(result[bottom].best_grasp, 2);
  EXPECT_DOUBLE_EQ(result[bottom].best_Q, 0.7);

  // The part on its +y side: only a grasp coming along +y (down in that pose) can pick it.
  const int side = part.Pose({0, 1, 0});
  const GraspSet sideways = SetOf({PinchX({0.02, 0.02, 0.01}, {0, 1, 0}, 0.3), FromAbove(0.012, 0.7)});
  const auto on_side = PickableFromAbove(sideways, gripper, part.poses);
  EXPECT_EQ(on_side[side].pickable, 1);
  EXPECT_EQ(on_side[side].best_grasp, 0);
  EXPECT_EQ(on_side[bottom].best_grasp, 1);

  // No grasps: every pose has nothing.
  for (const auto& entry : PickableFromAbove(GraspSet(), gripper, part.poses)) {
    EXPECT_EQ(entry.pickable, 0);
    EXPECT_EQ(entry.best_grasp, -1);
  }
  EXPECT_TRUE(PickableFromAbove(set, gripper, {}).empty());
}

TEST(Pickability, RejectsBadInput) {
  const BoxPart part;
  const auto gripper = gripper::Gripper::Default();
  const GraspSet set = SetOf({FromAbove(0.012, 0.8)});
  PickabilityOptions options;
  for (double bad : {-0.1, 3.2, std::nan(""), std::numeric_limits<double>::infinity()}) {
    options.max_tilt = bad;
    BESTPICK_EXPECT_THROWS_MESSAGE(PickableFromAbove(set, gripper, part.poses, options), InputError,
                                   "maximum tilt must be in \\[0, π\\] rad");
  }
  options.max_tilt = kPi;  // the whole sphere is allowed
  EXPECT_NO_THROW(PickableFromAbove(set, gripper, part.poses, options));
  options = {};
  options.clearance.margin = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(PickableFromAbove(set, gripper, part.poses, options), InputError, "clearance");

  auto poses = part.poses;
  poses[1].down_P = Eigen::Vector3d::Zero();
  BESTPICK_EXPECT_THROWS_MESSAGE(PickableFromAbove(set, gripper, poses), InputError,
                                 "resting pose 1: down_P must be a finite unit vector");
  poses = part.poses;
  poses[2].support_P.clear();
  BESTPICK_EXPECT_THROWS_MESSAGE(PickableFromAbove(set, gripper, poses), InputError,
                                 "resting pose 2 has no support polygon");
  GraspSet broken = set;
  broken.grasps[0].X_PG.translation().x() = std::nan("");
  BESTPICK_EXPECT_THROWS_MESSAGE(PickableFromAbove(broken, gripper, part.poses), InputError,
                                 "grasp 0 \\(id 0\\) has a pose that is not finite");
}

}  // namespace
}  // namespace bestpick::quality
