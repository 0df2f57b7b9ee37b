#include "bestpick/io/picks_json.hpp"

#include <cmath>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kPicksFormat = "bestpick.picks";
constexpr int kPicksVersion = 2;  // 2: eta may be "auto"; the sweep and the reasons per candidate

Json RowsToJson(const quality::ContactMatrix& rows) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < rows.rows(); ++i) out.push_back(internal::VectorToJson(rows.row(i).transpose()));
  return out;
}
}  // namespace

std::string PicksToJson(const picks::PickResult& result, const picks::PickOptions& options,
                        const quality::GraspSet& grasps, const std::vector<Eigen::Isometry3d>& camera_from_parts,
                        const PicksContext& context) {
  const int num_candidates = static_cast<int>(camera_from_parts.size());
  if (!context.candidate_ids.empty() && static_cast<int>(context.candidate_ids.size()) != num_candidates) {
    throw InputError("picks file: " + std::to_string(context.candidate_ids.size()) + " candidate ids for " +
                     std::to_string(num_candidates) + " candidates");
  }
  const auto id_of = [&](int c) { return context.candidate_ids.empty() ? c : context.candidate_ids[c]; };
  Json candidates = Json::array();
  for (int c = 0; c < num_candidates; ++c) {
    const auto count = [c](const std::vector<int>& counts) {
      return c < static_cast<int>(counts.size()) ? counts[c] : 0;
    };
    candidates.push_back({{"id", id_of(c)},
                          {"clear", count(result.clear_per_candidate)},
                          {"filtered", count(result.filtered_per_candidate)},
                          {"reachable", count(result.reachable_per_candidate)}});
    // Burial: the shares (null when they cannot be judged) and the silhouette's pixels on the model's grid.
    const pile::Burial burial =
        c < static_cast<int>(result.burial_per_candidate.size()) ? result.burial_per_candidate[c] : pile::Burial{};
    const auto share = [](double x) { return std::isnan(x) ? Json() : Json(x); };
    Json& written = candidates.back();
    written["burial"] = share(burial.burial());
    written["unmeasured"] = share(burial.unmeasured());
    written["silhouette"] = burial.silhouette;
    const bool skipped =
        c < static_cast<int>(result.skipped_per_candidate.size()) && !result.skipped_per_candidate[c].empty();
    written["skipped"] = skipped ? Json(result.skipped_per_candidate[c]) : Json();
    // The sweep: the grasps swept, and what the first level of those that are no pick met first.
    written["swept"] = count(result.swept_per_candidate);
    const picks::Blockers blocked =
        c < static_cast<int>(result.blocked_per_candidate.size()) ? result.blocked_per_candidate[c] : picks::Blockers{};
    Json instances = Json::array();
    for (const auto& [instance, grasps_hit] : blocked.instances) {
      if (instance < 0 || instance >= num_candidates) {
        throw InputError("picks file: candidate " + std::to_string(id_of(c)) + " is blocked by instance " +
                         std::to_string(instance) + ", which is not there");
      }
      instances.push_back({{"candidate", id_of(instance)}, {"grasps", grasps_hit}});
    }
    written["blocked"] = {{"surface", blocked.surface},
                          {"bin", blocked.bin},
                          {"instances", instances},
                          {"pregrasp", blocked.pregrasp},
                          {"lift", blocked.lift}};
    const bool has_reason =
        c < static_cast<int>(result.reason_per_candidate.size()) && !result.reason_per_candidate[c].empty();
    written["reason"] = has_reason ? Json(result.reason_per_candidate[c]) : Json();
  }
  Json timing = Json::object();
  for (const auto& [stage, seconds] : context.timing) timing[stage] = seconds;
  Json picks = Json::array();
  for (size_t rank = 0; rank < result.picks.size(); ++rank) {
    const picks::Pick& pick = result.picks[rank];
    if (pick.candidate < 0 || pick.candidate >= num_candidates || pick.grasp < 0 ||
        pick.grasp >= static_cast<int>(grasps.grasps.size())) {
      throw InputError("picks file: pick " + std::to_string(rank) + " names candidate " +
                       std::to_string(pick.candidate) + " and grasp " + std::to_string(pick.grasp) +
                       ", which are not there");
    }
    const quality::Grasp& grasp = grasps.grasps[pick.grasp];
    const Eigen::Isometry3d& camera_from_part = camera_from_parts[pick.candidate];
    const quality::ContactMatrix points =
        ((grasp.points * camera_from_part.linear().transpose()).rowwise() + camera_from_part.translation().transpose());
    const quality::ContactMatrix normals = grasp.normals * camera_from_part.linear().transpose();
    picks.push_back({{"rank", static_cast<int>(rank)},
                     {"candidate", id_of(pick.candidate)},
                     {"grasp", pick.grasp},
                     {"Q", pick.Q},
                     {"q", pick.q},
                     {"r", pick.r},
                     {"clearance_level", pick.clearance_level},
                     {"camera_from_gripper", internal::PoseToJsonValue(pick.camera_from_gripper)},
                     {"contacts", {{"points", RowsToJson(points)}, {"normals", RowsToJson(normals)}}},
                     {"opening", pick.opening},
                     {"stop_short", pick.stop_short}});
    Json& written = picks.back();
    // The approach: the gripper's z (palm towards fingertips), the direction the robot moves in along.
    const Eigen::Vector3d approach = pick.camera_from_gripper.linear().col(2);
    written["approach"] = {{"camera", internal::VectorToJson(approach)}};
    if (context.world_from_camera)
      written["approach"]["world"] = internal::VectorToJson(context.world_from_camera->linear() * approach);
    if (options.pregrasp_distance > 0)
      written["camera_from_pregrasp"] = internal::PoseToJsonValue(pick.camera_from_pregrasp);
    if (options.lift_distance > 0) written["camera_from_lift"] = internal::PoseToJsonValue(pick.camera_from_lift);
    if (context.world_from_camera) {
      // wHg = wHc · cHg; the flange wHf = wHg · (fHg)⁻¹ (fHg: flange_from_tcp, the TCP being Ψ_g).
      const Eigen::Isometry3d world_from_gripper = *context.world_from_camera * pick.camera_from_gripper;
      written["world_from_gripper"] = internal::PoseToJsonValue(world_from_gripper);
      if (context.flange_from_tcp)
        written["world_from_flange"] =
            internal::PoseToJsonValue(world_from_gripper * context.flange_from_tcp->inverse());
      if (options.pregrasp_distance > 0) {
        const Eigen::Isometry3d world_from_pregrasp = *context.world_from_camera * pick.camera_from_pregrasp;
        written["world_from_pregrasp"] = internal::PoseToJsonValue(world_from_pregrasp);
        if (context.flange_from_tcp)
          written["world_from_pregrasp_flange"] =
              internal::PoseToJsonValue(world_from_pregrasp * context.flange_from_tcp->inverse());
      }
      if (options.lift_distance > 0) {
        const Eigen::Isometry3d world_from_lift = *context.world_from_camera * pick.camera_from_lift;
        written["world_from_lift"] = internal::PoseToJsonValue(world_from_lift);
        if (context.flange_from_tcp)
          written["world_from_lift_flange"] =
              internal::PoseToJsonValue(world_from_lift * context.flange_from_tcp->inverse());
      }
    }
  }
  Json levels = Json::array();
  for (const int level : options.clearance_levels) levels.push_back(level);
  Json document = {
      {"format", kPicksFormat},
      {"version", kPicksVersion},
      // Stated in the file for whoever reads it without the docs (docs/concepts.md, "Frames and poses").
      {"units", {{"length", "m"}, {"angle", "rad"}, {"time", "s"}}},
      {"frames",
       "a_from_b is the pose of frame b in frame a: it maps b coordinates to a coordinates. camera: x right, y "
       "down, z along the optical axis (OpenCV). gripper: origin the tool centre point, x the closing direction, "
       "z the approach (palm towards fingertips). A pose is {position [m], quaternion [x, y, z, w]}."},
      {"scene", context.scene_path},
      {"grasps", context.grasps_path},
      {"part_hash", grasps.part_hash},
      {"gripper_hash", grasps.gripper_hash},
      {"options",
       {{"eta", options.eta == picks::PickOptions::kEtaAuto ? Json("auto") : Json(options.eta)},
        {"sweep_budget", options.eta == picks::PickOptions::kEtaAuto ? Json(options.sweep_budget) : Json()},
        {"spread", options.spread == picks::PickOptions::kSpreadAuto ? Json("auto") : Json(options.spread)},
        {"clearance_levels", levels},
        {"margin", options.margin ? Json(*options.margin) : Json()},
        {"approach_axis", options.approach_axis ? internal::VectorToJson(options.approach_axis->normalized()) : Json()},
        {"approach_half_angle", options.approach_axis ? Json(options.approach_half_angle) : Json()},
        {"pregrasp_distance", options.pregrasp_distance},
        {"lift_distance", options.lift_distance},
        {"lift_axis", options.lift_axis ? internal::VectorToJson(options.lift_axis->normalized()) : Json()},
        {"opening_margin", options.opening_margin},
        {"max_stop_short",
         options.max_stop_short == picks::PickOptions::kStopShortAuto ? Json("auto") : Json(options.max_stop_short)},
        {"max_burial", options.max_burial},
        {"burial_tolerance", options.burial.tolerance}}},
      {"eta", result.eta},
      {"whole_set", result.whole_set},
      {"spread", result.spread},
      {"max_stop_short", result.max_stop_short},
      {"checks", result.checks},
      {"notes", context.notes},
      {"candidates", candidates},
      {"timing", timing},
      {"picks", picks}};
  return internal::DumpJson(document);
}

void SavePicks(const picks::PickResult& result, const picks::PickOptions& options, const quality::GraspSet& grasps,
               const std::vector<Eigen::Isometry3d>& camera_from_parts, const PicksContext& context,
               const std::string& path) {
  WriteFileAtomic(path, PicksToJson(result, options, grasps, camera_from_parts, context));
}

}  // namespace bestpick::io
