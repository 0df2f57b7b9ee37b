#include "mesh/solid_collider_internal.hpp"

#include <vector>

#include <fcl/narrowphase/collision.h>

namespace bestpick::mesh {

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> MakeFclModel(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> points(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i) points[i] = mesh.vertices().row(i).transpose();
  std::vector<fcl::Triangle> triangles(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    triangles[f] = fcl::Triangle(mesh.faces()(f, 0), mesh.faces()(f, 1), mesh.faces()(f, 2));
  }
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(mesh.num_faces(), mesh.num_vertices());
  model->addSubModel(points, triangles);
  model->endModel();
  return model;
}

SolidCollider::SolidCollider(const TriangleMesh& mesh, const TriangleBvh& bvh)
    : bvh_(bvh), model_(MakeFclModel(mesh)), some_point_(mesh.corner(0, 0)), bounds_(mesh.bounds()) {}

bool SolidCollider::Collides(const fcl::Boxd& box, const Eigen::Vector3d& size, const Eigen::Isometry3d& X_MB) const {
  const Eigen::Vector3d half = 0.5 * size;
  // Cheap reject: the box's bounding box misses the solid's.
  const Eigen::Vector3d reach = X_MB.linear().cwiseAbs() * half;
  if (!Eigen::AlignedBox3d(X_MB.translation() - reach, X_MB.translation() + reach).intersects(bounds_)) return false;
  fcl::CollisionRequestd request;  // the first contact is enough
  fcl::CollisionResultd result;
  fcl::collide(&box, fcl::Transform3d(X_MB.matrix()), model_.get(), fcl::Transform3d::Identity(), request, result);
  if (result.isCollision()) return true;
  // No crossing: the box is wholly inside the solid, the solid wholly inside the box, or they are apart.
  if (bvh_.Contains(X_MB.translation())) return true;
  const Eigen::Vector3d local = X_MB.inverse() * some_point_;
  return (local.cwiseAbs().array() <= half.array()).all();
}

}  // namespace bestpick::mesh
