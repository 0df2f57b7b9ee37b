#include "bestpick/gripper/gripper.hpp"

#include <cmath>
#include <cstdio>

#include "bestpick/core/error.hpp"
#include "bestpick/core/units.hpp"

namespace bestpick::gripper {

namespace {
// A plausible gripper dimension: finite and within [kMinDimension, kMaxDimension]. Values outside are typing or unit
// errors (a micrometre finger, a kilometre palm), and a finger of 1e30 m would make the grid and the BVH queries
// loop for ever.
void CheckDimension(double value, const std::string& name) {
  if (!std::isfinite(value) || value < kMinDimension || value > kMaxDimension)
    throw InputError("gripper: " + name + " must be between " + FormatLength(kMinDimension) + " and " +
                     FormatLength(kMaxDimension) + ", got " + FormatLength(value));
}
}  // namespace

Clearance Clearance::Level(int level) {
  Clearance c;
  switch (level) {
    case 1: c.finger_scale = {1.0, 1.0, 1.0}; break;
    case 2: c.finger_scale = {1.2, 1.2, 1.035}; break;
    case 3: c.finger_scale = {1.4, 1.4, 1.07}; break;
    default: throw InputError("clearance level: expected 1, 2 or 3, got " + std::to_string(level));
  }
  return c;
}

Clearance Clearance::Margin(double margin) {
  if (!std::isfinite(margin) || margin < 0)
    throw InputError("clearance margin must be finite and >= 0 [m], got " + std::to_string(margin));
  Clearance c;
  c.margin = margin;
  return c;
}

Gripper Gripper::Parallel(const ParallelGripperParams& p) {
  CheckDimension(p.opening, "opening");
  CheckDimension(p.finger_thickness, "finger thickness");
  CheckDimension(p.finger_width, "finger width");
  CheckDimension(p.finger_length, "finger length");
  CheckDimension(p.palm_size.x(), "palm size x");
  CheckDimension(p.palm_size.y(), "palm size y");
  CheckDimension(p.palm_size.z(), "palm size z");
  // The fingertips must pass the contact plane, or the pads touch the part only at their very edge.
  if (!std::isfinite(p.tip) || p.tip < kMinDimension || p.tip >= p.finger_length)
    throw InputError("gripper: tip must be at least " + FormatLength(kMinDimension) +
                     " and shorter than the finger length (" + FormatLength(p.finger_length) + "), got " +
                     FormatLength(p.tip));
  if (p.palm_size.x() < p.opening + 2 * p.finger_thickness - 1e-12)  // tolerance: 0.1 + 2 × 0.01 > 0.12 in doubles
    throw InputError("gripper: palm size x (" + std::to_string(p.palm_size.x()) +
                     ") must span the open fingers, opening + 2 × finger thickness = " +
                     std::to_string(p.opening + 2 * p.finger_thickness));
  return Gripper(p);
}

Gripper Gripper::Default() {
  ParallelGripperParams p;
  p.name = "default-parallel-80mm";
  return Parallel(p);
}

Box Gripper::Finger(int side, const Clearance& clearance) const {
  if (side != 1 && side != -1) throw InputError("finger side must be +1 or -1, got " + std::to_string(side));
  if (!clearance.finger_scale.allFinite() || (clearance.finger_scale.array() <= 0).any() ||
      !std::isfinite(clearance.margin) || clearance.margin < 0)
    throw InputError("clearance: finger scales must be finite and > 0 and the margin finite and >= 0");
  const auto& p = params_;
  Box box;
  box.name = side > 0 ? "finger+x" : "finger-x";
  const Eigen::Vector3d size(p.finger_thickness, p.finger_width, p.finger_length);
  box.size = size.cwiseProduct(clearance.finger_scale) + Eigen::Vector3d::Constant(2 * clearance.margin);
  box.X_GB = Eigen::Isometry3d::Identity();
  box.X_GB.translation() = Eigen::Vector3d(side * (p.opening + p.finger_thickness) / 2, 0, p.tip - p.finger_length / 2);
  return box;
}

Box Gripper::Palm() const {
  const auto& p = params_;
  Box box;
  box.name = "palm";
  box.size = p.palm_size;
  box.X_GB = Eigen::Isometry3d::Identity();
  box.X_GB.translation() = Eigen::Vector3d(0, 0, p.tip - p.finger_length - p.palm_size.z() / 2);
  return box;
}

std::vector<Box> Gripper::Bodies(const Clearance& clearance) const {
  return {Finger(+1, clearance), Finger(-1, clearance), Palm()};
}

}  // namespace bestpick::gripper
