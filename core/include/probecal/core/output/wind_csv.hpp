// The wind product as CSV: a block of `# key: value` provenance lines, one header row naming each
// column with its unit (time_unix_s, lat_deg, ..., eastward_wind_mps, ...), then one row per
// sample. Numbers carry the precision the data has (time to 1 us, positions to 1e-7 deg, winds to
// 1 mm/s); NaN is written `nan`. For spreadsheets and quick looks; the NetCDF file
// (wind_netcdf.hpp) is the archive format. docs/wind-file.md lists the columns.
#pragma once

#include <string>
#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"
#include "probecal/core/output/wind_series_check.hpp"

namespace probecal::output {

// Columns shorter than time_unix_s are padded with NaN (flags with 0); line breaks inside
// provenance values are written as spaces. Call ValidateWindSeries first to refuse such input.
std::string WriteWindCsv(const flight::WindSeries& series,
                         const flight::WindProvenance& provenance);

// Reads what WriteWindCsv writes: every column of the header row must be present (in any order;
// unknown columns are ignored). Errors name the line (Error::line) and the column.
Result<flight::WindSeries> ReadWindCsv(std::string_view text,
                                       flight::WindProvenance* provenance = nullptr);

}  // namespace probecal::output
