// SceneFromBop on a small BOP-layout folder written here: the candidates from the ground truth and from a results
// CSV, the multi-sensor names, every bad-input refusal that concerns a BOP folder, and the cycle
// on a depth map without one valid pixel (no pick, and the reason).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/cycle/run_cycle.hpp"
#include "bestpick/io/bop_dataset.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "test_util.hpp"

namespace bestpick::io {
namespace {

namespace fs = std::filesystem;

// One scene (id 1) of a 160 × 120 depth sensor: a plane 1 m away and, as ground truth, four instances of a 2 cm
// cube 0.9–0.95 m away (obj_id 1 three times, obj_id 2 once).
class BopDataset : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(scene_folder() / "depth");
    WriteCamera("scene_camera.json", {0, 3});
    WritePlane(scene_folder() / "depth" / "000000.png", 160, 120);
    dir.write("test/000001/scene_gt.json", R"({"0": [
      {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [-40, 0, 900], "obj_id": 1},
      {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 30, 920], "obj_id": 2},
      {"cam_R_m2c": [0, -1, 0, 1, 0, 0, 0, 0, 1], "cam_t_m2c": [50, 0, 950], "obj_id": 1},
      {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, -30, 930], "obj_id": 1}]})");
    dir.write("test/000001/scene_gt_info.json", R"({"0": [{"visib_fract": 0.3}, {"visib_fract": 0.9},
      {"visib_fract": 0.95}, {"visib_fract": 0.6}]})");
    mesh::SaveMesh(testing::CentredBox(20, 20, 20), dir.file("obj_000001.ply"));
  }

  fs::path scene_folder() const { return fs::path(dir.path_string()) / "test" / "000001"; }
  std::string dataset() const { return dir.file("test"); }

  void WriteCamera(const std::string& name, const std::vector<int>& views) const {
    nlohmann::json camera;
    for (const int v : views)
      camera[std::to_string(v)] = {{"cam_K", {200, 0, 79.5, 0, 200, 59.5, 0, 0, 1}}, {"depth_scale", 0.1}};
    dir.write("test/000001/" + name, camera.dump());
  }
  static void WritePlane(const fs::path& path, int width, int height, std::uint16_t counts = 10000) {
    ImageU16 depth = ImageU16::Constant(height, width, counts);  // 1 m at 0.1 mm a count
    WritePng(depth, path.string());
  }

  BopSceneRequest Request() const {
    BopSceneRequest r;
    r.dataset = dataset();
    r.scene = 1;
    r.view = 0;
    r.obj_id = 1;
    r.part_path = dir.file("obj_000001.ply");
    return r;
  }

  testing::ScratchDir dir;
};

std::vector<int> Ids(const SceneDescription& scene) {
  std::vector<int> ids;
  for (const SceneCandidate& c : scene.candidates) ids.push_back(c.id);
  return ids;
}

TEST_F(BopDataset, GroundTruthCandidatesAreTheMostVisibleInstancesInMetres) {
  const SceneDescription scene = SceneFromBop(Request());
  EXPECT_EQ(Ids(scene), (std::vector<int>{2, 3}));  // visib_fract 0.95, 0.6; 0.3 is below 0.5; obj_id 2 is not K
  EXPECT_DOUBLE_EQ(scene.candidates[0].visible_fraction, 0.95);
  EXPECT_TRUE(scene.candidates[0].camera_from_part.translation().isApprox(Eigen::Vector3d(0.05, 0, 0.95)));
  const Eigen::Matrix3d R = scene.candidates[0].camera_from_part.linear();
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(scene.camera.intrinsics.width, 160);  // the camera file has no size: the depth map's
  EXPECT_EQ(scene.camera.intrinsics.height, 120);
  EXPECT_DOUBLE_EQ(scene.camera.intrinsics.fx, 200);
  EXPECT_DOUBLE_EQ(scene.depth_metres_per_count, 1e-4);
  EXPECT_EQ(scene.depth_path, (scene_folder() / "depth" / "000000.png").string());
  EXPECT_TRUE(fs::path(scene.depth_path).is_absolute());
  EXPECT_TRUE(scene.color_path.empty());
  EXPECT_EQ(scene.part_unit, "mm");
  EXPECT_TRUE(fs::path(scene.part_path).is_absolute());
  EXPECT_TRUE(scene.directory.empty());
  const nlohmann::json record = nlohmann::json::parse(scene.generator_json).at("bop");
  EXPECT_EQ(record.at("source"), "ground truth");
  EXPECT_EQ(record.at("instances"), 3);
  EXPECT_EQ(record.at("passed"), 2);
  EXPECT_EQ(record.at("kept"), 2);

  BopSceneRequest all = Request();
  all.min_visible = 0;
  EXPECT_EQ(Ids(SceneFromBop(all)), (std::vector<int>{2, 3, 0}));
  all.top = 1;
  EXPECT_EQ(Ids(SceneFromBop(all)), (std::vector<int>{2}));
  // Without a threshold the visible fractions may be absent: the file's order.
  fs::remove(scene_folder() / "scene_gt_info.json");
  all.top = 0;
  const SceneDescription unranked = SceneFromBop(all);
  EXPECT_EQ(Ids(unranked), (std::vector<int>{0, 2, 3}));
  EXPECT_TRUE(std::isnan(unranked.candidates[0].visible_fraction));
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError, "scene_gt_info.json: no such file");
}

