// The scene module's inputs: cameras, the bin, images, calibration and scene files, SGBM arguments.
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/disparity.hpp"
#include "bestpick/perception/image.hpp"
#include "bestpick/pile/bin.hpp"
#include "test_util.hpp"

namespace bestpick::io {
// The test speaks the modules around this one.
using namespace bestpick::perception;
using namespace bestpick::pile;
namespace {

using testing::ScratchDir;

TEST(Camera, ReprojectionMatrixInvertsTheDisparityOfAPoint) {
  StereoCamera camera;
  const Eigen::Vector3d point(0.05, -0.03, 0.9);  // left camera frame
  const Eigen::Vector2d left = camera.intrinsics.Project(point);
  const Eigen::Vector3d in_right = point - Eigen::Vector3d(camera.baseline, 0, 0);
  const Eigen::Vector2d right = camera.intrinsics.Project(in_right);
  EXPECT_NEAR(left.y(), right.y(), 1e-12);
  const double d = left.x() - right.x();
  EXPECT_NEAR(d, camera.intrinsics.fx * camera.baseline / point.z(), 1e-9);
  const Eigen::Vector4d h = camera.ReprojectionQ() * Eigen::Vector4d(left.x(), left.y(), d, 1);
  EXPECT_LT((h.head<3>() / h.w() - point).norm(), 1e-12);
}

TEST(Camera, LookingDownSeesTheWorldPointAtTheImageCentreOfTheHead) {
  const StereoCamera camera = StereoCamera::LookingDown(Eigen::Vector3d(0.1, 0.2, 0), 1.0);
  const Eigen::Vector3d middle = camera.world_from_middle().translation();
  EXPECT_LT((middle - Eigen::Vector3d(0.1, 0.2, 1.0)).norm(), 1e-12);
  const Eigen::Vector3d p = camera.world_from_middle().inverse() * Eigen::Vector3d(0.1, 0.2, 0);
  EXPECT_LT((p - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);  // straight ahead, 1 m away
  // World +x is image right, world +y is image up.
  const Eigen::Vector3d x = camera.world_from_left.inverse() * Eigen::Vector3d(0.2, 0.2, 0);
  const Eigen::Vector3d y = camera.world_from_left.inverse() * Eigen::Vector3d(0.1, 0.3, 0);
  EXPECT_GT(x.x(), p.x());
  EXPECT_LT(y.y(), p.y());
}

TEST(Camera, RejectsBadIntrinsics) {
  PinholeCamera c;
  c.fx = 0;
  BESTPICK_EXPECT_THROWS_MESSAGE(c.Validate("cam"), InputError,
                                 "cam: expected focal lengths fx, fy of 1 to 1e\\+06 pixels");
  c = PinholeCamera();
  c.width = 0;
  BESTPICK_EXPECT_THROWS_MESSAGE(c.Validate("cam"), InputError, "expected an image size of 1 to 20000 pixels a side");
  Eigen::Matrix3d K = PinholeCamera().K();
  K(0, 1) = 0.5;
  BESTPICK_EXPECT_THROWS_MESSAGE(PinholeCamera::FromK(K, 640, 480), InputError, "intrinsic matrix");
}

TEST(Bin, MeshIsClosedWithTheVolumeOfItsBoxes) {
  Bin bin;
  const mesh::MassProperties mass = mesh::ComputeMassProperties(bin.Mesh());
  const double t = bin.wall_thickness;
  const double floor = (bin.inner_x + 2 * t) * (bin.inner_y + 2 * t) * bin.floor_thickness;
  const double walls = 2 * t * (bin.inner_y + 2 * t) * bin.wall_height + 2 * t * bin.inner_x * bin.wall_height;
  EXPECT_NEAR(mass.volume, floor + walls, 1e-12);
  EXPECT_TRUE(bin.InnerContains(Eigen::Vector3d(0.19, -0.14, 0.05)));
  EXPECT_FALSE(bin.InnerContains(Eigen::Vector3d(0.21, 0, 0.05)));
  EXPECT_FALSE(bin.InnerContains(Eigen::Vector3d(0, 0, -0.001)));
  EXPECT_TRUE(bin.InnerContains(Eigen::Vector3d(0, 0, -0.001), 0.002));
}

TEST(Bin, RejectsNonPositiveSizes) {
  Bin bin;
  bin.wall_height = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(bin.Validate(), InputError, "bin.wall_height: expected a positive size");
}

TEST(Image, PngRoundTripsEightAndSixteenBits) {
  ScratchDir dir;
  ImageU8 grey(3, 4);
  grey << 0, 1, 2, 3, 4, 5, 6, 7, 250, 251, 252, 255;
  WritePng(grey, dir.file("grey.png"));
  EXPECT_EQ(ReadGrayImage(dir.file("grey.png")), grey);
  ImageU16 depth(2, 2);
  depth << 0, 1000, 65535, 12345;
  WritePng(depth, dir.file("depth.png"));
  EXPECT_EQ(ReadDepthPng(dir.file("depth.png")), depth);
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadDepthPng(dir.file("grey.png")), InputError, "16-bit single-channel");
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadGrayImage(dir.file("none.png")), InputError, "none.png: no such image");
  WriteFileAtomic(dir.file("junk.png"), "not a png");
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadGrayImage(dir.file("junk.png")), InputError, "junk.png: not a PNG file");
  // Only the two images and the junk file: no temporary left behind.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path_string()), {}), 3);
}

