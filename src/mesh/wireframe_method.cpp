// The names of the wire-frame methods (declared in auto_wireframe.hpp), apart from the CGAL-heavy methods
// themselves: the grasp-set reader and the parameter table need only the names.
#include <string>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/auto_wireframe.hpp"

namespace bestpick::mesh {

const char* WireframeMethodName(WireframeMethod method) {
  switch (method) {
    case WireframeMethod::kAuto: return "auto";
    case WireframeMethod::kCurve: return "curve";
    case WireframeMethod::kPlate: return "plate";
    case WireframeMethod::kRing: return "ring";
  }
  return "?";
}

WireframeMethod ParseWireframeMethod(const std::string& name) {
  for (const WireframeMethod m :
       {WireframeMethod::kAuto, WireframeMethod::kCurve, WireframeMethod::kPlate, WireframeMethod::kRing})
    if (name == WireframeMethodName(m)) return m;
  throw InputError("wire-frame method: expected auto, curve, plate or ring, got '" + name + "'");
}

}  // namespace bestpick::mesh
