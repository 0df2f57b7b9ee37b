// The down-sampling to the pile model's grid: the block median, its depth forms, the automatic step and the
// grid's camera.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/perception/downsample.hpp"
#include "test_util.hpp"

namespace bestpick::perception {
namespace {

// A random depth map [m] with dropouts (0) and a few NaN, like a sensor's.
ImageF NoisyDepth(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> depth(0.8f, 1.2f), coin(0, 1);
  ImageF map(rows, cols);
  for (Eigen::Index i = 0; i < map.size(); ++i) {
    const float c = coin(rng);
    map.data()[i] = c < 0.3f ? 0.0f : c < 0.32f ? std::numeric_limits<float>::quiet_NaN() : depth(rng);
  }
  return map;
}

TEST(Downsample, TheBlockMedianOfTheValidPixels) {
  ImageF map = ImageF::Zero(4, 4);
  Mask invalid = Mask::Zero(4, 4);
  map.block(0, 0, 2, 2) << 1, 5, 3, 9;  // median of 4: the upper one, 5
  map.block(0, 2, 2, 2) << 7, 2, 0, 0;  // two valid of 4: still a cell (half), upper median 7
  invalid.block(0, 2, 2, 2) << 0, 0, 1, 1;
  map.block(2, 0, 2, 2) << 4, 0, 0, 0;  // one valid of 4: invalid
  invalid.block(2, 0, 2, 2) << 0, 1, 1, 1;
  map.block(2, 2, 2, 2) << 6, 6, 8, 1;
  ImageF out;
  Mask out_invalid;
  DownsampleMap(map, invalid, 2, out, out_invalid);
  EXPECT_EQ(out(0, 0), 5.0f);
  EXPECT_EQ(out(0, 1), 7.0f);
  EXPECT_EQ(out_invalid(1, 0), 1);
  EXPECT_EQ(out(1, 1), 6.0f);
  EXPECT_EQ(out_invalid.sum(), 1);
}

// Every step's block median equals the order statistic of the block's sorted valid pixels: steps up to 4 sort
// the block with a fixed network (padded with the type's largest value), larger ones select with nth_element.
// Coarse values make ties common; counts at 65535 (the padding's own value) must still count as pixels.
TEST(Downsample, EveryStepsMedianIsTheSortedBlocksOrderStatistic) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 6), coin(0, 9);
  for (const int factor : {1, 2, 3, 4, 5, 6}) {
    const int rows = 6 * factor + 1, cols = 5 * factor + 2;
    ImageF map(rows, cols);
    Mask invalid(rows, cols);
    ImageU16 counts(rows, cols);
    for (Eigen::Index i = 0; i < map.size(); ++i) {
      const int l = level(rng);
      map.data()[i] = 80.0f + 0.25f * static_cast<float>(l);
      invalid.data()[i] = coin(rng) < 3 ? 1 : 0;
      counts.data()[i] = invalid.data()[i] != 0 ? 0 : l == 6 ? 65535 : static_cast<std::uint16_t>(1000 + l);
    }
    ImageF out;
    Mask out_invalid;
    DownsampleMap(map, invalid, factor, out, out_invalid);
    const ImageF depth = DownsampleDepth(counts, 1e-4, factor);
    for (int v = 0; v < rows / factor; ++v) {
      for (int u = 0; u < cols / factor; ++u) {
        std::vector<float> values;
        std::vector<std::uint16_t> valid_counts;
        for (int y = v * factor; y < (v + 1) * factor; ++y) {
          for (int x = u * factor; x < (u + 1) * factor; ++x) {
            if (invalid(y, x) != 0) continue;
            values.push_back(map(y, x));
            valid_counts.push_back(counts(y, x));
          }
        }
        std::sort(values.begin(), values.end());
        std::sort(valid_counts.begin(), valid_counts.end());
        const size_t n = values.size();
        if (2 * n < static_cast<size_t>(factor * factor)) {
          EXPECT_EQ(out_invalid(v, u), 1) << factor << ": " << v << ", " << u;
          EXPECT_EQ(depth(v, u), 0.0f);
          continue;
        }
        EXPECT_EQ(out_invalid(v, u), 0) << factor << ": " << v << ", " << u;
        EXPECT_EQ(out(v, u), values[n / 2]) << factor << ": " << v << ", " << u;      // the upper median
        EXPECT_EQ(depth(v, u), static_cast<float>(valid_counts[(n - 1) / 2] * 1e-4))  // the lower one
            << factor << ": " << v << ", " << u;
      }
    }
  }
}

