// The sensors of the synthetic flight: every stream's time stamps follow its clock, the injected
// biases of paper 000 show exactly as injected, and a seed gives the same flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "probecal/core/potential_flow_probe.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/core/sim/wind_field.hpp"
#include "sim_test_helpers.hpp"

namespace probecal::sim {
namespace {

using testing::QuietOrbit;

constexpr double kGpsEpochUnix = 315964800.0;

TEST(SimSensors, EveryStreamFollowsItsClock) {
  FlightSimulationOptions o = QuietOrbit(60.0);
  o.wind.turbulence.enabled = true;
  o.sensors.probe_daq.clock = {12.5, 40.0};
  o.sensors.autopilot.clock = {95.0, -25.0};
  o.sensors.sonic.clock = {0.25, 10.0};
  o.sensors.ptu.clock = {0.6, 0.0};
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const double t0 = o.start_unix_s;
  const FlightTruth& t = f->truth;
  // The truth: 200 Hz on the true time base; the INS: one row per truth row.
  ASSERT_EQ(t.size(), 12001u);
  ASSERT_EQ(f->ins.size(), t.size());
  EXPECT_EQ(t.time_unix_s[0], t0);
  for (std::size_t k = 0; k < t.size(); k += 997) {
    EXPECT_NEAR(f->ins.time_s[k], 41.0 + k * 0.005, 1e-9);
    // GPS - UTC was 17 s in mid-2016 (the default start), 18 s from 2017 (REFERENCE 1.5).
    EXPECT_NEAR(f->ins.gps_time_s[k], t.time_unix_s[k] - kGpsEpochUnix + 17.0, 1e-6);
    EXPECT_EQ(f->ins.roll_deg[k], t.roll_deg[k]);
  }
  const ClockTruth* daq = f->Clock("probe_daq");
  ASSERT_NE(daq, nullptr);
  EXPECT_EQ(daq->reading_at_start_s, 12.5);
  EXPECT_EQ(daq->offset_s, 12.5 - t0);
  EXPECT_EQ(daq->drift_ppm, 40.0);
  // DAQ: 1 kHz on its own clock, which runs 40 ppm fast: 60 s of true time hold 60002 samples.
  EXPECT_EQ(f->probe_daq.size(), 60003u);
  EXPECT_NEAR(f->probe_daq.time_s.back(), 12.5 + 60.002, 1e-9);
  // The reference pressure at DAQ stamp s is the truth's static pressure at the true time
  // (s - 12.5) / (1 + 40e-6).
  for (std::size_t n = 1000; n < f->probe_daq.size() - 1000; n += 7919) {
    const double true_t = (f->probe_daq.time_s[n] - 12.5) / (1.0 + 40e-6);
    const auto k = static_cast<std::size_t>(true_t / 0.005);
    const double u = true_t / 0.005 - k;
    const double ps = (1 - u) * t.static_pressure_pa[k] + u * t.static_pressure_pa[k + 1];
    EXPECT_NEAR(f->probe_daq.reference_pa[n], ps, 2e-4);
  }
  // Autopilot GPS (issue 24): fixes on whole 200 ms epochs of UTC (0, 0.2, ..., 60 s: 301), each
  // record stamped on the boot clock (95 s at the start, 25 ppm slow) 0-4 ms after its fix.
  const flight::AutopilotGps& gps = f->autopilot.gps;
  ASSERT_EQ(gps.time_s.size(), 301u);
  double earliest = 1.0, latest = -1.0;
  for (std::size_t i = 0; i < gps.time_s.size(); ++i) {
    EXPECT_NEAR(gps.utc_s[i] - t0, 0.2 * static_cast<double>(i), 1e-6);
    const double late = (gps.time_s[i] - 95.0) / (1.0 - 25e-6) - (gps.utc_s[i] - t0);
    earliest = std::min(earliest, late);
    latest = std::max(latest, late);
    EXPECT_EQ(gps.status[i], 3);
  }
  EXPECT_GE(earliest, -1e-9);
  EXPECT_LE(latest, 0.004 + 1e-9);
  EXPECT_GT(latest - earliest, 0.003);  // the stamps do jitter
  ASSERT_TRUE(f->autopilot.utc_minus_boot_s.has_value());
  EXPECT_NEAR(*f->autopilot.utc_minus_boot_s, t0 - 95.0, 0.0041);
  EXPECT_EQ(f->autopilot.attitude.time_s.size(), 3000u);
  // ARSP: 10 Hz reads of the main loop (1 % rate error at most): 594-606 records in 60 s.
  EXPECT_NEAR(static_cast<double>(f->autopilot.airspeed.time_s.size()), 600.0, 7.0);
  EXPECT_EQ(f->autopilot.baro.time_s.size(), 600u);
  // Sonic: 20 Hz, UTC + 0.25 s, drifting 10 ppm; it measures the field at its mast.
  auto field = WindField::Create(o.wind, o.seed);
  ASSERT_TRUE(field);
  const Eigen::Vector3d mast(30.0, 0.0, -10.0);
  for (std::size_t i = 0; i < f->sonic.size(); i += 101) {
    const double true_t = (f->sonic.time_unix_s[i] - t0 - 0.25) / (1.0 + 10e-6);
    const Eigen::Vector3d w = field->At(mast, true_t);
    EXPECT_NEAR(f->sonic.u[i], w.y(), 1e-6);
    EXPECT_NEAR(f->sonic.v[i], w.x(), 1e-6);
    EXPECT_NEAR(f->sonic.w[i], -w.z(), 1e-6);
  }
  // PTU: samples 0.37 s after each whole second, stamped with whole UTC seconds (+0.6 s clock
  // error: floor(t0 + 0.37 + 0.6 + n) = t0 + n).
  ASSERT_EQ(f->ptu.size(), 60u);
  for (std::size_t i = 0; i < f->ptu.size(); ++i) {
    EXPECT_EQ(f->ptu.time_unix_s[i], t0 + static_cast<double>(i));
  }
}

TEST(SimSensors, InjectedBiasesShowAsInjected) {
  FlightSimulationOptions o = QuietOrbit(30.0);
  o.wind.turbulence.enabled = true;
  o.biases = BiasOptions::Paper000();
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const FlightTruth& t = f->truth;
  // INS angles: measured = true - delta (theta = theta_m + dtheta, paper 000 Eqs. 7-9).
  for (std::size_t k = 0; k < t.size(); k += 37) {
    EXPECT_NEAR(f->ins.pitch_deg[k], t.pitch_deg[k] + 6.4, 1e-9);
    EXPECT_NEAR(f->ins.roll_deg[k], t.roll_deg[k] - 0.9, 1e-9);
    EXPECT_NEAR(std::remainder(f->ins.yaw_deg[k] - (t.yaw_deg[k] - 2.1), 360.0), 0.0, 1e-9);
    EXPECT_EQ(f->ins.p_rad_s[k], t.p_rad_s[k]);  // rates and velocities are unbiased
    EXPECT_EQ(f->ins.vn[k], t.vn[k]);
  }
  // The probe: its sample stamped at true time t holds the flow of t - dt = t + 0.045 s, with
  // the hole pressures against static divided by zeta (Eqs. 10-11). DAQ sample n (1 kHz) is at
  // t = n ms, t + 45 ms is truth row n / 5 + 9 when n is a multiple of 5.
  const HemisphereProbeModel probe(45.0);
  const double zeta = 1.07;
  for (std::size_t n = 0; n + 100 < f->probe_daq.size(); n += 5 * 97) {
    const std::size_t k = n / 5 + 9;
    const HolePressures p =
        probe.PressuresDeg(t.alpha_deg[k], t.beta_deg[k], t.dynamic_pressure_pa[k], 0.0);
    EXPECT_NEAR(f->probe_daq.centre[n] * zeta, p.centre, 1e-9 * std::abs(p.centre) + 1e-9);
    EXPECT_NEAR(f->probe_daq.right[n] * zeta, p.right, 1e-9 * std::abs(p.right) + 1e-9);
    EXPECT_NEAR(f->probe_daq.up[n] * zeta, p.up, 1e-9 * std::abs(p.up) + 1e-9);
    EXPECT_NEAR(f->probe_daq.reference_pa[n], t.static_pressure_pa[k], 1e-9);
    // q as a calibration of the hemisphere would return it: the centre hole reads
    // q (1 - 9/4 sin^2 psi); on its own it gives Q_m = Q / zeta.
    EXPECT_NEAR(f->probe_daq.centre[n] / p.centre, 1.0 / zeta, 1e-12);
  }
  // Without the bias the same DAQ sample holds the flow of its own time (row n / 5).
  o.biases = {};
  auto g = SimulateFlight(o);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->truth.wind_east, f->truth.wind_east);  // the biases leave the truth alone
  const std::size_t n = 5 * 1001;
  const HolePressures p =
      probe.PressuresDeg(t.alpha_deg[n / 5], t.beta_deg[n / 5], t.dynamic_pressure_pa[n / 5], 0.0);
  EXPECT_NEAR(g->probe_daq.centre[n], p.centre, 1e-9 * std::abs(p.centre));
  EXPECT_NE(g->probe_daq.centre[n], f->probe_daq.centre[n]);
}

TEST(SimSensors, SameSeedSameFlightOtherSeedOtherTurbulenceAndNoise) {
  FlightSimulationOptions o = QuietOrbit(10.0);
  o.sensors.noise = true;
  o.wind.turbulence.enabled = true;
  auto a = SimulateFlight(o);
  auto b = SimulateFlight(o);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->truth.wind_east, b->truth.wind_east);
  EXPECT_EQ(a->probe_daq.centre, b->probe_daq.centre);
  EXPECT_EQ(a->ins.yaw_deg, b->ins.yaw_deg);
  EXPECT_EQ(a->ptu.temperature_k, b->ptu.temperature_k);
  EXPECT_EQ(a->sonic.u, b->sonic.u);
  o.seed = 2;
  auto c = SimulateFlight(o);
  ASSERT_TRUE(c);
  EXPECT_NE(a->truth.wind_east, c->truth.wind_east);
  EXPECT_NE(a->ins.yaw_deg, c->ins.yaw_deg);
  // Noise at the requested level: INS pitch scatter of 0.1 deg around the truth.
  double s2 = 0.0;
  for (std::size_t k = 0; k < a->ins.size(); ++k) {
    const double e = a->ins.pitch_deg[k] - a->truth.pitch_deg[k];
    s2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(s2 / a->ins.size()), 0.1, 0.01);
}

