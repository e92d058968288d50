// WriteWindNetcdf: defines the obs dimension, the variables of wind_variables.hpp plus the derived
// humidity mixing ratio and the quality flags, the CF / WMO attributes, then writes the data
// into a temporary file that is renamed over the target only when everything succeeded.
#include <fcntl.h>
#include <netcdf.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "netcdf_util.hpp"
#include "probecal/core/output/wind_netcdf.hpp"
#include "probecal/core/output/wind_series_check.hpp"
#include "temporary_netcdf.hpp"
#include "wind_time.hpp"
#include "wind_variables.hpp"

namespace probecal::output {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Mantissa bits that keep `digits` significant decimal digits.
int SignificantBits(int digits) { return static_cast<int>(std::ceil(digits * 3.321928094887362)); }

// BitRound (round half up on the kept mantissa bits, the rest zero) so that deflate packs the
// values tighter. NaN and infinities pass unchanged (libnetcdf's own quantization turns the
// NaN fill value into -0).
double BitRound(double x, int kept_bits) {
  const int dropped = 52 - kept_bits;
  if (!std::isfinite(x) || dropped <= 0) return x;
  auto bits = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t half = std::uint64_t{1} << (dropped - 1);
  bits = (bits + half) & ~((std::uint64_t{1} << dropped) - 1);
  const double rounded = std::bit_cast<double>(bits);
  return std::isfinite(rounded) ? rounded : x;
}

struct Definer {
  int ncid;
  int dimid;
  const NetcdfWriteOptions& options;
  std::size_t rows;

  // Storage, fill value and the attributes every variable has.
  Status Define(const char* name, nc_type type, const char* units, const char* standard_name,
                const char* long_name, const char* comment, bool data_variable, int* varid) const {
    auto check = [&](int status, const char* what) -> Status {
      if (status != NC_NOERR) return detail::NetcdfError(ErrorCode::kIo, status, what, name);
      return {};
    };
    if (auto s = check(nc_def_var(ncid, name, type, 1, &dimid, varid), "define"); !s) return s;
    if (options.deflate_level > 0) {
      const std::size_t chunk = std::min(options.chunk_rows, rows);
      if (auto s = check(nc_def_var_chunking(ncid, *varid, NC_CHUNKED, &chunk), "chunking"); !s) {
        return s;
      }
      if (auto s = check(
              nc_def_var_deflate(ncid, *varid, options.shuffle ? 1 : 0, 1, options.deflate_level),
              "deflate");
          !s) {
        return s;
      }
    } else if (auto s = check(nc_def_var_chunking(ncid, *varid, NC_CONTIGUOUS, nullptr),
                              "contiguous storage");
               !s) {
      return s;
    }
    if (type == NC_DOUBLE) {
      if (auto s = check(nc_def_var_fill(ncid, *varid, NC_FILL, &kNan), "_FillValue"); !s) {
        return s;
      }
      if (data_variable && options.significant_digits > 0) {
        const int nsb = SignificantBits(options.significant_digits);
        if (auto s = check(nc_put_att_int(ncid, *varid, "quantization_nsb", NC_INT, 1, &nsb),
                           "quantization_nsb");
            !s) {
          return s;
        }
      }
    }
    int status = NC_NOERR;
    if (units != nullptr) status = detail::PutText(ncid, *varid, "units", units);
    if (status == NC_NOERR && *standard_name != '\0') {
      status = detail::PutText(ncid, *varid, "standard_name", standard_name);
    }
    if (status == NC_NOERR) status = detail::PutText(ncid, *varid, "long_name", long_name);
    if (status == NC_NOERR && *comment != '\0') {
      status = detail::PutText(ncid, *varid, "comment", comment);
    }
    if (status == NC_NOERR && data_variable) {
      status = detail::PutText(ncid, *varid, "coordinates", detail::kCoordinates);
    }
    if (status == NC_NOERR) {
      status = detail::PutText(ncid, *varid, "processing_level", options.processing_level);
    }
    return check(status, "attributes");
  }
};

bool IsCoordinate(const char* name) {
  return std::strcmp(name, "time") == 0 || std::strcmp(name, "lat") == 0 ||
         std::strcmp(name, "lon") == 0 || std::strcmp(name, "altitude") == 0;
}

std::string JoinCorrections(const std::vector<std::string>& corrections) {
  std::string out;
  for (const std::string& c : corrections) {
    if (!out.empty()) out += ", ";
    out += c;
  }
  return out;
}

// Global attributes: CF / WMO identity, provenance, coverage.
int PutGlobals(int ncid, const flight::WindSeries& series, const flight::WindProvenance& p,
               const NetcdfWriteOptions& options) {
  std::vector<std::pair<const char*, std::string>> text = {
      {"Conventions", "CF-1.8, WMO-CF-1.0"},
      {"wmo__cf_profile", "FM 303-2024"},
      {"featureType", "trajectory"},
      {"title", options.title},
      {"source", options.source},
      {"history", p.history},
      {"platform_name", p.platform_name},
      {"flight_id", p.flight_id},
      {"probe_name", p.probe_name},
      {"calibration_version", p.calibration_version},
      {"calibration_source", p.calibration_source},
      {"corrections_applied", JoinCorrections(p.corrections_applied)},
      {"software_version", p.software_version},
      {"processing_level", options.processing_level},
      {"time_coverage_start", detail::FormatIso8601Utc(series.time_unix_s.front())},
      {"time_coverage_end", detail::FormatIso8601Utc(series.time_unix_s.back())},
      {"date_created",
       options.date_created.empty() ? detail::NowIso8601Utc() : options.date_created},
  };
  if (!options.institution.empty()) text.emplace_back("institution", options.institution);
  if (!options.site_terrain_elevation_height.empty()) {
    text.emplace_back("site_terrain_elevation_height", options.site_terrain_elevation_height);
  }
  for (const auto& [name, value] : text) {
    if (const int s = detail::PutText(ncid, NC_GLOBAL, name, value); s != NC_NOERR) return s;
  }
  // Geospatial bounds (ACDD) over the finite positions.
  struct Bound {
    const std::vector<double>* values;
    const char* min_name;
    const char* max_name;
    const char* units_name;
    const char* units;
  };
  const Bound bounds[] = {
      {&series.lat_deg, "geospatial_lat_min", "geospatial_lat_max", "geospatial_lat_units",
       "degrees_north"},
      {&series.lon_deg, "geospatial_lon_min", "geospatial_lon_max", "geospatial_lon_units",
       "degrees_east"},
      {&series.altitude_m, "geospatial_vertical_min", "geospatial_vertical_max",
       "geospatial_vertical_units", "m"},
  };
  for (const Bound& b : bounds) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const double v : *b.values) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!(lo <= hi)) continue;
    int s = nc_put_att_double(ncid, NC_GLOBAL, b.min_name, NC_DOUBLE, 1, &lo);
    if (s == NC_NOERR) s = nc_put_att_double(ncid, NC_GLOBAL, b.max_name, NC_DOUBLE, 1, &hi);
    if (s == NC_NOERR) s = detail::PutText(ncid, NC_GLOBAL, b.units_name, b.units);
    if (s != NC_NOERR) return s;
  }
  if (!series.altitude_m.empty()) {
    return detail::PutText(ncid, NC_GLOBAL, "geospatial_vertical_positive", "up");
  }
  return NC_NOERR;
}

