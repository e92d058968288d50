// The sensor streams of a UAS flight, each on its own sensor's clock, as the readers return them
// and the writers (and the synthetic flight) take them. Structure of arrays, SI units unless a
// name says otherwise (angles in degrees where the instruments log degrees).
//
// Sign and frame conventions, once for the whole flight pipeline:
//   - navigation frame NED (north, east, down); body frame x forward, y starboard, z down;
//   - attitude as 3-2-1 Euler angles yaw (psi), pitch (theta), roll (phi) of body w.r.t. NED;
//   - body angular rates p, q, r about body x, y, z (rad/s);
//   - the wind U and the INS velocity U_S are velocities w.r.t. the ground; U_r = U_S - U is the
//     velocity of the probe relative to the air (flow_angles.hpp);
//   - the outputs (wind.hpp, NetCDF) are ENU: eastward, northward, upward.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace probecal::flight {

// The five-hole-probe DAQ: hole pressures against the transducers' common reference (Pa).
// Hole names as in apply_calibration.hpp (centre = P1, right/left = yaw pair, down/up = pitch
// pair).
struct ProbeDaqSeries {
  std::vector<double> time_s;                         // DAQ clock, seconds
  std::vector<double> centre, right, left, down, up;  // Pa
  std::vector<double> reference_pa;  // optional (empty): absolute pressure of the reference side
  [[nodiscard]] std::size_t size() const { return time_s.size(); }
};

// An INS such as the VectorNav VN-300.
struct InsSeries {
  std::vector<double> time_s;      // INS clock (TimeStartup), seconds
  std::vector<double> gps_time_s;  // optional (empty): seconds since 1980-01-06 (TimeGps)
  std::vector<double> yaw_deg, pitch_deg, roll_deg;
  std::vector<double> p_rad_s, q_rad_s, r_rad_s;  // body angular rates
  std::vector<double> lat_deg, lon_deg, alt_m;    // WGS84, altitude above the ellipsoid
  std::vector<double> vn, ve, vd;                 // m/s, NED
  std::vector<std::uint16_t> ins_status;          // optional (empty): VN InsStatus word
  [[nodiscard]] std::size_t size() const { return time_s.size(); }
};

// What the pipeline takes from an autopilot log (ArduPilot DataFlash, PX4 ULog). Each message
// type keeps its own rows and times (seconds since boot).
struct AutopilotAttitude {
  std::vector<double> time_s, roll_deg, pitch_deg, yaw_deg;
};
struct AutopilotGps {
  std::vector<double> time_s, lat_deg, lon_deg, alt_m;  // alt above MSL
  std::vector<double> vn, ve, vd;                       // m/s NED (from Spd, GCrs, VZ)
  std::vector<double> utc_s;  // Unix seconds of the fix (NaN without a GPS week)
  std::vector<int> status;    // 0 no GPS, 1 no fix, 2 2D, 3 3D, ...
};
struct AutopilotAirspeed {
  std::vector<double> time_s, airspeed_mps, diff_pressure_pa;
};
struct AutopilotBaro {
  std::vector<double> time_s, pressure_pa, altitude_m, temperature_k;
};
struct AutopilotSeries {
  AutopilotAttitude attitude;
  AutopilotGps gps;
  AutopilotAirspeed airspeed;
  AutopilotBaro baro;
  // UTC (Unix seconds) minus time since boot, from the first GPS record with a week > 0.
  std::optional<double> utc_minus_boot_s;
};

// A PTU sonde such as the iMet-XQ/XQ2 (1 Hz).
struct PtuSeries {
  std::vector<double> time_unix_s;  // from the sonde's GPS date and time
  std::vector<double> pressure_pa, temperature_k, relative_humidity_pct;
  std::vector<double> humidity_sensor_temperature_k;  // optional (empty)
  std::vector<double> lat_deg, lon_deg, alt_m;
  std::vector<int> satellites;
  [[nodiscard]] std::size_t size() const { return time_unix_s.size(); }
};

// A ground-reference sonic anemometer: wind ENU (u eastward, v northward, w upward), m/s.
struct SonicSeries {
  std::vector<double> time_unix_s;
  std::vector<double> u, v, w;
  std::vector<double> temperature_k;  // optional (empty): sonic temperature
  [[nodiscard]] std::size_t size() const { return time_unix_s.size(); }
};

// The wind product on the common output time base (one row per output sample).
struct WindSeries {
  std::vector<double> time_unix_s;
  std::vector<double> lat_deg, lon_deg, altitude_m;
  std::vector<double> eastward, northward, upward;  // wind, m/s
  std::vector<double> speed, from_direction_deg;    // horizontal speed; where it comes from
  std::vector<double> air_temperature_k, relative_humidity_pct, air_pressure_pa;  // NaN if absent
  std::vector<double> roll_deg, pitch_deg, yaw_deg;  // platform attitude (after corrections)
  std::vector<double> airspeed_mps, alpha_deg, beta_deg;
  std::vector<std::uint32_t> flags;  // ApplyFlag bits of the probe solution
  [[nodiscard]] std::size_t size() const { return time_unix_s.size(); }
};

// What produced a WindSeries: written into the global attributes of the output files.
struct WindProvenance {
  std::string probe_name;
  std::string calibration_version;               // e.g. "3" or the file's calibration id
  std::string calibration_source;                // file path or "database:PATH"
  std::vector<std::string> corrections_applied;  // e.g. "time alignment", "bias correction"
  std::string software_version;
  std::string flight_id;
  std::string platform_name;
  std::string history;  // the command line
};

}  // namespace probecal::flight
