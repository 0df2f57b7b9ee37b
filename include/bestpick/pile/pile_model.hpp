#pragma once
/// \file
/// The pile model of one bin-picking cycle (docs/sensors.md, "The pile model"; Procedure 2 of the paper), in the
/// camera frame: the pile surface from stereo, disparity or depth, the part instances at the candidates' poses,
/// and the bin.
///
/// Collision semantics (docs/concepts.md, "The online stage: the clear picks"): seen from one camera, everything
/// behind the visible surface is unknown and counts as occupied. A box collides with the pile when it crosses the
/// surface or lies behind it, with a part instance when it intersects it or lies inside it (or encloses it), and
/// with a bin box when they overlap.
/// Space outside the camera's view is not part of the surface (only the bin and the instances are there).

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/core/stage_timer.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/downsample.hpp"
#include "bestpick/perception/fill.hpp"
#include "bestpick/perception/image.hpp"
#include "bestpick/perception/outliers.hpp"
#include "bestpick/perception/surface.hpp"
#include "bestpick/pile/bin.hpp"
#include "bestpick/pile/part_render.hpp"

namespace bestpick::pile {

// The perception types the pile model is built from, and the part it places.
using mesh::PartModel;
using perception::FillOptions;
using perception::HeightField;
using perception::ImageF;
using perception::OutlierOptions;
using perception::SmoothingOptions;
using perception::StereoCamera;

/// The stages of Procedure 2 and their parameters. The map is down-sampled first, in one pass (the block median of
/// the valid pixels), and the cull, the fill and the surface run on that grid: the surface mesh has the grid
/// anyway, and culling and filling 16 × (640 × 480) to 170 × (3 MP) fewer pixels is what makes a cycle take
/// milliseconds.
struct PileOptions {
  /// Grid step in pixels; 0 = automatic: the step whose cell covers `cell_size` on the bin at the map's typical
  /// depth (perception::DownsampleForCell; 4 on the 640 × 480 demo pair, a 160 × 120 grid, 13 on a 2064 × 1544
  /// sensor with fx = 2600 px at 1 m).
  int downsample = 0;
  double cell_size = perception::kDefaultCellSize;  ///< metres, in (0, 1]: what the automatic step aims at
  /// A stereo scene's disparity (io::PileModelFromScene) is computed on this level of the image pyramid (each level
  /// halves the images, cv::pyrDown), with the disparity range and block size scaled to it. 0 = full resolution
  /// (the default); -1 = automatic: the largest level that leaves a block of at least 2 × 2 of its pixels per grid
  /// cell (level 1, 320 × 240, on the demo pair); up to 4.
  int stereo_level = 0;
  /// On a level above 0: refine the level's disparity at full resolution (perception::RefineDisparity, SGBM's cost
  /// and checks in the band the level allows) before the grid takes it. Without it the level's own disparity goes
  /// to the grid; its rims bleed (docs/sensors.md, "Sensor resolution").
  bool stereo_refine = true;
  /// Both tests run on the grid, in the units of the map given (disparity pixels, or fx · baseline / z for a depth
  /// map): the speckle size (pixels) becomes ⌈size / step²⌉ cells and the speckle range (per pixel) × step per
  /// cell; the local-median test is per cell.
  OutlierOptions outliers;
  FillOptions fill;
  /// The fill's border value B_init as a depth [m]: 0 = the nearest valid depth of the map (the paper's
  /// conservative choice, "near the camera"). As a disparity: B_init = fx · baseline / b_init_depth.
  double b_init_depth = 0.0;
  SmoothingOptions smoothing;
  bool use_bin = true;  ///< add the bin's boxes when the scene has a bin
  /// How a box is tested against the surface mesh for crossings: kHeightField (default) runs an exact
  /// separating-axis test over the grid cells under the box's image footprint, nothing built per cycle; kFcl builds
  /// FCL's OBBRSS tree of the surface mesh every cycle and asks FCL (the reference the fast path is checked
  /// against). Both add the same test for a box behind the surface.
  enum class SurfaceCollision { kHeightField, kFcl };
  SurfaceCollision surface_collision = SurfaceCollision::kHeightField;

