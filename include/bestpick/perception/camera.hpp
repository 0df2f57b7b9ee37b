#pragma once
/// \file
/// Pinhole cameras and the rectified stereo head (camera frame x right, y down, z forward: docs/concepts.md,
/// "Frames and poses").

#include <string>

#include <Eigen/Geometry>

namespace bestpick::perception {

/// The plausible camera (Validate()): images of 1 to kMaxImageSide pixels a side, focal lengths of 1 to 10^6 pixels,
/// the principal point within 2 · kMaxImageSide pixels of the origin, a stereo baseline of 0.1 mm to 10 m.
inline constexpr int kMaxImageSide = 20000;
inline constexpr double kMinFocalPixels = 1.0;
inline constexpr double kMaxFocalPixels = 1e6;
inline constexpr double kMinBaseline = 1e-4;
inline constexpr double kMaxBaseline = 10.0;

/// An ideal (undistorted, rectified) pinhole camera. Pixel centres are at integer (u, v), OpenCV's convention.
struct PinholeCamera {
  int width = 640;
  int height = 480;
  double fx = 811.0;  // the Bumblebee2 with its 6 mm lens: 6 mm / 7.4 µm pixels
  double fy = 811.0;
  double cx = 319.5;
  double cy = 239.5;

  Eigen::Matrix3d K() const;
  /// From a 3 × 3 intrinsic matrix (zero skew). \throws InputError naming `what` on a bad matrix or size
  static PinholeCamera FromK(const Eigen::Matrix3d& K, int width, int height, const std::string& what = "camera");
  /// The viewing direction (z = 1) of pixel (u, v), camera frame.
  Eigen::Vector3d PixelRay(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  /// Pixel coordinates of a camera-frame point (z > 0 assumed).
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const { return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy}; }
  /// \throws InputError naming `what` unless the size, focal lengths and principal point are plausible (above)
  void Validate(const std::string& what = "camera") const;
};

/// A rectified stereo pair: two identical pinhole cameras, the right one `baseline` metres along the left one's +x.
/// The pose is the left camera's; disparity d = u_left − u_right = fx · baseline / z.
struct StereoCamera {
  PinholeCamera intrinsics;
  double baseline = 0.12;  // the Bumblebee2's
  Eigen::Isometry3d world_from_left = Eigen::Isometry3d::Identity();

  Eigen::Isometry3d world_from_right() const;
  /// The point between the cameras (where an active-stereo projector sits), same orientation.
  Eigen::Isometry3d world_from_middle() const;
  /// OpenCV's 4 × 4 reprojection matrix Q: [x y z w]ᵀ = Q [u v d 1]ᵀ, point = (x, y, z) / w in the left frame.
  Eigen::Matrix4d ReprojectionQ() const;
  /// The rectified pair of OpenCV's reprojection matrix Q (equal principal points; the pose is identity).
  /// \throws InputError naming `what` when Q is not that of such a pair
  static StereoCamera FromReprojectionQ(const Eigen::Matrix4d& Q, int width, int height, const std::string& what = "Q");
  /// A stereo head centred `height` metres above `world_point`, looking straight down (camera z = world −z,
  /// camera x = world x).
  static StereoCamera LookingDown(const Eigen::Vector3d& world_point, double height = 1.0);
  void Validate(const std::string& what = "camera") const;
};

}  // namespace bestpick::perception
