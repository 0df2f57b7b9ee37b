#pragma once
/// \file
/// One view of a BOP-format dataset (bop.felk.cvut.cz) as a scene: its camera, depth map and colour image by
/// BOP's folder layout, and as candidates the ground truth's instances of one object or a pose estimator's
/// estimates of it (the results CSV).
///
/// The layout, under the split folder DIR (e.g. `ipd/test`), with `_S` the sensor suffix of a multi-sensor dataset
/// (`--sensor photoneo`: `scene_camera_photoneo.json`, `depth_photoneo/`; nothing for a single sensor):
///
///     DIR/<scene, 6 digits>/scene_camera_S.json     cam_K, depth_scale per image id
///                           scene_gt_S.json         the ground truth (bop_poses.hpp)
///                           scene_gt_info_S.json    visib_fract per instance
///                           depth_S/<view, 6 digits>.png   16-bit depth, depth [mm] = count × depth_scale
///                           rgb_S/ or gray_S/<view>.png or .jpg   for pictures only (optional)

#include <limits>
#include <string>

#include "bestpick/io/scene_description.hpp"

namespace bestpick::io {

/// The files of one view. `ground_truth` and `ground_truth_info` are the paths where they belong (they may not
/// exist); `color` is "" when the view has no PNG or JPEG colour or grey image.
struct BopViewFiles {
  std::string scene_folder;
  std::string camera;
  std::string ground_truth;
  std::string ground_truth_info;
  std::string depth;
  std::string color;
};

/// The files of scene `scene`, view `view` of the split folder `dataset`, for `sensor` ("" = one sensor).
/// \throws InputError when the scene folder, its camera file or the view's depth map is missing (naming the path
///         expected), or the sensor name is not letters, digits, '_' or '-'
BopViewFiles FindBopViewFiles(const std::string& dataset, int scene, int view, const std::string& sensor = "");

/// What to make a scene of.
struct BopSceneRequest {
  std::string dataset;  ///< the split folder holding the scene folders
  int scene = 0;
  int view = 0;
  int obj_id = 0;                ///< the object whose instances are the candidates
  std::string sensor;            ///< "" = a single-sensor dataset
  std::string part_path;         ///< the object's mesh (BOP's models/obj_<obj_id, 6 digits>.ply)
  std::string part_unit = "mm";  ///< BOP's models are in millimetres
  /// A results CSV: its estimates of obj_id in this scene and view with score >= min_score are the candidates,
  /// best score first. "" = the ground truth's instances of obj_id with visib_fract >= min_visible, most visible
  /// first (with min_visible 0 the scene_gt_info file may be absent).
  std::string estimates_path;
  double min_score = -std::numeric_limits<double>::infinity();
  double min_visible = 0.5;
  int top = 0;  ///< keep the best `top` candidates; 0 = all that pass (at most kMaxCandidates)
};

/// The default of BopSceneRequest::min_visible: a part less than half visible is mostly under others.
inline constexpr double kDefaultMinVisible = 0.5;

/// The scene of one view: the camera of scene_camera.json's entry for the view with the depth map's size, the
/// depth map (metres per count = depth_scale × 1 mm) and colour image, the part, and the candidates with their
/// poses in metres. Every path in it is absolute (`directory` is empty), so the scene file can be written
/// anywhere. A candidate's id is its index in scene_gt's list of the view (BOP's gt_id) or its line in the
/// results CSV; ground-truth candidates carry their visib_fract. `generator_json` records the request and the
/// counts (`bop`: instances of the object in the view, those that passed, those kept).
/// \throws InputError naming the file and field: every error of FindBopViewFiles, LoadBopCamera,
///         LoadBopGroundTruth, LoadBopVisibleFractions and LoadBopResults; a view missing from a file; no instance
///         or estimate of obj_id in the view, or none that passes the threshold; a scene_gt_info list of another
///         length than scene_gt's; a depth map that is not a 16-bit single-channel PNG, or whose size does not fit
///         cam_K (the principal point more than a quarter of the image from its centre: a map of another
///         resolution); a colour PNG of another size; a missing part file; more than kMaxCandidates candidates
///         without `top`; a bad threshold
SceneDescription SceneFromBop(const BopSceneRequest& request);

}  // namespace bestpick::io
