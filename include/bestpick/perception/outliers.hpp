#pragma once
/// \file
/// Statistical outlier culling of a disparity or depth map (docs/sensors.md, "The pile model", step 3): small
/// isolated blobs (speckles), then pixels far from their local median by more than k local MADs.

#include <string>

#include "bestpick/perception/image.hpp"

namespace bestpick::perception {

struct OutlierOptions {
  /// Speckles: 4-connected blobs of valid pixels whose neighbours differ by at most `speckle_range` (map units)
  /// and that have at most `speckle_size` pixels are invalidated (cv::filterSpeckles). 0 disables.
  int speckle_size = 50;
  double speckle_range = 1.0;
  /// Local median test: within the (2r+1)² window, a valid pixel is invalidated when
  /// |value − median| > k · max(MAD, mad_floor), with median and MAD (median absolute deviation) over the valid
  /// pixels of the window; windows with fewer than `min_support` valid pixels invalidate their centre too.
  /// radius 0 disables.
  int median_radius = 2;
  double mad_k = 4.0;
  double mad_floor = 0.5;  ///< map units (disparity pixels, or metres for a depth map: set it accordingly)
  int min_support = 6;

  /// \throws InputError naming `what` and the field for negative sizes or non-finite values
  void Validate(const std::string& what = "outliers") const;
};

/// Counts of what the cull removed.
struct OutlierReport {
  int speckle_pixels = 0;
  int median_pixels = 0;
};

/// Updates `invalid` (1 = invalid) in place; the map itself is not changed.
/// \throws InputError when the sizes differ or the map is empty
OutlierReport CullOutliers(const ImageF& map, Mask& invalid, const OutlierOptions& options = {});

}  // namespace bestpick::perception
