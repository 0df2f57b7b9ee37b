#pragma once
/// \file
/// GRASP_GENERATOR made fast (docs/concepts.md, "The offline stage: the grasp set"): sample the grid, keep the
/// feasible, stable, robust grasps, rank by Q.

#include <string>
#include <vector>

#include "bestpick/gripper/gripper.hpp"
#include "bestpick/mesh/auto_wireframe.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/mesh/plausibility.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/mesh/wireframe.hpp"
#include "bestpick/quality/generate_options.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::quality {

/// The plausible part for grasp generation (mesh/plausibility.hpp, checked before any work): its largest extent
/// between 0.1 mm and 10 m, its bounding box within 10 m of the part frame's origin, no few vertices far from the rest.
inline constexpr double kMinPartSize = mesh::kMinPartSize;
inline constexpr double kMaxPartSize = mesh::kMaxPartSize;
inline constexpr double kMaxPartOffset = mesh::kMaxPartOffset;
/// The most edges of the linearised friction cone (GenerateOptions::cone_edges; GenerateParameters() has the range).
inline constexpr int kMaxConeEdges = 32;

/// The ranked robust grasp set {G_FULL} of a part (closed mesh, part frame) along a wire-frame. Parallel over
/// samples (OpenMP) and deterministic: the same set, bit for bit, for any number of threads. Reports progress as
/// "generate grasps". With the plane contact model, the twins of the grid (SamplingGrid) share one cross-section,
/// one set of contacts and one q (feasibility is tested per pose), so twins that are both robust have exactly the
/// same q, r and Q.
/// \throws InputError on an open mesh, bad options, an empty wire-frame
///
/// A part mesh that is not a closed, outward, manifold solid is made one first (PrepareSolid(): holes filled, or a
/// watertight wrap for feasibility and containment while contacts stay on the given surface), with a warning;
/// GraspSet::analysis records what was done, the coverage of the part by the robust set and the resting poses with
/// what is pickable from above in each.
/// \throws InputError on bad options, an empty wire-frame, an implausible part (mesh::ImplausiblePartReason(): size,
///   place, far vertices), a segment farther from the part than the gripper reaches (naming the distance),
///   a grid of more than grasp::kMaxGridSamples samples, a mesh that cannot be made solid, when no sample is
///   feasible (naming the part's thinnest extent when it exceeds the gripper's opening), or when every
///   cross-section is empty (the wire-frame misses the part)
GraspSet GenerateGrasps(const mesh::TriangleMesh& part, const mesh::Wireframe& wireframe,
                        const gripper::Gripper& gripper, const GenerateOptions& options = {});
/// The same on a part model built once (its solid, trees, centre of mass and hash are reused).
GraspSet GenerateGrasps(const mesh::PartModel& part, const mesh::Wireframe& wireframe, const gripper::Gripper& gripper,
                        const GenerateOptions& options = {});

/// The same with the wire-frame computed from the part's shape (ComputeWireframe(), options.wireframe_method, step
/// Δd); analysis.wireframe says how.
GraspSet GenerateGrasps(const mesh::TriangleMesh& part, const gripper::Gripper& gripper,
                        const GenerateOptions& options = {});
GraspSet GenerateGrasps(const mesh::PartModel& part, const gripper::Gripper& gripper,
                        const GenerateOptions& options = {});

/// How far (metres, and unitless in the rotation) a pose given to EvaluateGrasps() may lie from a reference grasp's
/// and still be that grasp: far below any grid step, far above a JSON round trip's rounding.
inline constexpr double kSameGraspTolerance = 1e-9;

/// A grasp given by its pose and name.
struct GraspPose {
  std::string name;
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();
};

/// Evaluates given grasps with the same code (docs/concepts.md, "The offline stage: the grasp set", the nominal
/// set): contacts, q, and r over the pose-only stencil (±Δd along y, ±Δθ about y, ±Δφ about x; an infeasible or
/// unstable neighbour counts q = 0; docs/any-part.md, "Where the thesis leaves a choice"), normalised with
/// `reference`'s q_max and r_max (the robust set of the same part and gripper) so that Q compares with it. A grasp
/// that is not robust (unstable, or a stencil neighbour infeasible or unstable) has Q = −1 and Grasp::robust false;
/// its q and r are kept: it is reported as what it is, not rated as if it were robust. The steps Δd, Δθ, Δφ and
/// s_min come from `reference`.
/// A pose that agrees with one of `reference`'s grasps to within kSameGraspTolerance in every entry of its matrix
/// is that grasp: it gets the grasp's pose, contacts, q, r and Q as generated (its name stays the given one).
/// Rated again it would differ: a pose read back from JSON is a rounding away, at a pinch square on to flat sides
/// the contacts within ε turn on the last bits, and the pose-only stencil is not the grid's neighbourhood.
/// \throws InputError on an open mesh or a reference of another part or gripper
GraspSet EvaluateGrasps(const mesh::TriangleMesh& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GraspSet& reference);
GraspSet EvaluateGrasps(const mesh::PartModel& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GraspSet& reference);

/// The same without a reference: the stencil steps are options.step and options.angle_step (0: automatic, Δd / r_avg
/// along the automatic wire-frame, as GenerateGrasps() without a wire-frame would choose) and Q is normalised
/// over the given grasps' stable members themselves (s_min, q_max, r_max from them). Q then ranks the given grasps
/// among themselves but does not compare with a generated set.
GraspSet EvaluateGrasps(const mesh::TriangleMesh& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GenerateOptions& options);
GraspSet EvaluateGrasps(const mesh::PartModel& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GenerateOptions& options);

/// A short content hash ("fnv1a64:…") of a mesh's vertices and faces, or of a gripper's description.
std::string ContentHash(const mesh::TriangleMesh& mesh);
std::string ContentHash(const gripper::Gripper& gripper);

}  // namespace bestpick::quality
