#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bestpick/core/pose.hpp"
#include "bestpick/scene/bin.hpp"
#include "bestpick/scene/camera.hpp"
#include "bestpick/scene/image.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using scene::Bin;
using scene::PinholeCamera;
using scene::StereoCamera;

namespace {

Eigen::Isometry3d PoseArg(const Eigen::Matrix4d& matrix, const char* what) { return PoseFromMatrix(matrix, what); }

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
