// CullOutliers (DESIGN §5, step 2) on small maps whose outliers are known by construction.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/perception/outliers.hpp"
#include "test_util.hpp"

namespace bestpick::perception {
// The test speaks the modules around this one.
namespace {

// A gently sloped plane of disparities (about 40 px, 0.05 px a column): every pixel agrees with its neighbours.
ImageF Slope(int rows = 40, int cols = 60) {
  ImageF map(rows, cols);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) map(v, u) = 40.0f + 0.05f * static_cast<float>(u) + 0.02f * static_cast<float>(v);
  return map;
}

OutlierOptions MedianOnly() {
  OutlierOptions o;
  o.speckle_size = 0;
  return o;
}

OutlierOptions SpecklesOnly() {
  OutlierOptions o;
  o.median_radius = 0;
  return o;
}

int CountInvalid(const Mask& m) { return static_cast<int>((m.array() != 0).count()); }

TEST(CullOutliers, AConsistentMapLosesNothing) {
  const ImageF map = Slope();
  Mask invalid = Mask::Zero(map.rows(), map.cols());
  const OutlierReport report = CullOutliers(map, invalid);
  EXPECT_EQ(report.speckle_pixels, 0);
  EXPECT_EQ(report.median_pixels, 0);
  EXPECT_EQ(CountInvalid(invalid), 0);
}

TEST(CullOutliers, TheLocalMedianRemovesExactlyTheSpikes) {
  ImageF map = Slope();
  map(10, 10) += 8.0f;   // far above k · MAD = 4 · 0.5 = 2 px
  map(30, 45) -= 5.0f;
  map(20, 20) += 1.5f;   // within 2 px of the median: kept
  const ImageF before = map;
  Mask invalid = Mask::Zero(map.rows(), map.cols());
  const OutlierReport report = CullOutliers(map, invalid, MedianOnly());
  EXPECT_EQ(report.median_pixels, 2);
  EXPECT_EQ(report.speckle_pixels, 0);
  EXPECT_EQ(CountInvalid(invalid), 2);
  EXPECT_TRUE(invalid(10, 10) && invalid(30, 45));
  EXPECT_FALSE(invalid(20, 20));
  EXPECT_TRUE(map == before);  // the map itself is not changed
}

TEST(CullOutliers, ASmallIsolatedBlobIsASpeckle) {
  ImageF map = Slope();
  for (int v = 5; v < 9; ++v)
    for (int u = 30; u < 35; ++u) map(v, u) = 10.0f;  // 20 pixels, 30 px away from their surroundings
  Mask invalid = Mask::Zero(map.rows(), map.cols());
  const OutlierReport report = CullOutliers(map, invalid, SpecklesOnly());
  EXPECT_EQ(report.speckle_pixels, 20);
  EXPECT_EQ(report.median_pixels, 0);
  for (int v = 5; v < 9; ++v)
    for (int u = 30; u < 35; ++u) EXPECT_TRUE(invalid(v, u)) << v << ", " << u;
  EXPECT_EQ(CountInvalid(invalid), 20);
  // A blob of more than speckle_size pixels is a surface, not a speckle.
  OutlierOptions large = SpecklesOnly();
  large.speckle_size = 19;
  Mask kept = Mask::Zero(map.rows(), map.cols());
  EXPECT_EQ(CullOutliers(map, kept, large).speckle_pixels, 0);
}

TEST(CullOutliers, AValidPixelAmongInvalidOnesLacksSupport) {
  const ImageF map = Slope();
  Mask invalid = Mask::Ones(map.rows(), map.cols());
  invalid.block(0, 0, map.rows(), 30).setZero();  // the left half valid
  invalid(20, 45) = 0;                            // one lone valid pixel in the invalid right half
  const OutlierReport report = CullOutliers(map, invalid, MedianOnly());
  EXPECT_TRUE(invalid(20, 45));
  EXPECT_EQ(report.median_pixels, 1);  // the left half's corners keep 9 ≥ min_support = 6 valid neighbours
}

TEST(CullOutliers, NonFinitePixelsBecomeInvalidAndInvalidOnesStayInvalid) {
  ImageF map = Slope();
  map(3, 3) = std::numeric_limits<float>::quiet_NaN();
  map(4, 4) = std::numeric_limits<float>::infinity();
  Mask invalid = Mask::Zero(map.rows(), map.cols());
  invalid(7, 7) = 1;
  map(7, 7) = 1000.0f;  // an invalid pixel's value does not count
  CullOutliers(map, invalid, MedianOnly());
  EXPECT_TRUE(invalid(3, 3) && invalid(4, 4) && invalid(7, 7));
  EXPECT_EQ(CountInvalid(invalid), 3);
}

TEST(CullOutliers, RefusesBadOptionsAndSizes) {
  const ImageF map = Slope();
  Mask invalid = Mask::Zero(map.rows(), map.cols());
  OutlierOptions o;
  o.median_radius = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(CullOutliers(map, invalid, o), InputError,
                                 "^outliers: expected speckle_size, median_radius and min_support >= 0$");
  o = {};
  o.mad_k = 0;
  BESTPICK_EXPECT_THROWS_MESSAGE(CullOutliers(map, invalid, o), InputError, "^outliers: expected speckle_range >= 0");
  Mask empty;
  BESTPICK_EXPECT_THROWS_MESSAGE(CullOutliers(ImageF(), empty), InputError, "^depth map: the map is empty$");
}

}  // namespace
}  // namespace bestpick::perception
