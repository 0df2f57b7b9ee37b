#pragma once
/// \file
/// The two-fingered parallel gripper (docs/concepts.md, "The gripper") as boxes in the gripper frame g, and the
/// clearance levels of Table 4.6 of the paper.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace bestpick::gripper {

/// A box body: full side lengths [m] and the pose of its centre in frame g.
struct Box {
  std::string name;
  Eigen::Vector3d size;
  Eigen::Isometry3d X_GB;
};

/// The plausible range of every gripper dimension [m] (the opening, the finger's sizes, the tip, the palm's sizes):
/// 0.1 mm to 10 m. Gripper::Parallel refuses values outside it.
inline constexpr double kMinDimension = 1e-4;
inline constexpr double kMaxDimension = 10.0;

/// Dimensions [m] of a parametric parallel gripper (docs/concepts.md, "The gripper"). Frame g: origin at the
/// centre of Ψ_g, x the pinch direction, z the approach direction (palm → fingertips).
struct ParallelGripperParams {
  std::string name = "parallel";
  double opening = 0.080;                          ///< w: distance between the inner finger faces, fully open
  double finger_thickness = 0.010;                 ///< t: along x
  double finger_width = 0.020;                     ///< b: along y (the finger-pad width; Ψ_g is w × b)
  double finger_length = 0.045;                    ///< L: along z
  double tip = 0.005;                              ///< the fingertips end at z = +tip, past Ψ_g
  Eigen::Vector3d palm_size{0.120, 0.040, 0.030};  ///< palm box behind the fingers (x, y, z)
  /// The pose of Ψ_g (the tool centre point, frame g) in the robot's flange frame, when known: picks.json then gives
  /// the flange pose a controller commands. It changes no grasp and is not part of the content hash.
  std::optional<Eigen::Isometry3d> flange_from_tcp;
};

/// How much to enlarge the fingers for clearance (docs/concepts.md, "Clearance levels"): each finger's size is
/// scaled by `finger_scale` about the finger's own centre, then grown by `margin` on every side. The palm is not
/// enlarged.
struct Clearance {
  Eigen::Vector3d finger_scale{1, 1, 1};
  double margin = 0;  ///< [m], >= 0

  /// Table 4.6 of the paper: level 1 = (1, 1, 1), 2 = (1.2, 1.2, 1.035), 3 = (1.4, 1.4, 1.07).
  /// \throws InputError for a level other than 1, 2, 3
  static Clearance Level(int level);
  /// An absolute margin [m] on every side of each finger. \throws InputError unless finite and >= 0
  static Clearance Margin(double margin);
};

/// A parallel two-finger gripper. Immutable; cheap to copy.
class Gripper {
 public:
  /// \throws InputError naming the first dimension outside [kMinDimension, kMaxDimension], a tip not shorter than
  ///         the fingers, or a palm narrower than the open fingers
  static Gripper Parallel(const ParallelGripperParams& params);
  /// The default gripper, sized for the demo con-rod: an 80 mm opening (also `data/grippers/default.json`).
  static Gripper Default();

  const ParallelGripperParams& params() const { return params_; }
  const std::string& name() const { return params_.name; }
  double opening() const { return params_.opening; }
  /// Ψ_g: the w × b rectangle between the open fingers in the plane z = 0 (half sizes along x and y).
  Eigen::Vector2d psi_half_extents() const { return {params_.opening / 2, params_.finger_width / 2}; }

  /// The finger on the +x side (side = +1) or the −x side (side = −1) of the fully opened gripper.
  Box Finger(int side, const Clearance& clearance = {}) const;
  Box Palm() const;
  /// Fingers (+x, −x) then the palm, fully open, fingers enlarged by `clearance`.
  std::vector<Box> Bodies(const Clearance& clearance = {}) const;

 private:
  explicit Gripper(ParallelGripperParams params) : params_(std::move(params)) {}
  ParallelGripperParams params_;
};

}  // namespace bestpick::gripper
