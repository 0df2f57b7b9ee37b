// The pile model: reprojection, the height field, and the occupancy semantics
// (docs/concepts.md, "The online stage: the clear picks").
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/perception/surface.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "test_util.hpp"

namespace bestpick::pile {
// The test speaks the modules around this one.
using namespace bestpick::perception;
using namespace bestpick::io;
namespace {

StereoCamera SmallCamera() {
  StereoCamera camera;
  camera.intrinsics = PinholeCamera{160, 120, 200.0, 200.0, 79.5, 59.5};
  camera.baseline = 0.1;
  return camera;
}

// A frontal plane at depth z: disparity fx · B / z everywhere.
ImageF PlaneDisparity(const StereoCamera& camera, double z) {
  return ImageF::Constant(camera.intrinsics.height, camera.intrinsics.width,
                          static_cast<float>(camera.intrinsics.fx * camera.baseline / z));
}

TEST(Reprojection, KnownDisparityGivesKnownPoints) {
  const StereoCamera camera = SmallCamera();
  ImageF disparity = PlaneDisparity(camera, 0.8);
  disparity(10, 20) = 5.0f;  // below min_disparity: invalid
  const auto points = ReprojectDisparity(disparity, camera.ReprojectionQ(), 10.0);
  const Eigen::Vector3d expected = camera.intrinsics.PixelRay(30, 40) * 0.8;
  EXPECT_LT((points.row(40 * 160 + 30).transpose() - expected).norm(), 1e-6);
  EXPECT_TRUE(std::isnan(points(10 * 160 + 20, 0)));
  const ImageF depth = DepthFromDisparity(disparity, camera.intrinsics.fx, camera.baseline, 10.0);
  EXPECT_NEAR(depth(0, 0), 0.8, 1e-6);
  EXPECT_EQ(depth(10, 20), 0.0f);
}

TEST(HeightField, SurfaceDepthIsTheMeshAlongTheRay) {
  const PinholeCamera camera{8, 6, 10.0, 10.0, 3.5, 2.5};
  ImageF depth(6, 8);
  for (int v = 0; v < 6; ++v) {
    for (int u = 0; u < 8; ++u) depth(v, u) = 1.0f + 0.01f * u;
  }
  const HeightField field(camera, depth);
  const mesh::TriangleMesh m = field.Mesh();
  EXPECT_EQ(m.num_faces(), 2 * 7 * 5);
  EXPECT_LT(m.face_normal(0).z(), 0);  // facing the camera
  // At a pixel centre the surface depth is the grid's; between them, on the triangle's plane.
  EXPECT_NEAR(field.SurfaceDepthAt(camera.PixelRay(2, 3) * 0.5), 1.02, 1e-6);  // float grid
  EXPECT_TRUE(field.IsBehind(camera.PixelRay(2, 3) * 1.03));
  EXPECT_FALSE(field.IsBehind(camera.PixelRay(2, 3) * 1.01));
  EXPECT_TRUE(std::isnan(field.SurfaceDepthAt(Eigen::Vector3d(5, 0, 1))));  // outside the image
  EXPECT_FALSE(field.IsBehind(Eigen::Vector3d(5, 0, 1)));
  BESTPICK_EXPECT_THROWS_MESSAGE(HeightField(camera, ImageF::Zero(6, 8)), InputError, "finite and > 0");
}

TEST(PileModel, BuriedBoxCollidesAndBoxInFrontIsClear) {
  const StereoCamera camera = SmallCamera();
  PileOptions options;
  options.downsample = 2;
  const PileModel pile =
      PileModel::FromDisparity(PlaneDisparity(camera, 1.0), camera, 10.0, {}, nullptr, std::nullopt, options);
  const Eigen::Vector3d size(0.02, 0.02, 0.02);
  auto at = [](double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); };
  EXPECT_FALSE(pile.Collides(size, at(0, 0, 0.9)));  // in front
  EXPECT_TRUE(pile.Collides(size, at(0, 0, 1.0)));   // crossing
  EXPECT_TRUE(pile.Collides(size, at(0, 0, 1.2)));   // buried: behind the surface, no crossing
  EXPECT_TRUE(pile.Collides(Eigen::Vector3d(0.001, 0.001, 0.001), at(0.01, -0.02, 1.05)));
  EXPECT_FALSE(pile.Collides(size, at(5.0, 0, 1.2)));  // outside the view: no surface there
  const auto many = pile.CollidesMany(size, {at(0, 0, 0.9), at(0, 0, 1.2), at(0, 0, 0.95)});
  EXPECT_EQ(many, (std::vector<std::uint8_t>{0, 1, 0}));
}

TEST(PileModel, PartInstancesAndBinAreSolid) {
  const StereoCamera camera = SmallCamera();
  const PartModel cube(testing::MakeBox(0.05, 0.05, 0.05));  // [0, 5 cm]³
  const Eigen::Isometry3d camera_from_part(Eigen::Translation3d(-0.1, -0.1, 0.6));
  Bin bin;
  bin.world_from_bin = Eigen::Translation3d(0, 0, 1.5) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  PileOptions options;
  options.downsample = 2;
  const PileModel pile =
      PileModel::FromDisparity(PlaneDisparity(camera, 2.0), camera, 5.0, {camera_from_part}, &cube, bin, options);
  EXPECT_EQ(pile.num_instances(), 1);
  EXPECT_TRUE(pile.has_bin());
  const Eigen::Vector3d tiny(0.004, 0.004, 0.004);
  const Eigen::Isometry3d inside_part = camera_from_part * Eigen::Translation3d(0.025, 0.025, 0.025);
  EXPECT_TRUE(pile.Collides(tiny, inside_part));                            // wholly inside the part
  EXPECT_TRUE(pile.Collides(Eigen::Vector3d(0.2, 0.2, 0.2), inside_part));  // encloses it
  EXPECT_FALSE(pile.Collides(tiny, camera_from_part * Eigen::Translation3d(0.1, 0.025, 0.025)));
  // The bin's floor is 1.5 m from the camera (rotated to face it): a box in the floor slab collides.
  EXPECT_TRUE(pile.Collides(tiny, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1.505))));
  EXPECT_TRUE(pile.Collides(tiny, Eigen::Isometry3d(Eigen::Translation3d(0.205, 0, 1.45))));  // in a wall
  EXPECT_FALSE(pile.Collides(tiny, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1.45))));
  const mesh::TriangleMesh all = pile.Mesh();
  EXPECT_EQ(all.num_faces(), 2 * 79 * 59 + 12 + 60);
}

