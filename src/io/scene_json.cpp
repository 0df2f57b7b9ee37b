#include "bestpick/io/scene_json.hpp"

#include <cmath>
#include <filesystem>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;
using scene::SceneDescription;

namespace {
constexpr const char* kFormat = "bestpick.scene";
constexpr int kVersion = 1;

std::string OptionalString(const Json& object, const char* key, const std::string& where) {
  return object.contains(key) ? internal::RequireString(object, key, where) : std::string();
}

Json CameraToJson(const scene::StereoCamera& camera) {
  const scene::PinholeCamera& c = camera.intrinsics;
  return {{"width", c.width},
          {"height", c.height},
          {"K", Json::array({Json::array({c.fx, 0.0, c.cx}), Json::array({0.0, c.fy, c.cy}), Json::array({0.0, 0.0, 1.0})})},
          {"baseline", camera.baseline},
          {"world_from_camera", internal::PoseToJsonValue(camera.world_from_left)}};
}

scene::StereoCamera CameraFromJson(const Json& j, const std::string& where) {
  scene::StereoCamera camera;
  const Json& rows = internal::RequireField(j, "K", where);
  if (!rows.is_array() || rows.size() != 3) throw InputError(internal::FieldPath(where, "K") + ": expected 3 rows");
  Eigen::Matrix3d K;
  for (int r = 0; r < 3; ++r) {
    K.row(r) = internal::RequireVector(Json{{"row", rows[r]}}, "row", 3, where + ": K[" + std::to_string(r) + "]");
  }
  camera.intrinsics = scene::PinholeCamera::FromK(K, internal::RequireInt(j, "width", where),
                                                  internal::RequireInt(j, "height", where), where);
  if (j.contains("baseline")) camera.baseline = internal::RequirePositive(j, "baseline", where);
  if (j.contains("world_from_camera")) {
    camera.world_from_left = internal::ParsePose(j["world_from_camera"], where + ".world_from_camera");
  }
  return camera;
}

Json StereoToJson(const scene::SgbmParameters& p) {
  return {{"min_disparity", p.min_disparity},         {"num_disparities", p.num_disparities},
          {"block_size", p.block_size},               {"p1", p.p1},
          {"p2", p.p2},                               {"disp12_max_diff", p.disp12_max_diff},
          {"pre_filter_cap", p.pre_filter_cap},       {"uniqueness_ratio", p.uniqueness_ratio},
          {"speckle_window_size", p.speckle_window_size}, {"speckle_range", p.speckle_range},
          {"mode", p.mode}};
}

// Every field optional: absent ones keep their defaults.
scene::SgbmParameters StereoFromJson(const Json& j, const std::string& where) {
  scene::SgbmParameters p;
  if (!j.is_object()) throw InputError(where + ": expected an object of StereoSGBM parameters");
  const std::pair<const char*, int*> ints[] = {{"min_disparity", &p.min_disparity},
                                               {"num_disparities", &p.num_disparities},
                                               {"block_size", &p.block_size},
                                               {"p1", &p.p1},
                                               {"p2", &p.p2},
                                               {"disp12_max_diff", &p.disp12_max_diff},
                                               {"pre_filter_cap", &p.pre_filter_cap},
                                               {"uniqueness_ratio", &p.uniqueness_ratio},
                                               {"speckle_window_size", &p.speckle_window_size},
                                               {"speckle_range", &p.speckle_range}};
  for (const auto& [key, field] : ints) {
    if (j.contains(key)) *field = internal::RequireInt(j, key, where);
  }
  if (j.contains("mode")) p.mode = internal::RequireString(j, "mode", where);
  p.Validate(where);
  return p;
}

Json BinToJson(const scene::Bin& bin) {
  return {{"inner_size", Json::array({bin.inner_x, bin.inner_y})},
          {"wall_height", bin.wall_height},
          {"wall_thickness", bin.wall_thickness},
          {"floor_thickness", bin.floor_thickness},
          {"world_from_bin", internal::PoseToJsonValue(bin.world_from_bin)}};
}

scene::Bin BinFromJson(const Json& j, const std::string& where) {
  scene::Bin bin;
  const Eigen::VectorXd inner = internal::RequireVector(j, "inner_size", 2, where);
  bin.inner_x = inner[0];
  bin.inner_y = inner[1];
  bin.wall_height = internal::RequirePositive(j, "wall_height", where);
  bin.wall_thickness = internal::RequirePositive(j, "wall_thickness", where);
  bin.floor_thickness = internal::RequirePositive(j, "floor_thickness", where);
  bin.world_from_bin = internal::ParsePose(internal::RequireField(j, "world_from_bin", where),
                                           where + ".world_from_bin");
  bin.Validate(where);
  return bin;
}

}  // namespace

