// EncodeAutopilotDataFlash: an AutopilotSeries as an ArduPlane-4.2.3-like DataFlash log (layouts
// and FMTU ids as in the real 4.2.3 log center_0003.bin; REFERENCE 1.6).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <tuple>

#include "probecal/core/dataflash/gps_time.hpp"
#include "probecal/core/dataflash/writer.hpp"

namespace probecal::dataflash {
namespace {

double Clamp(double value, double low, double high, double fallback = 0.0) {
  if (!std::isfinite(value)) return fallback;
  return std::clamp(value, low, high);
}

double Wrap360(double degrees) {
  if (!std::isfinite(degrees)) return 0.0;
  double wrapped = std::fmod(degrees, 360.0);
  if (wrapped < 0.0) wrapped += 360.0;
  return wrapped;
}

std::size_t Rows(std::initializer_list<std::size_t> sizes) { return std::min(sizes); }

enum Stream { kAtt, kGps, kArsp, kBaro };

void DefineTypes(DataFlashWriter& writer, bool float_attitude) {
  const std::vector<DataFlashMessageSpec> specs = {
      {"MSG", "QZ", {"TimeUS", "Message"}, "s-", "F-"},
      {"VER",
       "QBHBBBBIZH",
       {"TimeUS", "BT", "BST", "Maj", "Min", "Pat", "FWT", "GH", "FWS", "APJ"},
       "s---------",
       "F---------"},
      float_attitude ? DataFlashMessageSpec{"ATT",
                                            "QffffffB",
                                            {"TimeUS", "DesRoll", "Roll", "DesPitch", "Pitch",
                                             "DesYaw", "Yaw", "AEKF"},
                                            "sddddhh-",
                                            "F000000-"}
                     : DataFlashMessageSpec{"ATT",
                                            "QccccCCCCB",
                                            {"TimeUS", "DesRoll", "Roll", "DesPitch", "Pitch",
                                             "DesYaw", "Yaw", "ErrRP", "ErrYaw", "AEKF"},
                                            "sddddhhdh-",
                                            "FBBBBBBBB-"},
      {"GPS",
       "QBBIHBcLLeffffB",
       {"TimeUS", "I", "Status", "GMS", "GWk", "NSats", "HDop", "Lat", "Lng", "Alt", "Spd", "GCrs",
        "VZ", "Yaw", "U"},
       "s#---SmDUmnhnh-",
       "F----0BGGB000--"},
      {"ARSP",
       "QBffcffBBfB",
       {"TimeUS", "I", "Airspeed", "DiffPress", "Temp", "RawPress", "Offset", "U", "H", "Hfp",
        "Pri"},
       "s#nPOPP----",
       "F-00B00----"},
      {"BARO",
       "QBffcfIffB",
       {"TimeUS", "I", "Alt", "Press", "Temp", "CRt", "SMS", "Offset", "GndTemp", "Health"},
       "s#mPOnsmO-",
       "F-00B0C?0-"},
  };
  for (const DataFlashMessageSpec& spec : specs) (void)writer.Define(spec);
}

void AppendGps(DataFlashWriter& writer, const flight::AutopilotGps& gps, std::size_t i, double t) {
  double week = 0.0, tow_ms = 0.0;
  if (i < gps.utc_s.size() && std::isfinite(gps.utc_s[i])) {
    if (Result<GpsWeekTime> wt = UnixToGps(gps.utc_s[i])) {
      week = wt->week;
      tow_ms = std::nearbyint(wt->time_of_week_s * 1000.0);
      if (tow_ms >= kSecondsPerWeek * 1000.0) {
        tow_ms -= kSecondsPerWeek * 1000.0;
        week += 1.0;
      }
    }
  }
  const double status = i < gps.status.size() ? Clamp(gps.status[i], 0, 255) : 3.0;
  const double vn = Clamp(gps.vn[i], -1e6, 1e6), ve = Clamp(gps.ve[i], -1e6, 1e6);
  const double course = Wrap360(std::atan2(ve, vn) * 180.0 / std::numbers::pi);
  const std::array<double, 15> values = {t,
                                         0.0,
                                         status,
                                         tow_ms,
                                         std::min(week, 65535.0),
                                         12.0,
                                         0.8,
                                         Clamp(gps.lat_deg[i], -90.0, 90.0),
                                         Clamp(gps.lon_deg[i], -180.0, 180.0),
                                         Clamp(gps.alt_m[i], -2e7, 2e7),
                                         std::hypot(vn, ve),
                                         course,
                                         gps.vd[i],
                                         0.0,
                                         1.0};
  (void)writer.Append("GPS", values);
}

}  // namespace

Status DataFlashWriteOptions::Validate() const {
  if (firmware.size() > 64 ||
      std::any_of(firmware.begin(), firmware.end(), [](char c) { return c < 0x20 || c > 0x7E; })) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DataFlashWriteOptions: firmware must be at most 64 printable characters");
  }
  return {};
}

