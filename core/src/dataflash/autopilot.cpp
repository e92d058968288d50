#include "probecal/core/dataflash/autopilot.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "probecal/core/dataflash/gps_time.hpp"

namespace probecal::dataflash {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kCelsiusToKelvin = 273.15;

Result<const logs::LogColumn*> Need(const logs::LogMessage& message, const char* column) {
  const logs::LogColumn* found = message.Find(column);
  if (found == nullptr || found->is_text) {
    return MakeError(ErrorCode::kParse,
                     "DataFlash " + message.name + ": no numeric column '" + column + "'");
  }
  return found;
}

const logs::LogMessage* PrimaryGps(const logs::FlightLog& log) {
  const logs::LogMessage* lowest = nullptr;
  const logs::LogMessage* in_use = nullptr;
  for (const logs::LogMessage& message : log.messages) {
    if (message.name != "GPS") continue;
    if (lowest == nullptr || message.instance < lowest->instance) lowest = &message;
    const logs::LogColumn* u = message.Find("U");
    bool used = false;
    if (u != nullptr && !u->is_text) {
      for (const double value : u->values) used = used || value == 1.0;
    }
    if (used && (in_use == nullptr || message.instance < in_use->instance)) in_use = &message;
  }
  return in_use != nullptr ? in_use : lowest;
}

Status ExtractAttitude(const logs::LogMessage& att, flight::AutopilotAttitude& out) {
  auto roll = Need(att, "Roll");
  auto pitch = Need(att, "Pitch");
  auto yaw = Need(att, "Yaw");
  if (!roll) return std::unexpected(roll.error());
  if (!pitch) return std::unexpected(pitch.error());
  if (!yaw) return std::unexpected(yaw.error());
  out.time_s = att.time_s;
  out.roll_deg = (*roll)->values;
  out.pitch_deg = (*pitch)->values;
  out.yaw_deg = (*yaw)->values;
  return {};
}

Status ExtractGps(const logs::LogMessage& gps, flight::AutopilotSeries& series) {
  const bool legacy = gps.Find("Week") != nullptr && gps.Find("TimeMS") != nullptr;
  const char* names[] = {"Status",
                         "Lat",
                         "Lng",
                         "Alt",
                         "Spd",
                         "GCrs",
                         "VZ",
                         legacy ? "TimeMS" : "GMS",
                         legacy ? "Week" : "GWk"};
  const logs::LogColumn* c[9];
  for (int k = 0; k < 9; ++k) {
    auto column = Need(gps, names[k]);
    if (!column) return std::unexpected(column.error());
    c[k] = *column;
  }
  const double tow_to_s = (!legacy && c[7]->unit == "s") ? 1.0 : 1e-3;
  flight::AutopilotGps& out = series.gps;
  const std::size_t n = gps.rows();
  out.time_s = gps.time_s;
  out.lat_deg = c[1]->values;
  out.lon_deg = c[2]->values;
  out.alt_m = c[3]->values;
  out.vn.resize(n);
  out.ve.resize(n);
  out.vd = c[6]->values;
  out.utc_s.resize(n);
  out.status.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double course = c[5]->values[i] * std::numbers::pi / 180.0;
    out.vn[i] = c[4]->values[i] * std::cos(course);
    out.ve[i] = c[4]->values[i] * std::sin(course);
    const double status = c[0]->values[i];
    out.status[i] = status >= 0.0 && status <= 255.0 ? static_cast<int>(status) : 0;
    const double week = c[8]->values[i];
    Result<double> utc = week >= 0.0 && week < 65536.0  // false for NaN
                             ? GpsToUnixSeconds(static_cast<int>(week), c[7]->values[i] * tow_to_s)
                             : Result<double>(std::unexpected(Error{}));
    out.utc_s[i] = utc ? *utc : kNaN;
    if (utc && !series.utc_minus_boot_s && std::isfinite(gps.time_s[i])) {
      series.utc_minus_boot_s = *utc - gps.time_s[i];
    }
  }
  return {};
}

}  // namespace

Result<flight::AutopilotSeries> ExtractAutopilot(const logs::FlightLog& log) {
  const logs::LogMessage* att = log.Find("ATT");
  const logs::LogMessage* gps = PrimaryGps(log);
  if (att == nullptr && gps == nullptr) {
    return MakeError(ErrorCode::kParse,
                     "DataFlash log has neither ATT nor GPS messages: no attitude and no position");
  }
  flight::AutopilotSeries series;
  if (att != nullptr) {
    if (Status s = ExtractAttitude(*att, series.attitude); !s) return std::unexpected(s.error());
  }
  if (gps != nullptr) {
    if (Status s = ExtractGps(*gps, series); !s) return std::unexpected(s.error());
  }
  if (const logs::LogMessage* arsp = log.Find("ARSP")) {
    auto speed = Need(*arsp, "Airspeed");
    auto diff = Need(*arsp, "DiffPress");
    if (!speed) return std::unexpected(speed.error());
    if (!diff) return std::unexpected(diff.error());
    series.airspeed.time_s = arsp->time_s;
    series.airspeed.airspeed_mps = (*speed)->values;
    series.airspeed.diff_pressure_pa = (*diff)->values;
  }
  if (const logs::LogMessage* baro = log.Find("BARO")) {
    auto press = Need(*baro, "Press");
    auto alt = Need(*baro, "Alt");
    auto temp = Need(*baro, "Temp");
    if (!press) return std::unexpected(press.error());
    if (!alt) return std::unexpected(alt.error());
    if (!temp) return std::unexpected(temp.error());
    series.baro.time_s = baro->time_s;
    series.baro.pressure_pa = (*press)->values;
    series.baro.altitude_m = (*alt)->values;
    series.baro.temperature_k = (*temp)->values;
    for (double& t : series.baro.temperature_k) t += kCelsiusToKelvin;
  }
  return series;
}

}  // namespace probecal::dataflash
