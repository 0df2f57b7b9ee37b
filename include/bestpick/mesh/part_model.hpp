#pragma once
/// \file
/// A part as both stages use it, computed once: the mesh as given and its content hash, the solid made of it
/// (PrepareSolid()), the triangle trees of both, the centre of mass and the torque radius ρ. Grasp generation rates
/// grasps on it; every cycle's pile model places instances of it.

#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "bestpick/mesh/solid_preparation.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// Cheap to copy (the data are shared); every query is const and thread-safe.
class PartModel {
 public:
  /// Prepares the solid (logging a warning with what it did when the mesh was not solid already).
  /// \throws InputError for an empty mesh, or one that cannot be made a solid
  explicit PartModel(const TriangleMesh& mesh, const SolidPreparationOptions& preparation = {});

  /// The mesh as given; content_hash() is its ComputeContentHash() (every cycle compares it with the grasp set's).
  const TriangleMesh& mesh() const;
  const std::string& content_hash() const;

  /// The surface for cross-sections and contacts, and the solid for feasibility, containment and the centre of
  /// mass (both the given mesh when it is solid), with what was done to get them.
  const PreparedSolid& prepared() const;
  const TriangleMesh& surface() const { return prepared().surface; }
  const TriangleMesh& solid() const { return prepared().solid; }
  /// Whether the mesh was a solid as given (nothing repaired, filled, united or wrapped).
  bool is_closed() const { return prepared().source == SolidSource::kAsGiven; }
  const TriangleBvh& surface_bvh() const;
  const TriangleBvh& solid_bvh() const;

  /// The solid's centre of mass (uniform density), part frame.
  const Eigen::Vector3d& center_of_mass() const;
  /// ρ: the largest distance of the surface from the centre of mass (the torque scale of the wrench space).
  double rho() const;

  /// Whether a box (full sizes `size`) at `part_from_box` crosses the solid's surface, lies inside it or encloses
  /// it.
  bool BoxCollides(const Eigen::Vector3d& size, const Eigen::Isometry3d& part_from_box) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace bestpick::mesh
