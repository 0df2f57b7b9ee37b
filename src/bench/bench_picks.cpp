// The clear-pick sweep (Procedure 3) on the demo pile: the paper's online case (3 candidates × 120 grasps × 3
// clearance levels), the default (η by the 30 ms budget) and the sweep at scale (15 candidates × the whole robust set),
// with the speed-up from 1 to 2 threads.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/io/scene_description.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/perception/surface.hpp"
#include "bestpick/picks/clear_picks.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "demo_picks_data.hpp"

namespace bestpick::bench {
namespace {

void BenchPicks(const BenchOptions& options) {
  const std::optional<DemoPicksData> demo = LoadDemoPicksData(options);
  if (!demo) return;
  const std::string& scene_path = demo->scene_path;
  const mesh::TriangleMesh& part = demo->part;
  const gripper::Gripper& gripper = demo->gripper;
  const quality::GraspSet& grasps = demo->grasps;
  const io::SceneDescription scene = io::LoadScene(scene_path);
  const mesh::PartModel model(part);
  const pile::PileModel pile = io::PileModelFromScene(scene, {}, &model);
  const int repeats = options.quick ? 3 : 21;

  picks::PickResult result;
  picks::PickOptions paper_options;
  paper_options.eta = 120;
  const double paper = MedianSeconds([&] { result = picks::PlanPicks(grasps, pile, gripper, paper_options); }, repeats);
  PrintRow("sweep: 3 candidates x 120 grasps x levels 1-3 (demo pile)", paper,
           Format("%.0f checks, %.0f clear picks; target < 10 ms", static_cast<double>(result.checks),
                  static_cast<double>(result.picks.size())));
  const double budget = MedianSeconds([&] { result = picks::PlanPicks(grasps, pile, gripper); }, repeats);
  PrintRow("sweep: the default, eta auto (30 ms budget of checks)", budget,
           Format("eta %.0f, %.0f checks, %.0f clear picks", static_cast<double>(result.eta),
                  static_cast<double>(result.checks), static_cast<double>(result.picks.size())) +
               (result.whole_set ? " (the whole set)" : "") +
               Format("; %.2fx the budget", budget / picks::PickOptions().sweep_budget));

  // At scale: every part of the pile as a candidate (13, two of them twice: 15), the whole robust set.
  std::vector<Eigen::Isometry3d> candidates;
  for (int i = 0; i < 15; ++i) {
    candidates.push_back(scene.camera.world_from_left.inverse() * scene.world_from_parts[i % 13]);
  }
  io::SceneDescription all_parts = scene;
  all_parts.candidates.clear();
  for (int i = 0; i < 15; ++i) all_parts.candidates.push_back({i, candidates[i], i % 13, 1.0});
  const pile::PileModel big = io::PileModelFromScene(all_parts, {}, &model);
  pile::PileOptions fcl_options;
  fcl_options.surface_collision = pile::PileOptions::SurfaceCollision::kFcl;
  const pile::PileModel big_fcl = io::PileModelFromScene(all_parts, fcl_options, &model);
  picks::PickOptions all;
  all.eta = 0;
  const int threads = GetNumThreads();
  double seconds[2] = {0, 0};
  for (const int n : {1, 2}) {
    SetNumThreads(n);
    seconds[n - 1] =
        MedianSeconds([&] { result = picks::PlanPicks(grasps, big, gripper, all); }, options.quick ? 1 : 5);
    PrintRow(Format("sweep at scale: 15 candidates x %.0f grasps, %.0f thread(s)",
                    static_cast<double>(grasps.grasps.size()), n),
             seconds[n - 1],
             Format("%.0f checks/s (target >= 200,000 on 2 cores), %.0f clear",
                    static_cast<double>(result.checks) / seconds[n - 1], static_cast<double>(result.picks.size())));
  }
  SetNumThreads(threads);
  PrintLine(Format("speed-up from 1 to 2 threads: %.2fx", seconds[0] / seconds[1]));
  picks::PickResult reference;
  const double fcl =
      MedianSeconds([&] { reference = picks::PlanPicks(grasps, big_fcl, gripper, all); }, options.quick ? 1 : 5);
  PrintRow("the same sweep with FCL's tree of the surface (the baseline)", fcl,
           Format("%.0f checks/s; the height field is %.1fx faster", static_cast<double>(reference.checks) / fcl,
                  fcl / seconds[1]));
  bool same = reference.picks.size() == result.picks.size();
  for (size_t i = 0; same && i < result.picks.size(); ++i) {
    same = reference.picks[i].candidate == result.picks[i].candidate &&
           reference.picks[i].grasp == result.picks[i].grasp &&
           reference.picks[i].clearance_level == result.picks[i].clearance_level;
  }
  PrintLine(same ? "  the same clear picks and levels on both paths" : "  the two paths found different clear picks");

  // The surface crossing test alone, on every gripper body of the sweep at scale (level 1): the min/max pyramid
  // against the exhaustive test of every cell under the box's footprint.
  const perception::HeightField& field = big.surface();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Isometry3d>> boxes;
  for (const Eigen::Isometry3d& camera_from_part : candidates) {
    for (const quality::Grasp& grasp : grasps.grasps) {
      for (const gripper::Box& body : gripper.Bodies(gripper::Clearance::Level(1))) {
        boxes.emplace_back(body.size, camera_from_part * grasp.X_PG * body.X_GB);
      }
    }
  }
  int crossing[2] = {0, 0};
  const auto sweep_boxes = [&](bool pyramid, int& count) {
    count = 0;
    for (const auto& [size, pose] : boxes) {
      count += pyramid ? field.BoxCrossesSurface(size, pose) : field.BoxCrossesSurfaceExhaustive(size, pose);
    }
  };
  const int box_repeats = options.quick ? 1 : 7;
  const double exhaustive = MedianSeconds([&] { sweep_boxes(false, crossing[0]); }, box_repeats);
  PrintRow(Format("surface crossing, every cell under the footprint: %.0f boxes (baseline)",
                  static_cast<double>(boxes.size())),
           exhaustive, Format("%.0f cross", crossing[0]));
  const double pyramid = MedianSeconds([&] { sweep_boxes(true, crossing[1]); }, box_repeats);
  PrintRow("surface crossing, min/max pyramid first", pyramid,
           Format("%.0f cross; %.1fx faster", crossing[1], exhaustive / pyramid));
  if (crossing[0] != crossing[1]) PrintLine("  the pyramid and the exhaustive test disagree");
}

// A scene file's largest pile (io::kMaxCandidates = 500 con-rods in a grid, no surface, every one a candidate):
// planning on all of them, and the instance test alone, the spheres sorted by x against every instance (what
// PileModel::Collides did before; planning was quadratic in the candidates).
void BenchManyCandidates(const BenchOptions& options) {
  const std::optional<DemoPicksData> demo = LoadDemoPicksData(options);
  if (!demo) return;
  const mesh::PartModel model(demo->part);
  picks::PickOptions pick_options;  // η = 120, levels 1-3
  pick_options.eta = 120;
  double seconds[2] = {0, 0};
  const int sizes[2] = {50, io::kMaxCandidates};
  std::vector<Eigen::Isometry3d> poses;
  picks::PickResult result;
  for (int s = 0; s < 2; ++s) {
    const int n = sizes[s], side = static_cast<int>(std::ceil(std::sqrt(n)));
    poses.clear();
    for (int i = 0; i < n; ++i) poses.emplace_back(Eigen::Translation3d(0.17 * (i % side), 0.08 * (i / side), 1.0));
    const pile::PileModel pile = pile::PileModel::FromParts(model, poses, std::nullopt);
    seconds[s] = MedianSeconds([&] { result = picks::PlanPicks(demo->grasps, pile, demo->gripper, pick_options); },
                               options.quick ? 1 : 3);
    PrintRow(Format("plan picks on all of %.0f con-rods (no surface), eta 120, levels 1-3", n), seconds[s],
             Format("%.0f checks, %.0f clear picks", static_cast<double>(result.checks),
                    static_cast<double>(result.picks.size())));
  }
  PrintLine(Format("  10x the candidates: %.1fx the time (linear: 10x)", seconds[1] / seconds[0]));

  // The instance test alone on level-1 bodies of the top 120 grasps of every tenth part.
  const pile::PileModel pile = pile::PileModel::FromParts(model, poses, std::nullopt);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Isometry3d>> boxes;
  for (size_t c = 0; c < poses.size(); c += 10)
    for (size_t g = 0; g < std::min<size_t>(120, demo->grasps.grasps.size()); ++g)
      for (const gripper::Box& body : demo->gripper.Bodies(gripper::Clearance::Level(1)))
        boxes.emplace_back(body.size, poses[c] * demo->grasps.grasps[g].X_PG * body.X_GB);
  std::vector<Eigen::Isometry3d> parts_from_camera;
  for (const auto& pose : poses) parts_from_camera.push_back(pose.inverse());
  int hits[2] = {0, 0};
  const int repeats = options.quick ? 1 : 3;
  const double every = MedianSeconds(
      [&] {
        hits[0] = 0;
        for (const auto& [size, pose] : boxes) {
          bool hit = false;
          for (const auto& part_from_camera : parts_from_camera)
            if (model.BoxCollides(size, part_from_camera * pose)) {
              hit = true;
              break;
            }
          hits[0] += hit;
        }
      },
      repeats);
  PrintRow(Format("instance test, every instance: %.0f boxes among %.0f parts (baseline)",
                  static_cast<double>(boxes.size()), static_cast<double>(poses.size())),
           every, Format("%.0f collide", hits[0]));
  const double indexed = MedianSeconds(
      [&] {
        hits[1] = 0;
        for (const auto& [size, pose] : boxes) hits[1] += pile.Collides(size, pose);
      },
      repeats);
  PrintRow("instance test, spheres sorted by x first (PileModel::Collides)", indexed,
           Format("%.0f collide; %.1fx faster", hits[1], every / indexed));
  if (hits[0] != hits[1]) PrintLine("  the index and the exhaustive test disagree");
}

BESTPICK_BENCHMARK("picks", BenchPicks);
BESTPICK_BENCHMARK("many-candidates", BenchManyCandidates);

}  // namespace
}  // namespace bestpick::bench