TEST_F(BopDataset, EstimatesOfAResultsCsvBestScoreFirst) {
  dir.write("results.csv",
            "scene_id,im_id,obj_id,score,R,t,time\n"
            "1,0,1,0.2,1 0 0 0 1 0 0 0 1,0 0 900,0.5\n"
            "1,0,1,0.8,1 0 0 0 1 0 0 0 1,10 20 910,0.5\n"
            "1,0,2,0.99,1 0 0 0 1 0 0 0 1,0 0 900,0.5\n"
            "1,3,1,0.99,1 0 0 0 1 0 0 0 1,0 0 900,0.5\n"
            "2,0,1,0.99,1 0 0 0 1 0 0 0 1,0 0 900,0.5\n"
            "1,0,1,0.5,1 0 0 0 1 0 0 0 1,-10 0 920,0.5\n");
  BopSceneRequest r = Request();
  r.estimates_path = dir.file("results.csv");
  const SceneDescription scene = SceneFromBop(r);
  EXPECT_EQ(Ids(scene), (std::vector<int>{3, 7, 2}));  // the lines, by score 0.8, 0.5, 0.2
  EXPECT_TRUE(scene.candidates[0].camera_from_part.translation().isApprox(Eigen::Vector3d(0.01, 0.02, 0.91)));
  EXPECT_TRUE(std::isnan(scene.candidates[0].visible_fraction));
  r.min_score = 0.4;
  EXPECT_EQ(Ids(SceneFromBop(r)), (std::vector<int>{3, 7}));
  // The ground truth is not needed (a test split keeps it private).
  fs::remove(scene_folder() / "scene_gt.json");
  EXPECT_EQ(SceneFromBop(r).candidates.size(), 2u);

  r.min_score = 0.9;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "results.csv: no estimate of obj_id 1 for scene 1, image 0 with score >= 0.9 \\(the "
                                 "best of its 3 is 0.8\\)");
  r.obj_id = 4;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "results.csv: no estimate of obj_id 4 for scene 1, image 0 \\(its estimates there are "
                                 "of obj_ids 1, 2\\)");
  dir.write("other.csv", "5,0,1,0.9,1 0 0 0 1 0 0 0 1,0 0 900,-1\n");
  r.estimates_path = dir.file("other.csv");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "other.csv: no estimate for scene 1, image 0$");
}

TEST_F(BopDataset, ASensorSelectsItsOwnFiles) {
  // A multi-sensor scene folder (IPD, XYZ-IBD): every file carries the sensor's name.
  for (const char* name : {"scene_camera.json", "scene_gt.json", "scene_gt_info.json"}) {
    const std::string stem = fs::path(name).stem().string();
    fs::rename(scene_folder() / name, scene_folder() / (stem + "_photoneo.json"));
  }
  fs::rename(scene_folder() / "depth", scene_folder() / "depth_photoneo");
  fs::create_directories(scene_folder() / "gray_photoneo");
  WritePng(ImageU8(ImageU8::Constant(120, 160, 128)), (scene_folder() / "gray_photoneo" / "000000.png").string());
  WriteCamera("scene_camera_cam1.json", {0});
  BopSceneRequest r = Request();
  r.sensor = "photoneo";
  const SceneDescription scene = SceneFromBop(r);
  EXPECT_EQ(Ids(scene), (std::vector<int>{2, 3}));
  EXPECT_EQ(scene.depth_path, (scene_folder() / "depth_photoneo" / "000000.png").string());
  EXPECT_EQ(scene.color_path, (scene_folder() / "gray_photoneo" / "000000.png").string());
  r.sensor = "";
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "000001/scene_camera.json: no such file; the scene's sensors are cam1, photoneo "
                                 "\\(scene_camera_<sensor>.json\\): choose one");
  r.sensor = "cam1";  // its camera file but no depth maps
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "depth_cam1/000000.png: no such depth map \\(view 0\\)");
  r.sensor = "../x";
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "BOP sensor '../x': expected a name of letters");
  // A colour PNG of another size than the depth map's is not this view's.
  WritePng(ImageU8(ImageU8::Constant(60, 80, 128)), (scene_folder() / "gray_photoneo" / "000000.png").string());
  r.sensor = "photoneo";
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "gray_photoneo/000000.png: the colour image is 80 x 60, the depth map 160 x 120");
}