TEST(PileModel, FromDepthMatchesFromDisparity) {
  const StereoCamera camera = SmallCamera();
  ImageF depth = ImageF::Constant(120, 160, 0.9f);
  depth.block(40, 60, 20, 30).setZero();  // a hole
  PileOptions options;
  options.downsample = 2;
  const PileModel pile = PileModel::FromDepth(depth, camera, {}, nullptr, std::nullopt, options);
  EXPECT_NEAR(pile.filled_fraction(), 600.0 / 19200, 0.005);
  const HeightField& field = pile.surface();
  EXPECT_EQ(field.depth().rows(), 60);
  EXPECT_NEAR(field.SurfaceDepthAt(Eigen::Vector3d(0, 0, 1)), 0.9, 1e-4);  // the hole in a plane is the plane
}

TEST(PileModel, MeasuredDepthIsTheGridBeforeTheFill) {
  const StereoCamera camera = SmallCamera();
  ImageF depth = ImageF::Constant(120, 160, 0.9f);
  depth.block(40, 60, 20, 30).setZero();  // a hole of 10 x 15 grid cells at step 2
  PileOptions options;
  options.downsample = 2;
  const PileModel pile = PileModel::FromDepth(depth, camera, {}, nullptr, std::nullopt, options);
  const ImageF& measured = pile.measured_depth();
  ASSERT_EQ(measured.rows(), pile.surface().depth().rows());
  ASSERT_EQ(measured.cols(), pile.surface().depth().cols());
  int holes = 0;
  for (Eigen::Index i = 0; i < measured.size(); ++i) {
    if (measured.data()[i] == 0) {
      ++holes;
    } else {
      EXPECT_NEAR(measured.data()[i], 0.9, 1e-5);
    }
  }
  EXPECT_EQ(holes, 150);
  EXPECT_EQ(measured(25, 37), 0.0f);
  EXPECT_THROW(PileModel::FromParts(PartModel(testing::MakeBox(0.05, 0.05, 0.05)), {}).measured_depth(), Error);
}

