// Cameras, calibrations and scenes that the hostile-input campaign saw accepted: implausible intrinsics,
// a Q that is NaN or zero beside K1, a camera size that does not match the images, a broken depth map beside a
// stereo pair. Each is refused with one line naming the file or field.
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/perception/disparity.hpp"
#include "bestpick/perception/outliers.hpp"
#include "bestpick/perception/surface.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "test_util.hpp"

namespace bestpick::io {
// The test speaks the modules around this one.
using namespace bestpick::perception;
using namespace bestpick::pile;
namespace {

TEST(PinholeCamera, RefusesImplausibleIntrinsics) {
  PinholeCamera c;
  EXPECT_NO_THROW(c.Validate("cam"));
  for (const double f : {1e-300, 0.5, 1e300, std::numeric_limits<double>::quiet_NaN()}) {
    c = {};
    c.fx = f;
    BESTPICK_EXPECT_THROWS_MESSAGE(c.Validate("cam"), InputError,
                                   "^cam: expected focal lengths fx, fy of 1 to 1e\\+06 pixels");
  }
  c = {};
  c.width = 1000000;
  c.height = 1000000;
  BESTPICK_EXPECT_THROWS_MESSAGE(c.Validate("cam"), InputError,
                                 "^cam: expected an image size of 1 to 20000 pixels a side, got 1000000 x 1000000$");
  c = {};
  c.cx = 1e9;
  BESTPICK_EXPECT_THROWS_MESSAGE(c.Validate("cam"), InputError, "^cam: expected a principal point");
  StereoCamera pair;
  pair.baseline = 1e6;
  BESTPICK_EXPECT_THROWS_MESSAGE(pair.Validate("cam"), InputError,
                                 "^cam: expected a baseline of 0.1 mm to 10 m, got 1e\\+06 m$");
}

class CalibrationFiles : public ::testing::Test {
 protected:
  testing::ScratchDir dir;
  std::string good;
  void SetUp() override {
    SaveStereoCalibration(StereoCamera{}, dir.file("good.yml"));
    good = ReadFile(dir.file("good.yml"));
  }
  // The saved file with its Q entry's data replaced.
  std::string WithQ(const std::string& data) const {
    const size_t q = good.find("Q: !!opencv-matrix");
    const size_t start = good.find("data: [", q), end = good.find(']', start);
    return good.substr(0, start) + "data: [" + data + good.substr(end);
  }
};

TEST_F(CalibrationFiles, RefuseAQBesideK1ThatIsNanZeroOrDisagrees) {
  ASSERT_NE(good.find("K1"), std::string::npos);
  ASSERT_NE(good.find("Q: !!opencv-matrix"), std::string::npos);
  EXPECT_NO_THROW(LoadStereoCalibration(dir.file("good.yml")));
  std::string nan;
  for (int i = 0; i < 16; ++i) nan += std::string(i ? ", " : "") + ".Nan";
  dir.write("nan.yml", WithQ(nan));
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("nan.yml")), InputError,
                                 "nan.yml: entry 'Q' has non-finite values$");
  std::string zeros;
  for (int i = 0; i < 16; ++i) zeros += std::string(i ? ", " : "") + "0.";
  dir.write("zero.yml", WithQ(zeros));
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("zero.yml")), InputError,
                                 "zero.yml: entry 'Q': expected the reprojection matrix of a rectified pair");
  // A valid Q of another focal length.
  dir.write("other.yml",
            WithQ("1., 0., 0., -319.5, 0., 1., 0., -239.5, 0., 0., 0., 500., 0., 0., 8.3333333333333339, 0."));
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("other.yml")), InputError,
                                 "other.yml: entry 'Q' disagrees with 'K1' and 'T'");
}

// The fuzzer's calibrations: a damaged matrix size made OpenCV allocate 17 GB; a damaged tag threw std::length_error.
TEST_F(CalibrationFiles, RefuseDamagedMatricesBeforeOpenCvAllocatesThem) {
  const std::string regressions = std::string(BESTPICK_SOURCE_DIR) + "/tests/fuzz/regressions/calibration/";
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(regressions + "matrix-of-17-gb.yml"), InputError,
                                 "matrix-of-17-gb.yml: entry 'T': expected a matrix of at most 16 x 16");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(regressions + "length-error.yml"), InputError,
                                 "length-error.yml: ");
  std::string huge = good;
  huge.replace(huge.find("rows: 3"), 7, "rows: 2000000000");
  dir.write("huge.yml", huge);
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("huge.yml")), InputError,
                                 "huge.yml: entry 'K1': expected a matrix of at most 16 x 16, got 2000000000 x 3");
}

TEST_F(CalibrationFiles, RefuseBrokenYamlInOneLineWithoutOpenCvsText) {
  dir.write("broken.yml", "%YAML:1.0\n---\nK1: !!opencv-matrix\n   rows: [3\n  cols: {\n");
  try {
    LoadStereoCalibration(dir.file("broken.yml"));
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind(dir.file("broken.yml") + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find("persistence"), std::string::npos) << message;
    EXPECT_EQ(message.find("in function"), std::string::npos) << message;
  }
}

