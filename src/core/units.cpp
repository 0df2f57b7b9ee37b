#include "bestpick/core/units.hpp"

#include <cmath>
#include <cstdio>

#include "bestpick/core/error.hpp"
#include "core/short_number_internal.hpp"

namespace bestpick {

double UnitScale(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "inch" || unit == "in") return 0.0254;
  throw InputError("unit: expected one of m, cm, mm, inch; got '" + unit + "'");
}

std::string FormatLength(double metres) {
  const double mm = metres * 1e3;
  char text[40];
  if (!(std::abs(metres) < 10)) {
    std::snprintf(text, sizeof text, "%.4g m", metres);
  } else {
    std::snprintf(text, sizeof text, std::abs(mm) >= 10 ? "%.0f mm" : std::abs(mm) >= 1 ? "%.1f mm" : "%.2g mm", mm);
  }
  return text;
}

namespace internal {

std::string ShortNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

}  // namespace internal

}  // namespace bestpick
