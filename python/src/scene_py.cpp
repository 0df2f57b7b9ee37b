#include <algorithm>
#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/io/image_io.hpp"
#include "bestpick/io/pile_from_scene.hpp"
#include "bestpick/core/error.hpp"
#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/io/bop_camera.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/stereo_calibration.hpp"
#include "bestpick/pile/bin.hpp"
#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/disparity.hpp"
#include "bestpick/perception/image.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bestpick/io/scene_description.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using pile::Bin;
using mesh::PartModel;
using pile::PileModel;
using pile::PileOptions;
using perception::PinholeCamera;
using io::SceneCandidate;
using io::SceneDescription;
using perception::SgbmParameters;
using perception::StereoCamera;

namespace {

Eigen::Isometry3d PoseArg(const Eigen::Matrix4d& matrix, const char* what) { return PoseFromMatrix(matrix, what); }

Eigen::Matrix4d Matrix(const Eigen::Isometry3d& pose) { return pose.matrix(); }

std::vector<Eigen::Matrix4d> Matrices(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Matrix4d> out;
  for (const auto& pose : poses) out.push_back(pose.matrix());
  return out;
}

std::vector<Eigen::Isometry3d> PoseList(const py::object& poses, const char* what) {
  std::vector<Eigen::Isometry3d> out;
  if (poses.is_none()) return out;
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses);
  if (!array || !((array.ndim() == 3 && array.shape(1) == 4 && array.shape(2) == 4) ||
                  (array.ndim() == 2 && array.shape(0) == 4 && array.shape(1) == 4))) {
    throw InputError(std::string(what) + ": expected a 4x4 pose or an N x 4 x 4 array of poses");
  }
  const py::ssize_t n = array.ndim() == 3 ? array.shape(0) : 1;
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(array.data() + 16 * i);
    out.push_back(PoseFromMatrix(m, std::string(what) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace

// A bestpick.Mesh or a bestpick.PartModel (or None).
std::optional<PartModel> PartArg(const py::object& part) {
  if (part.is_none()) return std::nullopt;
  if (py::isinstance<PartModel>(part)) return part.cast<PartModel>();
  if (py::isinstance<mesh::TriangleMesh>(part)) return PartModel(part.cast<mesh::TriangleMesh>());
  throw InputError("part: expected a bestpick.Mesh or a bestpick.PartModel");
}

py::list StageList(const pile::StageTimes& times) {
  py::list out;
  for (const auto& [stage, seconds] : times) out.append(py::make_tuple(stage, seconds));
  return out;
}


void DefineScene(py::module_& m) {
  m.attr("MAX_CANDIDATES") = io::kMaxCandidates;
  py::class_<PinholeCamera>(m, "PinholeCamera",
                            "An ideal pinhole camera (OpenCV frame: x right, y down, z forward; pixel centres at "
                            "integer coordinates).")
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy) {
             PinholeCamera c{width, height, fx, fy, cx, cy};
             c.Validate();
             return c;
           }),
           py::arg("width") = 640, py::arg("height") = 480, py::arg("fx") = 811.0, py::arg("fy") = 811.0,
           py::arg("cx") = 319.5, py::arg("cy") = 239.5)
      .def_static("from_K", &PinholeCamera::FromK, py::arg("K"), py::arg("width"), py::arg("height"),
                  py::arg("what") = "camera")
      .def_readwrite("width", &PinholeCamera::width)
      .def_readwrite("height", &PinholeCamera::height)
      .def_readwrite("fx", &PinholeCamera::fx)
      .def_readwrite("fy", &PinholeCamera::fy)
      .def_readwrite("cx", &PinholeCamera::cx)
      .def_readwrite("cy", &PinholeCamera::cy)
      .def_property_readonly("K", &PinholeCamera::K)
      .def("project", &PinholeCamera::Project, py::arg("point"), "Pixel (u, v) of a camera-frame point.")
      .def("__repr__", [](const PinholeCamera& c) {
        return "<bestpick.PinholeCamera " + std::to_string(c.width) + "x" + std::to_string(c.height) +
               " fx=" + std::to_string(c.fx) + ">";
      });