TEST(Image, DepthCountsRoundTripAndRefuseOverflow) {
  ImageF depth(1, 3);
  depth << 0.0f, 0.9876f, 1.5f;
  const ImageU16 counts = DepthToCounts(depth, 1e-4);
  EXPECT_EQ(counts(0, 0), 0);
  EXPECT_EQ(counts(0, 1), 9876);
  EXPECT_NEAR(CountsToDepth(counts, 1e-4)(0, 2), 1.5f, 1e-6);
  depth(0, 2) = 7.0f;
  BESTPICK_EXPECT_THROWS_MESSAGE(DepthToCounts(depth, 1e-4), InputError, "does not fit in 16 bits");
  BESTPICK_EXPECT_THROWS_MESSAGE(DepthToCounts(depth, 0), InputError, "positive metres-per-count");
}

TEST(StereoCalibration, RoundTripsThroughOpenCvYaml) {
  ScratchDir dir;
  StereoCamera camera;
  camera.intrinsics.fx = camera.intrinsics.fy = 700.5;
  camera.intrinsics.cx = 321.25;
  camera.baseline = 0.1;
  SaveStereoCalibration(camera, dir.file("calib.yml"));
  const StereoCamera back = LoadStereoCalibration(dir.file("calib.yml"));
  EXPECT_DOUBLE_EQ(back.intrinsics.fx, 700.5);
  EXPECT_DOUBLE_EQ(back.intrinsics.cx, 321.25);
  EXPECT_DOUBLE_EQ(back.baseline, 0.1);
  EXPECT_EQ(back.intrinsics.width, 640);
  EXPECT_LT((back.ReprojectionQ() - camera.ReprojectionQ()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(StereoCalibration, AFileReadAgainGivesItsOwnBytesCamera) {
  // The parse of a path and its bytes is remembered: reading the file again gives the same camera, and a file
  // rewritten under the same path gives the new one.
  ScratchDir dir;
  StereoCamera camera;
  camera.intrinsics.fx = camera.intrinsics.fy = 700.5;
  camera.baseline = 0.1;
  SaveStereoCalibration(camera, dir.file("calib.yml"));
  EXPECT_DOUBLE_EQ(LoadStereoCalibration(dir.file("calib.yml")).intrinsics.fx, 700.5);
  EXPECT_DOUBLE_EQ(LoadStereoCalibration(dir.file("calib.yml")).intrinsics.fx, 700.5);
  camera.intrinsics.fx = camera.intrinsics.fy = 650.0;
  camera.baseline = 0.2;
  SaveStereoCalibration(camera, dir.file("calib.yml"));
  const StereoCamera rewritten = LoadStereoCalibration(dir.file("calib.yml"));
  EXPECT_DOUBLE_EQ(rewritten.intrinsics.fx, 650.0);
  EXPECT_DOUBLE_EQ(rewritten.baseline, 0.2);
  // A broken file under a path that once held a good one is still refused.
  WriteFileAtomic(dir.file("calib.yml"), "%YAML:1.0\n---\nK1: [1, 2\n");
  EXPECT_THROW(LoadStereoCalibration(dir.file("calib.yml")), InputError);
}

TEST(StereoCalibration, ReadsQAloneAndRefusesBrokenFiles) {
  ScratchDir dir;
  WriteFileAtomic(
      dir.file("q.yml"),
      "%YAML:1.0\n---\nQ: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n"
      "   data: [1., 0., 0., -320., 0., 1., 0., -240., 0., 0., 0., 800., 0., 0., 8.3333333333333339, 0.]\n");
  const StereoCamera q = LoadStereoCalibration(dir.file("q.yml"));
  EXPECT_DOUBLE_EQ(q.intrinsics.fx, 800);
  EXPECT_NEAR(q.baseline, 0.12, 1e-12);
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("none.yml")), InputError,
                                 "none.yml: no such calibration file");
  WriteFileAtomic(dir.file("empty.yml"), "%YAML:1.0\n---\nfoo: 1\n");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("empty.yml")), InputError,
                                 "empty.yml: entry 'Q' is missing");
  WriteFileAtomic(dir.file("junk.yml"), "{{{{ not yaml");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("junk.yml")), InputError, "junk.yml");
  // An unrectified pair (a rotation between the cameras).
  StereoCamera camera;
  SaveStereoCalibration(camera, dir.file("calib.yml"));
  std::string text = ReadFile(dir.file("calib.yml"));
  const auto r = text.find("R: !!opencv-matrix");
  ASSERT_NE(r, std::string::npos);
  const auto data = text.find("data: [ 1.", r);
  ASSERT_NE(data, std::string::npos);
  text.replace(data, 10, "data: [ .9");
  WriteFileAtomic(dir.file("rotated.yml"), text);
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadStereoCalibration(dir.file("rotated.yml")), InputError,
                                 "entry 'R': expected a rectified pair");
}

