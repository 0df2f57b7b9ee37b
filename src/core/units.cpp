#include "bestpick/core/units.hpp"

#include "bestpick/core/error.hpp"

namespace bestpick {

double UnitScale(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "inch" || unit == "in") return 0.0254;
  throw InputError("unit: expected one of m, cm, mm, inch; got '" + unit + "'");
}

}  // namespace bestpick
