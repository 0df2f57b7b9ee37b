// The render scene (instances of BVH'd meshes), the ground-truth depth / instance render and visible fractions.
// The sensor models (stereo pair, depth sensor) are in sensor_models.cpp.
#include "bestpick/synth/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"

namespace bestpick::synth {

using namespace perception;

int RenderScene::AddMesh(const mesh::TriangleMesh& mesh) {
  BESTPICK_CHECK_ARG(!mesh.empty(), "mesh: expected a mesh with triangles, got an empty mesh");
  meshes_.push_back(std::make_shared<const mesh::TriangleBvh>(mesh));
  return num_meshes() - 1;
}

void RenderScene::AddInstance(int mesh, const Eigen::Isometry3d& world_from_mesh, int id) {
  BESTPICK_CHECK_ARG(mesh >= 0 && mesh < num_meshes(),
                     "mesh index " + std::to_string(mesh) + " out of range [0, " + std::to_string(num_meshes()) + ")");
  BESTPICK_CHECK_ARG(id >= 0 || id == kBinId, "id: expected a part index >= 0 or " + std::to_string(kBinId) +
                                                  " (the bin), got " + std::to_string(id));
  // Checks finiteness and orthonormality alike.
  const Eigen::Isometry3d pose = PoseFromMatrix(world_from_mesh.matrix(), "world_from_mesh");
  Instance instance{mesh, id, pose, pose.inverse(), {}};
  const Eigen::AlignedBox3d& local = meshes_[mesh]->bounds();
  for (int c = 0; c < 8; ++c) {
    instance.world_box.extend(pose * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  }
  instances_.push_back(instance);
}

RenderScene RenderScene::FromParts(const mesh::TriangleMesh& part,
                                   const std::vector<Eigen::Isometry3d>& world_from_parts, const Bin* bin) {
  RenderScene scene;
  if (!world_from_parts.empty()) {
    const int m = scene.AddMesh(part);
    for (std::size_t i = 0; i < world_from_parts.size(); ++i) {
      scene.AddInstance(m, world_from_parts[i], static_cast<int>(i));
    }
  }
  if (bin != nullptr) {
    bin->Validate("bin");
    scene.AddInstance(scene.AddMesh(bin->Mesh()), bin->world_from_bin, kBinId);
  }
  return scene;
}

RenderScene RenderScene::OnlyId(int id) const {
  RenderScene scene;
  scene.meshes_ = meshes_;
  for (const Instance& instance : instances_) {
    if (instance.id == id) scene.instances_.push_back(instance);
  }
  return scene;
}

bool RenderScene::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                          SceneHit& hit) const {
  const Eigen::Vector3d inv_dir = direction.cwiseInverse();
  double best = t_max;
  int best_instance = -1;
  mesh::RayHit mesh_hit;
  for (int i = 0; i < num_instances(); ++i) {
    const Instance& instance = instances_[i];
    // Slab test of the world box: a miss, or an entry behind the best hit, skips the instance.
    double t0 = 0, t1 = best;
    for (int k = 0; k < 3; ++k) {
      double a = (instance.world_box.min()[k] - origin[k]) * inv_dir[k];
      double b = (instance.world_box.max()[k] - origin[k]) * inv_dir[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 > t1) continue;
    // An isometry keeps the ray parameter: t in the mesh frame is t in the world.
    const Eigen::Vector3d o = instance.mesh_from_world * origin;
    const Eigen::Vector3d d = instance.mesh_from_world.linear() * direction;
    if (meshes_[instance.mesh]->Raycast(o, d, best, mesh_hit)) {
      best = mesh_hit.t;
      best_instance = i;
      hit.triangle = mesh_hit.triangle;
    }
  }
  if (best_instance < 0) return false;
  const Instance& instance = instances_[best_instance];
  const mesh::TriangleBvh& bvh = *meshes_[instance.mesh];
  const int t = hit.triangle;
  const Eigen::Vector3d n = (bvh.corner(t, 1) - bvh.corner(t, 0)).cross(bvh.corner(t, 2) - bvh.corner(t, 0));
  hit.t = best;
  hit.point = origin + best * direction;
  hit.normal = instance.world_from_mesh.linear() * n.normalized();
  hit.id = instance.id;
  hit.instance = best_instance;
  return true;
}

namespace {

void CheckView(const PinholeCamera& camera, const Eigen::Isometry3d& world_from_camera) {
  camera.Validate("camera");
  PoseFromMatrix(world_from_camera.matrix(), "world_from_camera");
}

// The ground-truth render without the "sees nothing" check (VisibleFractions renders single parts that may be out
// of view). Direction = R · (x, y, 1) has camera-frame z = 1, so the ray parameter is the z-depth.
DepthView CastDepth(const RenderScene& scene, const PinholeCamera& camera, const Eigen::Isometry3d& world_from_camera) {
  DepthView view{ImageF::Zero(camera.height, camera.width), ImageI::Constant(camera.height, camera.width, kNothingId)};
  const Eigen::Matrix3d R = world_from_camera.linear();
  const Eigen::Vector3d origin = world_from_camera.translation();
  const double inf = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < camera.height; ++v) {
    SceneHit hit;
    for (int u = 0; u < camera.width; ++u) {
      if (scene.Raycast(origin, R * camera.PixelRay(u, v), inf, hit)) {
        view.depth(v, u) = static_cast<float>(hit.t);
        view.instance(v, u) = hit.id;
      }
    }
  }
  return view;
}

}  // namespace

DepthView RenderDepth(const RenderScene& scene, const PinholeCamera& camera,
                      const Eigen::Isometry3d& world_from_camera) {
  CheckView(camera, world_from_camera);
  DepthView view = CastDepth(scene, camera, world_from_camera);
  if (!(view.depth.array() > 0).any()) {
    throw InputError("the camera sees nothing (no pixel's ray meets the scene's " +
                     std::to_string(scene.num_instances()) + " instances): check world_from_camera");
  }
  return view;
}

std::vector<double> VisibleFractions(const RenderScene& scene, const PinholeCamera& camera,
                                     const Eigen::Isometry3d& world_from_camera, const std::vector<int>& ids) {
  const DepthView full = RenderDepth(scene, camera, world_from_camera);
  std::vector<double> fractions;
  fractions.reserve(ids.size());
  for (int id : ids) {
    BESTPICK_CHECK_ARG(id >= 0 || id == kBinId, "ids: expected part indices >= 0 or " + std::to_string(kBinId) +
                                                    " (the bin), got " + std::to_string(id));
    const long seen = (full.instance.array() == id).count();
    const long alone = (CastDepth(scene.OnlyId(id), camera, world_from_camera).instance.array() == id).count();
    // seen <= alone: the same ray meets the same triangles with the other instances removed.
    fractions.push_back(alone > 0 ? static_cast<double>(seen) / static_cast<double>(alone) : 0.0);
  }
  return fractions;
}

}  // namespace bestpick::synth
