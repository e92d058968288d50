// Options of the synthetic flight (SimulateFlight, synthetic_flight.hpp): the trajectory, the wind
// field, the airframe and its probe, the atmosphere, every sensor with its own rate and clock, and
// the biases of paper 000 (Eqs. 7-11) to inject. Every struct validates itself with messages that
// name the field ("trajectory.radius_m must be > 0"), and ParseSimulationOptions reads the same
// options from a scenario file:
//     {"format": "probecal.flight-simulation", "version": 1, "duration_s": 600, "seed": 7,
//      "trajectory": {"kind": "orbit", ...}, "wind": {..., "turbulence": {...}}, ...}
// (resources/flights/*.json). Every member is optional and keeps the default below; unknown
// members are errors. Heights are above ground level (AGL) unless a name says MSL.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "probecal/core/coefficients.hpp"
#include "probecal/core/error.hpp"

namespace probecal::sim {

enum class TrajectoryKind { kOrbit, kSpiral, kRacetrack, kSteppedOrbits };
enum class TurnDirection { kClockwise, kCounterClockwise };  // seen from above

struct AltitudeLevel {
  double altitude_agl_m = 50.0;
  double dwell_s = 60.0;  // time spent at the level before climbing (or descending) to the next
};

// A change of the commanded airspeed at time_s (since the start), ramped in smoothly over the
// trajectory's airspeed_ramp_s. Airspeed changes are what ties the probe's clock to the
// autopilot's when nothing else varies (a laminar orbit repeats every lap).
struct AirspeedChange {
  double time_s = 0.0;
  double airspeed_mps = 18.0;
};

struct TrajectoryOptions {
  TrajectoryKind kind = TrajectoryKind::kOrbit;
  double centre_lat_deg = 36.064;  // orbit (racetrack) centre; the NED origin
  double centre_lon_deg = -97.212;
  double ground_altitude_msl_m = 335.0;
  double geoid_undulation_m = 0.0;  // ellipsoid minus MSL height (the INS logs ellipsoid heights)
  double airspeed_mps = 18.0;       // commanded true airspeed
  double radius_m = 80.0;           // orbit and spiral radius; racetrack turn radius
  TurnDirection turn = TurnDirection::kCounterClockwise;
  double start_bearing_deg = 180.0;  // bearing of the start point from the centre (orbits)
  double altitude_agl_m = 50.0;      // orbit and racetrack
  // Spiral: up from spiral_bottom to spiral_top at climb_rate and back down, repeated.
  double spiral_bottom_agl_m = 30.0;
  double spiral_top_agl_m = 200.0;
  // Racetrack: two straight legs joined by half circles of radius_m, centred on the centre.
  double leg_length_m = 400.0;
  double leg_heading_deg = 0.0;    // track of the first leg
  double curvature_ramp_m = 30.0;  // roll-in/roll-out length (curvature ramps smoothly)
  // Stepped orbits: the levels in order (each dwelt at, then climb or descend to the next).
  std::vector<AltitudeLevel> levels;
  double climb_rate_mps = 1.5;  // spiral and stepped-orbit climbs and descents
  double climb_ramp_s = 3.0;    // time to reach the climb rate (vertical speed ramps smoothly)
  std::vector<AirspeedChange> airspeed_changes;  // in time order; empty: constant airspeed
  double airspeed_ramp_s = 4.0;

  // The commanded airspeed at time t (smoothstep ramps between the changes).
  [[nodiscard]] double AirspeedAt(double t) const;

  [[nodiscard]] Status Validate() const;
};

enum class ShearProfile { kLinear, kPowerLaw };

// Turbulence: random Fourier modes with a von Karman spectrum (-5/3 inertial range), frozen and
// advected by the mean wind at the reference height, with the requested variances and u-w
// covariance in the mean-wind frame (u1 downwind, u2 crosswind to the left, u3 up). The spectra
// along the flight follow -5/3 from k L ~ 5 up to about a tenth of 2 pi / min_wavelength (they
// steepen towards the smallest eddy); airspeed / min_wavelength must stay below 0.4 times the
// INS (internal) rate. Cost: one cosine per mode per 200 Hz sample.
struct TurbulenceOptions {
  bool enabled = false;  // "laminar" by default
  double sigma_u_mps = 1.0;
  double sigma_v_mps = 0.8;
  double sigma_w_mps = 0.6;
  double uw_covariance_m2_s2 = -0.15;  // <u1 u3>, negative in a surface layer
  double integral_length_m = 40.0;     // L of the von Karman spectrum
  double min_wavelength_m = 0.25;      // smallest eddy represented
  int shells = 64;                     // wavenumber shells (log-spaced)
  int directions_per_shell = 12;       // directions per shell (evenly spread)