SceneDescription ExampleScene() {
  SceneDescription scene;
  scene.part_path = "../conrod/conrod.ply";
  scene.camera = StereoCamera::LookingDown(Eigen::Vector3d::Zero());
  scene.left_path = "left.png";
  scene.right_path = "right.png";
  scene.calibration_path = "calib.yml";
  scene.depth_path = "depth.png";
  scene.bin = Bin();
  scene.world_from_parts = {Eigen::Isometry3d(Eigen::Translation3d(0.01, 0.02, 0.03)),
                            Eigen::Isometry3d(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))};
  SceneCandidate c;
  c.id = 0;
  c.part_index = 1;
  c.camera_from_part = scene.camera.world_from_left.inverse() * scene.world_from_parts[1];
  c.visible_fraction = 0.75;
  scene.candidates = {c};
  scene.generator_json = R"({"seed": 7})";
  return scene;
}

// The SGBM parameters are described once (perception::SgbmFields()): every one of them is written and read back.
TEST(SceneJson, RoundTripsEveryStereoParameter) {
  SceneDescription scene = ExampleScene();
  const std::vector<int> values = {7, 64, 9, 100, 400, 3, 31, 5, 50, 4};  // valid together, none the default
  ASSERT_EQ(perception::SgbmFields().size(), values.size());
  const perception::SgbmParameters defaults;
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_NE(defaults.*(perception::SgbmFields()[i].member), values[i]) << perception::SgbmFields()[i].name;
    scene.stereo.*(perception::SgbmFields()[i].member) = values[i];
  }
  scene.stereo.mode = "hh";
  scene.stereo.Validate();
  const SceneDescription back = io::SceneFromJson(io::SceneToJson(scene));
  for (size_t i = 0; i < values.size(); ++i)
    EXPECT_EQ(back.stereo.*(perception::SgbmFields()[i].member), values[i]) << perception::SgbmFields()[i].name;
  EXPECT_EQ(back.stereo.mode, "hh");
}

// images.color: an optional picture of the camera's view, kept as written; the camera's pose is written
// back only when the scene has one.
TEST(SceneJson, KeepsTheColourImageAndTheCameraPoseGiven) {
  SceneDescription scene = ExampleScene();
  scene.color_path = "color.png";
  const SceneDescription back = io::SceneFromJson(io::SceneToJson(scene));
  EXPECT_EQ(back.color_path, "color.png");
  EXPECT_TRUE(back.camera_pose_given);
  SceneDescription unposed = ExampleScene();
  unposed.camera.world_from_left = Eigen::Isometry3d::Identity();
  const std::string text = io::SceneToJson(unposed);
  EXPECT_EQ(text.find("world_from_camera"), std::string::npos);
  EXPECT_FALSE(io::SceneFromJson(text).camera_pose_given);
  EXPECT_EQ(io::SceneFromJson(text).color_path, "");
}