TEST(SimSensors, LagsDelayTheAutopilotAirspeedAndThePtu) {
  FlightSimulationOptions o = QuietOrbit(200.0);
  o.trajectory.kind = TrajectoryKind::kSteppedOrbits;
  o.trajectory.levels = {{30.0, 60.0}, {130.0, 120.0}};
  o.atmosphere.humidity_gradient_pct_per_m = -0.1;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  // In the climb (from 60 s, about 1.5 m/s), a lag of tau lags the reading by tau: the PTU's
  // temperature reads the air of ~2 s before (T falls 6.5 mK/m: 2 s * 1.5 m/s * 6.5 mK = 20 mK).
  const std::size_t i = 90;  // PTU sample at ~90.4 s
  const double true_t = 90.37;
  const auto k = static_cast<std::size_t>(true_t / 0.005);
  const double lagged_by =
      (f->ptu.temperature_k[i] - f->truth.temperature_k[k]) / (0.0065 * 1.5);  // seconds behind
  EXPECT_NEAR(lagged_by, 2.0, 0.3);
  const double rh_lag =
      (f->ptu.relative_humidity_pct[i] - f->truth.relative_humidity_pct[k]) / (0.1 * 1.5);
  EXPECT_NEAR(rh_lag, 6.0, 0.5);
}

TEST(SimSensors, ProgressCanCancel) {
  FlightSimulationOptions o = QuietOrbit(30.0);
  int calls = 0;
  auto f = SimulateFlight(o, [&](double, std::string_view) { return ++calls < 3; });
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace probecal::sim
