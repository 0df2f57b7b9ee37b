#include "bestpick/grasp/feasibility.hpp"

#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

namespace bestpick::grasp {

struct FeasibilityChecker::Impl {
  const mesh::TriangleBvh& bvh;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> part;
  std::vector<gripper::Box> bodies;
  std::vector<std::shared_ptr<fcl::Boxd>> boxes;
  Eigen::Vector3d some_part_point;  // a vertex of the part: inside a body iff the whole part is (no crossing)
  Eigen::AlignedBox3d part_box;

  explicit Impl(const mesh::TriangleBvh& tree) : bvh(tree) {}
};

FeasibilityChecker::FeasibilityChecker(const mesh::TriangleMesh& part, const mesh::TriangleBvh& bvh,
                                       const gripper::Gripper& gripper, const gripper::Clearance& clearance)
    : impl_(std::make_unique<Impl>(bvh)) {
  std::vector<fcl::Vector3d> points(part.num_vertices());
  for (int i = 0; i < part.num_vertices(); ++i) points[i] = part.vertices().row(i).transpose();
  std::vector<fcl::Triangle> triangles(part.num_faces());
  for (int f = 0; f < part.num_faces(); ++f)
    triangles[f] = fcl::Triangle(part.faces()(f, 0), part.faces()(f, 1), part.faces()(f, 2));
  impl_->part = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  impl_->part->beginModel(part.num_faces(), part.num_vertices());
  impl_->part->addSubModel(points, triangles);
  impl_->part->endModel();
  impl_->bodies = gripper.Bodies(clearance);
  for (const auto& b : impl_->bodies) impl_->boxes.push_back(std::make_shared<fcl::Boxd>(b.size));
  impl_->some_part_point = part.corner(0, 0);
  impl_->part_box = part.bounds();
}

FeasibilityChecker::~FeasibilityChecker() = default;

bool FeasibilityChecker::IsFeasible(const Eigen::Isometry3d& X_PG) const {
  const Impl& impl = *impl_;
  fcl::CollisionRequestd request;  // first contact is enough
  for (size_t i = 0; i < impl.bodies.size(); ++i) {
    const Eigen::Isometry3d X_PB = X_PG * impl.bodies[i].X_GB;
    const Eigen::Vector3d half = impl.bodies[i].size / 2;
    // Cheap reject: the body's bounding box misses the part's.
    const Eigen::Vector3d reach = X_PB.linear().cwiseAbs() * half;
    const Eigen::AlignedBox3d body_box(X_PB.translation() - reach, X_PB.translation() + reach);
    if (!body_box.intersects(impl.part_box)) continue;

    fcl::CollisionResultd result;
    fcl::collide(impl.boxes[i].get(), fcl::Transform3d(X_PB.matrix()), impl.part.get(), fcl::Transform3d::Identity(),
                 request, result);
    if (result.isCollision()) return false;
    // No crossing: the body is wholly inside the part, the part wholly inside the body, or they are apart.
    if (impl.bvh.Contains(X_PB.translation())) return false;
    const Eigen::Vector3d local = X_PB.inverse() * impl.some_part_point;
    if ((local.cwiseAbs().array() <= half.array()).all()) return false;
  }
  return true;
}

}  // namespace bestpick::grasp
