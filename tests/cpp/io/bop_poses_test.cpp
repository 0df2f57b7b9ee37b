// The BOP pose files: scene_gt.json, scene_gt_info.json and the results CSV of pose estimators, read back in
// metres, and every bad input refused with the file, the field and what was expected.
#include <cmath>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/io/bop_poses.hpp"
#include "test_util.hpp"

namespace bestpick::io {
namespace {

class BopPoseFiles : public ::testing::Test {
 protected:
  testing::ScratchDir dir;
};

// A rotation of 90° about z, row-major, as BOP writes it.
constexpr const char* kRz90 = "[0, -1, 0, 1, 0, 0, 0, 0, 1]";

TEST_F(BopPoseFiles, GroundTruthInMetresInNumericOrderOfImages) {
  dir.write("scene_gt.json", std::string(R"({
    "10": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [10.5, -20, 900], "obj_id": 3}],
    "2": [{"cam_R_m2c": )") + kRz90 +
                                 R"(, "cam_t_m2c": [0, 0, 1000], "obj_id": 1},
          {"cam_R_m2c": [0.99999, 0, 0, 0, 1, 0, 0, 0, 1.00001], "cam_t_m2c": [-50, 30, 1200], "obj_id": 1}]
  })");
  const BopGroundTruth truth = LoadBopGroundTruth(dir.file("scene_gt.json"));
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth.begin()->first, 2);  // 2 before 10
  const std::vector<BopPose>& two = truth.at(2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].obj_id, 1);
  EXPECT_TRUE(two[0].camera_from_model.translation().isApprox(Eigen::Vector3d(0, 0, 1.0)));
  // R x maps the model's x axis onto the camera's y axis.
  EXPECT_TRUE((two[0].camera_from_model.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  // Within the tolerance, a rotation printed with few digits is made exactly orthonormal.
  const Eigen::Matrix3d R = two[1].camera_from_model.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(R(0, 0), 1.0, 1e-4);
  EXPECT_DOUBLE_EQ(truth.at(10)[0].camera_from_model.translation().x(), 0.0105);
}

TEST_F(BopPoseFiles, GroundTruthRefusesMissingFieldsBadRotationsAndMetres) {
  const std::string identity = "[1, 0, 0, 0, 1, 0, 0, 0, 1]";
  const struct {
    std::string text;
    const char* expected;
  } cases[] = {
      {"[]", "gt.json: expected an object of image ids, got an array of 0"},
      {R"({"a": []})", "gt.json: expected image ids \\(integers >= 0\\) as keys, got \"a\""},
      {R"({"1": [], "01": []})", "gt.json: image id 1 is given twice"},
      {R"({"0": [{"cam_R_m2c": )" + identity + R"(, "obj_id": 1}]})",
       "gt.json: \\[\"0\"\\]\\[0\\].cam_t_m2c: expected 3 numbers, got nothing \\(the field is missing\\)"},
      {R"({"0": [{"cam_R_m2c": )" + identity + R"(, "cam_t_m2c": [0, 0, 900]}]})",
       "gt.json: \\[\"0\"\\]\\[0\\].obj_id: expected an integer in 0..2147483647, got nothing"},
      {R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0], "cam_t_m2c": [0, 0, 900], "obj_id": 1}]})",
       "gt.json: \\[\"0\"\\]\\[0\\].cam_R_m2c: expected 9 numbers, got 8"},
      {R"({"0": [{"cam_R_m2c": [2, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 900], "obj_id": 1}]})",
       "gt.json: \\[\"0\"\\]\\[0\\].cam_R_m2c: expected a rotation \\(orthonormal within 0.001, determinant \\+1\\), "
       "got max \\|R\\^T R - I\\| = 3"},
      {R"({"0": [{"cam_R_m2c": [-1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 900], "obj_id": 1}]})",
       "cam_R_m2c: expected a rotation .*det = -1"},
      {R"({"0": [{"cam_R_m2c": )" + identity + R"(, "cam_t_m2c": [0.01, -0.02, 0.9], "obj_id": 1}]})",
       "gt.json: \\[\"0\"\\]\\[0\\].cam_t_m2c: t looks like metres \\(every component below 10 mm\\); BOP expects "
       "millimetres"},
      {R"({"0": [{"cam_R_m2c": )" + identity + R"(, "cam_t_m2c": [0, 0, 2e9], "obj_id": 1}]})",
       "cam_t_m2c: expected a translation within 1 km"},
  };
  for (const auto& c : cases) {
    dir.write("gt.json", c.text);
    BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopGroundTruth(dir.file("gt.json")), InputError, c.expected);
  }
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopGroundTruth(dir.file("none.json")), InputError, "none.json: no such file");
}

