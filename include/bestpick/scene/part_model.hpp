#pragma once
/// \file
/// A part's collision model: built once per part and shared by every cycle's pile model (its instances are
/// transforms of it).

#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::scene {

/// The closed part mesh as a solid. Cheap to copy (the trees are shared); queries are const and thread-safe.
class PartModel {
 public:
  /// \throws InputError for an empty mesh
  explicit PartModel(const mesh::TriangleMesh& mesh);

  const mesh::TriangleMesh& mesh() const;
  /// mesh::ComputeContentHash() of the mesh, computed once (every cycle compares it with the grasp set's).
  const std::string& content_hash() const;
  /// Whether a box (full sizes `size`) at `part_from_box` crosses the part's surface, lies inside it or encloses it.
  bool BoxCollides(const Eigen::Vector3d& size, const Eigen::Isometry3d& part_from_box) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace bestpick::scene
