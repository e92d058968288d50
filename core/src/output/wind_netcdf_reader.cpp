// ReadWindNetcdf: our own wind files back into a WindSeries. Every variable of the table must be
// present on the obs dimension with the units we write; the derived humidity mixing ratio is not
// read (it is recomputed from T, RH and p whenever it is written).
#include <netcdf.h>

#include <bit>
#include <string>
#include <vector>

#include "netcdf_util.hpp"
#include "probecal/core/output/wind_netcdf.hpp"
#include "wind_variables.hpp"

namespace probecal::output {

namespace {

constexpr std::size_t kMaxAttributeLength = 1 << 20;

// Closes the file on every path out.
class OpenNetcdf {
 public:
  OpenNetcdf() = default;
  ~OpenNetcdf() {
    if (ncid_ >= 0) nc_close(ncid_);
  }
  OpenNetcdf(const OpenNetcdf&) = delete;
  OpenNetcdf& operator=(const OpenNetcdf&) = delete;
  int* handle() { return &ncid_; }
  [[nodiscard]] int ncid() const { return ncid_; }

 private:
  int ncid_ = -1;
};

// A text attribute, or nullopt when absent; an error when present with another type.
Result<std::optional<std::string>> GetText(int ncid, int varid, const char* name,
                                           std::string_view variable) {
  nc_type type = NC_NAT;
  std::size_t length = 0;
  const int status = nc_inq_att(ncid, varid, name, &type, &length);
  if (status == NC_ENOTATT) return std::optional<std::string>{};
  const std::string what = std::string("attribute ") + name;
  if (status != NC_NOERR) return detail::NetcdfError(ErrorCode::kParse, status, what, variable);
  if (type != NC_CHAR || length > kMaxAttributeLength) {
    std::string message = what + " is not text of at most 1 MiB";
    if (!variable.empty()) message = "variable '" + std::string(variable) + "': " + message;
    return MakeError(ErrorCode::kParse, std::move(message));
  }
  std::string value(length, '\0');
  if (const int s = nc_get_att_text(ncid, varid, name, value.data()); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kParse, s, what, variable);
  }
  // Some writers count a terminating NUL.
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return std::optional<std::string>(std::move(value));
}

std::unexpected<Error> VariableError(std::string_view variable, std::string message) {
  return MakeError(ErrorCode::kParse, "variable '" + std::string(variable) + "': " + message);
}

// The variable's id after checking it is one-dimensional on obs, numeric, with `units`.
Result<int> FindVariable(int ncid, int obs_dim, const char* name, const char* fallback,
                         const char* units) {
  int varid = -1;
  int status = nc_inq_varid(ncid, name, &varid);
  if (status == NC_ENOTVAR && fallback != nullptr) status = nc_inq_varid(ncid, fallback, &varid);
  if (status == NC_ENOTVAR) return VariableError(name, "missing");
  if (status != NC_NOERR) return detail::NetcdfError(ErrorCode::kParse, status, "lookup", name);
  nc_type type = NC_NAT;
  int ndims = 0;
  if (const int s = nc_inq_var(ncid, varid, nullptr, &type, &ndims, nullptr, nullptr);
      s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kParse, s, "inquiry", name);
  }
  if (ndims != 1) return VariableError(name, "must have the one dimension obs");
  int dimid = -1;
  if (const int s = nc_inq_vardimid(ncid, varid, &dimid); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kParse, s, "inquiry", name);
  }
  if (dimid != obs_dim) return VariableError(name, "must have the one dimension obs");
  const bool is_float = type == NC_DOUBLE || type == NC_FLOAT;
  const bool is_int = type == NC_INT || type == NC_UINT || type == NC_SHORT || type == NC_USHORT ||
                      type == NC_BYTE || type == NC_UBYTE;
  if (units != nullptr ? !is_float : !is_int) {
    return VariableError(name, units != nullptr ? "must be floating point" : "must be integer");
  }
  if (units != nullptr) {
    auto found = GetText(ncid, varid, "units", name);
    if (!found) return std::unexpected(found.error());
    if (!found->has_value() || **found != units) {
      return VariableError(name, "units must be '" + std::string(units) + "', found '" +
                                     found->value_or("(none)") + "'");
    }
  }
  return varid;
}

