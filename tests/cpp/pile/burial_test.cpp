// Burial: known answers on a hand-made depth map (a box under a cover plate, a hole, the tolerance), and a rendered
// pile with a con-rod buried on purpose under another one, checked against the renderer's ground truth.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/pile/burial.hpp"
#include "bestpick/synth/render.hpp"
#include "test_util.hpp"

namespace bestpick::pile {
// The test speaks the modules around this one.
using namespace bestpick::perception;
namespace {

constexpr double kFloor = 1.0;  // the floor's depth [m]

// A 40 × 40 × 20 mm box lying on a floor 1 m from the camera, centred on the optical axis, its top 20 mm nearer.
struct BoxScene {
  mesh::PartModel part{testing::MakeBox(0.04, 0.04, 0.02)};
  StereoCamera camera;
  Eigen::Isometry3d camera_from_part = Eigen::Isometry3d::Identity();
  ImageF depth;

  BoxScene() {
    camera.intrinsics = PinholeCamera{160, 120, 800.0, 800.0, 79.5, 59.5};
    camera_from_part.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // part z towards the camera
    camera_from_part.translation() = Eigen::Vector3d(-0.02, 0.02, kFloor);
    depth = ImageF::Constant(120, 160, static_cast<float>(kFloor));
    Paint(0.02, 0.02, kFloor - 0.02);  // the box's top
  }
  // Sets the depth to `value` (default z) where the ray meets the plane z inside |x| < half_x, |y| < half_y, x < x_max,
  // y < y_max (camera frame).
  void Paint(double half_x, double half_y, double z, double x_max = 1e9, double y_max = 1e9, float value = -1) {
    for (int v = 0; v < depth.rows(); ++v) {
      for (int u = 0; u < depth.cols(); ++u) {
        const Eigen::Vector3d p = camera.intrinsics.PixelRay(u, v) * z;
        if (std::abs(p.x()) < half_x && std::abs(p.y()) < half_y && p.x() < x_max && p.y() < y_max)
          depth(v, u) = value >= 0 ? value : static_cast<float>(z);
      }
    }
  }
  PileModel Pile() const {
    PileOptions options;
    options.downsample = 2;
    return PileModel::FromDepth(depth, camera, {camera_from_part}, &part, std::nullopt, options);
  }
};

TEST(Burial, AnUncoveredPartIsNotBuriedAHalfCoveredOneIsHalfBuried) {
  BoxScene scene;
  const Burial open = MeasureBurial(scene.Pile(), scene.part, scene.camera_from_part);
  // The box's top is 40 mm wide at 0.98 m: 16 grid pixels a side at fx = 400 (the down-sampled grid).
  EXPECT_NEAR(open.silhouette, 16 * 16, 2 * 17 + 1);
  EXPECT_EQ(open.measured, open.silhouette);
  EXPECT_EQ(open.covered, 0);
  EXPECT_EQ(open.burial(), 0.0);
  EXPECT_EQ(open.unmeasured(), 0.0);

  // A plate 30 mm nearer the camera over the box's half x < 0.
  scene.Paint(0.05, 0.05, kFloor - 0.05, 0.0);
  const Burial half = MeasureBurial(scene.Pile(), scene.part, scene.camera_from_part);
  EXPECT_EQ(half.silhouette, open.silhouette);
  EXPECT_NEAR(half.burial(), 0.5, 0.07);
  // MeasureBurials() gives the same for the model's instance.
  const std::vector<Burial> all = MeasureBurials(scene.Pile());
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].covered, half.covered);
}

TEST(Burial, PixelsWithoutAMeasurementAreLeftOutAndCountedApart) {
  BoxScene scene;
  scene.Paint(0.05, 0.05, kFloor - 0.05, 0.0);      // the plate over x < 0
  scene.Paint(0.05, 0.05, kFloor, 1e9, 0.0, 0.0f);  // no depth over y < 0 (0 = no measurement)
  const Burial burial = MeasureBurial(scene.Pile(), scene.part, scene.camera_from_part);
  EXPECT_NEAR(burial.unmeasured(), 0.5, 0.07);
  EXPECT_EQ(burial.measured + (burial.silhouette - burial.measured), burial.silhouette);
  // Of the measured half (y > 0), the plate covers half: the holes do not count as covered or seen.
  EXPECT_NEAR(burial.burial(), 0.5, 0.1);
  EXPECT_NEAR(static_cast<double>(burial.covered) / burial.silhouette, 0.25, 0.06);
}

TEST(Burial, ToleranceDecidesAMeasurementJustInFront) {
  BoxScene scene;
  scene.Paint(0.05, 0.05, kFloor - 0.023);  // 3 mm in front of the box's top, over all of it
  const PileModel pile = scene.Pile();
  EXPECT_EQ(MeasureBurial(pile, scene.part, scene.camera_from_part).burial(), 0.0);  // default 5 mm: sensor noise
  BurialOptions tight;
  tight.tolerance = 0.001;
  EXPECT_EQ(MeasureBurial(pile, scene.part, scene.camera_from_part, tight).burial(), 1.0);
}

