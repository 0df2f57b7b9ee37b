// Bindings of the perception module: cameras, SGBM, disparity (the fill: perception_fill_py.cpp).
#include <algorithm>
#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/disparity.hpp"
#include "bestpick/perception/disparity_refine.hpp"
#include "bestpick/perception/downsample.hpp"
#include "bestpick/perception/image.hpp"
#include "bestpick/perception/stereo_pyramid.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using perception::PinholeCamera;
using perception::SgbmParameters;
using perception::StereoCamera;

void DefinePerception(py::module_& m) {
  py::class_<PinholeCamera>(m, "PinholeCamera",
                            "An ideal pinhole camera (OpenCV frame: x right, y down, z forward; pixel centres at "
                            "integer coordinates).")
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy) {
             PinholeCamera c{width, height, fx, fy, cx, cy};
             c.Validate();
             return c;
           }),
           py::arg("width") = PinholeCamera().width, py::arg("height") = PinholeCamera().height,
           py::arg("fx") = PinholeCamera().fx, py::arg("fy") = PinholeCamera().fy, py::arg("cx") = PinholeCamera().cx,
           py::arg("cy") = PinholeCamera().cy)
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
           py::arg("intrinsics") = PinholeCamera(), py::arg("baseline") = StereoCamera().baseline,
           py::arg("world_from_left") = Eigen::Matrix4d::Identity())
      .def_static("looking_down", &StereoCamera::LookingDown, py::arg("world_point"), py::arg("height") = 1.0,
                  "The default stereo head (Bumblebee2-like) centred `height` metres above `world_point`, looking "
                  "straight down.")
      .def_static("from_Q", &StereoCamera::FromReprojectionQ, py::arg("Q"), py::arg("width"), py::arg("height"),
                  py::arg("what") = "Q", "The rectified pair of OpenCV's 4x4 reprojection matrix Q.")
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

  py::class_<SgbmParameters> sgbm(m, "SgbmParameters",
                                  "OpenCV StereoSGBM parameters (p1 = p2 = 0: OpenCV's suggested 8 and 32 x "
                                  "block_size^2); SgbmParameters(block_size=7) overrides the defaults.");
  sgbm.def(py::init([](const py::kwargs& keywords) {
    SgbmParameters p;  // the C++ defaults
    for (const auto& [key, value] : keywords) {
      const std::string name = key.cast<std::string>();
      if (name == "mode") {
        p.mode = value.cast<std::string>();
        continue;
      }
      const auto& fields = perception::SgbmFields();
      const auto field = std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return name == f.name; });
      if (field == fields.end()) throw InputError("'" + name + "': no such StereoSGBM parameter");
      p.*(field->member) = IntArgument(value, name, field->low, field->high);
    }
    p.Validate();
    return p;
  }));
  for (const perception::SgbmField& field : perception::SgbmFields()) {
    const auto member = field.member;
    sgbm.def_property(
        field.name, [member](const SgbmParameters& p) { return p.*member; },
        [member](SgbmParameters& p, int value) { p.*member = value; }, field.help);
  }
  sgbm.def_readwrite("mode", &SgbmParameters::mode, "'sgbm' (5 directions), 'hh' (8, full) or '3way'")
      .def("__repr__", [](const SgbmParameters& p) {
        std::string text = "SgbmParameters(";
        for (const perception::SgbmField& field : perception::SgbmFields())
          text += std::string(field.name) + "=" + std::to_string(p.*field.member) + ", ";
        return text + "mode='" + p.mode + "')";
      });

  m.def("compute_disparity", &perception::ComputeDisparity, py::arg("left"), py::arg("right"),
        py::arg("parameters") = SgbmParameters(), py::call_guard<py::gil_scoped_release>(),
        "Disparity in pixels of a rectified pair (uint8 arrays) by StereoSGBM; invalid pixels hold "
        "min_disparity - 1.");

  m.def("pyramid_level", &perception::PyramidLevel, py::arg("image"), py::arg("level"),
        py::call_guard<py::gil_scoped_release>(),
        "The grey image `level` levels down the Gaussian pyramid (cv::pyrDown).");
  m.def("pyramid_camera", &perception::PyramidCamera, py::arg("camera"), py::arg("level"),
        "The pinhole camera of that pyramid level (pixel i is pixel 2i of the level above).");
  m.def("sgbm_at_level", &perception::SgbmAtLevel, py::arg("parameters"), py::arg("level"),
        "SGBM's parameters scaled to images `level` pyramid levels down (the range, the block, the penalties).");
  m.def("refine_disparity", &perception::RefineDisparity, py::arg("left"), py::arg("right"), py::arg("coarse"),
        py::arg("level"), py::arg("parameters") = SgbmParameters(), py::call_guard<py::gil_scoped_release>(),
        "The full-resolution disparity of the pair from `coarse`, its disparity on pyramid level `level` "
        "(pyramid_level's images, sgbm_at_level's parameters): each pixel searched again within the band its "
        "coarse neighbourhood allows, with SGBM's cost and checks (parameters: the full resolution's).");
  m.def(
      "downsample_depth",
      [](const perception::ImageF& depth, int factor) { return perception::DownsampleDepth(depth, factor); },
      py::arg("depth"), py::arg("factor"), py::call_guard<py::gil_scoped_release>(),
      "Block median of the valid depths (> 0) of each factor x factor block, 0 where under half are valid.");
  m.def(
      "downsample_for_cell",
      [](double fx, double typical_depth, int width, int height, double cell_size) {
        return perception::DownsampleForCell(fx, typical_depth, cell_size, width, height);
      },
      py::arg("fx"), py::arg("typical_depth"), py::arg("width"), py::arg("height"),
      py::arg("cell_size") = perception::kDefaultCellSize,
      "The grid step whose cell covers about cell_size metres at typical_depth.");

  BindFill(m);
}

}  // namespace bestpick::python
