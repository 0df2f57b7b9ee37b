// One whole online cycle as a cell runs it (issue 6: under 200 ms on 2 cores): read the scene file and its stereo
// pair, SGBM, the pile model, the clear-pick sweep (3 candidates × 120 grasps × 3 levels), picks.json written. The
// part model and the grasp set are loaded once, before the cycles. Beside it, the same cycle on FCL's tree of the
// surface (the baseline).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "bench.hpp"
#include "demo_picks_data.hpp"
#include "bestpick/io/picks_json.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/picks/clear_picks.hpp"

namespace bestpick::bench {
namespace {

// Seconds since the last call (or since construction).
class LapTimer {
 public:
  double Lap() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return seconds;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void BenchCycle(const BenchOptions& options) {
  const std::optional<DemoPicksData> demo = LoadDemoPicksData(options);
  if (!demo) return;
  const std::string& scene_path = demo->scene_path;
  const mesh::TriangleMesh& part = demo->part;
  const gripper::Gripper& gripper = demo->gripper;
  const quality::GraspSet& grasps = demo->grasps;
  const scene::PartModel model(part);
  const std::string out = (std::filesystem::temp_directory_path() / "bestpick-bench-picks.json").string();

  const picks::PickOptions pick_options;
  double baseline = 0;
  for (const auto surface : {scene::PileOptions::SurfaceCollision::kFcl, scene::PileOptions::SurfaceCollision::kHeightField}) {
    scene::PileOptions pile_options;
    pile_options.surface_collision = surface;
    scene::StageTimes stages;
    size_t num_picks = 0;
    const double seconds = MedianSeconds(
        [&] {
          stages.clear();
          LapTimer timer;
          const scene::SceneDescription scene = io::LoadScene(scene_path);
          stages.emplace_back("read scene.json", timer.Lap());
          const scene::PileModel pile = scene::PileModel::FromScene(scene, pile_options, &model);
          stages.insert(stages.end(), pile.stage_times().begin(), pile.stage_times().end());
          timer.Lap();
          const picks::PickResult result = picks::PlanPicks(grasps, pile, gripper, pick_options);
          stages.emplace_back("sweep", timer.Lap());
          io::PicksContext context{scene_path, "(generated)", {}, stages};
          for (const scene::SceneCandidate& c : scene.candidates) context.candidate_ids.push_back(c.id);
          io::SavePicks(result, pick_options, grasps, pile.camera_from_parts(), context, out);
          stages.emplace_back("write picks.json", timer.Lap());
          num_picks = result.picks.size();
        },
        options.quick ? 2 : 9);
    if (surface == scene::PileOptions::SurfaceCollision::kFcl) {
      baseline = seconds;
      PrintRow("cycle with FCL's tree of the surface (the baseline)", seconds, Format("%.0f clear picks", static_cast<double>(num_picks)));
    } else {
      PrintRow("cycle: demo pile's stereo pair -> picks.json (height field)", seconds,
               Format("%.0f clear picks; %.2fx the FCL cycle; target < 200 ms", static_cast<double>(num_picks), baseline / seconds));
    }
    for (const auto& [stage, time] : stages) PrintRow("  " + stage, time);
  }
  std::filesystem::remove(out);
}

BESTPICK_BENCHMARK("cycle", BenchCycle);

}  // namespace
}  // namespace bestpick::bench
