#include "bestpick/pile/pile_model.hpp"

#include <cmath>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/perception/disparity.hpp"
#include "mesh/solid_collider_internal.hpp"
#include "pile/instance_spheres_internal.hpp"

namespace bestpick::pile {

// The pile model is made of perception's maps and surfaces.
using namespace perception;
namespace {

mesh::TriangleMesh Concatenate(const std::vector<mesh::TriangleMesh>& parts) {
  int vertices = 0, faces = 0;
  for (const auto& m : parts) {
    vertices += m.num_vertices();
    faces += m.num_faces();
  }
  mesh::Vertices v(vertices, 3);
  mesh::Faces f(faces, 3);
  int vo = 0, fo = 0;
  for (const auto& m : parts) {
    v.middleRows(vo, m.num_vertices()) = m.vertices();
    f.middleRows(fo, m.num_faces()) = m.faces().array() + vo;
    vo += m.num_vertices();
    fo += m.num_faces();
  }
  return mesh::TriangleMesh(std::move(v), std::move(f));
}

// The checks every entry point makes on its map, camera and options.
template <typename T>
void CheckInput(const Image<T>& map, const std::string& what, const StereoCamera& camera, const PileOptions& options) {
  options.Validate();
  camera.Validate("pile model camera");
  if (map.size() == 0) throw InputError("pile model: the " + what + " is empty");
  if (map.rows() != camera.intrinsics.height || map.cols() != camera.intrinsics.width) {
    throw InputError("pile model: the " + what + " is " + std::to_string(map.cols()) + " x " +
                     std::to_string(map.rows()) + ", the camera " + std::to_string(camera.intrinsics.width) + " x " +
                     std::to_string(camera.intrinsics.height) + ": expected the same size");
  }
}

// The automatic grid step (PileOptions::downsample = 0) of a map whose typical depth is `typical_depth`; 1 when the
// map has no valid pixel (the build then refuses it).
int GridStep(const StereoCamera& camera, double typical_depth, const PileOptions& options) {
  if (options.downsample > 0) return options.downsample;
  if (!(typical_depth > 0)) return 1;
  return DownsampleForCell(camera.intrinsics.fx, typical_depth, options.cell_size, camera.intrinsics.width,
                           camera.intrinsics.height);
}

// The surface of a map without a valid pixel: everything from 1 mm in front of the camera on is unknown.
constexpr float kUnmeasuredDepth = 0.001f;

}  // namespace

void PileOptions::Validate(const std::string& what) const {
  if (downsample < 0) {
    throw InputError(what + ".downsample: expected an integer >= 1, or 0 for the automatic step, got " +
                     std::to_string(downsample));
  }
  if (!(std::isfinite(cell_size) && cell_size > 0 && cell_size <= 1)) {
    throw InputError(what + ".cell_size: expected a length in (0, 1] m, got " + std::to_string(cell_size));
  }
  if (stereo_level < -1 || stereo_level > 4) {
    throw InputError(what + ".stereo_level: expected -1 (automatic), 0 (full resolution) .. 4, got " +
                     std::to_string(stereo_level));
  }
  if (!(std::isfinite(b_init_depth) && b_init_depth >= 0)) {
    throw InputError(what + ".b_init_depth: expected a depth in metres > 0, or 0 for the nearest valid depth");
  }
  outliers.Validate(what + ".outliers");
  smoothing.Validate(what + ".smoothing");
}

struct PileModel::Impl {
  std::optional<HeightField> surface;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> surface_fcl;  // only with SurfaceCollision::kFcl

  std::optional<PartModel> part;
  std::vector<Eigen::Isometry3d> camera_from_parts, parts_from_camera;
  internal::InstanceSpheres instance_spheres;

  std::optional<Bin> bin;
  std::vector<fcl::Boxd> bin_boxes;
  std::vector<Eigen::Isometry3d> camera_from_bin_boxes;
  Eigen::Isometry3d camera_from_bin = Eigen::Isometry3d::Identity();

