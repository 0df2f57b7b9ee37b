#include <algorithm>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/synth/render.hpp"
#include "bindings.hpp"
#include "record.hpp"

namespace py = pybind11;

namespace bestpick::python {

using perception::StereoCamera;
using synth::DepthSensorOptions;
using synth::RenderScene;
using synth::StereoRenderOptions;

namespace {

struct RenderingTag {};

// Options of a mode from `options=` (an options object) or from keyword fields over the defaults.
template <typename Options>
Options OptionsArg(const py::kwargs& kwargs, const std::vector<std::string>& fields, const std::string& mode) {
  if (kwargs.contains("options")) {
    if (kwargs.size() != 1) throw InputError("render: give either options= or option keywords, not both");
    try {
      return kwargs["options"].cast<Options>();
    } catch (const py::cast_error&) {
      throw InputError("render: options for mode '" + mode + "' must be a " +
                       std::string(py::str(py::type::of<Options>().attr("__name__"))));
    }
  }
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    if (std::find(fields.begin(), fields.end(), key) == fields.end()) {
      std::string names;
      for (const auto& f : fields) names += (names.empty() ? "" : ", ") + f;
      throw InputError("render: unknown option '" + key + "' for mode '" + mode + "' (expected " +
                       (names.empty() ? std::string("none") : names) + ")");
    }
  }
  return py::type::of<Options>()(**kwargs).template cast<Options>();
}

const std::vector<std::string> kStereoFields = {"supersampling", "speckle_size",    "pattern_seed", "noise_seed",
                                                "albedo",        "projector_power", "ambient",      "noise_sigma"};
const std::vector<std::string> kSensorFields = {"max_incidence",      "edge_jump", "edge_dilation",
                                                "projector_baseline", "sigma_1m",  "noise_seed"};

}  // namespace

