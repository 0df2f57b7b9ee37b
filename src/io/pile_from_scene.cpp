#include "bestpick/io/pile_from_scene.hpp"

#include <optional>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/perception/disparity.hpp"
#include "io/png_codec_internal.hpp"

namespace bestpick::io {
namespace {

void CheckImageSize(const std::string& path, const std::string& what, Eigen::Index width, Eigen::Index height,
                    const perception::PinholeCamera& camera, const std::string& whose) {
  if (width != camera.width || height != camera.height)
    throw InputError(path + ": " + what + " is " + std::to_string(width) + " x " + std::to_string(height) + ", " +
                     whose + " " + std::to_string(camera.width) + " x " + std::to_string(camera.height));
}

void CheckDepthHeader(const std::string& path, const perception::PinholeCamera& camera) {
  const internal::PngHeader header = internal::DecodePngHeader(ReadFile(path), path);
  if (header.bit_depth != 16 || !header.grey)
    throw InputError(path + ": expected a 16-bit single-channel depth image");
  CheckImageSize(path, "the depth map", header.width, header.height, camera, "the camera's");
}

}  // namespace

pile::PileModel PileModelFromScene(const SceneDescription& scene, const pile::PileOptions& options,
                                   const mesh::PartModel* part) {
  StageTimes read_times;
  StageTimer timer(read_times);
  std::optional<mesh::PartModel> loaded;
  if (part == nullptr && !scene.candidates.empty()) {
    if (scene.part_path.empty()) throw InputError("scene: candidates given but no part (field 'part.path')");
    loaded.emplace(mesh::LoadMesh(scene.Resolve(scene.part_path), scene.part_unit));
    part = &*loaded;
    timer.Lap("part model");
  }
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& c : scene.candidates) poses.push_back(c.camera_from_part);
  perception::StereoCamera camera = scene.camera;
  if (!scene.left_path.empty()) {
    if (!scene.calibration_path.empty()) {
      // The pair's calibration file is the authority on its intrinsics and baseline; the pose stays the scene's.
      const perception::StereoCamera calibrated = LoadStereoCalibration(scene.Resolve(scene.calibration_path));
      camera.intrinsics = calibrated.intrinsics;
      camera.baseline = calibrated.baseline;
    }
    const ImageU8 left = ReadGrayImage(scene.Resolve(scene.left_path));
    const ImageU8 right = ReadGrayImage(scene.Resolve(scene.right_path));
    // The images, the scene's camera and the calibration must agree on the size (the scene's camera is checked
    // too when a calibration overrides its intrinsics: a wrong size there is an error in the file).
    CheckImageSize(scene.Resolve(scene.left_path), "the image", left.cols(), left.rows(), camera.intrinsics,
                   "the camera's");
    CheckImageSize(scene.Resolve(scene.right_path), "the image", right.cols(), right.rows(), camera.intrinsics,
                   "the camera's");
    CheckImageSize(scene.Resolve(scene.left_path), "the image", left.cols(), left.rows(), scene.camera.intrinsics,
                   "the scene's camera (camera.width, camera.height)");
    // A depth map beside the pair is not used, but a broken one is still an error in the scene: its header is read.
    if (!scene.depth_path.empty()) CheckDepthHeader(scene.Resolve(scene.depth_path), camera.intrinsics);
    timer.Lap("read");
    const perception::ImageF disparity = perception::ComputeDisparity(left, right, scene.stereo);
    timer.Lap("disparity (SGBM)");
    pile::PileModel model = pile::PileModel::FromDisparity(disparity, camera, scene.stereo.min_disparity, poses, part, scene.bin, options);
    model.PrependStageTimes(read_times);
    return model;
  }
  if (!scene.depth_path.empty()) {
    const perception::ImageF depth = CountsToDepth(ReadDepthPng(scene.Resolve(scene.depth_path)), scene.depth_metres_per_count);
    CheckImageSize(scene.Resolve(scene.depth_path), "the depth map", depth.cols(), depth.rows(), camera.intrinsics,
                   "the scene's camera (camera.width, camera.height)");
    timer.Lap("read");
    pile::PileModel model = pile::PileModel::FromDepth(depth, camera, poses, part, scene.bin, options);
    model.PrependStageTimes(read_times);
    return model;
  }
  throw InputError("scene: no images (expected 'images.left' and 'images.right', or 'images.depth')");
}

}  // namespace bestpick::io
