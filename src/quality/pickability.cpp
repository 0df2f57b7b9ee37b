#include "bestpick/quality/pickability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "bestpick/core/error.hpp"
#include "core/constants_internal.hpp"
#include "core/short_number_internal.hpp"

namespace bestpick::quality {

namespace {

constexpr double kTableTolerance = 1e-9;  // [m] a corner may touch the table, not go through it

// A gripper box in the part frame: its centre and its half-edge vectors (columns).
struct PlacedBox {
  Eigen::Vector3d center;
  Eigen::Matrix3d half_axes;
};

}  // namespace

double PadBackoffLimit(const Grasp& grasp, double tip) {
  const Eigen::Vector3d approach = grasp.X_PG.linear().col(2);
  double limit = std::numeric_limits<double>::infinity();
  for (Eigen::Index c = 0; c < grasp.points.rows(); ++c)
    limit = std::min(limit, tip - approach.dot(grasp.points.row(c).transpose() - grasp.X_PG.translation()));
  return limit;
}

std::vector<PosePickability> PickableFromAbove(const GraspSet& set, const gripper::Gripper& gripper,
                                               const std::vector<mesh::RestingPose>& poses,
                                               const PickabilityOptions& options) {
  if (!(std::isfinite(options.max_tilt) && options.max_tilt >= 0 && options.max_tilt <= kPi))
    throw InputError("pickability: the maximum tilt must be in [0, π] rad, got " +
                     bestpick::internal::ShortNumber(options.max_tilt));
  if (!(std::isfinite(options.max_lift) && options.max_lift >= 0))
    throw InputError("pickability: the maximum lift must be finite and >= 0 m, got " +
                     bestpick::internal::ShortNumber(options.max_lift));
  const std::vector<gripper::Box> bodies = gripper.Bodies(options.clearance);  // checks the clearance

  // Per pose: the table's normal (down) and plane offset in the part frame.
  std::vector<double> table(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const mesh::RestingPose& pose = poses[i];
    const std::string which = "pickability: resting pose " + std::to_string(i);
    if (!(pose.down_P.allFinite() && std::abs(pose.down_P.norm() - 1) <= 1e-6))
      throw InputError(which + ": down_P must be a finite unit vector, got norm " +
                       bestpick::internal::ShortNumber(pose.down_P.norm()));
    if (pose.support_P.empty()) throw InputError(which + " has no support polygon, expected its corners");
    table[i] = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& corner : pose.support_P) {
      if (!corner.allFinite()) throw InputError(which + ": a support polygon corner is not finite");
      table[i] = std::max(table[i], pose.down_P.dot(corner));
    }
  }

  const double cos_tilt = std::cos(options.max_tilt);
  std::vector<PosePickability> result(poses.size());
  std::vector<PlacedBox> placed(bodies.size());
  for (size_t g = 0; g < set.grasps.size(); ++g) {
    const Grasp& grasp = set.grasps[g];
    if (!grasp.X_PG.matrix().allFinite())
      throw InputError("pickability: grasp " + std::to_string(g) + " (id " + std::to_string(grasp.id) +
                       ") has a pose that is not finite");
    if (!(grasp.feasible && grasp.Q > 0)) continue;
    for (size_t b = 0; b < bodies.size(); ++b) {
      const Eigen::Isometry3d X_PB = grasp.X_PG * bodies[b].X_GB;
      placed[b].center = X_PB.translation();
      placed[b].half_axes = X_PB.linear() * (0.5 * bodies[b].size).asDiagonal();
    }
    const Eigen::Vector3d approach = grasp.X_PG.linear().col(2);
    const double lift_limit = std::min(options.max_lift, PadBackoffLimit(grasp, gripper.params().tip));
    for (size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Vector3d& down = poses[i].down_P;
      const double descent = approach.dot(down);
      if (descent < cos_tilt) continue;
      // A box's deepest corner along `down`: centre plus the half-edges, each turned to point down. Backing off by
      // `lift` raises every corner by lift × descent.
      double lift = 0;
      for (const PlacedBox& box : placed) {
        const double deepest = down.dot(box.center) + (box.half_axes.transpose() * down).cwiseAbs().sum();
        if (deepest > table[i] + kTableTolerance) lift = std::max(lift, (deepest - table[i]) / descent);
      }
      if (lift > 0 && !(descent > 0 && lift <= lift_limit + kTableTolerance)) continue;
      PosePickability& entry = result[i];
      ++entry.pickable;
      if (grasp.Q > entry.best_Q) {  // strict: the first of equal Q wins
        entry.best_Q = grasp.Q;
        entry.best_grasp = static_cast<int>(g);
      }
    }
  }
  return result;
}

}  // namespace bestpick::quality