TEST(PileModel, RefusesBadInput) {
  const StereoCamera camera = SmallCamera();
  BESTPICK_EXPECT_THROWS_MESSAGE(PileModel::FromDisparity(ImageF(), camera, 10.0, {}, nullptr, std::nullopt),
                                 InputError, "empty");
  BESTPICK_EXPECT_THROWS_MESSAGE(
      PileModel::FromDisparity(ImageF::Constant(100, 160, 20.0f), camera, 10.0, {}, nullptr, std::nullopt), InputError,
      "expected the same size");
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose(0, 3) = std::numeric_limits<double>::quiet_NaN();
  const PartModel cube(testing::MakeBox(0.05, 0.05, 0.05));
  BESTPICK_EXPECT_THROWS_MESSAGE(
      PileModel::FromDisparity(PlaneDisparity(camera, 1.0), camera, 10.0, {nan_pose}, &cube, std::nullopt), InputError,
      "candidate 0 has a non-finite pose");
  BESTPICK_EXPECT_THROWS_MESSAGE(PileModel::FromDisparity(PlaneDisparity(camera, 1.0), camera, 10.0,
                                                          {Eigen::Isometry3d::Identity()}, nullptr, std::nullopt),
                                 InputError, "no part mesh");
  const PileModel pile = PileModel::FromDisparity(PlaneDisparity(camera, 1.0), camera, 10.0, {}, nullptr, std::nullopt);
  BESTPICK_EXPECT_THROWS_MESSAGE(pile.Collides(Eigen::Vector3d(0.01, 0.01, 0.01), nan_pose), InputError,
                                 "box pose: expected finite values");
  BESTPICK_EXPECT_THROWS_MESSAGE(pile.CollidesMany(Eigen::Vector3d(0.01, -1, 0.01), {}), InputError,
                                 "box size: expected three finite lengths > 0");
  PileOptions options;
  options.downsample = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(
      PileModel::FromDepth(ImageF::Ones(120, 160), camera, {}, nullptr, std::nullopt, options), InputError,
      "downsample: expected an integer >= 1, or 0 for the automatic step");
  options = PileOptions();
  options.cell_size = 0;
  BESTPICK_EXPECT_THROWS_MESSAGE(
      PileModel::FromDepth(ImageF::Ones(120, 160), camera, {}, nullptr, std::nullopt, options), InputError,
      "cell_size: expected a length in \\(0, 1\\] m");
  options = PileOptions();
  options.stereo_level = 5;
  BESTPICK_EXPECT_THROWS_MESSAGE(
      PileModel::FromDepth(ImageF::Ones(120, 160), camera, {}, nullptr, std::nullopt, options), InputError,
      "stereo_level");
  BESTPICK_EXPECT_THROWS_MESSAGE(
      PileModel::FromDepthCounts(ImageU16::Ones(120, 160), 0.0, camera, {}, nullptr, std::nullopt), InputError,
      "depth scale");
}

