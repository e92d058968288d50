// A synthetic flight processed up to the aligned streams, with the probe's clock tied to the
// reference by its true offset (as a DAQ stamped by GPS time would be), so a bias dt injected
// by the simulation stays for the correction to find; and the truth to judge the result.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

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

}  // namespace probecal::bias_test
