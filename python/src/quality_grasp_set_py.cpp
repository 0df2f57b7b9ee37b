#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/grasp/sampling_grid.hpp"
#include "bestpick/io/grasp_set_json.hpp"
#include "bestpick/mesh/auto_wireframe.hpp"
#include "bestpick/quality/generate.hpp"
#include "bindings.hpp"
#include "record.hpp"

namespace py = pybind11;

namespace bestpick::python {

using quality::GraspSet;

namespace {

struct FunnelTag {};
struct GraspParametersTag {};

template <typename Get>
py::array_t<double> Column(const GraspSet& set, const Get& get) {
  py::array_t<double> out(static_cast<py::ssize_t>(set.grasps.size()));
  auto view = out.mutable_unchecked<1>();
  for (size_t i = 0; i < set.grasps.size(); ++i) view(static_cast<py::ssize_t>(i)) = get(set.grasps[i]);
  return out;
}

py::dict ParametersDict(const quality::GraspParameters& p) {
  py::dict d = GenerationParametersDict(p);  // the recorded ones, from their one description
  d["r_avg"] = p.r_avg;
  d["delta_theta"] = p.delta_theta;
  d["delta_phi"] = p.delta_phi;
  d["n_theta"] = p.n_theta;
  d["n_phi"] = p.n_phi;
  d["center_of_mass"] = p.center_of_mass;
  d["rho"] = p.rho;
  d["s_min"] = p.s_min;
  d["q_max"] = p.q_max;
  d["r_max"] = p.r_max;
  return d;
}

py::dict AnalysisDict(const quality::GraspSetAnalysis& a) {
  py::dict d;
  d["preparation"] = a.preparation;
  d["wireframe"] = a.wireframe;
  if (a.coverage) {
    py::list regions;
    for (const auto& r : a.coverage->uncovered) {
      py::dict region;
      region["area_fraction"] = r.area_fraction;
      region["center"] = r.center_P;
      region["bounds"] = py::make_tuple(Eigen::Vector3d(r.bounds_P.min()), Eigen::Vector3d(r.bounds_P.max()));
      regions.append(region);
    }
    py::dict c;
    c["distance"] = a.coverage->distance;
    c["covered_fraction"] = a.coverage->covered_fraction;
    c["grasps"] = a.coverage->num_grasps;
    c["uncovered"] = regions;
    d["coverage"] = c;
  } else {
    d["coverage"] = py::none();
  }
  py::list poses;
  for (const auto& r : a.resting_poses) {
    py::dict pose;
    pose["probability"] = r.pose.probability;
    pose["down"] = r.pose.down_P;
    pose["height"] = r.pose.height;
    pose["margin"] = r.pose.margin;
    pose["table_from_part"] = Eigen::Matrix4d(r.pose.X_TP.matrix());
    pose["pickable"] = r.pickable.pickable;
    pose["best_Q"] = r.pickable.best_Q;
    pose["best_grasp"] = r.pickable.best_grasp;
    poses.append(pose);
  }
  d["resting_poses"] = poses;
  d["skipped"] = a.skipped;
  return d;
}

}  // namespace

void BindGraspSet(py::module_& m) {
  BindRecord<FunnelTag>(m, "Funnel", "The grasp funnel of Table 4.2: samples, feasible, stable, robust.");
  BindRecord<GraspParametersTag>(
      m, "GraspParameters", "What decided a grasp set: the recorded generation parameters and the derived values.");
  py::class_<GraspSet>(m, "GraspSet",
                       "A ranked set of evaluated grasps of one part with one gripper (best first), with numpy views "
                       "of its poses and qualities.")
      .def_static(
          "load", [](const std::filesystem::path& path) { return io::LoadGraspSet(path.string()); }, py::arg("path"),
          py::call_guard<py::gil_scoped_release>(),
          "Reads a grasp set file (format bestpick.grasps); every field is checked.")
      .def(
          "save", [](const GraspSet& set, const std::filesystem::path& path) { io::SaveGraspSet(set, path.string()); },
          py::arg("path"), py::call_guard<py::gil_scoped_release>(), "Writes the grasp set file atomically.")
      .def("top", &GraspSet::Top, py::arg("eta"), "The best eta grasps.")
      .def("top_fraction", &GraspSet::TopFraction, py::arg("f"), "The best ⌈f · len⌉ grasps, f in [0, 1].")
      .def("__len__", [](const GraspSet& s) { return s.grasps.size(); })
      .def_property_readonly(
          "poses",
          [](const GraspSet& s) {
            py::array_t<double> out({static_cast<py::ssize_t>(s.grasps.size()), py::ssize_t{4}, py::ssize_t{4}});
            auto view = out.mutable_unchecked<3>();
            for (size_t i = 0; i < s.grasps.size(); ++i)
              for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) view(static_cast<py::ssize_t>(i), r, c) = s.grasps[i].X_PG.matrix()(r, c);
            return out;
          },
          "n x 4 x 4 gripper poses in the part frame (pHg).")
      .def_property_readonly(
          "q", [](const GraspSet& s) { return Column(s, [](const auto& g) { return g.q; }); },
          "Epsilon qualities (−1: not force-closed).")
      .def_property_readonly(
          "r", [](const GraspSet& s) { return Column(s, [](const auto& g) { return g.r; }); }, "Robustness values.")
      .def_property_readonly(
          "Q", [](const GraspSet& s) { return Column(s, [](const auto& g) { return g.Q; }); },
          "Overall qualities (−1: not robust).")
      .def_property_readonly(
          "robust",
          [](const GraspSet& s) {
            return Column(s, [](const auto& g) { return g.robust ? 1.0 : 0.0; }).attr("astype")("bool");
          },
          "Whether each grasp is robust (feasible, stable, all 26 stencil neighbours feasible and stable); a given "
          "grasp that is not has Q = −1 and keeps its q and r.")
      .def_property_readonly(
          "feasible",
          [](const GraspSet& s) {
            return Column(s, [](const auto& g) { return g.feasible ? 1.0 : 0.0; }).attr("astype")("bool");
          })
      .def_property_readonly(
          "grid",
          [](const GraspSet& s) {
            py::array_t<int> out({static_cast<py::ssize_t>(s.grasps.size()), py::ssize_t{4}});
            auto view = out.mutable_unchecked<2>();
            for (size_t i = 0; i < s.grasps.size(); ++i) {
              const auto& g = s.grasps[i].grid;
              const int v[4] = {g ? g->segment : -1, g ? g->m : -1, g ? g->k : -1, g ? g->j : -1};
              for (int c = 0; c < 4; ++c) view(static_cast<py::ssize_t>(i), c) = v[c];
            }
            return out;
          },
          "n x 4 grid indices (segment, m, k, j); −1 for a grasp given by its pose.")
      .def_property_readonly("names",
                             [](const GraspSet& s) {
                               std::vector<std::string> names;
                               for (const auto& g : s.grasps) names.push_back(g.name);
                               return names;
                             })
      .def(
          "contacts",
          [](const GraspSet& s, int i) {
            if (i < 0 || i >= static_cast<int>(s.grasps.size()))
              throw InputError("grasp index " + std::to_string(i) + " out of range [0, " +
                               std::to_string(s.grasps.size()) + ")");
            return std::make_pair(s.grasps[i].points, s.grasps[i].normals);
          },
          py::arg("index"), "(points, outward normals) of grasp index, n x 3 each, part frame.")
      .def_property_readonly("funnel",
                             [](const GraspSet& s) {
                               py::dict d;
                               d["samples"] = s.funnel.samples;
                               d["feasible"] = s.funnel.feasible;
                               d["stable"] = s.funnel.stable;
                               d["robust"] = s.funnel.robust;
                               return Record<FunnelTag>{d};
                             })
      .def_property_readonly("parameters",
                             [](const GraspSet& s) { return Record<GraspParametersTag>{ParametersDict(s.parameters)}; })
      .def_property_readonly(
          "analysis", [](const GraspSet& s) { return AnalysisDict(s.analysis); },
          "What generation recorded: 'preparation' (repairs of the part mesh), 'wireframe' (how the automatic "
          "wire-frame was made), 'coverage' (distance, covered_fraction, uncovered regions) and 'resting_poses' "
          "(probability, down, pickable grasps from above and the best Q in each).")
      .def_readonly("part_hash", &GraspSet::part_hash)
      .def_readonly("gripper_hash", &GraspSet::gripper_hash)
      .def_readwrite("part_name", &GraspSet::part_name)
      .def_readwrite("part_path", &GraspSet::part_path, "Where the part was loaded from (recorded by the CLI).")
      .def_readwrite("part_unit", &GraspSet::part_unit)
      .def("__repr__", [](const GraspSet& s) {
        return "<bestpick.GraspSet with " + std::to_string(s.grasps.size()) + " grasps of " +
               (s.part_name.empty() ? std::string("a part") : s.part_name) + ">";
      });

