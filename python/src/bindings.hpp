#pragma once
// What the binding files share. The bindings are thin: convert, call, return.

#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
// File paths are taken as std::filesystem::path: a str or any os.PathLike (pathlib.Path).
#include <pybind11/stl/filesystem.h>
#include <Eigen/Geometry>

#include "bestpick/mesh/part_model.hpp"
#include "bestpick/picks/clear_picks.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bestpick/quality/generate_options.hpp"

namespace bestpick::python {

/// A Python int in [lo, hi] as a C++ int. pybind11's own `int` conversion answers 2**31 with a TypeError
/// ("incompatible function arguments"); this says which argument and what was expected.
/// \throws InputError "<name>: expected an integer from lo to hi, got ..."
int IntArgument(const pybind11::handle& value, const std::string& name, int lo, int hi);

/// The pose converters every binding shares: a 4x4 array as a checked rigid pose (naming `what` when it is not
/// one), a pose as a 4x4 array, and None / [] / an N x 4 x 4 array (or, with `one_pose`, a 4x4) as a list of poses.
Eigen::Isometry3d PoseArg(const Eigen::Matrix4d& matrix, const std::string& what);
Eigen::Matrix4d MatrixOf(const Eigen::Isometry3d& pose);
std::vector<Eigen::Matrix4d> Matrices(const std::vector<Eigen::Isometry3d>& poses);
std::vector<Eigen::Isometry3d> PosesArg(const pybind11::object& poses, const std::string& what, bool one_pose = true);

/// A bestpick.Mesh or a bestpick.PartModel as a part model; nullopt for None.
/// \throws InputError "part: expected a bestpick.Mesh or a bestpick.PartModel"
std::optional<mesh::PartModel> PartArg(const pybind11::object& part);
/// GenerateOptions from `options` (a GenerateOptions or None: the defaults) with `keywords` (parameter names or
/// keywords, e.g. step=0.006, edges=8) set on it, each checked.
quality::GenerateOptions GenerateOptionsArg(const pybind11::object& options, const pybind11::kwargs& keywords);
/// The recorded generation parameters as a dict, by their names.
pybind11::dict GenerationParametersDict(const quality::GenerationParameters& recorded);
/// Stage times as a list of (name, seconds) tuples.
pybind11::list StageList(const pile::StageTimes& times);
/// The pick options shared by plan_picks and run_cycle.
picks::PickOptions PickOptionsArg(const pybind11::object& eta, const std::vector<int>& clearance,
                                  const std::optional<double>& margin,
                                  const std::optional<Eigen::Vector3d>& approach_axis, double approach_half_angle,
                                  const std::optional<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>& workspace,
                                  bool check_hashes, double pregrasp_distance, double max_burial,
                                  double burial_tolerance, double sweep_budget, double lift,
                                  const std::optional<Eigen::Vector3d>& lift_axis, double opening_margin,
                                  const pybind11::object& spread, const pybind11::object& stop_short);
/// "auto" (PickOptions::kStopShortAuto) or metres.
double StopShortArg(const pybind11::object& stop_short);
/// η as Python gives it: "auto" (by the sweep budget), None (the whole set) or a count >= 1.
/// \throws InputError naming `eta` otherwise
int EtaArg(const pybind11::object& eta);
/// A sweep's result as the dict plan_picks returns (arrays candidate, grasp, Q, q, r, camera_from_gripper,
/// clearance_level; checks; the per-candidate counts).
pybind11::dict PicksDict(const picks::PickResult& result);
/// The inverse of PicksDict (what picks_to_json and CycleResult are given back).
picks::PickResult PickResultArg(const pybind11::object& picks);
/// The tag of the Picks result class (record.hpp).
struct PicksTag {};
/// A list of (name, seconds) pairs as stage times.
pile::StageTimes StagesArg(const std::vector<std::pair<std::string, double>>& stages);

// One Define<Module>() per C++ module, each filling the submodule bestpick._core.<module> (module.cpp), bottom to
// top; the Bind*() parts of a module live in files named after it (mesh_shapes_py.cpp, ...).
void DefineCore(pybind11::module_& m);
void DefineMesh(pybind11::module_& m);
void DefineGripper(pybind11::module_& m);
void DefineGrasp(pybind11::module_& m);
void DefineQuality(pybind11::module_& m);
void DefinePerception(pybind11::module_& m);
void DefinePile(pybind11::module_& m);
void DefinePicks(pybind11::module_& m);
void DefineIo(pybind11::module_& m);
void DefineCycle(pybind11::module_& m);
void DefineSynth(pybind11::module_& m);

void BindMeshShapes(pybind11::module_& m);  // extrusions, revolutions, example parts, solid preparation, resting poses
void BindMeshSkeleton(pybind11::module_& m);  // the curve skeleton and the automatic wire-frame
void BindPartModel(pybind11::module_& m);
void BindGraspSet(pybind11::module_& m);         // grasp sets, their generation and evaluation
void BindGenerateOptions(pybind11::module_& m);  // the grasp-generation parameters
void BindFill(pybind11::module_& m);             // hole fill of disparity maps
void BindBop(pybind11::module_& m);              // BOP datasets: ground truth, results CSV, the scene of a view
void BindBurial(pybind11::module_& m);           // the burial of part instances in a pile model

}  // namespace bestpick::python
