// Issue 5 acceptance on synthetic flights: files in the real formats -> FLIGHT.json -> aligned
// streams -> wind, judged against the simulation's truth. Without injected biases the wind is
// within 0.05 m/s RMSE of the truth and the clock offsets within 2 ms (the INS; the probe within
// issue 24's 5 ms where only the autopilot airspeed ties it); a lagged autopilot airspeed is
// modelled (issue 24), and the report says which signals the offset came from.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "probecal/calibration/synthetic_flight_files.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/flight/truth_check.hpp"

namespace probecal {
namespace {

struct Processed {
  flight::FlightProduct product;
  flight::TruthComparison truth;
};

sim::FlightSimulationOptions Orbit(double duration_s, std::uint64_t seed) {
  sim::FlightSimulationOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  o.trajectory.kind = sim::TrajectoryKind::kOrbit;
  o.trajectory.altitude_agl_m = 50.0;
  // Airspeed changes tie the probe's clock to the autopilot's (an orbit repeats every lap).
  o.trajectory.airspeed_changes = {{30.0, 20.0}, {80.0, 17.0}, {130.0, 19.0}, {170.0, 18.0}};
  o.wind.speed_mps = 4.0;
  o.wind.from_direction_deg = 230.0;
  o.sensors.autopilot.airspeed_lag_s = 0.0;
  // White noise at 200 Hz of an INS with 0.3 deg heading accuracy would be 0.1 m/s of wind by
  // itself; real INS errors are slow. Small white noise keeps every stage exercised.
  o.sensors.ins.velocity_noise_mps = 0.01;
  o.sensors.ins.pitch_roll_noise_deg = 0.02;
  o.sensors.ins.heading_noise_deg = 0.05;
  o.sensors.probe_daq.noise_pa = 0.5;
  return o;
}

Processed SimulateAndProcess(const sim::FlightSimulationOptions& options, const std::string& name) {
  Processed out;
  auto flight = sim::SimulateFlight(options);
  EXPECT_TRUE(flight) << flight.error().ToString();
  if (!flight) return out;
  const auto dir = std::filesystem::path(testing::TempDir()) / ("flight-" + name);
  std::filesystem::remove_all(dir);
  auto fit = calibration::WriteSyntheticFlightFiles(*flight, dir, {});
  EXPECT_TRUE(fit) << fit.error().ToString();
  auto config = flight::ReadFlightConfig(dir / "flight.json");
  EXPECT_TRUE(config) << config.error().ToString();
  if (!fit || !config) return out;
  auto product = flight::ProcessFlight(*config, fit->calibration);
  EXPECT_TRUE(product) << product.error().ToString();
  if (!product) return out;
  auto truth_bytes = ReadFileBytes(dir / "truth.csv");
  EXPECT_TRUE(truth_bytes);
  auto truth = sim::ReadTruthCsv(*truth_bytes);
  EXPECT_TRUE(truth) << truth.error().ToString();
  auto cmp = flight::CompareWithTruth(product->result.wind, product->aligned, *truth);
  EXPECT_TRUE(cmp) << cmp.error().ToString();
  out.product = std::move(*product);
  if (cmp) out.truth = *cmp;
  std::filesystem::remove_all(dir);
  return out;
}

const flight::OffsetError* Offset(const flight::TruthComparison& c, const char* stream) {
  for (const auto& o : c.offsets) {
    if (o.stream == stream) return &o;
  }
  return nullptr;
}

TEST(FlightPipeline, LaminarOrbitWindWithinFiveCentimetresAndOffsetsWithinTwoMs) {
  const Processed p = SimulateAndProcess(Orbit(200.0, 3), "laminar");
  ASSERT_GT(p.truth.samples, 30000u);
  EXPECT_LE(p.truth.east.rmse, 0.05);
  EXPECT_LE(p.truth.north.rmse, 0.05);
  EXPECT_LE(p.truth.up.rmse, 0.05);
  const auto* probe = Offset(p.truth, "probe_daq");
  const auto* ins = Offset(p.truth, "ins");
  ASSERT_TRUE(probe && ins);
  EXPECT_LT(std::abs(probe->error_s), 0.002) << probe->found_s << " vs " << probe->true_s;
  EXPECT_LT(std::abs(ins->error_s), 0.002) << ins->found_s << " vs " << ins->true_s;
  // The probe was tied by correlation, and the report names what was correlated.
  const auto& probe_report = p.product.aligned.offsets[1];
  EXPECT_EQ(probe_report.stream, "probe_daq");
  EXPECT_EQ(probe_report.method, "correlate");
  EXPECT_NE(probe_report.signals.find("ARSP"), std::string::npos);
  EXPECT_GT(probe_report.peak_correlation, 0.9);
}

TEST(FlightPipeline, TurbulentSteppedOrbitsStayWithinFiveCentimetres) {
  sim::FlightSimulationOptions o = Orbit(240.0, 5);
  o.trajectory.kind = sim::TrajectoryKind::kSteppedOrbits;
  o.trajectory.levels = {{40.0, 60.0}, {90.0, 60.0}, {60.0, 60.0}};
  o.wind.turbulence.enabled = true;
  o.wind.turbulence.sigma_u_mps = 0.8;
  o.wind.turbulence.sigma_v_mps = 0.6;
  o.wind.turbulence.sigma_w_mps = 0.4;
  const Processed p = SimulateAndProcess(o, "turbulent");
  ASSERT_GT(p.truth.samples, 30000u);
  EXPECT_LE(p.truth.east.rmse, 0.05);
  EXPECT_LE(p.truth.north.rmse, 0.05);
  EXPECT_LE(p.truth.up.rmse, 0.05);
  const auto* probe = Offset(p.truth, "probe_daq");
  const auto* ins = Offset(p.truth, "ins");
  ASSERT_TRUE(probe && ins);
  // In turbulence only the autopilot airspeed ties the probe (ArduPilot's read-period means, a
  // pitot 0.35 m behind the tip): issue 24's 5 ms over the whole flight, within 3 sigma.
  EXPECT_LT(std::abs(probe->max_error_s), 0.005);
  EXPECT_LE(std::abs(probe->error_s), 3.0 * probe->uncertainty_s);
  EXPECT_LT(std::abs(ins->error_s), 0.002);
  // The INS is tied by its GPS time; its velocities against the GPS's check it.
  EXPECT_EQ(p.product.aligned.offsets[0].method, "utc");
  EXPECT_NE(p.product.aligned.offsets[0].signals.find("check"), std::string::npos);
  EXPECT_LT(std::abs(p.product.aligned.offsets[0].lag_s), 0.005);
}

TEST(FlightPipeline, Issue24LaggedAutopilotAirspeedIsModelledNotAbsorbed) {
  // Issue 24: an autopilot airspeed lagged by a first-order 0.3 s (read-period means of
  // ArduPilot 4.x on top) used to move the probe's offset by ~0.3 s. The lag is estimated with
  // the offset, reported and warned about, and the probe's clock holds.
  sim::FlightSimulationOptions o = Orbit(200.0, 7);
  o.sensors.autopilot.airspeed_lag_s = 0.3;
  const Processed p = SimulateAndProcess(o, "lagged");
  const auto* probe = Offset(p.truth, "probe_daq");
  ASSERT_TRUE(probe);
  EXPECT_LT(std::abs(probe->max_error_s), 0.005) << probe->error_s;
  EXPECT_LE(std::abs(probe->error_s), 3.0 * probe->uncertainty_s + 1e-4);
  const flight::ClockOffset& c = p.product.aligned.offsets[1];
  EXPECT_NEAR(c.reference_time_constant_s, 0.3, 0.15);
  EXPECT_NE(c.signals.find("autopilot airspeed"), std::string::npos);
  bool warned = false;
  for (const std::string& w : p.product.aligned.warnings) {
    warned = warned || w.find("lags the probe") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

TEST(FlightPipeline, AlignmentRefusesALaminarOrbitWithoutAirspeedChanges) {
  sim::FlightSimulationOptions o = Orbit(120.0, 9);
  o.trajectory.airspeed_changes.clear();
  auto flight = sim::SimulateFlight(o);
  ASSERT_TRUE(flight);
  const auto dir = std::filesystem::path(testing::TempDir()) / "flight-flat";
  std::filesystem::remove_all(dir);
  auto fit = calibration::WriteSyntheticFlightFiles(*flight, dir, {});
  ASSERT_TRUE(fit);
  auto config = flight::ReadFlightConfig(dir / "flight.json");
  ASSERT_TRUE(config);
  auto product = flight::ProcessFlight(*config, fit->calibration);
  ASSERT_FALSE(product);  // a weak or ambiguous peak is an error, not a guess
  EXPECT_NE(product.error().message.find("probe_daq"), std::string::npos)
      << product.error().message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace probecal
