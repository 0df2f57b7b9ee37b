// PileModel::FromParts: a pile of known parts without a surface (Section 4.2.1 of the paper), every part an
// obstacle, the bin's floor and walls too, and free space everywhere else.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "test_util.hpp"

namespace bestpick::pile {
// The test speaks the modules around this one.
using namespace bestpick::perception;
namespace {

// A 40 × 40 × 20 mm box part (its frame at a corner) lying on the floor of the default bin at x = x0.
Eigen::Isometry3d OnFloor(double x0) { return Eigen::Isometry3d(Eigen::Translation3d(x0, -0.02, 0.0)); }

const Eigen::Vector3d kCube(0.01, 0.01, 0.01);

Eigen::Isometry3d At(double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); }

TEST(PileFromParts, EveryPartAndTheBinAreSolidAndTheRestIsFree) {
  const PartModel part(testing::MakeBox(0.04, 0.04, 0.02));
  const PileModel pile = PileModel::FromParts(part, {OnFloor(-0.1), OnFloor(0.05)}, Bin());
  EXPECT_FALSE(pile.has_surface());
  EXPECT_EQ(pile.num_instances(), 2);
  EXPECT_TRUE(pile.has_bin());
  ASSERT_NE(pile.part(), nullptr);
  EXPECT_TRUE(pile.stage_times().empty());
  EXPECT_EQ(pile.filled_fraction(), 0.0);
  BESTPICK_EXPECT_THROWS_MESSAGE(pile.surface(), Error, "no surface");
  // Each part: crossing its top, inside it.
  EXPECT_TRUE(pile.Collides(kCube, At(-0.08, 0.0, 0.022)));
  EXPECT_TRUE(pile.Collides(kCube, At(0.07, 0.0, 0.01)));
  // Between the parts, above them, and high above the bin: free (no surface, nothing is "behind" anything).
  EXPECT_FALSE(pile.Collides(kCube, At(-0.02, 0.0, 0.01)));
  EXPECT_FALSE(pile.Collides(kCube, At(0.07, 0.0, 0.03)));
  EXPECT_FALSE(pile.Collides(kCube, At(0.0, 0.0, 0.5)));
  // The floor (below z = 0) and a wall (inner face at x = 0.2).
  EXPECT_TRUE(pile.Collides(kCube, At(0.0, 0.0, 0.002)));
  EXPECT_TRUE(pile.Collides(kCube, At(0.198, 0.0, 0.06)));
  EXPECT_FALSE(pile.Collides(kCube, At(0.19, 0.0, 0.06)));
  // The viewer's mesh: two parts and the bin's five boxes, nothing else.
  EXPECT_EQ(pile.Mesh().num_faces(), 2 * 12 + 5 * 12);
}

TEST(PileFromParts, WithoutABinOnlyThePartsAreSolidAndTheFrameIsTheBinsWorld) {
  const PartModel part(testing::MakeBox(0.04, 0.04, 0.02));
  const PileModel free = PileModel::FromParts(part, {OnFloor(0.05)});
  EXPECT_FALSE(free.has_bin());
  EXPECT_FALSE(free.Collides(kCube, At(0.0, 0.0, 0.002)));  // no floor
  EXPECT_TRUE(free.Collides(kCube, At(0.07, 0.0, 0.01)));
  EXPECT_TRUE(free.Collides({0.06, 0.06, 0.03}, At(0.07, 0.0, 0.01)));  // enclosing the part
  // A bin standing 1 m up in the frame: its floor is there, not at z = 0.
  Bin raised;
  raised.world_from_bin = At(0.0, 0.0, 1.0);
  const PileModel pile = PileModel::FromParts(part, {}, raised);
  EXPECT_EQ(pile.num_instances(), 0);
  ASSERT_NE(pile.part(), nullptr);  // the part a grasp set is checked against, even for an empty pile
  EXPECT_FALSE(pile.Collides(kCube, At(0.0, 0.0, 0.002)));
  EXPECT_TRUE(pile.Collides(kCube, At(0.0, 0.0, 1.002)));
}

// Collides visits only the instances near a box (bounding spheres sorted by x): on a jumbled pile of 200 con-rod
// sized bars, every answer for 5,000 random boxes of gripper sizes equals the test against every instance.
TEST(PileFromParts, TheInstanceIndexGivesTheAnswersOfTheExhaustiveTest) {
  const PartModel part(testing::CentredBox(0.15, 0.06, 0.02));
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::srand(11);  // Eigen's UnitRandom draws from std::rand
  const auto rotation = [] { return Eigen::Quaterniond::UnitRandom().toRotationMatrix(); };
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 200; ++i) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation();
    pose.translation() = Eigen::Vector3d(0.8 * unit(random), 0.6 * unit(random), 0.9 + 0.1 * unit(random));
    poses.push_back(pose);
  }
  const PileModel pile = PileModel::FromParts(part, poses, std::nullopt);
  int collisions = 0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d size(0.005 + 0.03 * unit(random), 0.005 + 0.03 * unit(random), 0.01 + 0.1 * unit(random));
    Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
    box.linear() = rotation();
    box.translation() =
        Eigen::Vector3d(-0.1 + 1.0 * unit(random), -0.1 + 0.8 * unit(random), 0.85 + 0.2 * unit(random));
    bool exhaustive = false;
    for (const auto& pose : poses) exhaustive = exhaustive || part.BoxCollides(size, pose.inverse() * box);
    ASSERT_EQ(pile.Collides(size, box), exhaustive) << "box " << k;
    collisions += exhaustive;
  }
  // Both answers occur often enough for the comparison to mean something.
  EXPECT_GT(collisions, 500);
  EXPECT_LT(collisions, 4500);
}

TEST(PileFromParts, RefusesBadPosesAndBins) {
  const PartModel part(testing::MakeBox(0.04, 0.04, 0.02));
  Eigen::Isometry3d bad = OnFloor(0.0);
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  BESTPICK_EXPECT_THROWS_MESSAGE(PileModel::FromParts(part, {OnFloor(0.0), bad}), InputError,
                                 "part 1 has a non-finite pose");
  Bin flat;
  flat.wall_height = 0;
  EXPECT_THROW(PileModel::FromParts(part, {OnFloor(0.0)}, flat), InputError);
}

}  // namespace
}  // namespace bestpick::pile
