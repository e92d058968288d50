// WriteProfileNetcdf and WriteProfileCsv (profile_netcdf.hpp).
#include <netcdf.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "netcdf_util.hpp"
#include "probecal/core/output/profile_netcdf.hpp"
#include "temporary_netcdf.hpp"

namespace probecal::output {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using profile::LevelStatistics;

// One column of the level table: name, units, standard_name ("" if none), long_name, value.
struct Column {
  const char* name;
  const char* units;
  const char* standard_name;
  const char* long_name;
  std::function<double(const LevelStatistics&)> value;
};

const std::vector<Column>& LevelColumns() {
  static const std::vector<Column> columns = {
      {"time", "seconds since 1970-01-01 00:00:00 UTC", "time", "centre of the level's time span",
       [](const LevelStatistics& s) { return 0.5 * (s.level.t0_s + s.level.t1_s); }},
      {"altitude", "m", "altitude", "mean altitude of the level",
       [](const LevelStatistics& s) { return s.level.altitude_mean_m; }},
      {"altitude_sd", "m", "", "standard deviation of the altitude over the level",
       [](const LevelStatistics& s) { return s.level.altitude_sd_m; }},
      {"wind_speed", "m s-1", "wind_speed", "speed of the mean horizontal wind",
       [](const LevelStatistics& s) { return s.speed_mps; }},
      {"wind_from_direction", "degree", "wind_from_direction",
       "direction the mean horizontal wind comes from",
       [](const LevelStatistics& s) { return s.from_direction_deg; }},
      {"upward_air_velocity", "m s-1", "upward_air_velocity", "mean vertical wind",
       [](const LevelStatistics& s) { return s.mean_up_mps; }},
      {"tke", "m2 s-2", "", "turbulent kinetic energy per unit mass, (u1u1 + u2u2 + u3u3) / 2",
       [](const LevelStatistics& s) { return s.tke_m2_s2; }},
      {"u1u1", "m2 s-2", "", "<u1'u1'>, u1 along the level's mean horizontal wind",
       [](const LevelStatistics& s) { return s.stress.u1u1; }},
      {"u2u2", "m2 s-2", "", "<u2'u2'>, u2 horizontal, 90 deg left of the mean wind",
       [](const LevelStatistics& s) { return s.stress.u2u2; }},
      {"u3u3", "m2 s-2", "", "<u3'u3'>, u3 upward",
       [](const LevelStatistics& s) { return s.stress.u3u3; }},
      {"u1u2", "m2 s-2", "", "<u1'u2'> in the mean-wind frame",
       [](const LevelStatistics& s) { return s.stress.u1u2; }},
      {"u1u3", "m2 s-2", "", "<u1'u3'> in the mean-wind frame (kinematic momentum flux)",
       [](const LevelStatistics& s) { return s.stress.u1u3; }},
      {"u2u3", "m2 s-2", "", "<u2'u3'> in the mean-wind frame",
       [](const LevelStatistics& s) { return s.stress.u2u3; }},
      {"virtual_potential_temperature", "K", "", "mean virtual potential temperature (Eq. 13)",
       [](const LevelStatistics& s) { return s.theta_v_mean_k; }},
      {"virtual_potential_temperature_variance", "K2", "",
       "variance of the virtual potential temperature",
       [](const LevelStatistics& s) { return s.theta_v_variance_k2; }},
      {"humidity_mixing_ratio", "1", "humidity_mixing_ratio", "mean vapour mixing ratio (Eq. 15)",
       [](const LevelStatistics& s) { return s.mixing_ratio_mean; }},
      {"integral_length_scale", "m", "", "integral length scale of u1 along the flight path",
       [](const LevelStatistics& s) { return s.integral_length_m; }},
      {"kolmogorov_length_scale", "m", "",
       "Kolmogorov scale (paper 001 Eq. 17, finite differences along the path: a lower bound)",
       [](const LevelStatistics& s) { return s.kolmogorov_m; }},
      {"spectral_slope_u1", "1", "", "log-log slope of the u1 spectrum over the inertial band",
       [](const LevelStatistics& s) { return s.spectral_slope[0]; }},
      {"spectral_slope_u2", "1", "", "log-log slope of the u2 spectrum over the inertial band",
       [](const LevelStatistics& s) { return s.spectral_slope[1]; }},
      {"spectral_slope_u3", "1", "", "log-log slope of the u3 spectrum over the inertial band",
       [](const LevelStatistics& s) { return s.spectral_slope[2]; }},
  };
  return columns;
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : "; ") + s;
  return out;
}

}  // namespace

