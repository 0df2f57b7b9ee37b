#pragma once
/// \file
/// The picks file (JSON, format "bestpick.picks", version 2): the online stage's answer to the robot controller,
/// every clear pick ranked, per-candidate counts and the time of every stage. docs/file-formats.md documents it.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/picks/clear_picks.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::io {

/// What the picks file records besides the sweep's result.
struct PicksContext {
  std::string scene_path;  ///< as given (for the reader's reference)
  std::string grasps_path;
  std::vector<int> candidate_ids;  ///< the scene's id of each candidate, in the pile's order (empty: 0, 1, …)
  pile::StageTimes timing;         ///< seconds per stage, in order
  /// The robot's frames, when known: the camera's pose in the world (the hand-eye calibration) gives every pick in
  /// the world frame too, and with the gripper's flange-to-TCP offset the flange pose a controller commands.
  std::optional<Eigen::Isometry3d> world_from_camera;
  std::optional<Eigen::Isometry3d> flange_from_tcp;
  /// Why the cycle found less than it could (cycle::CycleResult::notes), written as "notes".
  std::vector<std::string> notes;
};

/// \param camera_from_parts the candidates' poses (cHp), in the pile's order: the contacts are written in the
///        camera frame
/// \throws InputError when a pick names a candidate or grasp that is not there
std::string PicksToJson(const picks::PickResult& result, const picks::PickOptions& options,
                        const quality::GraspSet& grasps, const std::vector<Eigen::Isometry3d>& camera_from_parts,
                        const PicksContext& context);
/// Written atomically.
void SavePicks(const picks::PickResult& result, const picks::PickOptions& options, const quality::GraspSet& grasps,
               const std::vector<Eigen::Isometry3d>& camera_from_parts, const PicksContext& context,
               const std::string& path);

}  // namespace bestpick::io
