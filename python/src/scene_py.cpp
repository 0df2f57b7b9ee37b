#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bestpick/core/pose.hpp"
#include "bestpick/scene/bin.hpp"
#include "bestpick/scene/camera.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/scene/disparity.hpp"
#include "bestpick/scene/image.hpp"
#include "bestpick/scene/scene_description.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using scene::Bin;
using scene::PinholeCamera;
using scene::SceneCandidate;
using scene::SceneDescription;
using scene::SgbmParameters;
using scene::StereoCamera;

namespace {

Eigen::Isometry3d PoseArg(const Eigen::Matrix4d& matrix, const char* what) { return PoseFromMatrix(matrix, what); }

Eigen::Matrix4d Matrix(const Eigen::Isometry3d& pose) { return pose.matrix(); }

std::vector<Eigen::Matrix4d> Matrices(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Matrix4d> out;
  for (const auto& pose : poses) out.push_back(pose.matrix());
  return out;
}

}  // namespace

void DefineScene(py::module_& m) {
  py::class_<PinholeCamera>(m, "PinholeCamera",
                            "An ideal pinhole camera (OpenCV frame: x right, y down, z forward; pixel centres at "
                            "integer coordinates).")
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy) {
             PinholeCamera c{width, height, fx, fy, cx, cy};
             c.Validate();
             return c;
           }),
           py::arg("width") = 640, py::arg("height") = 480, py::arg("fx") = 811.0, py::arg("fy") = 811.0,
           py::arg("cx") = 319.5, py::arg("cy") = 239.5)
      .def_static("from_K", &PinholeCamera::FromK, py::arg("K"), py::arg("width"), py::arg("height"),
                  py::arg("what") = "camera")
      .def_readwrite("width", &PinholeCamera::width)
      .def_readwrite("height", &PinholeCamera::height)
      .def_readwrite("fx", &PinholeCamera::fx)
      .def_readwrite("fy", &PinholeCamera::fy)
      .def_readwrite("cx", &PinholeCamera::cx)
      .def_readwrite("cy", &PinholeCamera::cy)
      .def_property_readonly("K", &PinholeCamera::K)
      .def("project", &PinholeCamera::Project, py::arg("point"), "Pixel (u, v) of a camera-frame point.")
      .def("__repr__", [](const PinholeCamera& c) {
        return "<bestpick.PinholeCamera " + std::to_string(c.width) + "x" + std::to_string(c.height) +
               " fx=" + std::to_string(c.fx) + ">";
      });

  py::class_<StereoCamera>(m, "StereoCamera",
                           "A rectified stereo pair: the right camera `baseline` metres along the left one's +x. "
                           "`world_from_left` is the left camera's pose.")
      .def(py::init([](const PinholeCamera& intrinsics, double baseline, const Eigen::Matrix4d& world_from_left) {
             StereoCamera c;
             c.intrinsics = intrinsics;
             c.baseline = baseline;
             c.world_from_left = PoseArg(world_from_left, "world_from_left");
             c.Validate();
             return c;
           }),
           py::arg("intrinsics") = PinholeCamera(), py::arg("baseline") = 0.12,
           py::arg("world_from_left") = Eigen::Matrix4d::Identity())
      .def_static("looking_down", &StereoCamera::LookingDown, py::arg("world_point"), py::arg("height") = 1.0,
                  "The default stereo head (Bumblebee2-like) centred `height` metres above `world_point`, looking "
                  "straight down.")
      .def_readwrite("intrinsics", &StereoCamera::intrinsics)
      .def_readwrite("baseline", &StereoCamera::baseline)
      .def_property(
          "world_from_left", [](const StereoCamera& c) { return Eigen::Matrix4d(c.world_from_left.matrix()); },
          [](StereoCamera& c, const Eigen::Matrix4d& pose) { c.world_from_left = PoseArg(pose, "world_from_left"); })
      .def_property_readonly("world_from_right",
                             [](const StereoCamera& c) { return Eigen::Matrix4d(c.world_from_right().matrix()); })
      .def_property_readonly("world_from_middle",
                             [](const StereoCamera& c) { return Eigen::Matrix4d(c.world_from_middle().matrix()); })
      .def_property_readonly("Q", &StereoCamera::ReprojectionQ, "OpenCV's 4x4 reprojection matrix.");

  py::class_<Bin>(m, "Bin",
                  "A bin: floor slab and four walls. Bin frame: origin at the centre of the inner floor, z up.")
      .def(py::init([](double inner_x, double inner_y, double wall_height, double wall_thickness,
                       double floor_thickness, const Eigen::Matrix4d& world_from_bin) {
             Bin b{inner_x, inner_y, wall_height, wall_thickness, floor_thickness,
                   PoseArg(world_from_bin, "world_from_bin")};
             b.Validate();
             return b;
           }),
           py::arg("inner_x") = 0.40, py::arg("inner_y") = 0.30, py::arg("wall_height") = 0.12,
           py::arg("wall_thickness") = 0.01, py::arg("floor_thickness") = 0.01,
           py::arg("world_from_bin") = Eigen::Matrix4d::Identity())
      .def_readwrite("inner_x", &Bin::inner_x)
      .def_readwrite("inner_y", &Bin::inner_y)
      .def_readwrite("wall_height", &Bin::wall_height)
      .def_readwrite("wall_thickness", &Bin::wall_thickness)
      .def_readwrite("floor_thickness", &Bin::floor_thickness)
      .def_property(
          "world_from_bin", [](const Bin& b) { return Eigen::Matrix4d(b.world_from_bin.matrix()); },
          [](Bin& b, const Eigen::Matrix4d& pose) { b.world_from_bin = PoseArg(pose, "world_from_bin"); })
      .def("validate", &Bin::Validate, py::arg("what") = "bin")
      .def("mesh", &Bin::Mesh, "The five boxes as one closed mesh, bin frame.")
      .def(
          "box",
          [](const Bin& b, int i) {
            if (i < 0 || i >= Bin::kNumBoxes) throw InputError("Bin.box: index must be 0..4");
            Eigen::Vector3d center, half;
            b.Box(i, center, half);
            return py::make_tuple(center, half);
          },
          py::arg("index"), "(centre, half_size) of box i, bin frame: 0 floor, 1..4 walls -x, +x, -y, +y.")
      .def("inner_contains", &Bin::InnerContains, py::arg("point"), py::arg("tolerance") = 0.0)
      .def("__repr__", [](const Bin& b) {
        return "<bestpick.Bin inner " + std::to_string(b.inner_x) + " x " + std::to_string(b.inner_y) + " x " +
               std::to_string(b.wall_height) + " m>";
      });

  py::class_<SgbmParameters>(m, "SgbmParameters",
                              "OpenCV StereoSGBM parameters (p1 = p2 = 0: OpenCV's suggested 8 and 32 x block_size^2).")
      .def(py::init([](int min_disparity, int num_disparities, int block_size, int p1, int p2, int disp12_max_diff,
                       int pre_filter_cap, int uniqueness_ratio, int speckle_window_size, int speckle_range,
                       const std::string& mode) {
             SgbmParameters p{min_disparity,       num_disparities,   block_size,     p1,
                              p2,                  disp12_max_diff,   pre_filter_cap, uniqueness_ratio,
                              speckle_window_size, speckle_range,     mode};
             p.Validate();
             return p;
           }),
           py::arg("min_disparity") = 80, py::arg("num_disparities") = 48, py::arg("block_size") = 5,
           py::arg("p1") = 0, py::arg("p2") = 0, py::arg("disp12_max_diff") = 1, py::arg("pre_filter_cap") = 63,
           py::arg("uniqueness_ratio") = 10, py::arg("speckle_window_size") = 100, py::arg("speckle_range") = 2,
           py::arg("mode") = "sgbm")
      .def_readwrite("min_disparity", &SgbmParameters::min_disparity)
      .def_readwrite("num_disparities", &SgbmParameters::num_disparities)
      .def_readwrite("block_size", &SgbmParameters::block_size)
      .def_readwrite("p1", &SgbmParameters::p1)
      .def_readwrite("p2", &SgbmParameters::p2)
      .def_readwrite("disp12_max_diff", &SgbmParameters::disp12_max_diff)
      .def_readwrite("pre_filter_cap", &SgbmParameters::pre_filter_cap)
      .def_readwrite("uniqueness_ratio", &SgbmParameters::uniqueness_ratio)
      .def_readwrite("speckle_window_size", &SgbmParameters::speckle_window_size)
      .def_readwrite("speckle_range", &SgbmParameters::speckle_range)
      .def_readwrite("mode", &SgbmParameters::mode);

  m.def("compute_disparity", &scene::ComputeDisparity, py::arg("left"), py::arg("right"),
        py::arg("parameters") = SgbmParameters(), py::call_guard<py::gil_scoped_release>(),
        "Disparity in pixels of a rectified pair (uint8 arrays) by StereoSGBM; invalid pixels hold "
        "min_disparity - 1.");

  py::class_<SceneCandidate>(m, "SceneCandidate", "A part the vision system localised.")
      .def(py::init([](int id, const Eigen::Matrix4d& camera_from_part, int part_index, double visible_fraction) {
             return SceneCandidate{id, PoseArg(camera_from_part, "camera_from_part"), part_index, visible_fraction};
           }),
           py::arg("id"), py::arg("camera_from_part"), py::arg("part_index") = -1,
           py::arg("visible_fraction") = std::numeric_limits<double>::quiet_NaN())
      .def_readwrite("id", &SceneCandidate::id)
      .def_property(
          "camera_from_part", [](const SceneCandidate& c) { return Matrix(c.camera_from_part); },
          [](SceneCandidate& c, const Eigen::Matrix4d& pose) {
            c.camera_from_part = PoseArg(pose, "camera_from_part");
          })
      .def_readwrite("part_index", &SceneCandidate::part_index)
      .def_readwrite("visible_fraction", &SceneCandidate::visible_fraction);

  py::class_<SceneDescription>(m, "Scene",
                               "One cycle's input, the scene file (format bestpick.scene v1): camera, images, "
                               "candidate poses, bin, and for synthetic scenes the ground truth.")
      .def(py::init<>())
      .def_static("load", &io::LoadScene, py::arg("path"))
      .def_static("from_json", &io::SceneFromJson, py::arg("text"), py::arg("where") = "scene")
      .def("save", &io::SaveScene, py::arg("path"), "Writes the scene file atomically.")
      .def("to_json", &io::SceneToJson)
      .def("resolve", &SceneDescription::Resolve, py::arg("path"),
           "A path of the file resolved against the scene file's folder.")
      .def_readwrite("directory", &SceneDescription::directory)
      .def_readwrite("part_path", &SceneDescription::part_path)
      .def_readwrite("part_unit", &SceneDescription::part_unit)
      .def_readwrite("camera", &SceneDescription::camera)
      .def_readwrite("left_path", &SceneDescription::left_path)
      .def_readwrite("right_path", &SceneDescription::right_path)
      .def_readwrite("calibration_path", &SceneDescription::calibration_path)
      .def_readwrite("depth_path", &SceneDescription::depth_path)
      .def_readwrite("depth_metres_per_count", &SceneDescription::depth_metres_per_count)
      .def_readwrite("stereo", &SceneDescription::stereo)
      .def_readwrite("bin", &SceneDescription::bin)
      .def_readwrite("candidates", &SceneDescription::candidates)
      .def_property(
          "world_from_parts", [](const SceneDescription& s) { return Matrices(s.world_from_parts); },
          [](SceneDescription& s, const std::vector<Eigen::Matrix4d>& poses) {
            s.world_from_parts.clear();
            for (const auto& pose : poses) s.world_from_parts.push_back(PoseArg(pose, "world_from_parts"));
          })
      .def_readwrite("generator_json", &SceneDescription::generator_json)
      .def(
          "true_camera_from_part", [](const SceneDescription& s, int i) { return Matrix(s.TrueCameraFromPart(i)); },
          py::arg("candidate"));

  m.def("save_stereo_calibration", &io::SaveStereoCalibration, py::arg("camera"), py::arg("path"),
        "Writes calib.yml (OpenCV FileStorage: K1, D1, K2, D2, R, T, Q) of a rectified pair, atomically.");
  m.def("load_stereo_calibration", &io::LoadStereoCalibration, py::arg("path"),
        "The intrinsics and baseline of a rectified pair from an OpenCV FileStorage file.");
  m.def("depth_to_counts", &scene::DepthToCounts, py::arg("depth"), py::arg("metres_per_count"));
  m.def("counts_to_depth", &scene::CountsToDepth, py::arg("counts"), py::arg("metres_per_count"));

  m.def("read_gray_image", &scene::ReadGrayImage, py::arg("path"), "An 8-bit grey image as a uint8 array.");
  m.def("read_depth_png", &scene::ReadDepthPng, py::arg("path"), "A 16-bit depth PNG as stored (uint16 counts).");
  m.def(
      "write_png", [](const scene::ImageU8& image, const std::string& path) { scene::WritePng(image, path); },
      py::arg("image"), py::arg("path"));
  m.def(
      "write_png", [](const scene::ImageU16& image, const std::string& path) { scene::WritePng(image, path); },
      py::arg("image"), py::arg("path"), "Writes a uint8 or uint16 array as a PNG, atomically.");
}

}  // namespace bestpick::python
