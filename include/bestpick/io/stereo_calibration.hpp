#pragma once
/// \file
/// The calibration of a rectified stereo pair as OpenCV FileStorage YAML (`calib.yml`): K1, D1, K2, D2, R, T and the
/// reprojection matrix Q, plus image_width / image_height (640 x 480 when absent).

#include <string>

#include "bestpick/perception/camera.hpp"

namespace bestpick::io {

using perception::PinholeCamera;
using perception::StereoCamera;

/// Written atomically; D1 = D2 = 0, R = I, T = (−baseline, 0, 0) (a rectified pair). The pose is not stored.
void SaveStereoCalibration(const StereoCamera& camera, const std::string& path);

/// Reads the intrinsics and baseline of a rectified pair (the pose is left at identity): from K1 and T (with
/// K2, D1, D2, R checked to be those of a rectified pair), or from Q alone when the others are absent.
/// \throws InputError naming the file and the entry: a missing or unreadable file, a missing matrix, a wrong size,
///         an unrectified pair (distortion, a rotation, a vertical offset, unequal intrinsics)
StereoCamera LoadStereoCalibration(const std::string& path);

}  // namespace bestpick::io
