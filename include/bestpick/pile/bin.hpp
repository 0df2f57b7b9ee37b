#pragma once
/// \file
/// The bin the parts lie in: a floor and four walls (boxes).

#include <string>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::pile {

/// Bin frame: origin at the centre of the inner floor surface, z up, inner walls at x = ±inner_x/2, y = ±inner_y/2.
/// The floor slab spans the outer footprint, from z = −floor_thickness to 0; the walls rise from 0 to wall_height.
/// The defaults hold 25 demo con-rods loosely.
struct Bin {
  double inner_x = 0.40;
  double inner_y = 0.30;
  double wall_height = 0.12;
  double wall_thickness = 0.01;
  double floor_thickness = 0.01;
  Eigen::Isometry3d world_from_bin = Eigen::Isometry3d::Identity();

  /// \throws InputError naming `what` unless every size is positive and finite and the pose is finite
  void Validate(const std::string& what = "bin") const;
  /// The five boxes as one closed (multi-shell) triangle mesh in the bin frame.
  mesh::TriangleMesh Mesh() const;
  /// Centre and half-size of box i (0 = floor, 1..4 = walls −x, +x, −y, +y), bin frame.
  static constexpr int kNumBoxes = 5;
  void Box(int i, Eigen::Vector3d& center, Eigen::Vector3d& half_size) const;
  /// Whether a bin-frame point lies inside the inner volume (above the floor, within the walls, below their top),
  /// with `tolerance` metres of slack.
  bool InnerContains(const Eigen::Vector3d& point_bin, double tolerance = 0.0) const;
};

}  // namespace bestpick::pile
