#pragma once
// Shared by SGBM's wrapper and the full-resolution refinement: the pair's check, and their fixed-point output as
// the library's map.

#include <opencv2/core.hpp>

#include "bestpick/perception/image.hpp"

namespace bestpick::perception::internal {

/// \throws InputError when a stereo pair's images are empty or differ in size.
void CheckStereoPair(const ImageU8& left, const ImageU8& right);

/// A CV_16S disparity × 16 (SGBM's fixed point) in pixels; below min_disparity becomes min_disparity − 1 (invalid).
ImageF DisparityFromFixedPoint(const cv::Mat& fixed, int min_disparity);

}  // namespace bestpick::perception::internal
