#pragma once
/// \file
/// The gripper file (JSON, format "bestpick.gripper", version 1); docs/file-formats.md documents its fields.

#include <string>

#include "bestpick/gripper/gripper.hpp"

namespace bestpick::io {

/// \throws InputError naming the file and field path (or line and column for text that is not JSON): missing file,
///         malformed JSON, wrong format or version, a missing or invalid dimension (every length > 0 and at most
///         1 km)
gripper::Gripper LoadGripper(const std::string& path);
/// `where` names the text's origin in errors.
gripper::Gripper GripperFromJson(const std::string& json_text, const std::string& where = "gripper");
std::string GripperToJson(const gripper::Gripper& gripper);
/// Written atomically.
void SaveGripper(const gripper::Gripper& gripper, const std::string& path);

}  // namespace bestpick::io
