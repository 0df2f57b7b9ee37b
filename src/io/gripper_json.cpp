#include "bestpick/io/gripper_json.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kFormat = "bestpick.gripper";
constexpr int kVersion = 1;

gripper::Gripper GripperFromValue(const Json& j, const std::string& where) {
  internal::RequireFormat(j, kFormat, kVersion, where);
  const std::string type = internal::RequireString(j, "type", where);
  if (type != "parallel")
    throw InputError(internal::FieldPath(where, "type") + ": expected 'parallel', got '" + type + "'");
  gripper::ParallelGripperParams p;
  p.name = internal::RequireString(j, "name", where);
  p.opening = internal::RequirePositive(j, "opening", where);
  const Json& finger = internal::RequireField(j, "finger", where);
  const std::string finger_where = where + ": finger";
  p.finger_thickness = internal::RequirePositive(finger, "thickness", finger_where);
  p.finger_width = internal::RequirePositive(finger, "width", finger_where);
  p.finger_length = internal::RequirePositive(finger, "length", finger_where);
  p.tip = internal::RequireNumber(j, "tip", where);
  p.palm_size = internal::RequireVector(internal::RequireField(j, "palm", where), "size", 3, where + ": palm");
  try {
    return gripper::Gripper::Parallel(p);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}
}  // namespace

gripper::Gripper GripperFromJson(const std::string& json_text, const std::string& where) {
  return GripperFromValue(internal::ParseJson(json_text, where), where);
}

gripper::Gripper LoadGripper(const std::string& path) { return GripperFromValue(internal::ReadJsonFile(path), path); }

std::string GripperToJson(const gripper::Gripper& g) {
  const auto& p = g.params();
  Json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["name"] = p.name;
  j["type"] = "parallel";
  j["opening"] = p.opening;
  j["finger"] = {{"thickness", p.finger_thickness}, {"width", p.finger_width}, {"length", p.finger_length}};
  j["tip"] = p.tip;
  j["palm"] = {{"size", internal::VectorToJson(p.palm_size)}};
  return internal::DumpJson(j);
}

void SaveGripper(const gripper::Gripper& gripper, const std::string& path) {
  WriteFileAtomic(path, GripperToJson(gripper));
}

}  // namespace bestpick::io
