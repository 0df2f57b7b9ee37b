#include "bestpick/io/scene_description.hpp"

#include <filesystem>

#include "bestpick/core/error.hpp"

namespace bestpick::io {

bool SceneDescription::HasCameraPose() const {
  return camera_pose_given || camera.world_from_left.matrix() != Eigen::Matrix4d::Identity();
}

std::string SceneDescription::Resolve(const std::string& path) const {
  if (path.empty() || directory.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(directory) / path).string();
}

Eigen::Isometry3d SceneDescription::TrueCameraFromPart(int candidate) const {
  if (candidate < 0 || candidate >= static_cast<int>(candidates.size())) {
    throw InputError("scene: no candidate " + std::to_string(candidate));
  }
  const int part = candidates[candidate].part_index;
  if (part < 0 || part >= static_cast<int>(world_from_parts.size())) {
    throw InputError("scene: candidate " + std::to_string(candidate) + " has no ground-truth part");
  }
  return camera.world_from_left.inverse() * world_from_parts[part];
}

}  // namespace bestpick::io