  m.def(
      "generate_grasps",
      [](const py::object& part, const mesh::Wireframe* wireframe, const gripper::Gripper& gripper,
         const py::object& options, const py::kwargs& keywords) {
        const quality::GenerateOptions o = GenerateOptionsArg(options, keywords);
        const mesh::PartModel model = *PartArg(part);
        py::gil_scoped_release release;
        return wireframe ? quality::GenerateGrasps(model, *wireframe, gripper, o)
                         : quality::GenerateGrasps(model, gripper, o);
      },
      py::arg("part"), py::arg("wireframe") = nullptr, py::arg("gripper"), py::arg("options") = py::none(),
      "The ranked robust grasp set of a part (a Mesh or a PartModel) along a wire-frame (docs/concepts.md, \"The "
      "offline stage: the grasp set\"); without one "
      "(wireframe=None) the wire-frame is chosen from the part's shape (wireframe_method). The parameters are "
      "those of GenerateOptions, given as options= and/or as keywords (step=0.006, mu=0.3, edges=8, "
      "contact_model='pad', ...; GenerateOptions.parameters() lists them). A mesh that is not a solid is repaired or "
      "wrapped first (GraspSet.analysis['preparation'] says how).");

  m.def(
      "evaluate_grasps",
      [](const py::object& part, const gripper::Gripper& gripper, const std::vector<Eigen::Matrix4d>& poses,
         std::vector<std::string> names, const GraspSet* reference, const py::object& options,
         const py::kwargs& keywords) {
        if (!names.empty() && names.size() != poses.size())
          throw InputError("names: expected one per pose (" + std::to_string(poses.size()) + "), got " +
                           std::to_string(names.size()));
        std::vector<quality::GraspPose> given;
        for (size_t i = 0; i < poses.size(); ++i)
          given.push_back({names.empty() ? "grasp " + std::to_string(i) : names[i],
                           PoseFromMatrix(poses[i], "poses[" + std::to_string(i) + "]")});
        const quality::GenerateOptions o = GenerateOptionsArg(options, keywords);
        const mesh::PartModel model = *PartArg(part);
        py::gil_scoped_release release;
        if (reference) return quality::EvaluateGrasps(model, gripper, given, *reference);
        return quality::EvaluateGrasps(model, gripper, given, o);
      },
      py::arg("part"), py::arg("gripper"), py::arg("poses"), py::arg("names") = std::vector<std::string>{},
      py::arg("reference") = nullptr, py::arg("options") = py::none(),
      "Evaluates given grasp poses (4x4, part frame) with the generator's code. With a reference set (same part and "
      "gripper) its parameters and normalisation are used, so Q compares with it; without one the parameters are "
      "those of generate_grasps (options= and/or keywords; angle_step 0 = automatic, as generation chooses it) and "
      "Q is normalised over the given grasps. A grasp that is not robust has Q = −1. A pose that is one of the "
      "reference's grasps up to rounding (1e-9 in every matrix entry) is that grasp: its pose, contacts, q, r and Q "
      "as generated.");

  m.def("content_hash", py::overload_cast<const mesh::TriangleMesh&>(&quality::ContentHash), py::arg("mesh"),
        "The content hash a grasp set records for its part.");
  m.def("content_hash", py::overload_cast<const gripper::Gripper&>(&quality::ContentHash), py::arg("gripper"),
        "The content hash a grasp set records for its gripper.");
}

}  // namespace bestpick::python
