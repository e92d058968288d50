// The autopilot series (attitude, GPS, airspeed, barometer) of a PX4 ULog read by ReadULog, in the
// shared flight::AutopilotSeries shape the flight pipeline takes from either autopilot.
//
// Topics and fields (the lowest multi_id with data; names checked on PX4 logs from 2016 to 2022):
//   attitude  vehicle_attitude q[0..3] = (w, x, y, z), body -> NED, normalised, converted to 3-2-1
//             Euler angles in degrees; yaw wrapped to [0, 360) as DataFlash ATT. Logs without q
//             but with roll/pitch/yaw (rad) use those.
//   gps       vehicle_gps_position, else sensor_gps: lat/lon int32 1e-7 deg or latitude_deg /
//             longitude_deg (double, PX4 >= 1.14); alt int32 mm or altitude_msl_m; vel_n/e/d_m_s;
//             status = fix_type (0-1 no fix, 2 2D, 3 3D, 4 DGPS, 5 RTK float, 6 RTK fixed);
//             utc_s = time_utc_usec * 1e-6 (NaN when 0).
//             utc_minus_boot_s = utc_s - (timestamp + timestamp_time_relative) of the first record
//             with fix_type >= 2 and a UTC time.
//   airspeed  airspeed (indicated_airspeed_m_s, else true_airspeed_m_s), else airspeed_validated;
//             diff_pressure_pa from the airspeed topic's differential_pressure_filtered_pa (2017
//             layouts) or else the nearest differential_pressure sample within 0.1 s; NaN without.
//   baro      vehicle_air_data (baro_pressure_pa, baro_alt_meter, baro_temp_celcius -> K), else the
//             barometer part of the old sensor_combined (baro_alt_meter, baro_temp_celcius at
//             timestamp + baro_timestamp_relative, one row per new baro sample; pressure from
//             baro_pres_mbar when logged, else NaN).
#pragma once

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::ulog {

// Errors: a log whose format is not "ulog" (kInvalidArgument); a log with none of the four
// groups above (kUnsupported). Groups that are missing stay empty.
Result<flight::AutopilotSeries> ExtractAutopilotFromUlog(const logs::FlightLog& log);

}  // namespace probecal::ulog
