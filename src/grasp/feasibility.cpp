#include "bestpick/grasp/feasibility.hpp"

#include <optional>
#include <vector>

#include "mesh/solid_collider_internal.hpp"

namespace bestpick::grasp {

struct FeasibilityChecker::Impl {
  std::optional<mesh::SolidCollider> own;  // a tree of its own, or
  std::optional<mesh::PartModel> model;    // the part model's
  std::vector<gripper::Box> bodies;
  std::vector<fcl::Boxd> boxes;

  bool Collides(std::size_t body, const Eigen::Isometry3d& X_PB) const {
    return own ? own->Collides(boxes[body], bodies[body].size, X_PB) : model->BoxCollides(bodies[body].size, X_PB);
  }
};

FeasibilityChecker::FeasibilityChecker(const mesh::TriangleMesh& part, const mesh::TriangleBvh& bvh,
                                       const gripper::Gripper& gripper, const gripper::Clearance& clearance)
    : impl_(std::make_unique<Impl>()) {
  impl_->own.emplace(part, bvh);
  impl_->bodies = gripper.Bodies(clearance);
  for (const auto& b : impl_->bodies) impl_->boxes.emplace_back(b.size);
}

FeasibilityChecker::FeasibilityChecker(const mesh::PartModel& part, const gripper::Gripper& gripper,
                                       const gripper::Clearance& clearance)
    : impl_(std::make_unique<Impl>()) {
  impl_->model.emplace(part);
  impl_->bodies = gripper.Bodies(clearance);
}

FeasibilityChecker::~FeasibilityChecker() = default;

bool FeasibilityChecker::IsFeasible(const Eigen::Isometry3d& X_PG) const {
  for (size_t i = 0; i < impl_->bodies.size(); ++i) {
    if (impl_->Collides(i, X_PG * impl_->bodies[i].X_GB)) return false;
  }
  return true;
}

}  // namespace bestpick::grasp