  py::class_<StereoCamera>(m, "StereoCamera",
                           "A rectified stereo pair: the right camera `baseline` metres along the left one's +x. "
                           "`world_from_left` is the left camera's pose.")
      .def(py::init([](const PinholeCamera& intrinsics, double baseline, const Eigen::Matrix4d& world_from_left) {
             StereoCamera c;
             c.intrinsics = intrinsics;
             c.baseline = baseline;
             c.world_from_left = PoseArg(world_from_left, "world_from_left");
             c.Validate();
             return c;
           }),
           py::arg("intrinsics") = PinholeCamera(), py::arg("baseline") = 0.12,
           py::arg("world_from_left") = Eigen::Matrix4d::Identity())
      .def_static("looking_down", &StereoCamera::LookingDown, py::arg("world_point"), py::arg("height") = 1.0,
                  "The default stereo head (Bumblebee2-like) centred `height` metres above `world_point`, looking "
                  "straight down.")
      .def_static("from_Q", &StereoCamera::FromReprojectionQ, py::arg("Q"), py::arg("width"), py::arg("height"),
                  py::arg("what") = "Q", "The rectified pair of OpenCV's 4x4 reprojection matrix Q.")
      .def_readwrite("intrinsics", &StereoCamera::intrinsics)
      .def_readwrite("baseline", &StereoCamera::baseline)
      .def_property(
          "world_from_left", [](const StereoCamera& c) { return Eigen::Matrix4d(c.world_from_left.matrix()); },
          [](StereoCamera& c, const Eigen::Matrix4d& pose) { c.world_from_left = PoseArg(pose, "world_from_left"); })
      .def_property_readonly("world_from_right",
                             [](const StereoCamera& c) { return Eigen::Matrix4d(c.world_from_right().matrix()); })
      .def_property_readonly("world_from_middle",
                             [](const StereoCamera& c) { return Eigen::Matrix4d(c.world_from_middle().matrix()); })
      .def_property_readonly("Q", &StereoCamera::ReprojectionQ, "OpenCV's 4x4 reprojection matrix.");

  py::class_<Bin>(m, "Bin",
                  "A bin: floor slab and four walls. Bin frame: origin at the centre of the inner floor, z up.")
      .def(py::init([](double inner_x, double inner_y, double wall_height, double wall_thickness,
                       double floor_thickness, const Eigen::Matrix4d& world_from_bin) {
             Bin b{inner_x, inner_y, wall_height, wall_thickness, floor_thickness,
                   PoseArg(world_from_bin, "world_from_bin")};
             b.Validate();
             return b;
           }),
           py::arg("inner_x") = 0.40, py::arg("inner_y") = 0.30, py::arg("wall_height") = 0.12,
           py::arg("wall_thickness") = 0.01, py::arg("floor_thickness") = 0.01,
           py::arg("world_from_bin") = Eigen::Matrix4d::Identity())
      .def_readwrite("inner_x", &Bin::inner_x)
      .def_readwrite("inner_y", &Bin::inner_y)
      .def_readwrite("wall_height", &Bin::wall_height)
      .def_readwrite("wall_thickness", &Bin::wall_thickness)
      .def_readwrite("floor_thickness", &Bin::floor_thickness)
      .def_property(
          "world_from_bin", [](const Bin& b) { return Eigen::Matrix4d(b.world_from_bin.matrix()); },
          [](Bin& b, const Eigen::Matrix4d& pose) { b.world_from_bin = PoseArg(pose, "world_from_bin"); })
      .def("validate", &Bin::Validate, py::arg("what") = "bin")
      .def("mesh", &Bin::Mesh, "The five boxes as one closed mesh, bin frame.")
      .def(
          "box",
          [](const Bin& b, int i) {
            if (i < 0 || i >= Bin::kNumBoxes) throw InputError("Bin.box: index must be 0..4");
            Eigen::Vector3d center, half;
            b.Box(i, center, half);
            return py::make_tuple(center, half);
          },
          py::arg("index"), "(centre, half_size) of box i, bin frame: 0 floor, 1..4 walls -x, +x, -y, +y.")
      .def("inner_contains", &Bin::InnerContains, py::arg("point"), py::arg("tolerance") = 0.0)
      .def("__repr__", [](const Bin& b) {
        return "<bestpick.Bin inner " + std::to_string(b.inner_x) + " x " + std::to_string(b.inner_y) + " x " +
               std::to_string(b.wall_height) + " m>";
      });

