// Bindings of the io module's BOP readers: the ground truth, the visible fractions, the results CSV, and the scene
// of one view of a BOP dataset.
#include <limits>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bestpick/io/bop_dataset.hpp"
#include "bestpick/io/bop_poses.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

void BindBop(py::module_& m) {
  m.attr("BOP_MIN_VISIBLE") = io::kDefaultMinVisible;
  m.def(
      "load_bop_ground_truth",
      [](const std::string& path) {
        py::dict images;
        for (const auto& [id, poses] : io::LoadBopGroundTruth(path)) {
          py::list instances;
          for (const io::BopPose& pose : poses)
            instances.append(py::dict(py::arg("obj_id") = pose.obj_id,
                                      py::arg("camera_from_model") = MatrixOf(pose.camera_from_model)));
          images[py::int_(id)] = instances;
        }
        return images;
      },
      py::arg("path"),
      "A BOP scene_gt.json: {image id: [{'obj_id', 'camera_from_model' (4x4, metres)}, ...]}, instances in the "
      "file's order (the index is BOP's gt_id).");
  m.def("load_bop_visible_fractions", &io::LoadBopVisibleFractions, py::arg("path"),
        "A BOP scene_gt_info.json: {image id: [visib_fract of each instance, in scene_gt's order]}.");
  m.def(
      "load_bop_results",
      [](const std::string& path) {
        py::list rows;
        for (const io::BopEstimate& e : io::LoadBopResults(path))
          rows.append(py::dict(py::arg("scene_id") = e.scene_id, py::arg("im_id") = e.im_id,
                               py::arg("obj_id") = e.pose.obj_id, py::arg("score") = e.score,
                               py::arg("camera_from_model") = MatrixOf(e.pose.camera_from_model),
                               py::arg("time") = e.time, py::arg("line") = e.line));
        return rows;
      },
      py::arg("path"),
      "A BOP results CSV (scene_id,im_id,obj_id,score,R,t,time): a dict per estimate with 'camera_from_model' "
      "(4x4, metres) and its 'line' in the file.");
  m.def(
      "scene_from_bop",
      [](const std::string& dataset, int scene, int view, int obj_id, const std::string& part,
         const std::string& sensor, const std::string& unit, const std::optional<std::string>& estimates,
         const std::optional<double>& min_score, double min_visible, int top) {
        io::BopSceneRequest request;
        request.dataset = dataset;
        request.scene = scene;
        request.view = view;
        request.obj_id = obj_id;
        request.part_path = part;
        request.sensor = sensor;
        request.part_unit = unit;
        request.estimates_path = estimates.value_or("");
        request.min_score = min_score.value_or(-std::numeric_limits<double>::infinity());
        request.min_visible = min_visible;
        request.top = top;
        return io::SceneFromBop(request);
      },
      py::arg("dataset"), py::arg("scene"), py::arg("view"), py::arg("obj_id"), py::arg("part"), py::arg("sensor") = "",
      py::arg("unit") = "mm", py::arg("estimates") = py::none(), py::arg("min_score") = py::none(),
      py::arg("min_visible") = io::kDefaultMinVisible, py::arg("top") = 0,
      "The Scene of one view of a BOP dataset (the split folder `dataset`, e.g. ipd/test): camera, depth map and "
      "colour image by BOP's layout (sensor: the suffix of a multi-sensor dataset, 'photoneo' for "
      "scene_camera_photoneo.json, depth_photoneo/), and as candidates the estimates of obj_id in a results CSV "
      "with score >= min_score, best first, or without `estimates` the ground truth's instances with visib_fract "
      ">= min_visible, most visible first; the best `top` (0 = all). Poses in metres, every path absolute; the "
      "part is in `unit` (BOP models: mm).");
}

}  // namespace bestpick::python
