// Ray-cast rendering: known depths of planes and boxes, instance maps, the BVH ray query against brute force, SGBM
// on the rendered active-stereo pair, determinism across thread counts, the depth-sensor dropouts, bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/synth/render.hpp"
#include "test_util.hpp"

namespace bestpick::synth {
// The test speaks the modules around this one.
using namespace bestpick::perception;
using namespace bestpick::pile;
namespace {

using testing::MakeBox;

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Isometry3d Translation(double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); }

// A 4 m × 4 m slab whose near face is the plane z = depth, centred on the optical axis of an identity camera.
RenderScene FrontalPlane(double depth) {
  RenderScene scene;
  scene.AddInstance(scene.AddMesh(MakeBox(4, 4, 0.01)), Translation(-2, -2, depth), 0);
  return scene;
}

// Brute-force closest hit over all triangles (the reference of the BVH query).
double BruteForceT(const mesh::TriangleBvh& bvh, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = kInf;
  for (int t = 0; t < bvh.num_triangles(); ++t) {
    const Eigen::Vector3d a = bvh.corner(t, 0), e1 = bvh.corner(t, 1) - a, e2 = bvh.corner(t, 2) - a;
    Eigen::Matrix3d m;
    m << -d, e1, e2;
    if (std::abs(m.determinant()) < 1e-300) continue;
    const Eigen::Vector3d x = m.partialPivLu().solve(o - a);  // o + t d = a + u e1 + v e2
    if (x[0] >= 0 && x[1] >= 0 && x[2] >= 0 && x[1] + x[2] <= 1) best = std::min(best, x[0]);
  }
  return best;
}

// 13 con-rods lying in a default bin at fixed, overlapping poses (a pile-like scene without a simulator).
std::vector<Eigen::Isometry3d> ConrodPoses() {
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::Vector3d com(0.0445, 0, 0);  // about the con-rod's centre of mass, part frame
  for (int i = 0; i < 13; ++i) {
    const double x = i < 12 ? -0.12 + 0.08 * (i % 4) : 0.0, y = i < 12 ? -0.07 + 0.07 * (i / 4) : 0.0;
    const double z = 0.012 + 0.012 * (i % 3) + (i == 12 ? 0.03 : 0.0);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(2.39996 * i, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.15 * std::sin(1.7 * i), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = R;
    pose.translation() = Eigen::Vector3d(x, y, z) - R * com;
    poses.push_back(pose);
  }
  return poses;
}

// OpenCV's SGBM disparity [px] (invalid < 0) of a rendered pair.
ImageF Sgbm(const StereoView& view, int num_disparities = 128) {
  const int H = static_cast<int>(view.left.rows()), W = static_cast<int>(view.left.cols());
  const cv::Mat left(H, W, CV_8U, const_cast<std::uint8_t*>(view.left.data()));
  const cv::Mat right(H, W, CV_8U, const_cast<std::uint8_t*>(view.right.data()));
  const int block = 5;
  auto sgbm = cv::StereoSGBM::create(0, num_disparities, block, 8 * block * block, 32 * block * block, 1, 0, 10, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM);
  cv::Mat disparity;
  sgbm->compute(left, right, disparity);  // CV_16S, fixed point × 16
  ImageF out(H, W);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) out(v, u) = disparity.at<std::int16_t>(v, u) / 16.0f;
  }
  return out;
}

