// The height field's min/max pyramid: it must give the same crossings as the exhaustive test over the footprint.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/perception/surface.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "test_util.hpp"

namespace bestpick::perception {
// The test speaks the modules around this one.
using namespace bestpick::pile;
using namespace bestpick::io;
namespace {

// Random boxes of gripper-body sizes around the surface: within ±4 cm of it along the ray, some far in front, some
// reaching out of the image. Returns how many of them cross the surface (so the test knows both answers occur).
int ExpectPyramidMatchesExhaustive(const HeightField& field, unsigned seed, int trials) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const PinholeCamera& camera = field.camera();
  int crossing = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const double u = camera.width * (0.5 + 0.7 * uniform(rng)), v = camera.height * (0.5 + 0.7 * uniform(rng));
    const Eigen::Vector3d ray = camera.PixelRay(u, v);
    double z = field.SurfaceDepthAt(ray);
    if (!std::isfinite(z)) z = field.depth().mean();
    z += trial % 10 == 0 ? -0.3 * std::abs(uniform(rng)) : 0.04 * uniform(rng);
    const Eigen::Quaterniond q(Eigen::Vector4d(uniform(rng), uniform(rng), uniform(rng), uniform(rng)).normalized());
    const Eigen::Vector3d size(0.005 + 0.03 * std::abs(uniform(rng)), 0.005 + 0.13 * std::abs(uniform(rng)),
                               0.005 + 0.08 * std::abs(uniform(rng)));
    const Eigen::Isometry3d pose = Eigen::Translation3d(ray * z) * q;
    const bool fast = field.BoxCrossesSurface(size, pose);
    EXPECT_EQ(fast, field.BoxCrossesSurfaceExhaustive(size, pose)) << "trial " << trial;
    crossing += fast;
  }
  return crossing;
}

TEST(HeightFieldPyramid, SameCrossingsAsTheExhaustiveTestOnTheDemoPile) {
  const SceneDescription scene = io::LoadScene(testing::ProjectData("demo_pile/scene.json"));
  const PartModel part(mesh::LoadMesh(testing::ProjectData("conrod/conrod.ply"), "m"));
  const PileModel pile = io::PileModelFromScene(scene, {}, &part);
  const int trials = 5000;
  const int crossing = ExpectPyramidMatchesExhaustive(pile.surface(), 3, trials);
  EXPECT_GT(crossing, trials / 10);
  EXPECT_LT(crossing, trials * 9 / 10);
}

// Grids whose sides are not powers of two (partial blocks at the right and bottom edges of every level), with a
// wall and a spike.
TEST(HeightFieldPyramid, SameCrossingsOnOddGridsWithWallsAndSpikes) {
  for (const auto& [width, height] : {std::pair{37, 23}, std::pair{2, 2}, std::pair{65, 3}}) {
    const PinholeCamera camera{width, height, 60.0, 60.0, 0.5 * (width - 1), 0.5 * (height - 1)};
    ImageF depth(height, width);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) depth(v, u) = static_cast<float>(u > width / 2 ? 0.95 : 1.0);
    }
    depth(height / 2, width / 3) = 0.9f;
    const HeightField field(camera, depth);
    const int crossing = ExpectPyramidMatchesExhaustive(field, 11, 3000);
    EXPECT_GT(crossing, 0) << width << " x " << height;
  }
}

// Around a flat surface: a box through it is crossed, one in front of it or wholly behind it is not (behind is the
// other half of the occupancy test, BoxBehindSurface), and a box reaching behind the camera's plane is tested
// against the whole grid.
TEST(HeightFieldPyramid, EarlyDecisions) {
  const PinholeCamera camera{64, 48, 80.0, 80.0, 31.5, 23.5};
  const HeightField field(camera, ImageF::Constant(48, 64, 1.0f));
  const Eigen::Isometry3d on_surface(Eigen::Translation3d(0, 0, 1.0));
  EXPECT_TRUE(field.BoxCrossesSurface(Eigen::Vector3d(0.2, 0.2, 0.05), on_surface));
  EXPECT_FALSE(
      field.BoxCrossesSurface(Eigen::Vector3d(0.2, 0.2, 0.05), Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.5))));
  EXPECT_FALSE(
      field.BoxCrossesSurface(Eigen::Vector3d(0.2, 0.2, 0.05), Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1.5))));
  // A long box from in front of the camera through the surface.
  EXPECT_TRUE(field.BoxCrossesSurface(Eigen::Vector3d(0.02, 0.02, 2.4), on_surface));
  EXPECT_EQ(field.BoxCrossesSurface(Eigen::Vector3d(0.02, 0.02, 2.4), on_surface),
            field.BoxCrossesSurfaceExhaustive(Eigen::Vector3d(0.02, 0.02, 2.4), on_surface));
}

}  // namespace
}  // namespace bestpick::perception
