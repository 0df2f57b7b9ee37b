#include <string>

#include <pybind11/eigen.h>

#include "bestpick/core/error.hpp"
#include "bestpick/quality/epsilon.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

namespace {

quality::EpsilonMethod ParseMethod(const std::string& method) {
  if (method == "fast") return quality::EpsilonMethod::kFast;
  if (method == "qhull") return quality::EpsilonMethod::kQhull;
  throw InputError("epsilon_quality: method must be 'fast' or 'qhull', got '" + method + "'");
}

}  // namespace

void DefineQuality(py::module_& m) {
  m.def(
      "epsilon_quality",
      [](const quality::ContactMatrixRef& points, const quality::ContactMatrixRef& normals,
         const Eigen::Vector3d& center, double radius, double mu, int edges, const std::string& method) {
        quality::EpsilonOptions options;
        options.mu = mu;
        options.cone_edges = edges;
        options.method = ParseMethod(method);
        // One evaluator (qhull context and buffers) per calling thread, reused across calls.
        thread_local quality::EpsilonEvaluator evaluator;
        return evaluator.Evaluate(points, normals, center, radius, options);
      },
      py::arg("points"), py::arg("normals"), py::arg("center"), py::arg("radius"),
      py::arg("mu") = quality::EpsilonOptions().mu, py::arg("edges") = quality::EpsilonOptions().cone_edges,
      py::arg("method") = "fast", py::call_guard<py::gil_scoped_release>(),
      "Ferrari–Canny L1 epsilon quality q of a grasp (docs/concepts.md, \"The offline stage: the grasp set\"): "
      "points and OUTWARD normals are n x 3 float64 "
      "arrays (part frame, metres), center the centre of mass, radius the torque radius rho (> 0), mu the friction "
      "coefficient, edges the friction-cone edges (>= 3), method 'fast' (exact expanding polytope) or 'qhull' (the "
      "full-hull reference). Returns q > 0, or -1 when the grasp is not force-closed. Raises InputError on bad "
      "input.");

  BindGraspSet(m);
  BindGenerateOptions(m);
}

}  // namespace bestpick::python
