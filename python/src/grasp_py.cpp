// Bindings of the grasp module: the sampling grid's limit.
#include <pybind11/pybind11.h>

#include "bestpick/grasp/sampling_grid.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

void DefineGrasp(py::module_& m) { m.attr("MAX_GRID_SAMPLES") = grasp::kMaxGridSamples; }

}  // namespace bestpick::python
