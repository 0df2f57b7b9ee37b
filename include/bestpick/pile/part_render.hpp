#pragma once
/// \file
/// A part instance ray-cast on a camera's pixel grid: what the burial (burial.hpp) compares with the measured depth.
/// It needs the part, its pose and the grid's camera only, not the measurement, so io::PileModelFromScene casts the
/// candidates on the second core while SGBM runs on the first (OpenCV's SGBM is single-threaded).

#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/part_model.hpp"
#include "bestpick/perception/camera.hpp"

namespace bestpick::pile {

/// The part's depth (camera z, metres) along the rays of the grid pixels its bounding box can project onto: through
/// each pixel's centre and through its four corners (infinity where a ray misses the part).
struct PartRender {
  perception::PinholeCamera camera;  ///< the grid cast on
  Eigen::Isometry3d camera_from_part = Eigen::Isometry3d::Identity();
  int u0 = 0, v0 = 0;          ///< the first pixel of the projected box
  int cols = 0, rows = 0;      ///< its size; 0 when the part projects on no pixel (behind the camera, out of view)
  std::vector<double> centre;  ///< rows × cols, row-major: pixel (u0 + i, v0 + j) at j · cols + i
  std::vector<double> corner;  ///< (rows + 1) × (cols + 1): corner (u0 + i − ½, v0 + j − ½) at j · (cols + 1) + i

  double centre_at(int i, int j) const { return centre[static_cast<size_t>(j) * cols + i]; }
  double corner_at(int i, int j) const { return corner[static_cast<size_t>(j) * (cols + 1) + i]; }
};

/// Ray-casts `part` at `camera_from_part` through the pixels of `camera` that its bounding box projects onto (every
/// pixel when the box reaches behind the camera's plane: rays only look forward). OpenMP over rows for a large box;
/// the same depths on any number of threads. \throws InputError for a non-finite pose
PartRender RenderPart(const mesh::PartModel& part, const Eigen::Isometry3d& camera_from_part,
                      const perception::PinholeCamera& camera);

}  // namespace bestpick::pile
