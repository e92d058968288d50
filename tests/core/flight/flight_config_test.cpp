// FLIGHT.json: paths resolve against the file's folder, typos and bad values are errors that name
// the member.
#include "probecal/core/flight/flight_config.hpp"

#include <gtest/gtest.h>

#include <string>

namespace probecal::flight {
namespace {

constexpr const char* kMinimal = R"({
  "schema": "probecal.flight", "schema_version": 1,
  "flight_id": "F1", "platform_name": "SYN01",
  "calibration": {"file": "cal/kirk.json"},
  "streams": {
    "probe_daq": {"file": "probe_daq.csv"},
    "ins": {"file": "ins.vn300"},
    "autopilot": {"file": "/abs/autopilot.bin", "format": "dataflash"},
    "ptu": {"file": "imet.txt", "format": "imet-xq"}
  },
  "lever_arm_m": [0.5, 0.0, -0.1],
  "probe_mounting_deg": {"pitch": 2.0},
  "output_rate_hz": 100,
  "alignment": {"probe_daq": {"method": "fixed", "offset_s": 1.5}, "max_lag_s": 20}
})";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(FlightConfig, ReadsMembersAndResolvesPathsAgainstTheFilesFolder) {
  auto c = ParseFlightConfig(kMinimal, "/data/f1/flight.json");
  ASSERT_TRUE(c) << c.error().ToString();
  EXPECT_EQ(c->flight_id, "F1");
  EXPECT_EQ(c->calibration.file, std::filesystem::path("/data/f1/cal/kirk.json"));
  EXPECT_FALSE(c->calibration.FromDatabase());
  EXPECT_EQ(c->probe_daq.file, std::filesystem::path("/data/f1/probe_daq.csv"));
  EXPECT_EQ(c->probe_daq.units, "Pa");
  EXPECT_EQ(c->ins.format, "vn300");
  EXPECT_EQ(c->autopilot.file, std::filesystem::path("/abs/autopilot.bin"));
  EXPECT_FALSE(c->sonic.present());
  EXPECT_DOUBLE_EQ(c->lever_arm_m[0], 0.5);
  EXPECT_DOUBLE_EQ(c->probe_mounting_deg[1], 2.0);
  EXPECT_DOUBLE_EQ(c->output_rate_hz, 100.0);
  EXPECT_EQ(c->alignment.probe_daq.method, StreamAlignment::Method::kFixed);
  EXPECT_DOUBLE_EQ(c->alignment.probe_daq.offset_s, 1.5);
  EXPECT_DOUBLE_EQ(c->alignment.max_lag_s, 20.0);
  EXPECT_EQ(c->alignment.ins.method, StreamAlignment::Method::kAuto);
}

// Issue 20: the site's ground altitude (the INS's datum) and the ground reference's height.
TEST(FlightConfig, SiteGivesTheGroundAndTheReferenceHeight) {
  auto none = ParseFlightConfig(kMinimal, "/d/flight.json");
  ASSERT_TRUE(none) << none.error().ToString();
  EXPECT_FALSE(none->site.ground_altitude_m);
  EXPECT_FALSE(none->site.reference_height_m);
  auto c =
      ParseFlightConfig(Replace(kMinimal, "\"output_rate_hz\": 100",
                                "\"output_rate_hz\": 100, \"site\": {\"ground_altitude_m\": 362.5, "
                                "\"reference_height_m\": 10, \"geoid_undulation_m\": -47.2}"),
                        "/d/flight.json");
  ASSERT_TRUE(c) << c.error().ToString();
  EXPECT_EQ(c->site.ground_altitude_m, 362.5);
  EXPECT_EQ(c->site.reference_height_m, 10.0);
  EXPECT_EQ(c->site.geoid_undulation_m, -47.2);
}

TEST(FlightConfig, CalibrationFromTheProbeLibrary) {
  auto c = ParseFlightConfig(
      Replace(kMinimal, R"({"file": "cal/kirk.json"})", R"({"probe": "Kirk", "version": 3})"),
      "/d/flight.json");
  ASSERT_TRUE(c) << c.error().ToString();
  EXPECT_TRUE(c->calibration.FromDatabase());
  EXPECT_EQ(c->calibration.probe, "Kirk");
  EXPECT_EQ(c->calibration.version, 3);
}

