#include "bestpick/cycle/run_cycle.hpp"

#include "bestpick/core/file_io.hpp"
#include "bestpick/core/stage_timer.hpp"
#include "bestpick/io/picks_json.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/io/scene_json.hpp"

namespace bestpick::cycle {
CycleResult RunCycle(const std::string& scene_path, const quality::GraspSet& grasps, const gripper::Gripper& gripper,
                     const CycleOptions& options, const mesh::PartModel* part) {
  // The options first: a bad one is refused before any file is read.
  options.picks.Validate();
  StageTimes reading;
  StageTimer timer(reading);
  io::SceneDescription scene = io::LoadScene(scene_path);
  timer.Lap("read scene.json");
  CycleResult result = RunCycle(std::move(scene), grasps, gripper, options, part);
  result.scene_path = scene_path;
  result.stages.insert(result.stages.begin(), reading.begin(), reading.end());
  return result;
}

CycleResult RunCycle(io::SceneDescription scene, const quality::GraspSet& grasps, const gripper::Gripper& gripper,
                     const CycleOptions& options, const mesh::PartModel* part) {
  options.picks.Validate();
  pile::PileModel pile = io::PileModelFromScene(scene, options.pile, part);
  pile::StageTimes stages = pile.stage_times();
  StageTimer timer(stages);
  picks::PickResult result = picks::PlanPicks(grasps, pile, gripper, options.picks);
  timer.Lap("sweep");
  // The reasons name the other instances by the scene's candidate ids, as picks.json and the CLI show them.
  std::vector<std::string> labels;
  for (const io::SceneCandidate& c : scene.candidates) labels.push_back("candidate " + std::to_string(c.id));
  for (size_t c = 0; c < result.reason_per_candidate.size(); ++c) {
    if (!result.reason_per_candidate[c].empty())
      result.reason_per_candidate[c] = picks::NoPickReason(result, static_cast<int>(c), options.picks, labels);
  }
  std::vector<std::string> notes;
  if (!pile.has_measurement()) {
    const bool stereo = !scene.left_path.empty();
    notes.push_back(scene.Resolve(stereo ? scene.left_path : scene.depth_path) + ": the " +
                    (stereo ? "disparity map" : "depth map") +
                    " has no valid pixel after the outlier cull: everything in the camera's view counts as "
                    "occupied, so no pick is clear");
  }
  return CycleResult{"",
                     std::move(scene),
                     std::move(pile),
                     std::move(result),
                     std::move(stages),
                     gripper.params().flange_from_tcp,
                     std::move(notes)};
}

std::string CycleToJson(const CycleResult& result, const CycleOptions& options, const quality::GraspSet& grasps,
                        const std::string& grasps_path, const pile::StageTimes& extra_stages) {
  io::PicksContext context{result.scene_path,      grasps_path, {}, result.stages, std::nullopt,
                           result.flange_from_tcp, result.notes};
  if (result.scene.HasCameraPose()) context.world_from_camera = result.scene.camera.world_from_left;
  context.timing.insert(context.timing.end(), extra_stages.begin(), extra_stages.end());
  for (const io::SceneCandidate& c : result.scene.candidates) context.candidate_ids.push_back(c.id);
  return io::PicksToJson(result.picks, options.picks, grasps, result.pile.camera_from_parts(), context);
}

void SaveCycle(const CycleResult& result, const CycleOptions& options, const quality::GraspSet& grasps,
               const std::string& grasps_path, const std::string& path, const pile::StageTimes& extra_stages) {
  WriteFileAtomic(path, CycleToJson(result, options, grasps, grasps_path, extra_stages));
}

}  // namespace bestpick::cycle
