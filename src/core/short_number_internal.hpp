#pragma once
// A number for messages, shared by the modules that word their own errors.

#include <string>

namespace bestpick::internal {

/// A number for messages, as printf's %g writes it: six significant digits ("0.5", "1e+30").
std::string ShortNumber(double x);

}  // namespace bestpick::internal
