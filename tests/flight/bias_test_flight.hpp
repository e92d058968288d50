// A synthetic flight processed up to the aligned streams, with the probe's clock tied to the
// reference by its true offset (as a DAQ stamped by GPS time would be), so a bias dt injected
// by the simulation stays for the correction to find; and the truth to judge the result.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>

#include <filesystem>
#include <string>

#include "probecal/calibration/synthetic_flight_files.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/flight/truth_check.hpp"

namespace probecal::bias_test {

struct BiasedFlight {
  flight::FlightConfig config;
  flight::AlignedFlight aligned;
  ProbeCalibration calibration;
  sim::TruthFile truth;
  bool ok = false;
};

inline BiasedFlight SimulateAligned(const sim::FlightSimulationOptions& options,
                                    const std::string& name) {
  BiasedFlight out;
  auto flight = sim::SimulateFlight(options);
  EXPECT_TRUE(flight) << flight.error().ToString();
  if (!flight) return out;
  // ctest runs every test in its own process, in parallel: one directory per process.
  const auto dir = std::filesystem::path(testing::TempDir()) /
                   ("bias-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  auto fit = calibration::WriteSyntheticFlightFiles(*flight, dir, {});
  EXPECT_TRUE(fit) << fit.error().ToString();
  auto config = flight::ReadFlightConfig(dir / "flight.json");
  EXPECT_TRUE(config) << config.error().ToString();
  auto bytes = ReadFileBytes(dir / "truth.csv");
  EXPECT_TRUE(bytes);
  if (!fit || !config || !bytes) return out;
  auto truth = sim::ReadTruthCsv(*bytes);
  EXPECT_TRUE(truth) << truth.error().ToString();
  if (!truth) return out;
  double reference = 0.0, probe = 0.0;
  for (const auto& c : truth->clocks) {
    if (c.sensor == "autopilot") reference = c.offset_s;
    if (c.sensor == "probe_daq") probe = c.offset_s;
  }
  config->alignment.probe_daq.method = flight::StreamAlignment::Method::kFixed;
  config->alignment.probe_daq.offset_s = reference - probe;
  auto streams = flight::LoadFlightStreams(*config);
  EXPECT_TRUE(streams) << streams.error().ToString();
  if (!streams) return out;
  auto aligned = flight::AlignFlight(*config, *streams, fit->calibration);
  EXPECT_TRUE(aligned) << aligned.error().ToString();
  if (!aligned) return out;
  out.config = std::move(*config);
  out.aligned = std::move(*aligned);
  out.calibration = fit->calibration;
  out.truth = std::move(*truth);
  out.ok = true;
  std::filesystem::remove_all(dir);
  return out;
}

// The corrected wind's RMSE against the truth (the largest of the three components).
inline double WindRmse(const BiasedFlight& f, const flight::BiasParameters& b) {
  auto wind = flight::ComputeFlightWind(f.config, f.aligned, f.calibration, b);
  EXPECT_TRUE(wind) << wind.error().ToString();
  if (!wind) return 1e9;
  auto cmp = flight::CompareWithTruth(wind->wind, f.aligned, f.truth, 8.0);
  EXPECT_TRUE(cmp) << cmp.error().ToString();
  if (!cmp) return 1e9;
  return std::max({cmp->east.rmse, cmp->north.rmse, cmp->up.rmse});
}

// A laminar orbit with sensor noise and the airspeed changes the INS check needs.
inline sim::FlightSimulationOptions LaminarOrbit(double duration_s, std::uint64_t seed) {
  sim::FlightSimulationOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  o.trajectory.kind = sim::TrajectoryKind::kOrbit;
  o.trajectory.altitude_agl_m = 50.0;
  o.trajectory.airspeed_changes = {{60.0, 20.0}, {160.0, 17.0}, {260.0, 19.0}};
  o.wind.speed_mps = 5.0;
  o.wind.from_direction_deg = 230.0;
  o.sensors.autopilot.airspeed_lag_s = 0.0;
  o.sensors.ins.velocity_noise_mps = 0.01;
  o.sensors.ins.pitch_roll_noise_deg = 0.02;
  o.sensors.ins.heading_noise_deg = 0.05;
  o.sensors.probe_daq.noise_pa = 0.5;
  o.biases = sim::BiasOptions::Paper000();
  return o;
}

// Paper 000 Table 1, sUAS 2 at 10:10 MDT: the largest clock bias it reports for a profile.
inline sim::BiasOptions TableOneBiases() { return {-3.9, 0.78, 1.3, 1.15, 2.6}; }

// Turbulence of issue 6 acceptance 3: sigma 0.5 m/s, L 100 m; the airframe follows the gusts
// slower than 1.5 s, which disturbs its attitude and ground track.
inline sim::TurbulenceOptions IssueSixTurbulence() {
  sim::TurbulenceOptions t;
  t.enabled = true;
  t.sigma_u_mps = t.sigma_v_mps = t.sigma_w_mps = 0.5;
  t.uw_covariance_m2_s2 = -0.05;
  t.integral_length_m = 100.0;
  return t;
}

inline sim::FlightSimulationOptions TurbulentOrbit(double duration_s, std::uint64_t seed) {
  auto o = LaminarOrbit(duration_s, seed);
  o.wind.turbulence = IssueSixTurbulence();
  return o;
}

// Orbits at three altitudes joined by climbs (paper 001's stepped profile), in turbulence.
inline sim::FlightSimulationOptions SteppedTurbulent(std::uint64_t seed) {
  auto o = LaminarOrbit(620.0, seed);
  o.trajectory.kind = sim::TrajectoryKind::kSteppedOrbits;
  o.trajectory.levels = {{40.0, 200.0}, {100.0, 200.0}, {160.0, 200.0}};
  o.trajectory.climb_rate_mps = 2.0;
  o.trajectory.airspeed_changes.clear();
  o.wind.turbulence = IssueSixTurbulence();
  o.biases = TableOneBiases();
  return o;
}

// A racetrack with 1.2 km legs: a direction change every ~80 s (Eq. 15's case).
inline sim::FlightSimulationOptions StraightLegs(std::uint64_t seed) {
  auto o = LaminarOrbit(500.0, seed);
  o.trajectory.kind = sim::TrajectoryKind::kRacetrack;
  o.trajectory.leg_length_m = 1200.0;
  o.trajectory.leg_heading_deg = 30.0;
  return o;
}

}  // namespace probecal::bias_test
