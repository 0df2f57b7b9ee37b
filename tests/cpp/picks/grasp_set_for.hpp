#pragma once
// The picks tests' grasp sets: given grasps, made for `part` and the default gripper (so the hash checks pass).

#include <utility>
#include <vector>

#include "bestpick/gripper/gripper.hpp"
#include "bestpick/quality/generate.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::testing {

inline quality::GraspSet GraspSetFor(const mesh::TriangleMesh& part, std::vector<quality::Grasp> grasps) {
  quality::GraspSet set;
  set.part_hash = quality::ContentHash(part);
  set.gripper_hash = quality::ContentHash(gripper::Gripper::Default());
  set.grasps = std::move(grasps);
  return set;
}

}  // namespace bestpick::testing
