#include "bestpick/scene/part_model.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/content_hash.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "mesh/solid_collider.hpp"

namespace bestpick::scene {

struct PartModel::Impl {
  mesh::TriangleMesh mesh;
  mesh::TriangleBvh bvh;
  mesh::SolidCollider solid;
  std::string hash;

  explicit Impl(const mesh::TriangleMesh& m)
      : mesh(m), bvh(mesh), solid(mesh, bvh), hash(mesh::ComputeContentHash(mesh)) {}
};

PartModel::PartModel(const mesh::TriangleMesh& mesh) {
  if (mesh.empty()) throw InputError("part model: the part mesh has no triangles");
  impl_ = std::make_shared<const Impl>(mesh);
}

const mesh::TriangleMesh& PartModel::mesh() const { return impl_->mesh; }
const std::string& PartModel::content_hash() const { return impl_->hash; }

bool PartModel::BoxCollides(const Eigen::Vector3d& size, const Eigen::Isometry3d& part_from_box) const {
  const fcl::Boxd box(size);
  return impl_->solid.Collides(box, size, part_from_box);
}

}  // namespace bestpick::scene
