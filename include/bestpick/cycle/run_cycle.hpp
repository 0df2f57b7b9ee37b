#pragma once
/// \file
/// One online cycle from files, the way a cell runs it (docs/concepts.md, "The online stage: the clear picks"):
/// read the scene file, build its pile model (SGBM on the stereo pair, or the depth map), sweep the grasp set over
/// its candidates, and write picks.json.
/// The command line (`bestpick pick`, `demo`), the experiments and `bestpick-bench --filter cycle` all run this.

#include <optional>
#include <string>

#include "bestpick/gripper/gripper.hpp"
#include "bestpick/io/scene_description.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/picks/clear_picks.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::cycle {

struct CycleOptions {
  pile::PileOptions pile;
  picks::PickOptions picks;
};

/// What one cycle found, and the time of each of its stages.
struct CycleResult {
  std::string scene_path;
  io::SceneDescription scene;
  pile::PileModel pile;
  picks::PickResult picks;
  /// "read scene.json", the pile model's stages (pile::PileModel::stage_times()), "sweep".
  pile::StageTimes stages;
  /// The gripper's flange-to-TCP offset, when its file gives one (for the flange poses of picks.json).
  std::optional<Eigen::Isometry3d> flange_from_tcp;
  /// Why the cycle found less than it could, in words for the operator (picks.json "notes"): e.g. a depth map
  /// without a valid pixel. Empty on a normal cycle.
  std::vector<std::string> notes;
};

/// Runs the cycle on the scene file at `scene_path`. The part is the scene's mesh (`part_path`) unless `part` is
/// given: build it once per part and pass it every cycle.
/// \throws InputError naming the file or field: a bad scene file, images, calibration or part; a grasp set made for
///         another part or gripper (unless options.picks.check_hashes is false); bad options. A depth or disparity
///         map without one valid pixel (a covered lens, a bin out of range) is no error: the result has no pick and
///         says why (notes).
CycleResult RunCycle(const std::string& scene_path, const quality::GraspSet& grasps, const gripper::Gripper& gripper,
                     const CycleOptions& options = {}, const mesh::PartModel* part = nullptr);

/// The same on a scene already read (or made in memory: its paths resolve against scene.directory);
/// result.scene_path is left empty and the stages start with the pile model's.
CycleResult RunCycle(io::SceneDescription scene, const quality::GraspSet& grasps, const gripper::Gripper& gripper,
                     const CycleOptions& options = {}, const mesh::PartModel* part = nullptr);

/// The picks file of a cycle (format "bestpick.picks", version 2; docs/file-formats.md, "Picks", documents it).
/// `grasps` is the set the cycle ran with (the contacts are written in the camera frame); `grasps_path` is recorded for
/// the reader. `extra_stages` are appended to the timing (a caller's own, such as "total").
std::string CycleToJson(const CycleResult& result, const CycleOptions& options, const quality::GraspSet& grasps,
                        const std::string& grasps_path, const pile::StageTimes& extra_stages = {});
/// The same, written atomically.
void SaveCycle(const CycleResult& result, const CycleOptions& options, const quality::GraspSet& grasps,
               const std::string& grasps_path, const std::string& path, const pile::StageTimes& extra_stages = {});

}  // namespace bestpick::cycle
