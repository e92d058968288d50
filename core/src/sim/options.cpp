#include "probecal/core/sim/options.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace probecal::sim {
namespace {

std::unexpected<Error> Bad(const std::string& field, const std::string& what) {
  return MakeError(ErrorCode::kInvalidArgument, field + " " + what);
}

bool Finite(double v) { return std::isfinite(v); }

// "must be > 0" unless finite and positive.
Status Positive(const std::string& field, double v) {
  if (!(Finite(v) && v > 0.0)) return Bad(field, "must be > 0 (got " + std::to_string(v) + ")");
  return {};
}
Status NonNegative(const std::string& field, double v) {
  if (!(Finite(v) && v >= 0.0)) return Bad(field, "must be >= 0 (got " + std::to_string(v) + ")");
  return {};
}
Status InRange(const std::string& field, double v, double lo, double hi) {
  if (!(Finite(v) && v >= lo && v <= hi)) {
    return Bad(field, "must be within [" + std::to_string(lo) + ", " + std::to_string(hi) +
                          "] (got " + std::to_string(v) + ")");
  }
  return {};
}

#define PROBECAL_SIM_CHECK(expr)          \
  do {                                    \
    if (auto s_ = (expr); !s_) return s_; \
  } while (false)

}  // namespace

std::string_view ToString(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::kOrbit:
      return "orbit";
    case TrajectoryKind::kSpiral:
      return "spiral";
    case TrajectoryKind::kRacetrack:
      return "racetrack";
    case TrajectoryKind::kSteppedOrbits:
      return "stepped-orbits";
  }
  return "orbit";
}

Status TrajectoryOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("trajectory.centre_lat_deg", centre_lat_deg, -85.0, 85.0));
  PROBECAL_SIM_CHECK(InRange("trajectory.centre_lon_deg", centre_lon_deg, -180.0, 180.0));
  PROBECAL_SIM_CHECK(
      InRange("trajectory.ground_altitude_msl_m", ground_altitude_msl_m, -500, 8000));
  PROBECAL_SIM_CHECK(InRange("trajectory.geoid_undulation_m", geoid_undulation_m, -120, 120));
  PROBECAL_SIM_CHECK(InRange("trajectory.airspeed_mps", airspeed_mps, 5.0, 60.0));
  PROBECAL_SIM_CHECK(InRange("trajectory.radius_m", radius_m, 20.0, 5000.0));
  PROBECAL_SIM_CHECK(InRange("trajectory.start_bearing_deg", start_bearing_deg, -360, 360));
  PROBECAL_SIM_CHECK(InRange("trajectory.altitude_agl_m", altitude_agl_m, 2.0, 5000.0));
  PROBECAL_SIM_CHECK(InRange("trajectory.spiral_bottom_agl_m", spiral_bottom_agl_m, 2.0, 5000.0));
  PROBECAL_SIM_CHECK(InRange("trajectory.spiral_top_agl_m", spiral_top_agl_m, 2.0, 5000.0));
  PROBECAL_SIM_CHECK(NonNegative("trajectory.leg_length_m", leg_length_m));
  PROBECAL_SIM_CHECK(InRange("trajectory.leg_heading_deg", leg_heading_deg, -360, 360));
  PROBECAL_SIM_CHECK(Positive("trajectory.curvature_ramp_m", curvature_ramp_m));
  if (curvature_ramp_m > 3.14159 * radius_m) {
    return Bad("trajectory.curvature_ramp_m", "must be <= pi * radius_m");
  }
  PROBECAL_SIM_CHECK(
      InRange("trajectory.climb_rate_mps", climb_rate_mps, 0.05, 0.5 * airspeed_mps));
  PROBECAL_SIM_CHECK(InRange("trajectory.climb_ramp_s", climb_ramp_s, 0.1, 60.0));
  if (kind == TrajectoryKind::kSpiral && !(spiral_top_agl_m > spiral_bottom_agl_m)) {
    return Bad("trajectory.spiral_top_agl_m", "must be above trajectory.spiral_bottom_agl_m");
  }
  if (kind == TrajectoryKind::kSteppedOrbits && levels.empty()) {
    return Bad("trajectory.levels", "must list at least one level for stepped orbits");
  }
  PROBECAL_SIM_CHECK(InRange("trajectory.airspeed_ramp_s", airspeed_ramp_s, 0.1, 120.0));
  for (std::size_t i = 0; i < airspeed_changes.size(); ++i) {
    const std::string p = "trajectory.airspeed_changes[" + std::to_string(i) + "]";
    PROBECAL_SIM_CHECK(InRange(p + ".airspeed_mps", airspeed_changes[i].airspeed_mps, 5.0, 60.0));
    PROBECAL_SIM_CHECK(NonNegative(p + ".time_s", airspeed_changes[i].time_s));
    if (i > 0 &&
        !(airspeed_changes[i].time_s >= airspeed_changes[i - 1].time_s + airspeed_ramp_s)) {
      return Bad(p + ".time_s", "changes must be in time order, at least airspeed_ramp_s apart");
    }
  }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const std::string p = "trajectory.levels[" + std::to_string(i) + "]";
    PROBECAL_SIM_CHECK(InRange(p + ".altitude_agl_m", levels[i].altitude_agl_m, 2.0, 5000.0));
    PROBECAL_SIM_CHECK(NonNegative(p + ".dwell_s", levels[i].dwell_s));
  }
  return {};
}