  StageTimes times;
  double filled_fraction = 0;
  ImageF measured_depth;  // grid, metres, 0 = no measurement
  std::optional<std::vector<PartRender>> instance_renders;
  bool has_measurement = true;

  // The pipeline from a disparity-like map (fx · baseline / z) down-sampled by `factor` from the camera's size.
  void Build(ImageF small, Mask small_invalid, int factor, const StereoCamera& camera, const PileOptions& options,
             StageTimer& timer);
  void BuildFromDepthGrid(ImageF depth, int factor, const StereoCamera& camera, const PileOptions& options,
                          StageTimer& timer);
  void AddInstances(const std::vector<Eigen::Isometry3d>& poses, const PartModel* model,
                    const std::string& noun = "candidate");
  void AddBin(const std::optional<Bin>& bin, const Eigen::Isometry3d& world_from_camera, bool use);
};

void PileModel::Impl::Build(ImageF small, Mask small_invalid, int factor, const StereoCamera& camera,
                            const PileOptions& options, StageTimer& timer) {
  // Both culls run on the grid: the speckle size and range given per pixel of the map become those of a cell.
  OutlierOptions cull = options.outliers;
  cull.speckle_size = (options.outliers.speckle_size + factor * factor - 1) / (factor * factor);
  cull.speckle_range = options.outliers.speckle_range * factor;
  CullOutliers(small, small_invalid, cull);
  timer.Lap("cull");

  const double fb = camera.intrinsics.fx * camera.baseline;
  double nearest = 0;  // the largest valid disparity
  int holes = 0;
  for (Eigen::Index i = 0; i < small.size(); ++i) {
    if (small_invalid.data()[i]) {
      ++holes;
    } else {
      nearest = std::max<double>(nearest, small.data()[i]);
    }
  }
  if (holes == small.size() || !(nearest > 0)) {
    // Nothing measured (a blocked lens, a sensor that failed): everything in view is unknown and counts as
    // occupied, from 1 mm in front of the camera on, so no pick there is clear. A result, not an error.
    has_measurement = false;
    filled_fraction = 1;
    measured_depth = ImageF::Zero(small.rows(), small.cols());
    timer.Lap("fill");
    surface.emplace(DownsampledCamera(camera.intrinsics, factor),
                    ImageF::Constant(small.rows(), small.cols(), kUnmeasuredDepth));
    timer.Lap("surface");
    return;
  }
  filled_fraction = static_cast<double>(holes) / static_cast<double>(small.size());
  const double b_init = options.b_init_depth > 0 ? fb / options.b_init_depth : nearest;
  measured_depth.resize(small.rows(), small.cols());
  for (Eigen::Index i = 0; i < small.size(); ++i) {
    measured_depth.data()[i] = small_invalid.data()[i] ? 0.0f : static_cast<float>(fb / small.data()[i]);
  }
  const ImageF filled = FillInvalid(small, small_invalid, b_init, options.fill).filled;
  timer.Lap("fill");

  ImageF depth(filled.rows(), filled.cols());
  for (Eigen::Index i = 0; i < filled.size(); ++i) {
    depth.data()[i] = static_cast<float>(fb / std::max<double>(filled.data()[i], 1e-6));
  }
  surface.emplace(DownsampledCamera(camera.intrinsics, factor), SmoothDepth(depth, options.smoothing));
  timer.Lap("surface");
  if (options.surface_collision == PileOptions::SurfaceCollision::kFcl) {
    surface_fcl = mesh::MakeFclModel(surface->Mesh());
    timer.Lap("surface FCL tree");
  }
}

void PileModel::Impl::BuildFromDepthGrid(ImageF depth, int factor, const StereoCamera& camera,
                                         const PileOptions& options, StageTimer& timer) {
  // The same pipeline in disparity-like units fx · baseline / z: the fill interpolates inverse depth either way.
  const double fb = camera.intrinsics.fx * camera.baseline;
  Mask invalid(depth.rows(), depth.cols());
  for (Eigen::Index i = 0; i < depth.size(); ++i) {
    const float z = depth.data()[i];
    invalid.data()[i] = z > 0 ? 0 : 1;
    depth.data()[i] = z > 0 ? static_cast<float>(fb / z) : 0.0f;
  }
  Build(std::move(depth), std::move(invalid), factor, camera, options, timer);
}

void PileModel::Impl::AddInstances(const std::vector<Eigen::Isometry3d>& poses, const PartModel* model,
                                   const std::string& noun) {
  if (poses.empty()) return;
  if (model == nullptr) {
    throw InputError("pile model: " + std::to_string(poses.size()) + " candidates but no part mesh");
  }
  for (size_t i = 0; i < poses.size(); ++i) {
    if (!poses[i].matrix().allFinite()) {
      throw InputError("pile model: " + noun + " " + std::to_string(i) + " has a non-finite pose");
    }
  }
  part = *model;
  camera_from_parts = poses;
  for (const auto& pose : poses) parts_from_camera.push_back(pose.inverse());
  instance_spheres = internal::InstanceSpheres(part->mesh().bounds(), camera_from_parts);
}

void PileModel::Impl::AddBin(const std::optional<Bin>& b, const Eigen::Isometry3d& world_from_camera, bool use) {
  if (!b || !use) return;
  b->Validate();
  bin = b;
  camera_from_bin = world_from_camera.inverse() * b->world_from_bin;
  for (int i = 0; i < Bin::kNumBoxes; ++i) {
    Eigen::Vector3d center, half;
    b->Box(i, center, half);
    bin_boxes.emplace_back(2 * half);
    camera_from_bin_boxes.push_back(camera_from_bin * Eigen::Translation3d(center));
  }
}

PileModel::PileModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PileModel::PileModel(PileModel&&) noexcept = default;
PileModel& PileModel::operator=(PileModel&&) noexcept = default;
PileModel::~PileModel() = default;

PileModel PileModel::FromDisparity(const ImageF& disparity, const StereoCamera& camera, double min_disparity,
                                   const std::vector<Eigen::Isometry3d>& camera_from_parts, const PartModel* part,
                                   const std::optional<Bin>& bin, const PileOptions& options) {
  CheckInput(disparity, "disparity map", camera, options);
  auto impl = std::make_unique<Impl>();
  StageTimer timer(impl->times);
  const Mask invalid = InvalidDisparity(disparity, static_cast<int>(std::ceil(min_disparity)));
  const double fb = camera.intrinsics.fx * camera.baseline;
  const double typical_disparity = TypicalValue(disparity, invalid);
  const int factor = GridStep(camera, typical_disparity > 0 ? fb / typical_disparity : 0.0, options);
  ImageF small;
  Mask small_invalid;
  DownsampleMap(disparity, invalid, factor, small, small_invalid);
  timer.Lap("down-sample");
  impl->Build(std::move(small), std::move(small_invalid), factor, camera, options, timer);
  impl->AddInstances(camera_from_parts, part);
  impl->AddBin(bin, camera.world_from_left, options.use_bin);
  return PileModel(std::move(impl));
}

PileModel PileModel::FromDepth(const ImageF& depth, const StereoCamera& camera,
                               const std::vector<Eigen::Isometry3d>& camera_from_parts, const PartModel* part,
                               const std::optional<Bin>& bin, const PileOptions& options) {
  CheckInput(depth, "depth map", camera, options);
  auto impl = std::make_unique<Impl>();
  StageTimer timer(impl->times);
  const int factor = GridStep(camera, options.downsample > 0 ? 0.0 : TypicalDepth(depth), options);
  ImageF small = DownsampleDepth(depth, factor);
  timer.Lap("down-sample");
  impl->BuildFromDepthGrid(std::move(small), factor, camera, options, timer);
  impl->AddInstances(camera_from_parts, part);
  impl->AddBin(bin, camera.world_from_left, options.use_bin);
  return PileModel(std::move(impl));
}

PileModel PileModel::FromDepthCounts(const ImageU16& counts, double metres_per_count, const StereoCamera& camera,
                                     const std::vector<Eigen::Isometry3d>& camera_from_parts, const PartModel* part,
                                     const std::optional<Bin>& bin, const PileOptions& options) {
  if (!(std::isfinite(metres_per_count) && metres_per_count > 0)) {
    throw InputError("pile model: expected a depth scale (metres per count) > 0, got " +
                     std::to_string(metres_per_count));
  }
  CheckInput(counts, "depth map", camera, options);
  auto impl = std::make_unique<Impl>();
  StageTimer timer(impl->times);
  const int factor = GridStep(camera, options.downsample > 0 ? 0.0 : TypicalDepth(counts, metres_per_count), options);
  ImageF small = DownsampleDepth(counts, metres_per_count, factor);
  timer.Lap("down-sample");
  impl->BuildFromDepthGrid(std::move(small), factor, camera, options, timer);
  impl->AddInstances(camera_from_parts, part);
  impl->AddBin(bin, camera.world_from_left, options.use_bin);
  return PileModel(std::move(impl));
}

PileModel PileModel::FromParts(const PartModel& part, const std::vector<Eigen::Isometry3d>& frame_from_parts,
                               const std::optional<Bin>& bin) {
  auto impl = std::make_unique<Impl>();
  // No surface: only the parts (every one of them, not just the candidates) and the bin occupy space. The frame
  // plays the camera's role, so the bin's world_from_bin is taken in it (world_from_camera = identity).
  impl->AddInstances(frame_from_parts, &part, "part");
  impl->part = part;  // also for an empty pile: the part a grasp set is checked against
  impl->AddBin(bin, Eigen::Isometry3d::Identity(), true);
  return PileModel(std::move(impl));
}

void PileModel::PrependStageTimes(const StageTimes& earlier) {
  impl_->times.insert(impl_->times.begin(), earlier.begin(), earlier.end());
}

bool PileModel::has_surface() const { return impl_->surface.has_value(); }
const HeightField& PileModel::surface() const {
  if (!impl_->surface) throw Error("PileModel::surface: this pile model has no surface (made by FromParts)");
  return *impl_->surface;
}
const PartModel* PileModel::part() const { return impl_->part ? &*impl_->part : nullptr; }
int PileModel::num_instances() const { return static_cast<int>(impl_->camera_from_parts.size()); }
const std::vector<Eigen::Isometry3d>& PileModel::camera_from_parts() const { return impl_->camera_from_parts; }
bool PileModel::has_bin() const { return impl_->bin.has_value(); }
const StageTimes& PileModel::stage_times() const { return impl_->times; }
double PileModel::filled_fraction() const { return impl_->filled_fraction; }
bool PileModel::has_measurement() const { return impl_->has_measurement; }
const std::vector<PartRender>* PileModel::instance_renders() const {
  return impl_->instance_renders ? &*impl_->instance_renders : nullptr;
}

void PileModel::AttachInstanceRenders(std::vector<PartRender> renders) {
  if (!impl_->surface) throw Error("pile model: instance renders need a surface (its grid)");
  if (renders.size() != impl_->camera_from_parts.size()) {
    throw Error("pile model: " + std::to_string(renders.size()) + " instance renders for " +
                std::to_string(impl_->camera_from_parts.size()) + " instances");
  }
  const perception::PinholeCamera& grid = impl_->surface->camera();
  for (size_t i = 0; i < renders.size(); ++i) {
    const perception::PinholeCamera& c = renders[i].camera;
    const bool same_grid = c.width == grid.width && c.height == grid.height && c.fx == grid.fx && c.fy == grid.fy &&
                           c.cx == grid.cx && c.cy == grid.cy;
    if (!same_grid || renders[i].camera_from_part.matrix() != impl_->camera_from_parts[i].matrix()) {
      throw Error("pile model: instance render " + std::to_string(i) + " is not the instance on the surface's grid");
    }
  }
  impl_->instance_renders = std::move(renders);
}

const ImageF& PileModel::measured_depth() const {
  if (!impl_->surface) throw Error("pile model: a model of known parts has no measured depth");
  return impl_->measured_depth;
}

mesh::TriangleMesh PileModel::Mesh() const {
  std::vector<mesh::TriangleMesh> pieces;
  if (impl_->surface) pieces.push_back(impl_->surface->Mesh());
  for (const auto& pose : impl_->camera_from_parts) pieces.push_back(impl_->part->mesh().Transformed(pose));
  if (impl_->bin) {
    pieces.push_back(impl_->bin->Mesh().Transformed(impl_->camera_from_bin));
  }
  return Concatenate(pieces);
}

bool PileModel::Collides(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const {
  return static_cast<bool>(FirstHit(size, camera_from_box));
}

Obstacle PileModel::FirstHit(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const {
  if (!camera_from_box.matrix().allFinite()) throw InputError("box pose: expected finite values");
  if (!(size.allFinite() && (size.array() > 0).all())) {
    throw InputError("box size: expected three finite lengths > 0");
  }
  const Impl& impl = *impl_;
  constexpr Obstacle kSurface{Obstacle::Kind::kSurface, -1};
  if (!impl.surface) {
    // FromParts(): no surface, only the instances and the bin below.
  } else if (impl.surface_fcl) {
    if (impl.surface->BoxBehindSurface(size, camera_from_box)) return kSurface;
    const fcl::Boxd box(size);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&box, fcl::Transform3d(camera_from_box.matrix()), impl.surface_fcl.get(), fcl::Transform3d::Identity(),
                 request, result);
    if (result.isCollision()) return kSurface;
  } else if (impl.surface->BoxCollides(size, camera_from_box)) {
    return kSurface;
  }
  int instance = -1;
  impl.instance_spheres.AnyNear(camera_from_box.translation(), 0.5 * size.norm(), [&](int i) {
    if (!impl.part->BoxCollides(size, impl.parts_from_camera[i] * camera_from_box)) return false;
    instance = i;
    return true;
  });
  if (instance >= 0) return Obstacle{Obstacle::Kind::kInstance, instance};
  const fcl::Boxd box(size);
  fcl::CollisionRequestd request;
  for (size_t i = 0; i < impl.bin_boxes.size(); ++i) {
    fcl::CollisionResultd result;
    fcl::collide(&box, fcl::Transform3d(camera_from_box.matrix()), &impl.bin_boxes[i],
                 fcl::Transform3d(impl.camera_from_bin_boxes[i].matrix()), request, result);
    if (result.isCollision()) return Obstacle{Obstacle::Kind::kBin, -1};
  }
  return Obstacle{};
}

std::vector<std::uint8_t> PileModel::CollidesMany(const Eigen::Vector3d& size,
                                                  const std::vector<Eigen::Isometry3d>& camera_from_boxes) const {
  // Check every argument here: nothing may throw inside the parallel loop.
  if (!(size.allFinite() && (size.array() > 0).all())) {
    throw InputError("box size: expected three finite lengths > 0");
  }
  for (size_t i = 0; i < camera_from_boxes.size(); ++i) {
    if (!camera_from_boxes[i].matrix().allFinite()) {
      throw InputError("box poses[" + std::to_string(i) + "]: expected finite values");
    }
  }
  std::vector<std::uint8_t> out(camera_from_boxes.size());
  const int n = static_cast<int>(camera_from_boxes.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (int i = 0; i < n; ++i) out[i] = Collides(size, camera_from_boxes[i]);
  return out;
}

}  // namespace bestpick::pile
