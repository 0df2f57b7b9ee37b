#pragma once
// One Define<Module>() per binding file, called from module.cpp. The bindings are thin: convert, call, return.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pybind11/pybind11.h>

#include "bestpick/picks/clear_picks.hpp"
#include "bestpick/quality/generate_options.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/pile/pile_model.hpp"

namespace bestpick::python {

/// A Python int in [lo, hi] as a C++ int. pybind11's own `int` conversion answers 2**31 with a TypeError
/// ("incompatible function arguments"); this says which argument and what was expected.
/// \throws InputError "<name>: expected an integer from lo to hi, got ..."
int IntArgument(const pybind11::handle& value, const std::string& name, int lo, int hi);

/// A bestpick.Mesh or a bestpick.PartModel as a part model; nullopt for None.
/// \throws InputError "part: expected a bestpick.Mesh or a bestpick.PartModel"
std::optional<mesh::PartModel> PartArg(const pybind11::object& part);
/// GenerateOptions from `options` (a GenerateOptions or None: the defaults) with `keywords` (parameter names or
/// keywords, e.g. step=0.006, edges=8) set on it, each checked.
quality::GenerateOptions GenerateOptionsArg(const pybind11::object& options, const pybind11::kwargs& keywords);
/// Stage times as a list of (name, seconds) tuples.
pybind11::list StageList(const pile::StageTimes& times);
/// The pick options shared by plan_picks and run_cycle.
picks::PickOptions PickOptionsArg(const pybind11::object& eta, const std::vector<int>& clearance,
                                  const std::optional<double>& margin,
                                  const std::optional<Eigen::Vector3d>& approach_axis, double approach_half_angle,
                                  const std::optional<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>& workspace,
                                  bool check_hashes);
/// A sweep's result as the dict plan_picks returns (arrays candidate, grasp, Q, q, r, camera_from_gripper,
/// clearance_level; checks; the per-candidate counts).
pybind11::dict PicksDict(const picks::PickResult& result);

void DefineCore(pybind11::module_& m);
void DefineMesh(pybind11::module_& m);
void DefineGripper(pybind11::module_& m);
void DefineGrasp(pybind11::module_& m);
void DefineQuality(pybind11::module_& m);
void DefineGenerateOptions(pybind11::module_& m);  // the grasp-generation parameters
void DefineSkeleton(pybind11::module_& m);  // the curve skeleton and the automatic wire-frame
void DefineShapes(pybind11::module_& m);    // extrusions, revolutions, example parts, solid preparation, resting poses
void DefineScene(pybind11::module_& m);   // cameras, bin, images, disparity, scene files
void DefineRender(pybind11::module_& m);  // ray-cast rendering of synthetic bins
void DefineFill(pybind11::module_& m);    // hole fill of disparity maps
void DefinePicks(pybind11::module_& m);   // the clear-pick sweep
void DefineCycle(pybind11::module_& m);   // one online cycle from files

}  // namespace bestpick::python
