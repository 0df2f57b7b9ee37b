#include "fuzz_loaders.hpp"

#include <functional>
#include <map>

#include <opencv2/core/utils/logger.hpp>

#include "bestpick/io/bop_camera.hpp"
#include "bestpick/io/bop_poses.hpp"
#include "bestpick/io/grasp_set_json.hpp"
#include "bestpick/io/gripper_json.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/perception/image.hpp"
#include "fuzz_contract.hpp"

namespace bestpick::fuzz {
namespace {

// A returned mesh must be usable: finite vertices, every corner an index of one.
void CheckMesh(const std::string& target, const mesh::TriangleMesh& m) {
  if (!m.vertices().allFinite()) Violation(target, "the mesh has a non-finite vertex");
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (m.faces()(f, c) < 0 || m.faces()(f, c) >= m.num_vertices())
        Violation(target, "face " + std::to_string(f) + " refers to vertex " + std::to_string(m.faces()(f, c)));
}

using Loader = std::function<void(const std::string& target, const std::string& path)>;

// Every loader as the public API offers it, on a file (as users call them), by target name.
const std::map<std::string, Loader>& Loaders() {
  static const auto* const loaders = [] {
    const Loader load_mesh = [](const std::string& target, const std::string& path) {
      CheckMesh(target, mesh::LoadMesh(path));
    };
    return new std::map<std::string, Loader>{
        {"mesh_ply", load_mesh},
        {"mesh_stl", load_mesh},
        {"mesh_obj", load_mesh},
        {"mesh_off", load_mesh},
        {"mesh_dae", load_mesh},  // through assimp, as every extension without a reader of our own
        {"wireframe", [](const std::string&, const std::string& path) { io::LoadWireframe(path); }},
        {"gripper", [](const std::string&, const std::string& path) { io::LoadGripper(path); }},
        {"grasp_set", [](const std::string&, const std::string& path) { io::LoadGraspSet(path); }},
        {"grasp_poses", [](const std::string&, const std::string& path) { io::LoadGraspPoses(path); }},
        {"scene", [](const std::string&, const std::string& path) { io::LoadScene(path); }},
        {"bop_camera", [](const std::string&, const std::string& path) { io::LoadBopCamera(path); }},
        {"bop_ground_truth", [](const std::string&, const std::string& path) { io::LoadBopGroundTruth(path); }},
        {"bop_gt_info", [](const std::string&, const std::string& path) { io::LoadBopVisibleFractions(path); }},
        {"bop_results", [](const std::string&, const std::string& path) { io::LoadBopResults(path); }},
        {"calibration", [](const std::string&, const std::string& path) { io::LoadStereoCalibration(path); }},
        {"depth_png", [](const std::string&, const std::string& path) { io::ReadDepthPng(path); }},
        {"gray_image", [](const std::string&, const std::string& path) { io::ReadGrayImage(path); }},
    };
  }();
  return *loaders;
}

}  // namespace

void Initialize(const std::string& target) {
  if (Loaders().count(target) == 0) Violation(target, "no such target (see tests/fuzz/targets.txt)");
  InitializeContract();
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
}

void CheckLoader(const std::string& target, const std::string& extension, const std::uint8_t* data, std::size_t size) {
  const std::string path = SaveScratchInput(target, extension, data, size);
  CheckContract(target, [&] { Loaders().at(target)(target, path); });
}

}  // namespace bestpick::fuzz