std::string SceneToJson(const SceneDescription& scene) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  if (!scene.part_path.empty()) j["part"] = {{"path", scene.part_path}, {"unit", scene.part_unit}};
  j["camera"] = CameraToJson(scene.camera);
  Json images = Json::object();
  if (!scene.left_path.empty()) images["left"] = scene.left_path;
  if (!scene.right_path.empty()) images["right"] = scene.right_path;
  if (!scene.calibration_path.empty()) images["calibration"] = scene.calibration_path;
  if (!scene.depth_path.empty()) {
    images["depth"] = scene.depth_path;
    images["depth_metres_per_count"] = scene.depth_metres_per_count;
  }
  j["images"] = images;
  j["stereo"] = StereoToJson(scene.stereo);
  if (scene.bin) j["bin"] = BinToJson(*scene.bin);
  Json candidates = Json::array();
  for (const auto& c : scene.candidates) {
    Json entry = {{"id", c.id}, {"camera_from_part", internal::PoseToJsonValue(c.camera_from_part)}};
    if (c.part_index >= 0) entry["part_index"] = c.part_index;
    if (std::isfinite(c.visible_fraction)) entry["visible_fraction"] = c.visible_fraction;
    candidates.push_back(entry);
  }
  j["candidates"] = candidates;
  if (!scene.world_from_parts.empty()) {
    Json truth = Json::object();
    Json parts = Json::array();
    for (const auto& pose : scene.world_from_parts) parts.push_back(internal::PoseToJsonValue(pose));
    truth["world_from_parts"] = parts;
    Json true_candidates = Json::array();
    for (int i = 0; i < static_cast<int>(scene.candidates.size()); ++i) {
      if (scene.candidates[i].part_index >= 0) {
        true_candidates.push_back({{"id", scene.candidates[i].id},
                                   {"camera_from_part", internal::PoseToJsonValue(scene.TrueCameraFromPart(i))}});
      }
    }
    truth["candidates"] = true_candidates;
    j["ground_truth"] = truth;
  }
  j["generator"] = internal::ParseJson(scene.generator_json, "scene generator");
  return internal::DumpJson(j);
}

SceneDescription SceneFromJson(const std::string& json_text, const std::string& where) {
  const Json j = internal::ParseJson(json_text, where);
  internal::RequireFormat(j, kFormat, kVersion, where);
  SceneDescription scene;
  if (j.contains("part")) {
    const std::string at = where + ".part";
    scene.part_path = internal::RequireString(j["part"], "path", at);
    if (j["part"].contains("unit")) scene.part_unit = internal::RequireString(j["part"], "unit", at);
  }
  scene.camera = CameraFromJson(internal::RequireField(j, "camera", where), where + ".camera");
  if (j.contains("images")) {
    const Json& images = j["images"];
    const std::string at = where + ".images";
    if (!images.is_object()) throw InputError(at + ": expected an object");
    scene.left_path = OptionalString(images, "left", at);
    scene.right_path = OptionalString(images, "right", at);
    scene.calibration_path = OptionalString(images, "calibration", at);
    scene.depth_path = OptionalString(images, "depth", at);
    if (images.contains("depth_metres_per_count")) {
      scene.depth_metres_per_count = internal::RequirePositive(images, "depth_metres_per_count", at);
    }
    if (scene.left_path.empty() != scene.right_path.empty()) {
      throw InputError(at + ": give both 'left' and 'right' images of the stereo pair, or neither");
    }
  }
  if (j.contains("stereo")) scene.stereo = StereoFromJson(j["stereo"], where + ".stereo");
  if (j.contains("bin")) scene.bin = BinFromJson(j["bin"], where + ".bin");
  if (j.contains("ground_truth")) {
    const std::string at = where + ".ground_truth";
    const Json& parts = internal::RequireField(j["ground_truth"], "world_from_parts", at);
    if (!parts.is_array()) throw InputError(internal::FieldPath(at, "world_from_parts") + ": expected an array");
    for (size_t i = 0; i < parts.size(); ++i) {
      scene.world_from_parts.push_back(internal::ParsePose(parts[i], at + ".world_from_parts[" + std::to_string(i) + "]"));
    }
  }
  const Json& candidates = internal::RequireField(j, "candidates", where);
  if (!candidates.is_array()) throw InputError(internal::FieldPath(where, "candidates") + ": expected an array");
  for (size_t i = 0; i < candidates.size(); ++i) {
    const std::string at = where + ".candidates[" + std::to_string(i) + "]";
    scene::SceneCandidate c;
    c.id = internal::RequireInt(candidates[i], "id", at);
    c.camera_from_part = internal::ParsePose(internal::RequireField(candidates[i], "camera_from_part", at),
                                             at + ".camera_from_part");
    if (candidates[i].contains("part_index")) {
      c.part_index = internal::RequireInt(candidates[i], "part_index", at);
      if (c.part_index < 0 || c.part_index >= static_cast<int>(scene.world_from_parts.size())) {
        throw InputError(internal::FieldPath(at, "part_index") + ": expected an index into ground_truth's " +
                         std::to_string(scene.world_from_parts.size()) + " parts, got " +
                         std::to_string(c.part_index));
      }
    }
    if (candidates[i].contains("visible_fraction")) {
      c.visible_fraction = internal::RequireNumber(candidates[i], "visible_fraction", at);
    }
    scene.candidates.push_back(c);
  }
  if (j.contains("generator")) scene.generator_json = j["generator"].dump();
  return scene;
}

SceneDescription LoadScene(const std::string& path) {
  SceneDescription scene = SceneFromJson(ReadFile(path), path);
  scene.directory = std::filesystem::path(path).parent_path().string();
  return scene;
}

void SaveScene(const SceneDescription& scene, const std::string& path) { WriteFileAtomic(path, SceneToJson(scene)); }

}  // namespace bestpick::io
