#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/repair.hpp"
#include "bestpick/mesh/topology.hpp"
#include "bestpick/mesh/wireframe.hpp"
#include "bindings.hpp"
#include "record.hpp"

namespace py = pybind11;

namespace bestpick::python {

using mesh::TriangleMesh;

namespace {

// A read-only numpy view of an Eigen row-major matrix owned by `owner` (no copy).
template <typename Matrix>
py::array ReadOnlyView(const Matrix& data, py::handle owner) {
  using Scalar = typename Matrix::Scalar;
  py::array_t<Scalar> view({static_cast<py::ssize_t>(data.rows()), static_cast<py::ssize_t>(3)},
                           {static_cast<py::ssize_t>(3 * sizeof(Scalar)), static_cast<py::ssize_t>(sizeof(Scalar))},
                           data.data(), owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(view);
}

struct TopologyTag {};

py::dict TopologyDict(const mesh::TopologyReport& t) {
  py::dict d;
  d["closed"] = t.is_closed();
  d["oriented"] = t.is_oriented();
  d["solid"] = t.is_solid();
  d["edges"] = t.num_edges;
  d["boundary_edges"] = t.boundary_edges;
  d["non_manifold_edges"] = t.non_manifold_edges;
  d["inconsistent_edges"] = t.inconsistent_edges;
  d["degenerate_faces"] = t.degenerate_faces;
  d["duplicate_faces"] = t.duplicate_faces;
  d["signed_volume"] = t.signed_volume;
  d["summary"] = t.Summary();
  return d;
}

}  // namespace

void DefineMesh(py::module_& m) {
  BindRecord<TopologyTag>(m, "Topology",
                          "A mesh's topology: closed, oriented, solid, edge and face counts, signed volume, summary.");
  py::class_<TriangleMesh>(m, "Mesh",
                           "A triangle mesh: float64 vertices (N x 3, metres) and int32 faces (M x 3), immutable.")
      .def(py::init(
               [](const mesh::Vertices& vertices, const mesh::Faces& faces) { return TriangleMesh(vertices, faces); }),
           py::arg("vertices"), py::arg("faces"),
           "A mesh from arrays (copied). Raises InputError on a non-finite vertex or an index out of range.")
      .def_static(
          "load",
          [](const std::filesystem::path& file, const std::string& unit, std::optional<double> scale, bool weld) {
            const std::string path = file.string();
            if (!scale) return mesh::LoadMesh(path, unit, weld);
            if (unit != "m") throw InputError(path + ": give either unit or scale, not both");
            mesh::MeshLoadOptions options;
            options.scale = *scale;
            options.weld = weld;
            return mesh::LoadMesh(path, options);
          },
          py::arg("path"), py::arg("unit") = "m", py::arg("scale") = py::none(), py::arg("weld") = true,
          py::call_guard<py::gil_scoped_release>(),
          "Loads STL (binary or ASCII), OBJ, PLY, OFF, ... through assimp, scaled to metres by unit ('m', 'cm', "
          "'mm', 'inch') or by an explicit scale, with equal vertices welded. Raises InputError naming the file.")
      .def(
          "save", [](const TriangleMesh& m, const std::filesystem::path& path) { mesh::SaveMesh(m, path.string()); },
          py::arg("path"), py::call_guard<py::gil_scoped_release>(),
          "Writes .ply (binary, float64), .stl (binary) or .obj, atomically.")
      .def_property_readonly(
          "vertices", [](py::object self) { return ReadOnlyView(self.cast<const TriangleMesh&>().vertices(), self); },
          "N x 3 float64 read-only view of the vertices [m] (no copy).")
      .def_property_readonly(
          "faces", [](py::object self) { return ReadOnlyView(self.cast<const TriangleMesh&>().faces(), self); },
          "M x 3 int32 read-only view of the faces (no copy).")
      .def_property_readonly("num_vertices", &TriangleMesh::num_vertices)
      .def_property_readonly("num_faces", &TriangleMesh::num_faces)
      .def("__len__", &TriangleMesh::num_faces, "The number of triangles.")
      .def_property_readonly(
          "bounds",
          [](const TriangleMesh& mesh) {
            const auto box = mesh.bounds();
            return std::make_pair(Eigen::Vector3d(box.min()), Eigen::Vector3d(box.max()));
          },
          "(min, max) corners of the axis-aligned bounding box [m].")
      .def_property_readonly(
          "extents", [](const TriangleMesh& mesh) { return Eigen::Vector3d(mesh.bounds().sizes()); },
          "Side lengths of the axis-aligned bounding box [m].")
      .def_property_readonly("surface_area", &TriangleMesh::surface_area, "[m²]")
      .def_property_readonly(
          "volume", [](const TriangleMesh& mesh) { return mesh::ComputeMassProperties(mesh).volume; },
          "Enclosed volume [m³]. Raises InputError for a mesh that is not closed and oriented.")
      .def_property_readonly("center_of_mass", &mesh::CenterOfMass,
                             "Volume centroid [m] (area centroid, with a warning, for an open mesh).")
      .def_property_readonly(
          "inertia", [](const TriangleMesh& mesh) { return mesh::ComputeMassProperties(mesh).inertia; },
          "3 x 3 inertia tensor about the centre of mass for a density of 1 kg/m³. Raises InputError for an open "
          "mesh.")
      .def("max_radius", &mesh::MaxRadius, py::arg("center"),
           "Largest distance [m] from center to a vertex (the torque radius ρ of the epsilon quality).")
      .def_property_readonly(
          "is_closed", [](const TriangleMesh& mesh) { return mesh::AnalyzeTopology(mesh).is_closed(); },
          "Every edge has exactly two faces.")
      .def_property_readonly(
          "is_oriented", [](const TriangleMesh& mesh) { return mesh::AnalyzeTopology(mesh).is_oriented(); },
          "Neighbouring faces agree on orientation.")
      .def(
          "topology",
          [](const TriangleMesh& mesh) { return Record<TopologyTag>{TopologyDict(mesh::AnalyzeTopology(mesh))}; },
          "The topological checks as a dict (closed, oriented, boundary_edges, degenerate_faces, ..., summary).")
      .def(
          "repaired",
          [](const TriangleMesh& mesh, double weld_tolerance, int max_hole_edges) {
            mesh::RepairOptions options;
            options.weld_tolerance = weld_tolerance;
            options.max_hole_edges = max_hole_edges;
            mesh::RepairReport report;
            TriangleMesh out;
            {
              py::gil_scoped_release release;
              out = mesh::RepairMesh(mesh, options, &report);
            }
            return std::make_pair(out, report.Summary());
          },
          py::arg("weld_tolerance") = mesh::RepairOptions().weld_tolerance,
          py::arg("max_hole_edges") = mesh::RepairOptions().max_hole_edges,
          "(repaired mesh, summary of what was done): weld, remove degenerate and duplicate faces, orient, stitch, "
          "fill holes of at most max_hole_edges edges (CGAL).")
      .def(
          "transformed",
          [](const TriangleMesh& mesh, const Eigen::Matrix4d& pose) {
            return mesh.Transformed(PoseFromMatrix(pose, "pose"));
          },
          py::arg("pose"), "The mesh with every vertex mapped by the 4x4 pose.")
      .def("__repr__", [](const TriangleMesh& mesh) {
        return "<bestpick.Mesh with " + std::to_string(mesh.num_vertices()) + " vertices, " +
               std::to_string(mesh.num_faces()) + " triangles>";
      });

  py::class_<mesh::Wireframe>(m, "Wireframe",
                              "Straight segments A -> B [m] in the part frame (docs/concepts.md, \"The offline "
                              "stage: the grasp set\").")
      .def(py::init([](const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& a,
                       const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& b) {
             if (a.rows() != b.rows())
               throw InputError("Wireframe: a and b must have the same number of rows, got " +
                                std::to_string(a.rows()) + " and " + std::to_string(b.rows()));
             std::vector<mesh::Segment> segments;
             for (Eigen::Index i = 0; i < a.rows(); ++i)
               segments.push_back({a.row(i).transpose(), b.row(i).transpose()});
             return mesh::Wireframe(std::move(segments));
           }),
           py::arg("a"), py::arg("b"), "Segments from the N x 3 arrays of start points a and end points b.")
      .def_static(
          "load", [](const std::filesystem::path& path) { return io::LoadWireframe(path.string()); }, py::arg("path"),
          "Reads a wire-frame JSON file.")
      .def(
          "save",
          [](const mesh::Wireframe& w, const std::filesystem::path& path) { io::SaveWireframe(w, path.string()); },
          py::arg("path"), "Writes the wire-frame JSON file atomically.")
      .def_property_readonly(
          "a",
          [](const mesh::Wireframe& w) {
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> a(w.num_segments(), 3);
            for (int i = 0; i < w.num_segments(); ++i) a.row(i) = w.segments()[i].a.transpose();
            return a;
          },
          "N x 3 start points [m].")
      .def_property_readonly(
          "b",
          [](const mesh::Wireframe& w) {
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> b(w.num_segments(), 3);
            for (int i = 0; i < w.num_segments(); ++i) b.row(i) = w.segments()[i].b.transpose();
            return b;
          },
          "N x 3 end points [m].")
      .def_property_readonly("total_length", &mesh::Wireframe::total_length)
      .def("__len__", &mesh::Wireframe::num_segments)
      .def("__repr__", [](const mesh::Wireframe& w) {
        return "<bestpick.Wireframe with " + std::to_string(w.num_segments()) + " segments>";
      });

  py::enum_<mesh::ConrodStyle>(m, "ConrodStyle", "How the demo con-rod's edges are made.")
      .value("sharp", mesh::ConrodStyle::kSharp, "every edge a sharp 90° edge (the first version)")
      .value("filleted", mesh::ConrodStyle::kFilleted, "rounded edges, blended bosses, draft (data/conrod)");
  py::class_<mesh::ConrodParams>(m, "ConrodParams",
                                 "Dimensions [m] of the parametric demo con-rod; ConrodParams() is the sharp style, "
                                 "ConrodParams.demo() the filleted part that data/conrod ships.")
      .def(py::init<>())
      .def_static("demo", &mesh::ConrodParams::Demo, "The shipped demo part's parameters (filleted style).")
      .def_readwrite("center_distance", &mesh::ConrodParams::center_distance)
      .def_readwrite("big_bore_radius", &mesh::ConrodParams::big_bore_radius)
      .def_readwrite("big_outer_radius", &mesh::ConrodParams::big_outer_radius)
      .def_readwrite("small_bore_radius", &mesh::ConrodParams::small_bore_radius)
      .def_readwrite("small_outer_radius", &mesh::ConrodParams::small_outer_radius)
      .def_readwrite("thickness", &mesh::ConrodParams::thickness)
      .def_readwrite("shank_half_width_big", &mesh::ConrodParams::shank_half_width_big)
      .def_readwrite("shank_half_width_small", &mesh::ConrodParams::shank_half_width_small)
      .def_readwrite("flange_width", &mesh::ConrodParams::flange_width)
      .def_readwrite("web_thickness", &mesh::ConrodParams::web_thickness)
      .def_readwrite("circle_segments", &mesh::ConrodParams::circle_segments)
      .def_readwrite("style", &mesh::ConrodParams::style)
      .def_readwrite("edge_radius", &mesh::ConrodParams::edge_radius)
      .def_readwrite("bore_edge_radius", &mesh::ConrodParams::bore_edge_radius)
      .def_readwrite("blend_radius", &mesh::ConrodParams::blend_radius)
      .def_readwrite("pocket_corner_radius", &mesh::ConrodParams::pocket_corner_radius)
      .def_readwrite("pocket_rim_radius", &mesh::ConrodParams::pocket_rim_radius)
      .def_readwrite("pocket_floor_radius", &mesh::ConrodParams::pocket_floor_radius)
      .def_readwrite("draft_angle", &mesh::ConrodParams::draft_angle)
      .def_readwrite("mesh_step", &mesh::ConrodParams::mesh_step)
      .def_readwrite("fillet_segments", &mesh::ConrodParams::fillet_segments);
  m.def("make_conrod", &mesh::MakeConrod, py::arg("params") = mesh::ConrodParams(),
        "The demo con-rod mesh (closed; coordinates rounded to float32).");
  m.def("conrod_wireframe", &mesh::ConrodWireframe, py::arg("params") = mesh::ConrodParams(),
        "The con-rod's 5-segment wire-frame (the filleted style's runs along the whole rod axis).");

  BindMeshShapes(m);
  BindMeshSkeleton(m);
  BindPartModel(m);
}

}  // namespace bestpick::python
