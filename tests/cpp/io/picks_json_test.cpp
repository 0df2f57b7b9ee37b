// The picks file: what it records of a sweep, in the camera frame, and that a failed write leaves nothing.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/io/picks_json.hpp"
#include "test_util.hpp"

namespace bestpick::io {
// The test speaks the modules around this one.
namespace {

struct Fixture {
  quality::GraspSet grasps;
  std::vector<Eigen::Isometry3d> camera_from_parts;
  picks::PickResult result;
  picks::PickOptions options;
  PicksContext context;

  Fixture() {
    grasps.part_hash = "fnv1a64:part";
    grasps.gripper_hash = "fnv1a64:gripper";
    for (int g = 0; g < 3; ++g) {
      quality::Grasp grasp;
      grasp.id = g;
      grasp.points = quality::ContactMatrix(2, 3);
      grasp.points << 0.01 * g, 0, 0, 0.01 * g, 0.03, 0;
      grasp.normals = quality::ContactMatrix(2, 3);
      grasp.normals << 0, -1, 0, 0, 1, 0;
      grasps.grasps.push_back(grasp);
    }
    camera_from_parts = {Eigen::Isometry3d(Eigen::Translation3d(0, 0, 1)),
                         Eigen::Translation3d(0.1, 0, 0.9) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())};
    for (const auto& [candidate, grasp, Q, level] : {std::tuple{1, 2, 0.5, 3}, std::tuple{0, 0, 0.25, 1}}) {
      picks::Pick pick;
      pick.candidate = candidate;
      pick.grasp = grasp;
      pick.Q = Q;
      pick.q = Q / 2;
      pick.r = 7;
      pick.clearance_level = level;
      pick.camera_from_gripper = camera_from_parts[candidate];
      result.picks.push_back(pick);
    }
    result.checks = 9;
    result.clear_per_candidate = {1, 1};
    result.filtered_per_candidate = {0, 2};
    context = {"scene.json", "grasps.json", {4, 8}, {{"disparity (SGBM)", 0.07}, {"sweep", 0.003}}};
  }
};

TEST(PicksFile, RecordsThePicksInTheCameraFrame) {
  const Fixture f;
  const auto j = nlohmann::json::parse(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context));
  EXPECT_EQ(j["format"], "bestpick.picks");
  EXPECT_EQ(j["version"], 2);
  EXPECT_EQ(j["part_hash"], "fnv1a64:part");
  EXPECT_EQ(j["options"]["eta"], "auto");  // the default, with its budget
  EXPECT_DOUBLE_EQ(j["options"]["sweep_budget"].get<double>(), 0.030);
  EXPECT_EQ(j["options"]["spread"], "auto");
  EXPECT_TRUE(j["spread"].is_number());  // the spread used
  EXPECT_EQ(j["units"]["length"], "m");
  EXPECT_NE(j["frames"].get<std::string>().find("a_from_b is the pose of frame b in frame a"), std::string::npos);
  EXPECT_EQ(j["options"]["clearance_levels"], nlohmann::json::array({1, 2, 3}));
  EXPECT_TRUE(j["options"]["margin"].is_null());
  EXPECT_EQ(j["checks"], 9);
  ASSERT_EQ(j["candidates"].size(), 2u);
  EXPECT_EQ(j["candidates"][1]["id"], 8);  // the scene's ids, not the pile's indices
  EXPECT_EQ(j["candidates"][1]["filtered"], 2);
  EXPECT_DOUBLE_EQ(j["timing"]["sweep"].get<double>(), 0.003);
  ASSERT_EQ(j["picks"].size(), 2u);
  const auto& best = j["picks"][0];
  EXPECT_EQ(best["rank"], 0);
  EXPECT_EQ(best["candidate"], 8);
  EXPECT_EQ(best["grasp"], 2);
  EXPECT_EQ(best["clearance_level"], 3);
  // Grasp 2's second contact (0.02, 0.03, 0) on candidate 1 (turned 90° about z, at (0.1, 0, 0.9)).
  const auto point = best["contacts"]["points"][1].get<std::vector<double>>();
  EXPECT_NEAR(point[0], 0.1 - 0.03, 1e-12);
  EXPECT_NEAR(point[1], 0.02, 1e-12);
  EXPECT_NEAR(point[2], 0.9, 1e-12);
  const auto normal = best["contacts"]["normals"][1].get<std::vector<double>>();
  EXPECT_NEAR(normal[0], -1, 1e-12);
  EXPECT_NEAR(normal[1], 0, 1e-12);
  EXPECT_NEAR(best["camera_from_gripper"]["position"][2].get<double>(), 0.9, 1e-12);
}

