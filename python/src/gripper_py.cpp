#include <charconv>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/io/gripper_json.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

using gripper::Gripper;

namespace {

// Shortest text that reads back to the same double (like Python's repr of a float).
std::string Repr(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

gripper::Clearance ClearanceFrom(py::object level, py::object margin) {
  if (!margin.is_none()) {
    if (!level.is_none()) throw InputError("clearance: give either level or margin, not both");
    return gripper::Clearance::Margin(margin.cast<double>());
  }
  return gripper::Clearance::Level(level.is_none() ? 1 : level.cast<int>());
}

}  // namespace

void DefineGripper(py::module_& m) {
  py::class_<Gripper>(m, "Gripper",
                      "A parallel two-finger gripper (docs/concepts.md, \"The gripper\"): frame g at the centre of "
                      "Ψ_g, x = pinch, z = approach. Immutable.")
      .def(py::init([](const std::string& name, double opening, double finger_thickness, double finger_width,
                       double finger_length, double tip, const Eigen::Vector3d& palm_size,
                       const std::optional<Eigen::Matrix4d>& flange_from_tcp) {
             gripper::ParallelGripperParams p;
             p.name = name;
             p.opening = opening;
             p.finger_thickness = finger_thickness;
             p.finger_width = finger_width;
             p.finger_length = finger_length;
             p.tip = tip;
             p.palm_size = palm_size;
             if (flange_from_tcp) p.flange_from_tcp = PoseArg(*flange_from_tcp, "flange_from_tcp");
             return Gripper::Parallel(p);
           }),
           py::kw_only(), py::arg("name") = gripper::ParallelGripperParams().name,
           py::arg("opening") = gripper::ParallelGripperParams().opening,
           py::arg("finger_thickness") = gripper::ParallelGripperParams().finger_thickness,
           py::arg("finger_width") = gripper::ParallelGripperParams().finger_width,
           py::arg("finger_length") = gripper::ParallelGripperParams().finger_length,
           py::arg("tip") = gripper::ParallelGripperParams().tip,
           py::arg("palm_size") = gripper::ParallelGripperParams().palm_size, py::arg("flange_from_tcp") = py::none(),
           "A parametric gripper; dimensions in metres; flange_from_tcp (4x4, optional) is the pose of the TCP "
           "(frame g) in the robot's flange frame. Raises InputError on a dimension that is not > 0.")
      .def_static("default", &Gripper::Default, "The default gripper (80 mm opening), sized for the demo con-rod.")
      .def_static(
          "load", [](const std::filesystem::path& path) { return io::LoadGripper(path.string()); }, py::arg("path"),
          "Reads a gripper JSON file (format bestpick.gripper).")
      .def(
          "save", [](const Gripper& g, const std::filesystem::path& path) { io::SaveGripper(g, path.string()); },
          py::arg("path"), "Writes the gripper JSON file atomically.")
      .def("to_json", &io::GripperToJson, "The gripper file's JSON text.")
      .def_property_readonly("name", &Gripper::name)
      .def_property_readonly("opening", &Gripper::opening, "Full opening w [m].")
      .def_property_readonly("finger_thickness", [](const Gripper& g) { return g.params().finger_thickness; })
      .def_property_readonly("finger_width", [](const Gripper& g) { return g.params().finger_width; })
      .def_property_readonly("finger_length", [](const Gripper& g) { return g.params().finger_length; })
      .def_property_readonly("tip", [](const Gripper& g) { return g.params().tip; })
      .def_property_readonly("palm_size", [](const Gripper& g) { return g.params().palm_size; })
      .def_property_readonly(
          "flange_from_tcp",
          [](const Gripper& g) -> py::object {
            return g.params().flange_from_tcp ? py::cast(MatrixOf(*g.params().flange_from_tcp)) : py::none();
          },
          "The TCP's pose in the flange frame (4x4), or None.")
      .def(
          "bodies",
          [](const Gripper& g, py::object level, py::object margin) {
            py::list out;
            for (const auto& box : g.Bodies(ClearanceFrom(level, margin)))
              out.append(py::make_tuple(box.name, box.size, Eigen::Matrix4d(box.X_GB.matrix())));
            return out;
          },
          py::kw_only(), py::arg("clearance") = py::none(), py::arg("margin") = py::none(),
          "The fully opened gripper as [(name, size (3,), pose gHb (4, 4))]: fingers (+x, -x) then the palm, "
          "fingers enlarged by a clearance level (1, 2, 3 of Table 4.6) or an absolute margin [m].")
      .def("__eq__", [](const Gripper& a, const Gripper& b) { return io::GripperToJson(a) == io::GripperToJson(b); })
      .def("__repr__", [](const Gripper& g) {
        const auto& p = g.params();
        return "Gripper(name=" + py::repr(py::str(p.name)).cast<std::string>() + ", opening=" + Repr(p.opening) +
               ", finger_thickness=" + Repr(p.finger_thickness) + ", finger_width=" + Repr(p.finger_width) +
               ", finger_length=" + Repr(p.finger_length) + ", tip=" + Repr(p.tip) + ", palm_size=(" +
               Repr(p.palm_size.x()) + ", " + Repr(p.palm_size.y()) + ", " + Repr(p.palm_size.z()) + "))";
      });
}

}  // namespace bestpick::python
