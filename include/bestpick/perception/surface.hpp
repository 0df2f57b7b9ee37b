#pragma once
/// \file
/// The pile surface as a height field seen from the camera (docs/sensors.md, "The pile model", step 5): a depth
/// grid, reprojected to the camera frame and triangulated as a grid mesh. Every grid cell is triangulated, also
/// across depth jumps: with the occupancy semantics a jump is a wall of the pile, and leaving it open would let a
/// finger pass through.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/downsample.hpp"  // DownsampleMap, once declared here
#include "bestpick/perception/image.hpp"

namespace bestpick::perception {

/// z = fx · baseline / d for valid disparities (d ≥ min_disparity), 0 elsewhere.
ImageF DepthFromDisparity(const ImageF& disparity, double fx, double baseline, double min_disparity);

/// Every pixel's camera-frame point from its disparity through OpenCV's reprojection matrix Q (as
/// cv::reprojectImageTo3D): rows = pixels in row-major order; invalid pixels (d < min_disparity) are NaN.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> ReprojectDisparity(const ImageF& disparity,
                                                                             const Eigen::Matrix4d& Q,
                                                                             double min_disparity);

struct SmoothingOptions {
  int iterations = 1;   ///< 3 × 3 passes; 0 disables
  double jump = 0.004;  ///< metres: neighbours further away in depth are not averaged (edges stay sharp)
  void Validate(const std::string& what = "smoothing") const;
};
/// Edge-preserving smoothing of a depth grid: each pass replaces a depth by the mean of its 3 × 3 neighbours within
/// `jump` of it.
ImageF SmoothDepth(const ImageF& depth, const SmoothingOptions& options = {});

/// A depth grid (metres along the optical axis, all > 0) and its grid mesh in the camera frame.
class HeightField {
 public:
  /// \throws InputError for an empty grid, a size that differs from the camera's, or a depth that is not > 0
  HeightField(const PinholeCamera& camera, ImageF depth);

  const PinholeCamera& camera() const { return camera_; }
  const ImageF& depth() const { return depth_; }
  /// Two triangles per cell, split along the (v, u)–(v+1, u+1) diagonal; vertex (v, u) has index v · width + u.
  mesh::TriangleMesh Mesh() const;

  /// The depth (camera z) of the surface mesh along the ray through camera-frame point `p`, or NaN when the ray
  /// leaves the grid (outside the image).
  double SurfaceDepthAt(const Eigen::Vector3d& p) const;
  /// Whether `p` lies strictly behind the surface (in the unknown, occupied space): inside the grid and deeper
  /// than the surface along its ray.
  bool IsBehind(const Eigen::Vector3d& p) const;
  /// Whether a box (full sizes `size`, pose `camera_from_box`) crosses the surface mesh. A min/max pyramid over the
  /// grid (the camera-frame bounds of 2 × 2, 4 × 4, … cell blocks) decides most blocks at once: a block whose
  /// bounds the box is separated from is clear, one whose bounds lie inside the box is crossed; only the blocks
  /// left over get the exact separating-axis test against their triangles. Same answer as
  /// BoxCrossesSurfaceExhaustive.
  bool BoxCrossesSurface(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const;
  /// The reference: the exact test against every triangle of the grid cells the box's image footprint covers.
  bool BoxCrossesSurfaceExhaustive(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const;
  /// Whether the box's centre or a corner lies behind the surface (what a crossing test alone misses).
  bool BoxBehindSurface(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const;
  /// The occupancy test (docs/concepts.md, "The online stage: the clear picks"): the box crosses the surface, or
  /// its centre or a corner lies behind it.
  bool BoxCollides(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const;

 private:
  struct Bounds {
    Eigen::Vector3d min, max;
  };
  struct CellRange {
    int u0, u1, v0, v1;  // inclusive; empty when u0 > u1
  };
  const Eigen::Vector3d& Vertex(int u, int v) const { return vertices_[static_cast<size_t>(v) * depth_.cols() + u]; }
  CellRange Footprint(const Eigen::Vector3d& half, const Eigen::Isometry3d& camera_from_box) const;
  bool CellCrossed(int u, int v, const Eigen::Isometry3d& box_from_camera, const Eigen::Vector3d& half) const;
  bool BlockCrossed(int level, int i, int j, const CellRange& footprint, const Eigen::Isometry3d& camera_from_box,
                    const Eigen::Isometry3d& box_from_camera, const Eigen::Vector3d& half) const;
  void BuildPyramid();

  PinholeCamera camera_;
  ImageF depth_;
  std::vector<Eigen::Vector3d> vertices_;  // camera frame, row-major like the grid
  /// pyramid_[l] holds the bounds of blocks of (2 << l) × (2 << l) cells, row-major; the last level is one block.
  std::vector<std::vector<Bounds>> pyramid_;
  std::vector<int> pyramid_cols_;  // blocks per row at each level
};

}  // namespace bestpick::perception
