#include "bestpick/perception/camera.hpp"

#include <cmath>
#include <cstdio>

#include "bestpick/core/error.hpp"
#include "bestpick/core/units.hpp"

namespace bestpick::perception {

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

PinholeCamera PinholeCamera::FromK(const Eigen::Matrix3d& K, int width, int height, const std::string& what) {
  if (!K.allFinite() || K(0, 1) != 0 || K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1) {
    throw InputError(what + ": expected an intrinsic matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  }
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = K(0, 0);
  camera.fy = K(1, 1);
  camera.cx = K(0, 2);
  camera.cy = K(1, 2);
  camera.Validate(what);
  return camera;
}

void PinholeCamera::Validate(const std::string& what) const {
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) {
    throw InputError(what + ": expected an image size of 1 to " + std::to_string(kMaxImageSide) +
                     " pixels a side, got " + std::to_string(width) + " x " + std::to_string(height));
  }
  // fx = 1e-300 or 1e300 passed as "positive and finite" and then made every ray or disparity degenerate.
  const auto plausible_focal = [](double f) {
    return std::isfinite(f) && f >= kMinFocalPixels && f <= kMaxFocalPixels;
  };
  if (!(plausible_focal(fx) && plausible_focal(fy))) {
    char text[160];
    std::snprintf(text, sizeof text, ": expected focal lengths fx, fy of %g to %g pixels, got %g, %g", kMinFocalPixels,
                  kMaxFocalPixels, fx, fy);
    throw InputError(what + text);
  }
  // Not against width and height: a BOP camera file gives K before the depth map gives the size.
  const auto plausible_centre = [](double c) { return std::isfinite(c) && std::abs(c) <= 2.0 * kMaxImageSide; };
  if (!(plausible_centre(cx) && plausible_centre(cy))) {
    char text[160];
    std::snprintf(text, sizeof text, ": expected a principal point (cx, cy) within %d pixels of the origin, got %g, %g",
                  2 * kMaxImageSide, cx, cy);
    throw InputError(what + text);
  }
}

Eigen::Isometry3d StereoCamera::world_from_right() const {
  return world_from_left * Eigen::Translation3d(baseline, 0, 0);
}

Eigen::Isometry3d StereoCamera::world_from_middle() const {
  return world_from_left * Eigen::Translation3d(0.5 * baseline, 0, 0);
}

Eigen::Matrix4d StereoCamera::ReprojectionQ() const {
  // OpenCV's stereoRectify with T = (−baseline, 0, 0) and equal principal points: w = d / baseline.
  const PinholeCamera& c = intrinsics;
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  q(0, 0) = 1;
  q(0, 3) = -c.cx;
  q(1, 1) = 1;
  q(1, 3) = -c.cy;
  q(2, 3) = c.fx;
  q(3, 2) = 1.0 / baseline;
  return q;
}

StereoCamera StereoCamera::FromReprojectionQ(const Eigen::Matrix4d& Q, int width, int height, const std::string& what) {
  // [[1, 0, 0, −cx], [0, 1, 0, −cy], [0, 0, 0, f], [0, 0, 1/B, (cx − cx')/B]] with T = (−B, 0, 0).
  const bool shape = Q.allFinite() && Q(0, 0) == 1 && Q(1, 1) == 1 && Q(0, 1) == 0 && Q(0, 2) == 0 && Q(1, 0) == 0 &&
                     Q(1, 2) == 0 && Q(2, 0) == 0 && Q(2, 1) == 0 && Q(2, 2) == 0 && Q(3, 0) == 0 && Q(3, 1) == 0 &&
                     Q(2, 3) > 0 && Q(3, 2) != 0 && std::abs(Q(3, 3)) <= 1e-9;
  if (!shape) {
    throw InputError(what + ": expected the reprojection matrix of a rectified pair with equal principal points");
  }
  StereoCamera camera;
  camera.intrinsics = PinholeCamera{width, height, Q(2, 3), Q(2, 3), -Q(0, 3), -Q(1, 3)};
  camera.baseline = std::abs(1.0 / Q(3, 2));
  camera.Validate(what);
  return camera;
}

StereoCamera StereoCamera::LookingDown(const Eigen::Vector3d& world_point, double height) {
  StereoCamera camera;
  Eigen::Matrix3d rotation;  // camera x = world x, y = world −y, z = world −z
  rotation << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  camera.world_from_left.linear() = rotation;
  camera.world_from_left.translation() = world_point + Eigen::Vector3d(-0.5 * camera.baseline, 0, height);
  return camera;
}

void StereoCamera::Validate(const std::string& what) const {
  intrinsics.Validate(what);
  if (!(std::isfinite(baseline) && baseline >= kMinBaseline && baseline <= kMaxBaseline))
    throw InputError(what + ": expected a baseline of 0.1 mm to 10 m, got " + FormatLength(baseline));
  if (!world_from_left.matrix().allFinite()) throw InputError(what + ": expected a finite camera pose");
}

}  // namespace bestpick::perception
