// cycle::RunCycle: the online cycle that `bestpick pick`, the demo and `bestpick-bench --filter cycle` run, on the
// demo pile, against the same steps taken one by one.
#include <filesystem>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/cycle/run_cycle.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/mesh/wireframe.hpp"
#include "bestpick/pile/burial.hpp"
#include "bestpick/quality/generate.hpp"
#include "test_util.hpp"

namespace bestpick::cycle {
namespace {

class DemoCycle : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    part_ = new mesh::TriangleMesh(mesh::LoadMesh(testing::ProjectData("conrod/conrod.ply"), "m"));
    grasps_ = new quality::GraspSet(quality::GenerateGrasps(
        *part_, io::LoadWireframe(testing::ProjectData("conrod/wireframe.json")), gripper::Gripper::Default()));
  }
  static void TearDownTestSuite() {
    delete grasps_;
    delete part_;
  }
  static mesh::TriangleMesh* part_;
  static quality::GraspSet* grasps_;
  const std::string scene_path = testing::ProjectData("demo_pile/scene.json");
  const gripper::Gripper gripper = gripper::Gripper::Default();
  testing::ScratchDir dir;
};
mesh::TriangleMesh* DemoCycle::part_ = nullptr;
quality::GraspSet* DemoCycle::grasps_ = nullptr;

TEST_F(DemoCycle, GivesThePicksOfTheStepsTakenOneByOne) {
  const CycleResult result = RunCycle(scene_path, *grasps_, gripper);
  const io::SceneDescription scene = io::LoadScene(scene_path);
  const pile::PileModel pile = io::PileModelFromScene(scene);
  const picks::PickResult expected = picks::PlanPicks(*grasps_, pile, gripper);
  ASSERT_EQ(result.picks.picks.size(), expected.picks.size());
  // The demo pile regenerated with the filleted part has 3 clear picks among this set's top 120 (more
  // than 10 on the sharp part's pile); the comparison below is pick by pick all the same.
  ASSERT_GE(expected.picks.size(), 3u);
  for (size_t i = 0; i < expected.picks.size(); ++i) {
    EXPECT_EQ(result.picks.picks[i].candidate, expected.picks[i].candidate);
    EXPECT_EQ(result.picks.picks[i].grasp, expected.picks[i].grasp);
    EXPECT_EQ(result.picks.picks[i].clearance_level, expected.picks[i].clearance_level);
    EXPECT_EQ(result.picks.picks[i].Q, expected.picks[i].Q);
  }
  EXPECT_EQ(result.picks.checks, expected.checks);
  EXPECT_EQ(result.picks.clear_per_candidate, expected.clear_per_candidate);
  EXPECT_EQ(result.scene_path, scene_path);
  EXPECT_EQ(result.scene.candidates.size(), scene.candidates.size());
  EXPECT_EQ(result.pile.num_instances(), pile.num_instances());
  // The stages: reading, the pile model's own, the sweep.
  ASSERT_EQ(result.stages.size(), pile.stage_times().size() + 2);
  EXPECT_EQ(result.stages.front().first, "read scene.json");
  EXPECT_EQ(result.stages.back().first, "sweep");
  for (size_t i = 0; i < pile.stage_times().size(); ++i)
    EXPECT_EQ(result.stages[i + 1].first, pile.stage_times()[i].first);
}

// A stereo scene's model keeps its candidates' renders, cast beside SGBM: the sweep's burials from them equal those
// cast again on the model's grid, at full resolution and on the pyramid level, refined or not.
TEST_F(DemoCycle, TheRendersCastBesideSgbmGiveTheBurialsCastAfterwards) {
  const io::SceneDescription scene = io::LoadScene(scene_path);
  for (const auto& [level, refine] : {std::pair{0, true}, std::pair{-1, true}, std::pair{-1, false}}) {
    pile::PileOptions options;
    options.stereo_level = level;
    options.stereo_refine = refine;
    const pile::PileModel pile = io::PileModelFromScene(scene, options);
    ASSERT_NE(pile.instance_renders(), nullptr);
    ASSERT_EQ(pile.instance_renders()->size(), scene.candidates.size());
    const std::vector<pile::Burial> cast = pile::MeasureBurials(pile);
    const picks::PickResult result = picks::PlanPicks(*grasps_, pile, gripper);
    ASSERT_EQ(result.burial_per_candidate.size(), cast.size());
    for (size_t c = 0; c < cast.size(); ++c) {
      EXPECT_GT(cast[c].silhouette, 100) << level << " " << c;
      EXPECT_EQ(result.burial_per_candidate[c].silhouette, cast[c].silhouette) << level << " " << c;
      EXPECT_EQ(result.burial_per_candidate[c].measured, cast[c].measured) << level << " " << c;
      EXPECT_EQ(result.burial_per_candidate[c].covered, cast[c].covered) << level << " " << c;
    }
  }
}

TEST_F(DemoCycle, ASceneInMemoryGivesTheSamePicks) {
  const CycleResult from_file = RunCycle(scene_path, *grasps_, gripper);
  const CycleResult in_memory = RunCycle(io::LoadScene(scene_path), *grasps_, gripper);
  EXPECT_TRUE(in_memory.scene_path.empty());
  ASSERT_EQ(in_memory.picks.picks.size(), from_file.picks.picks.size());
  for (size_t i = 0; i < from_file.picks.picks.size(); ++i)
    EXPECT_EQ(in_memory.picks.picks[i].grasp, from_file.picks.picks[i].grasp);
  EXPECT_EQ(in_memory.stages.size() + 1, from_file.stages.size());  // no reading stage
}

