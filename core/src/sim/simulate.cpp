// SimulateFlight: integrates the airframe through the wind field on the INS grid, then samples
// the sensors (sensors.cpp) and writes the truth.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "airframe.hpp"
#include "probecal/core/atmosphere.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/core/units.hpp"
#include "state.hpp"

namespace probecal::sim {

const ClockTruth* SyntheticFlight::Clock(std::string_view sensor) const {
  for (const ClockTruth& c : clocks) {
    if (c.sensor == sensor) return &c;
  }
  return nullptr;
}

namespace detail {

AirAt Air(const AtmosphereOptions& a, double height_m) {
  const double z = std::max(height_m, -100.0);
  const double t = a.ground_temperature_k - a.lapse_rate_k_per_m * z;
  constexpr double kRd = atmosphere::kGasConstantDryAir;
  double p = 0.0;
  if (std::abs(a.lapse_rate_k_per_m) > 1e-9) {
    p = a.ground_pressure_pa *
        std::pow(t / a.ground_temperature_k, kGravity / (kRd * a.lapse_rate_k_per_m));
  } else {
    p = a.ground_pressure_pa * std::exp(-kGravity * z / (kRd * a.ground_temperature_k));
  }
  const double rh =
      std::clamp(a.relative_humidity_pct + a.humidity_gradient_pct_per_m * z, 0.0, 100.0);
  return {p, t, rh, atmosphere::MoistAirDensity(p, t, rh)};
}

void MetresPerDegree(const TrajectoryOptions& o, double& per_lat, double& per_lon) {
  constexpr double kA = 6378137.0;
  constexpr double kF = 1.0 / 298.257223563;
  constexpr double kE2 = kF * (2.0 - kF);
  const double lat = units::DegToRad(o.centre_lat_deg);
  const double w = 1.0 - kE2 * std::sin(lat) * std::sin(lat);
  const double r_meridian = kA * (1.0 - kE2) / (w * std::sqrt(w));
  const double r_normal = kA / std::sqrt(w);
  per_lat = r_meridian * units::kRadPerDeg;
  per_lon = r_normal * std::cos(lat) * units::kRadPerDeg;
}

GeoPoint ToGeodetic(const TrajectoryOptions& o, double north_m, double east_m) {
  double per_lat = 0.0, per_lon = 0.0;
  MetresPerDegree(o, per_lat, per_lon);
  return {o.centre_lat_deg + north_m / per_lat, o.centre_lon_deg + east_m / per_lon};
}

namespace {

Eigen::Matrix3d ProbeToBody(const AircraftOptions& a) {
  return BodyToNed(units::DegToRad(a.probe_yaw_deg), units::DegToRad(a.probe_pitch_deg),
                   units::DegToRad(a.probe_roll_deg));
}

// First-order lag on the grid, exact for an input linear between grid points (ramp invariant:
// the held-input step would lead the continuous lag by half a step).
void Lag(const std::vector<double>& in, double tau, double step, std::vector<double>& out) {
  out.resize(in.size());
  if (in.empty()) return;
  out[0] = in[0];
  if (!(tau > 0.0)) {
    out = in;
    return;
  }
  const double e = std::exp(-step / tau);
  const double g = tau / step * (1.0 - e);
  for (std::size_t i = 1; i < in.size(); ++i) {
    out[i] = e * out[i - 1] + (1.0 - g) * in[i] + (g - e) * in[i - 1];
  }
}

Status Integrate(const FlightSimulationOptions& o, const WindField& field, GridState& g,
                 const ProgressCallback& progress) {
  const Airframe airframe(o, field);
  const InsOptions& ins = o.sensors.ins;
  g.step_s = 1.0 / (ins.rate_hz * (1.0 + ins.clock.drift_ppm * 1e-6));
  g.rows = static_cast<std::size_t>(std::floor(o.duration_s / g.step_s + 1e-9)) + 1;
  // The margin covers a time shift dt of up to 0.5 s whatever dt is, so such biases leave the
  // trajectory (which starts at the first grid point) unchanged; a larger dt (paper 000 Table 1
  // has 2.9 s) widens it.
  const double margin = 1.0 + std::max(0.5, std::abs(o.biases.dt_s));
  g.pad = static_cast<std::size_t>(std::ceil(margin / g.step_s)) + 3;
  const std::size_t n = g.rows + 2 * g.pad;
  for (auto* v : {&g.t,
                  &g.north,
                  &g.east,
                  &g.down,
                  &g.vn,
                  &g.ve,
                  &g.vd,
                  &g.yaw_unwrapped,
                  &g.pitch,
                  &g.roll,
                  &g.p,
                  &g.q,
                  &g.r,
                  &g.wind_n,
                  &g.wind_e,
                  &g.wind_d,
                  &g.alpha,
                  &g.beta,
                  &g.airspeed,
                  &g.dynamic_pressure,
                  &g.tip_pressure,
                  &g.tip_temperature,
                  &g.tip_humidity,
                  &g.cg_pressure,
                  &g.cg_temperature,
                  &g.cg_humidity,
                  &g.cg_density}) {
    v->resize(n);
  }
  const Eigen::Vector3d lever(o.aircraft.lever_arm_m[0], o.aircraft.lever_arm_m[1],
                              o.aircraft.lever_arm_m[2]);
  const Eigen::Matrix3d body_to_probe = ProbeToBody(o.aircraft).transpose();
  const double tau = o.aircraft.gust_response_s;
  const double keep = std::exp(-g.step_s / tau);
  const double h = g.step_s;

  // The path starts (sigma = 0, on its start point) at the first grid point.
  double sigma = 0.0;
  const double t_first = -static_cast<double>(g.pad) * h;
  Eigen::Vector3d pos(airframe.track().Start().x(), airframe.track().Start().y(),
                      -airframe.schedule().Height(t_first));
  Eigen::Vector3d wind_f = field.At(pos, t_first);
  Eigen::Vector3d vg_prev = Eigen::Vector3d::Zero();
  double yaw_prev = 0.0;
  const std::size_t report_every = std::max<std::size_t>(1, n / 50);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = t_first + static_cast<double>(j) * h;
    const WindTriangle tri = airframe.Solve(sigma, t, wind_f);
    if (j > 0) pos += 0.5 * h * (vg_prev + tri.ground_velocity);
    vg_prev = tri.ground_velocity;
    const Attitude att = airframe.AttitudeAt(sigma, t, wind_f);
    const Eigen::Matrix3d& r_nb = att.body_to_ned;
    const Eigen::Vector3d tip = pos + r_nb * lever;
    const Eigen::Vector3d wind_tip = field.At(tip, t);
    const Eigen::Vector3d wind_f_rate = (wind_tip - wind_f) / tau;
    const Eigen::Vector3d omega = airframe.BodyRates(sigma, t, wind_f, wind_f_rate);
    const Eigen::Vector3d ur_ned = tri.ground_velocity + r_nb * omega.cross(lever) - wind_tip;
    const Eigen::Vector3d ur = body_to_probe * (r_nb.transpose() * ur_ned);

    g.t[j] = t;
    g.north[j] = pos.x();
    g.east[j] = pos.y();
    g.down[j] = pos.z();
    g.vn[j] = tri.ground_velocity.x();
    g.ve[j] = tri.ground_velocity.y();
    g.vd[j] = tri.ground_velocity.z();
    const double yaw =
        j == 0 ? att.yaw : yaw_prev + std::remainder(att.yaw - yaw_prev, 2 * std::numbers::pi);
    yaw_prev = yaw;
    g.yaw_unwrapped[j] = yaw;
    g.pitch[j] = att.pitch;
    g.roll[j] = att.roll;
    g.p[j] = omega.x();
    g.q[j] = omega.y();
    g.r[j] = omega.z();
    g.wind_n[j] = wind_tip.x();
    g.wind_e[j] = wind_tip.y();
    g.wind_d[j] = wind_tip.z();
    g.alpha[j] = std::atan2(ur.z(), ur.x());
    g.beta[j] = std::atan2(ur.y(), ur.x());
    const double speed = ur.norm();
    g.airspeed[j] = speed;
    const AirAt air_tip = Air(o.atmosphere, -tip.z());
    const double sound =
        std::sqrt(atmosphere::kHeatCapacityRatio * air_tip.pressure_pa / air_tip.density);
    g.dynamic_pressure[j] = atmosphere::DynamicPressureFromMach(speed / sound, air_tip.pressure_pa);
    g.tip_pressure[j] = air_tip.pressure_pa;
    g.tip_temperature[j] = air_tip.temperature_k;
    g.tip_humidity[j] = air_tip.humidity_pct;
    const AirAt air_cg = Air(o.atmosphere, -pos.z());
    g.cg_pressure[j] = air_cg.pressure_pa;
    g.cg_temperature[j] = air_cg.temperature_k;
    g.cg_humidity[j] = air_cg.humidity_pct;
    g.cg_density[j] = air_cg.density;

    // Advance sigma (trapezoid on the ground speed) and the lagged wind.
    const Eigen::Vector3d wind_f_next = wind_tip + (wind_f - wind_tip) * keep;
    const double s_next =
        airframe.Solve(sigma + h * tri.ground_speed, t + h, wind_f_next).ground_speed;
    sigma += 0.5 * h * (tri.ground_speed + s_next);
    wind_f = wind_f_next;
    if (j % report_every == 0 &&
        !ReportProgress(progress, 0.8 * static_cast<double>(j) / static_cast<double>(n),
                        "flying")) {
      return MakeError(ErrorCode::kCancelled, "flight simulation cancelled");
    }
  }
  Lag(g.airspeed, o.sensors.autopilot.airspeed_lag_s, h, g.airspeed_lagged);
  Lag(g.dynamic_pressure, o.sensors.autopilot.airspeed_lag_s, h, g.dynamic_pressure_lagged);
  Lag(g.cg_temperature, o.sensors.ptu.temperature_response_s, h, g.ptu_temperature);
  Lag(g.cg_humidity, o.sensors.ptu.humidity_response_s, h, g.ptu_humidity);
  return {};
}

void FillTruth(const FlightSimulationOptions& o, const GridState& g, FlightTruth& truth) {
  const std::size_t n = g.rows;
  for (auto* v : {&truth.time_unix_s,
                  &truth.lat_deg,
                  &truth.lon_deg,
                  &truth.alt_msl_m,
                  &truth.height_agl_m,
                  &truth.wind_east,
                  &truth.wind_north,
                  &truth.wind_up,
                  &truth.roll_deg,
                  &truth.pitch_deg,
                  &truth.yaw_deg,
                  &truth.p_rad_s,
                  &truth.q_rad_s,
                  &truth.r_rad_s,
                  &truth.vn,
                  &truth.ve,
                  &truth.vd,
                  &truth.alpha_deg,
                  &truth.beta_deg,
                  &truth.airspeed_mps,
                  &truth.dynamic_pressure_pa,
                  &truth.static_pressure_pa,
                  &truth.temperature_k,
                  &truth.relative_humidity_pct}) {
    v->resize(n);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = k + g.pad;
    truth.time_unix_s[k] = o.start_unix_s + static_cast<double>(k) * g.step_s;
    const GeoPoint geo = ToGeodetic(o.trajectory, g.north[j], g.east[j]);
    truth.lat_deg[k] = geo.lat_deg;
    truth.lon_deg[k] = geo.lon_deg;
    truth.height_agl_m[k] = -g.down[j];
    truth.alt_msl_m[k] = o.trajectory.ground_altitude_msl_m - g.down[j];
    truth.wind_east[k] = g.wind_e[j];
    truth.wind_north[k] = g.wind_n[j];
    truth.wind_up[k] = -g.wind_d[j];
    truth.roll_deg[k] = units::RadToDeg(g.roll[j]);
    truth.pitch_deg[k] = units::RadToDeg(g.pitch[j]);
    truth.yaw_deg[k] = units::RadToDeg(std::remainder(g.yaw_unwrapped[j], 2 * std::numbers::pi));
    truth.p_rad_s[k] = g.p[j];
    truth.q_rad_s[k] = g.q[j];
    truth.r_rad_s[k] = g.r[j];
    truth.vn[k] = g.vn[j];
    truth.ve[k] = g.ve[j];
    truth.vd[k] = g.vd[j];
    truth.alpha_deg[k] = units::RadToDeg(g.alpha[j]);
    truth.beta_deg[k] = units::RadToDeg(g.beta[j]);
    truth.airspeed_mps[k] = g.airspeed[j];
    truth.dynamic_pressure_pa[k] = g.dynamic_pressure[j];
    truth.static_pressure_pa[k] = g.tip_pressure[j];
    truth.temperature_k[k] = g.tip_temperature[j];
    truth.relative_humidity_pct[k] = g.tip_humidity[j];
  }
}

}  // namespace
}  // namespace detail

Result<SyntheticFlight> SimulateFlight(const FlightSimulationOptions& options,
                                       const ProgressCallback& progress) {
  if (auto s = options.Validate(); !s) return std::unexpected(s.error());
  auto field = WindField::Create(options.wind, options.seed);
  if (!field) return std::unexpected(field.error());
  detail::GridState grid;
  if (auto s = detail::Integrate(options, *field, grid, progress); !s) {
    return std::unexpected(s.error());
  }
  SyntheticFlight flight;
  flight.options = options;
  detail::FillTruth(options, grid, flight.truth);
  if (auto s = detail::SampleSensors(options, grid, *field, flight); !s) {
    return std::unexpected(s.error());
  }
  if (!ReportProgress(progress, 1.0, "done")) {
    return MakeError(ErrorCode::kCancelled, "flight simulation cancelled");
  }
  return flight;
}

}  // namespace probecal::sim
