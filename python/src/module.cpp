#include "bindings.hpp"

namespace py = pybind11;

// One submodule per C++ module, bottom to top (a default argument needs its type registered first); the package
// bestpick re-exports them as bestpick.mesh, bestpick.quality, ... and their names at its top level.
PYBIND11_MODULE(_core, m) {
  using namespace bestpick::python;
  m.doc() = "bestpick C++ core: grasp planning for randomized bin-picking with a two-fingered gripper.";
  m.attr("__version__") = BESTPICK_VERSION;
  auto core = m.def_submodule("core", "Errors, poses, threads, logging and progress.");
  DefineCore(core);
  auto mesh = m.def_submodule("mesh", "Triangle meshes, wire-frames, solid preparation, part models.");
  DefineMesh(mesh);
  auto gripper = m.def_submodule("gripper", "The parallel two-finger gripper.");
  DefineGripper(gripper);
  auto grasp = m.def_submodule("grasp", "The sampling grid of grasps.");
  DefineGrasp(grasp);
  auto quality = m.def_submodule("quality", "Epsilon quality, grasp sets, their generation and evaluation.");
  DefineQuality(quality);
  auto perception = m.def_submodule("perception", "Cameras, disparity, the fill of missing depth.");
  DefinePerception(perception);
  auto pile = m.def_submodule("pile", "The bin and the pile model.");
  DefinePile(pile);
  auto picks = m.def_submodule("picks", "The clear-pick sweep.");
  DefinePicks(picks);
  auto io = m.def_submodule("io", "Scene files, images, calibration, BOP cameras, grasp poses, picks.json.");
  DefineIo(io);
  auto cycle = m.def_submodule("cycle", "One online cycle from a scene file to picks.");
  DefineCycle(cycle);
  auto synth = m.def_submodule("synth", "Rendering of synthetic bins and the sensor models.");
  DefineSynth(synth);
}
