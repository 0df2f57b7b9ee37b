#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bestpick/mesh/example_parts.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/plausibility.hpp"
#include "bestpick/mesh/resting_poses.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "bestpick/mesh/solid_preparation.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

namespace {

mesh::Polygon2 PolygonOf(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>& points) {
  mesh::Polygon2 polygon;
  for (Eigen::Index i = 0; i < points.rows(); ++i) polygon.push_back(points.row(i).transpose());
  return polygon;
}

using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

}  // namespace

void BindMeshShapes(py::module_& m) {
  m.def(
      "extrude",
      [](const Points2& outer, const std::vector<Points2>& holes, double z0, double z1, double max_edge) {
        mesh::Region2 region{PolygonOf(outer), {}};
        for (const auto& h : holes) region.holes.push_back(PolygonOf(h));
        py::gil_scoped_release release;
        return mesh::ExtrudeRegion(region, z0, z1, max_edge);
      },
      py::arg("outer"), py::arg("holes") = std::vector<Points2>{}, py::arg("z0") = 0.0, py::arg("z1"),
      py::arg("max_edge") = 0.0,
      "The closed solid of a planar region (outer loop, holes: n x 2 arrays [m]) extruded from z0 to z1; boundary "
      "edges longer than max_edge are split and the caps get interior points that far apart (0: none).");
  m.def(
      "revolve",
      [](const Points2& profile, int segments) { return mesh::RevolveProfile(PolygonOf(profile), segments); },
      py::arg("profile"), py::arg("segments") = 64,
      "The closed solid of revolution about z of a profile polygon in the (r, h) half-plane (n x 2 [m], r >= 0).");
  m.def("example_part_names", &mesh::ExamplePartNames, "The names example_part() knows.");
  m.def("example_part", &mesh::MakeExamplePart, py::arg("name"),
        "A typical bin-picking part generated in code, in metres: t-bracket, l-bracket, gear, ring, pulley, shaft, "
        "two-shells (see example_part_description()).");
  m.def("example_part_description", &mesh::DescribeExamplePart, py::arg("name"), "One line: what the part is.");

  m.def(
      "diagnose_solid",
      [](const mesh::TriangleMesh& mesh) {
        const mesh::SolidDiagnosis d = mesh::DiagnoseSolid(mesh);
        py::dict out;
        out["holes"] = d.holes;
        out["boundary_edges"] = d.boundary_edges;
        out["non_manifold_edges"] = d.non_manifold_edges;
        out["self_intersections"] = d.self_intersections;
        out["inward"] = d.inward;
        out["shells"] = d.shells;
        out["planned"] = d.planned;
        out["summary"] = d.Summary();
        return out;
      },
      py::arg("mesh"),
      "What the offline stage would have to repair in a mesh, without changing it: a dict of counts, 'planned' "
      "(the repairs, in order) and 'summary' (one line).");
  m.def(
      "implausible_part_reason",
      [](const mesh::TriangleMesh& mesh) -> std::optional<std::string> {
        std::string reason = mesh::ImplausiblePartReason(mesh);
        if (reason.empty()) return std::nullopt;
        return reason;
      },
      py::arg("mesh"),
      "Why the mesh cannot be a part, in the words generate refuses it with (no triangles, a few vertices far "
      "from the rest, a size outside 0.1 mm to 10 m, a place more than 10 m from "
      "the origin), or None. Checked on the mesh as read, before any repair.");
  m.def(
      "prepare_solid",
      [](const mesh::TriangleMesh& mesh) {
        mesh::PreparedSolid p;
        {
          py::gil_scoped_release release;
          p = mesh::PrepareSolid(mesh);
        }
        return py::make_tuple(p.surface, p.solid, p.actions);
      },
      py::arg("mesh"),
      "(surface, solid, actions): the mesh made fit for the offline stage; contacts use `surface`, feasibility, "
      "containment and the centre of mass use `solid` (closed, outward, manifold).");
  m.def(
      "resting_poses",
      [](const mesh::TriangleMesh& mesh, const std::optional<Eigen::Vector3d>& center_of_mass) {
        const auto poses = mesh::ComputeRestingPoses(mesh, center_of_mass.value_or(mesh::CenterOfMass(mesh)));
        py::list out;
        for (const auto& p : poses) {
          py::dict d;
          d["probability"] = p.probability;
          d["down"] = p.down_P;
          d["height"] = p.height;
          d["margin"] = p.margin;
          d["table_from_part"] = Eigen::Matrix4d(p.X_TP.matrix());
          out.append(d);
        }
        return out;
      },
      py::arg("mesh"), py::arg("center_of_mass") = py::none(),
      "The stable resting poses of the part on a plane (quasi-static, from its convex hull and centre of mass), most "
      "probable first: dicts of probability, down (the part-frame direction into the plane), height, margin and "
      "table_from_part (4 x 4).");
}

}  // namespace bestpick::python
