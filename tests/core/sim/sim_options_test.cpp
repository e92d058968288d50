// Options of the synthetic flight: validation messages name the field, scenario files parse,
// and truth.csv round-trips exactly with clear errors.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "probecal/core/sim/flight_files.hpp"
#include "probecal/core/sim/options.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/core/sim/truth_csv.hpp"
#include "sim_test_helpers.hpp"

namespace probecal::sim {
namespace {

using nlohmann::json;

std::string ErrorOf(const FlightSimulationOptions& o) {
  auto s = o.Validate();
  return s ? std::string() : s.error().message;
}

TEST(SimOptions, DefaultsAreValidAndErrorsNameTheField) {
  EXPECT_EQ(ErrorOf(FlightSimulationOptions{}), "");
  struct Case {
    void (*change)(FlightSimulationOptions&);
    const char* field;
  };
  const Case cases[] = {
      {[](FlightSimulationOptions& o) { o.trajectory.radius_m = -1.0; }, "trajectory.radius_m"},
      {[](FlightSimulationOptions& o) { o.duration_s = 0.0; }, "duration_s"},
      {[](FlightSimulationOptions& o) { o.trajectory.kind = TrajectoryKind::kSteppedOrbits; },
       "trajectory.levels"},
      {[](FlightSimulationOptions& o) {
         o.trajectory.kind = TrajectoryKind::kSpiral;
         o.trajectory.spiral_top_agl_m = 10.0;
       },
       "trajectory.spiral_top_agl_m"},
      {[](FlightSimulationOptions& o) { o.wind.speed_mps = 14.0; }, "wind.speed_mps"},
      {[](FlightSimulationOptions& o) { o.wind.turbulence.uw_covariance_m2_s2 = -0.7; },
       "wind.turbulence.uw_covariance_m2_s2"},
      {[](FlightSimulationOptions& o) { o.wind.turbulence.shells = 1; }, "wind.turbulence.shells"},
      {[](FlightSimulationOptions& o) {
         o.wind.turbulence.enabled = true;
         o.wind.turbulence.min_wavelength_m = 0.1;
       },
       "wind.turbulence.min_wavelength_m"},
      {[](FlightSimulationOptions& o) { o.aircraft.lever_arm_m[1] = 1e9; },
       "aircraft.lever_arm_m[1]"},
      {[](FlightSimulationOptions& o) { o.sensors.ins.rate_hz = 0.0; }, "sensors.ins.rate_hz"},
      {[](FlightSimulationOptions& o) { o.sensors.probe_daq.noise_pa = -1.0; },
       "sensors.probe_daq.noise_pa"},
      {[](FlightSimulationOptions& o) { o.sensors.autopilot.clock.drift_ppm = 5000.0; },
       "sensors.autopilot.clock.drift_ppm"},
      {[](FlightSimulationOptions& o) { o.biases.dt_s = 6.0; }, "biases.dt_s"},
      {[](FlightSimulationOptions& o) { o.biases.zeta = std::nan(""); }, "biases.zeta"},
  };
  for (const Case& c : cases) {
    FlightSimulationOptions o;
    c.change(o);
    const std::string e = ErrorOf(o);
    EXPECT_EQ(e.rfind(c.field, 0), 0u) << "expected an error on " << c.field << ", got: " << e;
    auto f = SimulateFlight(o);
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().code, ErrorCode::kInvalidArgument);
  }
}

json Scenario(const std::string& name) {
  std::ifstream in(std::string(PROBECAL_SOURCE_DIR) + "/resources/flights/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());
}

TEST(SimOptions, ShippedScenariosParse) {
  auto a = ParseSimulationOptions(Scenario("orbit-laminar.json"));
  ASSERT_TRUE(a) << a.error().ToString();
  EXPECT_EQ(a->flight_id, "orbit-laminar");
  EXPECT_EQ(a->trajectory.kind, TrajectoryKind::kOrbit);
  EXPECT_EQ(a->trajectory.altitude_agl_m, 20.0);
  EXPECT_FALSE(a->wind.turbulence.enabled);
  EXPECT_EQ(a->biases.dtheta_deg, -6.4);
  EXPECT_EQ(a->biases.dt_s, -0.045);
  auto b = ParseSimulationOptions(Scenario("stepped-turbulent.json"));
  ASSERT_TRUE(b) << b.error().ToString();
  EXPECT_EQ(b->seed, 7u);
  EXPECT_EQ(b->trajectory.kind, TrajectoryKind::kSteppedOrbits);
  ASSERT_EQ(b->trajectory.levels.size(), 3u);
  EXPECT_EQ(b->trajectory.levels[1].altitude_agl_m, 120.0);
  EXPECT_EQ(b->trajectory.levels[1].dwell_s, 120.0);
  EXPECT_EQ(b->wind.shear, ShearProfile::kPowerLaw);
  EXPECT_TRUE(b->wind.turbulence.enabled);
  EXPECT_EQ(b->wind.turbulence.uw_covariance_m2_s2, -0.12);
  EXPECT_EQ(b->sensors.probe_daq.clock.drift_ppm, 30.0);
  EXPECT_EQ(b->sensors.autopilot.clock.offset_s, 95.0);
  EXPECT_EQ(b->sensors.sonic.height_m, 15.0);
  EXPECT_EQ(b->sensors.ins.rate_hz, 200.0);  // untouched defaults stay
}

TEST(SimOptions, ParseErrorsNameThePath) {
  auto err = [](const std::string& text) {
    auto r = ParseSimulationOptions(json::parse(text));
    return r ? std::string("OK") : r.error().message;
  };
  EXPECT_NE(err(R"({"format": "probecal.flight", "version": 1})").find("format"),
            std::string::npos);
  EXPECT_NE(err(R"({"format": "probecal.flight-simulation", "version": 2})").find("version 2"),
            std::string::npos);
  const std::string head = R"({"format": "probecal.flight-simulation", "version": 1, )";
  EXPECT_EQ(err(head + R"("trajectory": {"radiuss": 3}})"), "trajectory.radiuss: unknown member");
  EXPECT_EQ(err(head + R"("trajectory": {"kind": "circle"}})").rfind("trajectory.kind", 0), 0u);
  EXPECT_EQ(err(head + R"("wind": {"turbulence": {"shells": 2.5}}})"),
            "wind.turbulence.shells: expected an integer");
  EXPECT_EQ(err(head + R"("sensors": {"ins": {"clock": {"drift": 1}}}})"),
            "sensors.ins.clock.drift: unknown member");
  EXPECT_EQ(err(head + R"("aircraft": {"lever_arm_m": [1, 2]}})"),
            "aircraft.lever_arm_m: expected [x, y, z] (3 numbers)");
  EXPECT_EQ(err(head + R"("seed": -3})"), "seed: expected an integer >= 0");
  EXPECT_EQ(err(head + R"("duration_s": -3})").rfind("duration_s must be", 0), 0u);
  EXPECT_EQ(err(head + R"("duration_s": 30})"), "OK");
}

TEST(SimTruthCsv, RoundTripsExactly) {
  FlightSimulationOptions o = testing::QuietOrbit(5.0);
  o.wind.turbulence.enabled = true;
  o.biases = BiasOptions::Paper000();
  o.aircraft.probe_pitch_deg = -2.5;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f);
  const std::string csv = WriteTruthCsv(*f);
  auto back = ReadTruthCsv(csv);
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_EQ(back->truth.time_unix_s, f->truth.time_unix_s);
  EXPECT_EQ(back->truth.wind_up, f->truth.wind_up);
  EXPECT_EQ(back->truth.yaw_deg, f->truth.yaw_deg);
  EXPECT_EQ(back->truth.relative_humidity_pct, f->truth.relative_humidity_pct);
  ASSERT_EQ(back->clocks.size(), 6u);
  EXPECT_EQ(back->clocks[0].sensor, "probe_daq");
  EXPECT_EQ(back->clocks[0].offset_s, f->clocks[0].offset_s);
  EXPECT_EQ(back->biases.zeta, 1.07);
  EXPECT_EQ(back->biases.dt_s, -0.045);
  EXPECT_EQ(back->lever_arm_m[0], 0.6);
  EXPECT_EQ(back->probe_mounting_deg[1], -2.5);
}

TEST(SimTruthCsv, ReaderErrorsNameTheLine) {
  FlightSimulationOptions o = testing::QuietOrbit(1.0);
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f);
  const std::string csv = WriteTruthCsv(*f);
  EXPECT_EQ(ReadTruthCsv("time,lat\n1,2\n").error().line, 1);
  // A damaged number on the second data row (line 13: magic, 6 clocks, 3 meta, header, row).
  std::string bad = csv;
  std::size_t pos = 0;
  for (int i = 0; i < 12; ++i) pos = bad.find('\n', pos) + 1;
  bad.insert(pos, "x");
  auto r = ReadTruthCsv(bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 13);
  EXPECT_NE(r.error().message.find("time_unix_s"), std::string::npos);
  // A short row.
  std::string short_row = csv.substr(0, csv.size() - 1) + "\n1,2,3\n";
  auto s = ReadTruthCsv(short_row);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("fields"), std::string::npos);
  // A missing column.
  std::string missing = csv;
  const std::size_t at = missing.find(",wind_up");
  missing.replace(at, 8, ",wind_upp");
  auto m = ReadTruthCsv(missing);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "missing column 'wind_up'");
}

}  // namespace
}  // namespace probecal::sim

namespace probecal::sim {
namespace {

TEST(SimFlightFiles, ConfigurationNamesEveryStream) {
  FlightSimulationOptions o = testing::QuietOrbit(2.0);
  o.aircraft.probe_yaw_deg = 1.5;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f);
  const nlohmann::json c = FlightConfigJson(*f, SyntheticFlightFiles{});
  EXPECT_EQ(c["schema"], "probecal.flight");
  EXPECT_EQ(c["schema_version"], 1);
  EXPECT_EQ(c["streams"]["ins"]["format"], "vn300");
  EXPECT_EQ(c["streams"]["autopilot"]["file"], "autopilot.bin");
  EXPECT_EQ(c["streams"]["sonic"]["file"], "sonic.csv");
  EXPECT_EQ(c["lever_arm_m"][0], 0.6);
  EXPECT_EQ(c["probe_mounting_deg"]["yaw"], 1.5);
  EXPECT_EQ(c["truth"], "truth.csv");
  EXPECT_EQ(c["output_rate_hz"], 200.0);
}

}  // namespace
}  // namespace probecal::sim