TEST(Render, BvhRaycastHitsABoxAtTheAnalyticT) {
  const mesh::TriangleBvh bvh(MakeBox(1, 2, 3));
  mesh::RayHit hit;
  ASSERT_TRUE(bvh.Raycast({0.3, 0.7, -5}, {0, 0, 1}, kInf, hit));
  EXPECT_DOUBLE_EQ(hit.t, 5.0);
  ASSERT_TRUE(bvh.Raycast({0.3, 0.7, -5}, {0, 0, 2}, kInf, hit));  // t scales with the direction
  EXPECT_DOUBLE_EQ(hit.t, 2.5);
  ASSERT_TRUE(bvh.Raycast({0.3, 0.7, 1.5}, {1, 0, 0}, kInf, hit));  // from inside: the exit face x = 1
  EXPECT_DOUBLE_EQ(hit.t, 0.7);
  ASSERT_TRUE(bvh.Raycast({-1, 1, 1.5}, {1, 0, 0}, kInf, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  const Eigen::Vector3d p = Eigen::Vector3d(-1, 1, 1.5) + hit.t * Eigen::Vector3d(1, 0, 0);
  const Eigen::Vector3d q = (1 - hit.u - hit.v) * bvh.corner(hit.triangle, 0) + hit.u * bvh.corner(hit.triangle, 1) +
                            hit.v * bvh.corner(hit.triangle, 2);
  EXPECT_LT((p - q).norm(), 1e-12);                                // the barycentrics give the hit point
  EXPECT_FALSE(bvh.Raycast({-1, 1, 1.5}, {1, 0, 0}, 0.99, hit));   // t_max
  EXPECT_FALSE(bvh.Raycast({-1, 1, 1.5}, {-1, 0, 0}, kInf, hit));  // pointing away
  EXPECT_FALSE(bvh.Raycast({-1, 3, 1.5}, {1, 0, 0}, kInf, hit));   // beside it
}

TEST(Render, BvhRaycastMatchesBruteForceOnTheConrod) {
  const mesh::TriangleBvh bvh(mesh::MakeConrod());
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    // Rays from a sphere around the part towards jittered points of its box.
    const double a = 0.1 * i, b = 0.37 * i;
    const Eigen::Vector3d o(0.3 * std::cos(a) * std::cos(b), 0.3 * std::sin(a) * std::cos(b), 0.3 * std::sin(b));
    const Eigen::Vector3d target(0.045 + 0.07 * std::sin(1.3 * i), 0.03 * std::cos(2.1 * i), 0.01 * std::sin(i));
    const Eigen::Vector3d d = target - o;
    const double expected = BruteForceT(bvh, o, d);
    mesh::RayHit hit;
    const bool found = bvh.Raycast(o, d, kInf, hit);
    ASSERT_EQ(found, std::isfinite(expected)) << "ray " << i;
    if (found) {
      ++hits;
      EXPECT_NEAR(hit.t, expected, 1e-9) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 200);
}

TEST(Render, DepthOfAFrontalPlaneIsAnalytic) {
  const PinholeCamera camera;
  const DepthView view = RenderDepth(FrontalPlane(0.9), camera, Eigen::Isometry3d::Identity());
  ASSERT_EQ(view.depth.rows(), 480);
  ASSERT_EQ(view.depth.cols(), 640);
  EXPECT_LE((view.depth.array() - 0.9f).abs().maxCoeff(), 1e-6f);
  EXPECT_TRUE((view.instance.array() == 0).all());
}

TEST(Render, DepthOfATiltedPlaneIsAnalytic) {
  // The slab turned 30° about the camera's x axis through (0, 0, 1): near face n · p = 1 · n_z.
  const Eigen::AngleAxisd tilt(M_PI / 6, Eigen::Vector3d::UnitX());
  const Eigen::Isometry3d pose = Translation(0, 0, 1) * tilt * Translation(-2, -2, 0);
  RenderScene scene;
  scene.AddInstance(scene.AddMesh(MakeBox(4, 4, 0.01)), pose, 3);
  const PinholeCamera camera;
  const DepthView view = RenderDepth(scene, camera, Eigen::Isometry3d::Identity());
  const Eigen::Vector3d n = tilt * Eigen::Vector3d::UnitZ();
  int checked = 0;
  for (int v = 0; v < camera.height; v += 7) {
    for (int u = 0; u < camera.width; u += 7) {
      const double z = n.z() / n.dot(camera.PixelRay(u, v));  // the ray (x, y, 1)·z meets n · p = n_z
      ASSERT_NEAR(view.depth(v, u), z, 2e-7 * z) << u << ", " << v;
      ASSERT_EQ(view.instance(v, u), 3);
      ++checked;
    }
  }
  EXPECT_GT(checked, 6000);
}

TEST(Render, DepthAndInstancesOfABoxInTheBin) {
  Bin bin;
  const mesh::TriangleMesh box = MakeBox(0.1, 0.06, 0.04);
  const std::vector<Eigen::Isometry3d> parts = {Translation(-0.05, -0.03, 0)};  // centred on the floor
  const RenderScene scene = RenderScene::FromParts(box, parts, &bin);
  const StereoCamera head = StereoCamera::LookingDown(Eigen::Vector3d::Zero(), 1.0);
  const PinholeCamera& camera = head.intrinsics;
  const DepthView view = RenderDepth(scene, camera, head.world_from_left);
  const Eigen::Isometry3d camera_from_world = head.world_from_left.inverse();
  auto pixel_of = [&](const Eigen::Vector3d& world) { return camera.Project(camera_from_world * world); };
  // Box top (z = 0.04): depth 0.96; floor: 1.0; wall top: 1 − 0.12; outside the bin's footprint: nothing.
  const Eigen::Vector2d top = pixel_of({0.01, 0.005, 0.04});
  EXPECT_EQ(view.instance(std::lround(top.y()), std::lround(top.x())), 0);
  EXPECT_NEAR(view.depth(std::lround(top.y()), std::lround(top.x())), 0.96, 1e-6);
  const Eigen::Vector2d floor = pixel_of({0.15, 0.1, 0.0});
  EXPECT_EQ(view.instance(std::lround(floor.y()), std::lround(floor.x())), kBinId);
  EXPECT_NEAR(view.depth(std::lround(floor.y()), std::lround(floor.x())), 1.0, 1e-6);
  const Eigen::Vector2d wall = pixel_of({0.205, 0.0, 0.12});
  EXPECT_EQ(view.instance(std::lround(wall.y()), std::lround(wall.x())), kBinId);
  EXPECT_NEAR(view.depth(std::lround(wall.y()), std::lround(wall.x())), 0.88, 1e-6);
  EXPECT_EQ(view.instance(0, 0), kNothingId);
  EXPECT_EQ(view.depth(0, 0), 0.0f);
  // The box's pixels: its top face is 0.1 × 0.06 m at 0.96 m, 84.5 × 50.7 px.
  const long box_pixels = (view.instance.array() == 0).count();
  EXPECT_NEAR(box_pixels, 0.1 * 0.06 * std::pow(camera.fx / 0.96, 2), 200);
}

TEST(Render, SceneRaycastAndBadInstances) {
  RenderScene scene;
  const int m = scene.AddMesh(MakeBox());
  scene.AddInstance(m, Translation(0, 0, 5), 1);
  scene.AddInstance(m, Translation(0, 0, 2), 4);  // the nearer one wins
  SceneHit hit;
  ASSERT_TRUE(scene.Raycast({0.5, 0.5, 0}, {0, 0, 1}, kInf, hit));
  EXPECT_EQ(hit.id, 4);
  EXPECT_EQ(hit.instance, 1);
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  EXPECT_NEAR(std::abs(hit.normal.z()), 1.0, 1e-12);
  EXPECT_FALSE(scene.Raycast({0.5, 0.5, 0}, {0, 0, -1}, kInf, hit));
  BESTPICK_EXPECT_THROWS_MESSAGE(scene.AddInstance(7, Eigen::Isometry3d::Identity(), 0), InputError, "mesh index");
  BESTPICK_EXPECT_THROWS_MESSAGE(scene.AddInstance(m, Eigen::Isometry3d::Identity(), -1), InputError,
                                 "id: expected a part index >= 0");
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW(scene.AddInstance(m, sheared, 0), InputError);
  EXPECT_THROW(scene.AddMesh(mesh::TriangleMesh()), InputError);
}

TEST(Render, SgbmOnARenderedTexturedPlaneRecoversItsDepthWithinOnePercent) {
  for (const double depth : {0.85, 1.0}) {
    StereoCamera head;  // identity pose: looking along world +z
    const StereoView view = RenderStereo(FrontalPlane(depth), head);
    const ImageF disparity = Sgbm(view);
    const double fb = head.intrinsics.fx * head.baseline;
    int valid = 0, within = 0, total = 0;
    std::vector<double> depths;
    for (int v = 20; v < 460; ++v) {
      for (int u = 150; u < 620; ++u) {  // columns below numDisparities have no match
        ++total;
        if (disparity(v, u) <= 0) continue;
        ++valid;
        const double z = fb / disparity(v, u);
        depths.push_back(z);
        if (std::abs(z - depth) <= 0.01 * depth) ++within;
      }
    }
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    EXPECT_GT(valid, 0.95 * total) << "depth " << depth;
    EXPECT_GT(within, 0.99 * valid) << "depth " << depth;
    // SGBM's sub-pixel interpolation locks towards integers (up to ~0.25 px here): no tighter than 0.5 %.
    EXPECT_NEAR(depths[depths.size() / 2], depth, 0.005 * depth);
  }
}

TEST(Render, SgbmGivesValidDisparityOnMostOfAConrodPile) {
  Bin bin;
  const RenderScene scene = RenderScene::FromParts(mesh::MakeConrod(), ConrodPoses(), &bin);
  const StereoCamera head = StereoCamera::LookingDown(Eigen::Vector3d::Zero(), 1.0);
  const StereoView view = RenderStereo(scene, head);
  const ImageF disparity = Sgbm(view);
  const double fb = head.intrinsics.fx * head.baseline;
  // Inside the bin: the parts and the floor (depth 1.0 m; the walls' inner faces and tops excluded), left camera,
  // right of the columns SGBM cannot match.
  int inside = 0, valid = 0, good = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 128; u < 640; ++u) {
      const int id = view.instance(v, u);
      const float z = view.depth(v, u);
      if (!(id >= 0 || (id == kBinId && z > 0.999f))) continue;
      ++inside;
      if (disparity(v, u) <= 0) continue;
      ++valid;
      if (std::abs(fb / disparity(v, u) - z) < 0.01 * z) ++good;
    }
  }
  std::printf(
      "SGBM on the con-rod pile: valid disparity on %.1f%% of the bin's parts and floor, %.1f%% of it within "
      "1%% of the true depth\n",
      100.0 * valid / inside, 100.0 * good / valid);
  EXPECT_GT(valid, 0.8 * inside);
  EXPECT_GT(good, 0.9 * valid);
  // Real holes: occlusions and projector shadows leave unmatched pixels.
  EXPECT_LT(valid, inside);
}

