#pragma once
// What the online benchmarks (picks, cycle) share: the demo con-rod, the default gripper, the con-rod's grasp set
// generated once, and the shipped demo pile's scene file.

#include <optional>
#include <string>

#include "bench.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::bench {

struct DemoPicksData {
  std::string scene_path;
  mesh::TriangleMesh part;
  gripper::Gripper gripper;
  quality::GraspSet grasps;
};

/// nullopt (after printing a line saying so) when `options.data_dir` has no demo pile.
std::optional<DemoPicksData> LoadDemoPicksData(const BenchOptions& options);

}  // namespace bestpick::bench
