#include <cstring>
#include <limits>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/core/units.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

namespace {
// A Python callable kept by a C++ handler. It is released with the GIL held, or leaked when the interpreter is
// already gone (a handler destroyed by the C++ static destructors at exit must not touch Python).
std::shared_ptr<py::object> HoldPython(py::object callable) {
  return std::shared_ptr<py::object>(new py::object(std::move(callable)), [](py::object* o) {
#if PY_VERSION_HEX >= 0x030D0000
    if (!Py_IsInitialized() || Py_IsFinalizing()) return;
#else
    if (!Py_IsInitialized() || _Py_IsFinalizing()) return;
#endif
    py::gil_scoped_acquire gil;
    delete o;
  });
}

// A message may quote bytes of a broken file: invalid UTF-8 is replaced, so the error is still raised as such and
// not as a UnicodeDecodeError without the file's name.
void SetErrorText(PyObject* type, const char* message) {
  PyObject* text = PyUnicode_DecodeUTF8(message, static_cast<Py_ssize_t>(std::strlen(message)), "replace");
  if (text == nullptr) {
    PyErr_Clear();
    PyErr_SetString(type, "(a message that is not text)");
    return;
  }
  PyErr_SetObject(type, text);
  Py_DECREF(text);
}

}  // namespace

Eigen::Isometry3d PoseArg(const Eigen::Matrix4d& matrix, const std::string& what) {
  return PoseFromMatrix(matrix, what);
}

Eigen::Matrix4d MatrixOf(const Eigen::Isometry3d& pose) { return pose.matrix(); }

std::vector<Eigen::Matrix4d> Matrices(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Matrix4d> out;
  for (const auto& pose : poses) out.push_back(pose.matrix());
  return out;
}

std::vector<Eigen::Isometry3d> PosesArg(const py::object& poses, const std::string& what, bool one_pose) {
  std::vector<Eigen::Isometry3d> out;
  if (poses.is_none()) return out;
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses);
  const std::string expected = one_pose ? "a 4x4 pose or an N x 4 x 4 array of poses" : "an N x 4 x 4 array of poses";
  if (!array) throw InputError(what + ": expected " + expected);
  if (array.ndim() == 1 && array.size() == 0) return out;  // an empty list: no pose
  if (!((array.ndim() == 3 && array.shape(1) == 4 && array.shape(2) == 4) ||
        (one_pose && array.ndim() == 2 && array.shape(0) == 4 && array.shape(1) == 4))) {
    std::string shape;
    for (py::ssize_t k = 0; k < array.ndim(); ++k) shape += (k ? " x " : "") + std::to_string(array.shape(k));
    throw InputError(what + ": expected " + expected + ", got shape " + shape);
  }
  const py::ssize_t n = array.ndim() == 3 ? array.shape(0) : 1;
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(array.data() + 16 * i);
    out.push_back(PoseFromMatrix(m, what + "[" + std::to_string(i) + "]"));
  }
  return out;
}

int IntArgument(const py::handle& value, const std::string& name, int lo, int hi) {
  const std::string expected =
      name + ": expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got ";
  if (!PyLong_Check(value.ptr()) || PyBool_Check(value.ptr()))
    throw InputError(expected + py::str(py::type::of(value).attr("__name__")).cast<std::string>());
  int overflow = 0;
  const long long n = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0 || n < lo || n > hi) throw InputError(expected + py::str(value).cast<std::string>());
  return static_cast<int>(n);
}

void DefineCore(py::module_& m) {
  // bestpick.Error (a RuntimeError) and bestpick.InputError (both a bestpick.Error and a ValueError).
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<InputError> input_error(m, "InputError", py::make_tuple(error, py::handle(PyExc_ValueError)));
  error.attr("__module__") = "bestpick";
  input_error.attr("__module__") = "bestpick";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      SetErrorText(input_error.ptr(), e.what());
    } catch (const Error& e) {
      SetErrorText(error.ptr(), e.what());
    }
  });

  py::enum_<LogLevel>(m, "LogLevel")
      .value("DEBUG", LogLevel::kDebug)
      .value("INFO", LogLevel::kInfo)
      .value("WARNING", LogLevel::kWarning)
      .value("ERROR", LogLevel::kError);

  m.def(
      "set_log_handler",
      [](py::object handler) {
        if (handler.is_none()) {
          SetLogHandler(nullptr);
          return;
        }
        // Held in a shared_ptr so the Python object is released with the GIL held.
        auto callable = HoldPython(handler);
        SetLogHandler([callable](LogLevel level, const std::string& message) {
          py::gil_scoped_acquire gil;
          try {
            (*callable)(level, message);
          } catch (py::error_already_set& e) {
            e.discard_as_unraisable("bestpick log handler");
          }
        });
      },
      py::arg("handler"),
      "Sends the core's log messages to handler(level: LogLevel, message: str); None restores the default "
      "(warnings to stderr).");
  m.def("set_log_threshold", &SetLogThreshold, py::arg("level"), "Drops messages below level (default WARNING).");

  m.def(
      "set_progress_handler",
      [](py::object handler) {
        if (handler.is_none()) {
          SetProgressHandler(nullptr);
          return;
        }
        auto callable = HoldPython(handler);
        SetProgressHandler([callable](const std::string& stage, std::int64_t done, std::int64_t total) {
          py::gil_scoped_acquire gil;
          (*callable)(stage, done, total);  // a Python error propagates and the core drops the handler
        });
      },
      py::arg("handler"),
      "Calls handler(stage: str, done: int, total: int) as long steps advance (from the calling thread only); "
      "None turns reports off.");

  m.def(
      "set_num_threads",
      [](const py::object& n) { SetNumThreads(IntArgument(n, "n", std::numeric_limits<int>::min(), kMaxThreads)); },
      py::arg("n"), "Threads of the parallel loops (n <= 0: the default). Results do not depend on it.");
  m.def("get_num_threads", &GetNumThreads, "Threads the parallel loops use now.");

  m.def("unit_scale", &UnitScale, py::arg("unit"), "Metres per unit: 'm', 'cm', 'mm' or 'inch'.");

  m.def(
      "pose_from_matrix", [](const Eigen::Matrix4d& matrix) { return PoseFromMatrix(matrix, "matrix").matrix(); },
      py::arg("matrix"), "Checks a 4x4 pose (orthonormal rotation, last row 0 0 0 1) and returns it as float64.");
  m.def(
      "pose_from_json", [](const std::string& text) { return PoseFromJson(text, "pose").matrix(); }, py::arg("text"),
      "Parses '{\"position\": [x, y, z], \"quaternion\": [x, y, z, w]}' into a 4x4 float64 array.");
  m.def(
      "pose_to_json", [](const Eigen::Matrix4d& matrix) { return PoseToJson(PoseFromMatrix(matrix, "matrix")); },
      py::arg("matrix"), "The JSON text of a 4x4 pose (position and quaternion x, y, z, w).");
}

}  // namespace bestpick::python
