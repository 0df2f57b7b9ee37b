#include "bestpick/io/gripper_json.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kFormat = "bestpick.gripper";
constexpr int kVersion = 1;

gripper::Gripper GripperFromValue(const Json& json, const std::string& where) {
  const internal::JsonView j(json, where);
  j.RequireFormat(kFormat, kVersion);
  const internal::JsonView type = j.field("type");
  if (type.string() != "parallel") type.Fail("\"parallel\"");
  gripper::ParallelGripperParams p;
  p.name = j.field("name").string();
  // Every dimension in metres, at most kMaxCoordinate: a finger 2^64 m wide used to hang the sweep.
  p.opening = j.field("opening").length();
  const internal::JsonView finger = j.field("finger");
  p.finger_thickness = finger.field("thickness").length();
  p.finger_width = finger.field("width").length();
  p.finger_length = finger.field("length").length();
  p.tip = j.field("tip").coordinate();
  const internal::JsonView palm_size = j.field("palm").field("size");
  palm_size.array(3, 3);
  p.palm_size = {palm_size.at(0).length(), palm_size.at(1).length(), palm_size.at(2).length()};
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
