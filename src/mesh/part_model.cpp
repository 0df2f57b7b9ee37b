#include "bestpick/mesh/part_model.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/content_hash.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "mesh/solid_collider_internal.hpp"

namespace bestpick::mesh {

struct PartModel::Impl {
  TriangleMesh mesh;
  std::string hash;
  PreparedSolid prepared;
  TriangleBvh surface_bvh;
  TriangleBvh solid_bvh;
  SolidCollider collider;  // of the solid, on solid_bvh
  Eigen::Vector3d center_of_mass;
  double rho;

  Impl(const TriangleMesh& m, const SolidPreparationOptions& options)
      : mesh(m),
        hash(ComputeContentHash(mesh)),
        prepared(PrepareSolid(mesh, options)),
        surface_bvh(prepared.surface),
        solid_bvh(prepared.solid),
        collider(prepared.solid, solid_bvh),
        center_of_mass(ComputeMassProperties(prepared.solid).center_of_mass),
        rho(MaxRadius(prepared.surface, center_of_mass)) {}
};

PartModel::PartModel(const TriangleMesh& mesh, const SolidPreparationOptions& preparation) {
  if (mesh.empty()) throw InputError("part model: the part mesh has no triangles");
  impl_ = std::make_shared<const Impl>(mesh, preparation);
}

const TriangleMesh& PartModel::mesh() const { return impl_->mesh; }
const std::string& PartModel::content_hash() const { return impl_->hash; }
const PreparedSolid& PartModel::prepared() const { return impl_->prepared; }
const TriangleBvh& PartModel::surface_bvh() const { return impl_->surface_bvh; }
const TriangleBvh& PartModel::solid_bvh() const { return impl_->solid_bvh; }
const Eigen::Vector3d& PartModel::center_of_mass() const { return impl_->center_of_mass; }
double PartModel::rho() const { return impl_->rho; }

bool PartModel::BoxCollides(const Eigen::Vector3d& size, const Eigen::Isometry3d& part_from_box) const {
  const fcl::Boxd box(size);
  return impl_->collider.Collides(box, size, part_from_box);
}

}  // namespace bestpick::mesh
