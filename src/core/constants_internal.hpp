#pragma once
// Mathematical constants the library's sources share (C++17 has no std::numbers).

namespace bestpick {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace bestpick
