// Bindings of the mesh module's part model.
#include <algorithm>
#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using mesh::PartModel;

// A bestpick.Mesh or a bestpick.PartModel (or None).
std::optional<PartModel> PartArg(const py::object& part) {
  if (part.is_none()) return std::nullopt;
  if (py::isinstance<PartModel>(part)) return part.cast<PartModel>();
  if (py::isinstance<mesh::TriangleMesh>(part)) return PartModel(part.cast<mesh::TriangleMesh>());
  throw InputError("part: expected a bestpick.Mesh or a bestpick.PartModel");
}

void BindPartModel(py::module_& m) {
  py::class_<PartModel>(m, "PartModel",
                        "A part as both stages use it, computed once: the mesh and its hash, the solid made of it "
                        "(prepare_solid), the centre of mass and rho. generate_grasps and evaluate_grasps rate "
                        "grasps on it; every cycle's pile model places instances of it.")
      .def(py::init<const mesh::TriangleMesh&>(), py::arg("mesh"))
      .def_property_readonly("mesh", &PartModel::mesh)
      .def_property_readonly("content_hash", &PartModel::content_hash,
                             "The mesh's content hash (content_hash(mesh)), computed once.")
      .def_property_readonly("surface", &PartModel::surface, "The surface contacts are computed on.")
      .def_property_readonly("solid", &PartModel::solid,
                             "The solid for feasibility, containment and the centre of mass.")
      .def_property_readonly("is_closed", &PartModel::is_closed, "Whether the mesh was a solid as given.")
      .def_property_readonly(
          "preparation", [](const PartModel& p) { return p.prepared().actions; },
          "What was done to make the solid (empty when nothing).")
      .def_property_readonly("center_of_mass", &PartModel::center_of_mass)
      .def_property_readonly("rho", &PartModel::rho, "The largest distance of the surface from the centre of mass.")
      .def("__repr__",
           [](const PartModel& p) {
             return "PartModel(" + std::to_string(p.mesh().num_faces()) + " triangles, " +
                    (p.is_closed() ? std::string("closed") : p.prepared().Summary()) + ", " + p.content_hash() + ")";
           })
      .def(
          "collides",
          [](const PartModel& part, const Eigen::Vector3d& size, const Eigen::Matrix4d& part_from_box) {
            return part.BoxCollides(size, PoseArg(part_from_box, "part_from_box"));
          },
          py::arg("box_size"), py::arg("part_from_box"));
}

}  // namespace bestpick::python
