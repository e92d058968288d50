#include "probecal/core/ulog/ulog_autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace probecal::ulog {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kCelsiusToKelvin = 273.15;
// sensor_combined: a relative timestamp of 0x7fffffff marks the sensor's values as invalid.
constexpr double kRelativeTimestampInvalid = 2147483647.0;
constexpr double kDiffPressureMatchS = 0.1;

// The message `name` with the lowest instance that has rows (FlightLog::Find lives in the logs
// area; this reader needs only this much of it).
const logs::LogMessage* Topic(const logs::FlightLog& log, const std::string& name) {
  const logs::LogMessage* best = nullptr;
  for (const auto& message : log.messages) {
    if (message.name != name || message.rows() == 0) continue;
    if (best == nullptr || message.instance < best->instance) best = &message;
  }
  return best;
}

// A numeric column with one value per row, or nullptr.
const std::vector<double>* Column(const logs::LogMessage& message, const std::string& name) {
  for (const auto& column : message.columns) {
    if (column.name == name && !column.is_text && column.values.size() == message.rows()) {
      return &column.values;
    }
  }
  return nullptr;
}

double At(const std::vector<double>* column, std::size_t i, double scale = 1.0) {
  return column == nullptr ? kNaN : (*column)[i] * scale;
}

void ExtractAttitude(const logs::LogMessage& topic, flight::AutopilotAttitude* out) {
  const auto* qw = Column(topic, "q[0]");
  const auto* qx = Column(topic, "q[1]");
  const auto* qy = Column(topic, "q[2]");
  const auto* qz = Column(topic, "q[3]");
  const bool has_q = qw && qx && qy && qz;
  const auto* roll = Column(topic, "roll");
  const auto* pitch = Column(topic, "pitch");
  const auto* yaw = Column(topic, "yaw");
  if (!has_q && !(roll && pitch && yaw)) return;
  for (std::size_t i = 0; i < topic.rows(); ++i) {
    double phi = kNaN, theta = kNaN, psi = kNaN;
    if (has_q) {
      double w = (*qw)[i], x = (*qx)[i], y = (*qy)[i], z = (*qz)[i];
      const double norm = std::sqrt(w * w + x * x + y * y + z * z);
      if (std::isfinite(norm) && norm > 1e-6) {
        w /= norm, x /= norm, y /= norm, z /= norm;
        phi = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
        theta = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
        psi = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
      }
    } else {
      phi = (*roll)[i], theta = (*pitch)[i], psi = (*yaw)[i];
    }
    double yaw_deg = psi * kRadToDeg;
    if (yaw_deg < 0.0) yaw_deg += 360.0;
    if (yaw_deg >= 360.0) yaw_deg -= 360.0;
    out->time_s.push_back(topic.time_s[i]);
    out->roll_deg.push_back(phi * kRadToDeg);
    out->pitch_deg.push_back(theta * kRadToDeg);
    out->yaw_deg.push_back(yaw_deg);
  }
}

void ExtractGps(const logs::LogMessage& topic, flight::AutopilotSeries* series) {
  const bool degrees = Column(topic, "latitude_deg") != nullptr;
  const auto* lat = degrees ? Column(topic, "latitude_deg") : Column(topic, "lat");
  const auto* lon = degrees ? Column(topic, "longitude_deg") : Column(topic, "lon");
  const double angle_scale = degrees ? 1.0 : 1e-7;
  const bool metres = Column(topic, "altitude_msl_m") != nullptr;
  const auto* alt = metres ? Column(topic, "altitude_msl_m") : Column(topic, "alt");
  const double alt_scale = metres ? 1.0 : 1e-3;
  const auto* vn = Column(topic, "vel_n_m_s");
  const auto* ve = Column(topic, "vel_e_m_s");
  const auto* vd = Column(topic, "vel_d_m_s");
  const auto* fix = Column(topic, "fix_type");
  const auto* utc = Column(topic, "time_utc_usec");
  const auto* stamp = Column(topic, "timestamp");
  const auto* relative = Column(topic, "timestamp_time_relative");
  flight::AutopilotGps& out = series->gps;
  for (std::size_t i = 0; i < topic.rows(); ++i) {
    const double utc_us = At(utc, i);
    const double utc_s = utc_us > 0.0 ? utc_us * 1e-6 : kNaN;
    const double status = At(fix, i);
    out.time_s.push_back(topic.time_s[i]);
    out.lat_deg.push_back(At(lat, i, angle_scale));
    out.lon_deg.push_back(At(lon, i, angle_scale));
    out.alt_m.push_back(At(alt, i, alt_scale));
    out.vn.push_back(At(vn, i));
    out.ve.push_back(At(ve, i));
    out.vd.push_back(At(vd, i));
    out.utc_s.push_back(utc_s);
    // fix_type is a uint8_t in every PX4 layout; anything else (a damaged definition) is 0.
    out.status.push_back(status >= 0.0 && status <= 255.0 ? static_cast<int>(status) : 0);
    if (!series->utc_minus_boot_s && std::isfinite(utc_s) && std::isfinite(status) &&
        status >= 2.0) {
      // timestamp + timestamp_time_relative is the boot time of the UTC value (PX4 msg docs).
      const double boot_us =
          stamp ? (*stamp)[i] + (relative ? (*relative)[i] : 0.0) : topic.time_s[i] * 1e6;
      series->utc_minus_boot_s = utc_s - boot_us * 1e-6;
    }
  }
}