// A map without a valid pixel is a model, not an error: the whole view unknown, so every box in it collides.
TEST(PileModel, AMapWithoutAValidPixelMakesEverythingInViewOccupied) {
  const StereoCamera camera = SmallCamera();
  const ImageF below = ImageF::Constant(120, 160, 1.0f);  // all below min_disparity
  for (const PileModel& pile :
       {PileModel::FromDisparity(below, camera, 10.0, {}, nullptr, std::nullopt),
        PileModel::FromDepth(ImageF::Zero(120, 160), camera, {}, nullptr, std::nullopt),
        PileModel::FromDepthCounts(ImageU16::Zero(120, 160), 1e-3, camera, {}, nullptr, std::nullopt)}) {
    EXPECT_FALSE(pile.has_measurement());
    EXPECT_EQ(pile.filled_fraction(), 1.0);
    EXPECT_EQ(pile.measured_depth().maxCoeff(), 0.0f);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (const double z : {0.05, 0.5, 2.0}) {
      pose.translation() = Eigen::Vector3d(0.01, -0.02, z);
      EXPECT_TRUE(pile.Collides(Eigen::Vector3d(0.01, 0.01, 0.01), pose)) << "z " << z;
    }
  }
  EXPECT_TRUE(
      PileModel::FromDepth(ImageF::Constant(120, 160, 0.9f), camera, {}, nullptr, std::nullopt).has_measurement());
}

// The automatic step: fx = 200 px over a plane 0.2 m away, cells of 5 mm → 5 pixels; the counts path and the float
// path give the same model.
TEST(PileModel, TheAutomaticStepGivesCellsOfTheCellSize) {
  const StereoCamera camera = SmallCamera();
  const ImageU16 counts = ImageU16::Constant(120, 160, 2000);  // 0.2 m at 0.1 mm per count
  const PileModel from_counts = PileModel::FromDepthCounts(counts, 1e-4, camera, {}, nullptr, std::nullopt);
  EXPECT_EQ(from_counts.surface().depth().cols(), 32);
  EXPECT_EQ(from_counts.surface().depth().rows(), 24);
  const PileModel from_depth =
      PileModel::FromDepth(ImageF::Constant(120, 160, 0.2f), camera, {}, nullptr, std::nullopt);
  EXPECT_TRUE(from_depth.surface().depth().isApprox(from_counts.surface().depth(), 1e-6));
  PileOptions options;
  options.cell_size = 0.002;
  EXPECT_EQ(
      PileModel::FromDepthCounts(counts, 1e-4, camera, {}, nullptr, std::nullopt, options).surface().depth().cols(),
      80);
}

}  // namespace
}  // namespace bestpick::pile

namespace bestpick::pile {
namespace {

// The occupancy test against its definition: a box collides iff some point of it lies behind the surface. Dense
// samples of the box decide that, up to boxes that touch the surface within the sample spacing.
TEST(HeightField, BoxCollidesIffSomePointOfTheBoxIsBehindTheSurface) {
  const PinholeCamera camera{40, 30, 50.0, 50.0, 19.5, 14.5};
  ImageF depth(30, 40);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) {
      depth(v, u) = static_cast<float>(1.0 - 0.08 * std::exp(-((u - 15) * (u - 15) + (v - 12) * (v - 12)) / 30.0) -
                                       (u > 28 ? 0.05 : 0.0));  // a bump and a step (a wall)
    }
  }
  const HeightField field(camera, depth);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1, 1);
  int agree = 0, near_misses = 0, checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector3d size(0.01 + 0.03 * std::abs(uniform(rng)), 0.01 + 0.03 * std::abs(uniform(rng)),
                               0.01 + 0.05 * std::abs(uniform(rng)));
    const Eigen::Quaterniond q(Eigen::Vector4d(uniform(rng), uniform(rng), uniform(rng), uniform(rng)).normalized());
    const Eigen::Isometry3d pose =
        Eigen::Translation3d(0.25 * uniform(rng), 0.18 * uniform(rng), 0.95 + 0.06 * uniform(rng)) * q;
    bool behind = false;
    double closest = 1e9;  // how near the box's samples come to the surface, along the rays
    const int n = 12;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        for (int k = 0; k <= n; ++k) {
          const Eigen::Vector3d local =
              (Eigen::Vector3d(i, j, k) / n - Eigen::Vector3d::Constant(0.5)).cwiseProduct(size);
          const Eigen::Vector3d p = pose * local;
          const double surface = field.SurfaceDepthAt(p);
          if (!std::isfinite(surface)) continue;
          behind |= p.z() > surface;
          closest = std::min(closest, std::abs(p.z() - surface));
        }
      }
    }
    ++checked;
    const bool collides = field.BoxCollides(size, pose);
    if (collides == behind) {
      ++agree;
    } else {
      EXPECT_LT(closest, 0.004) << "trial " << trial;  // only a box grazing the surface may disagree
      ++near_misses;
    }
  }
  EXPECT_GE(agree, 0.97 * checked);
}

}  // namespace
}  // namespace bestpick::pile