// Per candidate, the sweep and what blocked it, the neighbours named by the scene's candidate ids; a fixed η is a
// number in the options.
TEST(PicksFile, RecordsWhatBlockedEachCandidateAndWhy) {
  Fixture f;
  f.options.eta = 120;
  f.result.eta = 120;
  f.result.swept_per_candidate = {120, 118};
  picks::Blockers blocked;
  blocked.surface = 100;
  blocked.bin = 19;
  blocked.instances = {{1, 1}};
  blocked.pregrasp = 3;
  blocked.lift = 2;
  f.result.blocked_per_candidate = {blocked, picks::Blockers{}};
  f.result.reason_per_candidate = {"every grasp swept collides", ""};
  const auto j = nlohmann::json::parse(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context));
  EXPECT_EQ(j["options"]["eta"], 120);
  EXPECT_TRUE(j["options"]["sweep_budget"].is_null());
  EXPECT_EQ(j["eta"], 120);
  EXPECT_EQ(j["whole_set"], false);
  const auto& first = j["candidates"][0];
  EXPECT_EQ(first["swept"], 120);
  EXPECT_EQ(first["blocked"]["surface"], 100);
  EXPECT_EQ(first["blocked"]["bin"], 19);
  EXPECT_EQ(first["blocked"]["pregrasp"], 3);
  EXPECT_EQ(first["blocked"]["lift"], 2);
  EXPECT_EQ(first["blocked"]["instances"], nlohmann::json::parse(R"([{"candidate": 8, "grasps": 1}])"));
  EXPECT_EQ(first["reason"], "every grasp swept collides");
  EXPECT_TRUE(j["candidates"][1]["reason"].is_null());
  // Each pick's approach (the gripper's z) and its opening.
  EXPECT_EQ(j["picks"][0]["approach"]["camera"].size(), 3u);
  EXPECT_FALSE(j["picks"][0]["approach"].contains("world"));  // no camera pose
  EXPECT_TRUE(j["picks"][0].contains("opening"));
  EXPECT_FALSE(j["picks"][0].contains("camera_from_lift"));  // no lift asked for
  f.result.blocked_per_candidate[0].instances = {{5, 1}};
  BESTPICK_EXPECT_THROWS_MESSAGE(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context), InputError,
                                 "blocked by instance 5, which is not there");
}

TEST(PicksFile, RefusesPicksThatNameNothingAndLeavesNoPartialFile) {
  Fixture f;
  f.result.picks[0].grasp = 3;
  BESTPICK_EXPECT_THROWS_MESSAGE(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context), InputError,
                                 "grasp 3");
  f.result.picks[0].grasp = 2;
  f.context.candidate_ids = {1};
  BESTPICK_EXPECT_THROWS_MESSAGE(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context), InputError,
                                 "1 candidate ids for 2 candidates");
  f.context.candidate_ids.clear();
  const testing::ScratchDir dir;
  const std::string missing = dir.file("no such folder/picks.json");
  EXPECT_THROW(SavePicks(f.result, f.options, f.grasps, f.camera_from_parts, f.context, missing), InputError);
  const std::string good = dir.file("picks.json");
  SavePicks(f.result, f.options, f.grasps, f.camera_from_parts, f.context, good);
  std::ifstream in(good);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(nlohmann::json::parse(text.str())["candidates"][0]["id"], 0);  // no ids given: the pile's indices
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path_string()), {}), 1);  // no temporary left
}

}  // namespace
}  // namespace bestpick::io

namespace bestpick::io {
namespace {

Eigen::Isometry3d PoseOf(const nlohmann::json& j) {
  const auto p = j["position"].get<std::vector<double>>();
  const auto q = j["quaternion"].get<std::vector<double>>();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return pose;
}

// The robot's frames: with the camera's pose in the world and the gripper's flange-to-TCP offset, every
// pick is also given as wHg = wHc · cHg and the flange as wHf = wHg · (fHg)⁻¹, so that wHf · fHg = wHg exactly.
TEST(PicksFile, GivesTheWorldAndFlangePosesThatCompose) {
  Fixture f;
  const auto plain = nlohmann::json::parse(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context));
  EXPECT_FALSE(plain["picks"][0].contains("world_from_gripper"));  // no camera pose: camera frame only
  const Eigen::Isometry3d world_from_camera =
      Eigen::Translation3d(0.4, -0.2, 1.5) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  const Eigen::Isometry3d flange_from_tcp =
      Eigen::Translation3d(0, 0.01, 0.12) * Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ());
  f.context.world_from_camera = world_from_camera;
  const auto world = nlohmann::json::parse(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context));
  EXPECT_FALSE(world["picks"][0].contains("world_from_flange"));  // no flange offset: no flange pose
  f.context.flange_from_tcp = flange_from_tcp;
  f.options.pregrasp_distance = 0.05;
  for (picks::Pick& pick : f.result.picks)
    pick.camera_from_pregrasp = pick.camera_from_gripper * Eigen::Translation3d(0, 0, -0.05);
  const auto j = nlohmann::json::parse(PicksToJson(f.result, f.options, f.grasps, f.camera_from_parts, f.context));
  for (size_t rank = 0; rank < f.result.picks.size(); ++rank) {
    const auto& pick = j["picks"][rank];
    const Eigen::Isometry3d world_from_gripper = PoseOf(pick["world_from_gripper"]);
    const Eigen::Isometry3d world_from_flange = PoseOf(pick["world_from_flange"]);
    EXPECT_TRUE(world_from_gripper.isApprox(world_from_camera * f.result.picks[rank].camera_from_gripper, 1e-12));
    EXPECT_TRUE((world_from_flange * flange_from_tcp).isApprox(world_from_gripper, 1e-12));
    const Eigen::Isometry3d world_from_pregrasp = PoseOf(pick["world_from_pregrasp"]);
    EXPECT_TRUE(world_from_pregrasp.isApprox(world_from_gripper * Eigen::Translation3d(0, 0, -0.05), 1e-12));
    EXPECT_TRUE((PoseOf(pick["world_from_pregrasp_flange"]) * flange_from_tcp).isApprox(world_from_pregrasp, 1e-12));
  }
}

}  // namespace
}  // namespace bestpick::io
