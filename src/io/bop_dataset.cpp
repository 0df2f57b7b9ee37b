#include "bestpick/io/bop_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/units.hpp"
#include "bestpick/io/bop_camera.hpp"
#include "bestpick/io/bop_poses.hpp"
#include "core/json_internal.hpp"
#include "io/png_codec_internal.hpp"

namespace bestpick::io {

namespace fs = std::filesystem;
using Json = bestpick::internal::Json;

namespace {

// BOP names scene folders and image files by their id in 6 digits.
constexpr int kMaxBopId = 999999;

std::string SixDigits(int id) {
  char text[16];
  std::snprintf(text, sizeof text, "%06d", id);
  return text;
}

// Absolute and without "." or "..": the scene file may be written anywhere.
std::string Absolute(const fs::path& path) { return fs::absolute(path).lexically_normal().string(); }

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// "1, 3, 5" of a set, for messages.
template <typename T>
std::string List(const std::set<T>& values) {
  std::string out;
  for (const T& v : values) out += (out.empty() ? "" : ", ") + std::to_string(v);
  return out;
}

// The sensors of a multi-sensor scene folder: the NAME of each scene_camera_NAME.json.
std::set<std::string> SensorsIn(const fs::path& folder) {
  std::set<std::string> sensors;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "scene_camera_", suffix = ".json";
    if (name.size() > prefix.size() + suffix.size() && name.rfind(prefix, 0) == 0 &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      sensors.insert(name.substr(prefix.size(), name.size() - prefix.size() - suffix.size()));
  }
  return sensors;
}

std::string Join(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void CheckId(int id, const char* what) {
  if (id < 0 || id > kMaxBopId)
    throw InputError(std::string("BOP ") + what + ": expected an integer in 0..999999, got " + std::to_string(id));
}

std::string ColourKind(const png::PngHeader& header) {
  return std::to_string(header.bit_depth) + "-bit " + (header.grey ? "grey" : "colour");
}

// The depth map's size from its header (BOP's camera files give none), checked against cam_K: a principal point
// more than a quarter of the image from its centre means a map of another resolution than the intrinsics'.
void SizeFromDepthMap(const std::string& depth, const std::string& camera_file, perception::PinholeCamera& camera) {
  const png::PngHeader header = png::DecodePngHeader(ReadFile(depth), depth);
  if (header.bit_depth != 16 || !header.grey)
    throw InputError(depth + ": expected a 16-bit single-channel depth image, got " + ColourKind(header));
  const auto off_centre = [](double c, int side) { return std::abs(c - 0.5 * (side - 1)) > 0.25 * side; };
  if (camera.width > 0 && (header.width != camera.width || header.height != camera.height)) {
    throw InputError(depth + ": the depth map is " + std::to_string(header.width) + " x " +
                     std::to_string(header.height) + ", the camera's (" + camera_file + ") " +
                     std::to_string(camera.width) + " x " + std::to_string(camera.height));
  }
  if (off_centre(camera.cx, header.width) || off_centre(camera.cy, header.height)) {
    throw InputError(depth + ": the depth map is " + std::to_string(header.width) + " x " +
                     std::to_string(header.height) + ", but cam_K of " + camera_file + " has its principal point at (" +
                     internal::ShortNumber(camera.cx) + ", " + internal::ShortNumber(camera.cy) +
                     "), which implies about " + std::to_string(static_cast<long>(std::lround(2 * camera.cx + 1))) +
                     " x " + std::to_string(static_cast<long>(std::lround(2 * camera.cy + 1))));
  }
  camera.width = header.width;
  camera.height = header.height;
}

// A colour PNG must show the depth map's view; a JPEG is checked when a picture is drawn.
void CheckColourImage(const std::string& color, const perception::PinholeCamera& camera) {
  const std::string extension = fs::path(color).extension().string();
  if (extension != ".png") return;
  const png::PngHeader header = png::DecodePngHeader(ReadFile(color), color);
  if (header.width != camera.width || header.height != camera.height)
    throw InputError(color + ": the colour image is " + std::to_string(header.width) + " x " +
                     std::to_string(header.height) + ", the depth map " + std::to_string(camera.width) + " x " +
                     std::to_string(camera.height));
}

// A candidate before sorting: its id, pose, the value it is ranked by and, for the ground truth, visib_fract.
struct Ranked {
  int id;
  Eigen::Isometry3d camera_from_model;
  double rank_value;
  double visible_fraction;
};

std::vector<Ranked> FromGroundTruth(const BopSceneRequest& r, const BopViewFiles& files, Json& record) {
  // BOP's test splits keep their ground truth to the evaluation server.
  if (!IsFile(files.ground_truth))
    throw InputError(files.ground_truth +
                     ": no such file (a split without public ground truth: take a pose "
                     "estimator's results CSV instead)");
  const BopGroundTruth truth = LoadBopGroundTruth(files.ground_truth);
  const std::string key = std::to_string(r.view);
  const auto image = truth.find(r.view);
  if (image == truth.end())
    throw InputError(files.ground_truth + ": expected an entry for image id '" + key + "', got none");
  std::set<int> objects;
  std::vector<int> instances;
  for (int i = 0; i < static_cast<int>(image->second.size()); ++i) {
    objects.insert(image->second[i].obj_id);
    if (image->second[i].obj_id == r.obj_id) instances.push_back(i);
  }
  const std::string where = files.ground_truth + ": [\"" + key + "\"]";
  if (instances.empty())
    throw InputError(where + ": no instance of obj_id " + std::to_string(r.obj_id) +
                     (objects.empty() ? " (the image has no instance of any object)"
                                      : " (the image has obj_ids " + List(objects) + ")"));
  // visib_fract ranks the instances; without a threshold the file may be absent (a dataset of one's own).
  std::vector<double> fractions(image->second.size(), std::numeric_limits<double>::quiet_NaN());
  if (r.min_visible > 0 || IsFile(files.ground_truth_info)) {
    const BopVisibleFractions info = LoadBopVisibleFractions(files.ground_truth_info);
    const auto entry = info.find(r.view);
    if (entry == info.end())
      throw InputError(files.ground_truth_info + ": expected an entry for image id '" + key + "', got none");
    if (entry->second.size() != image->second.size())
      throw InputError(files.ground_truth_info + ": [\"" + key + "\"]: expected " +
                       std::to_string(image->second.size()) + " entries, one per instance of " + where + ", got " +
                       std::to_string(entry->second.size()));
    fractions = entry->second;
  }
  std::vector<Ranked> out;
  double most_visible = 0;
  for (const int i : instances) {
    const double f = fractions[i];
    if (std::isfinite(f)) most_visible = std::max(most_visible, f);
    if (!(f >= r.min_visible) && r.min_visible > 0) continue;
    // Without visib_fract the instances keep the file's order.
    out.push_back({i, image->second[i].camera_from_model, std::isfinite(f) ? f : 0.0, f});
  }
  if (out.empty())
    throw InputError(files.ground_truth_info + ": [\"" + key + "\"]: no instance of obj_id " +
                     std::to_string(r.obj_id) + " with visib_fract >= " + internal::ShortNumber(r.min_visible) +
                     " (the most visible of its " + std::to_string(instances.size()) + " is " +
                     internal::ShortNumber(most_visible) + ")");
  record["source"] = "ground truth";
  record["ground_truth"] = files.ground_truth;
  record["min_visible"] = r.min_visible;
  record["instances"] = instances.size();
  return out;
}

std::vector<Ranked> FromEstimates(const BopSceneRequest& r, Json& record) {
  const std::vector<BopEstimate> estimates = LoadBopResults(r.estimates_path);
  const std::string image = "scene " + std::to_string(r.scene) + ", image " + std::to_string(r.view);
  std::set<int> objects;
  std::vector<const BopEstimate*> of_object;
  for (const BopEstimate& e : estimates) {
    if (e.scene_id != r.scene || e.im_id != r.view) continue;
    objects.insert(e.pose.obj_id);
    if (e.pose.obj_id == r.obj_id) of_object.push_back(&e);
  }
  if (objects.empty()) throw InputError(r.estimates_path + ": no estimate for " + image);
  if (of_object.empty())
    throw InputError(r.estimates_path + ": no estimate of obj_id " + std::to_string(r.obj_id) + " for " + image +
                     " (its estimates there are of obj_ids " + List(objects) + ")");
  std::vector<Ranked> out;
  double best = -std::numeric_limits<double>::infinity();
  for (const BopEstimate* e : of_object) {
    best = std::max(best, e->score);
    if (e->score >= r.min_score)
      out.push_back({e->line, e->pose.camera_from_model, e->score, std::numeric_limits<double>::quiet_NaN()});
  }
  if (out.empty())
    throw InputError(r.estimates_path + ": no estimate of obj_id " + std::to_string(r.obj_id) + " for " + image +
                     " with score >= " + internal::ShortNumber(r.min_score) + " (the best of its " +
                     std::to_string(of_object.size()) + " is " + internal::ShortNumber(best) + ")");
  record["source"] = "estimates";
  record["estimates"] = Absolute(r.estimates_path);
  if (std::isfinite(r.min_score)) record["min_score"] = r.min_score;
  record["instances"] = of_object.size();
  return out;
}

}  // namespace

BopViewFiles FindBopViewFiles(const std::string& dataset, int scene, int view, const std::string& sensor) {
  CheckId(scene, "scene");
  CheckId(view, "view");
  const char* const kNameCharacters = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-";
  const bool plain_name = sensor.find_first_not_of(kNameCharacters) == std::string::npos;
  if (!plain_name)
    throw InputError("BOP sensor '" + sensor + "': expected a name of letters, digits, '_' and '-' (e.g. photoneo)");
  std::error_code ec;
  if (!fs::is_directory(dataset, ec))
    throw InputError(dataset + ": no such folder (expected a BOP split folder holding scene folders, e.g. ipd/test)");
  const fs::path folder = fs::path(dataset) / SixDigits(scene);
  if (!fs::is_directory(folder, ec))
    throw InputError(folder.string() + ": no such scene folder (scene " + std::to_string(scene) + ")");
  const std::string suffix = sensor.empty() ? "" : "_" + sensor;
  BopViewFiles files;
  files.scene_folder = Absolute(folder);
  const fs::path camera = folder / ("scene_camera" + suffix + ".json");
  if (!IsFile(camera)) {
    const std::set<std::string> sensors = SensorsIn(folder);
    if (!sensors.empty() && (sensor.empty() || sensors.count(sensor) == 0))
      throw InputError(camera.string() + ": no such file; the scene's sensors are " + Join(sensors) +
                       " (scene_camera_<sensor>.json): choose one");
    throw InputError(camera.string() + ": no such file");
  }
  files.camera = Absolute(camera);
  files.ground_truth = Absolute(folder / ("scene_gt" + suffix + ".json"));
  files.ground_truth_info = Absolute(folder / ("scene_gt_info" + suffix + ".json"));
  const fs::path depth_folder = folder / ("depth" + suffix);
  const fs::path depth = depth_folder / (SixDigits(view) + ".png");
  if (!IsFile(depth)) {
    for (const char* other : {".tif", ".tiff", ".exr", ".jpg"}) {
      const fs::path found = depth_folder / (SixDigits(view) + other);
      if (IsFile(found))
        throw InputError(found.string() + ": depth maps are read as 16-bit PNG only (expected " + depth.string() + ")");
    }
    throw InputError(depth.string() + ": no such depth map (view " + std::to_string(view) + ")");
  }
  files.depth = Absolute(depth);
  // The colour or grey image is for pictures only: the first of rgb/, gray/ that has the view as PNG or JPEG.
  for (const char* kind : {"rgb", "gray"}) {
    for (const char* extension : {".png", ".jpg", ".jpeg"}) {
      const fs::path color = folder / (kind + suffix) / (SixDigits(view) + extension);
      if (files.color.empty() && IsFile(color)) files.color = Absolute(color);
    }
  }
  return files;
}

SceneDescription SceneFromBop(const BopSceneRequest& r) {
  CheckId(r.scene, "scene");
  CheckId(r.view, "view");
  if (r.obj_id < 0) throw InputError("BOP obj_id: expected an integer >= 0, got " + std::to_string(r.obj_id));
  if (!(r.min_visible >= 0 && r.min_visible <= 1))
    throw InputError("min_visible: expected a visible fraction in [0, 1], got " + internal::ShortNumber(r.min_visible));
  if (std::isnan(r.min_score)) throw InputError("min_score: expected a number, got nan");
  if (r.top < 0 || r.top > kMaxCandidates)
    throw InputError("top: expected 0 (all) to " + std::to_string(kMaxCandidates) + " candidates, got " +
                     std::to_string(r.top));
  if (r.part_path.empty()) throw InputError("part: expected the path of the object's mesh, got ''");
  UnitScale(r.part_unit);
  if (!IsFile(r.part_path)) throw InputError(r.part_path + ": no such part file");

  const BopViewFiles files = FindBopViewFiles(r.dataset, r.scene, r.view, r.sensor);
  const BopCamera camera = LoadBopCamera(files.camera, std::to_string(r.view));
  SceneDescription scene;
  scene.camera.intrinsics = camera.intrinsics;
  SizeFromDepthMap(files.depth, files.camera, scene.camera.intrinsics);
  scene.camera.intrinsics.Validate(files.camera);
  if (!files.color.empty()) CheckColourImage(files.color, scene.camera.intrinsics);
  scene.depth_path = files.depth;
  scene.depth_metres_per_count = camera.depth_metres_per_count;
  scene.color_path = files.color;
  scene.part_path = Absolute(r.part_path);
  scene.part_unit = r.part_unit;

  Json record = {{"dataset", Absolute(r.dataset)},
                 {"scene", r.scene},
                 {"view", r.view},
                 {"obj_id", r.obj_id},
                 {"sensor", r.sensor}};
  std::vector<Ranked> ranked = r.estimates_path.empty() ? FromGroundTruth(r, files, record) : FromEstimates(r, record);
  // Best first: the most visible instance or the highest score; ties keep the file's order.
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Ranked& a, const Ranked& b) { return a.rank_value > b.rank_value; });
  record["passed"] = ranked.size();
  if (r.top > 0 && static_cast<int>(ranked.size()) > r.top) ranked.resize(r.top);
  if (static_cast<int>(ranked.size()) > kMaxCandidates)
    throw InputError("BOP scene " + std::to_string(r.scene) + ", view " + std::to_string(r.view) + ": " +
                     std::to_string(ranked.size()) + " candidates, more than the " + std::to_string(kMaxCandidates) +
                     " a scene may hold: keep the best with top");
  record["kept"] = ranked.size();
  if (r.top > 0) record["top"] = r.top;
  for (const Ranked& c : ranked) {
    SceneCandidate candidate;
    candidate.id = c.id;
    candidate.camera_from_part = c.camera_from_model;
    candidate.visible_fraction = c.visible_fraction;
    scene.candidates.push_back(candidate);
  }
  scene.generator_json = Json{{"bop", record}}.dump();
  return scene;
}

}  // namespace bestpick::io