TEST_F(DemoCycle, ThePicksFileRecordsTheCycle) {
  const mesh::PartModel model(*part_);
  CycleOptions options;
  // eta 300: on the demo pile regenerated with the filleted part the top 60 grasps (the sharp part's
  // pile had picks there) give no clear pick, the top 300 give 8.
  options.picks.eta = 300;
  const CycleResult result = RunCycle(scene_path, *grasps_, gripper, options, &model);
  ASSERT_FALSE(result.picks.picks.empty());
  const std::string path = dir.file("picks.json");
  SaveCycle(result, options, *grasps_, "grasps.json", path, {{"total", 0.25}});
  const nlohmann::json doc = nlohmann::json::parse(ReadFile(path));
  EXPECT_EQ(doc["format"], "bestpick.picks");
  EXPECT_EQ(doc["version"], 2);
  EXPECT_EQ(doc["scene"], scene_path);
  EXPECT_EQ(doc["grasps"], "grasps.json");
  EXPECT_EQ(doc["options"]["eta"], 300);
  EXPECT_EQ(doc["picks"].size(), result.picks.picks.size());
  EXPECT_EQ(doc["candidates"].size(), result.scene.candidates.size());
  for (size_t c = 0; c < result.scene.candidates.size(); ++c) {
    EXPECT_EQ(doc["candidates"][c]["id"], result.scene.candidates[c].id);
    EXPECT_EQ(doc["candidates"][c]["clear"], result.picks.clear_per_candidate[c]);
  }
  EXPECT_EQ(doc["timing"]["total"], 0.25);
  for (const auto& [stage, seconds] : result.stages) EXPECT_EQ(doc["timing"][stage], seconds);
  // The first pick's candidate is the scene's id, its contacts in the camera frame.
  const picks::Pick& best = result.picks.picks[0];
  EXPECT_EQ(doc["picks"][0]["candidate"], result.scene.candidates[best.candidate].id);
  const Eigen::Vector3d expected = result.scene.candidates[best.candidate].camera_from_part *
                                   Eigen::Vector3d(grasps_->grasps[best.grasp].points.row(0).transpose());
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(doc["picks"][0]["contacts"]["points"][0][k].get<double>(), expected[k], 1e-12);
  EXPECT_EQ(CycleToJson(result, options, *grasps_, "grasps.json", {{"total", 0.25}}), ReadFile(path));
}

// A depth map without a valid pixel (all zero counts) gives a cycle with zero picks and the reason in "notes".
TEST_F(DemoCycle, AnAllInvalidDepthMapGivesZeroPicksAndSaysWhy) {
  io::SceneDescription scene = io::LoadScene(scene_path);
  scene.left_path = scene.right_path = scene.calibration_path = "";
  scene.part_path = scene.Resolve(scene.part_path);
  scene.directory = dir.path_string();
  const perception::PinholeCamera& camera = scene.camera.intrinsics;
  const perception::ImageU16 zero = perception::ImageU16::Zero(camera.height, camera.width);
  io::WritePng(zero, dir.file("depth.png"));
  scene.depth_path = "depth.png";
  const CycleResult result = RunCycle(scene, *grasps_, gripper);
  EXPECT_EQ(result.picks.picks.size(), 0u);
  EXPECT_GT(result.picks.checks, 0);  // the sweep ran: every pick hit the unknown view
  ASSERT_EQ(result.notes.size(), 1u);
  EXPECT_NE(result.notes[0].find("depth.png: the depth map has no valid pixel"), std::string::npos) << result.notes[0];
  const nlohmann::json doc = nlohmann::json::parse(CycleToJson(result, {}, *grasps_, "grasps.json"));
  EXPECT_EQ(doc["notes"][0], result.notes[0]);
  EXPECT_TRUE(
      nlohmann::json::parse(CycleToJson(RunCycle(scene_path, *grasps_, gripper), {}, *grasps_, "g.json"))["notes"]
          .empty());
}

// The hashes grasp files record: computed once per part model, and the same values as before (grasp files written by
// earlier versions, such as a cached demo set, keep matching).
TEST_F(DemoCycle, ContentHashesAreComputedOnceAndStable) {
  const mesh::PartModel model(*part_);
  EXPECT_EQ(model.content_hash(), quality::ContentHash(*part_));
  EXPECT_EQ(model.content_hash(), "fnv1a64:ef4f4e4e5e05a8e6");  // the filleted demo part
  EXPECT_EQ(quality::ContentHash(gripper), "fnv1a64:5da8548251f4324f");
  EXPECT_EQ(grasps_->part_hash, model.content_hash());
}

TEST_F(DemoCycle, RefusesBadOptionsBeforeReadingAndBadScenesByName) {
  CycleOptions options;
  options.picks.eta = -2;  // -1 is kEtaAuto
  BESTPICK_EXPECT_THROWS_MESSAGE(RunCycle(dir.file("none.json"), *grasps_, gripper, options), InputError, "eta");
  BESTPICK_EXPECT_THROWS_MESSAGE(RunCycle(dir.file("none.json"), *grasps_, gripper), InputError,
                                 "none.json: no such file");
  // A grasp set made for another part is refused unless the check is switched off.
  quality::GraspSet other = *grasps_;
  other.part_hash = std::string(other.part_hash.size(), '0');
  BESTPICK_EXPECT_THROWS_MESSAGE(RunCycle(scene_path, other, gripper), InputError, "part");
  CycleOptions unchecked;
  unchecked.picks.check_hashes = false;
  EXPECT_NO_THROW(RunCycle(scene_path, other, gripper, unchecked));
}

}  // namespace
}  // namespace bestpick::cycle
