// One whole online cycle as a cell runs it (target: under 200 ms on 2 cores), through cycle::RunCycle as
// `bestpick pick` does: read the scene file and its stereo pair, SGBM, the pile model, the clear-pick sweep
// (3 candidates, η by the default budget: the whole robust set, 3 levels), picks.json written. The part model and the
// grasp set are loaded once, before the cycles. Beside it, the same cycle on FCL's tree of the surface (the baseline).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "bench.hpp"
#include "bestpick/cycle/run_cycle.hpp"
#include "demo_picks_data.hpp"

namespace bestpick::bench {
namespace {

void BenchCycle(const BenchOptions& options) {
  const std::optional<DemoPicksData> demo = LoadDemoPicksData(options);
  if (!demo) return;
  const std::string& scene_path = demo->scene_path;
  const mesh::TriangleMesh& part = demo->part;
  const gripper::Gripper& gripper = demo->gripper;
  const quality::GraspSet& grasps = demo->grasps;
  const mesh::PartModel model(part);
  const std::string out = (std::filesystem::temp_directory_path() / "bestpick-bench-picks.json").string();

  double baseline = 0;
  for (const auto surface :
       {pile::PileOptions::SurfaceCollision::kFcl, pile::PileOptions::SurfaceCollision::kHeightField}) {
    cycle::CycleOptions cycle_options;
    cycle_options.pile.surface_collision = surface;
    pile::StageTimes stages;
    size_t num_picks = 0;
    const double seconds = MedianSeconds(
        [&] {
          // What `bestpick pick` runs: RunCycle, then the picks file.
          const cycle::CycleResult result = cycle::RunCycle(scene_path, grasps, gripper, cycle_options, &model);
          const auto written = std::chrono::steady_clock::now();
          cycle::SaveCycle(result, cycle_options, grasps, "(generated)", out);
          stages = result.stages;
          stages.emplace_back("write picks.json",
                              std::chrono::duration<double>(std::chrono::steady_clock::now() - written).count());
          num_picks = result.picks.picks.size();
        },
        options.quick ? 2 : 9);
    if (surface == pile::PileOptions::SurfaceCollision::kFcl) {
      baseline = seconds;
      PrintRow("cycle with FCL's tree of the surface (the baseline)", seconds,
               Format("%.0f clear picks", static_cast<double>(num_picks)));
    } else {
      PrintRow("cycle: demo pile's stereo pair -> picks.json (height field)", seconds,
               Format("%.0f clear picks; %.2fx the FCL cycle; target < 200 ms", static_cast<double>(num_picks),
                      baseline / seconds));
    }
    for (const auto& [stage, time] : stages) PrintRow("  " + stage, time);
  }
  std::filesystem::remove(out);
}

BESTPICK_BENCHMARK("cycle", BenchCycle);

}  // namespace
}  // namespace bestpick::bench
