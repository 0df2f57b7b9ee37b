#pragma once
/// \file
/// Ray-cast rendering of synthetic bins: a scene of mesh instances (parts and the bin), and from it a depth
/// map, an instance map, an active-stereo pair with a projected speckle pattern, and a depth-sensor model.
/// Every image is a pure function of its inputs: identical for any thread count (the noise is counter-based).

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/image.hpp"
#include "bestpick/pile/bin.hpp"

namespace bestpick::synth {

using perception::ImageF;
using perception::ImageI;
using perception::ImageU8;
using perception::PinholeCamera;
using perception::StereoCamera;
using pile::Bin;

/// Instance ids of a RenderScene and of instance maps: a part's index (>= 0), the bin, or nothing.
inline constexpr int kNothingId = -1;  ///< no surface along the ray (background)
inline constexpr int kBinId = -2;      ///< the bin

/// The closest surface a ray meets in a RenderScene (world frame).
struct SceneHit {
  double t = 0;                                       ///< ray parameter of the hit
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< hit point, world frame [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit geometric normal of the triangle, world frame
                                                      ///< (the mesh's outward side; may face away from the ray)
  int id = kNothingId;                                ///< the instance's id
  int instance = -1;                                  ///< the instance's index in the scene
  int triangle = -1;                                  ///< the face of the instance's mesh
};

/// Meshes (each with one TriangleBvh, built once) and instances of them at world poses, each with an id:
/// >= 0 a part (its index), kBinId (−2) the bin. Immutable once built for rendering; queries are const and
/// thread-safe. Copies share the BVHs.
class RenderScene {
 public:
  /// Adds a mesh and builds its BVH; returns its index for AddInstance(). \throws InputError on an empty mesh
  int AddMesh(const mesh::TriangleMesh& mesh);
  /// Places mesh `mesh` at `world_from_mesh` with `id` (>= 0 or kBinId; several instances may share an id).
  /// \throws InputError on an unknown mesh index, an id < 0 other than kBinId, or a non-finite pose
  void AddInstance(int mesh, const Eigen::Isometry3d& world_from_mesh, int id);

  /// Part i at world_from_parts[i] gets id i; the bin (when given, validated) gets kBinId.
  static RenderScene FromParts(const mesh::TriangleMesh& part, const std::vector<Eigen::Isometry3d>& world_from_parts,
                               const Bin* bin);

  int num_meshes() const { return static_cast<int>(meshes_.size()); }
  int num_instances() const { return static_cast<int>(instances_.size()); }
  int instance_id(int instance) const { return instances_.at(instance).id; }
  /// The scene with only the instances of `id` (sharing the BVHs).
  RenderScene OnlyId(int id) const;

  /// The closest hit along origin + t · direction (world frame), 0 <= t < t_max, over all instances: each
  /// instance's world box culls first, then the ray goes into the mesh frame. Returns false when nothing is hit.
  bool Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max, SceneHit& hit) const;