TEST(SceneJson, RoundTripsEveryField) {
  ScratchDir dir;
  const SceneDescription scene = ExampleScene();
  io::SaveScene(scene, dir.file("scene.json"));
  const SceneDescription back = io::LoadScene(dir.file("scene.json"));
  EXPECT_EQ(back.directory, dir.path_string());
  EXPECT_EQ(back.Resolve("left.png"), dir.file("left.png"));
  EXPECT_EQ(back.part_path, scene.part_path);
  EXPECT_EQ(back.depth_path, "depth.png");
  ASSERT_TRUE(back.bin.has_value());
  EXPECT_DOUBLE_EQ(back.bin->inner_x, 0.40);
  ASSERT_EQ(back.candidates.size(), 1u);
  EXPECT_EQ(back.candidates[0].part_index, 1);
  EXPECT_DOUBLE_EQ(back.candidates[0].visible_fraction, 0.75);
  EXPECT_LT((back.candidates[0].camera_from_part.matrix() - scene.candidates[0].camera_from_part.matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_LT((back.camera.world_from_left.matrix() - scene.camera.world_from_left.matrix()).cwiseAbs().maxCoeff(),
            1e-12);
  ASSERT_EQ(back.world_from_parts.size(), 2u);
}

TEST(SceneJson, RefusesBrokenFilesNamingTheField) {
  const std::string good = io::SceneToJson(ExampleScene());
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  BESTPICK_EXPECT_THROWS_MESSAGE(io::SceneFromJson(good.substr(0, good.size() / 2), "s.json"), InputError,
                                 "s.json: line [0-9]+, column [0-9]+: unexpected end of file");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::SceneFromJson(with("bestpick.scene", "bestpick.grasps"), "s.json"), InputError,
                                 "s.json: format: expected \"bestpick.scene\", got \"bestpick.grasps\"");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::SceneFromJson(with("\"part_index\": 1", "\"part_index\": 9"), "s.json"),
                                 InputError,
                                 "s.json: candidates\\[0\\].part_index: expected an integer in 0..1, got 9");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::SceneFromJson(with("\"width\": 640", "\"width\": -640"), "s.json"), InputError,
                                 "s.json: camera.width: expected an integer in 1..20000, got -640");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::SceneFromJson(with("\"num_disparities\": 48", "\"num_disparities\": 50"), "s"),
                                 InputError, "s: stereo.num_disparities: expected a positive multiple of 16");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::SceneFromJson(with("\"right\": \"right.png\",", ""), "s"), InputError,
                                 "s: images: give both 'left' and 'right'");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::LoadScene("/nonexistent/scene.json"), InputError, "/nonexistent/scene.json");
}

TEST(SceneJson, RefusesANanPose) {
  std::string text = io::SceneToJson(ExampleScene());
  const auto at = text.find("\"camera_from_part\"");
  const auto number = text.find_first_of("-0123456789", text.find("position", at));
  text.replace(number, 1, "NaN");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::SceneFromJson(text, "s"), InputError, "s");
}

TEST(Disparity, RefusesMismatchedImagesAndBadParameters) {
  const ImageU8 a = ImageU8::Zero(48, 64), b = ImageU8::Zero(48, 60);
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeDisparity(a, b), InputError, "expected the same size");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeDisparity(ImageU8(), ImageU8()), InputError, "empty");
  SgbmParameters p;
  p.block_size = 4;
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeDisparity(a, a, p), InputError, "block_size: expected an odd number");
  p = SgbmParameters();
  p.mode = "fast";
  BESTPICK_EXPECT_THROWS_MESSAGE(p.Validate(), InputError, "mode: expected 'sgbm'");
}

TEST(Disparity, FindsTheShiftOfARandomTexture) {
  // A right image that is the left one shifted by 90 px: SGBM returns 90 where both images see the texture.
  std::mt19937 rng(3);
  ImageU8 left(120, 400), right(120, 400);
  for (Eigen::Index i = 0; i < left.size(); ++i) left.data()[i] = static_cast<std::uint8_t>(rng() % 256);
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 400; ++u) right(v, u) = left(v, std::min(u + 90, 399));
  }
  const ImageF d = ComputeDisparity(left, right);
  int valid = 0, right_value = 0;
  for (int v = 10; v < 110; ++v) {
    for (int u = 140; u < 300; ++u) {
      valid += d(v, u) >= 80;
      right_value += std::abs(d(v, u) - 90) < 0.1;
    }
  }
  EXPECT_GT(right_value, 0.95 * 100 * 160);
  EXPECT_EQ(InvalidDisparity(d, 80)(5, 20), 1);  // the left border has no match
  EXPECT_GE(valid, right_value);
}

}  // namespace
}  // namespace bestpick::io

namespace bestpick::io {
namespace {

TEST(Camera, FromReprojectionQRoundTripsAndRefusesOtherMatrices) {
  StereoCamera camera;
  camera.intrinsics.cx = 300.25;
  camera.baseline = 0.09;
  const StereoCamera back = StereoCamera::FromReprojectionQ(camera.ReprojectionQ(), 640, 480);
  EXPECT_DOUBLE_EQ(back.intrinsics.cx, 300.25);
  EXPECT_DOUBLE_EQ(back.baseline, 0.09);
  EXPECT_DOUBLE_EQ(back.intrinsics.fx, camera.intrinsics.fx);
  BESTPICK_EXPECT_THROWS_MESSAGE(StereoCamera::FromReprojectionQ(Eigen::Matrix4d::Identity(), 640, 480), InputError,
                                 "Q: expected the reprojection matrix");
}

}  // namespace
}  // namespace bestpick::io
