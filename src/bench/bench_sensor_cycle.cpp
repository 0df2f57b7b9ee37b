// The cycle on real sensors' data, each beside its baseline in the same run:
// - stereo: the demo pile's cycle (`bestpick pick` total: RunCycle and picks.json) with SGBM on the pyramid level
//   of the model's grid, and at full resolution, against OpenCV's SGBM alone on the full-resolution pair;
// - depth: the cycle on a rendered 2064 × 1544 depth-sensor map of the demo pile (a Photoneo-like camera,
//   fx = 2600 px), against OpenCV decoding that PNG (cv::imread), and the cycle on the demo's 640 × 480 map.
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bench.hpp"
#include "bestpick/cycle/run_cycle.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/synth/render.hpp"
#include "demo_picks_data.hpp"

namespace bestpick::bench {
namespace {

// One cycle as `bestpick pick` runs it (RunCycle, then the picks file), to be timed beside its baseline; what
// the last run found, for the table.
class CycleRun {
 public:
  CycleRun(std::string scene_path, const DemoPicksData& demo, const mesh::PartModel& model, cycle::CycleOptions options)
      : scene_path_(std::move(scene_path)), demo_(demo), model_(model), options_(std::move(options)) {}
  ~CycleRun() {
    std::error_code ignored;
    std::filesystem::remove(out_, ignored);
  }

  void operator()() {
    const cycle::CycleResult result = cycle::RunCycle(scene_path_, demo_.grasps, demo_.gripper, options_, &model_);
    const auto written = std::chrono::steady_clock::now();
    cycle::SaveCycle(result, options_, demo_.grasps, "(generated)", out_);
    stages_ = result.stages;
    stages_.emplace_back("write picks.json",
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - written).count());
    picks_ = result.picks.picks.size();
    grid_width_ = static_cast<int>(result.pile.surface().depth().cols());
    grid_height_ = static_cast<int>(result.pile.surface().depth().rows());
  }

  void Print(const std::string& what, double seconds, double baseline, const char* target) const {
    PrintRow(what, seconds,
             Format("%.0f clear picks, %.0f x %.0f grid; ", static_cast<double>(picks_), grid_width_, grid_height_) +
                 Format("%.2fx the baseline; ", seconds / baseline) + target);
    for (const auto& [stage, time] : stages_) PrintRow("  " + stage, time);
  }

