#pragma once
/// \file
/// Length units of input files (STL carries none; DESIGN §3).

#include <string>

namespace bestpick {

/// Metres per unit: "m" → 1, "cm" → 0.01, "mm" → 0.001, "inch" (or "in") → 0.0254.
/// \throws InputError naming the unit and the accepted ones
double UnitScale(const std::string& unit);

}  // namespace bestpick
