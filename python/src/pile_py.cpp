// Bindings of the pile module: the bin, the pile model's options and the pile model.
#include <algorithm>
#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/pile/bin.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using io::SceneDescription;
using mesh::PartModel;
using perception::PinholeCamera;
using perception::StereoCamera;
using pile::Bin;
using pile::PileModel;
using pile::PileOptions;

py::list StageList(const pile::StageTimes& times) {
  py::list out;
  for (const auto& [stage, seconds] : times) out.append(py::make_tuple(stage, seconds));
  return out;
}

void DefinePile(py::module_& m) {
  py::class_<Bin>(m, "Bin",
                  "A bin: floor slab and four walls. Bin frame: origin at the centre of the inner floor, z up.")
      .def(py::init([](double inner_x, double inner_y, double wall_height, double wall_thickness,
                       double floor_thickness, const Eigen::Matrix4d& world_from_bin) {
             Bin b{inner_x,        inner_y,         wall_height,
                   wall_thickness, floor_thickness, PoseArg(world_from_bin, "world_from_bin")};
             b.Validate();
             return b;
           }),
           py::arg("inner_x") = Bin().inner_x, py::arg("inner_y") = Bin().inner_y,
           py::arg("wall_height") = Bin().wall_height, py::arg("wall_thickness") = Bin().wall_thickness,
           py::arg("floor_thickness") = Bin().floor_thickness, py::arg("world_from_bin") = Eigen::Matrix4d::Identity())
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

  py::class_<PileOptions>(m, "PileOptions",
                          "Parameters of the pile model's stages (Procedure 2); docs/sensors.md describes them.")
      .def(py::init([](int downsample, double b_init_depth, const std::string& fill_method, int smoothing_iterations,
                       double smoothing_jump, int speckle_size, double speckle_range, int median_radius, double mad_k,
                       double mad_floor, bool use_bin, double cell_size, int stereo_level, bool stereo_refine) {
             PileOptions o;
             o.downsample = downsample;
             o.cell_size = cell_size;
             o.stereo_level = stereo_level;
             o.stereo_refine = stereo_refine;
             o.b_init_depth = b_init_depth;
             if (fill_method == "fast") {
               o.fill.method = perception::FillMethod::kFast;
             } else if (fill_method == "paper") {
               o.fill.method = perception::FillMethod::kPaper;
             } else {
               throw InputError("fill_method: expected 'fast' or 'paper', got '" + fill_method + "'");
             }
             o.smoothing.iterations = smoothing_iterations;
             o.smoothing.jump = smoothing_jump;
             o.outliers.speckle_size = speckle_size;
             o.outliers.speckle_range = speckle_range;
             o.outliers.median_radius = median_radius;
             o.outliers.mad_k = mad_k;
             o.outliers.mad_floor = mad_floor;
             o.use_bin = use_bin;
             o.Validate();
             return o;
           }),
           py::arg("downsample") = PileOptions().downsample, py::arg("b_init_depth") = PileOptions().b_init_depth,
           py::arg("fill_method") = "fast", py::arg("smoothing_iterations") = PileOptions().smoothing.iterations,
           py::arg("smoothing_jump") = PileOptions().smoothing.jump,
           py::arg("speckle_size") = PileOptions().outliers.speckle_size,
           py::arg("speckle_range") = PileOptions().outliers.speckle_range,
           py::arg("median_radius") = PileOptions().outliers.median_radius,
           py::arg("mad_k") = PileOptions().outliers.mad_k, py::arg("mad_floor") = PileOptions().outliers.mad_floor,
           py::arg("use_bin") = true, py::arg("cell_size") = PileOptions().cell_size,
           py::arg("stereo_level") = PileOptions().stereo_level, py::arg("stereo_refine") = PileOptions().stereo_refine)
      .def_readwrite("downsample", &PileOptions::downsample, "grid step in pixels; 0 = automatic (cell_size)")
      .def_readwrite("cell_size", &PileOptions::cell_size, "metres: the cell the automatic step aims at")
      .def_readwrite("stereo_level", &PileOptions::stereo_level,
                     "pyramid level of the stereo disparity: -1 automatic (the grid's), 0 full resolution")
      .def_readwrite("stereo_refine", &PileOptions::stereo_refine,
                     "on a pyramid level: refine its disparity at full resolution (refine_disparity)")
      .def_readwrite("b_init_depth", &PileOptions::b_init_depth)
      .def_readwrite("use_bin", &PileOptions::use_bin);

  py::class_<PileModel>(m, "PileModel",
                        "The pile model of one cycle, camera frame: the surface (a height field seen from the "
                        "camera), part instances at the candidates' poses, the bin. Everything behind the surface "
                        "counts as occupied (docs/concepts.md, \"The online stage: the clear picks\").")
      .def_static(
          "from_scene",
          [](const std::string& path, const PileOptions& options, const py::object& part) {
            const SceneDescription scene = io::LoadScene(path);
            const std::optional<PartModel> model = PartArg(part);
            py::gil_scoped_release release;
            return io::PileModelFromScene(scene, options, model ? &*model : nullptr);
          },
          py::arg("scene"), py::arg("options") = PileOptions(), py::arg("part") = py::none(),
          "From a scene file: its stereo pair through SGBM, else its depth PNG; candidates become part "
          "instances (part: a Mesh or PartModel, default the scene's part file).")
      .def_static(
          "from_depth",
          [](const perception::ImageF& depth, const Eigen::Matrix3d& K, const py::object& candidates,
             const py::object& part, const std::optional<Bin>& bin, const Eigen::Matrix4d& world_from_camera,
             const PileOptions& options) {
            if (depth.size() == 0) throw InputError("PileModel.from_depth: the depth map is empty");
            StereoCamera camera;
            camera.intrinsics =
                PinholeCamera::FromK(K, static_cast<int>(depth.cols()), static_cast<int>(depth.rows()), "K");
            camera.world_from_left = PoseArg(world_from_camera, "world_from_camera");
            const auto poses = PosesArg(candidates, "candidates");
            const std::optional<PartModel> model = PartArg(part);
            py::gil_scoped_release release;
            return PileModel::FromDepth(depth, camera, poses, model ? &*model : nullptr, bin, options);
          },
          py::arg("depth"), py::arg("K"), py::arg("candidates") = py::none(), py::arg("part") = py::none(),
          py::arg("bin") = py::none(), py::arg("world_from_camera") = Eigen::Matrix4d::Identity(),
          py::arg("options") = PileOptions(),
          "From a depth map [m, 0 or NaN = none] and its 3x3 intrinsics; candidates: camera_from_part poses "
          "(N x 4 x 4); the bin's pose is in the world frame of world_from_camera.")
      .def_static(
          "from_depth_counts",
          [](const perception::ImageU16& counts, double metres_per_count, const Eigen::Matrix3d& K,
             const py::object& candidates, const py::object& part, const std::optional<Bin>& bin,
             const Eigen::Matrix4d& world_from_camera, const PileOptions& options) {
            if (counts.size() == 0) throw InputError("PileModel.from_depth_counts: the depth map is empty");
            StereoCamera camera;
            camera.intrinsics =
                PinholeCamera::FromK(K, static_cast<int>(counts.cols()), static_cast<int>(counts.rows()), "K");
            camera.world_from_left = PoseArg(world_from_camera, "world_from_camera");
            const auto poses = PosesArg(candidates, "candidates");
            const std::optional<PartModel> model = PartArg(part);
            py::gil_scoped_release release;
            return PileModel::FromDepthCounts(counts, metres_per_count, camera, poses, model ? &*model : nullptr, bin,
                                              options);
          },
          py::arg("counts"), py::arg("metres_per_count"), py::arg("K"), py::arg("candidates") = py::none(),
          py::arg("part") = py::none(), py::arg("bin") = py::none(),
          py::arg("world_from_camera") = Eigen::Matrix4d::Identity(), py::arg("options") = PileOptions(),
          "From a sensor's uint16 depth map as stored (depth = count x metres_per_count, 0 = none), without "
          "converting its pixels first (from_depth's result on the same depths).")
      .def_static(
          "from_disparity",
          [](const perception::ImageF& disparity, const StereoCamera& camera, double min_disparity,
             const py::object& candidates, const py::object& part, const std::optional<Bin>& bin,
             const PileOptions& options) {
            const auto poses = PosesArg(candidates, "candidates");
            const std::optional<PartModel> model = PartArg(part);
            py::gil_scoped_release release;
            return PileModel::FromDisparity(disparity, camera, min_disparity, poses, model ? &*model : nullptr, bin,
                                            options);
          },
          py::arg("disparity"), py::arg("camera"), py::arg("min_disparity"), py::arg("candidates") = py::none(),
          py::arg("part") = py::none(), py::arg("bin") = py::none(), py::arg("options") = PileOptions())
      .def_static(
          "from_parts",
          [](const py::object& part, const py::object& poses, const std::optional<Bin>& bin) {
            const std::optional<PartModel> model = PartArg(part);
            if (!model) {
              throw InputError("PileModel.from_parts: part: expected a bestpick.Mesh or a bestpick.PartModel");
            }
            const auto list = PosesArg(poses, "poses");
            py::gil_scoped_release release;
            return PileModel::FromParts(*model, list, bin);
          },
          py::arg("part"), py::arg("poses"), py::arg("bin") = py::none(),
          "A pile of known parts without a surface (Section 4.2.1: simulated piles, exact meshes, known poses, no "
          "camera): an instance of part (a Mesh or PartModel) at every pose (N x 4 x 4, e.g. world_from_parts: ALL "
          "the parts, not only the candidates) and the bin's five boxes, floor included. The poses' frame plays the "
          "camera's role (the bin goes at its world_from_bin in it); nothing lies behind anything. Plan on a subset "
          "with plan_picks(..., candidates=[...]).")
      .def("mesh", &PileModel::Mesh, "Surface, part instances and bin as one mesh, camera frame (for a viewer).")
      .def("surface_mesh", [](const PileModel& p) { return p.surface().Mesh(); })
      .def_property_readonly(
          "surface_depth", [](const PileModel& p) { return p.surface().depth(); },
          "The surface's depth grid [m] (down-sampled).")
      .def_property_readonly("has_measurement", &PileModel::has_measurement,
                             "False when the map had no valid pixel: the whole view then counts as occupied.")
      .def_property_readonly("measured_depth", &PileModel::measured_depth,
                             "The measured depth [m] on the surface's grid before the fill, 0 where it had none.")
      .def_property_readonly("surface_camera", [](const PileModel& p) { return p.surface().camera(); })
      .def_property_readonly("num_instances", &PileModel::num_instances)
      .def_property_readonly("has_surface", &PileModel::has_surface,
                             "False for a model made by from_parts (surface_* then raise bestpick.Error).")
      .def_property_readonly(
          "camera_from_parts",
          [](const PileModel& p) {
            const auto& poses = p.camera_from_parts();
            py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}});
            for (size_t i = 0; i < poses.size(); ++i) {
              for (int a = 0; a < 4; ++a) {
                for (int b = 0; b < 4; ++b) out.mutable_at(i, a, b) = poses[i].matrix()(a, b);
              }
            }
            return out;
          },
          "The instances' poses (N x 4 x 4) in the model's frame.")
      .def_property_readonly("has_bin", &PileModel::has_bin)
      .def_property_readonly("filled_fraction", &PileModel::filled_fraction)
      .def_property_readonly(
          "stage_times", [](const PileModel& p) { return StageList(p.stage_times()); }, "[(stage, seconds)] in order.")
      .def(
          "collides",
          [](const PileModel& pile, const Eigen::Vector3d& box_size, const py::object& poses) -> py::object {
            const auto list = PosesArg(poses, "poses");
            std::vector<std::uint8_t> hits;
            {
              py::gil_scoped_release release;
              hits = pile.CollidesMany(box_size, list);
            }
            const auto array = py::array_t<double>::ensure(poses);
            if (array && array.ndim() == 2) return py::bool_(hits.front() != 0);
            py::array_t<bool> out(static_cast<py::ssize_t>(hits.size()));
            for (size_t i = 0; i < hits.size(); ++i) out.mutable_at(i) = hits[i] != 0;
            return out;
          },
          py::arg("box_size"), py::arg("poses"),
          "Whether a box of full sizes box_size [m] collides with the pile at each camera_from_box pose: one 4x4 "
          "pose gives a bool, N x 4 x 4 poses a bool array.");
  BindBurial(m);
}

}  // namespace bestpick::python
