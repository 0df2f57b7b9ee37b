// The full-resolution refinement of a pyramid level's disparity: it recovers the true disparity of a textured
// scene with a depth edge to sub-pixel accuracy, sharper at the edge than the level's own disparity, stays within
// the band the level allows, gives the same result on any number of threads, and refuses bad input.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/perception/disparity_refine.hpp"
#include "bestpick/perception/stereo_pyramid.hpp"
#include "test_util.hpp"

namespace bestpick::perception {
namespace {

constexpr int kRows = 120, kCols = 200;
constexpr int kBackground = 20, kForeground = 30;  // disparities
// The foreground square: rows and columns [40, 90) of the left image.
bool InSquare(int y, int x) { return y >= 40 && y < 90 && x >= 70 && x < 120; }

// A random-texture pair of a background plane and a square in front of it, both frontal: each left pixel shows
// the texture of its surface, and the right image shows the same surface points kBackground or kForeground
// pixels to the left (the square occludes the background in the right image too).
void EdgePair(ImageU8& left, ImageU8& right, ImageF& truth) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> grey(0, 255);
  const int wide = kCols + kForeground;
  ImageU8 back(kRows, wide), front(kRows, wide);
  for (Eigen::Index i = 0; i < back.size(); ++i) back.data()[i] = static_cast<std::uint8_t>(grey(rng));
  for (Eigen::Index i = 0; i < front.size(); ++i) front.data()[i] = static_cast<std::uint8_t>(grey(rng));
  left.resize(kRows, kCols);
  right.resize(kRows, kCols);
  truth.resize(kRows, kCols);
  // Texture coordinate s of a surface point seen at left pixel x: s = x (the right image sees it at x − d).
  for (int y = 0; y < kRows; ++y) {
    for (int x = 0; x < kCols; ++x) {
      const bool front_here = InSquare(y, x);
      left(y, x) = front_here ? front(y, x) : back(y, x);
      truth(y, x) = front_here ? kForeground : kBackground;
    }
    for (int xr = 0; xr < kCols; ++xr) {
      // The right pixel sees the square when x = xr + kForeground lies in it, else the background at xr + kBackground.
      const int xf = xr + kForeground;
      right(y, xr) = xf < kCols && InSquare(y, xf) ? front(y, xf) : back(y, std::min(xr + kBackground, wide - 1));
    }
  }
}

SgbmParameters Parameters() {
  SgbmParameters p;
  p.min_disparity = 16;
  p.num_disparities = 32;
  p.block_size = 5;
  return p;
}

ImageF CoarseDisparity(const ImageU8& left, const ImageU8& right, int level) {
  return ComputeDisparity(PyramidLevel(left, level), PyramidLevel(right, level), SgbmAtLevel(Parameters(), level));
}

// Pixels at least `margin` from the square's rim (and from the left border the search leaves).
bool AwayFromEdges(int y, int x, int margin) {
  if (x < Parameters().min_disparity + Parameters().num_disparities + margin) return false;
  for (int dy = -margin; dy <= margin; ++dy) {
    for (int dx = -margin; dx <= margin; ++dx) {
      const int yy = std::clamp(y + dy, 0, kRows - 1), xx = std::clamp(x + dx, 0, kCols - 1);
      if (InSquare(yy, xx) != InSquare(y, x)) return false;
    }
  }
  return true;
}

TEST(DisparityRefine, RecoversTheDisparityToSubPixelAccuracyAndTheEdgeSharply) {
  ImageU8 left, right;
  ImageF truth;
  EdgePair(left, right, truth);
  const ImageF coarse = CoarseDisparity(left, right, 1);
  const ImageF refined = RefineDisparity(left, right, coarse, 1, Parameters());
  ASSERT_EQ(refined.rows(), kRows);
  ASSERT_EQ(refined.cols(), kCols);
  int flat = 0, flat_valid = 0, flat_exact = 0;
  int rim = 0, rim_wrong_refined = 0, rim_wrong_coarse = 0;
  for (int y = 0; y < kRows; ++y) {
    for (int x = Parameters().min_disparity + Parameters().num_disparities; x < kCols; ++x) {
      const float d = refined(y, x);
      const bool valid = d >= Parameters().min_disparity;
      if (AwayFromEdges(y, x, 3)) {
        ++flat;
        flat_valid += valid;
        flat_exact += valid && std::abs(d - truth(y, x)) <= 0.25f;
      } else {
        // The pixels within 3 of the rim: a wrong side costs a grid cell there.
        ++rim;
        const float c = 2 * coarse(y / 2, x / 2);
        rim_wrong_refined += valid && std::abs(d - truth(y, x)) > 1;
        rim_wrong_coarse += c >= Parameters().min_disparity && std::abs(c - truth(y, x)) > 1;
      }
    }
  }
  EXPECT_GT(flat_valid, 0.95 * flat);
  EXPECT_GT(flat_exact, 0.98 * flat_valid);
  ASSERT_GT(rim, 100);
  EXPECT_LT(rim_wrong_refined, rim_wrong_coarse) << "the refinement should sharpen the rim";
}

TEST(DisparityRefine, StaysWithinTheBandTheLevelAllows) {
  ImageU8 left, right;
  ImageF truth;
  EdgePair(left, right, truth);
  // A coarse map that puts everything on the background (10 at level 1): the square's 30 is outside every band
  // ([2 · 10 − 2, 2 · 10 + 2]), so no pixel may take it; pixels whose band holds no good match are invalid or
  // stay in the band.
  const ImageF coarse = ImageF::Constant((kRows + 1) / 2, (kCols + 1) / 2, kBackground / 2.0f);
  const ImageF refined = RefineDisparity(left, right, coarse, 1, Parameters());
  for (Eigen::Index i = 0; i < refined.size(); ++i) {
    const float d = refined.data()[i];
    if (d < Parameters().min_disparity) continue;
    EXPECT_GE(d, kBackground - 2 - 0.5f);
    EXPECT_LE(d, kBackground + 2 + 0.5f);
  }
  // Where the coarse map has nothing, the refinement has nothing.
  const ImageF none =
      ImageF::Constant((kRows + 1) / 2, (kCols + 1) / 2, SgbmAtLevel(Parameters(), 1).min_disparity - 1);
  const ImageF empty = RefineDisparity(left, right, none, 1, Parameters());
  EXPECT_TRUE((empty.array() < Parameters().min_disparity).all());
}

TEST(DisparityRefine, TheSameOnAnyNumberOfThreads) {
  ImageU8 left, right;
  ImageF truth;
  EdgePair(left, right, truth);
  const ImageF coarse = CoarseDisparity(left, right, 1);
  const int threads = GetNumThreads();
  SetNumThreads(1);
  const ImageF one = RefineDisparity(left, right, coarse, 1, Parameters());
  SetNumThreads(2);
  const ImageF two = RefineDisparity(left, right, coarse, 1, Parameters());
  SetNumThreads(threads);
  EXPECT_EQ(one, two);
}

TEST(DisparityRefine, WorksFromLevelTwo) {
  ImageU8 left, right;
  ImageF truth;
  EdgePair(left, right, truth);
  const ImageF refined = RefineDisparity(left, right, CoarseDisparity(left, right, 2), 2, Parameters());
  int flat = 0, exact = 0;
  for (int y = 0; y < kRows; ++y) {
    for (int x = 0; x < kCols; ++x) {
      if (!AwayFromEdges(y, x, 5)) continue;
      ++flat;
      exact += std::abs(refined(y, x) - truth(y, x)) <= 0.25f;
    }
  }
  // Level 2 of this small pair is 50 x 30: SGBM there misses more near the borders than level 1 does.
  EXPECT_GT(exact, 0.8 * flat);
}

TEST(DisparityRefine, NegativeDisparities) {
  // Verged cameras see parts at negative disparities: the right image shows a point 6 pixels right of the left's.
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> grey(0, 255);
  ImageU8 texture(kRows, kCols + 6);
  for (Eigen::Index i = 0; i < texture.size(); ++i) texture.data()[i] = static_cast<std::uint8_t>(grey(rng));
  const ImageU8 left = texture.rightCols(kCols), right = texture.leftCols(kCols);  // x_right = x_left + 6
  SgbmParameters p = Parameters();
  p.min_disparity = -16;
  p.num_disparities = 32;
  const ImageF coarse = ComputeDisparity(PyramidLevel(left, 1), PyramidLevel(right, 1), SgbmAtLevel(p, 1));
  const ImageF refined = RefineDisparity(left, right, coarse, 1, p);
  int inside = 0, exact = 0;
  for (int y = 5; y < kRows - 5; ++y) {
    // Away from the left border SGBM leaves invalid (min + count = 16 pixels) and the right one the matches leave.
    for (int x = 20; x < kCols - 16; ++x) {
      ++inside;
      exact += std::abs(refined(y, x) + 6.0f) <= 0.25f;
    }
  }
  EXPECT_GT(exact, 0.95 * inside);
}

TEST(DisparityRefine, RefusesBadInput) {
  ImageU8 left, right;
  ImageF truth;
  EdgePair(left, right, truth);
  const ImageF coarse = CoarseDisparity(left, right, 1);
  BESTPICK_EXPECT_THROWS_MESSAGE(RefineDisparity(left, right, coarse, 0, Parameters()), InputError,
                                 "level: expected 1 .. 4, got 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(RefineDisparity(left, right, coarse, 2, Parameters()), InputError,
                                 "the coarse disparity is 100 x 60, level 2 of the 200 x 120 pair is 50 x 30");
  BESTPICK_EXPECT_THROWS_MESSAGE(RefineDisparity(left, right.leftCols(150), coarse, 1, Parameters()), InputError,
                                 "expected the same size");
  BESTPICK_EXPECT_THROWS_MESSAGE(RefineDisparity(ImageU8(), right, coarse, 1, Parameters()), InputError,
                                 "the images are empty");
  SgbmParameters bad = Parameters();
  bad.block_size = 4;
  BESTPICK_EXPECT_THROWS_MESSAGE(RefineDisparity(left, right, coarse, 1, bad), InputError, "block_size");
}

}  // namespace
}  // namespace bestpick::perception