  [[nodiscard]] Status Validate() const;
};

struct WindOptions {
  double speed_mps = 5.0;             // mean horizontal speed at the reference height
  double from_direction_deg = 200.0;  // where the wind comes from (0 = north, 90 = east)
  double reference_height_m = 50.0;
  ShearProfile shear = ShearProfile::kLinear;
  double shear_per_s = 0.0;        // linear: dU/dz (1/s)
  double shear_exponent = 0.14;    // power law: U = U_ref (z / z_ref)^exponent
  double veer_deg_per_m = 0.0;     // from-direction change with height (clockwise > 0)
  double mean_vertical_mps = 0.0;  // upward
  TurbulenceOptions turbulence;

  [[nodiscard]] Status Validate() const;
};

struct AircraftOptions {
  double trim_alpha_deg = 3.0;
  double gust_response_s = 1.5;  // first-order lag of the airframe's response to the wind
  std::array<double, 3> lever_arm_m{0.6, 0.0, -0.05};  // CG -> probe tip, body axes
  // Probe axes w.r.t. body axes, 3-2-1 (yaw, pitch, roll), degrees.
  double probe_roll_deg = 0.0;
  double probe_pitch_deg = 0.0;
  double probe_yaw_deg = 0.0;

  [[nodiscard]] Status Validate() const;
};

// Absolute hole pressures (Pa) for the flow angles (deg), dynamic pressure q and static ps (Pa).
using ProbeModel =
    std::function<HolePressures(double alpha_deg, double beta_deg, double q_pa, double ps_pa)>;

struct ProbeOptions {
  ProbeModel model;  // empty: HemisphereProbeModel(hole_angle_deg)
  double hole_angle_deg = 45.0;

  [[nodiscard]] Status Validate() const;
};

// Standard-atmosphere profile above the ground: T = T0 - lapse * z, hydrostatic P.
struct AtmosphereOptions {
  double ground_pressure_pa = 97000.0;
  double ground_temperature_k = 298.15;
  double lapse_rate_k_per_m = 0.0065;
  double relative_humidity_pct = 60.0;
  double humidity_gradient_pct_per_m = 0.0;  // clamped to 0..100 %

  [[nodiscard]] Status Validate() const;
};

// A sensor clock. Boot clocks (DAQ, INS startup time, autopilot) read `offset_s` at the flight's
// start; UTC clocks (PTU, sonic) read true UTC + `offset_s` there. Both run at 1 + drift_ppm 1e-6.
struct ClockOptions {
  double offset_s = 0.0;
  double drift_ppm = 0.0;

