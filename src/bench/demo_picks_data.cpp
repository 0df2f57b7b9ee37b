#include "demo_picks_data.hpp"

#include <filesystem>

#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/quality/generate.hpp"

namespace bestpick::bench {

std::optional<DemoPicksData> LoadDemoPicksData(const BenchOptions& options) {
  DemoPicksData data{options.data_dir + "/demo_pile/scene.json", {}, gripper::Gripper::Default(), {}};
  if (!std::filesystem::exists(data.scene_path)) {
    PrintLine("(no " + data.scene_path + ": skipped)");
    return std::nullopt;
  }
  data.part = mesh::LoadMesh(options.data_dir + "/conrod/conrod.ply", "m");
  data.grasps =
      quality::GenerateGrasps(data.part, io::LoadWireframe(options.data_dir + "/conrod/wireframe.json"), data.gripper);
  return data;
}

}  // namespace bestpick::bench
