#include "bestpick/mesh/part_model.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/mesh/content_hash.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "mesh/solid_collider_internal.hpp"

namespace bestpick::mesh {

struct PartModel::Impl {
  TriangleMesh mesh;
  std::string hash;
  PreparedSolid prepared;
  std::shared_ptr<const TriangleBvh> surface_bvh;
  std::shared_ptr<const TriangleBvh> solid_bvh;   // surface_bvh itself when the solid is the surface
  std::unique_ptr<const SolidCollider> collider;  // of the solid, on solid_bvh
  Eigen::Vector3d center_of_mass;
  double rho;

  Impl(const TriangleMesh& m, const SolidPreparationOptions& options)
      : mesh(m), hash(ComputeContentHash(mesh)), prepared(PrepareSolid(mesh, options)) {
    // Each tree takes a second or more on a million triangles.
    ProgressReporter progress("building the part model", 3);
    surface_bvh = RunWhileReporting(progress, [&] { return std::make_shared<const TriangleBvh>(prepared.surface); });
    progress.Advance();
    // The surface is the solid unless holes were closed in the solid only or it was wrapped: one tree serves both.
    const TriangleMesh& a = prepared.surface;
    const TriangleMesh& b = prepared.solid;
    const bool same = a.num_vertices() == b.num_vertices() && a.num_faces() == b.num_faces() &&
                      a.vertices() == b.vertices() && a.faces() == b.faces();
    solid_bvh = same ? surface_bvh
                     : RunWhileReporting(progress, [&] { return std::make_shared<const TriangleBvh>(prepared.solid); });
    progress.Advance();
    collider =
        RunWhileReporting(progress, [&] { return std::make_unique<const SolidCollider>(prepared.solid, *solid_bvh); });
    progress.Advance();
    center_of_mass = ComputeMassProperties(prepared.solid).center_of_mass;
    rho = MaxRadius(prepared.surface, center_of_mass);
  }
};

PartModel::PartModel(const TriangleMesh& mesh, const SolidPreparationOptions& preparation) {
  if (mesh.empty()) throw InputError("part model: the part mesh has no triangles");
  impl_ = std::make_shared<const Impl>(mesh, preparation);
}

const TriangleMesh& PartModel::mesh() const { return impl_->mesh; }
const std::string& PartModel::content_hash() const { return impl_->hash; }
const PreparedSolid& PartModel::prepared() const { return impl_->prepared; }
const TriangleBvh& PartModel::surface_bvh() const { return *impl_->surface_bvh; }
const TriangleBvh& PartModel::solid_bvh() const { return *impl_->solid_bvh; }
const Eigen::Vector3d& PartModel::center_of_mass() const { return impl_->center_of_mass; }
double PartModel::rho() const { return impl_->rho; }

bool PartModel::BoxCollides(const Eigen::Vector3d& size, const Eigen::Isometry3d& part_from_box) const {
  const fcl::Boxd box(size);
  return impl_->collider->Collides(box, size, part_from_box);
}

}  // namespace bestpick::mesh
