#pragma once
// A closed mesh treated as a solid for box queries (private: FCL stays inside src/). A box collides with the solid
// when it crosses its surface (FCL box vs OBBRSS tree), lies inside it, or encloses it; a surface test alone misses
// the last two.

#include <memory>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

class SolidCollider {
 public:
  /// `bvh` is the mesh's triangle tree, kept by reference: it must outlive the collider. Thread-safe queries.
  SolidCollider(const TriangleMesh& mesh, const TriangleBvh& bvh);

  /// Whether `box` (full sizes `size`) at X_MB, the box's pose in the mesh frame, touches or encloses the solid,
  /// or lies inside it.
  bool Collides(const fcl::Boxd& box, const Eigen::Vector3d& size, const Eigen::Isometry3d& X_MB) const;

  const Eigen::AlignedBox3d& bounds() const { return bounds_; }

 private:
  const TriangleBvh& bvh_;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model_;
  Eigen::Vector3d some_point_;  // a vertex: inside a box iff the whole solid is, when no surface crosses the box
  Eigen::AlignedBox3d bounds_;
};

/// An FCL OBBRSS tree of a triangle mesh.
std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> MakeFclModel(const TriangleMesh& mesh);

}  // namespace bestpick::mesh
