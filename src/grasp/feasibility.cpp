#include "bestpick/grasp/feasibility.hpp"

#include <vector>

#include "mesh/solid_collider_internal.hpp"

namespace bestpick::grasp {

struct FeasibilityChecker::Impl {
  mesh::SolidCollider part;
  std::vector<gripper::Box> bodies;
  std::vector<fcl::Boxd> boxes;

  Impl(const mesh::TriangleMesh& mesh, const mesh::TriangleBvh& bvh) : part(mesh, bvh) {}
};

FeasibilityChecker::FeasibilityChecker(const mesh::TriangleMesh& part, const mesh::TriangleBvh& bvh,
                                       const gripper::Gripper& gripper, const gripper::Clearance& clearance)
    : impl_(std::make_unique<Impl>(part, bvh)) {
  impl_->bodies = gripper.Bodies(clearance);
  for (const auto& b : impl_->bodies) impl_->boxes.emplace_back(b.size);
}

FeasibilityChecker::~FeasibilityChecker() = default;

bool FeasibilityChecker::IsFeasible(const Eigen::Isometry3d& X_PG) const {
  for (size_t i = 0; i < impl_->bodies.size(); ++i) {
    if (impl_->part.Collides(impl_->boxes[i], impl_->bodies[i].size, X_PG * impl_->bodies[i].X_GB)) return false;
  }
  return true;
}

}  // namespace bestpick::grasp