TEST_F(BopDataset, RefusesMissingViewsObjectsFieldsAndFolders) {
  BopSceneRequest r = Request();
  r.view = 5;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "test/000001/depth/000005.png: no such depth map \\(view 5\\)");
  WritePlane(scene_folder() / "depth" / "000005.png", 160, 120);
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "scene_camera.json: expected an entry for image id '5', got none");
  r.view = 3;  // in the camera file, not in the ground truth
  WritePlane(scene_folder() / "depth" / "000003.png", 160, 120);
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "scene_gt.json: expected an entry for image id '3', got none");
  r = Request();
  r.obj_id = 7;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "scene_gt.json: \\[\"0\"\\]: no instance of obj_id 7 \\(the image has obj_ids 1, "
                                 "2\\)");
  r = Request();
  r.min_visible = 0.99;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError,
                                 "scene_gt_info.json: \\[\"0\"\\]: no instance of obj_id 1 with visib_fract >= 0.99 "
                                 "\\(the most visible of its 3 is 0.95\\)");
  dir.write("test/000001/scene_gt_info.json", R"({"0": [{"visib_fract": 0.3}]})");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError,
                                 "scene_gt_info.json: \\[\"0\"\\]: expected 4 entries, one per instance of "
                                 ".*scene_gt.json: \\[\"0\"\\], got 1");
  dir.write("test/000001/scene_gt.json", R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "obj_id": 1}]})");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError,
                                 "scene_gt.json: \\[\"0\"\\]\\[0\\].cam_t_m2c: expected 3 numbers, got nothing");
  dir.write("test/000001/scene_camera.json", R"({"0": {"depth_scale": 0.1}})");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError,
                                 "scene_camera.json: \\[\"0\"\\]: expected an object with 'cam_K'");
  fs::remove(scene_folder() / "scene_gt.json");
  WriteCamera("scene_camera.json", {0});
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError,
                                 "scene_gt.json: no such file \\(a split without public ground truth: take a pose "
                                 "estimator's results CSV instead\\)");

  r = Request();
  r.scene = 2;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "test/000002: no such scene folder \\(scene 2\\)");
  r = Request();
  r.dataset = dir.file("nowhere");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "nowhere: no such folder \\(expected a BOP split folder");
  r = Request();
  r.part_path = dir.file("obj_000009.ply");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "obj_000009.ply: no such part file");
  r = Request();
  r.min_visible = 1.5;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "min_visible: expected a visible fraction in \\[0, 1\\]");
  r = Request();
  r.view = 1000000;
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(r), InputError, "BOP view: expected an integer in 0..999999");
}

TEST_F(BopDataset, RefusesDepthMapsThatAreNotTheCamerasSixteenBitMap) {
  const fs::path depth = scene_folder() / "depth" / "000000.png";
  WritePng(ImageU8(ImageU8::Constant(120, 160, 200)), depth.string());
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError,
                                 "depth/000000.png: expected a 16-bit single-channel depth image, got 8-bit grey");
  dir.write("test/000001/depth/000000.png", "");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError, "depth/000000.png: not a PNG file");
  // Half the resolution of cam_K's: the principal point (79.5, 59.5) would be the map's corner.
  WritePlane(depth, 80, 60);
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError,
                                 "depth/000000.png: the depth map is 80 x 60, but cam_K of .*scene_camera.json has its "
                                 "principal point at \\(79.5, 59.5\\), which implies about 160 x 120");
  fs::remove(depth);
  dir.write("test/000001/depth/000000.tif", "II*");
  BESTPICK_EXPECT_THROWS_MESSAGE(SceneFromBop(Request()), InputError,
                                 "depth/000000.tif: depth maps are read as 16-bit PNG only");
}

TEST_F(BopDataset, ADepthMapWithoutOneValidPixelGivesNoPickAndSaysWhy) {
  const gripper::Gripper gripper = gripper::Gripper::Default();
  const cycle::CycleResult seen = cycle::RunCycle(SceneFromBop(Request()), quality::GraspSet{}, gripper);
  EXPECT_TRUE(seen.notes.empty());
  EXPECT_TRUE(seen.pile.has_measurement());

  WritePlane(scene_folder() / "depth" / "000000.png", 160, 120, 0);
  const SceneDescription scene = SceneFromBop(Request());  // a valid file: what it holds is the cycle's matter
  const cycle::CycleResult blind = cycle::RunCycle(scene, quality::GraspSet{}, gripper);
  ASSERT_EQ(blind.notes.size(), 1u);
  EXPECT_NE(blind.notes[0].find("depth/000000.png: the depth map has no valid pixel"), std::string::npos)
      << blind.notes[0];
  EXPECT_TRUE(blind.picks.picks.empty());
  EXPECT_EQ(blind.picks.clear_per_candidate, (std::vector<int>{0, 0}));
  EXPECT_FALSE(blind.pile.has_measurement());
  EXPECT_EQ(blind.pile.num_instances(), 2);
  const nlohmann::json picks = nlohmann::json::parse(cycle::CycleToJson(blind, {}, quality::GraspSet{}, ""));
  EXPECT_EQ(picks.at("notes")[0], blind.notes[0]);
  EXPECT_TRUE(picks.at("picks").empty());
  EXPECT_EQ(picks.at("candidates").size(), 2u);
  const nlohmann::json seen_picks = nlohmann::json::parse(cycle::CycleToJson(seen, {}, quality::GraspSet{}, ""));
  EXPECT_TRUE(seen_picks.at("notes").empty());
}

}  // namespace
}  // namespace bestpick::io