  void Validate(const std::string& what = "pile options") const;
};

/// Seconds per stage, in order.
using StageTimes = bestpick::StageTimes;  // (stage, seconds), in order

/// What a box of the gripper meets first in a pile model (PileModel::FirstHit()).
struct Obstacle {
  enum class Kind { kNone, kSurface, kInstance, kBin };
  Kind kind = Kind::kNone;
  int instance = -1;  ///< with kInstance: the instance's index
  explicit operator bool() const { return kind != Kind::kNone; }
};

class PileModel {
 public:
  /// From a disparity map (pixels; invalid = below `min_disparity`) of a rectified pair.
  static PileModel FromDisparity(const ImageF& disparity, const StereoCamera& camera, double min_disparity,
                                 const std::vector<Eigen::Isometry3d>& camera_from_parts, const PartModel* part,
                                 const std::optional<Bin>& bin, const PileOptions& options = {});
  /// From a depth map (metres along the optical axis, 0 or NaN = no depth) and the camera's intrinsics; the bin's
  /// pose is taken in the world frame of `camera.world_from_left` (identity: the camera frame).
  static PileModel FromDepth(const ImageF& depth, const StereoCamera& camera,
                             const std::vector<Eigen::Isometry3d>& camera_from_parts, const PartModel* part,
                             const std::optional<Bin>& bin, const PileOptions& options = {});
  /// From a depth sensor's 16-bit map as it is stored (depth = count × `metres_per_count`, 0 = no depth), without
  /// converting its pixels first: the block median runs on the counts (a 3 MP map at sensor speed).
  static PileModel FromDepthCounts(const perception::ImageU16& counts, double metres_per_count,
                                   const StereoCamera& camera, const std::vector<Eigen::Isometry3d>& camera_from_parts,
                                   const PartModel* part, const std::optional<Bin>& bin,
                                   const PileOptions& options = {});

  /// A pile of known parts without a surface (Section 4.2.1 of the paper: simulated piles, exact meshes, known
  /// poses, no camera): one instance of `part` at every pose of `frame_from_parts` (ALL the parts of the pile, not
  /// only the candidates), and the bin's five boxes (its floor included) when `bin` is given. The frame is any
  /// frame the poses are given in, e.g. the world (the bin is placed by its `world_from_bin` in that frame);
  /// `camera_from_parts()` returns these poses and the picks' `camera_from_gripper` are in this frame too. Space
  /// that no part and no bin box occupies is free: nothing lies "behind" anything. `stage_times()` is empty,
  /// `filled_fraction()` 0, `has_surface()` false.
  /// \throws InputError for a non-finite pose or a bad bin
  static PileModel FromParts(const PartModel& part, const std::vector<Eigen::Isometry3d>& frame_from_parts,
                             const std::optional<Bin>& bin = std::nullopt);

  PileModel(PileModel&&) noexcept;
  PileModel& operator=(PileModel&&) noexcept;
  ~PileModel();

  /// Whether the model has a pile surface (every model but FromParts()'s).
  bool has_surface() const;
  /// The pile surface. \throws Error for a model without one (FromParts())
  const HeightField& surface() const;
  /// The surface mesh (if any), the part instances and the bin, camera frame (for a viewer).
  mesh::TriangleMesh Mesh() const;
  int num_instances() const;
  /// The part of the instances (null without candidates or parts).
  const PartModel* part() const;
  const std::vector<Eigen::Isometry3d>& camera_from_parts() const;
  bool has_bin() const;
  const StageTimes& stage_times() const;
  /// Puts the stages that came before the model (reading its inputs: io::PileModelFromScene) first.
  void PrependStageTimes(const StageTimes& earlier);
  /// Fraction of the map's pixels that the fill had to make up (after the cull), down-sampled grid.
  double filled_fraction() const;
  /// False when the map had no valid pixel after the outlier cull (a blocked lens, a failed sensor): the model is
  /// then the whole view unknown, occupied from 1 mm in front of the camera on, so that every box in view collides
  /// and a cycle gives zero picks with that reason rather than an error. True for FromParts().
  bool has_measurement() const;
  /// The measured depth on the surface's grid (camera `surface().camera()`), metres, after the down-sampling and
  /// the outlier cull and before the fill: 0 where the grid had no valid measurement (the holes the fill made up).
  /// \throws Error for a model without a surface (FromParts())
  const ImageF& measured_depth() const;
  /// The instances cast on the surface's grid (RenderPart(), in the order of camera_from_parts()), when they were
  /// given to AttachInstanceRenders(): the burial then compares them without casting again. Null otherwise.
  const std::vector<PartRender>* instance_renders() const;
  /// Keeps `renders` as instance_renders(): io::PileModelFromScene casts them while SGBM runs.
  /// \throws Error unless there is one per instance, each at the instance's pose, on the surface's camera
  void AttachInstanceRenders(std::vector<PartRender> renders);

  /// Whether a box of full sizes `size` at `camera_from_box` collides with the pile (semantics above).
  /// Thread-safe. \throws InputError for a non-finite pose or non-positive size
  bool Collides(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const;
  /// What Collides() found first: the surface, then the instances (in their order along camera x), then the bin's
  /// boxes; Obstacle{} (kNone) when the box is free. The same checks, so the same cost.
  Obstacle FirstHit(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const;
  /// Collides() for many poses (OpenMP); element i is 1 when pose i collides.
  std::vector<std::uint8_t> CollidesMany(const Eigen::Vector3d& size,
                                         const std::vector<Eigen::Isometry3d>& camera_from_boxes) const;

 private:
  struct Impl;
  explicit PileModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace bestpick::pile
