#pragma once
/// \file
/// Stereo at the pile model's resolution: the disparity computed on the level of the image pyramid that
/// the model's grid needs, not at full resolution and then down-sampled. Each level halves the images (cv::pyrDown,
/// a 5 × 5 Gaussian, then every second pixel), so SGBM does 4^L × less work per disparity and searches 2^L × fewer.

#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/disparity.hpp"
#include "bestpick/perception/image.hpp"

namespace bestpick::perception {

/// The highest level a scene may ask for (1/16 of the images' side).
inline constexpr int kMaxStereoLevel = 4;

/// The image `level` levels down the Gaussian pyramid (cv::pyrDown `level` times; level 0 is the image itself).
/// A level has ⌈size / 2⌉ of the pixels of the one above.
/// \throws InputError for a level outside 0..kMaxStereoLevel or an image that would vanish
ImageU8 PyramidLevel(const ImageU8& image, int level);

/// The camera of that level: pixel i of a level is pixel 2i of the level above (cv::pyrDown samples the even
/// pixels), so fx, fy and cx, cy halve at each level.
PinholeCamera PyramidCamera(const PinholeCamera& camera, int level);

/// SGBM's parameters for the images `level` levels down, s = 2^level:
/// - the disparity range: min ⌊min / s⌋, and the count up to the next multiple of 16 that covers (min + count) / s;
/// - the block side round(side / s), made odd, and P1, P2 by the block's area (0, automatic, stays automatic);
/// - the speckle window / s², the speckle range and the left-right tolerance / s, each at least 1 when set.
/// The uniqueness ratio, the pre-filter cap and the mode stay.
SgbmParameters SgbmAtLevel(const SgbmParameters& full, int level);

/// The level the pile model computes the disparity on for grid step `step` (PileOptions::stereo_level = −1): the
/// largest L with 2^L ≤ step / 2 and 2^L dividing the step, so that each grid cell still takes the median of at least
/// 2 × 2 of the level's pixels.
int StereoLevelForStep(int step);

}  // namespace bestpick::perception