TEST(Render, ImagesAreIdenticalForAnyThreadCount) {
  Bin bin;
  const RenderScene scene = RenderScene::FromParts(mesh::MakeConrod(), ConrodPoses(), &bin);
  StereoCamera head = StereoCamera::LookingDown(Eigen::Vector3d::Zero(), 1.0);
  head.intrinsics = PinholeCamera{200, 150, 253, 253, 99.5, 74.5};
  StereoRenderOptions options;
  options.supersampling = 2;
  SetNumThreads(1);
  const StereoView one = RenderStereo(scene, head, options);
  const ImageF sensor_one = RenderDepthSensor(scene, head.intrinsics, head.world_from_left);
  SetNumThreads(2);
  const StereoView two = RenderStereo(scene, head, options);
  const ImageF sensor_two = RenderDepthSensor(scene, head.intrinsics, head.world_from_left);
  SetNumThreads(0);
  EXPECT_TRUE(one.left == two.left);
  EXPECT_TRUE(one.right == two.right);
  EXPECT_TRUE(one.depth == two.depth);
  EXPECT_TRUE(one.instance == two.instance);
  EXPECT_TRUE(sensor_one == sensor_two);
  EXPECT_FALSE(one.left == one.right);
  // Another noise seed changes the images, not the truth.
  options.noise_seed = 5;
  const StereoView reseeded = RenderStereo(scene, head, options);
  EXPECT_FALSE(reseeded.left == one.left);
  EXPECT_TRUE(reseeded.depth == one.depth);
}