  [[nodiscard]] Status Validate(const std::string& path) const;
};

struct ProbeDaqOptions {
  double rate_hz = 1000.0;
  ClockOptions clock{12.5, 0.0};
  double noise_pa = 0.5;         // transducer noise, per hole
  double pneumatic_lag_s = 0.0;  // first-order tubing lag (0: none)
  [[nodiscard]] Status Validate() const;
};

struct InsOptions {
  double rate_hz = 200.0;  // also the rate of the truth and of the internal state
  ClockOptions clock{41.0, 0.0};
  // Packets carry the INS's GPS time (VN-300 TimeGps); false: TimeStartup only, as an INS
  // without GPS time output (or a configuration that leaves the field out) writes them.
  bool gps_time = true;
  double velocity_noise_mps = 0.05;
  double pitch_roll_noise_deg = 0.1;
  double heading_noise_deg = 0.3;
  double rate_noise_rad_s = 0.002;
  double position_noise_m = 0.3;
  [[nodiscard]] Status Validate() const;
};

// How the autopilot's logged airspeed (ARSP) follows the true airspeed.
//   kReadPeriodMean  ArduPilot 4.x (../shared/REFERENCE.md section 12): at each read
//   (airspeed_rate_hz)
//                    the driver returns the mean of the differential pressures sampled since the
//                    previous read (airspeed_sensor_rate_hz), so the record is about half a read
//                    period late; the row is stamped at the read and logs the unfiltered airspeed
//   kInstantaneous   the airspeed at the record's time stamp (an ideal sensor)
// Either way the pressure first passes a first-order lag of airspeed_lag_s (tubing; 0.3 s is
// the IIR older firmware logged), a stress case up to 0.5 s.
enum class AirspeedModel { kReadPeriodMean, kInstantaneous };
std::string_view ToString(AirspeedModel m);  // "read-period-mean" | "instantaneous"

struct AutopilotOptions {
  ClockOptions clock{95.0, 0.0};
  double attitude_rate_hz = 50.0;
  double gps_rate_hz = 5.0;  // 5 or 10; fixes fall on whole multiples of 1/rate of UTC
  // Each GPS record is stamped (TimeUS) this long after its fix, uniformly at random within
  // [min, max] (receiver output and driver latency); its GMS/GWk are those of the fix.
  double gps_latency_min_s = 0.0;
  double gps_latency_max_s = 0.004;
  double airspeed_rate_hz = 10.0;
  // The differential-pressure sensor's own conversions (ArduPilot's MS4525/SDP3X timer: 50 Hz,
  // on the boot clock, at a random phase). The reads run in the main loop, which follows the
  // IMU's clock: their interval differs from 1/airspeed_rate_hz by up to airspeed_read_rate_error
  // (a fraction, drawn per flight) and each read jitters by up to +-airspeed_read_jitter_s.
  double airspeed_sensor_rate_hz = 50.0;
  double airspeed_read_rate_error = 0.01;
  double airspeed_read_jitter_s = 0.001;
  AirspeedModel airspeed_model = AirspeedModel::kReadPeriodMean;
  double baro_rate_hz = 10.0;
  double airspeed_lag_s = 0.0;
  // The pitot this far behind the probe tip (m): it sees the airspeed the tip saw distance /
  // airspeed earlier (a wing or fuselage pitot; gusts reach the nose first).
  double pitot_behind_probe_m = 0.35;
  double attitude_noise_deg = 0.3;
  double gps_velocity_noise_mps = 0.1;
  double gps_position_noise_m = 0.5;
  // Per record: an MS4525DO (0.84 Pa a count, ~1.5 Pa rms a reading) averaged over the ~10
  // readings of a 10 Hz read is ~0.5 Pa, 0.03 m/s at 18 m/s; 0.05 allows for quantisation.
  double airspeed_noise_mps = 0.05;
  double baro_noise_pa = 3.0;
  [[nodiscard]] Status Validate() const;
};

struct PtuOptions {
  double rate_hz = 1.0;
  ClockOptions clock{0.0, 0.0};  // UTC clock: the stamps are floor(true UTC + offset)
  double sample_phase_s = 0.37;  // first sample this long after the start
  double temperature_response_s = 2.0;
  double humidity_response_s = 6.0;
  double pressure_noise_pa = 2.0;
  double temperature_noise_k = 0.02;
  double humidity_noise_pct = 0.2;
  int satellites = 11;
  [[nodiscard]] Status Validate() const;
};

struct SonicOptions {
  bool enabled = true;
  double rate_hz = 20.0;
  ClockOptions clock{0.25, 0.0};  // UTC clock (logger PC)
  double north_m = 30.0;          // position from the centre
  double east_m = 0.0;
  double height_m = 10.0;
  double noise_mps = 0.02;
  [[nodiscard]] Status Validate() const;
};

struct SensorOptions {
  bool noise = true;  // false: every sensor noise-free (the lags and clocks stay)
  ProbeDaqOptions probe_daq;
  InsOptions ins;
  AutopilotOptions autopilot;
  PtuOptions ptu;
  SonicOptions sonic;
  [[nodiscard]] Status Validate() const;
};

// Paper 000 Eqs. 7-11, in the paper's sign convention: theta = theta_m + dtheta (the INS writes
// theta_m = theta - dtheta, likewise roll and yaw), Q = zeta Q_m (the probe's hole pressures
// against static are divided by zeta), U_m(t) = U_m(t_m + dt) (the probe sample stamped t + dt
// holds the flow of time t). Paper 000's values: -6.4 deg, 0.9 deg, 2.1 deg, 1.07, -0.045 s.
struct BiasOptions {
  double dtheta_deg = 0.0;
  double dphi_deg = 0.0;
  double dgamma_deg = 0.0;
  double zeta = 1.0;
  double dt_s = 0.0;
  [[nodiscard]] Status Validate() const;
  static BiasOptions Paper000() { return {-6.4, 0.9, 2.1, 1.07, -0.045}; }
};

struct FlightSimulationOptions {
  std::string flight_id = "synthetic-001";
  std::string platform_name = "BLUECAT5 (simulated)";
  std::uint64_t seed = 1;
  double duration_s = 300.0;
  double start_unix_s = 1467205200.0;  // 2016-06-29 13:00:00 UTC
  TrajectoryOptions trajectory;
  WindOptions wind;
  AircraftOptions aircraft;
  ProbeOptions probe;
  AtmosphereOptions atmosphere;
  SensorOptions sensors;
  BiasOptions biases;

  [[nodiscard]] Status Validate() const;
};

std::string_view ToString(
    TrajectoryKind kind);  // "orbit" | "spiral" | "racetrack" | "stepped-orbits"

// Reads a scenario document (see the top of this file); the result is validated.
Result<FlightSimulationOptions> ParseSimulationOptions(const nlohmann::json& document);

}  // namespace probecal::sim
