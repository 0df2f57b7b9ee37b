#pragma once
/// \file
/// Feasibility of a grasp (docs/concepts.md, "The offline stage: the grasp set"): the fully opened gripper must
/// not collide with the part.

#include <memory>

#include <Eigen/Geometry>

#include "bestpick/gripper/gripper.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::grasp {

/// Collision of the open gripper's boxes with one part: FCL box-vs-BVH for surface crossings, plus containment
/// (a body inside the closed part, or the part inside a body), which a surface test alone misses. The part's BVHs
/// are built once; IsFeasible() is const and thread-safe.
class FeasibilityChecker {
 public:
  /// \param part a closed mesh (containment needs one), part frame
  /// \param bvh the part's triangle BVH (kept by reference: it must outlive the checker)
  FeasibilityChecker(const mesh::TriangleMesh& part, const mesh::TriangleBvh& bvh, const gripper::Gripper& gripper,
                     const gripper::Clearance& clearance = {});
  /// On a part model's solid, with the collision tree the model has built (none is built again).
  FeasibilityChecker(const mesh::PartModel& part, const gripper::Gripper& gripper,
                     const gripper::Clearance& clearance = {});
  ~FeasibilityChecker();
  FeasibilityChecker(const FeasibilityChecker&) = delete;
  FeasibilityChecker& operator=(const FeasibilityChecker&) = delete;

  /// True when no body of the open gripper at X_PG (gripper pose in the part frame) touches or encloses the part.
  bool IsFeasible(const Eigen::Isometry3d& X_PG) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bestpick::grasp
