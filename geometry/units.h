#pragma once
// Length units a design may declare for its meshes, and their size in µm (condor's internal unit).

#include <string>
#include <string_view>

namespace condor {

/// µm per unit for "um" (also "µm", "micron"), "mm", "cm", "m", "inch" (also "in").
/// Throws InvalidInput naming the unit for anything else.
double micrometres_per_unit(std::string_view unit);

/// The canonical spelling of a unit ("mm", "um", "cm", "m", "inch").
std::string canonical_unit(std::string_view unit);

}  // namespace condor
