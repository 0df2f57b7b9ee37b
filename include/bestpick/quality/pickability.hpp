#pragma once
/// \file
/// Which grasps of a set a gripper coming from above can use with the part lying alone on a table in each of its
/// resting poses (mesh/resting_poses.hpp).

#include <vector>

#include "bestpick/gripper/gripper.hpp"
#include "bestpick/mesh/resting_poses.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::quality {

/// Options of PickableFromAbove().
struct PickabilityOptions {
  /// [rad], in [0, π]: the approach may deviate this much from straight down (default 45°)
  double max_tilt = 0.7853981633974483;
  gripper::Clearance clearance = {};  ///< the open gripper's fingers, as in feasibility (level 1)
  /// [m], >= 0: the gripper may stop short, backed off this far along its approach, to clear the plane, as long as
  /// every contact stays on the pads (a contact at z in frame g stays on them while z + lift <= tip). For the pad
  /// contact model, where the pads touch wherever they meet the part, the gripper's tip; 0: the pose as it is.
  double max_lift = 0;
};

/// How far a gripper may back off from `grasp` along its approach and keep every contact on its pads [m]: a contact
/// at z of Ψ_g stays on them while z + d <= tip. Infinite for a grasp without contacts; negative when a contact lies
/// past the tip already. Both the resting-pose analysis and the online sweep (picks::PickOptions::max_stop_short)
/// stop short by this rule.
double PadBackoffLimit(const Grasp& grasp, double tip);

// PosePickability, the result, is in grasp_set_analysis.hpp: a grasp set records it per resting pose.

/// One entry per resting pose (in the order of `poses`): the grasps of `set` that a gripper coming from above can
/// use with the part lying in that pose. A grasp is usable when
/// - it is a feasible, stable grasp of the set (Grasp::feasible and Grasp::Q > 0; a nominal grasp with Q = −1 is
///   never usable),
/// - its approach (the z axis of pHg, from palm to fingertips) lies within max_tilt of down_P, and
/// - every body of the open gripper (gripper.Bodies(clearance), at pHg) clears the table: no box corner lies more
///   than 1e-9 m below the support plane {x : down_P · x = h}, h = max over the support polygon's corners of
///   down_P · x (part frame).
/// The part itself is not tested (feasibility did that when the set was made), nor is anything but the table.
/// \param set grasps in the part frame (Grasp::X_PG is pHg)
/// \param gripper the gripper the set was made for
/// \param poses from ComputeRestingPoses() for the same part
/// \throws InputError for max_tilt outside [0, π] or not finite, a bad clearance, a pose whose down_P is not a
///         finite unit vector or whose support polygon is empty or not finite, or a grasp whose pose is not finite
std::vector<PosePickability> PickableFromAbove(const GraspSet& set, const gripper::Gripper& gripper,
                                               const std::vector<mesh::RestingPose>& poses,
                                               const PickabilityOptions& options = {});

}  // namespace bestpick::quality
