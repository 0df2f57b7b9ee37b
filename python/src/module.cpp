#include "bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "bestpick C++ core: grasp planning for randomized bin-picking with a two-fingered gripper.";
  m.attr("__version__") = BESTPICK_VERSION;
  bestpick::python::DefineCore(m);
  bestpick::python::DefineMesh(m);
  bestpick::python::DefineGripper(m);
  bestpick::python::DefineSkeleton(m);
  bestpick::python::DefineShapes(m);
  bestpick::python::DefineQuality(m);
  bestpick::python::DefineGenerateOptions(m);
  bestpick::python::DefineGrasp(m);
  bestpick::python::DefineScene(m);
  bestpick::python::DefineRender(m);
  bestpick::python::DefineFill(m);
  bestpick::python::DefinePicks(m);
  bestpick::python::DefineCycle(m);
}