Status WriteProfileNetcdf(const std::filesystem::path& path, const profile::FlightProfile& p,
                          const flight::WindProvenance& prov) {
  if (p.levels.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, path.string() + ": the profile has no level");
  }
  std::lock_guard lock(detail::NetcdfMutex());
  detail::TemporaryNetcdf file(path);
  if (auto ok = file.Create(); !ok) return ok;
  const int nc = file.ncid();
  const auto fail = [&](int status, const char* what, const char* variable = "") -> Status {
    auto e = detail::NetcdfError(ErrorCode::kIo, status, what, variable);
    e.error().file = path.string();
    return e;
  };
  int level_dim = -1, trend_dim = -1, nv_dim = -1;
  if (int s = nc_def_dim(nc, "level", p.levels.size(), &level_dim); s) return fail(s, "dimension");
  if (int s = nc_def_dim(nc, "nv", 2, &nv_dim); s) return fail(s, "dimension");
  const std::size_t trends = std::max<std::size_t>(1, p.trend.size());
  if (int s = nc_def_dim(nc, "trend", trends, &trend_dim); s) return fail(s, "dimension");
  const auto text = [&](int var, const char* name, const std::string& value) {
    return detail::PutText(nc, var, name, value);
  };
  std::vector<int> ids;
  for (const Column& c : LevelColumns()) {
    int id = -1;
    if (int s = nc_def_var(nc, c.name, NC_DOUBLE, 1, &level_dim, &id); s) {
      return fail(s, "define", c.name);
    }
    int s = nc_def_var_fill(nc, id, NC_FILL, &kNaN);
    if (!s) s = text(id, "units", c.units);
    if (!s && *c.standard_name) s = text(id, "standard_name", c.standard_name);
    if (!s) s = text(id, "long_name", c.long_name);
    if (!s && std::string(c.name) == "altitude") {
      s = text(id, "positive", "up");
      if (!s) s = text(id, "axis", "Z");
    }
    if (!s && std::string(c.name) == "time") s = text(id, "bounds", "time_bounds");
    if (!s && std::string(c.name) != "time" && std::string(c.name) != "altitude") {
      s = text(id, "coordinates", "time altitude");
    }
    if (s) return fail(s, "attributes", c.name);
    ids.push_back(id);
  }
  int bounds = -1, kind = -1, visit = -1, samples = -1;
  const int bdims[2] = {level_dim, nv_dim};
  if (int s = nc_def_var(nc, "time_bounds", NC_DOUBLE, 2, bdims, &bounds); s) {
    return fail(s, "define", "time_bounds");
  }
  if (int s = nc_def_var(nc, "level_kind", NC_INT, 1, &level_dim, &kind); s) {
    return fail(s, "define", "level_kind");
  }
  const int flags[3] = {0, 1, 2};
  int s = nc_put_att_int(nc, kind, "flag_values", NC_INT, 3, flags);
  if (!s) s = text(kind, "flag_meanings", "loiter ascent descent");
  if (!s) s = text(kind, "long_name", "what the level is: a loiter or a slab of a profile");
  if (!s) s = nc_def_var(nc, "visit", NC_INT, 1, &level_dim, &visit);
  if (!s)
    s = text(visit, "long_name", "1 for the first level at this altitude, 2 for the second, ...");
  if (!s) s = nc_def_var(nc, "samples", NC_INT, 1, &level_dim, &samples);
  if (!s) s = text(samples, "long_name", "valid wind samples in the level");
  if (!s) s = text(samples, "units", "1");
  if (s) return fail(s, "define", "level_kind/visit/samples");
  // The trend over visits.
  int ta = -1, tv = -1, tsd = -1, tdir = -1, tk = -1, tth = -1;
  s = nc_def_var(nc, "trend_altitude", NC_DOUBLE, 1, &trend_dim, &ta);
  if (!s) s = text(ta, "units", "m");
  if (!s) s = text(ta, "standard_name", "altitude");
  if (!s) s = text(ta, "long_name", "mean altitude of the loiter levels at one altitude");
  if (!s) s = nc_def_var(nc, "trend_visits", NC_INT, 1, &trend_dim, &tv);
  if (!s) s = text(tv, "long_name", "loiter levels averaged");
  if (!s) s = nc_def_var(nc, "trend_wind_speed", NC_DOUBLE, 1, &trend_dim, &tsd);
  if (!s) s = text(tsd, "units", "m s-1");
  if (!s) s = text(tsd, "long_name", "wind speed of the mean over the visits");
  if (!s) s = nc_def_var(nc, "trend_wind_from_direction", NC_DOUBLE, 1, &trend_dim, &tdir);
  if (!s) s = text(tdir, "units", "degree");
  if (!s) s = text(tdir, "long_name", "direction of the mean wind over the visits");
  if (!s) s = nc_def_var(nc, "trend_tke", NC_DOUBLE, 1, &trend_dim, &tk);
  if (!s) s = text(tk, "units", "m2 s-2");
  if (!s) s = text(tk, "long_name", "mean turbulent kinetic energy over the visits");
  if (!s) s = nc_def_var(nc, "trend_virtual_potential_temperature", NC_DOUBLE, 1, &trend_dim, &tth);
  if (!s) s = text(tth, "units", "K");
  if (!s) s = text(tth, "long_name", "mean virtual potential temperature over the visits");
  for (int v : {ta, tsd, tdir, tk, tth}) {
    if (!s) s = nc_def_var_fill(nc, v, NC_FILL, &kNaN);
  }
  if (s) return fail(s, "define", "trend");
  // Globals.
  const std::vector<std::pair<const char*, std::string>> globals = {
      {"Conventions", "CF-1.8"},
      {"featureType", "profile"},
      {"title", "boundary-layer profile from a UAS five-hole probe (probecal)"},
      {"platform_name", prov.platform_name},
      {"flight_id", prov.flight_id},
      {"probe_name", prov.probe_name},
      {"calibration_version", prov.calibration_version},
      {"calibration_source", prov.calibration_source},
      {"corrections_applied", Join(prov.corrections_applied)},
      {"software_version", prov.software_version},
      {"history", prov.history},
      {"comment", Join(p.notes)},
      {"reynolds_stress_frame",
       "u1 along each level's mean horizontal wind, u2 horizontal to its left, u3 up; "
       "fluctuations about the level's means"}};
  for (const auto& [name, value] : globals) {
    if (int st = text(NC_GLOBAL, name, value); st) return fail(st, "global attribute");
  }
  if (int st = nc_enddef(nc); st) return fail(st, "end of definitions");
  // Data.
  std::vector<double> column(p.levels.size());
  for (std::size_t c = 0; c < LevelColumns().size(); ++c) {
    for (std::size_t i = 0; i < p.levels.size(); ++i)
      column[i] = LevelColumns()[c].value(p.levels[i]);
    if (int st = nc_put_var_double(nc, ids[c], column.data()); st) {
      return fail(st, "write", LevelColumns()[c].name);
    }
  }
  std::vector<double> tb;
  std::vector<int> kinds, visits, counts;
  for (const auto& l : p.levels) {
    tb.push_back(l.level.t0_s);
    tb.push_back(l.level.t1_s);
    kinds.push_back(static_cast<int>(l.level.kind));
    visits.push_back(l.level.visit);
    counts.push_back(static_cast<int>(l.samples));
  }
  s = nc_put_var_double(nc, bounds, tb.data());
  if (!s) s = nc_put_var_int(nc, kind, kinds.data());
  if (!s) s = nc_put_var_int(nc, visit, visits.data());
  if (!s) s = nc_put_var_int(nc, samples, counts.data());
  if (s) return fail(s, "write", "time_bounds/level_kind/visit/samples");
  std::vector<double> a(trends, kNaN), sp(trends, kNaN), dir(trends, kNaN), k(trends, kNaN),
      th(trends, kNaN);
  std::vector<int> nvis(trends, 0);
  for (std::size_t i = 0; i < p.trend.size(); ++i) {
    a[i] = p.trend[i].altitude_m;
    sp[i] = p.trend[i].speed_mps;
    dir[i] = p.trend[i].from_direction_deg;
    k[i] = p.trend[i].tke_m2_s2;
    th[i] = p.trend[i].theta_v_mean_k;
    nvis[i] = p.trend[i].visits;
  }
  s = nc_put_var_double(nc, ta, a.data());
  if (!s) s = nc_put_var_int(nc, tv, nvis.data());
  if (!s) s = nc_put_var_double(nc, tsd, sp.data());
  if (!s) s = nc_put_var_double(nc, tdir, dir.data());
  if (!s) s = nc_put_var_double(nc, tk, k.data());
  if (!s) s = nc_put_var_double(nc, tth, th.data());
  if (s) return fail(s, "write", "trend");
  return file.Commit();
}

