#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bestpick/mesh/auto_wireframe.hpp"
#include "bestpick/mesh/skeleton.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

void BindMeshSkeleton(py::module_& m) {
  m.def(
      "skeleton",
      [](const mesh::TriangleMesh& mesh, int segments, double spur_ratio) {
        mesh::SkeletonOptions options;
        options.segments = segments;
        options.spur_ratio = spur_ratio;
        return mesh::ComputeSkeleton(mesh, options);
      },
      py::arg("mesh"), py::arg("segments") = mesh::SkeletonOptions().segments,
      py::arg("spur_ratio") = mesh::SkeletonOptions().spur_ratio, py::call_guard<py::gil_scoped_release>(),
      "A Wireframe of about `segments` straight segments [m] along the mean curvature flow skeleton of a closed "
      "mesh (CGAL), deterministic. Dead-end branches shorter than spur_ratio x the local radius are dropped as noise. "
      "Raises InputError for segments < 1 or a mesh that is open, not consistently oriented, non-manifold or has "
      "degenerate faces (the message says which).");

  m.def(
      "auto_wireframe",
      [](const mesh::TriangleMesh& mesh, const std::string& method, double step, int segments) {
        mesh::AutoWireframeOptions options;
        options.method = mesh::ParseWireframeMethod(method);
        options.step = step;
        options.segments = segments;
        mesh::AutoWireframe result;
        {
          py::gil_scoped_release release;
          result = mesh::ComputeWireframe(mesh, options);
        }
        py::list solids;
        for (const auto& s : result.solids) {
          py::dict d;
          d["method"] = mesh::WireframeMethodName(s.method);
          d["shape"] = s.shape;
          d["segments"] = py::make_tuple(s.first_segment, s.first_segment + s.num_segments);
          d["length"] = s.length;
          d["notes"] = s.notes;
          solids.append(d);
        }
        return py::make_tuple(result.wireframe, solids, result.Describe());
      },
      py::arg("mesh"), py::arg("method") = mesh::WireframeMethodName(mesh::AutoWireframeOptions().method),
      py::arg("step") = mesh::AutoWireframeOptions().step, py::arg("segments") = mesh::AutoWireframeOptions().segments,
      "(wireframe, solids, description): a wire-frame chosen from the part's shape, per solid: 'ring' for rotational "
      "parts, 'plate' for sheet metal, 'curve' (the curve skeleton) otherwise, or the method given. No segment is "
      "shorter than step [m]; segments > 0 asks the curve method for about that many per solid. `solids` says which "
      "method made which segments and why; `description` is one line per solid. Raises InputError when the method "
      "given does not fit the part, or the part is smaller than step.");
}

}  // namespace bestpick::python
