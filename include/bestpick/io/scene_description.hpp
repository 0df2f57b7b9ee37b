#pragma once
/// \file
/// One bin-picking cycle's input (the online stage's `scene.json`): the camera, the images, the candidate poses
/// from the vision system, the bin, and for synthetic scenes the ground truth.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/disparity.hpp"
#include "bestpick/pile/bin.hpp"

namespace bestpick::io {

using perception::SgbmParameters;
using perception::StereoCamera;
using pile::Bin;

/// A part the vision system localised.
struct SceneCandidate {
  int id = 0;
  Eigen::Isometry3d camera_from_part = Eigen::Isometry3d::Identity();  ///< as estimated (possibly noisy)
  int part_index = -1;  ///< synthetic scenes: index into `world_from_parts`; −1 when unknown
  double visible_fraction = std::numeric_limits<double>::quiet_NaN();  ///< NaN when unknown
};

/// The most candidates a scene may list: the clear-pick sweep checks every candidate's grasps against every part of
/// the pile, so its time grows with the square of the count (about 11 s at 500, 41 s at 1000 on 2 cores).
inline constexpr int kMaxCandidates = 500;

struct SceneDescription {
  /// The folder relative paths are resolved against (the scene file's folder; empty = the working folder).
  std::string directory;

  std::string part_path;  ///< the part mesh, optional ("" = given separately)
  std::string part_unit = "m";

  /// The (left) camera: intrinsics, baseline (used only with a stereo pair) and pose in the world frame.
  StereoCamera camera;
  /// Whether the scene gives the camera's pose (camera.world_from_camera, e.g. the hand-eye calibration): picks.json
  /// then gives the picks in the world frame too.
  bool camera_pose_given = false;

  std::string left_path, right_path;  ///< the rectified stereo pair, optional
  std::string calibration_path;       ///< OpenCV FileStorage calibration of the pair, optional
  std::string depth_path;             ///< uint16 depth PNG, optional
  std::string color_path;             ///< a colour or grey image of the camera's view, for pictures only, optional
  double depth_metres_per_count = 1e-4;
  SgbmParameters stereo;

  std::optional<Bin> bin;  ///< in the world frame
  std::vector<SceneCandidate> candidates;

  /// Synthetic scenes: the true pose of every part (drop order), world frame; empty for a real scene.
  std::vector<Eigen::Isometry3d> world_from_parts;
  /// Free-form provenance (JSON text of an object): the command, the seed, the noise.
  std::string generator_json = "{}";

  /// Whether the camera's pose is known: given in the file, or set to anything but the identity.
  bool HasCameraPose() const;
  /// `path` resolved against `directory` unless it is absolute or empty.
  std::string Resolve(const std::string& path) const;
  /// The true camera-frame pose of candidate i. \throws InputError when its part index is unknown
  Eigen::Isometry3d TrueCameraFromPart(int candidate) const;
};

}  // namespace bestpick::io
