// Bindings of the pile module's burial measure.
#include <optional>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/pile/burial.hpp"
#include "bindings.hpp"
#include "record.hpp"

namespace py = pybind11;

namespace bestpick::python {

namespace {
struct BurialTag {};
}  // namespace

void BindBurial(py::module_& m) {
  BindRecord<BurialTag>(m, "Burial",
                        "What measure_burial() found, one entry per pose: arrays burial, unmeasured (shares, NaN where "
                        "they cannot be judged), silhouette, measured, covered (grid pixels).");
  m.def(
      "measure_burial",
      [](const pile::PileModel& pile, const py::object& camera_from_parts, const py::object& part, double tolerance) {
        pile::BurialOptions options;
        options.tolerance = tolerance;
        options.Validate();
        const std::vector<Eigen::Isometry3d> poses =
            camera_from_parts.is_none() ? pile.camera_from_parts() : PosesArg(camera_from_parts, "camera_from_parts");
        const std::optional<mesh::PartModel> given = PartArg(part);
        const mesh::PartModel* model = given ? &*given : pile.part();
        if (model == nullptr && !poses.empty())
          throw InputError("measure_burial: part: the pile model has no part (no instances): give part=");
        std::vector<pile::Burial> found;
        {
          py::gil_scoped_release release;
          for (const Eigen::Isometry3d& pose : poses) found.push_back(pile::MeasureBurial(pile, *model, pose, options));
        }
        const py::ssize_t n = static_cast<py::ssize_t>(found.size());
        py::array_t<double> burial(n), unmeasured(n);
        py::array_t<int> silhouette(n), measured(n), covered(n);
        for (py::ssize_t i = 0; i < n; ++i) {
          burial.mutable_at(i) = found[i].burial();
          unmeasured.mutable_at(i) = found[i].unmeasured();
          silhouette.mutable_at(i) = found[i].silhouette;
          measured.mutable_at(i) = found[i].measured;
          covered.mutable_at(i) = found[i].covered;
        }
        py::dict out;
        out["burial"] = burial;
        out["unmeasured"] = unmeasured;
        out["silhouette"] = silhouette;
        out["measured"] = measured;
        out["covered"] = covered;
        return Record<BurialTag>{out};
      },
      py::arg("pile_model"), py::arg("camera_from_parts") = py::none(), py::arg("part") = py::none(),
      py::arg("tolerance") = pile::BurialOptions().tolerance,
      "The burial of part (a Mesh or PartModel; None: the pile model's) at each pose of camera_from_parts (a 4x4 "
      "pose or N x 4 x 4; None: the model's instances): the part is ray-cast through every pixel of the model's "
      "grid, and a pixel of its silhouette is covered when the measured depth there lies more than tolerance [m] "
      "nearer the camera than the "
      "part. burial = covered / measured pixels (pixels without a measurement are left out; unmeasured = their "
      "share of the silhouette). Raises bestpick.Error for a model without a surface (from_parts).");
}

}  // namespace bestpick::python
