// The plausibility limits of grasp generation: inputs that are typing, unit or frame errors are refused
// before any work, with a message that names the value, the limit and what to change. Each case is one the
// hostile-input campaign found hanging or ending in an internal error.
#include <chrono>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/core/units.hpp"
#include "bestpick/grasp/sampling_grid.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/wireframe.hpp"
#include "bestpick/quality/generate.hpp"
#include "test_util.hpp"

namespace bestpick::quality {
namespace {

using testing::CentredBox;

GenerateOptions WithAngleStep(double angle_step) {
  GenerateOptions o;
  o.angle_step = angle_step;
  return o;
}

const mesh::Wireframe kAlongY({{Eigen::Vector3d(0, -0.04, 0), Eigen::Vector3d(0, 0.04, 0)}});

TEST(FormatLength, MillimetresBelowTenMetresAndMetresAbove) {
  EXPECT_EQ(FormatLength(0.0123), "12 mm");
  EXPECT_EQ(FormatLength(0.0025), "2.5 mm");
  EXPECT_EQ(FormatLength(0.00035), "0.35 mm");
  EXPECT_EQ(FormatLength(10), "10 m");
  EXPECT_EQ(FormatLength(1e30), "1e+30 m");
}

// `generate --threads 100000` crashed the process.
TEST(Parallel, RefusesMoreThreadsThanTheLimit) {
  const int before = GetNumThreads();
  BESTPICK_EXPECT_THROWS_MESSAGE(SetNumThreads(100000), InputError, "^threads: expected at most 1024, got 100000$");
  EXPECT_EQ(GetNumThreads(), before);
  SetNumThreads(kMaxThreads);
  EXPECT_EQ(GetNumThreads(), kMaxThreads);
  SetNumThreads(0);
  EXPECT_EQ(GetNumThreads(), before);
}

TEST(SamplingGrid, CountsWithoutBuildingAndRefusesAGridOverTheBudget) {
  const mesh::Wireframe wire({{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0)},
                              {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0.0171, 0)}});
  for (const double angle_step : {1.6, 0.3, 0.11, 0.05}) {
    const grasp::SamplingGrid grid(wire, 0.003, angle_step);
    EXPECT_EQ(grasp::SamplingGrid::CountSamples(wire, 0.003, angle_step), static_cast<double>(grid.num_samples()));
  }
  // `--angle-step 1e-6` ended in bad_alloc and `--step 1e-9` in "vector larger than max_size()".
  BESTPICK_EXPECT_THROWS_MESSAGE(
      grasp::SamplingGrid(wire, 0.003, 1e-6), InputError,
      "^the grid would have [0-9.]+e\\+14 samples, more than the limit of 50000000: choose a "
      "larger step \\(Δd = 3 mm now\\) or angle step \\(1e-06 rad now\\)$");
  BESTPICK_EXPECT_THROWS_MESSAGE(grasp::SamplingGrid(wire, 1e-9, 0.3), InputError,
                                 "the grid would have .* samples, more than the limit of 50000000");
  BESTPICK_EXPECT_THROWS_MESSAGE(grasp::SamplingGrid(wire, 0.003, 1e-300), InputError, "more than the limit");
}

TEST(Wireframe, RefusesTooManySegmentsAndFarCoordinates) {
  std::vector<mesh::Segment> many(mesh::kMaxWireframeSegments + 1,
                                  {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e-5, 0, 0)});
  BESTPICK_EXPECT_THROWS_MESSAGE(mesh::Wireframe{many}, InputError,
                                 "^wire-frame: 1001 segments, more than the limit of 1000$");
  many.pop_back();
  EXPECT_NO_THROW(mesh::Wireframe{many});
  // A coordinate of 1e300 or 2^64, and a 2e30 m segment.
  for (const double far : {1e300, 18446744073709551616.0, 2e30}) {
    BESTPICK_EXPECT_THROWS_MESSAGE(mesh::Wireframe({{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, far, 0)}}),
                                   InputError, "^wire-frame: segment 0 has an end point farther than 1 km");
  }
}

TEST(Generate, RefusesAPartOfImplausibleSizeOrPlace) {
  const gripper::Gripper gripper = gripper::Gripper::Default();
  const auto box = CentredBox(0.04, 0.1, 0.03);
  // Scaled by 10^6 (millimetres read as... kilometres): 40 km across.
  const mesh::TriangleMesh huge(box.vertices() * 1e6, box.faces());
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(huge, kAlongY, gripper), InputError,
                                 "^the part is 1e\\+05 m across, outside the plausible 0.1 mm to 10 m");
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(huge, gripper), InputError, "outside the plausible 0.1 mm to 10 m");
  const mesh::TriangleMesh tiny(box.vertices() * 1e-6, box.faces());
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(tiny, kAlongY, gripper), InputError, "^the part is 0.0001 mm across");
  // Moved 1 km away from its frame's origin.
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(1000, 0, 0);
  const mesh::TriangleMesh moved = box.Transformed(away);
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(moved, gripper), InputError,
                                 "^the part lies 1000 m from its frame's origin, more than 10 m");
  BESTPICK_EXPECT_THROWS_MESSAGE(EvaluateGrasps(moved, gripper, {GraspPose{}}, WithAngleStep(0.3)), InputError,
                                 "from its frame's origin");
}

TEST(Generate, RefusesAWireframeAwayFromThePartNamingTheDistance) {
  const gripper::Gripper gripper = gripper::Gripper::Default();
  const auto box = CentredBox(0.04, 0.1, 0.03);
  // 1 m above the part (the campaign's case): the box's top is at z = 0.015.
  const mesh::Wireframe above({{Eigen::Vector3d(0, -0.04, 1.015), Eigen::Vector3d(0, 0.04, 1.015)}});
  const auto started = std::chrono::steady_clock::now();
  BESTPICK_EXPECT_THROWS_MESSAGE(
      GenerateGrasps(box, above, gripper), InputError,
      "^wire-frame: segment 0 lies 1000 mm from the part, beyond the 61 mm the gripper reaches");
  // Refused before any work, not after a grid of millions of samples.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 5.0);
  // One far segment among near ones is named by its index; one that passes beside the part is kept.
  const mesh::Wireframe mixed({kAlongY.segments()[0],
                               {Eigen::Vector3d(0.05, -0.04, 0), Eigen::Vector3d(0.05, 0.04, 0)},
                               {Eigen::Vector3d(0.5, 0.5, 0), Eigen::Vector3d(0.5, 0.6, 0)}});
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(box, mixed, gripper), InputError, "^wire-frame: segment 2 lies 658 mm");
  // A segment crossing the part diagonally from far outside is near the part in its middle.
  const mesh::Wireframe crossing({{Eigen::Vector3d(-0.4, -0.4, 0), Eigen::Vector3d(0.4, 0.4, 0)}});
  GenerateOptions o;
  o.step = 0.01;
  EXPECT_NO_THROW(GenerateGrasps(box, crossing, gripper, o));
}

}  // namespace
}  // namespace bestpick::quality