Status TurbulenceOptions::Validate() const {
  PROBECAL_SIM_CHECK(NonNegative("wind.turbulence.sigma_u_mps", sigma_u_mps));
  PROBECAL_SIM_CHECK(NonNegative("wind.turbulence.sigma_v_mps", sigma_v_mps));
  PROBECAL_SIM_CHECK(NonNegative("wind.turbulence.sigma_w_mps", sigma_w_mps));
  if (!Finite(uw_covariance_m2_s2) ||
      (uw_covariance_m2_s2 != 0.0 &&
       std::abs(uw_covariance_m2_s2) >= 0.99 * sigma_u_mps * sigma_w_mps)) {
    return Bad("wind.turbulence.uw_covariance_m2_s2",
               "must satisfy |<u1 u3>| < 0.99 sigma_u sigma_w (a valid covariance)");
  }
  PROBECAL_SIM_CHECK(InRange("wind.turbulence.integral_length_m", integral_length_m, 1.0, 5000.0));
  PROBECAL_SIM_CHECK(InRange("wind.turbulence.min_wavelength_m", min_wavelength_m, 0.05, 100.0));
  if (min_wavelength_m >= integral_length_m) {
    return Bad("wind.turbulence.min_wavelength_m", "must be below integral_length_m");
  }
  if (shells < 4 || shells > 512) return Bad("wind.turbulence.shells", "must be within [4, 512]");
  if (directions_per_shell < 2 || directions_per_shell > 256) {
    return Bad("wind.turbulence.directions_per_shell", "must be within [2, 256]");
  }
  return {};
}

Status WindOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("wind.speed_mps", speed_mps, 0.0, 30.0));
  PROBECAL_SIM_CHECK(InRange("wind.from_direction_deg", from_direction_deg, -360.0, 360.0));
  PROBECAL_SIM_CHECK(InRange("wind.reference_height_m", reference_height_m, 1.0, 5000.0));
  PROBECAL_SIM_CHECK(InRange("wind.shear_per_s", shear_per_s, -1.0, 1.0));
  PROBECAL_SIM_CHECK(InRange("wind.shear_exponent", shear_exponent, 0.0, 1.0));
  PROBECAL_SIM_CHECK(InRange("wind.veer_deg_per_m", veer_deg_per_m, -5.0, 5.0));
  PROBECAL_SIM_CHECK(InRange("wind.mean_vertical_mps", mean_vertical_mps, -5.0, 5.0));
  return turbulence.Validate();
}

Status AircraftOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("aircraft.trim_alpha_deg", trim_alpha_deg, -10.0, 15.0));
  PROBECAL_SIM_CHECK(InRange("aircraft.gust_response_s", gust_response_s, 0.01, 100.0));
  for (std::size_t i = 0; i < 3; ++i) {
    PROBECAL_SIM_CHECK(
        InRange("aircraft.lever_arm_m[" + std::to_string(i) + "]", lever_arm_m[i], -10.0, 10.0));
  }
  PROBECAL_SIM_CHECK(InRange("aircraft.probe_roll_deg", probe_roll_deg, -180.0, 180.0));
  PROBECAL_SIM_CHECK(InRange("aircraft.probe_pitch_deg", probe_pitch_deg, -30.0, 30.0));
  PROBECAL_SIM_CHECK(InRange("aircraft.probe_yaw_deg", probe_yaw_deg, -30.0, 30.0));
  return {};
}

Status ProbeOptions::Validate() const {
  return InRange("probe.hole_angle_deg", hole_angle_deg, 10.0, 80.0);
}

