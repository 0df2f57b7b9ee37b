#pragma once
/// \file
/// The grasp set file (JSON, format "bestpick.grasps", version 1) and the grasp pose file (format
/// "bestpick.grasp_poses", version 1) of given grasps such as the nominal set. The README documents both.

#include <string>
#include <vector>

#include "bestpick/quality/generate.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::io {

/// \throws InputError naming the file and field: a missing file, malformed or truncated JSON, a wrong format or
///         version, a missing or mistyped field, a pose whose quaternion is not unit (within 1e-6), contacts whose
///         points and normals differ in number
quality::GraspSet LoadGraspSet(const std::string& path);
quality::GraspSet GraspSetFromJson(const std::string& json_text, const std::string& where = "grasp set");
std::string GraspSetToJson(const quality::GraspSet& set);
/// Written atomically.
void SaveGraspSet(const quality::GraspSet& set, const std::string& path);

/// Named grasp poses {"format": "bestpick.grasp_poses", "version": 1, "poses": [{"name", "pose"}]}.
std::vector<quality::GraspPose> LoadGraspPoses(const std::string& path);
std::string GraspPosesToJson(const std::vector<quality::GraspPose>& poses);
void SaveGraspPoses(const std::vector<quality::GraspPose>& poses, const std::string& path);

}  // namespace bestpick::io