  py::class_<SgbmParameters> sgbm(m, "SgbmParameters",
                                   "OpenCV StereoSGBM parameters (p1 = p2 = 0: OpenCV's suggested 8 and 32 x "
                                   "block_size^2); SgbmParameters(block_size=7) overrides the defaults.");
  sgbm.def(py::init([](const py::kwargs& keywords) {
    SgbmParameters p;  // the C++ defaults
    for (const auto& [key, value] : keywords) {
      const std::string name = key.cast<std::string>();
      if (name == "mode") {
        p.mode = value.cast<std::string>();
        continue;
      }
      const auto& fields = perception::SgbmFields();
      const auto field = std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return name == f.name; });
      if (field == fields.end()) throw InputError("'" + name + "': no such StereoSGBM parameter");
      p.*(field->member) = IntArgument(value, name, field->low, field->high);
    }
    p.Validate();
    return p;
  }));
  for (const perception::SgbmField& field : perception::SgbmFields()) {
    const auto member = field.member;
    sgbm.def_property(
        field.name, [member](const SgbmParameters& p) { return p.*member; },
        [member](SgbmParameters& p, int value) { p.*member = value; }, field.help);
  }
  sgbm.def_readwrite("mode", &SgbmParameters::mode, "'sgbm' (5 directions), 'hh' (8, full) or '3way'")
      .def("__repr__", [](const SgbmParameters& p) {
        std::string text = "SgbmParameters(";
        for (const perception::SgbmField& field : perception::SgbmFields())
          text += std::string(field.name) + "=" + std::to_string(p.*field.member) + ", ";
        return text + "mode='" + p.mode + "')";
      });

  m.def("compute_disparity", &perception::ComputeDisparity, py::arg("left"), py::arg("right"),
        py::arg("parameters") = SgbmParameters(), py::call_guard<py::gil_scoped_release>(),
        "Disparity in pixels of a rectified pair (uint8 arrays) by StereoSGBM; invalid pixels hold "
        "min_disparity - 1.");

  py::class_<SceneCandidate>(m, "SceneCandidate", "A part the vision system localised.")
      .def(py::init([](int id, const Eigen::Matrix4d& camera_from_part, int part_index, double visible_fraction) {
             return SceneCandidate{id, PoseArg(camera_from_part, "camera_from_part"), part_index, visible_fraction};
           }),
           py::arg("id"), py::arg("camera_from_part"), py::arg("part_index") = -1,
           py::arg("visible_fraction") = std::numeric_limits<double>::quiet_NaN())
      .def_readwrite("id", &SceneCandidate::id)
      .def_property(
          "camera_from_part", [](const SceneCandidate& c) { return Matrix(c.camera_from_part); },
          [](SceneCandidate& c, const Eigen::Matrix4d& pose) {
            c.camera_from_part = PoseArg(pose, "camera_from_part");
          })
      .def_readwrite("part_index", &SceneCandidate::part_index)
      .def_readwrite("visible_fraction", &SceneCandidate::visible_fraction);

  py::class_<SceneDescription>(m, "Scene",
                               "One cycle's input, the scene file (format bestpick.scene v1): camera, images, "
                               "candidate poses, bin, and for synthetic scenes the ground truth.")
      .def(py::init<>())
      .def_static("load", &io::LoadScene, py::arg("path"))
      .def_static("from_json", &io::SceneFromJson, py::arg("text"), py::arg("where") = "scene")
      .def("save", &io::SaveScene, py::arg("path"), "Writes the scene file atomically.")
      .def("to_json", &io::SceneToJson)
      .def("resolve", &SceneDescription::Resolve, py::arg("path"),
           "A path of the file resolved against the scene file's folder.")
      .def_readwrite("directory", &SceneDescription::directory)
      .def_readwrite("part_path", &SceneDescription::part_path)
      .def_readwrite("part_unit", &SceneDescription::part_unit)
      .def_readwrite("camera", &SceneDescription::camera)
      .def_readwrite("left_path", &SceneDescription::left_path)
      .def_readwrite("right_path", &SceneDescription::right_path)
      .def_readwrite("calibration_path", &SceneDescription::calibration_path)
      .def_readwrite("depth_path", &SceneDescription::depth_path)
      .def_readwrite("depth_metres_per_count", &SceneDescription::depth_metres_per_count)
      .def_readwrite("stereo", &SceneDescription::stereo)
      .def_readwrite("bin", &SceneDescription::bin)
      .def_readwrite("candidates", &SceneDescription::candidates)
      .def_property(
          "world_from_parts", [](const SceneDescription& s) { return Matrices(s.world_from_parts); },
          [](SceneDescription& s, const std::vector<Eigen::Matrix4d>& poses) {
            s.world_from_parts.clear();
            for (const auto& pose : poses) s.world_from_parts.push_back(PoseArg(pose, "world_from_parts"));
          })
      .def_readwrite("generator_json", &SceneDescription::generator_json)
      .def(
          "true_camera_from_part", [](const SceneDescription& s, int i) { return Matrix(s.TrueCameraFromPart(i)); },
          py::arg("candidate"));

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
      .def_property_readonly("preparation", [](const PartModel& p) { return p.prepared().actions; },
                             "What was done to make the solid (empty when nothing).")
      .def_property_readonly("center_of_mass", &PartModel::center_of_mass)
      .def_property_readonly("rho", &PartModel::rho, "The largest distance of the surface from the centre of mass.")
      .def("__repr__", [](const PartModel& p) {
        return "PartModel(" + std::to_string(p.mesh().num_faces()) + " triangles, " +
               (p.is_closed() ? std::string("closed") : p.prepared().Summary()) + ", " + p.content_hash() + ")";
      })
      .def(
          "collides",
          [](const PartModel& part, const Eigen::Vector3d& size, const Eigen::Matrix4d& part_from_box) {
            return part.BoxCollides(size, PoseArg(part_from_box, "part_from_box"));
          },
          py::arg("box_size"), py::arg("part_from_box"));

  py::class_<PileOptions>(m, "PileOptions",
                          "Parameters of the pile model's stages (Procedure 2); the README lists the defaults.")
      .def(py::init([](int downsample, double b_init_depth, const std::string& fill_method, int smoothing_iterations,
                       double smoothing_jump, int speckle_size, double speckle_range, int median_radius,
                       double mad_k, double mad_floor, bool use_bin) {
             PileOptions o;
             o.downsample = downsample;
             o.b_init_depth = b_init_depth;
             if (fill_method == "fast") {
               o.fill.method = perception::FillMethod::kFast;
             } else if (fill_method == "paper") {
               o.fill.method = perception::FillMethod::kPaper;
             } else {
               throw InputError("fill_method: expected 'fast' or 'paper', got '" + fill_method + "'");
             }
             o.smoothing.iterations = smoothing_iterations;
             o.smoothing.jump = smoothing_jump;
             o.outliers.speckle_size = speckle_size;
             o.outliers.speckle_range = speckle_range;
             o.outliers.median_radius = median_radius;
             o.outliers.mad_k = mad_k;
             o.outliers.mad_floor = mad_floor;
             o.use_bin = use_bin;
             o.Validate();
             return o;
           }),
           py::arg("downsample") = PileOptions().downsample, py::arg("b_init_depth") = 0.0,
           py::arg("fill_method") = "fast", py::arg("smoothing_iterations") = PileOptions().smoothing.iterations,
           py::arg("smoothing_jump") = PileOptions().smoothing.jump,
           py::arg("speckle_size") = PileOptions().outliers.speckle_size,
           py::arg("speckle_range") = PileOptions().outliers.speckle_range,
           py::arg("median_radius") = PileOptions().outliers.median_radius,
           py::arg("mad_k") = PileOptions().outliers.mad_k, py::arg("mad_floor") = PileOptions().outliers.mad_floor,
           py::arg("use_bin") = true)
      .def_readwrite("downsample", &PileOptions::downsample)
      .def_readwrite("b_init_depth", &PileOptions::b_init_depth)
      .def_readwrite("use_bin", &PileOptions::use_bin);

  py::class_<PileModel>(m, "PileModel",
                        "The pile model of one cycle, camera frame: the surface (a height field seen from the "
                        "camera), part instances at the candidates' poses, the bin. Everything behind the surface "
                        "counts as occupied (DESIGN §5).")
      .def_static(
          "from_scene",
          [](const std::string& path, const PileOptions& options, const py::object& part) {
            const SceneDescription scene = io::LoadScene(path);
            const std::optional<PartModel> model = PartArg(part);
            py::gil_scoped_release release;
            return io::PileModelFromScene(scene, options, model ? &*model : nullptr);
          },
          py::arg("scene"), py::arg("options") = PileOptions(), py::arg("part") = py::none(),
          "From a scene file: its stereo pair through SGBM, else its depth PNG; candidates become part "
          "instances (part: a Mesh or PartModel, default the scene's part file).")
      .def_static(
          "from_depth",
          [](const perception::ImageF& depth, const Eigen::Matrix3d& K, const py::object& candidates,
             const py::object& part, const std::optional<Bin>& bin, const Eigen::Matrix4d& world_from_camera,
             const PileOptions& options) {
            if (depth.size() == 0) throw InputError("PileModel.from_depth: the depth map is empty");
            StereoCamera camera;
            camera.intrinsics = PinholeCamera::FromK(K, static_cast<int>(depth.cols()),
                                                     static_cast<int>(depth.rows()), "K");
            camera.world_from_left = PoseArg(world_from_camera, "world_from_camera");
            const auto poses = PoseList(candidates, "candidates");
            const std::optional<PartModel> model = PartArg(part);
            py::gil_scoped_release release;
            return PileModel::FromDepth(depth, camera, poses, model ? &*model : nullptr, bin, options);
          },
          py::arg("depth"), py::arg("K"), py::arg("candidates") = py::none(), py::arg("part") = py::none(),
          py::arg("bin") = py::none(), py::arg("world_from_camera") = Eigen::Matrix4d::Identity(),
          py::arg("options") = PileOptions(),
          "From a depth map [m, 0 or NaN = none] and its 3x3 intrinsics; candidates: camera_from_part poses "
          "(N x 4 x 4); the bin's pose is in the world frame of world_from_camera.")
      .def_static(
          "from_disparity",
          [](const perception::ImageF& disparity, const StereoCamera& camera, double min_disparity,
             const py::object& candidates, const py::object& part, const std::optional<Bin>& bin,
             const PileOptions& options) {
            const auto poses = PoseList(candidates, "candidates");
            const std::optional<PartModel> model = PartArg(part);
            py::gil_scoped_release release;
            return PileModel::FromDisparity(disparity, camera, min_disparity, poses, model ? &*model : nullptr, bin,
                                            options);
          },
          py::arg("disparity"), py::arg("camera"), py::arg("min_disparity"), py::arg("candidates") = py::none(),
          py::arg("part") = py::none(), py::arg("bin") = py::none(), py::arg("options") = PileOptions())
      .def_static(
          "from_parts",
          [](const py::object& part, const py::object& poses, const std::optional<Bin>& bin) {
            const std::optional<PartModel> model = PartArg(part);
            if (!model) {
              throw InputError("PileModel.from_parts: part: expected a bestpick.Mesh or a bestpick.PartModel");
            }
            const auto list = PoseList(poses, "poses");
            py::gil_scoped_release release;
            return PileModel::FromParts(*model, list, bin);
          },
          py::arg("part"), py::arg("poses"), py::arg("bin") = py::none(),
          "A pile of known parts without a surface (Section 4.2.1: simulated piles, exact meshes, known poses, no "
          "camera): an instance of part (a Mesh or PartModel) at every pose (N x 4 x 4, e.g. world_from_parts: ALL "
          "the parts, not only the candidates) and the bin's five boxes, floor included. The poses' frame plays the "
          "camera's role (the bin goes at its world_from_bin in it); nothing lies behind anything. Plan on a subset "
          "with plan_picks(..., candidates=[...]).")
      .def("mesh", &PileModel::Mesh, "Surface, part instances and bin as one mesh, camera frame (for a viewer).")
      .def("surface_mesh", [](const PileModel& p) { return p.surface().Mesh(); })
      .def_property_readonly("surface_depth", [](const PileModel& p) { return p.surface().depth(); },
                             "The surface's depth grid [m] (down-sampled).")
      .def_property_readonly("surface_camera", [](const PileModel& p) { return p.surface().camera(); })
      .def_property_readonly("num_instances", &PileModel::num_instances)
      .def_property_readonly("has_surface", &PileModel::has_surface,
                             "False for a model made by from_parts (surface_* then raise bestpick.Error).")
      .def_property_readonly("camera_from_parts",
                             [](const PileModel& p) {
                               const auto& poses = p.camera_from_parts();
                               py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{4},
                                                        py::ssize_t{4}});
                               for (size_t i = 0; i < poses.size(); ++i) {
                                 for (int a = 0; a < 4; ++a) {
                                   for (int b = 0; b < 4; ++b) out.mutable_at(i, a, b) = poses[i].matrix()(a, b);
                                 }
                               }
                               return out;
                             },
                             "The instances' poses (N x 4 x 4) in the model's frame.")
      .def_property_readonly("has_bin", &PileModel::has_bin)
      .def_property_readonly("filled_fraction", &PileModel::filled_fraction)
      .def_property_readonly("stage_times", [](const PileModel& p) { return StageList(p.stage_times()); },
                             "[(stage, seconds)] in order.")
      .def(
          "collides",
          [](const PileModel& pile, const Eigen::Vector3d& box_size, const py::object& poses) -> py::object {
            const auto list = PoseList(poses, "poses");
            std::vector<std::uint8_t> hits;
            {
              py::gil_scoped_release release;
              hits = pile.CollidesMany(box_size, list);
            }
            const auto array = py::array_t<double>::ensure(poses);
            if (array && array.ndim() == 2) return py::bool_(hits.front() != 0);
            py::array_t<bool> out(static_cast<py::ssize_t>(hits.size()));
            for (size_t i = 0; i < hits.size(); ++i) out.mutable_at(i) = hits[i] != 0;
            return out;
          },
          py::arg("box_size"), py::arg("poses"),
          "Whether a box of full sizes box_size [m] collides with the pile at each camera_from_box pose: one 4x4 "
          "pose gives a bool, N x 4 x 4 poses a bool array.");

  m.def(
      "load_bop_camera",
      [](const std::string& path, const std::string& image_id) {
        const io::BopCamera camera = io::LoadBopCamera(path, image_id);
        return py::make_tuple(camera.intrinsics.K(), camera.depth_metres_per_count);
      },
      py::arg("path"), py::arg("image_id") = "",
      "(K, metres per depth count) of a BOP camera file (scene_camera.json entry or camera.json).");

  m.def("save_stereo_calibration", &io::SaveStereoCalibration, py::arg("camera"), py::arg("path"),
        "Writes calib.yml (OpenCV FileStorage: K1, D1, K2, D2, R, T, Q) of a rectified pair, atomically.");
  m.def("load_stereo_calibration", &io::LoadStereoCalibration, py::arg("path"),
        "The intrinsics and baseline of a rectified pair from an OpenCV FileStorage file.");
  m.def("depth_to_counts", &io::DepthToCounts, py::arg("depth"), py::arg("metres_per_count"));
  m.def("counts_to_depth", &io::CountsToDepth, py::arg("counts"), py::arg("metres_per_count"));

  m.def("read_gray_image", &io::ReadGrayImage, py::arg("path"), "An 8-bit grey image as a uint8 array.");
  m.def("read_depth_png", &io::ReadDepthPng, py::arg("path"), "A 16-bit depth PNG as stored (uint16 counts).");
  m.def(
      "write_png", [](const perception::ImageU8& image, const std::string& path) { io::WritePng(image, path); },
      py::arg("image"), py::arg("path"));
  m.def(
      "write_png", [](const perception::ImageU16& image, const std::string& path) { io::WritePng(image, path); },
      py::arg("image"), py::arg("path"), "Writes a uint8 or uint16 array as a PNG, atomically.");
}

}  // namespace bestpick::python
