#pragma once
// Results as classes of their own (Picks, Funnel, GraspParameters, Topology, Rendering): the fields are attributes
// (picks.Q), and the dict-style access of the dicts these used to be still works (picks["Q"], keys(), items(),
// "Q" in picks, dict(picks)), for the scripts written against them.

#include <string>

#include <pybind11/pybind11.h>

namespace bestpick::python {

template <typename Tag>
struct Record {
  pybind11::dict fields;
};

namespace internal {

// A field's value in a repr: arrays by shape, nested containers by size, numbers and strings as they are.
inline std::string ShortRepr(const pybind11::handle& value) {
  namespace py = pybind11;
  if (py::hasattr(value, "shape") && py::hasattr(value, "dtype")) {
    std::string shape;
    for (const py::handle& n : py::tuple(value.attr("shape")))
      shape += (shape.empty() ? "" : " x ") + py::str(n).cast<std::string>();
    return "array(" + (shape.empty() ? std::string("scalar") : shape) + ")";
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::dict>(value))
    return std::string(py::isinstance<py::list>(value) ? "list" : "dict") + "(" + std::to_string(py::len(value)) + ")";
  return py::repr(value).cast<std::string>();
}

}  // namespace internal

template <typename Tag>
void BindRecord(pybind11::module_& m, const char* name, const char* doc) {
  namespace py = pybind11;
  using R = Record<Tag>;
  const std::string type_name = name;
  py::class_<R>(m, name, doc)
      .def("__getattr__",
           [type_name](const R& r, const std::string& key) -> py::object {
             if (!r.fields.contains(key)) throw py::attribute_error(type_name + " has no field '" + key + "'");
             return r.fields[key.c_str()];
           })
      .def("__getitem__",
           [](const R& r, const std::string& key) -> py::object {
             if (!r.fields.contains(key)) throw py::key_error(key);
             return r.fields[key.c_str()];
           })
      .def("__contains__", [](const R& r, const std::string& key) { return r.fields.contains(key); })
      .def("__iter__", [](const R& r) { return py::iter(r.fields); })
      .def("__len__", [](const R& r) { return py::len(r.fields); })
      .def("keys", [](const R& r) { return r.fields.attr("keys")(); })
      .def("values", [](const R& r) { return r.fields.attr("values")(); })
      .def("items", [](const R& r) { return r.fields.attr("items")(); })
      .def(
          "get",
          [](const R& r, const std::string& key, const py::object& fallback) {
            return r.fields.contains(key) ? py::object(r.fields[key.c_str()]) : fallback;
          },
          py::arg("key"), py::arg("default") = py::none())
      .def(
          "to_dict", [](const R& r) { return py::dict(r.fields); }, "The fields as a dict (a copy).")
      .def("__dir__",
           [](const R& r) {
             py::list names;
             for (const auto& item : r.fields) names.append(item.first);
             return names;
           })
      .def("__repr__", [type_name](const R& r) {
        std::string text = type_name + "(";
        bool first = true;
        for (const auto& item : r.fields) {
          text +=
              (first ? "" : ", ") + py::str(item.first).cast<std::string>() + "=" + internal::ShortRepr(item.second);
          first = false;
        }
        return text + ")";
      });
}

}  // namespace bestpick::python
