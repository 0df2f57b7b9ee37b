#include <cstdint>
#include <cstring>
#include <string>

#include <pybind11/numpy.h>

#include "bestpick/core/error.hpp"
#include "bestpick/perception/fill.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

namespace {

std::string Shape(const py::array& a) {
  std::string s;
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? " x " : "") + std::to_string(a.shape(k));
  return s.empty() ? "()" : s;
}

perception::FillMethod FillMethodArg(const std::string& method) {
  if (method == "fast") return perception::FillMethod::kFast;
  if (method == "paper") return perception::FillMethod::kPaper;
  throw InputError("fill_invalid: method must be 'fast' or 'paper', got '" + method + "'");
}

}  // namespace

void BindFill(py::module_& m) {
  m.def(
      "fill_invalid",
      [](const py::array& disparity, const py::array& invalid_mask, double b_init, double dx, double thres_stop,
         const std::string& method) {
        perception::FillOptions options;
        options.method = FillMethodArg(method);
        options.dx = dx;
        options.thres_stop = thres_stop;
        if (disparity.ndim() != 2) {
          throw InputError("fill_invalid: disparity: expected a 2-D array, got shape " + Shape(disparity));
        }
        if (invalid_mask.ndim() != 2) {
          throw InputError("fill_invalid: invalid_mask: expected a 2-D array, got shape " + Shape(invalid_mask));
        }
        const char kind = invalid_mask.dtype().kind();
        if (!(kind == 'b' || (kind == 'u' && invalid_mask.itemsize() == 1))) {
          throw InputError("fill_invalid: invalid_mask: expected a bool or uint8 array, got dtype " +
                           std::string(py::str(invalid_mask.dtype())));
        }
        const auto d = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(disparity);
        if (!d) throw InputError("fill_invalid: disparity: expected a numeric array");
        const auto mask = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(invalid_mask);
        const auto rows = static_cast<Eigen::Index>(d.shape(0)), cols = static_cast<Eigen::Index>(d.shape(1));
        const perception::ImageF map = Eigen::Map<const perception::ImageF>(d.data(), rows, cols);
        const perception::Mask invalid = Eigen::Map<const perception::Mask>(mask.data(), mask.shape(0), mask.shape(1));
        perception::FillResult result;
        {
          py::gil_scoped_release release;
          result = perception::FillInvalid(map, invalid, b_init, options);
        }
        py::array_t<float> out({rows, cols});
        std::memcpy(out.mutable_data(), result.filled.data(), sizeof(float) * result.filled.size());
        return out;
      },
      py::arg("disparity"), py::arg("invalid_mask"), py::arg("b_init"), py::arg("dx") = perception::FillOptions().dx,
      py::arg("thres_stop") = perception::FillOptions().thres_stop, py::arg("method") = "fast",
      "Fills the invalid pixels of an h x w disparity map by the paper's Iterative Averaging (docs/sensors.md, "
      "\"The pile model\", step 4): the border is set to b_init, valid pixels are kept, invalid_mask (bool or "
      "uint8, nonzero = invalid, same shape) marks the holes, which become the harmonic interpolation of their rim. "
      "method 'fast' (default) solves the "
      "fixed point to 1e-4 of the data's range (multigrid-preconditioned CG); 'paper' runs the literal damped Jacobi "
      "sweep ``D' = D + dx (avg4 - D)`` until ``max |avg4 - D| <= thres_stop``, which on large holes stops far from "
      "the "
      "fixed point. Returns a float32 h x w array. Raises InputError on an empty map, mismatched shapes, a "
      "non-finite b_init or valid pixel, dx outside (0, 1), thres_stop <= 0.");
}

}  // namespace bestpick::python