std::string WriteProfileCsv(const profile::FlightProfile& p) {
  std::string out = "level_kind,visit,samples,time_start_unix_s,time_end_unix_s";
  for (const Column& c : LevelColumns()) {
    out += std::string(",") + c.name +
           (std::string(c.name) == "time" ? std::string("_unix_s") : std::string("_") + c.units);
  }
  for (char& ch : out) {
    if (ch == ' ') ch = '_';
  }
  out += '\n';
  char buffer[48];
  for (const auto& l : p.levels) {
    std::snprintf(buffer, sizeof buffer, "%s,%d,%zu,%.3f,%.3f",
                  std::string(profile::ToString(l.level.kind)).c_str(), l.level.visit, l.samples,
                  l.level.t0_s, l.level.t1_s);
    out += buffer;
    for (const Column& c : LevelColumns()) {
      const double v = c.value(l);
      if (std::isfinite(v)) {
        std::snprintf(buffer, sizeof buffer, ",%.10g", v);
        out += buffer;
      } else {
        out += ',';
      }
    }
    out += '\n';
  }
  return out;
}

std::string WriteSpectraCsv(const profile::FlightProfile& p, double lo, double hi,
                            const FrequencyResponse* response) {
  std::string out =
      "level,component,frequency_hz,psd_m2_s-2_Hz-1,reference_minus_five_thirds_m2_s-2_Hz-1";
  const bool gain = response != nullptr && std::isfinite(response->natural_frequency_hz) &&
                    std::isfinite(response->damping_ratio);
  if (gain) out += ",probe_power_gain_1";
  out += '\n';
  const double centre = std::sqrt(lo * hi);
  char buffer[160];
  for (std::size_t l = 0; l < p.levels.size(); ++l) {
    for (int c = 0; c < 3; ++c) {
      const auto& s = p.levels[l].spectra[static_cast<std::size_t>(c)];
      // The density at the band's centre (log-log interpolation between the bins around it).
      double anchor = kNaN;
      for (std::size_t i = 1; i < s.size(); ++i) {
        if (s.frequency_hz[i - 1] <= centre && s.frequency_hz[i] >= centre &&
            s.density[i - 1] > 0.0 && s.density[i] > 0.0) {
          const double w = std::log(centre / s.frequency_hz[i - 1]) /
                           std::log(s.frequency_hz[i] / s.frequency_hz[i - 1]);
          anchor = std::exp((1.0 - w) * std::log(s.density[i - 1]) + w * std::log(s.density[i]));
        }
      }
      for (std::size_t i = 0; i < s.size(); ++i) {
        const double f = s.frequency_hz[i];
        const double ref = anchor * std::pow(f / centre, -5.0 / 3.0);
        std::snprintf(buffer, sizeof buffer, "%zu,u%d,%.6g,%.6g,", l, c + 1, f, s.density[i]);
        out += buffer;
        if (std::isfinite(ref)) {
          std::snprintf(buffer, sizeof buffer, "%.6g", ref);
          out += buffer;
        }
        if (gain) {
          const double r = f / response->natural_frequency_hz;
          const double g = 1.0 / ((1.0 - r * r) * (1.0 - r * r) +
                                  4.0 * response->damping_ratio * response->damping_ratio * r * r);
          std::snprintf(buffer, sizeof buffer, ",%.6g", g);
          out += buffer;
        }
        out += '\n';
      }
    }
  }
  return out;
}

}  // namespace probecal::output
