#pragma once
/// \file
/// What a grasp set records about how it was made and how far it reaches (beyond the paper): the repairs its part
/// needed, how its wire-frame was made, its coverage of the part and what is pickable from above in each resting
/// pose. Filled by GenerateGrasps(); the results of ComputeCoverage() and PickableFromAbove().

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/resting_poses.hpp"

namespace bestpick::quality {

/// A connected part of the surface that no grasp reaches.
struct UncoveredRegion {
  double area_fraction = 0;      ///< its share of the part's surface area, in (0, 1]
  Eigen::Vector3d center_P;      ///< area centroid of its samples, part frame [m] (need not lie on the surface)
  Eigen::AlignedBox3d bounds_P;  ///< axis-aligned bounds of its samples, part frame [m]
};

/// The coverage of a part's surface by a set of grasps.
struct Coverage {
  double distance = 0;                     ///< the D used [m]
  double covered_fraction = 0;             ///< share of the surface area within D of a grip, in [0, 1]
  int num_grasps = 0;                      ///< grasps considered
  std::vector<UncoveredRegion> uncovered;  ///< regions without a grasp of at least 2 % of the area, largest first
};

/// What a gripper coming from above can pick in one resting pose.
struct PosePickability {
  int pickable = 0;     ///< grasps of the set usable in this pose
  double best_Q = -1;   ///< the best Q among them (−1: none)
  int best_grasp = -1;  ///< its index in the set's grasps (−1: none; the first of equal Q)
};

/// A resting pose of the part and what is pickable in it.
struct RestingPoseSummary {
  mesh::RestingPose pose;  ///< (support_P is not stored in the grasp file)
  PosePickability pickable;
};

/// The report of a generated set.
struct GraspSetAnalysis {
  std::vector<std::string> preparation;  ///< what was done to the part mesh to make it a solid (empty: nothing)
  std::vector<std::string> wireframe;    ///< how the automatic wire-frame was made, a line per solid (empty: given)
  std::optional<Coverage> coverage;      ///< of the part's surface by the robust set
  std::vector<RestingPoseSummary> resting_poses;  ///< most probable first, with the grasps usable from above
  /// The analyses that could not be made on this part's solid, a line each naming the analysis and why (empty: none
  /// skipped). A skipped analysis leaves its field empty; the grasps are unaffected.
  std::vector<std::string> skipped;
};

}  // namespace bestpick::quality
