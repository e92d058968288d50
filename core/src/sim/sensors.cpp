// The sensors of the synthetic flight, each sampling the grid state at its own instants (its own
// clock), with its own lag and noise (options.hpp). Internal to core/src/sim.
#include <cmath>
#include <numbers>

#include "airframe.hpp"
#include "probecal/core/dataflash/gps_time.hpp"
#include "probecal/core/potential_flow_probe.hpp"
#include "probecal/core/units.hpp"
#include "random.hpp"
#include "state.hpp"

namespace probecal::sim::detail {
namespace {

// GPS seconds since the GPS epoch minus Unix seconds, with the leap seconds of that date.
double GpsMinusUnix(double unix_s) {
  return dataflash::GpsLeapSecondsAtUtc(unix_s) - dataflash::kGpsEpochUnixS;
}

double Wrap180(double deg) { return std::remainder(deg, 360.0); }
double Wrap360(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0.0 ? w + 360.0 : w;
}

// Samples of a clock: reading r_m = first + m / rate, true time (first - start + m/rate)/(1+d).
template <class F>
void ForEachSample(const ClockOptions& clock, double phase_s, double rate_hz, double duration_s,
                   F&& f) {
  const double scale = 1.0 + clock.drift_ppm * 1e-6;
  for (std::size_t m = 0;; ++m) {
    const double since = phase_s + static_cast<double>(m) / rate_hz;  // on the sensor's clock
    const double t = since / scale;
    if (t > duration_s + 1e-9) break;
    f(since, t);
  }
}

void SampleDaq(const FlightSimulationOptions& o, const GridState& g, flight::ProbeDaqSeries& out) {
  const ProbeDaqOptions& d = o.sensors.probe_daq;
  Rng rng(o.seed, kDaqStream);
  const double noise = o.sensors.noise ? d.noise_pa : 0.0;
  ProbeModel model = o.probe.model;
  if (!model) {
    model = [probe = HemisphereProbeModel(o.probe.hole_angle_deg)](double a, double b, double q,
                                                                   double ps) {
      return probe.PressuresDeg(a, b, q, ps);
    };
  }
  const double keep =
      d.pneumatic_lag_s > 0.0 ? std::exp(-1.0 / (d.rate_hz * d.pneumatic_lag_s)) : 0.0;
  const double zeta = o.biases.zeta;
  std::array<double, 5> lagged{};
  bool first = true;
  const auto expected = static_cast<std::size_t>(o.duration_s * d.rate_hz) + 2;
  for (auto* v :
       {&out.time_s, &out.centre, &out.right, &out.left, &out.down, &out.up, &out.reference_pa}) {
    v->reserve(expected);
  }
  ForEachSample(d.clock, 0.0, d.rate_hz, o.duration_s, [&](double since, double t) {
    // The sample stamped t holds the flow of t - dt (paper 000 Eq. 11).
    const double ts = t - o.biases.dt_s;
    const double alpha = units::RadToDeg(g.At(g.alpha, ts));
    const double beta = units::RadToDeg(g.At(g.beta, ts));
    const double q = g.At(g.dynamic_pressure, ts);
    const double ps = g.At(g.tip_pressure, ts);
    const HolePressures hp = model(alpha, beta, q, ps);
    const std::array<double, 5> gauge{(hp.centre - ps) / zeta, (hp.right - ps) / zeta,
                                      (hp.left - ps) / zeta, (hp.down - ps) / zeta,
                                      (hp.up - ps) / zeta};
    for (std::size_t h = 0; h < 5; ++h) {
      lagged[h] = first ? gauge[h] : gauge[h] + (lagged[h] - gauge[h]) * keep;
    }
    first = false;
    out.time_s.push_back(d.clock.offset_s + since);
    out.centre.push_back(lagged[0] + rng.Gauss(noise));
    out.right.push_back(lagged[1] + rng.Gauss(noise));
    out.left.push_back(lagged[2] + rng.Gauss(noise));
    out.down.push_back(lagged[3] + rng.Gauss(noise));
    out.up.push_back(lagged[4] + rng.Gauss(noise));
    out.reference_pa.push_back(ps);
  });
}

void SampleIns(const FlightSimulationOptions& o, const GridState& g, flight::InsSeries& out) {
  const InsOptions& s = o.sensors.ins;
  const bool noisy = o.sensors.noise;
  Rng rng(o.seed, kInsStream);
  double per_lat = 0.0, per_lon = 0.0;
  MetresPerDegree(o.trajectory, per_lat, per_lon);
  const BiasOptions& b = o.biases;
  for (std::size_t k = 0; k < g.rows; ++k) {
    const std::size_t j = k + g.pad;
    const double t = static_cast<double>(k) * g.step_s;
    out.time_s.push_back(s.clock.offset_s + static_cast<double>(k) / s.rate_hz);
    if (s.gps_time) out.gps_time_s.push_back(o.start_unix_s + t + GpsMinusUnix(o.start_unix_s + t));
    const double yaw = units::RadToDeg(g.yaw_unwrapped[j]) - b.dgamma_deg;
    out.yaw_deg.push_back(Wrap180(yaw + rng.Gauss(noisy ? s.heading_noise_deg : 0.0)));
    out.pitch_deg.push_back(units::RadToDeg(g.pitch[j]) - b.dtheta_deg +
                            rng.Gauss(noisy ? s.pitch_roll_noise_deg : 0.0));
    out.roll_deg.push_back(units::RadToDeg(g.roll[j]) - b.dphi_deg +
                           rng.Gauss(noisy ? s.pitch_roll_noise_deg : 0.0));
    const double rate_noise = noisy ? s.rate_noise_rad_s : 0.0;
    out.p_rad_s.push_back(g.p[j] + rng.Gauss(rate_noise));
    out.q_rad_s.push_back(g.q[j] + rng.Gauss(rate_noise));
    out.r_rad_s.push_back(g.r[j] + rng.Gauss(rate_noise));
    const double pos_noise = noisy ? s.position_noise_m : 0.0;
    const GeoPoint geo = ToGeodetic(o.trajectory, g.north[j], g.east[j]);
    out.lat_deg.push_back(geo.lat_deg + rng.Gauss(pos_noise) / per_lat);
    out.lon_deg.push_back(geo.lon_deg + rng.Gauss(pos_noise) / per_lon);
    out.alt_m.push_back(o.trajectory.ground_altitude_msl_m - g.down[j] +
                        o.trajectory.geoid_undulation_m + rng.Gauss(pos_noise));
    const double vel_noise = noisy ? s.velocity_noise_mps : 0.0;
    out.vn.push_back(g.vn[j] + rng.Gauss(vel_noise));
    out.ve.push_back(g.ve[j] + rng.Gauss(vel_noise));
    out.vd.push_back(g.vd[j] + rng.Gauss(vel_noise));
    out.ins_status.push_back(0x0006);  // mode 2 (tracking), GNSS fix
  }
}

// GPS fixes at whole multiples of 1/rate of UTC; each record stamped on the boot clock a random
// latency after its fix, with the fix's own UTC (GMS/GWk).
void SampleGps(const FlightSimulationOptions& o, const GridState& g, flight::AutopilotGps& gps) {
  const AutopilotOptions& a = o.sensors.autopilot;
  const bool noisy = o.sensors.noise;
  Rng rng(o.seed, kAutopilotStream + 100);  // the position and velocity noise
  Rng latency(o.seed, kGpsLatencyStream);
  double per_lat = 0.0, per_lon = 0.0;
  MetresPerDegree(o.trajectory, per_lat, per_lon);
  const double pos_noise = noisy ? a.gps_position_noise_m : 0.0;
  const double vel_noise = noisy ? a.gps_velocity_noise_mps : 0.0;
  const double scale = 1.0 + a.clock.drift_ppm * 1e-6;
  const double first = std::ceil(o.start_unix_s * a.gps_rate_hz - 1e-9) / a.gps_rate_hz;
  for (std::size_t m = 0;; ++m) {
    const double t = first - o.start_unix_s + static_cast<double>(m) / a.gps_rate_hz;
    if (t > o.duration_s + 1e-9) break;
    const double late =
        a.gps_latency_min_s + (a.gps_latency_max_s - a.gps_latency_min_s) * latency.Uniform();
    gps.time_s.push_back(a.clock.offset_s + (t + late) * scale);
    const GeoPoint geo = ToGeodetic(o.trajectory, g.At(g.north, t), g.At(g.east, t));
    gps.lat_deg.push_back(geo.lat_deg + rng.Gauss(pos_noise) / per_lat);
    gps.lon_deg.push_back(geo.lon_deg + rng.Gauss(pos_noise) / per_lon);
    gps.alt_m.push_back(o.trajectory.ground_altitude_msl_m - g.At(g.down, t) +
                        rng.Gauss(pos_noise));
    gps.vn.push_back(g.At(g.vn, t) + rng.Gauss(vel_noise));
    gps.ve.push_back(g.At(g.ve, t) + rng.Gauss(vel_noise));
    gps.vd.push_back(g.At(g.vd, t) + rng.Gauss(vel_noise));
    gps.utc_s.push_back(o.start_unix_s + t);
    gps.status.push_back(3);
  }
}

// ARSP: reads in the main loop (interval off by the flight's rate error, jittered), each holding
// the mean of the sensor's conversions since the previous read (AirspeedModel), the (lagged)
// dynamic pressure as an airspeed through the airspeed-to-pressure ratio at the read; the noise
// the same as a pressure.
void SampleAirspeed(const FlightSimulationOptions& o, const GridState& g,
                    flight::AutopilotAirspeed& out) {
  const AutopilotOptions& a = o.sensors.autopilot;
  Rng rng(o.seed, kAutopilotStream + 200);
  Rng timing(o.seed, kAutopilotStream + 300);
  const double as_noise = o.sensors.noise ? a.airspeed_noise_mps : 0.0;
  const double scale = 1.0 + a.clock.drift_ppm * 1e-6;  // boot seconds per true second
  const double interval =
      (1.0 + a.airspeed_read_rate_error * (2.0 * timing.Uniform() - 1.0)) / a.airspeed_rate_hz;
  const double conversion = 1.0 / a.airspeed_sensor_rate_hz;
  const double phase = conversion * timing.Uniform();
  double previous = -interval;  // boot seconds since the start
  for (std::size_t m = 0;; ++m) {
    const double read = static_cast<double>(m) * interval +
                        a.airspeed_read_jitter_s * (2.0 * timing.Uniform() - 1.0);
    const double t = read / scale;
    if (t > o.duration_s + 1e-9) break;
    // The pitot meets the air the tip met this long before.
    const double behind = a.pitot_behind_probe_m / std::max(1.0, g.At(g.airspeed, t));
    const auto q_at = [&](double when) { return g.At(g.dynamic_pressure_lagged, when - behind); };
    double q = q_at(t);
    if (a.airspeed_model == AirspeedModel::kReadPeriodMean) {
      // The conversions k at phase + k conversion in (previous, read].
      double sum = 0.0;
      int count = 0;
      const double first = std::floor((previous - phase) / conversion) + 1.0;
      for (double k = first; phase + k * conversion <= read + 1e-12; k += 1.0) {
        sum += q_at((phase + k * conversion) / scale);
        ++count;
      }
      if (count > 0) q = sum / count;
    }
    previous = read;
    const double q_now = q_at(t);
    const double v_now = g.At(g.airspeed_lagged, t - behind);
    const double speed = q_now > 0.0 ? v_now * std::sqrt(std::max(0.0, q) / q_now) : 0.0;
    const double e = rng.Gauss(as_noise);
    out.time_s.push_back(a.clock.offset_s + read);
    out.airspeed_mps.push_back(speed + e);
    // The same noise as a pressure: dq = rho V dV.
    out.diff_pressure_pa.push_back(q + g.At(g.cg_density, t) * speed * e);
  }
}

void SampleAutopilot(const FlightSimulationOptions& o, const GridState& g,
                     flight::AutopilotSeries& out) {
  const AutopilotOptions& a = o.sensors.autopilot;
  const bool noisy = o.sensors.noise;
  Rng rng(o.seed, kAutopilotStream);
  const double boot = a.clock.offset_s;
  const double att_noise = noisy ? a.attitude_noise_deg : 0.0;
  ForEachSample(a.clock, 0.0, a.attitude_rate_hz, o.duration_s, [&](double since, double t) {
    out.attitude.time_s.push_back(boot + since);
    out.attitude.roll_deg.push_back(units::RadToDeg(g.At(g.roll, t)) + rng.Gauss(att_noise));
    out.attitude.pitch_deg.push_back(units::RadToDeg(g.At(g.pitch, t)) + rng.Gauss(att_noise));
    out.attitude.yaw_deg.push_back(
        Wrap360(units::RadToDeg(g.At(g.yaw_unwrapped, t)) + rng.Gauss(att_noise)));
  });
  SampleGps(o, g, out.gps);
  if (!out.gps.time_s.empty()) out.utc_minus_boot_s = out.gps.utc_s[0] - out.gps.time_s[0];
  SampleAirspeed(o, g, out.airspeed);
  const double baro_noise = noisy ? a.baro_noise_pa : 0.0;
  ForEachSample(a.clock, 0.0, a.baro_rate_hz, o.duration_s, [&](double since, double t) {
    const double e = rng.Gauss(baro_noise);
    out.baro.time_s.push_back(boot + since);
    out.baro.pressure_pa.push_back(g.At(g.cg_pressure, t) + e);
    out.baro.altitude_m.push_back(-g.At(g.down, t) - e / (g.At(g.cg_density, t) * kGravity));
    out.baro.temperature_k.push_back(g.At(g.cg_temperature, t));
  });
}

void SamplePtu(const FlightSimulationOptions& o, const GridState& g, flight::PtuSeries& out) {
  const PtuOptions& p = o.sensors.ptu;
  const bool noisy = o.sensors.noise;
  Rng rng(o.seed, kPtuStream);
  ForEachSample(p.clock, p.sample_phase_s, p.rate_hz, o.duration_s, [&](double since, double t) {
    out.time_unix_s.push_back(std::floor(o.start_unix_s + p.clock.offset_s + since));
    out.pressure_pa.push_back(g.At(g.cg_pressure, t) + rng.Gauss(noisy ? p.pressure_noise_pa : 0));
    out.temperature_k.push_back(g.At(g.ptu_temperature, t) +
                                rng.Gauss(noisy ? p.temperature_noise_k : 0.0));
    out.relative_humidity_pct.push_back(g.At(g.ptu_humidity, t) +
                                        rng.Gauss(noisy ? p.humidity_noise_pct : 0.0));
    const GeoPoint geo = ToGeodetic(o.trajectory, g.At(g.north, t), g.At(g.east, t));
    out.lat_deg.push_back(geo.lat_deg);
    out.lon_deg.push_back(geo.lon_deg);
    out.alt_m.push_back(o.trajectory.ground_altitude_msl_m - g.At(g.down, t));
    out.satellites.push_back(p.satellites);
  });
}

void SampleSonic(const FlightSimulationOptions& o, const WindField& field,
                 flight::SonicSeries& out) {
  const SonicOptions& s = o.sensors.sonic;
  if (!s.enabled) return;
  const double noise = o.sensors.noise ? s.noise_mps : 0.0;
  Rng rng(o.seed, kSonicStream);
  const Eigen::Vector3d where(s.north_m, s.east_m, -s.height_m);
  const double temperature = Air(o.atmosphere, s.height_m).temperature_k;
  ForEachSample(s.clock, 0.0, s.rate_hz, o.duration_s, [&](double since, double t) {
    const Eigen::Vector3d w = field.At(where, t);
    out.time_unix_s.push_back(o.start_unix_s + s.clock.offset_s + since);
    out.u.push_back(w.y() + rng.Gauss(noise));
    out.v.push_back(w.x() + rng.Gauss(noise));
    out.w.push_back(-w.z() + rng.Gauss(noise));
    out.temperature_k.push_back(temperature);
  });
}

}  // namespace

Status SampleSensors(const FlightSimulationOptions& o, const GridState& g, const WindField& field,
                     SyntheticFlight& flight) {
  const double t0 = o.start_unix_s;
  const SensorOptions& s = o.sensors;
  auto boot = [&](const char* name, const ClockOptions& c) {
    flight.clocks.push_back({name, c.offset_s, c.offset_s - t0, c.drift_ppm});
  };
  auto utc = [&](const char* name, const ClockOptions& c) {
    flight.clocks.push_back({name, t0 + c.offset_s, c.offset_s, c.drift_ppm});
  };
  boot("probe_daq", s.probe_daq.clock);
  boot("ins", s.ins.clock);
  flight.clocks.push_back({"ins_gps", t0 + GpsMinusUnix(t0), GpsMinusUnix(t0), 0.0});
  boot("autopilot", s.autopilot.clock);
  utc("ptu", s.ptu.clock);
  utc("sonic", s.sonic.clock);
  SampleDaq(o, g, flight.probe_daq);
  SampleIns(o, g, flight.ins);
  SampleAutopilot(o, g, flight.autopilot);
  SamplePtu(o, g, flight.ptu);
  SampleSonic(o, field, flight.sonic);
  return {};
}

}  // namespace probecal::sim::detail
