#pragma once
/// \file
/// Length units of input files (STL carries none; docs/file-formats.md, "Meshes").

#include <string>

namespace bestpick {

/// Metres per unit: "m" → 1, "cm" → 0.01, "mm" → 0.001, "inch" (or "in") → 0.0254.
/// \throws InputError naming the unit and the accepted ones
double UnitScale(const std::string& unit);

/// A length [m] for messages: "12 mm", "2.5 mm", "0.35 mm", and in metres from 10 m up ("10 m", "1e+30 m").
std::string FormatLength(double metres);

}  // namespace bestpick
