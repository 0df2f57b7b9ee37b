#include "bestpick/io/scene_json.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/units.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;
using io::SceneDescription;

namespace {
constexpr const char* kSceneFormat = "bestpick.scene";
constexpr int kSceneVersion = 1;

// Plausibility limits of a scene file (documented in the README).
// Parts of a simulated pile's ground truth.
constexpr std::size_t kMaxParts = 100000;
// Intrinsics: the plausible camera of perception/camera.hpp (the image size decides allocations downstream).
using perception::kMaxFocalPixels;
using perception::kMaxImageSide;
using perception::kMinFocalPixels;
// A depth PNG holds 16-bit counts: 1 m per count is far beyond any sensor.
constexpr double kMaxMetresPerCount = 1.0;

std::string OptionalString(const internal::JsonView& object, const char* key) {
  return object.has(key) ? object.field(key).string() : std::string();
}

// The pose only when the scene has one (SceneDescription::HasCameraPose()).
Json CameraToJson(const perception::StereoCamera& camera, bool with_pose) {
  const perception::PinholeCamera& c = camera.intrinsics;
  Json j = {{"width", c.width},
            {"height", c.height},
            {"K", Json::array(
                      {Json::array({c.fx, 0.0, c.cx}), Json::array({0.0, c.fy, c.cy}), Json::array({0.0, 0.0, 1.0})})},
            {"baseline", camera.baseline}};
  if (with_pose) j["world_from_camera"] = internal::PoseToJsonValue(camera.world_from_left);
  return j;
}

perception::StereoCamera CameraFromJson(const internal::JsonView& j) {
  perception::StereoCamera camera;
  const internal::JsonView rows = j.field("K");
  rows.array(3, 3);
  Eigen::Matrix3d K;
  for (int r = 0; r < 3; ++r) K.row(r) = rows.at(r).vector(3);
  // fx, fy in pixels; the principal point within two image sides of the origin.
  rows.at(0).at(0).in_range(kMinFocalPixels, kMaxFocalPixels);
  rows.at(1).at(1).in_range(kMinFocalPixels, kMaxFocalPixels);
  rows.at(0).at(2).in_range(-2.0 * kMaxImageSide, 2.0 * kMaxImageSide);
  rows.at(1).at(2).in_range(-2.0 * kMaxImageSide, 2.0 * kMaxImageSide);
  camera.intrinsics = perception::PinholeCamera::FromK(K, j.field("width").integer(1, kMaxImageSide),
                                                       j.field("height").integer(1, kMaxImageSide), rows.where());
  if (j.has("baseline")) camera.baseline = j.field("baseline").length();
  if (j.has("world_from_camera")) camera.world_from_left = j.field("world_from_camera").pose();
  return camera;
}

// The fields of perception::SgbmFields(), then the mode.
Json StereoToJson(const perception::SgbmParameters& p) {
  Json j = Json::object();
  for (const perception::SgbmField& field : perception::SgbmFields()) j[field.name] = p.*field.member;
  j["mode"] = p.mode;
  return j;
}

// Every field optional: absent ones keep their defaults.
perception::SgbmParameters StereoFromJson(const internal::JsonView& j) {
  perception::SgbmParameters p;
  if (j.missing() || !j.json().is_object()) j.Fail("an object of StereoSGBM parameters");
  for (const perception::SgbmField& field : perception::SgbmFields())
    if (j.has(field.name)) p.*field.member = j.field(field.name).integer(field.low, field.high);
  if (j.has("mode")) p.mode = j.field("mode").string();
  p.Validate(j.where());
  return p;
}

Json BinToJson(const pile::Bin& bin) {
  return {{"inner_size", Json::array({bin.inner_x, bin.inner_y})},
          {"wall_height", bin.wall_height},
          {"wall_thickness", bin.wall_thickness},
          {"floor_thickness", bin.floor_thickness},
          {"world_from_bin", internal::PoseToJsonValue(bin.world_from_bin)}};
}

pile::Bin BinFromJson(const internal::JsonView& j) {
  pile::Bin bin;
  const internal::JsonView inner = j.field("inner_size");
  inner.array(2, 2);
  bin.inner_x = inner.at(0).length();
  bin.inner_y = inner.at(1).length();
  bin.wall_height = j.field("wall_height").length();
  bin.wall_thickness = j.field("wall_thickness").length();
  bin.floor_thickness = j.field("floor_thickness").length();
  bin.world_from_bin = j.field("world_from_bin").pose();
  bin.Validate(j.where());
  return bin;
}

}  // namespace

