// Stereo at the model's resolution: the pyramid levels, their camera, SGBM's parameters scaled to a level, the
// level chosen for a grid step, and the disparity of a level against the full-resolution one.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/perception/stereo_pyramid.hpp"
#include "test_util.hpp"

namespace bestpick::perception {
namespace {

// A random-dot pair of a frontal plane: the right image is the left shifted by `disparity` pixels.
void DotPair(int rows, int cols, int disparity, ImageU8& left, ImageU8& right) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> grey(0, 255);
  ImageU8 texture(rows, cols + disparity);
  for (Eigen::Index i = 0; i < texture.size(); ++i) texture.data()[i] = static_cast<std::uint8_t>(grey(rng));
  left = texture.leftCols(cols);
  right = texture.rightCols(cols);  // x_right = x_left − disparity
}

TEST(StereoPyramid, EachLevelHalvesTheImageAndItsCamera) {
  const ImageU8 image = ImageU8::Constant(481, 640, 100);
  EXPECT_EQ(PyramidLevel(image, 0), image);
  const ImageU8 one = PyramidLevel(image, 1);
  EXPECT_EQ(one.rows(), 241);
  EXPECT_EQ(one.cols(), 320);
  EXPECT_EQ(one(120, 160), 100);  // a constant stays constant
  EXPECT_EQ(PyramidLevel(image, 2).cols(), 160);
  const PinholeCamera camera{640, 481, 811, 810, 319.5, 240};
  const PinholeCamera two = PyramidCamera(camera, 2);
  EXPECT_EQ(two.width, 160);
  EXPECT_EQ(two.height, 121);
  EXPECT_DOUBLE_EQ(two.fx, 811.0 / 4);
  EXPECT_DOUBLE_EQ(two.cx, 319.5 / 4);  // pixel i of level 2 is pixel 4i of the image
  BESTPICK_EXPECT_THROWS_MESSAGE(PyramidLevel(image, 5), InputError, "expected 0 \\(full resolution\\) .. 4");
  BESTPICK_EXPECT_THROWS_MESSAGE(PyramidLevel(ImageU8::Zero(6, 6), 2), InputError, "has no such level");
}

TEST(StereoPyramid, SgbmParametersScaleWithTheLevel) {
  SgbmParameters full;  // 80 + 48, block 5, speckles 100 / 2, left-right 1
  const SgbmParameters one = SgbmAtLevel(full, 1);
  EXPECT_EQ(one.min_disparity, 40);
  EXPECT_EQ(one.num_disparities, 32);  // covers 40..64, a multiple of 16
  EXPECT_EQ(one.block_size, 3);
  EXPECT_EQ(one.p1, 0);  // automatic stays automatic (8 · 3², from the new block)
  EXPECT_EQ(one.speckle_window_size, 25);
  EXPECT_EQ(one.speckle_range, 1);
  EXPECT_EQ(one.disp12_max_diff, 1);
  one.Validate();
  full.p1 = 200;
  full.p2 = 800;
  full.disp12_max_diff = -1;
  const SgbmParameters two = SgbmAtLevel(full, 2);
  EXPECT_EQ(two.min_disparity, 20);
  EXPECT_EQ(two.num_disparities, 16);
  EXPECT_EQ(two.block_size, 1);
  EXPECT_EQ(two.p1, 8);  // 200 · 1² / 5²
  EXPECT_EQ(two.p2, 32);
  EXPECT_EQ(two.disp12_max_diff, -1);  // off stays off
  two.Validate();
  EXPECT_EQ(SgbmAtLevel(full, 0).p1, 200);
}

TEST(StereoPyramid, TheLevelOfAGridStep) {
  EXPECT_EQ(StereoLevelForStep(1), 0);
  EXPECT_EQ(StereoLevelForStep(3), 0);
  EXPECT_EQ(StereoLevelForStep(4), 1);  // 2 × 2 level-1 pixels per cell
  EXPECT_EQ(StereoLevelForStep(6), 1);
  EXPECT_EQ(StereoLevelForStep(8), 2);
  EXPECT_EQ(StereoLevelForStep(12), 2);
  EXPECT_EQ(StereoLevelForStep(13), 0);  // no power of two divides it
  EXPECT_EQ(StereoLevelForStep(64), 4);  // the highest level
}

// A plane at disparity 96 seen at level 1: SGBM there finds 48 (its own pixels), i.e. the same depth.
TEST(StereoPyramid, TheDisparityOfALevelIsTheFullOneOverItsScale) {
  ImageU8 left, right;
  DotPair(120, 240, 96, left, right);
  SgbmParameters full;
  full.min_disparity = 80;
  full.num_disparities = 32;
  const SgbmParameters one = SgbmAtLevel(full, 1);
  const ImageF disparity = ComputeDisparity(PyramidLevel(left, 1), PyramidLevel(right, 1), one);
  int valid = 0;
  double sum = 0;
  for (Eigen::Index v = 10; v < disparity.rows() - 10; ++v) {
    for (Eigen::Index u = 60; u < disparity.cols() - 10; ++u) {
      if (disparity(v, u) >= one.min_disparity) {
        ++valid;
        sum += disparity(v, u);
      }
    }
  }
  ASSERT_GT(valid, 1000);
  EXPECT_NEAR(sum / valid, 48.0, 0.1);
}

}  // namespace
}  // namespace bestpick::perception