Status ReadProvenance(int ncid, flight::WindProvenance& p) {
  struct Field {
    const char* name;
    std::string* value;
  };
  std::string corrections;
  const Field fields[] = {
      {"probe_name", &p.probe_name},
      {"calibration_version", &p.calibration_version},
      {"calibration_source", &p.calibration_source},
      {"software_version", &p.software_version},
      {"flight_id", &p.flight_id},
      {"platform_name", &p.platform_name},
      {"history", &p.history},
      {"corrections_applied", &corrections},
  };
  for (const Field& f : fields) {
    auto text = GetText(ncid, NC_GLOBAL, f.name, {});
    if (!text) return std::unexpected(text.error());
    *f.value = text->value_or("");
  }
  p.corrections_applied.clear();
  std::size_t start = 0;
  while (start < corrections.size()) {
    std::size_t end = corrections.find(',', start);
    if (end == std::string::npos) end = corrections.size();
    std::string item = corrections.substr(start, end - start);
    const auto first = item.find_first_not_of(' ');
    const auto last = item.find_last_not_of(' ');
    if (first != std::string::npos) {
      p.corrections_applied.push_back(item.substr(first, last - first + 1));
    }
    start = end + 1;
  }
  return {};
}

Result<flight::WindSeries> ReadOpen(int ncid, flight::WindProvenance* provenance) {
  int obs_dim = -1;
  if (nc_inq_dimid(ncid, detail::kObsDimension, &obs_dim) != NC_NOERR &&
      nc_inq_dimid(ncid, "time", &obs_dim) != NC_NOERR) {
    return MakeError(ErrorCode::kParse, "no dimension 'obs' (or 'time')");
  }
  std::size_t n = 0;
  if (const int s = nc_inq_dimlen(ncid, obs_dim, &n); s != NC_NOERR) {
    return detail::NetcdfError(ErrorCode::kParse, s, "dimension obs");
  }
  if (n > kMaxWindRows) {
    return MakeError(ErrorCode::kParse, "dimension obs has " + std::to_string(n) +
                                            " rows, more than " + std::to_string(kMaxWindRows));
  }
  flight::WindSeries series;
  for (const detail::WindVariable& v : detail::WindVariables()) {
    const char* fallback =
        std::string_view(v.nc_name) == "wind_direction" ? v.standard_name : nullptr;
    auto varid = FindVariable(ncid, obs_dim, v.nc_name, fallback, v.units);
    if (!varid) return std::unexpected(varid.error());
    std::vector<double>& column = series.*v.member;
    column.resize(n);
    if (n == 0) continue;
    if (const int s = nc_get_var_double(ncid, *varid, column.data()); s != NC_NOERR) {
      return detail::NetcdfError(ErrorCode::kParse, s, "read failed", v.nc_name);
    }
  }
  auto flags_varid = FindVariable(ncid, obs_dim, detail::kFlagsNcName, nullptr, nullptr);
  if (!flags_varid) return std::unexpected(flags_varid.error());
  std::vector<int> flags(n);
  if (n > 0) {
    if (const int s = nc_get_var_int(ncid, *flags_varid, flags.data()); s != NC_NOERR) {
      return detail::NetcdfError(ErrorCode::kParse, s, "read failed", detail::kFlagsNcName);
    }
  }
  series.flags.resize(n);
  for (std::size_t i = 0; i < n; ++i) series.flags[i] = std::bit_cast<std::uint32_t>(flags[i]);
  if (provenance != nullptr) {
    if (auto s = ReadProvenance(ncid, *provenance); !s) return std::unexpected(s.error());
  }
  return series;
}

}  // namespace

Result<flight::WindSeries> ReadWindNetcdf(const std::filesystem::path& path,
                                          flight::WindProvenance* provenance) {
  const std::string file = path.string();
  const std::lock_guard lock(detail::NetcdfMutex());
  OpenNetcdf nc;
  if (const int s = nc_open(file.c_str(), NC_NOWRITE, nc.handle()); s != NC_NOERR) {
    *nc.handle() = -1;
    return std::unexpected(Error{
        ErrorCode::kIo, std::string("cannot open NetCDF file: ") + nc_strerror(s), file, 0, -1});
  }
  auto series = ReadOpen(nc.ncid(), provenance);
  if (!series) return std::unexpected(series.error().At(file));
  return series;
}

}  // namespace probecal::output
