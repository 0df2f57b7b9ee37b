#include <pybind11/pybind11.h>

#include "bestpick/mesh/skeleton.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

void DefineSkeleton(py::module_& m) {
  m.def(
      "skeleton",
      [](const mesh::TriangleMesh& mesh, int segments, double spur_ratio) {
        mesh::SkeletonOptions options;
        options.segments = segments;
        options.spur_ratio = spur_ratio;
        return mesh::ComputeSkeleton(mesh, options);
      },
      py::arg("mesh"), py::arg("segments") = 5, py::arg("spur_ratio") = mesh::SkeletonOptions().spur_ratio,
      py::call_guard<py::gil_scoped_release>(),
      "A Wireframe of about `segments` straight segments [m] along the mean curvature flow skeleton of a closed "
      "mesh (CGAL), deterministic. Dead-end branches shorter than spur_ratio x the local radius are dropped as noise. "
      "Raises InputError for segments < 1 or a mesh that is open, not consistently oriented, non-manifold or has "
      "degenerate faces (the message says which).");
}

}  // namespace bestpick::python