 private:
  struct Instance {
    int mesh;
    int id;
    Eigen::Isometry3d world_from_mesh;
    Eigen::Isometry3d mesh_from_world;
    Eigen::AlignedBox3d world_box;
  };
  std::vector<std::shared_ptr<const mesh::TriangleBvh>> meshes_;
  std::vector<Instance> instances_;
};

/// A depth map and an instance map of one camera.
struct DepthView {
  ImageF depth;     ///< camera-frame z [m] of the surface through each pixel centre, 0 where nothing is hit
  ImageI instance;  ///< the id of that surface (kNothingId where nothing is hit)
};

/// One ray through each pixel centre of `camera` at `world_from_camera` (OpenMP over rows).
/// \throws InputError on a bad camera or pose, or when no pixel hits anything ("the camera sees nothing")
DepthView RenderDepth(const RenderScene& scene, const PinholeCamera& camera,
                      const Eigen::Isometry3d& world_from_camera);

/// Options of RenderStereo(): the active-stereo model. The projector sits at StereoCamera::world_from_middle() with
/// the cameras' orientation and throws a fixed random speckle pattern over both cameras' fields of view.
struct StereoRenderOptions {
  /// Sub-samples per pixel along each axis (a regular n × n grid, averaged): anti-aliases silhouettes and the
  /// pattern on steep surfaces. The bilinear pattern is already band-limited, so on planes SGBM's error is the
  /// same for n = 1, 2, 3; 2 keeps edges smooth at 4 rays (+ 4 shadow rays) per pixel. 1 .. 16.
  int supersampling = 2;
  /// Speckle cell size in left-camera pixels (pattern texels, bilinearly interpolated). About 2–3 px suits SGBM
  /// block sizes 5–7 at 640 × 480. > 0.
  double speckle_size = 2.5;
  /// Seed of the speckle pattern (a projector's pattern is fixed hardware: keep the default).
  std::uint64_t pattern_seed = 1;
  /// Seed of the sensor noise (both images use it, each with its own stream).
  std::uint64_t noise_seed = 0;
  /// Diffuse reflectance of every surface, in [0, 1].
  double albedo = 0.8;
  /// Projector irradiance on a frontal surface 1 m away, relative to a white level of 255 grey levels; >= 0.
  double projector_power = 1.0;
  /// Uniform ambient irradiance in the same unit (what lights projector shadows); >= 0.
  double ambient = 0.08;
  /// Gaussian sensor noise [grey levels], >= 0 (before rounding and clipping to [0, 255]).
  double noise_sigma = 2.0;

  /// \throws InputError naming the field on a value out of range
  void Validate() const;
};

/// A rendered rectified stereo pair with the left camera's ground truth.
struct StereoView {
  ImageU8 left, right;  ///< grey images of the two cameras
  ImageF depth;         ///< left camera depth (RenderDepth)
  ImageI instance;      ///< left camera instance map
};

/// Renders the active-stereo pair of `camera`. Grey level = 255 · albedo · (ambient + projector_power · speckle ·
/// cos(incidence) · (1 m / distance)² · lit) + noise, lit = 0 in the projector's shadow or facing away from it.
/// \throws InputError on bad options or camera, or when the left camera sees nothing
StereoView RenderStereo(const RenderScene& scene, const StereoCamera& camera, const StereoRenderOptions& options = {});

/// Options of RenderDepthSensor(): a structured-light / time-of-flight depth camera.
struct DepthSensorOptions {
  /// Angle [rad] between the surface normal and the ray to the camera above which no depth is returned (grazing
  /// surfaces return too little light), in (0, π/2]. Default 75°.
  double max_incidence = 1.3089969389957472;
  /// A pixel whose depth differs from a 4-neighbour's (or whose neighbour has none) by more than this [m] lies on
  /// a depth edge and returns no depth (mixed pixels). > 0.
  double edge_jump = 0.01;
  /// The edge dropouts grow by this many pixels (square dilation), >= 0.
  int edge_dilation = 1;
  /// The projector (or illuminator) sits this far along the camera's +x [m]; a surface it cannot see returns no
  /// depth. 0 = coaxial, no shadow; finite.
  double projector_baseline = 0.075;
  /// Depth noise σ(z) = sigma_1m · z² [m at 1 m], >= 0 (0.5 mm: a good structured-light sensor).
  double sigma_1m = 0.0005;
  std::uint64_t noise_seed = 0;

  /// \throws InputError naming the field on a value out of range
  void Validate() const;
};

/// Depth [m] as a depth sensor at `world_from_camera` would measure it: RenderDepth's depth with dropouts (0) at
/// grazing angles, depth edges and projector shadows, plus noise.
/// \throws InputError on bad options, camera or pose, or when the camera sees nothing
ImageF RenderDepthSensor(const RenderScene& scene, const PinholeCamera& camera,
                         const Eigen::Isometry3d& world_from_camera, const DepthSensorOptions& options = {});

/// For each of `ids`: the pixels of that id in the full render over the pixels its instances cover when rendered
/// alone, in [0, 1] (0 when it covers none, e.g. outside the view). Ranks candidates by visibility.
/// \throws InputError on a bad camera or pose, or when the camera sees nothing
std::vector<double> VisibleFractions(const RenderScene& scene, const PinholeCamera& camera,
                                     const Eigen::Isometry3d& world_from_camera, const std::vector<int>& ids);

}  // namespace bestpick::synth