TEST(Render, DepthSensorDropsGrazingEdgeAndShadowPixelsButNotAFrontalPlane) {
  const PinholeCamera camera;
  // A frontal plane: depth everywhere but the image border's edge band, noise about 0.4 mm at 0.9 m.
  const ImageF plane = RenderDepthSensor(FrontalPlane(0.9), camera, Eigen::Isometry3d::Identity());
  const auto centre = plane.block(10, 10, 460, 620).array();
  EXPECT_TRUE((centre > 0).all());
  const double rms = std::sqrt((centre - 0.9f).square().mean());
  EXPECT_NEAR(rms, 0.0005 * 0.81, 0.0001);
  // A plane turned 70° about y: the incidence runs from about 50° to 90° across the image; no depth beyond the
  // 75° default, depth (but for the noise) below it.
  const Eigen::AngleAxisd tilt(70 * M_PI / 180, Eigen::Vector3d::UnitY());
  RenderScene tilted_scene;
  tilted_scene.AddInstance(tilted_scene.AddMesh(MakeBox(4, 4, 0.01)),
                           Translation(0, 0, 1) * tilt * Translation(-2, -2, 0), 0);
  const ImageF tilted = RenderDepthSensor(tilted_scene, camera, Eigen::Isometry3d::Identity());
  const Eigen::Vector3d n = tilt * Eigen::Vector3d::UnitZ();
  int grazing = 0, grazing_kept = 0, steep = 0, steep_kept = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = camera.PixelRay(u, v);
      const double z = n.z() / n.dot(ray);
      if (!(z > 0.05 && z < 5)) continue;  // hits the slab's near face
      const double angle = std::acos(std::abs(n.dot(ray)) / ray.norm()) * 180 / M_PI;
      if (angle > 75.5) {
        ++grazing;
        grazing_kept += tilted(v, u) > 0;
      } else if (angle < 74.5) {
        ++steep;
        steep_kept += tilted(v, u) > 0;
      }
    }
  }
  EXPECT_GT(grazing, 10000);
  EXPECT_GT(steep, 10000);
  EXPECT_EQ(grazing_kept, 0);
  EXPECT_GT(steep_kept, 0.99 * steep);
  // A box in front of a plane: its outline is a band of dropouts, and beside it (towards +x, where the projector
  // is) nothing, on its −x side a projector shadow.
  RenderScene scene = FrontalPlane(1.0);
  scene.AddInstance(scene.AddMesh(MakeBox(0.1, 0.1, 0.1)), Translation(-0.05, -0.05, 0.6), 1);
  const ImageF depth = RenderDepthSensor(scene, camera, Eigen::Isometry3d::Identity());
  const DepthView truth = RenderDepth(scene, camera, Eigen::Isometry3d::Identity());
  // Box face x ∈ [−0.05, 0.05] at z = 0.6 → u = 319.5 ± 67.6; the row through the middle.
  const int v = 240;
  EXPECT_GT(depth(v, 320), 0);  // the box's centre
  EXPECT_EQ(truth.instance(v, 320), 1);
  const int left_edge = static_cast<int>(std::lround(319.5 - 0.05 / 0.6 * 811));
  const int right_edge = static_cast<int>(std::lround(319.5 + 0.05 / 0.6 * 811));
  for (int u : {left_edge - 1, left_edge, left_edge + 1, right_edge - 1, right_edge, right_edge + 1}) {
    EXPECT_EQ(depth(v, u), 0.0f) << "edge pixel " << u;
  }
  // The shadow on the plane: points at z = 1 on the ray from the projector (0.075, 0, 0) past the box's −x edge
  // (−0.05, 0, 0.6) reach x = 0.075 − 0.125 / 0.6 = −0.133 m, u = 211.4; the box occludes the plane from
  // u = 252, so the plane is lit by the projector but in shadow between.
  for (int u = 215; u < 248; ++u) {
    EXPECT_EQ(truth.instance(v, u), 0) << u;
    EXPECT_EQ(depth(v, u), 0.0f) << "shadow pixel " << u;
  }
  EXPECT_GT(depth(v, 200), 0);
  EXPECT_GT(depth(v, 400), 0);
}

