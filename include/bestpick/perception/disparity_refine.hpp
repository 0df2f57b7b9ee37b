#pragma once
/// \file
/// The full-resolution refinement of a pyramid level's disparity. SGBM on level L is 8 × cheaper per
/// level, but its pixels are 2^L × wider: rims bleed and the grid's median has a quarter of the samples. The
/// refinement searches each full-resolution pixel again, but only in the narrow band that the coarse disparity
/// around it allows, and applies SGBM's own checks there:
/// - the band: [2^L · min − 2^L, 2^L · max + 2^L] over the 3 × 3 coarse pixels around the pixel's own (a flat
///   patch has a band of a few disparities; a rim spans both sides' disparities);
/// - the cost: SGBM's pre-filter (the x-Sobel capped at ±pre_filter_cap), absolute differences summed over the
///   block_size² block;
/// - the best disparity in the band, refined to sub-pixel by a parabola through its neighbours' costs;
/// - invalid when another disparity more than 1 away comes within the uniqueness ratio, when the left–right
///   check disagrees by more than disp12_max_diff (the right image's best match, over the same bands), and in
///   speckles (cv::filterSpeckles with SGBM's window and range).
/// On the 30 stereo piles of the experiment, the level-1 disparity refined this way gives the surface error of
/// SGBM at full resolution (docs/sensors.md, "Sensor resolution"); a pixel costs ~band × block² operations, not SGBM's
/// num_disparities × 5 path updates.

#include "bestpick/perception/disparity.hpp"
#include "bestpick/perception/image.hpp"

namespace bestpick::perception {

/// The disparity of every pixel of the full-resolution pair, from `coarse`, the disparity of the same pair on
/// pyramid level `level` (≥ 1; PyramidLevel's images, SgbmAtLevel's parameters: invalid < its min_disparity).
/// `full` are the full resolution's SGBM parameters (range, block, checks). Invalid pixels hold
/// full.min_disparity − 1, as ComputeDisparity's. Deterministic: the same result on any number of threads.
/// \throws InputError when the images differ in size, the coarse map does not match the level's size, or on bad
/// parameters
ImageF RefineDisparity(const ImageU8& left, const ImageU8& right, const ImageF& coarse, int level,
                       const SgbmParameters& full);

}  // namespace bestpick::perception