// Down-sampling depth equals down-sampling its inverse (what the pile model builds on), on a ragged map whose
// size is no multiple of the step; the counts form equals the float form of the same depths.
TEST(Downsample, DepthEqualsTheMapOfInverseDepthAndCountsEqualFloats) {
  for (const int factor : {2, 3, 4, 7}) {
    const ImageF depth = NoisyDepth(61, 83, 3 + factor);
    ImageF inverse(depth.rows(), depth.cols());
    Mask invalid(depth.rows(), depth.cols());
    for (Eigen::Index i = 0; i < depth.size(); ++i) {
      const float z = depth.data()[i];
      invalid.data()[i] = std::isfinite(z) && z > 0 ? 0 : 1;
      inverse.data()[i] = invalid.data()[i] ? 0.0f : 1.0f / z;
    }
    ImageF small_inverse;
    Mask small_invalid;
    DownsampleMap(inverse, invalid, factor, small_inverse, small_invalid);
    const ImageF small = DownsampleDepth(depth, factor);
    ASSERT_EQ(small.rows(), 61 / factor);
    ASSERT_EQ(small.cols(), 83 / factor);
    int cells = 0;
    for (Eigen::Index i = 0; i < small.size(); ++i) {
      ASSERT_EQ(small.data()[i] == 0, small_invalid.data()[i] == 1) << "cell " << i << ", factor " << factor;
      if (small.data()[i] > 0) {
        EXPECT_FLOAT_EQ(1.0f / small.data()[i], small_inverse.data()[i]);
        ++cells;
      }
    }
    EXPECT_GT(cells, small.size() / 2);

    ImageU16 counts(depth.rows(), depth.cols());
    ImageF quantised(depth.rows(), depth.cols());
    for (Eigen::Index i = 0; i < depth.size(); ++i) {
      const float z = depth.data()[i];
      counts.data()[i] = std::isfinite(z) && z > 0 ? static_cast<std::uint16_t>(std::lround(z * 1e4)) : 0;
      quantised.data()[i] = static_cast<float>(counts.data()[i] * 1e-4);
    }
    EXPECT_TRUE(DownsampleDepth(counts, 1e-4, factor).isApprox(DownsampleDepth(quantised, factor)));
  }
}

TEST(Downsample, TheAutomaticStepAndTheTypicalDepth) {
  // The demo pair: fx = 811 px, the bin 0.97 m away, cells of 5 mm → 4; a Photoneo-like 2064 × 1544 map at
  // fx = 2600 px → 13.
  EXPECT_EQ(DownsampleForCell(811, 0.97, kDefaultCellSize, 640, 480), 4);
  EXPECT_EQ(DownsampleForCell(2600, 0.97, kDefaultCellSize, 2064, 1544), 13);
  EXPECT_EQ(DownsampleForCell(100, 5.0, kDefaultCellSize, 640, 480), 1);  // never below 1
  EXPECT_EQ(DownsampleForCell(811, 0.01, kDefaultCellSize, 64, 48), 24);  // keeps a 2 x 2 grid
  BESTPICK_EXPECT_THROWS_MESSAGE(DownsampleForCell(811, 0, 0.005, 640, 480), InputError, "typical depth");
  BESTPICK_EXPECT_THROWS_MESSAGE(DownsampleForCell(811, 1, -1, 640, 480), InputError, "cell size");

  ImageF depth = ImageF::Constant(480, 640, 1.0f);
  depth.topRows(100).setConstant(0.5f);
  depth.bottomRows(100).setZero();  // no depth: not counted
  EXPECT_FLOAT_EQ(TypicalDepth(depth), 1.0f);
  EXPECT_EQ(TypicalDepth(ImageF::Zero(10, 10)), 0.0);
  const ImageU16 counts = ImageU16::Constant(30, 40, 9000);
  EXPECT_NEAR(TypicalDepth(counts, 1e-4), 0.9, 1e-12);
  Mask invalid = Mask::Zero(480, 640);
  invalid.topRows(300).setOnes();
  invalid.bottomRows(100).setOnes();
  EXPECT_FLOAT_EQ(TypicalValue(depth, invalid), 1.0f);
}

TEST(Downsample, TheGridCameraSeesEachCellAtItsBlocksCentre) {
  const PinholeCamera camera{640, 480, 811, 811, 319.5, 239.5};
  const PinholeCamera grid = DownsampledCamera(camera, 4);
  EXPECT_EQ(grid.width, 160);
  EXPECT_EQ(grid.height, 120);
  // The point the full camera sees at pixel (4u + 1.5, 4v + 1.5) projects to grid cell (u, v).
  const Eigen::Vector3d p((4 * 17 + 1.5 - camera.cx) / camera.fx, (4 * 9 + 1.5 - camera.cy) / camera.fy, 1.0);
  EXPECT_NEAR(grid.fx * p.x() + grid.cx, 17.0, 1e-12);
  EXPECT_NEAR(grid.fy * p.y() + grid.cy, 9.0, 1e-12);
}

TEST(Downsample, RefusesBadInput) {
  ImageF out;
  Mask out_invalid;
  BESTPICK_EXPECT_THROWS_MESSAGE(DownsampleMap(ImageF::Ones(8, 8), Mask::Zero(8, 8), 0, out, out_invalid), InputError,
                                 "expected an integer >= 1");
  BESTPICK_EXPECT_THROWS_MESSAGE(DownsampleMap(ImageF::Ones(8, 8), Mask::Zero(8, 7), 2, out, out_invalid), InputError,
                                 "expected the same size");
  BESTPICK_EXPECT_THROWS_MESSAGE(DownsampleDepth(ImageF::Ones(8, 8), 5), InputError, "leaves no grid");
  BESTPICK_EXPECT_THROWS_MESSAGE(DownsampleDepth(ImageU16::Ones(8, 8), 1e-3, 0), InputError, "expected an integer");
}

}  // namespace
}  // namespace bestpick::perception
