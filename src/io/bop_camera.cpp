#include "bestpick/io/bop_camera.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {

// Plausible intrinsics of a real depth sensor or camera (documented in the README). A focal length of 1e-300 or
// 1e300 pixels, or an image side of 10^6, is a damaged file, and the image size decides allocations downstream.
using perception::kMaxFocalPixels;
using perception::kMaxImageSide;
using perception::kMinFocalPixels;
// depth_scale is in millimetres per count; 1000 (1 m per count) is far beyond any sensor.
constexpr double kMaxDepthScale = 1e3;

// fx, fy in [kMinFocalPixels, kMaxFocalPixels]; cx, cy within two image sides (2 kMaxImageSide) of the origin.
void CheckIntrinsics(const internal::JsonView& cam_K) {
  cam_K.at(0).in_range(kMinFocalPixels, kMaxFocalPixels);           // fx
  cam_K.at(4).in_range(kMinFocalPixels, kMaxFocalPixels);           // fy
  cam_K.at(2).in_range(-2.0 * kMaxImageSide, 2.0 * kMaxImageSide);  // cx
  cam_K.at(5).in_range(-2.0 * kMaxImageSide, 2.0 * kMaxImageSide);  // cy
}

BopCamera FromEntry(const internal::JsonView& entry) {
  BopCamera camera;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  if (entry.has("cam_K")) {
    const internal::JsonView cam_K = entry.field("cam_K");
    const Eigen::VectorXd k = cam_K.vector(9);
    K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data());
    CheckIntrinsics(cam_K);
  } else if (entry.has("fx")) {
    K(0, 0) = entry.field("fx").in_range(kMinFocalPixels, kMaxFocalPixels);
    K(1, 1) = entry.field("fy").in_range(kMinFocalPixels, kMaxFocalPixels);
    K(0, 2) = entry.field("cx").in_range(-2.0 * kMaxImageSide, 2.0 * kMaxImageSide);
    K(1, 2) = entry.field("cy").in_range(-2.0 * kMaxImageSide, 2.0 * kMaxImageSide);
  } else {
    entry.Fail("an object with 'cam_K' (or fx, fy, cx, cy)");
  }
  // Without a size the depth image gives it; a size is width and height both.
  const bool sized = entry.has("width") || entry.has("height");
  const int width = sized ? entry.field("width").integer(1, kMaxImageSide) : 1;
  const int height = sized ? entry.field("height").integer(1, kMaxImageSide) : 1;
  camera.intrinsics =
      perception::PinholeCamera::FromK(K, width, height, entry.where() + (entry.has("cam_K") ? ".cam_K" : ""));
  if (!sized) camera.intrinsics.width = camera.intrinsics.height = 0;
  if (entry.has("depth_scale")) {
    const internal::JsonView scale = entry.field("depth_scale");
    const double depth_scale = scale.positive();
    if (depth_scale > kMaxDepthScale) scale.Fail("a depth scale > 0 and at most 1000 mm per count");
    camera.depth_metres_per_count = 1e-3 * depth_scale;
  }
  return camera;
}

}  // namespace

BopCamera LoadBopCamera(const std::string& path, const std::string& image_id) {
  const Json json = internal::ReadJsonFile(path);
  const internal::JsonView j(json, path);
  if (!json.is_object()) j.Fail("an object");
  if (j.has("cam_K") || j.has("fx")) return FromEntry(j);
  // Per-image entries keyed by id: the one asked for, or the lowest id.
  std::vector<std::string> ids;
  for (auto it = json.begin(); it != json.end(); ++it) {
    if (it.value().is_object()) ids.push_back(it.key());
  }
  if (ids.empty()) j.Fail("'cam_K' or per-image entries with 'cam_K'", "neither");
  std::string id = image_id;
  if (id.empty()) {
    id = *std::min_element(ids.begin(), ids.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;  // numeric order for numeric ids
    });
  } else if (!j.has(id)) {
    j.Fail("an entry for image id '" + id + "'", "none");
  }
  return FromEntry(j.field(id));
}

}  // namespace bestpick::io
