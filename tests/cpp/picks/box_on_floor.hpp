#pragma once
// The picks tests' synthetic scene: a 40 × 40 × 20 mm box lying on a measured floor 1 m below the camera, its
// centre on the optical axis, and grasps on it from above.

#include <cmath>
#include <vector>

#include "bestpick/mesh/part_model.hpp"
#include "bestpick/perception/camera.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bestpick/quality/grasp_set.hpp"
#include "test_util.hpp"

namespace bestpick::testing {

inline constexpr double kFloor = 1.0;  // the floor's depth [m]

/// The box, [0, 0.04]² × [0, 0.02], lying on its big face.
inline const mesh::TriangleMesh& BoxPart() {
  static const mesh::TriangleMesh part = MakeBox(0.04, 0.04, 0.02);
  return part;
}

inline perception::StereoCamera FloorCamera() {
  perception::StereoCamera camera;
  camera.intrinsics = perception::PinholeCamera{160, 120, 400.0, 400.0, 79.5, 59.5};
  return camera;
}

/// The box's pose: part z up towards the camera, its bottom on the floor, its centre on the optical axis.
inline Eigen::Isometry3d CameraFromBox() {
  Eigen::Isometry3d camera_from_part = Eigen::Isometry3d::Identity();
  camera_from_part.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  camera_from_part.translation() = Eigen::Vector3d(-0.02, 0.02, kFloor);
  return camera_from_part;
}

/// The pile model of the depth map of the floor and the box's top where it lies, with `candidates` as instances.
inline pile::PileModel BoxOnMeasuredFloor(const mesh::PartModel& model,
                                          const std::vector<Eigen::Isometry3d>& candidates) {
  const perception::StereoCamera camera = FloorCamera();
  perception::ImageF depth = perception::ImageF::Constant(120, 160, static_cast<float>(kFloor));
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      const Eigen::Vector3d p = camera.intrinsics.PixelRay(u, v) * (kFloor - 0.02);
      if (std::abs(p.x()) < 0.02 && std::abs(p.y()) < 0.02) depth(v, u) = static_cast<float>(kFloor - 0.02);
    }
  }
  pile::PileOptions options;
  options.downsample = 2;
  return pile::PileModel::FromDepth(depth, camera, candidates, &model, std::nullopt, options);
}

/// A grasp from above (approach = part −z) pinching along part x (turned by `yaw` about the approach), its centre
/// `height` above the box's bottom. The default gripper's open fingers then span part x in [-0.03, -0.02] and
/// [0.06, 0.07] (yaw 0); their tips end 5 mm below the centre.
inline quality::Grasp FromAbove(int id, double height, double Q, double yaw = 0) {
  quality::Grasp g;
  g.id = id;
  g.X_PG = Eigen::Translation3d(0.02, 0.02, height) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::Isometry3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  g.q = g.Q = Q;
  g.r = 1;
  return g;
}

}  // namespace bestpick::testing
