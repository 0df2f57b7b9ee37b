#pragma once
/// \file
/// The grasp set file (JSON, format "bestpick.grasps", version 1) and the grasp pose file (format
/// "bestpick.grasp_poses", version 1) of given grasps such as the nominal set. docs/file-formats.md documents both.

#include <string>
#include <vector>

#include "bestpick/quality/generate.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::io {

/// \throws InputError "<file>: <field path>: expected …, got …" (or "<file>: line L, column C: …" for text that is
///         not JSON: a syntax error, invalid UTF-8, nesting deeper than 64 levels, a file above 256 MiB): a missing
///         file, a wrong format or version, a missing or mistyped field, a number beyond a double, an integer out of
///         range, a pose whose quaternion is not unit (within 1e-6), a position or contact point beyond 1 km, a
///         contact normal that is not unit (within 1e-3), contacts whose points and normals differ in number, a part
///         unit other than m, cm, mm, inch, an empty or malformed part or gripper hash ("fnv1a64:" + 16 hex
///         digits), cone edges outside 3..1024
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
