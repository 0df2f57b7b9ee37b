// The online pile model (Procedure 2): the whole model from a disparity map and from the demo pile's stereo pair,
// stage by stage (targets: under 30 ms from a disparity map, under 150 ms from the pair, on 2 cores).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>

#include "bench.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/pile/pile_model.hpp"

namespace bestpick::bench {
namespace {

// A pile-like disparity of the default stereo head: a floor 1 m away with bumps (parts), and blob holes.
perception::ImageF SyntheticDisparity(const perception::StereoCamera& camera, double hole_fraction) {
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(0, 1);
  perception::ImageF z = perception::ImageF::Constant(h, w, 1.0f);
  for (int k = 0; k < 40; ++k) {
    const double cu = uniform(rng) * w, cv = uniform(rng) * h, r = 15 + 30 * uniform(rng), top = 0.02 * uniform(rng);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double d2 = ((u - cu) * (u - cu) + (v - cv) * (v - cv)) / (r * r);
        if (d2 < 1) z(v, u) = std::min<float>(z(v, u), static_cast<float>(1.0 - 0.1 * top * 10 * (1 - d2)));
      }
    }
  }
  perception::ImageF disparity = (camera.intrinsics.fx * camera.baseline / z.array().cast<double>()).cast<float>();
  int holes = 0;
  while (holes < hole_fraction * w * h) {
    const int cu = static_cast<int>(uniform(rng) * w), cv = static_cast<int>(uniform(rng) * h);
    const int r = 3 + static_cast<int>(12 * uniform(rng));
    for (int v = std::max(cv - r, 0); v < std::min(cv + r, h); ++v) {
      for (int u = std::max(cu - r, 0); u < std::min(cu + r, w); ++u) {
        if (disparity(v, u) > 0 && (u - cu) * (u - cu) + (v - cv) * (v - cv) < r * r) {
          disparity(v, u) = 0;
          ++holes;
        }
      }
    }
  }
  return disparity;
}

void PrintStages(const pile::StageTimes& times) {
  for (const auto& [stage, seconds] : times) PrintRow("  " + stage, seconds);
}

void BenchPile(const BenchOptions& options) {
  const int repeats = options.quick ? 3 : 15;
  const perception::StereoCamera camera = perception::StereoCamera::LookingDown(Eigen::Vector3d::Zero());
  const mesh::PartModel part(mesh::MakeConrod());  // once per part, not per cycle
  const std::vector<Eigen::Isometry3d> candidates = {Eigen::Isometry3d(Eigen::Translation3d(0.05, 0.02, 0.95)),
                                                     Eigen::Isometry3d(Eigen::Translation3d(-0.1, 0, 0.96)),
                                                     Eigen::Isometry3d(Eigen::Translation3d(0.0, -0.08, 0.97))};
  const pile::Bin bin;
  for (const double holes : {0.25, 0.45}) {
    const perception::ImageF disparity = SyntheticDisparity(camera, holes);
    pile::StageTimes stages;
    const double seconds = MedianSeconds(
        [&] {
          const pile::PileModel pile = pile::PileModel::FromDisparity(disparity, camera, 80, candidates, &part, bin);
          stages = pile.stage_times();
        },
        repeats);
    PrintRow(Format("pile model from a 640x480 disparity, %.0f%% holes, 3 candidates", 100 * holes), seconds,
             "target < 30 ms");
    PrintStages(stages);
  }
  const std::string scene_path = options.data_dir + "/demo_pile/scene.json";
  if (!std::filesystem::exists(scene_path)) {
    PrintLine("(no " + scene_path + ": the stereo case is skipped)");
    return;
  }
  const io::SceneDescription scene = io::LoadScene(scene_path);
  pile::StageTimes stages;
  const double seconds = MedianSeconds(
      [&] {
        const pile::PileModel pile = io::PileModelFromScene(scene, {}, &part);
        stages = pile.stage_times();
      },
      options.quick ? 2 : 7);
  PrintRow("pile model from the demo pile's stereo pair (read + SGBM + model)", seconds, "target < 150 ms");
  PrintStages(stages);
}

BESTPICK_BENCHMARK("pile", BenchPile);

}  // namespace
}  // namespace bestpick::bench