TEST_F(BopPoseFiles, VisibleFractionsPerImageInOrder) {
  dir.write("info.json", R"({"0": [{"visib_fract": 0.25, "px_count_all": 100}, {"visib_fract": 1}], "3": []})");
  const BopVisibleFractions fractions = LoadBopVisibleFractions(dir.file("info.json"));
  EXPECT_EQ(fractions.at(0), (std::vector<double>{0.25, 1.0}));
  EXPECT_TRUE(fractions.at(3).empty());
  dir.write("info.json", R"({"0": [{"visib_fract": 1.5}]})");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopVisibleFractions(dir.file("info.json")), InputError,
                                 "info.json: \\[\"0\"\\]\\[0\\].visib_fract: expected a number in \\[0, 1\\], got 1.5");
  dir.write("info.json", R"({"0": [{"px_count_all": 100}]})");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopVisibleFractions(dir.file("info.json")), InputError,
                                 "info.json: \\[\"0\"\\]\\[0\\].visib_fract: expected a number in \\[0, 1\\], got "
                                 "nothing");
}

TEST_F(BopPoseFiles, ResultsCsvWithAndWithoutHeaderAndCrLf) {
  dir.write("results.csv",
            "scene_id,im_id,obj_id,score,R,t,time\r\n"
            "1,0,5,0.9,0 -1 0 1 0 0 0 0 1,100 -20.5 950,0.12\r\n"
            "\r\n"
            "1, 3 ,2,-0.5,1 0 0 0 1 0 0 0 1,0 0 1000,-1");  // BOP's writer ends without a newline
  const std::vector<BopEstimate> rows = LoadBopResults(dir.file("results.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].scene_id, 1);
  EXPECT_EQ(rows[0].im_id, 0);
  EXPECT_EQ(rows[0].pose.obj_id, 5);
  EXPECT_DOUBLE_EQ(rows[0].score, 0.9);
  EXPECT_DOUBLE_EQ(rows[0].time, 0.12);
  EXPECT_EQ(rows[0].line, 2);
  EXPECT_TRUE(rows[0].pose.camera_from_model.translation().isApprox(Eigen::Vector3d(0.1, -0.0205, 0.95)));
  EXPECT_TRUE((rows[0].pose.camera_from_model.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(rows[1].im_id, 3);
  EXPECT_DOUBLE_EQ(rows[1].score, -0.5);
  EXPECT_DOUBLE_EQ(rows[1].time, -1);
  EXPECT_EQ(rows[1].line, 4);
  dir.write("plain.csv", "2,7,1,1,1 0 0 0 1 0 0 0 1,0 0 800,-1\n");
  EXPECT_EQ(LoadBopResults(dir.file("plain.csv")).at(0).scene_id, 2);
  dir.write("empty.csv", "");
  EXPECT_TRUE(LoadBopResults(dir.file("empty.csv")).empty());
}

TEST_F(BopPoseFiles, ResultsCsvRefusesColumnsNanRotationsAndMetres) {
  const std::string R = "1 0 0 0 1 0 0 0 1", t = "0 0 900";
  const struct {
    std::string line;
    const char* expected;
  } cases[] = {
      {"1,0,5,0.9," + R + "," + t,
       "r.csv: line 2: expected 7 comma-separated fields \\(scene_id,im_id,obj_id,score,R,t,time\\), got 6"},
      {"1,0,5,0.9," + R + "," + t + ",-1,extra", "r.csv: line 2: expected 7 comma-separated fields .*got 8"},
      {"1,0,5,nan," + R + "," + t + ",-1", "r.csv: line 2, score: expected a finite number, got 'nan'"},
      {"1,0,5,0.9,1 0 0 0 NaN 0 0 0 1," + t + ",-1", "r.csv: line 2, R\\[4\\]: expected a finite number, got 'NaN'"},
      {"1,0,5,0.9," + R + ",0 inf 900,-1", "r.csv: line 2, t\\[1\\]: expected a finite number, got 'inf'"},
      {"1,0,5,0.9,1 0 0 0 1 0 0 0," + t + ",-1", "r.csv: line 2, R: expected 9 numbers separated by spaces, got 8"},
      {"1,0,5,0.9," + R + ",0 0,-1", "r.csv: line 2, t: expected 3 numbers separated by spaces, got 2"},
      {"1,0,5,0.9,1 0 0 0 1 0 0 0.5 1," + t + ",-1",
       "r.csv: line 2, R: expected a rotation \\(orthonormal within 0.001, determinant \\+1\\), got max"},
      {"1,0,5,0.9," + R + ",0.01 0.02 0.9,-1",
       "r.csv: line 2, t: t looks like metres \\(every component below 10 mm\\); BOP expects millimetres"},
      {"-1,0,5,0.9," + R + "," + t + ",-1", "r.csv: line 2, scene_id: expected an integer >= 0, got '-1'"},
      {"1,x,5,0.9," + R + "," + t + ",-1", "r.csv: line 2, im_id: expected an integer >= 0, got 'x'"},
      {"1,0,5,0.9," + R + "," + t + ",\x01\xff", "r.csv: line 2, time: expected a number, got '\\?\\?'"},
  };
  for (const auto& c : cases) {
    dir.write("r.csv", "scene_id,im_id,obj_id,score,R,t,time\n" + c.line + "\n");
    BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopResults(dir.file("r.csv")), InputError, c.expected);
  }
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopResults(dir.file("none.csv")), InputError, "none.csv: no such file");
}

}  // namespace
}  // namespace bestpick::io