TEST(Render, StereoShowsProjectorShadows) {
  RenderScene scene = FrontalPlane(1.0);
  scene.AddInstance(scene.AddMesh(MakeBox(0.1, 0.1, 0.1)), Translation(0.01, -0.05, 0.6), 1);
  StereoCamera head;
  StereoRenderOptions options;
  options.noise_sigma = 0;
  const StereoView view = RenderStereo(scene, head, options);
  // Only the ambient light (255 · 0.8 · 0.08 = 16.3) in the shadow of the box's −x edge on the plane.
  // Projector at x = 0.06: the shadow on z = 1 begins at x = 0.06 − 0.05 / 0.6 = −0.023 → u = 300.8 in the left image;
  // the box hides the plane from u = 333.
  for (int u = 305; u < 330; ++u) EXPECT_NEAR(view.left(240, u), 16, 1) << u;
  EXPECT_GT(view.left.block(200, 100, 80, 100).cast<double>().mean(), 60);
}

TEST(Render, VisibleFractions) {
  RenderScene scene;
  const int m = scene.AddMesh(MakeBox(0.2, 0.2, 0.01));
  scene.AddInstance(m, Translation(-0.1, -0.1, 1.0), 0);  // behind
  scene.AddInstance(m, Translation(0.0, -0.1, 0.9), 1);   // covers the right half of part 0 (seen from the camera)
  scene.AddInstance(m, Translation(5.0, 0.0, 1.0), 2);    // out of view
  const PinholeCamera camera;
  const std::vector<double> f = VisibleFractions(scene, camera, Eigen::Isometry3d::Identity(), {0, 1, 2, 7});
  ASSERT_EQ(f.size(), 4u);
  // Part 1 at 0.9 m covers x ∈ [0, 0.2] → the rays of x/z ≥ 0: exactly half of part 0's pixels remain, up to a column.
  EXPECT_NEAR(f[0], 0.5, 0.01);
  EXPECT_DOUBLE_EQ(f[1], 1.0);
  EXPECT_EQ(f[2], 0.0);
  EXPECT_EQ(f[3], 0.0);
  EXPECT_THROW(VisibleFractions(scene, camera, Eigen::Isometry3d::Identity(), {-1}), InputError);
}