const std::vector<double>& ColumnOrNan(const std::vector<double>& column, std::size_t n,
                                       std::vector<double>& nan_column) {
  if (column.size() == n) return column;
  nan_column.assign(n, kNan);
  return nan_column;
}

Status WriteContents(int ncid, const flight::WindSeries& series,
                     const flight::WindProvenance& provenance, const NetcdfWriteOptions& options) {
  const std::size_t n = series.size();
  int dimid = -1;
  if (const int s = nc_def_dim(ncid, detail::kObsDimension, n, &dimid); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kIo, s, "cannot define dimension obs");
  }
  const Definer definer{ncid, dimid, options, n};
  const auto variables = detail::WindVariables();
  std::vector<int> varids(variables.size(), -1);
  int mixing_varid = -1;
  int flags_varid = -1;
  for (std::size_t k = 0; k < variables.size(); ++k) {
    const detail::WindVariable& v = variables[k];
    const char* standard_name = v.standard_name;
    const char* long_name = v.long_name;
    if (std::strcmp(v.nc_name, "altitude") == 0) {
      const bool msl = options.altitude_datum == AltitudeDatum::kMeanSeaLevel;
      standard_name = msl ? "altitude" : "height_above_reference_ellipsoid";
      long_name = msl ? "altitude above mean sea level" : "height above the WGS84 ellipsoid";
    }
    if (auto s = definer.Define(v.nc_name, NC_DOUBLE, v.units, standard_name, long_name, v.comment,
                                !IsCoordinate(v.nc_name), &varids[k]);
        !s) {
      return s;
    }
    int status = NC_NOERR;
    if (std::strcmp(v.nc_name, "time") == 0) {
      status = detail::PutText(ncid, varids[k], "axis", "T");
      if (status == NC_NOERR) status = detail::PutText(ncid, varids[k], "calendar", "standard");
    } else if (std::strcmp(v.nc_name, "altitude") == 0) {
      status = detail::PutText(ncid, varids[k], "positive", "up");
    }
    if (status != NC_NOERR) {
      return detail::NetcdfError(ErrorCode::kIo, status, "attributes", v.nc_name);
    }
    if (std::strcmp(v.nc_name, "air_pressure") == 0) {
      if (auto s = definer.Define(detail::kMixingRatioNcName, NC_DOUBLE, "kg kg-1",
                                  "humidity_mixing_ratio", "humidity mixing ratio",
                                  "mass of water vapour per mass of dry air, r = 0.622 e / (p - e) "
                                  "with e from air_temperature and relative_humidity",
                                  true, &mixing_varid);
          !s) {
        return s;
      }
    }
  }
  if (auto s =
          definer.Define(detail::kFlagsNcName, NC_INT, nullptr, "", "probe solution quality flags",
                         "bit mask; 0 is a clean sample", true, &flags_varid);
      !s) {
    return s;
  }
  int status = nc_put_att_int(ncid, flags_varid, "flag_masks", NC_INT,
                              std::size(detail::kFlagMasks), detail::kFlagMasks);
  if (status == NC_NOERR) {
    status = detail::PutText(ncid, flags_varid, "flag_meanings", detail::kFlagMeanings);
  }
  if (status != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kIo, status, "attributes", detail::kFlagsNcName);
  }
  if (const int s = PutGlobals(ncid, series, provenance, options); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kIo, s, "global attributes");
  }
  if (const int s = nc_enddef(ncid); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kIo, s, "cannot leave define mode");
  }

  std::vector<double> scratch;
  const int nsb = SignificantBits(options.significant_digits);
  for (std::size_t k = 0; k < variables.size(); ++k) {
    const std::vector<double>* column = &ColumnOrNan(series.*variables[k].member, n, scratch);
    if (options.significant_digits > 0 && !IsCoordinate(variables[k].nc_name)) {
      if (column != &scratch) scratch = *column;
      for (double& x : scratch) x = BitRound(x, nsb);
      column = &scratch;
    }
    if (const int s = nc_put_var_double(ncid, varids[k], column->data()); s != NC_NOERR) {
      return detail::NetcdfError(ErrorCode::kIo, s, "write failed", variables[k].nc_name);
    }
  }
  std::vector<double> t_nan, rh_nan, p_nan;
  const auto& t = ColumnOrNan(series.air_temperature_k, n, t_nan);
  const auto& rh = ColumnOrNan(series.relative_humidity_pct, n, rh_nan);
  const auto& p = ColumnOrNan(series.air_pressure_pa, n, p_nan);
  scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    scratch[i] = HumidityMixingRatio(t[i], rh[i], p[i]);
    if (options.significant_digits > 0) scratch[i] = BitRound(scratch[i], nsb);
  }
  if (const int s = nc_put_var_double(ncid, mixing_varid, scratch.data()); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kIo, s, "write failed", detail::kMixingRatioNcName);
  }
  std::vector<int> flags(n, 0);
  for (std::size_t i = 0; i < series.flags.size(); ++i) {
    flags[i] = std::bit_cast<int>(series.flags[i]);
  }
  if (const int s = nc_put_var_int(ncid, flags_varid, flags.data()); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kIo, s, "write failed", detail::kFlagsNcName);
  }
  return {};
}

}  // namespace

Status WriteWindNetcdf(const std::filesystem::path& path, const flight::WindSeries& series,
                       const flight::WindProvenance& provenance,
                       const NetcdfWriteOptions& options) {
  const std::string file = path.string();
  if (auto s = options.Validate(); !s) return std::unexpected(s.error().At(file));
  if (auto s = ValidateWindSeries(series); !s) return std::unexpected(s.error().At(file));
  if (auto s = ValidateWindProvenance(provenance); !s) {
    return std::unexpected(s.error().At(file));
  }
  const std::lock_guard lock(detail::NetcdfMutex());
  detail::TemporaryNetcdf temporary(path);
  if (auto s = temporary.Create(); !s) return s;
  if (auto s = WriteContents(temporary.ncid(), series, provenance, options); !s) {
    return std::unexpected(s.error().At(file));
  }
  return temporary.Commit();
}

}  // namespace probecal::output
