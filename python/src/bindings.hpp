#pragma once
// One Define<Module>() per binding file, called from module.cpp. The bindings are thin: convert, call, return.

#include <string>

#include <pybind11/pybind11.h>

namespace bestpick::python {

/// A Python int in [lo, hi] as a C++ int. pybind11's own `int` conversion answers 2**31 with a TypeError
/// ("incompatible function arguments"); this says which argument and what was expected.
/// \throws InputError "<name>: expected an integer from lo to hi, got ..."
int IntArgument(const pybind11::handle& value, const std::string& name, int lo, int hi);

void DefineCore(pybind11::module_& m);
void DefineMesh(pybind11::module_& m);
void DefineGripper(pybind11::module_& m);
void DefineGrasp(pybind11::module_& m);
void DefineQuality(pybind11::module_& m);
void DefineSkeleton(pybind11::module_& m);  // the curve skeleton and the automatic wire-frame
void DefineShapes(pybind11::module_& m);    // extrusions, revolutions, example parts, solid preparation, resting poses
void DefineScene(pybind11::module_& m);   // cameras, bin, images, disparity, scene files
void DefineRender(pybind11::module_& m);  // ray-cast rendering of synthetic bins
void DefineFill(pybind11::module_& m);    // hole fill of disparity maps
void DefinePicks(pybind11::module_& m);   // the clear-pick sweep

}  // namespace bestpick::python
