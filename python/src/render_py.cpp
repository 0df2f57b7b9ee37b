#include "bindings.hpp"

namespace bestpick::python {

void DefineRender(pybind11::module_& /*m*/) {}

}  // namespace bestpick::python
