#pragma once
/// \file
/// Disparity from a rectified stereo pair with OpenCV's semi-global block matching
/// (docs/sensors.md, "The pile model", step 1).

#include <string>
#include <vector>

#include "bestpick/perception/image.hpp"

namespace bestpick::perception {

/// cv::StereoSGBM's parameters, with defaults for the default stereo head over the default bin (disparity 97 px at
/// 1 m, 111 px at the wall tops): the search covers 80 ≤ d < 128, depths 0.76–1.22 m.
struct SgbmParameters {
  int min_disparity = 80;
  int num_disparities = 48;  ///< a positive multiple of 16
  int block_size = 5;        ///< odd, 1..255
  int p1 = 0;                ///< 0: 8 · block_size², OpenCV's suggestion for grey images
  int p2 = 0;                ///< 0: 32 · block_size²
  int disp12_max_diff = 1;   ///< left-right check tolerance in pixels (< 0 disables it)
  int pre_filter_cap = 63;
  int uniqueness_ratio = 10;
  int speckle_window_size = 100;
  int speckle_range = 2;
  std::string mode = "sgbm";  ///< "sgbm" (5 directions), "hh" (8, full), "3way"

  /// \throws InputError naming `what` and the field when a value is out of OpenCV's range
  void Validate(const std::string& what = "stereo") const;
};

/// One integer field of SgbmParameters, described once for the scene file and the bindings.
struct SgbmField {
  const char* name;  ///< the member, the scene file's key and the Python attribute
  int SgbmParameters::* member;
  int low, high;  ///< what a scene file may hold (Validate() checks the combinations)
  const char* help;
};

/// Every integer field, in the scene file's order (`mode`, the one string, follows them).
const std::vector<SgbmField>& SgbmFields();

/// The disparity of every left pixel in pixels (sub-pixel, 1/16 steps). Invalid pixels (no match, failed
/// uniqueness or left-right check, speckles removed, the left border where the search leaves the right image)
/// hold `min_disparity − 1`, i.e. `disparity < min_disparity` ⇔ invalid (docs/sensors.md, "The pile model").
/// \throws InputError when the images are empty or differ in size, on bad parameters, or when the search
///         min_disparity .. min_disparity + num_disparities − 1 leaves the image's width
ImageF ComputeDisparity(const ImageU8& left, const ImageU8& right, const SgbmParameters& parameters = {});

/// 1 where `disparity < min_disparity` or not finite.
Mask InvalidDisparity(const ImageF& disparity, int min_disparity);

}  // namespace bestpick::perception