TEST(Burial, APartOutsideTheViewHasNoSilhouetteAndNoBurial) {
  const BoxScene scene;
  const PileModel pile = scene.Pile();
  Eigen::Isometry3d aside = scene.camera_from_part;
  aside.translation().x() += 2.0;  // 2 m to the side at 1 m: outside the image
  const Burial outside = MeasureBurial(pile, scene.part, aside);
  EXPECT_EQ(outside.silhouette, 0);
  EXPECT_TRUE(std::isnan(outside.burial()));
  EXPECT_TRUE(std::isnan(outside.unmeasured()));
  Eigen::Isometry3d behind = scene.camera_from_part;
  behind.translation().z() = -1.0;  // behind the camera
  EXPECT_EQ(MeasureBurial(pile, scene.part, behind).silhouette, 0);
  Eigen::Isometry3d huge_offset = scene.camera_from_part;
  huge_offset.translation().x() = 1e12;  // projects beyond any int
  EXPECT_EQ(MeasureBurial(pile, scene.part, huge_offset).silhouette, 0);
}

TEST(Burial, RefusesBadOptionsAPoseThatIsNotFiniteAndAModelWithoutSurface) {
  const BoxScene scene;
  const PileModel pile = scene.Pile();
  BurialOptions options;
  options.tolerance = -0.001;
  BESTPICK_EXPECT_THROWS_MESSAGE(MeasureBurial(pile, scene.part, scene.camera_from_part, options), InputError,
                                 "burial options.tolerance: expected metres >= 0, got -0.001");
  options.tolerance = std::nan("");
  BESTPICK_EXPECT_THROWS_MESSAGE(options.Validate(), InputError, "tolerance: expected metres >= 0");
  Eigen::Isometry3d bad = scene.camera_from_part;
  bad.translation().x() = std::nan("");
  BESTPICK_EXPECT_THROWS_MESSAGE(MeasureBurial(pile, scene.part, bad), InputError,
                                 "camera_from_part: expected a finite pose");
  const PileModel known = PileModel::FromParts(scene.part, {scene.camera_from_part});
  BESTPICK_EXPECT_THROWS_MESSAGE(MeasureBurial(known, scene.part, scene.camera_from_part), Error, "no measured depth");
}

// A rendered pile: con-rod 0 on the bin's floor with con-rod 1 lying on it (the same way round, 12 mm along its
// axis), con-rod 2 alone on the floor beside them.
struct RenderedPile {
  mesh::TriangleMesh conrod = mesh::MakeConrod();
  mesh::PartModel part{conrod};
  Bin bin;
  std::vector<Eigen::Isometry3d> world_from_parts;
  StereoCamera camera = StereoCamera::LookingDown(Eigen::Vector3d::Zero(), 1.0);
  synth::RenderScene scene;

  RenderedPile() {
    const Eigen::AlignedBox3d box = part.surface_bvh().bounds();
    const double thickness = box.max().z() - box.min().z();
    const Eigen::Vector3d centre = box.center();
    const auto at = [&](double x, double y, double z, double yaw) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      pose.translation() =
          Eigen::Vector3d(x, y, z - box.min().z()) - pose.linear() * Eigen::Vector3d(centre.x(), centre.y(), 0);
      return pose;
    };
    world_from_parts = {at(-0.06, -0.05, 0.0, 0.3),
                        at(-0.06 + 0.012 * std::cos(0.3), -0.05 + 0.012 * std::sin(0.3), thickness + 0.0005, 0.3),
                        at(0.09, 0.07, 0.0, -1.0)};
    scene = synth::RenderScene::FromParts(conrod, world_from_parts, &bin);
  }
  std::vector<Eigen::Isometry3d> CameraFromParts() const {
    std::vector<Eigen::Isometry3d> out;
    for (const Eigen::Isometry3d& pose : world_from_parts) out.push_back(camera.world_from_left.inverse() * pose);
    return out;
  }
  // The ground truth: the share of each part's silhouette (rendered alone) that the full render does not show.
  std::vector<double> TrueCovered() const {
    const std::vector<double> visible =
        synth::VisibleFractions(scene, camera.intrinsics, camera.world_from_left, {0, 1, 2});
    std::vector<double> covered;
    for (const double v : visible) covered.push_back(1 - v);
    return covered;
  }
};

