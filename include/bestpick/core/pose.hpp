#pragma once
/// \file
/// Rigid poses aHb (docs/concepts.md, "Frames and poses"): checked construction and the JSON form
/// `{"position": [x, y, z], "quaternion": [x, y, z, w]}` (ROS order, metres).

#include <string>

#include <Eigen/Geometry>

namespace bestpick {

/// Tolerance of the orthonormality check of an input rotation matrix (max |RᵀR − I|).
inline constexpr double kRotationTolerance = 1e-6;

/// A pose from a position and a quaternion (x, y, z, w), normalised first.
/// \param what names the input in the error message (a file and field)
/// \throws InputError on a non-finite value or a quaternion of (near) zero norm
Eigen::Isometry3d PoseFromPositionQuaternion(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion_xyzw,
                                             const std::string& what = "pose");

/// A pose from a 4 × 4 homogeneous matrix.
/// \throws InputError unless the values are finite, the rotation is orthonormal with determinant +1 (within
/// kRotationTolerance) and the last row is (0, 0, 0, 1)
Eigen::Isometry3d PoseFromMatrix(const Eigen::Matrix4d& matrix, const std::string& what = "pose");

/// The JSON text of a pose (full double precision, so that it reads back to the same pose up to the quaternion's
/// rounding).
std::string PoseToJson(const Eigen::Isometry3d& pose);

/// Parses the JSON form of a pose. \throws InputError naming `what` on malformed JSON, a missing or mistyped
/// field, or an invalid rotation.
Eigen::Isometry3d PoseFromJson(const std::string& json_text, const std::string& what = "pose");

}  // namespace bestpick
