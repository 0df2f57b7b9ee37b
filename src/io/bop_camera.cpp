#include "bestpick/io/bop_camera.hpp"

#include <algorithm>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {

BopCamera FromEntry(const Json& entry, const std::string& where) {
  BopCamera camera;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  if (entry.contains("cam_K")) {
    const Eigen::VectorXd k = internal::RequireVector(entry, "cam_K", 9, where);
    K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data());
  } else if (entry.contains("fx")) {
    K(0, 0) = internal::RequirePositive(entry, "fx", where);
    K(1, 1) = internal::RequirePositive(entry, "fy", where);
    K(0, 2) = internal::RequireNumber(entry, "cx", where);
    K(1, 2) = internal::RequireNumber(entry, "cy", where);
  } else {
    throw InputError(where + ": expected 'cam_K' (or fx, fy, cx, cy)");
  }
  const int width = entry.contains("width") ? internal::RequireInt(entry, "width", where) : 1;
  const int height = entry.contains("height") ? internal::RequireInt(entry, "height", where) : 1;
  camera.intrinsics = scene::PinholeCamera::FromK(K, width, height, where + ": cam_K");
  if (!entry.contains("width")) camera.intrinsics.width = camera.intrinsics.height = 0;
  if (entry.contains("depth_scale")) {
    camera.depth_metres_per_count = 1e-3 * internal::RequirePositive(entry, "depth_scale", where);
  }
  return camera;
}

}  // namespace

BopCamera LoadBopCamera(const std::string& path, const std::string& image_id) {
  const Json j = internal::ReadJsonFile(path);
  if (!j.is_object()) throw InputError(path + ": expected a JSON object");
  if (j.contains("cam_K") || j.contains("fx")) return FromEntry(j, path);
  // Per-image entries keyed by id: the one asked for, or the lowest id.
  std::vector<std::string> ids;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.value().is_object()) ids.push_back(it.key());
  }
  if (ids.empty()) throw InputError(path + ": expected 'cam_K' or per-image entries with 'cam_K'");
  std::string id = image_id;
  if (id.empty()) {
    id = *std::min_element(ids.begin(), ids.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;  // numeric order for numeric ids
    });
  } else if (!j.contains(id)) {
    throw InputError(path + ": no image id '" + id + "'");
  }
  return FromEntry(j[id], path + ": image " + id);
}

}  // namespace bestpick::io
