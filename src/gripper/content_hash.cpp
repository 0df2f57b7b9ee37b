#include "bestpick/gripper/content_hash.hpp"

#include "bestpick/core/content_hash.hpp"
#include "core/json_internal.hpp"

namespace bestpick::gripper {

std::string ComputeContentHash(const Gripper& gripper) {
  // Frozen: these are the bytes io::GripperToJson wrote for format version 1 (two-space indent, fields in this order,
  // shortest round-trip numbers), the hashes of every grasp file written so far. Do not follow the file format here.
  const ParallelGripperParams& p = gripper.params();
  internal::Json j;
  j["format"] = "bestpick.gripper";
  j["version"] = 1;
  j["name"] = p.name;
  j["type"] = "parallel";
  j["opening"] = p.opening;
  j["finger"] = {{"thickness", p.finger_thickness}, {"width", p.finger_width}, {"length", p.finger_length}};
  j["tip"] = p.tip;
  j["palm"] = {{"size", internal::Json::array({p.palm_size.x(), p.palm_size.y(), p.palm_size.z()})}};
  return ContentHashOfBytes(j.dump(2) + "\n");
}

}  // namespace bestpick::gripper
