#include "bestpick/core/pose.hpp"

#include <sstream>

#include "bestpick/core/error.hpp"
#include "core/json_internal.hpp"

namespace bestpick {

namespace {
std::string Describe(const Eigen::MatrixXd& m) {
  std::ostringstream out;
  out << m.format(Eigen::IOFormat(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]"));
  return out.str();
}
}  // namespace

Eigen::Isometry3d PoseFromPositionQuaternion(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion_xyzw,
                                             const std::string& what) {
  if (!position.allFinite())
    throw InputError(what + ": position must be finite, got " + Describe(position.transpose()));
  if (!quaternion_xyzw.allFinite())
    throw InputError(what + ": quaternion must be finite, got " + Describe(quaternion_xyzw.transpose()));
  const double norm = quaternion_xyzw.norm();
  if (norm < 1e-6)
    throw InputError(what + ": quaternion [x, y, z, w] has (near) zero norm, got " +
                     Describe(quaternion_xyzw.transpose()));
  const Eigen::Quaterniond q(quaternion_xyzw[3] / norm, quaternion_xyzw[0] / norm, quaternion_xyzw[1] / norm,
                             quaternion_xyzw[2] / norm);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = position;
  return pose;
}

Eigen::Isometry3d PoseFromMatrix(const Eigen::Matrix4d& matrix, const std::string& what) {
  if (!matrix.allFinite()) throw InputError(what + ": 4x4 pose must be finite, got " + Describe(matrix));
  const Eigen::RowVector4d last_row = matrix.row(3);
  if ((last_row - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > kRotationTolerance)
    throw InputError(what + ": last row of a 4x4 pose must be [0, 0, 0, 1], got " + Describe(last_row));
  const Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
  const double error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > kRotationTolerance || rotation.determinant() < 0)
    throw InputError(what + ": rotation is not orthonormal with determinant +1 (max |R^T R - I| = " +
                     std::to_string(error) + ", det = " + std::to_string(rotation.determinant()) + ")");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = matrix.topRightCorner<3, 1>();
  return pose;
}

std::string PoseToJson(const Eigen::Isometry3d& pose) { return internal::PoseToJsonValue(pose).dump(); }

Eigen::Isometry3d PoseFromJson(const std::string& json_text, const std::string& what) {
  const internal::Json json = internal::ParseJson(json_text, what);
  return internal::JsonView(json, what).pose();
}

}  // namespace bestpick