TEST(Burial, ABuriedConrodInARenderedPileIsBuriedTheOneOnTopIsNot) {
  const RenderedPile pile;
  const std::vector<double> truth = pile.TrueCovered();
  ASSERT_GT(truth[0], 0.5);  // the pile is what the test means: 0 under 1, 1 and 2 in the open
  ASSERT_LT(truth[1], 0.01);
  ASSERT_LT(truth[2], 0.01);
  // The exact depth and a depth sensor's (dropouts at edges and grazing angles, projector shadows, noise).
  const ImageF exact = synth::RenderDepth(pile.scene, pile.camera.intrinsics, pile.camera.world_from_left).depth;
  const ImageF sensor = synth::RenderDepthSensor(pile.scene, pile.camera.intrinsics, pile.camera.world_from_left);
  for (const ImageF* depth : {&exact, &sensor}) {
    const PileModel model =
        PileModel::FromDepth(*depth, pile.camera, pile.CameraFromParts(), &pile.part, pile.bin, PileOptions{});
    const std::vector<Burial> burial = MeasureBurials(model);
    ASSERT_EQ(burial.size(), 3u);
    EXPECT_GT(burial[0].burial(), 0.5);
    if (depth == &exact) {
      EXPECT_NEAR(burial[0].burial(), truth[0], 0.1);
    } else {
      // Above the truth: the buried part's visible slivers lie at depth edges, where the sensor drops out.
      EXPECT_GT(burial[0].burial(), truth[0]);
      EXPECT_LT(burial[0].burial(), truth[0] + 0.3);
      EXPECT_GT(burial[0].unmeasured(), 0.2);
    }
    EXPECT_LT(burial[1].burial(), 0.05);
    EXPECT_LT(burial[2].burial(), 0.05);
    for (const Burial& b : burial) EXPECT_GT(b.silhouette, 100);
  }
}

TEST(Burial, SameCountsForAnyThreadCount) {
  const RenderedPile pile;
  const ImageF sensor = synth::RenderDepthSensor(pile.scene, pile.camera.intrinsics, pile.camera.world_from_left);
  const PileModel model =
      PileModel::FromDepth(sensor, pile.camera, pile.CameraFromParts(), &pile.part, pile.bin, PileOptions{});
  // And a con-rod 20 cm from the camera: its box covers enough of the grid for the rows to go to threads.
  Eigen::Isometry3d near =
      Eigen::Isometry3d(Eigen::Translation3d(-0.07, -0.01, 0.2)) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ());
  std::vector<std::vector<int>> counts;
  for (const int threads : {1, 2, 5}) {
    SetNumThreads(threads);
    std::vector<Burial> burial = MeasureBurials(model);
    burial.push_back(MeasureBurial(model, pile.part, near));
    std::vector<int> these;
    for (const Burial& b : burial) these.insert(these.end(), {b.silhouette, b.measured, b.covered});
    counts.push_back(these);
  }
  EXPECT_GT(counts[0][9], 2000);  // the near one's silhouette (its box, over 8192 pixels, goes to threads)
  EXPECT_GT(counts[0][10], 0);    // measured: the pile behind it ...
  EXPECT_EQ(counts[0][11], 0);    // ... does not cover it
  SetNumThreads(0);
  EXPECT_EQ(counts[0], counts[1]);
  EXPECT_EQ(counts[0], counts[2]);
}

// The renders the pile model keeps (io::PileModelFromScene casts them beside SGBM) are what MeasureBurial casts:
// comparing one with the measured depth gives the same counts. The model refuses renders of another pose or grid.
TEST(Burial, AKeptRenderGivesTheSameCountsAndTheModelRefusesAWrongOne) {
  const RenderedPile pile;
  const ImageF sensor = synth::RenderDepthSensor(pile.scene, pile.camera.intrinsics, pile.camera.world_from_left);
  PileModel model =
      PileModel::FromDepth(sensor, pile.camera, pile.CameraFromParts(), &pile.part, pile.bin, PileOptions{});
  EXPECT_EQ(model.instance_renders(), nullptr);
  std::vector<PartRender> renders;
  for (const Eigen::Isometry3d& pose : model.camera_from_parts())
    renders.push_back(RenderPart(pile.part, pose, model.surface().camera()));
  const std::vector<Burial> cast = MeasureBurials(model);
  for (size_t i = 0; i < renders.size(); ++i) {
    const Burial kept = MeasureBurial(renders[i], model.measured_depth());
    EXPECT_EQ(kept.silhouette, cast[i].silhouette) << i;
    EXPECT_EQ(kept.measured, cast[i].measured) << i;
    EXPECT_EQ(kept.covered, cast[i].covered) << i;
    EXPECT_GT(kept.silhouette, 100) << i;
  }

  BESTPICK_EXPECT_THROWS_MESSAGE(model.AttachInstanceRenders({renders[0], renders[1]}), Error,
                                 "2 instance renders for 3 instances");
  std::vector<PartRender> moved = renders;
  moved[1].camera_from_part.translation().x() += 1e-6;
  BESTPICK_EXPECT_THROWS_MESSAGE(model.AttachInstanceRenders(moved), Error,
                                 "instance render 1 is not the instance on the surface's grid");
  std::vector<PartRender> other_grid = renders;
  other_grid[2].camera.fx *= 2;
  BESTPICK_EXPECT_THROWS_MESSAGE(model.AttachInstanceRenders(other_grid), Error, "instance render 2");
  EXPECT_EQ(model.instance_renders(), nullptr);
  model.AttachInstanceRenders(renders);
  ASSERT_NE(model.instance_renders(), nullptr);
  EXPECT_EQ(model.instance_renders()->size(), 3u);

  PartRender small = renders[0];
  small.camera.width = 80;
  BESTPICK_EXPECT_THROWS_MESSAGE(MeasureBurial(small, model.measured_depth()), InputError, "the render's grid 80 x");
}

}  // namespace
}  // namespace bestpick::pile
