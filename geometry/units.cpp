#include "geometry/units.h"

#include "core/error.h"

namespace condor {

std::string canonical_unit(std::string_view unit) {
  if (unit == "um" || unit == "µm" || unit == "micron" || unit == "micrometre" ||
      unit == "micrometer")
    return "um";
  if (unit == "mm" || unit == "millimetre" || unit == "millimeter") return "mm";
  if (unit == "cm") return "cm";
  if (unit == "m" || unit == "metre" || unit == "meter") return "m";
  if (unit == "inch" || unit == "in") return "inch";
  throw InvalidInput("unknown length unit '" + std::string(unit) +
                     "' (expected one of: um, mm, cm, m, inch)");
}

double micrometres_per_unit(std::string_view unit) {
  const std::string u = canonical_unit(unit);
  if (u == "um") return 1.0;
  if (u == "mm") return 1.0e3;
  if (u == "cm") return 1.0e4;
  if (u == "m") return 1.0e6;
  return 25.4e3;  // inch
}

}  // namespace condor
