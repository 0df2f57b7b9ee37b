// CullOutliers (docs/sensors.md, "The pile model", step 3) on small maps whose outliers are known by construction.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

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

// The local-median rule as docs/sensors.md ("The pile model", step 3) states it, with both selections for every
// pixel: what CullOutliers's shortcut (a median within k · mad_floor is told by counting) must reproduce exactly.
Mask ReferenceMedianCull(const ImageF& map, const Mask& invalid, const OutlierOptions& o) {
  Mask out = invalid;
  const int rows = static_cast<int>(map.rows()), cols = static_cast<int>(map.cols()), r = o.median_radius;
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      if (invalid(v, u)) continue;
      std::vector<float> window;
      for (int y = std::max(0, v - r); y <= std::min(rows - 1, v + r); ++y)
        for (int x = std::max(0, u - r); x <= std::min(cols - 1, u + r); ++x)
          if (!invalid(y, x)) window.push_back(map(y, x));
      bool outlier = static_cast<int>(window.size()) < o.min_support;
      if (!outlier) {
        std::sort(window.begin(), window.end());
        const float median = window[window.size() / 2];
        std::vector<float> deviations;
        for (const float w : window) deviations.push_back(std::abs(w - median));
        std::sort(deviations.begin(), deviations.end());
        const double mad = std::max<double>(deviations[deviations.size() / 2], o.mad_floor);
        outlier = std::abs(map(v, u) - median) > o.mad_k * mad;
      }
      if (outlier) out(v, u) = 1;
    }
  }
  return out;
}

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
  map(10, 10) += 8.0f;  // far above k · MAD = 4 · 0.5 = 2 px
  map(30, 45) -= 5.0f;
  map(20, 20) += 1.5f;  // within 2 px of the median: kept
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

TEST(CullOutliers, TheLocalMedianMatchesTheRuleWithBothSelectionsOnEveryPixel) {
  // Rough maps with holes, spikes and steps, on integer and on fine values (medians land exactly k · mad_floor
  // away, at the shortcut's edge), with and without a floor.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 24; ++trial) {
    const int rows = 30 + trial % 5, cols = 41 + trial % 7;
    ImageF map(rows, cols);
    Mask invalid(rows, cols);
    std::uniform_real_distribution<float> noise(-1.5f, 1.5f), unit(0.0f, 1.0f);
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        float value = 40.0f + (u > cols / 2 ? 6.0f : 0.0f) + noise(rng) * static_cast<float>(trial % 3);
        if (unit(rng) < 0.05f) value += 10.0f * noise(rng);
        if (trial % 2) value = std::round(value * 2.0f) / 2.0f;  // half-pixel steps: ties at exactly 2 px
        map(v, u) = value;
        invalid(v, u) = unit(rng) < 0.15f * static_cast<float>(trial % 4) ? 1 : 0;
      }
    }
    OutlierOptions o = MedianOnly();
    o.mad_floor = trial % 4 == 3 ? 0.0 : 0.5;
    o.median_radius = 1 + trial % 3;
    Mask culled = invalid;
    CullOutliers(map, culled, o);
    const Mask expected = ReferenceMedianCull(map, invalid, o);
    EXPECT_TRUE(culled == expected) << "trial " << trial << ": " << CountInvalid(culled) << " invalid, the rule gives "
                                    << CountInvalid(expected);
  }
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
