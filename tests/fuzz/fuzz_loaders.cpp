#include "fuzz_loaders.hpp"

#include <cxxabi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <typeinfo>

#include <opencv2/core/utils/logger.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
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

namespace bestpick::fuzz {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Violation(const std::string& target, const std::string& what) {
  std::fprintf(stderr, "\n==bestpick-fuzz== %s: contract violated: %s\n", target.c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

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

// This process's scratch folder: $BESTPICK_FUZZ_SCRATCH (or /dev/shm, else the temp folder) / bestpick-fuzz-<pid>.
// In memory, since every input is written once; per process, since two targets run at a time.
const fs::path& ScratchFolder() {
  static const fs::path folder = [] {
    const char* base = std::getenv("BESTPICK_FUZZ_SCRATCH");
    fs::path root = base != nullptr ? fs::path(base) : fs::path("/dev/shm");
    std::error_code ec;
    if (!fs::is_directory(root, ec)) root = fs::temp_directory_path();
    fs::path dir = root / ("bestpick-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
  }();
  return folder;
}

void RemoveScratchFolder() {
  std::error_code ec;
  fs::remove_all(ScratchFolder(), ec);
}

// BESTPICK_FUZZ_VERBOSE=1 prints each input's outcome (to check that the seeds load, or to read a refusal).
bool Verbose() {
  static const bool verbose = std::getenv("BESTPICK_FUZZ_VERBOSE") != nullptr;
  return verbose;
}

std::string Demangled(const char* name) {
  int status = 0;
  char* text = abi::__cxa_demangle(name, nullptr, nullptr, &status);
  std::string out = status == 0 && text != nullptr ? text : name;
  std::free(text);
  return out;
}

}  // namespace

void Initialize(const std::string& target) {
  if (Loaders().count(target) == 0) Violation(target, "no such target (see tests/fuzz/targets.txt)");
  // Thousands of inputs a second: warnings about them would drown the fuzzer's own output.
  SetLogHandler([](LogLevel, const std::string&) {});
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  ScratchFolder();
  std::atexit(RemoveScratchFolder);
}

void CheckLoader(const std::string& target, const std::string& extension, const std::uint8_t* data, std::size_t size) {
  const std::string path = (ScratchFolder() / ("input" + extension)).string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) Violation(target, "cannot write the scratch file " + path);
  }
  try {
    Loaders().at(target)(target, path);
    if (Verbose()) std::fprintf(stderr, "==bestpick-fuzz== %s: accepted\n", target.c_str());
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (Verbose()) std::fprintf(stderr, "==bestpick-fuzz== %s: refused: %s\n", target.c_str(), e.what());
    if (message.empty()) Violation(target, "an InputError without a message");
    if (message.find('\n') != std::string::npos)
      Violation(target, "an InputError message of more than one line:\n" + message);
  } catch (const std::exception& e) {
    Violation(target, "a " + Demangled(typeid(e).name()) + " escaped, not an InputError: " + e.what());
  } catch (...) {
    Violation(target, "an exception that is not a std::exception escaped");
  }
}

}  // namespace bestpick::fuzz
