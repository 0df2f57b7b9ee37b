#include "bestpick/io/gripper_json.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/units.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kGripperFormat = "bestpick.gripper";
constexpr int kGripperVersion = 1;

gripper::Gripper GripperFromValue(const Json& json, const std::string& where) {
  const internal::JsonView j(json, where);
  j.RequireFormat(kGripperFormat, kGripperVersion);
  const internal::JsonView type = j.field("type");
  if (type.string() != "parallel") type.Fail("\"parallel\"");
  gripper::ParallelGripperParams p;
  p.name = j.field("name").string();
  // Every dimension in metres within the plausible range, named by its field here (Gripper::Parallel checks the
  // same, in its own words): a finger 2^64 m wide used to hang the sweep.
  const std::string range = FormatLength(gripper::kMinDimension) + " to " + FormatLength(gripper::kMaxDimension);
  const auto dimension = [&range](const internal::JsonView& field) {
    const double x = field.length();
    if (x < gripper::kMinDimension || x > gripper::kMaxDimension) field.Fail("a length of " + range, FormatLength(x));
    return x;
  };
  p.opening = dimension(j.field("opening"));
  const internal::JsonView finger = j.field("finger");
  p.finger_thickness = dimension(finger.field("thickness"));
  p.finger_width = dimension(finger.field("width"));
  p.finger_length = dimension(finger.field("length"));
  const internal::JsonView tip = j.field("tip");
  p.tip = tip.coordinate();
  if (!(p.tip >= gripper::kMinDimension && p.tip < p.finger_length))
    tip.Fail("at least " + FormatLength(gripper::kMinDimension) + " and shorter than finger.length (" +
                 FormatLength(p.finger_length) + ")",
             FormatLength(p.tip));
  const internal::JsonView palm_size = j.field("palm").field("size");
  palm_size.array(3, 3);
  p.palm_size = {dimension(palm_size.at(0)), dimension(palm_size.at(1)), dimension(palm_size.at(2))};
  if (p.palm_size.x() < p.opening + 2 * p.finger_thickness - 1e-12)
    palm_size.at(0).Fail("at least opening + 2 × finger.thickness = " +
                             FormatLength(p.opening + 2 * p.finger_thickness) + " (the palm spans the open fingers)",
                         FormatLength(p.palm_size.x()));
  // Optional: the flange-to-tool-centre-point offset of the robot's mounting.
  if (j.has("flange_from_tcp")) p.flange_from_tcp = j.field("flange_from_tcp").pose();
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
  j["format"] = kGripperFormat;
  j["version"] = kGripperVersion;
  j["name"] = p.name;
  j["type"] = "parallel";
  j["opening"] = p.opening;
  j["finger"] = {{"thickness", p.finger_thickness}, {"width", p.finger_width}, {"length", p.finger_length}};
  j["tip"] = p.tip;
  j["palm"] = {{"size", internal::VectorToJson(p.palm_size)}};
  if (p.flange_from_tcp) j["flange_from_tcp"] = internal::PoseToJsonValue(*p.flange_from_tcp);
  return internal::DumpJson(j);
}

void SaveGripper(const gripper::Gripper& gripper, const std::string& path) {
  WriteFileAtomic(path, GripperToJson(gripper));
}

}  // namespace bestpick::io