Status AtmosphereOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("atmosphere.ground_pressure_pa", ground_pressure_pa, 30000, 110000));
  PROBECAL_SIM_CHECK(InRange("atmosphere.ground_temperature_k", ground_temperature_k, 200, 330));
  PROBECAL_SIM_CHECK(InRange("atmosphere.lapse_rate_k_per_m", lapse_rate_k_per_m, -0.05, 0.0098));
  PROBECAL_SIM_CHECK(InRange("atmosphere.relative_humidity_pct", relative_humidity_pct, 0, 100));
  PROBECAL_SIM_CHECK(
      InRange("atmosphere.humidity_gradient_pct_per_m", humidity_gradient_pct_per_m, -1.0, 1.0));
  return {};
}

Status ClockOptions::Validate(const std::string& path) const {
  PROBECAL_SIM_CHECK(InRange(path + ".offset_s", offset_s, -1e10, 1e10));
  PROBECAL_SIM_CHECK(InRange(path + ".drift_ppm", drift_ppm, -1000.0, 1000.0));
  return {};
}

Status ProbeDaqOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("sensors.probe_daq.rate_hz", rate_hz, 1.0, 10000.0));
  PROBECAL_SIM_CHECK(clock.Validate("sensors.probe_daq.clock"));
  PROBECAL_SIM_CHECK(NonNegative("sensors.probe_daq.noise_pa", noise_pa));
  PROBECAL_SIM_CHECK(InRange("sensors.probe_daq.pneumatic_lag_s", pneumatic_lag_s, 0.0, 1.0));
  return {};
}

Status InsOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("sensors.ins.rate_hz", rate_hz, 50.0, 1000.0));
  PROBECAL_SIM_CHECK(clock.Validate("sensors.ins.clock"));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ins.velocity_noise_mps", velocity_noise_mps));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ins.pitch_roll_noise_deg", pitch_roll_noise_deg));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ins.heading_noise_deg", heading_noise_deg));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ins.rate_noise_rad_s", rate_noise_rad_s));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ins.position_noise_m", position_noise_m));
  return {};
}

Status AutopilotOptions::Validate() const {
  PROBECAL_SIM_CHECK(clock.Validate("sensors.autopilot.clock"));
  PROBECAL_SIM_CHECK(InRange("sensors.autopilot.attitude_rate_hz", attitude_rate_hz, 1, 400));
  PROBECAL_SIM_CHECK(InRange("sensors.autopilot.gps_rate_hz", gps_rate_hz, 1, 20));
  PROBECAL_SIM_CHECK(InRange("sensors.autopilot.airspeed_rate_hz", airspeed_rate_hz, 1, 100));
  PROBECAL_SIM_CHECK(InRange("sensors.autopilot.airspeed_sensor_rate_hz", airspeed_sensor_rate_hz,
                             airspeed_rate_hz, 2000));
  PROBECAL_SIM_CHECK(
      InRange("sensors.autopilot.airspeed_read_rate_error", airspeed_read_rate_error, 0.0, 0.1));
  PROBECAL_SIM_CHECK(
      InRange("sensors.autopilot.airspeed_read_jitter_s", airspeed_read_jitter_s, 0.0, 0.01));
  PROBECAL_SIM_CHECK(InRange("sensors.autopilot.gps_latency_min_s", gps_latency_min_s, 0.0, 1.0));
  PROBECAL_SIM_CHECK(
      InRange("sensors.autopilot.gps_latency_max_s", gps_latency_max_s, gps_latency_min_s, 1.0));
  PROBECAL_SIM_CHECK(InRange("sensors.autopilot.baro_rate_hz", baro_rate_hz, 1, 100));
  PROBECAL_SIM_CHECK(InRange("sensors.autopilot.airspeed_lag_s", airspeed_lag_s, 0.0, 10.0));
  PROBECAL_SIM_CHECK(
      InRange("sensors.autopilot.pitot_behind_probe_m", pitot_behind_probe_m, -5.0, 5.0));
  PROBECAL_SIM_CHECK(NonNegative("sensors.autopilot.attitude_noise_deg", attitude_noise_deg));
  PROBECAL_SIM_CHECK(
      NonNegative("sensors.autopilot.gps_velocity_noise_mps", gps_velocity_noise_mps));
  PROBECAL_SIM_CHECK(NonNegative("sensors.autopilot.gps_position_noise_m", gps_position_noise_m));
  PROBECAL_SIM_CHECK(NonNegative("sensors.autopilot.airspeed_noise_mps", airspeed_noise_mps));
  PROBECAL_SIM_CHECK(NonNegative("sensors.autopilot.baro_noise_pa", baro_noise_pa));
  return {};
}

