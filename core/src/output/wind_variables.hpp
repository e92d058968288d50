// The one table of the wind product's quantities, shared by the NetCDF writer and reader and the
// CSV codec: for each WindSeries column its NetCDF variable name (WMO UASDC names where WMO has
// one), CSV column name, UDUNITS units, CF standard name, long name and CSV precision.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "probecal/core/flight/streams.hpp"

namespace probecal::output::detail {

struct WindVariable {
  const char* nc_name;
  const char* csv_name;
  const char* units;
  const char* standard_name;  // "" where CF has none
  const char* long_name;
  const char* comment;  // "" or the sign convention
  std::vector<double> flight::WindSeries::*member;
  int csv_decimals;
};

// The double-valued columns in file order (time first).
std::span<const WindVariable> WindVariables();

// The flags column (ApplyFlag bits, apply_calibration.hpp).
inline constexpr const char* kFlagsNcName = "quality_flag";
inline constexpr const char* kFlagsCsvName = "quality_flags";
inline constexpr std::int32_t kFlagMasks[] = {1, 2, 4, 8};
inline constexpr const char* kFlagMeanings = "low_denominator outside_cone outside_speed invalid";

// Derived, NetCDF only (WMO requires it).
inline constexpr const char* kMixingRatioNcName = "humidity_mixing_ratio";

inline constexpr const char* kTimeUnits = "seconds since 1970-01-01T00:00:00Z";
inline constexpr const char* kCoordinates = "time lat lon altitude";
inline constexpr const char* kObsDimension = "obs";

}  // namespace probecal::output::detail