#include "bestpick/io/scene_json.hpp"
#include "bestpick/mesh/mesh_io.hpp"

namespace bestpick::pile {
namespace {

// The height-field fast path against FCL's tree of the same surface mesh, on the demo pile: random finger-sized
// boxes near the pile surface. They may disagree only where a box touches the surface within about a grid cell.
TEST(PileModel, HeightFieldPathAgreesWithFclOnTheDemoPile) {
  const SceneDescription scene = io::LoadScene(testing::ProjectData("demo_pile/scene.json"));
  const PartModel part(mesh::LoadMesh(testing::ProjectData("conrod/conrod.ply"), "m"));
  PileOptions fast_options, fcl_options;
  fcl_options.surface_collision = PileOptions::SurfaceCollision::kFcl;
  fast_options.use_bin = fcl_options.use_bin = false;  // the surface alone
  const PileModel fast = io::PileModelFromScene(scene, fast_options, &part);
  const PileModel reference = io::PileModelFromScene(scene, fcl_options, &part);
  const HeightField& field = fast.surface();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const double cell = field.camera().fx > 0 ? 1.0 / field.camera().fx : 0;  // one grid cell at 1 m [m]
  int agree = 0, total = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // A point on the surface near the bin, a box around it shifted along the optical axis by ±3 cm.
    const double u = field.camera().width * (0.3 + 0.2 * uniform(rng)),
                 v = field.camera().height * (0.5 + 0.3 * uniform(rng));
    const Eigen::Vector3d ray = field.camera().PixelRay(u, v);
    const double z = field.SurfaceDepthAt(ray) + 0.03 * uniform(rng);
    const Eigen::Quaterniond q(Eigen::Vector4d(uniform(rng), uniform(rng), uniform(rng), uniform(rng)).normalized());
    const Eigen::Vector3d size(0.01 * (1 + 0.4 * std::abs(uniform(rng))), 0.02, 0.045);
    const Eigen::Isometry3d pose = Eigen::Translation3d(ray * z) * q;
    const bool a = fast.Collides(size, pose), b = reference.Collides(size, pose);
    ++total;
    if (a == b) {
      ++agree;
      continue;
    }
    // A disagreement: the box must graze the surface, so that shrinking or growing it by a grid cell makes the
    // two paths agree.
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(2 * cell * z);
    const Eigen::Vector3d smaller = (size - margin).cwiseMax(1e-4), larger = size + margin;
    EXPECT_TRUE(fast.Collides(smaller, pose) == reference.Collides(smaller, pose) ||
                fast.Collides(larger, pose) == reference.Collides(larger, pose))
        << "trial " << trial;
  }
  EXPECT_GE(agree, 0.995 * total) << agree << " of " << total << " agree";
  std::printf("height field vs FCL: %d of %d agree\n", agree, total);
}

}  // namespace
}  // namespace bestpick::pile