void DefineSynth(py::module_& m) {
  BindRecord<RenderingTag>(m, "Rendering", "What render() made: left, right, depth, instance (by mode), numpy arrays.");
  m.attr("NOTHING_ID") = synth::kNothingId;
  m.attr("BIN_ID") = synth::kBinId;

  py::class_<RenderScene>(m, "RenderScene",
                          "Meshes (one BVH each) and instances of them at world poses, each with an id: a part index "
                          ">= 0, or BIN_ID (-2) for the bin. Instance maps use NOTHING_ID (-1) where nothing is hit.")
      .def(py::init<>())
      .def("add_mesh", &RenderScene::AddMesh, py::arg("mesh"), py::call_guard<py::gil_scoped_release>(),
           "Adds a Mesh (builds its BVH); returns its index for add_instance.")
      .def(
          "add_instance",
          [](RenderScene& s, int mesh, const Eigen::Matrix4d& world_from_mesh, int id) {
            s.AddInstance(mesh, PoseFromMatrix(world_from_mesh, "world_from_mesh"), id);
          },
          py::arg("mesh"), py::arg("world_from_mesh"), py::arg("id"),
          "Places mesh `mesh` at the 4x4 pose world_from_mesh with id (>= 0 a part, -2 the bin).")
      .def_static(
          "from_parts",
          [](const mesh::TriangleMesh& part, const py::object& world_from_parts, const pile::Bin* bin) {
            const std::vector<Eigen::Isometry3d> poses =
                PosesArg(world_from_parts, "world_from_parts", /*one_pose=*/false);
            py::gil_scoped_release release;
            return RenderScene::FromParts(part, poses, bin);
          },
          py::arg("part"), py::arg("world_from_parts"), py::arg("bin") = py::none(),
          "Part i at world_from_parts[i] (N x 4 x 4, or a list of 4x4) gets id i; the bin, if given, id -2.")
      .def_property_readonly("num_meshes", &RenderScene::num_meshes)
      .def_property_readonly("num_instances", &RenderScene::num_instances)
      .def(
          "raycast",
          [](const RenderScene& s, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
             double t_max) -> py::object {
            if (!(origin.allFinite() && direction.allFinite() && direction.norm() > 0)) {
              throw InputError("raycast: expected a finite origin and a finite nonzero direction");
            }
            synth::SceneHit hit;
            if (!s.Raycast(origin, direction, t_max, hit)) return py::none();
            py::dict d;
            d["t"] = hit.t;
            d["point"] = hit.point;
            d["normal"] = hit.normal;
            d["id"] = hit.id;
            d["instance"] = hit.instance;
            d["triangle"] = hit.triangle;
            return std::move(d);
          },
          py::arg("origin"), py::arg("direction"), py::arg("t_max") = std::numeric_limits<double>::infinity(),
          "The closest hit of origin + t * direction (world frame, 0 <= t < t_max) as a dict (t, point, normal, id, "
          "instance, triangle), or None.")
      .def("__repr__", [](const RenderScene& s) {
        return "<bestpick.RenderScene " + std::to_string(s.num_meshes()) + " meshes, " +
               std::to_string(s.num_instances()) + " instances>";
      });

  py::class_<StereoRenderOptions>(m, "StereoRenderOptions",
                                  "Options of render(mode='stereo'): the active-stereo model (speckle projector "
                                  "between the cameras, Lambertian shading, projector shadows, sensor noise).")
      .def(py::init([](int supersampling, double speckle_size, std::uint64_t pattern_seed, std::uint64_t noise_seed,
                       double albedo, double projector_power, double ambient, double noise_sigma) {
             StereoRenderOptions o{supersampling, speckle_size,    pattern_seed, noise_seed,
                                   albedo,        projector_power, ambient,      noise_sigma};
             o.Validate();
             return o;
           }),
           py::arg("supersampling") = StereoRenderOptions().supersampling,
           py::arg("speckle_size") = StereoRenderOptions().speckle_size,
           py::arg("pattern_seed") = StereoRenderOptions().pattern_seed,
           py::arg("noise_seed") = StereoRenderOptions().noise_seed, py::arg("albedo") = StereoRenderOptions().albedo,
           py::arg("projector_power") = StereoRenderOptions().projector_power,
           py::arg("ambient") = StereoRenderOptions().ambient,
           py::arg("noise_sigma") = StereoRenderOptions().noise_sigma)
      .def_readwrite("supersampling", &StereoRenderOptions::supersampling)
      .def_readwrite("speckle_size", &StereoRenderOptions::speckle_size)
      .def_readwrite("pattern_seed", &StereoRenderOptions::pattern_seed)
      .def_readwrite("noise_seed", &StereoRenderOptions::noise_seed)
      .def_readwrite("albedo", &StereoRenderOptions::albedo)
      .def_readwrite("projector_power", &StereoRenderOptions::projector_power)
      .def_readwrite("ambient", &StereoRenderOptions::ambient)
      .def_readwrite("noise_sigma", &StereoRenderOptions::noise_sigma)
      .def("__repr__", [](const StereoRenderOptions& o) {
        std::ostringstream s;
        s.precision(17);
        s << "StereoRenderOptions(supersampling=" << o.supersampling << ", speckle_size=" << o.speckle_size
          << ", pattern_seed=" << o.pattern_seed << ", noise_seed=" << o.noise_seed << ", albedo=" << o.albedo
          << ", projector_power=" << o.projector_power << ", ambient=" << o.ambient << ", noise_sigma=" << o.noise_sigma
          << ")";
        return s.str();
      });

  py::class_<DepthSensorOptions>(m, "DepthSensorOptions",
                                 "Options of render(mode='depth_sensor'): a structured-light / ToF depth camera with "
                                 "dropouts at grazing angles, depth edges and projector shadows, and noise "
                                 "sigma_1m * z^2.")
      .def(py::init([](double max_incidence, double edge_jump, int edge_dilation, double projector_baseline,
                       double sigma_1m, std::uint64_t noise_seed) {
             DepthSensorOptions o{max_incidence, edge_jump, edge_dilation, projector_baseline, sigma_1m, noise_seed};
             o.Validate();
             return o;
           }),
           py::arg("max_incidence") = DepthSensorOptions().max_incidence,
           py::arg("edge_jump") = DepthSensorOptions().edge_jump,
           py::arg("edge_dilation") = DepthSensorOptions().edge_dilation,
           py::arg("projector_baseline") = DepthSensorOptions().projector_baseline,
           py::arg("sigma_1m") = DepthSensorOptions().sigma_1m, py::arg("noise_seed") = DepthSensorOptions().noise_seed)
      .def_readwrite("max_incidence", &DepthSensorOptions::max_incidence)
      .def_readwrite("edge_jump", &DepthSensorOptions::edge_jump)
      .def_readwrite("edge_dilation", &DepthSensorOptions::edge_dilation)
      .def_readwrite("projector_baseline", &DepthSensorOptions::projector_baseline)
      .def_readwrite("sigma_1m", &DepthSensorOptions::sigma_1m)
      .def_readwrite("noise_seed", &DepthSensorOptions::noise_seed)
      .def("__repr__", [](const DepthSensorOptions& o) {
        std::ostringstream s;
        s.precision(17);
        s << "DepthSensorOptions(max_incidence=" << o.max_incidence << ", edge_jump=" << o.edge_jump
          << ", edge_dilation=" << o.edge_dilation << ", projector_baseline=" << o.projector_baseline
          << ", sigma_1m=" << o.sigma_1m << ", noise_seed=" << o.noise_seed << ")";
        return s.str();
      });

  m.def(
      "render",
      [](const RenderScene& s, const StereoCamera& camera, const std::string& mode, const py::kwargs& kwargs) {
        py::dict out;
        if (mode == "stereo") {
          const auto options = OptionsArg<StereoRenderOptions>(kwargs, kStereoFields, mode);
          synth::StereoView view;
          {
            py::gil_scoped_release release;
            view = synth::RenderStereo(s, camera, options);
          }
          out["left"] = std::move(view.left);
          out["right"] = std::move(view.right);
          out["depth"] = std::move(view.depth);
          out["instance"] = std::move(view.instance);
        } else if (mode == "depth") {
          if (!kwargs.empty()) throw InputError("render: mode 'depth' (the ground truth) takes no options");
          synth::DepthView view;
          {
            py::gil_scoped_release release;
            camera.Validate("render: camera");
            view = synth::RenderDepth(s, camera.intrinsics, camera.world_from_left);
          }
          out["depth"] = std::move(view.depth);
          out["instance"] = std::move(view.instance);
        } else if (mode == "depth_sensor") {
          const auto options = OptionsArg<DepthSensorOptions>(kwargs, kSensorFields, mode);
          perception::ImageF depth;
          {
            py::gil_scoped_release release;
            camera.Validate("render: camera");
            depth = synth::RenderDepthSensor(s, camera.intrinsics, camera.world_from_left, options);
          }
          out["depth"] = std::move(depth);
        } else {
          throw InputError("render: mode must be 'stereo', 'depth' or 'depth_sensor', got '" + mode + "'");
        }
        return Record<RenderingTag>{out};
      },
      py::arg("scene"), py::arg("camera"), py::arg("mode") = "stereo",
      "Renders `scene` seen by the StereoCamera `camera` (depth modes use its left camera) and returns a dict of "
      "numpy arrays: mode 'stereo' -> left, right (uint8 H x W), depth (float32 metres, 0 = nothing), instance "
      "(int32 ids, -1 nothing, -2 bin); 'depth' -> depth, instance (ground truth); 'depth_sensor' -> depth with "
      "dropouts and noise. Options: options=StereoRenderOptions(...) / DepthSensorOptions(...), or their fields as "
      "keywords (render(scene, camera, supersampling=2, noise_seed=7)). Raises InputError on bad input or when "
      "the camera sees nothing.");

  m.def(
      "visible_fractions",
      [](const RenderScene& s, const StereoCamera& camera, const std::vector<int>& ids) {
        camera.Validate("visible_fractions: camera");
        return synth::VisibleFractions(s, camera.intrinsics, camera.world_from_left, ids);
      },
      py::arg("scene"), py::arg("camera"), py::arg("ids"), py::call_guard<py::gil_scoped_release>(),
      "For each id: its pixels in the left camera's full render over the pixels it covers rendered alone (0 when "
      "none), a list of floats in [0, 1]. Raises InputError when the camera sees nothing.");
}

}  // namespace bestpick::python
