// The wind product as a CF-1.8 NetCDF file in the layout of the WMO UAS Demonstration Campaign
// (UASDC, FM 303-2024): one dimension `obs`, featureType trajectory, the WMO variable names with
// CF standard names and canonical UDUNITS units. The file format is NetCDF-4, classic model
// (HDF5 storage with chunking and deflate, but only classic types and one group), which every
// NetCDF-4 reader and the WMO converters accept. docs/wind-file.md describes the file.
//
// libnetcdf is not thread-safe: every call into it made here is serialised by one mutex.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"
#include "probecal/core/output/wind_series_check.hpp"

namespace probecal::output {

// What `altitude` is measured from. WMO and CF `altitude` mean above the geoid (~ mean sea
// level); an INS altitude above the WGS84 ellipsoid is labelled height_above_reference_ellipsoid.
enum class AltitudeDatum { kMeanSeaLevel, kEllipsoid };

struct NetcdfWriteOptions {
  std::string title = "UAS wind from a five-hole probe";
  std::string institution;  // written when not empty
  std::string source = "five-hole pressure probe on an uncrewed aircraft, processed by probecal";
  std::string processing_level = "b1";        // WMO: a1 / b1 / c1 (global and on every variable)
  std::string site_terrain_elevation_height;  // WMO, e.g. "3200m"; written when not empty
  std::string date_created;                   // ISO 8601; empty: the current UTC time
  AltitudeDatum altitude_datum = AltitudeDatum::kMeanSeaLevel;
  int deflate_level = 1;  // 0 (none, contiguous storage) ... 9; 4 is 2 % smaller, 20 % slower
  bool shuffle = true;    // HDF5 byte shuffle before deflate (smaller files)
  std::size_t chunk_rows = 16384;  // rows per chunk (clipped to the series length)
  // 0: lossless. 1..15: the measured variables (not time, lat, lon, altitude, flags) keep this
  // many significant decimal digits (BitRound on ceil(3.32 digits) mantissa bits, recorded in the
  // variable attribute quantization_nsb as CF 1.11 names it), so deflate packs them tighter.
  // NaN stays NaN (libnetcdf's own quantization would turn it into -0).
  int significant_digits = 0;

  [[nodiscard]] Status Validate() const;
};

// Writes `series` to `path` atomically: the bytes go to a temporary file in the same folder,
// renamed over `path` only when complete; on any error nothing is left behind and the Error
// names `path`. The series must pass ValidateWindSeries (wind_series_check.hpp).
Status WriteWindNetcdf(const std::filesystem::path& path, const flight::WindSeries& series,
                       const flight::WindProvenance& provenance,
                       const NetcdfWriteOptions& options = {});

// Reads a file written by WriteWindNetcdf (and the provenance from its global attributes when
// `provenance` is given). Errors name the file and, where one is at fault, the variable.
// Files of more than kMaxWindRows rows (wind_series_check.hpp) are refused (memory bound).
Result<flight::WindSeries> ReadWindNetcdf(const std::filesystem::path& path,
                                          flight::WindProvenance* provenance = nullptr);

// The WMO UASDC file name UASDC_<operator>_<airframe>_<YYYYMMDDhhmmss>Z.nc (REFERENCE 9.1):
// operator_id 1-3 digits (zero-padded to 3), airframe_id 1-5 letters or digits, the time of the
// first observation in Unix seconds (UTC, truncated to the second).
Result<std::string> UasdcFileName(std::string_view operator_id, std::string_view airframe_id,
                                  double first_time_unix);

// r = eps e / (p - e) in kg/kg, e = atmosphere::VapourPressure(T, RH), eps = R_d / R_v (0.622);
// NaN when any input is not finite or p <= e.
double HumidityMixingRatio(double temperature_k, double relative_humidity_pct,
                           double air_pressure_pa);

}  // namespace probecal::output