std::string SceneToJson(const SceneDescription& scene) {
  Json j;
  j["format"] = kSceneFormat;
  j["version"] = kSceneVersion;
  if (!scene.part_path.empty()) j["part"] = {{"path", scene.part_path}, {"unit", scene.part_unit}};
  j["camera"] = CameraToJson(scene.camera, scene.HasCameraPose());
  Json images = Json::object();
  if (!scene.left_path.empty()) images["left"] = scene.left_path;
  if (!scene.right_path.empty()) images["right"] = scene.right_path;
  if (!scene.calibration_path.empty()) images["calibration"] = scene.calibration_path;
  if (!scene.color_path.empty()) images["color"] = scene.color_path;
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
  const Json json = internal::ParseJson(json_text, where);
  const internal::JsonView j(json, where);
  j.RequireFormat(kSceneFormat, kSceneVersion);
  SceneDescription scene;
  if (j.has("part")) {
    const internal::JsonView part = j.field("part");
    scene.part_path = part.field("path").string();
    if (part.has("unit")) {
      const internal::JsonView unit = part.field("unit");
      scene.part_unit = unit.string();
      try {
        UnitScale(scene.part_unit);  // the part is loaded with it
      } catch (const InputError&) {
        unit.Fail("one of \"m\", \"cm\", \"mm\", \"inch\"");
      }
    }
  }
  scene.camera = CameraFromJson(j.field("camera"));
  scene.camera_pose_given = j.field("camera").has("world_from_camera");
  if (j.has("images")) {
    const internal::JsonView images = j.field("images");
    if (!images.json().is_object()) images.Fail("an object");
    scene.left_path = OptionalString(images, "left");
    scene.right_path = OptionalString(images, "right");
    scene.calibration_path = OptionalString(images, "calibration");
    scene.depth_path = OptionalString(images, "depth");
    scene.color_path = OptionalString(images, "color");
    if (images.has("depth_metres_per_count")) {
      const internal::JsonView scale = images.field("depth_metres_per_count");
      scene.depth_metres_per_count = scale.positive();
      if (scene.depth_metres_per_count > kMaxMetresPerCount) scale.Fail("a number > 0 and at most 1 (m per count)");
    }
    if (scene.left_path.empty() != scene.right_path.empty()) {
      images.Refuse("give both 'left' and 'right' images of the stereo pair, or neither");
    }
  }
  if (j.has("stereo")) scene.stereo = StereoFromJson(j.field("stereo"));
  if (j.has("bin")) scene.bin = BinFromJson(j.field("bin"));
  if (j.has("ground_truth")) {
    const internal::JsonView parts = j.field("ground_truth").field("world_from_parts");
    const std::size_t n = parts.array(kMaxParts);
    for (std::size_t i = 0; i < n; ++i) scene.world_from_parts.push_back(parts.at(i).pose());
  }
  const internal::JsonView candidates = j.field("candidates");
  // At least one candidate: a scene without one has nothing to pick.
  const std::size_t n = candidates.array(io::kMaxCandidates, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const internal::JsonView candidate = candidates.at(i);
    io::SceneCandidate c;
    c.id = candidate.field("id").integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
    c.camera_from_part = candidate.field("camera_from_part").pose();
    if (candidate.has("part_index")) {
      const internal::JsonView index = candidate.field("part_index");
      if (scene.world_from_parts.empty()) index.Fail("no part index (ground_truth has no parts)");
      c.part_index = index.integer(0, static_cast<int>(scene.world_from_parts.size()) - 1);
    }
    if (candidate.has("visible_fraction")) c.visible_fraction = candidate.field("visible_fraction").number();
    scene.candidates.push_back(c);
  }
  if (j.has("generator")) scene.generator_json = j.field("generator").json().dump();
  return scene;
}

SceneDescription LoadScene(const std::string& path) {
  SceneDescription scene = SceneFromJson(ReadFile(path), path);
  scene.directory = std::filesystem::path(path).parent_path().string();
  return scene;
}

void SaveScene(const SceneDescription& scene, const std::string& path) { WriteFileAtomic(path, SceneToJson(scene)); }

}  // namespace bestpick::io
