#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/stage_timer.hpp"
#include "bestpick/cycle/run_cycle.hpp"
#include "bestpick/io/grasp_set_json.hpp"
#include "bestpick/io/picks_json.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bindings.hpp"
#include "record.hpp"

namespace py = pybind11;

namespace bestpick::python {
namespace {

// A cycle's result with what save() needs: the grasp set it ran with (kept alive here) and its options.
struct BoundCycle {
  cycle::CycleResult result;
  cycle::CycleOptions options;
  py::object grasps;  // a bestpick.GraspSet
  std::string grasps_path;
};

}  // namespace

void DefineCycle(py::module_& m) {
  py::class_<BoundCycle>(m, "CycleResult",
                         "One cycle's pile model, clear picks and stage times (run_cycle); save() writes picks.json.")
      .def_property_readonly("scene_path", [](const BoundCycle& c) { return c.result.scene_path; })
      .def_property_readonly("scene", [](const BoundCycle& c) { return c.result.scene; })
      .def_property_readonly(
          "pile", [](const BoundCycle& c) -> const pile::PileModel& { return c.result.pile; },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "picks", [](const BoundCycle& c) { return Record<PicksTag>{PicksDict(c.result.picks)}; },
          "The dict plan_picks returns (candidate indices are the scene's candidate order).")
      .def_property_readonly("stages", [](const BoundCycle& c) { return StageList(c.result.stages); })
      .def_property_readonly(
          "notes", [](const BoundCycle& c) { return c.result.notes; },
          "Why the cycle found less than it could (e.g. a depth map without a valid pixel).")
      .def_property_readonly("grasps", [](const BoundCycle& c) { return c.grasps; })
      .def(
          "to_json",
          [](const BoundCycle& c, const std::vector<std::pair<std::string, double>>& extra_stages,
             const std::optional<std::string>& grasps_path) {
            const quality::GraspSet& grasps = c.grasps.cast<const quality::GraspSet&>();
            return cycle::CycleToJson(c.result, c.options, grasps, grasps_path.value_or(c.grasps_path),
                                      StagesArg(extra_stages));
          },
          py::arg("extra_stages") = std::vector<std::pair<std::string, double>>{}, py::arg("grasps_path") = py::none(),
          "The picks file's text (format bestpick.picks, version 1); extra_stages [(name, seconds)] are added to "
          "its timing; grasps_path is recorded (default: the grasp file run_cycle read, else empty).")
      .def(
          "save",
          [](const BoundCycle& c, const std::filesystem::path& file,
             const std::vector<std::pair<std::string, double>>& extra_stages,
             const std::optional<std::string>& grasps_path) {
            const quality::GraspSet& grasps = c.grasps.cast<const quality::GraspSet&>();
            cycle::SaveCycle(c.result, c.options, grasps, grasps_path.value_or(c.grasps_path), file.string(),
                             StagesArg(extra_stages));
          },
          py::arg("path"), py::arg("extra_stages") = std::vector<std::pair<std::string, double>>{},
          py::arg("grasps_path") = py::none(), "Writes picks.json atomically (the text of to_json).")
      .def("__repr__", [](const BoundCycle& c) {
        return "<bestpick.CycleResult: " + std::to_string(c.result.picks.picks.size()) + " clear picks on " +
               std::to_string(c.result.scene.candidates.size()) + " candidates of " + c.result.scene_path + ">";
      });

  m.def(
      "run_cycle",
      [](const py::object& scene_arg, const py::object& grasps, const py::object& gripper, const py::object& eta,
         const std::vector<int>& clearance, const std::optional<double>& margin,
         const std::optional<Eigen::Vector3d>& approach_axis, double approach_half_angle,
         const std::optional<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>& workspace,
         const pile::PileOptions& pile_options, const py::object& part, bool check_hashes, double pregrasp,
         const std::optional<std::string>& scene_path_recorded, double max_burial, double burial_tolerance,
         double sweep_budget, double lift, const std::optional<Eigen::Vector3d>& lift_axis, double opening_margin,
         const py::object& spread, const py::object& stop_short) {
        cycle::CycleOptions options;
        options.picks = PickOptionsArg(eta, clearance, margin, approach_axis, approach_half_angle, workspace,
                                       check_hashes, pregrasp, max_burial, burial_tolerance, sweep_budget, lift,
                                       lift_axis, opening_margin, spread, stop_short);
        options.pile = pile_options;
        options.picks.Validate();
        // The scene first, then the grasp file: a bad scene is named even when the grasp file is bad too.
        StageTimes stages;
        StageTimer timer(stages);
        // A scene file's path, or a Scene made in memory (bestpick.scene_from_bop's).
        std::string scene_path;
        io::SceneDescription scene;
        if (py::isinstance<io::SceneDescription>(scene_arg)) {
          scene = scene_arg.cast<io::SceneDescription>();
        } else {
          if (!py::isinstance<py::str>(scene_arg) && !py::hasattr(scene_arg, "__fspath__"))
            throw InputError("scene: expected a bestpick.Scene or the path of a scene file");
          scene_path = py::str(py::module_::import("os").attr("fspath")(scene_arg));
          scene = io::LoadScene(scene_path);
          timer.Lap("read scene.json");
        }
        py::object set = grasps;
        std::string grasps_path;
        if (!py::isinstance<quality::GraspSet>(grasps)) {
          if (!py::isinstance<py::str>(grasps) && !py::hasattr(grasps, "__fspath__"))
            throw InputError("grasps: expected a bestpick.GraspSet or the path of a grasp file");
          grasps_path = py::str(py::module_::import("os").attr("fspath")(grasps));
          set = py::cast(io::LoadGraspSet(grasps_path));
          timer.Lap("read grasps");
        }
        const gripper::Gripper chosen =
            gripper.is_none() ? gripper::Gripper::Default() : gripper.cast<gripper::Gripper>();
        const std::optional<mesh::PartModel> model = PartArg(part);
        const quality::GraspSet& grasp_set = set.cast<const quality::GraspSet&>();
        cycle::CycleResult result = [&] {
          py::gil_scoped_release release;
          return cycle::RunCycle(std::move(scene), grasp_set, chosen, options, model ? &*model : nullptr);
        }();
        result.scene_path = scene_path_recorded.value_or(scene_path);
        result.stages.insert(result.stages.begin(), stages.begin(), stages.end());
        return BoundCycle{std::move(result), options, set, grasps_path};
      },
      py::arg("scene"), py::arg("grasps"), py::arg("gripper") = py::none(), py::arg("eta") = "auto",
      py::arg("clearance") = picks::PickOptions().clearance_levels, py::arg("margin") = py::none(),
      py::arg("approach_axis") = py::none(), py::arg("approach_half_angle") = picks::PickOptions().approach_half_angle,
      py::arg("workspace") = py::none(), py::arg("pile_options") = pile::PileOptions(), py::arg("part") = py::none(),
      py::arg("check_hashes") = true, py::arg("pregrasp") = picks::PickOptions().pregrasp_distance,
      py::arg("scene_path") = py::none(), py::arg("max_burial") = picks::PickOptions().max_burial,
      py::arg("burial_tolerance") = picks::PickOptions().burial.tolerance,
      py::arg("sweep_budget") = picks::PickOptions().sweep_budget, py::arg("lift") = picks::PickOptions().lift_distance,
      py::arg("lift_axis") = py::none(), py::arg("opening_margin") = picks::PickOptions().opening_margin,
      py::arg("spread") = "auto", py::arg("stop_short") = "auto",
      "One online cycle (C++ RunCycle): reads the scene file (or takes a Scene), builds its pile model (SGBM on the "
      "stereo pair, else "
      "the depth map), sweeps grasps (a GraspSet or a grasp file's path) over its candidates with the options of "
      "plan_picks. gripper None: the default gripper; part: a Mesh or PartModel built once (default the scene's "
      "part file); scene_path: what picks.json records as the scene (default the file's path, '' for a Scene). "
      "A depth map without one valid pixel gives no pick and no error: result.notes says why. Returns a "
      "CycleResult; result.save(path) writes picks.json.");
}

}  // namespace bestpick::python