Status PtuOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("sensors.ptu.rate_hz", rate_hz, 0.1, 10.0));
  PROBECAL_SIM_CHECK(clock.Validate("sensors.ptu.clock"));
  PROBECAL_SIM_CHECK(InRange("sensors.ptu.sample_phase_s", sample_phase_s, 0.0, 10.0));
  PROBECAL_SIM_CHECK(InRange("sensors.ptu.temperature_response_s", temperature_response_s, 0, 600));
  PROBECAL_SIM_CHECK(InRange("sensors.ptu.humidity_response_s", humidity_response_s, 0, 600));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ptu.pressure_noise_pa", pressure_noise_pa));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ptu.temperature_noise_k", temperature_noise_k));
  PROBECAL_SIM_CHECK(NonNegative("sensors.ptu.humidity_noise_pct", humidity_noise_pct));
  if (satellites < 0 || satellites > 99) return Bad("sensors.ptu.satellites", "must be 0..99");
  return {};
}

Status SonicOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("sensors.sonic.rate_hz", rate_hz, 0.1, 100.0));
  PROBECAL_SIM_CHECK(clock.Validate("sensors.sonic.clock"));
  PROBECAL_SIM_CHECK(InRange("sensors.sonic.north_m", north_m, -1e4, 1e4));
  PROBECAL_SIM_CHECK(InRange("sensors.sonic.east_m", east_m, -1e4, 1e4));
  PROBECAL_SIM_CHECK(InRange("sensors.sonic.height_m", height_m, 0.5, 500.0));
  PROBECAL_SIM_CHECK(NonNegative("sensors.sonic.noise_mps", noise_mps));
  return {};
}

Status SensorOptions::Validate() const {
  PROBECAL_SIM_CHECK(probe_daq.Validate());
  PROBECAL_SIM_CHECK(ins.Validate());
  PROBECAL_SIM_CHECK(autopilot.Validate());
  PROBECAL_SIM_CHECK(ptu.Validate());
  PROBECAL_SIM_CHECK(sonic.Validate());
  return {};
}

Status BiasOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("biases.dtheta_deg", dtheta_deg, -30.0, 30.0));
  PROBECAL_SIM_CHECK(InRange("biases.dphi_deg", dphi_deg, -30.0, 30.0));
  PROBECAL_SIM_CHECK(InRange("biases.dgamma_deg", dgamma_deg, -30.0, 30.0));
  PROBECAL_SIM_CHECK(InRange("biases.zeta", zeta, 0.5, 2.0));
  PROBECAL_SIM_CHECK(InRange("biases.dt_s", dt_s, -5.0, 5.0));
  return {};
}

Status FlightSimulationOptions::Validate() const {
  PROBECAL_SIM_CHECK(InRange("duration_s", duration_s, 1.0, 6.0 * 3600.0));
  PROBECAL_SIM_CHECK(InRange("start_unix_s", start_unix_s, 315964800.0, 4.0e9));
  PROBECAL_SIM_CHECK(trajectory.Validate());
  PROBECAL_SIM_CHECK(wind.Validate());
  PROBECAL_SIM_CHECK(aircraft.Validate());
  PROBECAL_SIM_CHECK(probe.Validate());
  PROBECAL_SIM_CHECK(atmosphere.Validate());
  PROBECAL_SIM_CHECK(sensors.Validate());
  PROBECAL_SIM_CHECK(biases.Validate());
  // The aircraft must make headway against the strongest mean wind it meets (plus gusts).
  const double gusts = wind.turbulence.enabled ? 4.0 * wind.turbulence.sigma_u_mps : 0.0;
  if (wind.speed_mps + gusts >= 0.7 * trajectory.airspeed_mps) {
    return Bad("wind.speed_mps", "plus 4 sigma_u must stay below 0.7 trajectory.airspeed_mps");
  }
  if (wind.turbulence.enabled &&
      trajectory.airspeed_mps / wind.turbulence.min_wavelength_m > 0.4 * sensors.ins.rate_hz) {
    return Bad("wind.turbulence.min_wavelength_m",
               "is too short for the internal rate (sensors.ins.rate_hz): airspeed / wavelength "
               "must stay below 0.4 rate");
  }
  return {};
}

std::string_view ToString(AirspeedModel m) {
  return m == AirspeedModel::kReadPeriodMean ? "read-period-mean" : "instantaneous";
}

double TrajectoryOptions::AirspeedAt(double t) const {
  double v = airspeed_mps;
  for (const AirspeedChange& c : airspeed_changes) {
    const double x = std::clamp((t - c.time_s) / airspeed_ramp_s, 0.0, 1.0);
    v += (c.airspeed_mps - v) * x * x * (3.0 - 2.0 * x);
  }
  return v;
}

}  // namespace probecal::sim
