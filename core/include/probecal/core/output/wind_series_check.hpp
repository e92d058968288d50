// What the wind writers (wind_netcdf.hpp, wind_csv.hpp) accept, checked before a byte is
// written so that a bad series never produces a half-sensible file.
#pragma once

#include <cstddef>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::output {

// The most rows a wind file may hold (about 28 h at 100 Hz): bounds what a reader allocates.
inline constexpr std::size_t kMaxWindRows = 10'000'000;

// At least one row and at most kMaxWindRows (wind_netcdf.hpp); every column as long as
// time_unix_s or empty (an empty column is written as NaN, empty flags as 0); time a finite Unix
// time in 1970..9999 and non-decreasing. Errors name the column or the row.
Status ValidateWindSeries(const flight::WindSeries& series);

// corrections_applied entries are non-empty and free of commas and line breaks (the files
// store them as one comma-separated list).
Status ValidateWindProvenance(const flight::WindProvenance& provenance);

}  // namespace probecal::output