std::string EncodeAutopilotDataFlash(const flight::AutopilotSeries& series,
                                     const DataFlashWriteOptions& options) {
  const std::string firmware =
      options.Validate() ? options.firmware : DataFlashWriteOptions{}.firmware;
  DataFlashWriter writer;
  DefineTypes(writer, options.float_attitude);

  const auto& att = series.attitude;
  const auto& gps = series.gps;
  const auto& arsp = series.airspeed;
  const auto& baro = series.baro;
  const std::size_t n_att =
      Rows({att.time_s.size(), att.roll_deg.size(), att.pitch_deg.size(), att.yaw_deg.size()});
  const std::size_t n_gps = Rows({gps.time_s.size(), gps.lat_deg.size(), gps.lon_deg.size(),
                                  gps.alt_m.size(), gps.vn.size(), gps.ve.size(), gps.vd.size()});
  const std::size_t n_arsp =
      Rows({arsp.time_s.size(), arsp.airspeed_mps.size(), arsp.diff_pressure_pa.size()});
  const std::size_t n_baro = Rows({baro.time_s.size(), baro.pressure_pa.size(),
                                   baro.altitude_m.size(), baro.temperature_k.size()});

  std::vector<std::tuple<double, int, std::size_t>> order;  // time, stream, row
  order.reserve(n_att + n_gps + n_arsp + n_baro);
  const auto add = [&](const std::vector<double>& times, std::size_t n, int stream) {
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(times[i]) && times[i] >= 0.0) order.emplace_back(times[i], stream, i);
    }
  };
  add(att.time_s, n_att, kAtt);
  add(gps.time_s, n_gps, kGps);
  add(arsp.time_s, n_arsp, kArsp);
  add(baro.time_s, n_baro, kBaro);
  std::sort(order.begin(), order.end());  // by time, then stream, then row

  const double t0 = order.empty() ? 0.0 : std::get<0>(order.front());
  const std::string texts[] = {firmware};
  (void)writer.Append("MSG", std::array<double, 1>{t0}, texts);
  (void)writer.Append("VER", std::array<double, 9>{t0, 0, 0, 4, 2, 3, 255, 0, 0}, texts);

  for (const auto& [t, stream, i] : order) {
    switch (stream) {
      case kAtt: {
        const double roll = Clamp(att.roll_deg[i], -327.0, 327.0);
        const double pitch = Clamp(att.pitch_deg[i], -327.0, 327.0);
        const double yaw = Wrap360(att.yaw_deg[i]);
        if (options.float_attitude) {
          (void)writer.Append("ATT",
                              std::array<double, 8>{t, roll, roll, pitch, pitch, yaw, yaw, 3});
        } else {
          (void)writer.Append(
              "ATT", std::array<double, 10>{t, roll, roll, pitch, pitch, yaw, yaw, 0, 0, 3});
        }
        break;
      }
      case kGps:
        AppendGps(writer, gps, i, t);
        break;
      case kArsp: {
        const double diff = arsp.diff_pressure_pa[i];
        (void)writer.Append("ARSP", std::array<double, 11>{t, 0, arsp.airspeed_mps[i], diff, 25.0,
                                                           diff, 0.0, 1, 1, 0, 1});
        break;
      }
      case kBaro: {
        const double temp_c = Clamp(baro.temperature_k[i] - 273.15, -300.0, 300.0);
        (void)writer.Append(
            "BARO", std::array<double, 10>{t, 0, baro.altitude_m[i], baro.pressure_pa[i], temp_c,
                                           0.0, t, 0.0, temp_c, 1});
        break;
      }
    }
  }
  return writer.bytes();
}

}  // namespace probecal::dataflash
