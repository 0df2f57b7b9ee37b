// quality::GenerateOptions as bestpick.GenerateOptions, made from the one parameter description
// (quality::GenerateParameters()): its attributes, their defaults (a default-constructed C++ struct), their checks and
// the keywords of generate_grasps and evaluate_grasps.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/quality/generate_options.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using quality::GenerateOptions;
using quality::GenerateParameter;
using quality::ParameterKind;

namespace {

const char* KindName(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::kLength: return "length";
    case ParameterKind::kAngle: return "angle";
    case ParameterKind::kNumber: return "number";
    case ParameterKind::kInteger: return "integer";
    case ParameterKind::kChoice: return "choice";
  }
  return "?";
}

py::object ToPython(const GenerateParameter& p, const quality::ParameterValue& value) {
  if (p.kind == ParameterKind::kChoice) return py::str(std::get<std::string>(value));
  if (p.kind == ParameterKind::kInteger) return py::int_(static_cast<int>(std::get<double>(value)));
  return py::float_(std::get<double>(value));
}

// A Python value for parameter p: a str for a choice, an int (not a bool) for an integer, a real number otherwise.
quality::ParameterValue FromPython(const GenerateParameter& p, const py::handle& value) {
  const std::string got = py::str(py::type::of(value).attr("__name__")).cast<std::string>();
  if (p.kind == ParameterKind::kChoice) {
    if (!py::isinstance<py::str>(value)) throw InputError(p.keyword + ": expected " + p.Expected() + ", got a " + got);
    return value.cast<std::string>();
  }
  const bool integer = PyLong_Check(value.ptr()) && !PyBool_Check(value.ptr());
  if (p.kind == ParameterKind::kInteger && !integer)
    throw InputError(p.keyword + ": expected " + p.Expected() + ", got a " + got);
  if (!integer && !PyFloat_Check(value.ptr()))
    throw InputError(p.keyword + ": expected " + p.Expected() + ", got a " + got);
  return value.cast<double>();
}

}  // namespace

GenerateOptions GenerateOptionsArg(const py::object& options, const py::kwargs& keywords) {
  GenerateOptions o = options.is_none() ? GenerateOptions{} : options.cast<GenerateOptions>();
  for (const auto& [key, value] : keywords) {
    const GenerateParameter& p = quality::FindGenerateParameter(key.cast<std::string>());
    p.Set(o, FromPython(p, value));
  }
  return o;
}

py::dict GenerationParametersDict(const quality::GenerationParameters& recorded) {
  GenerateOptions o;
  static_cast<quality::GenerationParameters&>(o) = recorded;
  py::dict d;
  for (const GenerateParameter& p : quality::GenerateParameters())
    if (p.recorded) d[p.name.c_str()] = ToPython(p, p.Get(o));
  return d;
}

void BindGenerateOptions(py::module_& m) {
  py::class_<GenerateOptions> options(
      m, "GenerateOptions",
      "The grasp-generation parameters (GenerateOptions.parameters() describes each: range, meaning of 0, "
      "choices). GenerateOptions(step=0.006, mu=0.3) overrides the defaults; generate_grasps and evaluate_grasps "
      "take one as options= and the same names as keywords.");
  options.def(py::init([](const py::kwargs& keywords) { return GenerateOptionsArg(py::none(), keywords); }));
  for (const GenerateParameter& p : quality::GenerateParameters()) {
    const GenerateParameter* parameter = &p;  // the table is static
    options.def_property(
        p.name.c_str(), [parameter](const GenerateOptions& o) { return ToPython(*parameter, parameter->Get(o)); },
        [parameter](GenerateOptions& o, const py::object& value) { parameter->Set(o, FromPython(*parameter, value)); },
        (p.help + " (" + p.Expected() + ")").c_str());
  }
  options
      .def_static(
          "parameters",
          []() {
            const GenerateOptions defaults;
            py::list out;
            for (const GenerateParameter& p : quality::GenerateParameters()) {
              py::dict d;
              d["name"] = p.name;
              d["keyword"] = p.keyword;
              d["kind"] = KindName(p.kind);
              d["low"] = p.low;
              d["high"] = p.high;
              d["zero_means"] = p.zero_means;
              d["choices"] = p.choices;
              d["help"] = p.help;
              d["expected"] = p.Expected();
              d["recorded"] = p.recorded;
              d["default"] = ToPython(p, p.Get(defaults));
              out.append(d);
            }
            return out;
          },
          "Every parameter as a dict: name, keyword (of generate_grasps and the CLI), kind (length, angle, "
          "number, integer, choice), low, high, zero_means, choices, help, expected, recorded (kept in the grasp "
          "file) and default.")
      .def("to_dict",
           [](const GenerateOptions& o) {
             py::dict d;
             for (const GenerateParameter& p : quality::GenerateParameters()) d[p.name.c_str()] = ToPython(p, p.Get(o));
             return d;
           })
      .def("__eq__",
           [](const GenerateOptions& a, const GenerateOptions& b) {
             for (const GenerateParameter& p : quality::GenerateParameters())
               if (p.Get(a) != p.Get(b)) return false;
             return true;
           })
      .def("__repr__", [](const GenerateOptions& o) {
        std::string text = "GenerateOptions(";
        for (const GenerateParameter& p : quality::GenerateParameters())
          text += (text.back() == '(' ? "" : ", ") + p.name + "=" + py::repr(ToPython(p, p.Get(o))).cast<std::string>();
        return text + ")";
      });
}

}  // namespace bestpick::python