 private:
  std::string scene_path_;
  const DemoPicksData& demo_;
  const mesh::PartModel& model_;
  cycle::CycleOptions options_;
  std::string out_ = (std::filesystem::temp_directory_path() / "bestpick-bench-sensor-picks.json").string();
  pile::StageTimes stages_;
  size_t picks_ = 0;
  int grid_width_ = 0, grid_height_ = 0;
};

cv::Mat ReadGrey(const std::string& path) { return cv::imread(path, cv::IMREAD_GRAYSCALE); }

void BenchStereoAtModelResolution(const DemoPicksData& demo, const mesh::PartModel& model, int repeats) {
  const io::SceneDescription scene = io::LoadScene(demo.scene_path);
  const cv::Mat left = ReadGrey(scene.Resolve(scene.left_path)), right = ReadGrey(scene.Resolve(scene.right_path));
  const perception::SgbmParameters& p = scene.stereo;
  const auto sgbm = [&] {
    const cv::Ptr<cv::StereoSGBM> matcher =
        cv::StereoSGBM::create(p.min_disparity, p.num_disparities, p.block_size, 8 * p.block_size * p.block_size,
                               32 * p.block_size * p.block_size, p.disp12_max_diff, p.pre_filter_cap,
                               p.uniqueness_ratio, p.speckle_window_size, p.speckle_range, cv::StereoSGBM::MODE_SGBM);
    cv::Mat disparity;
    matcher->compute(left, right, disparity);
  };
  cycle::CycleOptions model_level;
  model_level.pile.stereo_level = -1;  // the level of the grid
  cycle::CycleOptions full;
  full.pile.stereo_level = 0;
  CycleRun model_cycle(demo.scene_path, demo, model, model_level), full_cycle(demo.scene_path, demo, model, full);
  const std::vector<double> seconds =
      AlternatingMedianSeconds({sgbm, std::ref(model_cycle), std::ref(full_cycle)}, repeats);
  PrintRow("stereo: OpenCV SGBM alone on the full 640 x 480 pair (the baseline)", seconds[0]);
  model_cycle.Print("stereo cycle, SGBM at the model's resolution (--stereo-level auto), eta auto", seconds[1],
                    seconds[0], "target <= 1.0x");
  full_cycle.Print("stereo cycle, SGBM at full resolution", seconds[2], seconds[0], "(the default)");
}

// The demo pile seen by a 2064 × 1544 depth sensor at the stereo head's pose: its PNG and a depth-only scene.
std::string WriteSensorScene(const DemoPicksData& demo, const std::filesystem::path& folder) {
  io::SceneDescription scene = io::LoadScene(demo.scene_path);
  const synth::RenderScene render =
      synth::RenderScene::FromParts(demo.part, scene.world_from_parts, scene.bin ? &*scene.bin : nullptr);
  const perception::PinholeCamera camera{2064, 1544, 2600.0, 2600.0, 1031.5, 771.5};
  const perception::ImageF depth = synth::RenderDepthSensor(render, camera, scene.camera.world_from_left);
  std::filesystem::create_directories(folder);
  io::WritePng(io::DepthToCounts(depth, 1e-4), (folder / "depth.png").string());
  scene.part_path = std::filesystem::absolute(scene.Resolve(scene.part_path)).string();
  scene.directory = folder.string();
  scene.camera.intrinsics = camera;
  scene.left_path = scene.right_path = scene.calibration_path = "";
  scene.depth_path = "depth.png";
  scene.depth_metres_per_count = 1e-4;
  const std::string path = (folder / "scene.json").string();
  io::SaveScene(scene, path);
  return path;
}

// The demo's own 640 × 480 depth map as a depth-only scene.
std::string WriteDemoDepthScene(const DemoPicksData& demo, const std::filesystem::path& folder) {
  io::SceneDescription scene = io::LoadScene(demo.scene_path);
  scene.part_path = std::filesystem::absolute(scene.Resolve(scene.part_path)).string();
  scene.depth_path = std::filesystem::absolute(scene.Resolve(scene.depth_path)).string();
  scene.left_path = scene.right_path = scene.calibration_path = "";
  scene.directory = folder.string();
  const std::string path = (folder / "scene_depth_640.json").string();
  io::SaveScene(scene, path);
  return path;
}

void BenchDepthAtSensorResolution(const DemoPicksData& demo, const mesh::PartModel& model, int repeats) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "bestpick-bench-sensor";
  const std::string sensor_scene = WriteSensorScene(demo, folder);
  const std::string png = (folder / "depth.png").string();
  const std::string demo_depth = WriteDemoDepthScene(demo, folder);
  const cycle::CycleOptions defaults;
  CycleRun sensor_cycle(sensor_scene, demo, model, defaults), demo_cycle(demo_depth, demo, model, defaults);
  const std::vector<double> seconds = AlternatingMedianSeconds(
      {[&] { (void)cv::imread(png, cv::IMREAD_UNCHANGED); }, std::ref(sensor_cycle), std::ref(demo_cycle)}, repeats);
  PrintRow("depth: OpenCV decoding the 2064 x 1544 PNG (the baseline)", seconds[0],
           Format("%.1f MB", static_cast<double>(std::filesystem::file_size(png)) / 1e6));
  sensor_cycle.Print("depth cycle, 2064 x 1544 sensor map", seconds[1], seconds[0], "target <= 3x");
  demo_cycle.Print("depth cycle, the demo's 640 x 480 map", seconds[2], seconds[0], "(for the table)");
  std::filesystem::remove_all(folder);
}

void BenchSensorCycle(const BenchOptions& options) {
  const std::optional<DemoPicksData> demo = LoadDemoPicksData(options);
  if (!demo) return;
  const mesh::PartModel model(demo->part);
  const int repeats = options.quick ? 3 : 15;
  BenchStereoAtModelResolution(*demo, model, repeats);
  BenchDepthAtSensorResolution(*demo, model, repeats);
}

BESTPICK_BENCHMARK("sensor-cycle", BenchSensorCycle);

}  // namespace
}  // namespace bestpick::bench
