// Checks shared by the wind writers: the series, the provenance and the NetCDF options; and the
// derived humidity mixing ratio.
#include <cmath>
#include <limits>
#include <string>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/output/wind_netcdf.hpp"
#include "probecal/core/output/wind_series_check.hpp"
#include "wind_time.hpp"
#include "wind_variables.hpp"

namespace probecal::output {

Status ValidateWindSeries(const flight::WindSeries& series) {
  const std::size_t n = series.size();
  if (n == 0) return MakeError(ErrorCode::kInvalidArgument, "wind series has no rows");
  if (n > kMaxWindRows) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "wind series has " + std::to_string(n) + " rows, more than the " +
                         std::to_string(kMaxWindRows) + " a wind file may hold");
  }
  for (const detail::WindVariable& v : detail::WindVariables()) {
    const std::size_t size = (series.*v.member).size();
    if (size != n && size != 0) {
      return MakeError(ErrorCode::kInvalidArgument, std::string("wind series column ") + v.nc_name +
                                                        " has " + std::to_string(size) +
                                                        " rows, time has " + std::to_string(n));
    }
  }
  if (series.flags.size() != n && !series.flags.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "wind series flags have " +
                                                      std::to_string(series.flags.size()) +
                                                      " rows, time has " + std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double t = series.time_unix_s[i];
    if (!detail::IsRepresentableUnixTime(t)) {
      return MakeError(ErrorCode::kInvalidArgument, "wind series time at row " + std::to_string(i) +
                                                        " is not a Unix time in 1970..9999");
    }
    if (i > 0 && t < series.time_unix_s[i - 1]) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "wind series time goes backwards at row " + std::to_string(i));
    }
  }
  return {};
}

Status ValidateWindProvenance(const flight::WindProvenance& provenance) {
  for (const std::string& c : provenance.corrections_applied) {
    if (c.empty() || c.find_first_of(",\r\n") != std::string::npos) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "corrections_applied entry '" + c +
                           "' must be non-empty and free of commas and line breaks");
    }
  }
  return {};
}

Status NetcdfWriteOptions::Validate() const {
  if (deflate_level < 0 || deflate_level > 9) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "deflate_level must be 0..9, got " + std::to_string(deflate_level));
  }
  if (chunk_rows == 0 || chunk_rows > (std::size_t{1} << 22)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "chunk_rows must be 1..4194304, got " + std::to_string(chunk_rows));
  }
  if (significant_digits < 0 || significant_digits > 15) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "significant_digits must be 0 (lossless) or 1..15, got " +
                         std::to_string(significant_digits));
  }
  if (processing_level.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "processing_level must not be empty");
  }
  return {};
}

double HumidityMixingRatio(double temperature_k, double relative_humidity_pct,
                           double air_pressure_pa) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(temperature_k) || !std::isfinite(relative_humidity_pct) ||
      !std::isfinite(air_pressure_pa) || temperature_k <= 0.0) {
    return kNan;
  }
  constexpr double kEpsilon = atmosphere::kGasConstantDryAir / atmosphere::kGasConstantWaterVapour;
  const double e = atmosphere::VapourPressure(temperature_k, relative_humidity_pct);
  if (!std::isfinite(e) || !(air_pressure_pa > e)) return kNan;
  return kEpsilon * e / (air_pressure_pa - e);
}

}  // namespace probecal::output