struct BadCase {
  const char* from;
  const char* to;
  const char* expected;  // part of the message
};

TEST(FlightConfig, BadMembersAreNamedInTheError) {
  const BadCase cases[] = {
      {"\"lever_arm_m\"", "\"lever_arm\"", "lever_arm: unknown member"},
      {"[0.5, 0.0, -0.1]", "[0.5, 0.0]", "lever_arm_m: expected 3 numbers"},
      {"\"output_rate_hz\": 100", "\"output_rate_hz\": 0", "output_rate_hz"},
      {"\"format\": \"dataflash\"", "\"format\": \"csv\"", "streams.autopilot.format"},
      {R"({"file": "cal/kirk.json"})", R"({"file": "a", "probe": "b"})", "calibration: give"},
      {"\"method\": \"fixed\", \"offset_s\": 1.5", "\"method\": \"fixed\"",
       "alignment.probe_daq: missing member 'offset_s'"},
      {"\"ins\": {\"file\": \"ins.vn300\"},", "", "streams.ins: an INS file is required"},
      {"{\"file\": \"probe_daq.csv\"}", "{\"file\": \"p.csv\", \"units\": \"V\"}",
       "transducer map"},
      {"\"schema_version\": 1", "\"schema_version\": 2", "version 2 is not supported"},
      {"\"pitch\": 2.0", "\"pitch\": 60", "probe_mounting_deg"},
      // Issue 20: the site of the heights above ground.
      {"\"output_rate_hz\": 100", "\"output_rate_hz\": 100, \"site\": 300",
       "site: expected an object"},
      {"\"output_rate_hz\": 100", "\"output_rate_hz\": 100, \"site\": {\"ground_m\": 3}",
       "site.ground_m: unknown member"},
      {"\"output_rate_hz\": 100", "\"output_rate_hz\": 100, \"site\": {\"reference_height_m\": -2}",
       "site.reference_height_m"},
      {"\"output_rate_hz\": 100",
       "\"output_rate_hz\": 100, \"site\": {\"ground_altitude_m\": \"high\"}",
       "site.ground_altitude_m"},
      {"\"output_rate_hz\": 100",
       "\"output_rate_hz\": 100, \"site\": {\"geoid_undulation_m\": 300}",
       "site.geoid_undulation_m"},
  };
  for (const BadCase& bad : cases) {
    auto c = ParseFlightConfig(Replace(kMinimal, bad.from, bad.to), "/d/flight.json");
    ASSERT_FALSE(c) << bad.to;
    EXPECT_NE(c.error().ToString().find(bad.expected), std::string::npos) << c.error().ToString();
    EXPECT_NE(c.error().ToString().find("/d/flight.json"), std::string::npos);
  }
}

TEST(FlightConfig, InvalidJsonGivesTheByteOffset) {
  auto c = ParseFlightConfig("{\"schema\": ", "/d/flight.json");
  ASSERT_FALSE(c);
  EXPECT_GE(c.error().offset, 0);
}

// Regression (issue 5, fuzz target flight_config): a number beyond a double made nlohmann
// throw out_of_range (406), which escaped the parser and aborted the process.
TEST(FlightConfig, NumberOverflowIsAnErrorNotAnException) {
  auto c = ParseFlightConfig("{\n  \"schema5\":11111111e1111111111111111111111, \"x\": 1}",
                             "/d/flight.json");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("invalid JSON"), std::string::npos) << c.error().message;
}

TEST(FlightConfig, VoltsWithATransducerMap) {
  auto c = ParseFlightConfig(Replace(kMinimal, "{\"file\": \"probe_daq.csv\"}",
                                     R"({"file": "p.csv", "units": "V", "transducers": [
                 {"pa_per_volt": 1000}, {"pa_per_volt": 1000}, {"pa_per_volt": 1000},
                 {"pa_per_volt": 1000}, {"pa_per_volt": 1000, "zero_offset_v": 0.25}]})"),
                             "/d/flight.json");
  ASSERT_TRUE(c) << c.error().ToString();
  ASSERT_TRUE(c->probe_daq.transducers);
  EXPECT_DOUBLE_EQ((*c->probe_daq.transducers)[4].zero_offset_v, 0.25);
}

}  // namespace
}  // namespace probecal::flight