TEST(Render, ACameraLookingAwayThrows) {
  const RenderScene scene = FrontalPlane(1.0);
  const Eigen::Isometry3d away(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const PinholeCamera camera;
  BESTPICK_EXPECT_THROWS_MESSAGE(RenderDepth(scene, camera, away), InputError, "the camera sees nothing");
  StereoCamera head;
  head.world_from_left = away;
  BESTPICK_EXPECT_THROWS_MESSAGE(RenderStereo(scene, head), InputError, "the camera sees nothing");
  BESTPICK_EXPECT_THROWS_MESSAGE(RenderDepthSensor(scene, camera, away), InputError, "the camera sees nothing");
  BESTPICK_EXPECT_THROWS_MESSAGE(RenderDepth(RenderScene(), camera, Eigen::Isometry3d::Identity()), InputError,
                                 "sees nothing");
}

TEST(Render, BadOptionsThrow) {
  const RenderScene scene = FrontalPlane(1.0);
  StereoCamera head;
  auto stereo_with = [&](auto change) {
    StereoRenderOptions options;
    change(options);
    return RenderStereo(scene, head, options);
  };
  BESTPICK_EXPECT_THROWS_MESSAGE(stereo_with([](StereoRenderOptions& o) { o.supersampling = 0; }), InputError,
                                 "supersampling");
  BESTPICK_EXPECT_THROWS_MESSAGE(stereo_with([](StereoRenderOptions& o) { o.noise_sigma = -1; }), InputError,
                                 "noise_sigma");
  BESTPICK_EXPECT_THROWS_MESSAGE(stereo_with([](StereoRenderOptions& o) { o.speckle_size = 0; }), InputError,
                                 "speckle_size");
  BESTPICK_EXPECT_THROWS_MESSAGE(stereo_with([](StereoRenderOptions& o) { o.albedo = 1.5; }), InputError, "albedo");
  BESTPICK_EXPECT_THROWS_MESSAGE(stereo_with([](StereoRenderOptions& o) { o.ambient = NAN; }), InputError, "ambient");
  auto sensor_with = [&](auto change) {
    DepthSensorOptions options;
    change(options);
    return RenderDepthSensor(scene, head.intrinsics, Eigen::Isometry3d::Identity(), options);
  };
  BESTPICK_EXPECT_THROWS_MESSAGE(sensor_with([](DepthSensorOptions& o) { o.max_incidence = 2.0; }), InputError,
                                 "max_incidence");
  BESTPICK_EXPECT_THROWS_MESSAGE(sensor_with([](DepthSensorOptions& o) { o.sigma_1m = -1e-3; }), InputError,
                                 "sigma_1m");
  BESTPICK_EXPECT_THROWS_MESSAGE(sensor_with([](DepthSensorOptions& o) { o.edge_jump = 0; }), InputError, "edge_jump");
  BESTPICK_EXPECT_THROWS_MESSAGE(sensor_with([](DepthSensorOptions& o) { o.edge_dilation = -1; }), InputError,
                                 "edge_dilation");
  PinholeCamera bad;
  bad.fx = -1;
  EXPECT_THROW(RenderDepth(scene, bad, Eigen::Isometry3d::Identity()), InputError);
  head.baseline = 0;
  EXPECT_THROW(RenderStereo(scene, head), InputError);
}

}  // namespace
}  // namespace bestpick::synth