// The nearest row of `times` (sorted) to `t` within `window`, or -1.
long Nearest(const std::vector<double>& times, double t, double window) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  long best = -1;
  double best_distance = window;
  for (auto candidate : {it, it == times.begin() ? it : it - 1}) {
    if (candidate == times.end()) continue;
    const double distance = std::fabs(*candidate - t);
    if (distance <= best_distance) {
      best_distance = distance;
      best = static_cast<long>(candidate - times.begin());
    }
  }
  return best;
}

void ExtractAirspeed(const logs::FlightLog& log, flight::AutopilotAirspeed* out) {
  const logs::LogMessage* topic = Topic(log, "airspeed");
  if (topic == nullptr) topic = Topic(log, "airspeed_validated");
  if (topic == nullptr) return;
  const auto* speed = Column(*topic, "indicated_airspeed_m_s");
  if (speed == nullptr) speed = Column(*topic, "true_airspeed_m_s");
  if (speed == nullptr) return;
  const auto* own_dp = Column(*topic, "differential_pressure_filtered_pa");
  const logs::LogMessage* dp_topic = own_dp ? nullptr : Topic(log, "differential_pressure");
  const std::vector<double>* dp = nullptr;
  if (dp_topic != nullptr) {
    for (const char* name : {"differential_pressure_filtered_pa", "differential_pressure_pa",
                             "differential_pressure_raw_pa"}) {
      if ((dp = Column(*dp_topic, name)) != nullptr) break;
    }
  }
  const bool dp_sorted = dp && std::is_sorted(dp_topic->time_s.begin(), dp_topic->time_s.end());
  for (std::size_t i = 0; i < topic->rows(); ++i) {
    const double t = topic->time_s[i];
    double pressure = At(own_dp, i);
    if (dp_sorted) {
      const long j = Nearest(dp_topic->time_s, t, kDiffPressureMatchS);
      pressure = j < 0 ? kNaN : (*dp)[static_cast<std::size_t>(j)];
    }
    out->time_s.push_back(t);
    out->airspeed_mps.push_back((*speed)[i]);
    out->diff_pressure_pa.push_back(pressure);
  }
}

void ExtractBaro(const logs::FlightLog& log, flight::AutopilotBaro* out) {
  if (const logs::LogMessage* air = Topic(log, "vehicle_air_data")) {
    const auto* pressure = Column(*air, "baro_pressure_pa");
    const auto* altitude = Column(*air, "baro_alt_meter");
    const auto* temperature = Column(*air, "baro_temp_celcius");
    if (pressure || altitude) {
      for (std::size_t i = 0; i < air->rows(); ++i) {
        out->time_s.push_back(air->time_s[i]);
        out->pressure_pa.push_back(At(pressure, i));
        out->altitude_m.push_back(At(altitude, i));
        out->temperature_k.push_back(At(temperature, i) + kCelsiusToKelvin);
      }
      return;
    }
  }
  const logs::LogMessage* combined = Topic(log, "sensor_combined");
  if (combined == nullptr) return;
  const auto* altitude = Column(*combined, "baro_alt_meter");
  if (altitude == nullptr) return;
  const auto* temperature = Column(*combined, "baro_temp_celcius");
  const auto* pressure_mbar = Column(*combined, "baro_pres_mbar");
  const auto* relative = Column(*combined, "baro_timestamp_relative");
  double last_time_s = kNaN;
  for (std::size_t i = 0; i < combined->rows(); ++i) {
    const double offset_us = At(relative, i);
    if (offset_us == kRelativeTimestampInvalid) continue;
    const double t = combined->time_s[i] + (std::isfinite(offset_us) ? offset_us * 1e-6 : 0.0);
    if (t == last_time_s) continue;  // the same baro sample again at the IMU rate
    last_time_s = t;
    out->time_s.push_back(t);
    out->pressure_pa.push_back(At(pressure_mbar, i, 100.0));
    out->altitude_m.push_back((*altitude)[i]);
    out->temperature_k.push_back(At(temperature, i) + kCelsiusToKelvin);
  }
}

}  // namespace

Result<flight::AutopilotSeries> ExtractAutopilotFromUlog(const logs::FlightLog& log) {
  if (log.format != "ulog") {
    return MakeError(
        ErrorCode::kInvalidArgument,
        "ExtractAutopilotFromUlog: the log's format is '" + log.format + "', not 'ulog'");
  }
  flight::AutopilotSeries series;
  if (const logs::LogMessage* attitude = Topic(log, "vehicle_attitude")) {
    ExtractAttitude(*attitude, &series.attitude);
  }
  const logs::LogMessage* gps = Topic(log, "vehicle_gps_position");
  if (gps == nullptr) gps = Topic(log, "sensor_gps");
  if (gps != nullptr) ExtractGps(*gps, &series);
  ExtractAirspeed(log, &series.airspeed);
  ExtractBaro(log, &series.baro);
  if (series.attitude.time_s.empty() && series.gps.time_s.empty() &&
      series.airspeed.time_s.empty() && series.baro.time_s.empty()) {
    return MakeError(ErrorCode::kUnsupported,
                     "the ULog holds none of vehicle_attitude, vehicle_gps_position / sensor_gps, "
                     "airspeed / airspeed_validated, vehicle_air_data / sensor_combined with data");
  }
  return series;
}

}  // namespace probecal::ulog
