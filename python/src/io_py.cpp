// Bindings of the io module: scene files, images, calibration, BOP cameras, grasp poses, picks.json.
#include <algorithm>
#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/io/bop_camera.hpp"
#include "bestpick/io/grasp_set_json.hpp"
#include "bestpick/io/image_io.hpp"
#include "bestpick/io/picks_json.hpp"
#include "bestpick/io/scene_description.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/perception/image.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using io::SceneCandidate;
using io::SceneDescription;

void DefineIo(py::module_& m) {
  m.attr("MAX_CANDIDATES") = io::kMaxCandidates;
  py::class_<SceneCandidate>(m, "SceneCandidate", "A part the vision system localised.")
      .def(py::init([](int id, const Eigen::Matrix4d& camera_from_part, int part_index, double visible_fraction) {
             return SceneCandidate{id, PoseArg(camera_from_part, "camera_from_part"), part_index, visible_fraction};
           }),
           py::arg("id"), py::arg("camera_from_part"), py::arg("part_index") = -1,
           py::arg("visible_fraction") = std::numeric_limits<double>::quiet_NaN())
      .def_readwrite("id", &SceneCandidate::id)
      .def_property(
          "camera_from_part", [](const SceneCandidate& c) { return MatrixOf(c.camera_from_part); },
          [](SceneCandidate& c, const Eigen::Matrix4d& pose) {
            c.camera_from_part = PoseArg(pose, "camera_from_part");
          })
      .def_readwrite("part_index", &SceneCandidate::part_index)
      .def_readwrite("visible_fraction", &SceneCandidate::visible_fraction);

  py::class_<SceneDescription>(m, "Scene",
                               "One cycle's input, the scene file (format bestpick.scene v1): camera, images, "
                               "candidate poses, bin, and for synthetic scenes the ground truth.")
      .def(py::init<>())
      .def_static(
          "load", [](const std::filesystem::path& path) { return io::LoadScene(path.string()); }, py::arg("path"),
          "Reads a scene file (format bestpick.scene).")
      .def_static("from_json", &io::SceneFromJson, py::arg("text"), py::arg("where") = "scene")
      .def(
          "save",
          [](const SceneDescription& scene, const std::filesystem::path& path) { io::SaveScene(scene, path.string()); },
          py::arg("path"), "Writes the scene file atomically.")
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
      .def_readwrite("color_path", &SceneDescription::color_path,
                     "A colour or grey image of the camera's view (images.color), for pictures only; '' = none.")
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
      .def_readwrite("camera_pose_given", &SceneDescription::camera_pose_given,
                     "Whether the scene gives the camera's pose (picks.json then gives world poses too).")
      .def(
          "true_camera_from_part", [](const SceneDescription& s, int i) { return MatrixOf(s.TrueCameraFromPart(i)); },
          py::arg("candidate"));

  m.def(
      "load_bop_camera",
      [](const std::string& path, const std::string& image_id) {
        const io::BopCamera camera = io::LoadBopCamera(path, image_id);
        return py::make_tuple(camera.intrinsics.K(), camera.depth_metres_per_count);
      },
      py::arg("path"), py::arg("image_id") = "",
      "(K, metres per depth count) of a BOP camera file (scene_camera.json entry or camera.json).");
  BindBop(m);

  m.def("save_stereo_calibration", &io::SaveStereoCalibration, py::arg("camera"), py::arg("path"),
        "Writes calib.yml (OpenCV FileStorage: K1, D1, K2, D2, R, T, Q) of a rectified pair, atomically.");
  m.def("load_stereo_calibration", &io::LoadStereoCalibration, py::arg("path"),
        "The intrinsics and baseline of a rectified pair from an OpenCV FileStorage file.");
  m.def("depth_to_counts", &io::DepthToCounts, py::arg("depth"), py::arg("metres_per_count"));
  m.def("counts_to_depth", &io::CountsToDepth, py::arg("counts"), py::arg("metres_per_count"));

  m.def("read_gray_image", &io::ReadGrayImage, py::arg("path"), "An 8-bit grey image as a uint8 array.");
  m.def("read_depth_png", &io::ReadDepthPng, py::arg("path"), "A 16-bit depth PNG as stored (uint16 counts).");
  m.def(
      "write_png", [](const perception::ImageU8& image, const std::string& path) { io::WritePng(image, path); },
      py::arg("image"), py::arg("path"));
  m.def(
      "write_png", [](const perception::ImageU16& image, const std::string& path) { io::WritePng(image, path); },
      py::arg("image"), py::arg("path"), "Writes a uint8 or uint16 array as a PNG, atomically.");

  m.def(
      "load_grasp_poses",
      [](const std::string& path) {
        const auto poses = io::LoadGraspPoses(path);
        std::vector<std::string> names;
        std::vector<Eigen::Matrix4d> matrices;
        for (const auto& p : poses) {
          names.push_back(p.name);
          matrices.push_back(p.X_PG.matrix());
        }
        return std::make_pair(names, matrices);
      },
      py::arg("path"), "(names, 4x4 poses) of a grasp pose file (format bestpick.grasp_poses).");
  m.def(
      "picks_to_json",
      [](const py::object& picks, const io::SceneDescription& scene, const quality::GraspSet& grasps,
         const std::vector<std::pair<std::string, double>>& stages, const std::string& scene_path,
         const std::string& grasps_path, const py::object& eta, const std::vector<int>& clearance,
         const std::optional<double>& margin, const std::optional<gripper::Gripper>& gripper, double max_burial,
         double burial_tolerance, double sweep_budget, double lift, const std::optional<Eigen::Vector3d>& lift_axis,
         double opening_margin, double pregrasp, const py::object& stop_short) {
        picks::PickOptions options;
        options.max_stop_short = StopShortArg(stop_short);
        options.lift_distance = lift;
        options.lift_axis = lift_axis;
        options.opening_margin = opening_margin;
        options.pregrasp_distance = pregrasp;
        options.eta = EtaArg(eta);
        options.sweep_budget = sweep_budget;
        options.clearance_levels = clearance;
        options.margin = margin;
        options.max_burial = max_burial;  // recorded in the file's options, as the sweep ran
        options.burial.tolerance = burial_tolerance;
        io::PicksContext context{scene_path, grasps_path, {}, StagesArg(stages)};
        if (scene.HasCameraPose()) context.world_from_camera = scene.camera.world_from_left;
        if (gripper) context.flange_from_tcp = gripper->params().flange_from_tcp;
        std::vector<Eigen::Isometry3d> camera_from_parts;
        for (const io::SceneCandidate& c : scene.candidates) {
          context.candidate_ids.push_back(c.id);
          camera_from_parts.push_back(c.camera_from_part);
        }
        return io::PicksToJson(PickResultArg(picks), options, grasps, camera_from_parts, context);
      },
      py::arg("picks"), py::arg("scene"), py::arg("grasps"), py::arg("stages"), py::arg("scene_path") = "",
      py::arg("grasps_path") = "", py::arg("eta") = "auto",
      py::arg("clearance") = picks::PickOptions().clearance_levels, py::arg("margin") = py::none(),
      py::arg("gripper") = py::none(), py::arg("max_burial") = picks::PickOptions().max_burial,
      py::arg("burial_tolerance") = picks::PickOptions().burial.tolerance,
      py::arg("sweep_budget") = picks::PickOptions().sweep_budget, py::arg("lift") = picks::PickOptions().lift_distance,
      py::arg("lift_axis") = py::none(), py::arg("opening_margin") = picks::PickOptions().opening_margin,
      py::arg("pregrasp") = picks::PickOptions().pregrasp_distance, py::arg("stop_short") = "auto",
      "The picks file's text for plan_picks' dict on a scene's candidates (the C++ writer CycleResult.save uses); "
      "the options given are recorded as the sweep's.");
}

}  // namespace bestpick::python
