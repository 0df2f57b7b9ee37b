#include "bestpick/io/pile_from_scene.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/perception/disparity.hpp"
#include "bestpick/perception/disparity_refine.hpp"
#include "bestpick/perception/downsample.hpp"
#include "bestpick/perception/stereo_pyramid.hpp"
#include "bestpick/pile/part_render.hpp"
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
  const png::PngHeader header = png::DecodePngHeader(ReadFile(path), path);
  if (header.bit_depth != 16 || !header.grey) throw InputError(path + ": expected a 16-bit single-channel depth image");
  CheckImageSize(path, "the depth map", header.width, header.height, camera, "the camera's");
}

// The grid step and the pyramid level of a stereo scene. The automatic step takes the middle of SGBM's search
// range as the typical depth (the disparity is not known yet); with both automatic, the step is rounded to a
// multiple of the level's scale so that the level's pixels tile the cells.
struct StereoResolution {
  int step = 1;
  int level = 0;
};

StereoResolution ChooseStereoResolution(const perception::StereoCamera& camera,
                                        const perception::SgbmParameters& stereo, const pile::PileOptions& options) {
  StereoResolution r;
  r.step = options.downsample;
  if (r.step == 0) {
    const double middle = stereo.min_disparity + 0.5 * stereo.num_disparities;
    const double typical_depth = middle > 0 ? camera.intrinsics.fx * camera.baseline / middle : 1.0;
    r.step = perception::DownsampleForCell(camera.intrinsics.fx, typical_depth, options.cell_size,
                                           camera.intrinsics.width, camera.intrinsics.height);
  }
  if (options.stereo_level >= 0) {
    r.level = options.stereo_level;
    if (r.step % (1 << r.level) != 0) {
      throw InputError("pile options: stereo_level " + std::to_string(r.level) + " needs a grid step (downsample) " +
                       "that is a multiple of " + std::to_string(1 << r.level) + ", got " + std::to_string(r.step));
    }
    return r;
  }
  if (options.downsample == 0 && r.step >= 4) {
    int scale = 1;
    while (4 * scale <= r.step && scale < (1 << perception::kMaxStereoLevel)) scale *= 2;
    r.step = scale * static_cast<int>(std::lround(static_cast<double>(r.step) / scale));
  }
  r.level = perception::StereoLevelForStep(r.step);
  return r;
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
    // The two decodes are independent and run side by side, on OpenMP's threads: a thread of its own would compete
    // for the core with the OpenMP worker that still spins after the last cycle's parallel loops. The left
    // image's error, if any, is the one reported, as when they ran in turn.
    ImageU8 images[2];
    std::exception_ptr read_failures[2];
    const std::string paths[2] = {scene.Resolve(scene.left_path), scene.Resolve(scene.right_path)};
#pragma omp parallel for schedule(static, 1)
    for (int i = 0; i < 2; ++i) {
      try {
        images[i] = ReadStereoImage(paths[i], i == 0 ? "images.left" : "images.right");
      } catch (...) {
        read_failures[i] = std::current_exception();
      }
    }
    for (const std::exception_ptr& failure : read_failures) {
      if (failure) std::rethrow_exception(failure);
    }
    const ImageU8& left = images[0];
    const ImageU8& right = images[1];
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
    // SGBM on the pyramid level of the grid: the disparity's units, and the thresholds given in them, scale by 2^L.
    options.Validate();
    const StereoResolution resolution = ChooseStereoResolution(camera, scene.stereo, options);
    const int scale = 1 << resolution.level;
    const perception::ImageU8 left_level = perception::PyramidLevel(left, resolution.level);
    const perception::ImageU8 right_level = perception::PyramidLevel(right, resolution.level);
    const perception::SgbmParameters stereo = perception::SgbmAtLevel(scene.stereo, resolution.level);
    perception::StereoCamera camera_level = camera;
    camera_level.intrinsics = perception::PyramidCamera(camera.intrinsics, resolution.level);
    pile::PileOptions options_level = options;
    options_level.downsample = resolution.step / scale;
    options_level.outliers.speckle_size = (options.outliers.speckle_size + scale * scale - 1) / (scale * scale);
    options_level.outliers.speckle_range = options.outliers.speckle_range / scale;
    options_level.outliers.mad_floor = options.outliers.mad_floor / scale;
    if (resolution.level > 0) timer.Lap("pyramid");
    const bool refine = resolution.level > 0 && options.stereo_refine;
    // The grid the model will have: the candidates' renders for the burial need nothing else, so they are cast on
    // the second core while SGBM (single-threaded in OpenCV) runs on the first. SGBM's error, if any, comes first.
    const perception::PinholeCamera grid =
        refine ? perception::DownsampledCamera(camera.intrinsics, resolution.step)
               : perception::DownsampledCamera(camera_level.intrinsics, options_level.downsample);
    // (A pose that is not finite is left to the model, which names the candidate.)
    const bool render = part != nullptr && !poses.empty() &&
                        std::all_of(poses.begin(), poses.end(), [](const auto& p) { return p.matrix().allFinite(); });
    perception::ImageF disparity;
    std::vector<pile::PartRender> renders(render ? poses.size() : 0);
    // Task 0 is SGBM, task i + 1 casts candidate i: handed out in order, so SGBM starts first, and the thread that
    // finishes it casts the candidates that are left.
    const int tasks = 1 + static_cast<int>(renders.size());
    std::vector<std::exception_ptr> task_failures(tasks);
#pragma omp parallel for schedule(dynamic, 1)
    for (int task = 0; task < tasks; ++task) {
      try {
        if (task == 0) {
          disparity = perception::ComputeDisparity(left_level, right_level, stereo);
        } else {
          renders[task - 1] = pile::RenderPart(*part, poses[task - 1], grid);
        }
      } catch (...) {
        task_failures[task] = std::current_exception();
      }
    }
    for (const std::exception_ptr& failure : task_failures) {
      if (failure) std::rethrow_exception(failure);
    }
    timer.Lap("disparity (SGBM)");
    const auto attach = [&](pile::PileModel& model) {
      if (render) model.AttachInstanceRenders(std::move(renders));
      model.PrependStageTimes(read_times);
    };
    if (refine) {
      // Back to full resolution: the grid, the camera and the thresholds are the full resolution's again.
      const perception::ImageF refined =
          perception::RefineDisparity(left, right, disparity, resolution.level, scene.stereo);
      timer.Lap("refine (full resolution)");
      pile::PileOptions options_full = options;
      options_full.downsample = resolution.step;
      pile::PileModel model = pile::PileModel::FromDisparity(refined, camera, scene.stereo.min_disparity, poses, part,
                                                             scene.bin, options_full);
      attach(model);
      return model;
    }
    pile::PileModel model = pile::PileModel::FromDisparity(disparity, camera_level, stereo.min_disparity, poses, part,
                                                           scene.bin, options_level);
    attach(model);
    return model;
  }
  if (!scene.depth_path.empty()) {
    // The counts go straight into the block median: a 3 MP map is never converted pixel by pixel.
    const perception::ImageU16 counts = ReadDepthPng(scene.Resolve(scene.depth_path));
    CheckImageSize(scene.Resolve(scene.depth_path), "the depth map", counts.cols(), counts.rows(), camera.intrinsics,
                   "the scene's camera (camera.width, camera.height)");
    timer.Lap("read");
    pile::PileModel model =
        pile::PileModel::FromDepthCounts(counts, scene.depth_metres_per_count, camera, poses, part, scene.bin, options);
    model.PrependStageTimes(read_times);
    return model;
  }
  throw InputError("scene: no images (expected 'images.left' and 'images.right', or 'images.depth')");
}

}  // namespace bestpick::io