TEST_F(CalibrationFiles, ACrashOfOpenCvsParserIsAnInputErrorNamingTheFile) {
  // The fuzzer's input that made cv::FileStorage dereference null: it now crashes only the parser's child process.
  const std::string crash =
      std::string(BESTPICK_SOURCE_DIR) + "/tests/fuzz/regressions/calibration/opencv-filestorage-segv.yml";
  ASSERT_TRUE(std::filesystem::is_regular_file(crash));
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(crash), InputError,
                                 "^" + crash +
                                     ": not a readable OpenCV FileStorage file: OpenCV could not parse it: "
                                     "it crashed \\(Segmentation fault\\)$");
}

TEST_F(CalibrationFiles, AnEntryThatIsNotAMatrixIsNamed) {
  dir.write("scalar.yml", "%YAML:1.0\n---\nQ: 3\n");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("scalar.yml")), InputError,
                                 "scalar.yml: entry 'Q' is not an OpenCV matrix$");
  dir.write("channels.yml",
            "%YAML:1.0\n---\nQ: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: \"3d\"\n   data: [" +
                std::string("0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, ") +
                "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("channels.yml")), InputError,
                                 "channels.yml: entry 'Q' is not an OpenCV matrix$");
}

class DemoScene : public ::testing::Test {
 protected:
  SceneDescription scene = io::LoadScene(testing::ProjectData("demo_pile/scene.json"));
  testing::ScratchDir dir;
};

TEST_F(DemoScene, RefusesACameraSizeThatDoesNotMatchTheImages) {
  ASSERT_FALSE(scene.left_path.empty());
  for (const auto& [width, height] : {std::pair{320, 240}, {641, 480}, {1, 1}}) {
    SceneDescription wrong = scene;
    wrong.camera.intrinsics.width = width;
    wrong.camera.intrinsics.height = height;
    BESTPICK_EXPECT_THROWS_MESSAGE(
        io::PileModelFromScene(wrong), InputError,
        "left.png: the image is 640 x 480, the scene's camera \\(camera.width, camera.height\\) " +
            std::to_string(width) + " x " + std::to_string(height) + "$");
  }
}

TEST_F(DemoScene, RefusesABrokenDepthMapBesideTheStereoPair) {
  ASSERT_FALSE(scene.depth_path.empty());
  const std::string depth = ReadFile(scene.Resolve(scene.depth_path));
  dir.write("truncated.png", depth.substr(0, 20));
  dir.write("hostname", "a-machine\n");
  ImageU8 grey(480, 640);
  grey.setZero();
  WritePng(grey, dir.file("grey.png"));
  const struct {
    std::string path, expected;
  } cases[] = {{dir.file("truncated.png"), "truncated.png: not a readable PNG file"},
               {dir.path_string(), "no such file|is a directory"},
               {dir.file("hostname"), "hostname: not a PNG file$"},
               {dir.file("grey.png"), "grey.png: expected a 16-bit single-channel depth image$"},
               {dir.file("missing.png"), "missing.png: no such file"}};
  for (const auto& c : cases) {
    SceneDescription broken = scene;
    broken.depth_path = c.path;
    BESTPICK_EXPECT_THROWS_MESSAGE(io::PileModelFromScene(broken), InputError, c.expected);
  }
}

// The online functions' refusals speak of the user's data (the stereo pair, the depth map, the box), not of C++
// function names, which used to start them ("ComputeDisparity: ...", "PileModel::Collides: ...").
TEST_F(DemoScene, OnlineRefusalsNameTheDataNotTheFunction) {
  const PileModel model = io::PileModelFromScene(scene);
  ImageF map = ImageF::Constant(48, 64, 1.0f), out;
  Mask invalid = Mask::Zero(24, 32), out_invalid;
  const struct {
    std::function<void()> call;
    std::string expected;
  } cases[] = {
      {[] { ComputeDisparity(ImageU8(), ImageU8()); }, "^stereo pair: the images are empty$"},
      {[] { ComputeDisparity(ImageU8::Zero(48, 64), ImageU8::Zero(48, 32)); },
       "^stereo pair: the left image is 64 x 48, the right one 32 x 48: expected the same size$"},
      {[&] { CullOutliers(map, invalid); },
       "^depth map: the invalid mask is 32 x 24, the map 64 x 48: expected the same size$"},
      {[&] { DownsampleMap(map, invalid, 2, out, out_invalid); },
       "^depth map: the invalid mask is 32 x 24, the map 64 x 48: expected the same size$"},
      {[&] { model.Collides(Eigen::Vector3d(0.01, 0, 0.01), Eigen::Isometry3d::Identity()); },
       "^box size: expected three finite lengths > 0$"},
      {[&] {
         Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
         pose.translation().x() = std::nan("");
         model.Collides(Eigen::Vector3d::Constant(0.01), pose);
       },
       "^box pose: expected finite values$"},
  };
  for (const auto& c : cases) BESTPICK_EXPECT_THROWS_MESSAGE(c.call(), InputError, c.expected);
}

}  // namespace
}  // namespace bestpick::io
