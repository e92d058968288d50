// ExtractAutopilotFromUlog on the real PX4 logs. Expected values: the reference decoder
// (tests/core/ulog/ulog_reference.py, which also converts the quaternion with its own code), and
// facts known outside the files: PX4 SITL's default home (47.397742 N, 8.545594 E, 488 m, PX4
// Tools/sitl defaults), the ISA pressure at that height, and the log file name the logger
// printed ("./log/2022-04-29/08_45_27.ulg") against the GPS UTC time.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "probecal/core/ulog/ulog_autopilot.hpp"
#include "probecal/core/ulog/ulog_reader.hpp"
#include "ulog_test_util.hpp"

namespace probecal::ulog {
namespace {

using testing::LoadFixture;
using testing::ULogBuilder;

flight::AutopilotSeries ExtractFixture(const std::string& name) {
  const auto log = ReadULog(LoadFixture(name));
  EXPECT_TRUE(log.has_value()) << name;
  if (!log) return {};
  auto series = ExtractAutopilotFromUlog(*log);
  EXPECT_TRUE(series.has_value()) << name << ": " << (series ? "" : series.error().ToString());
  return series ? std::move(*series) : flight::AutopilotSeries{};
}

TEST(ULogAutopilot, SampleLogSmallAttitudeGpsAirspeedBaro) {
  const auto series = ExtractFixture("sample_log_small.ulg");
  // Attitude: reference decoder rows 0 and 1000 (`... vehicle_attitude 0 1000`).
  ASSERT_EQ(series.attitude.time_s.size(), 1298u);
  EXPECT_DOUBLE_EQ(series.attitude.time_s[0], 20.326716);
  EXPECT_NEAR(series.attitude.roll_deg[0], 1.079610154669997, 1e-6);
  EXPECT_NEAR(series.attitude.pitch_deg[0], -0.10982620959680794, 1e-6);
  EXPECT_NEAR(series.attitude.yaw_deg[0], 13.879430944309266, 1e-6);
  EXPECT_NEAR(series.attitude.roll_deg[1000], 1.0263829319099795, 1e-6);
  EXPECT_NEAR(series.attitude.yaw_deg[1000], 2.824233402468161, 1e-6);

  // GPS (reference decoder `... vehicle_gps_position 0`): 32 rows at 5 Hz near Trondheim.
  const auto& gps = series.gps;
  ASSERT_EQ(gps.time_s.size(), 32u);
  EXPECT_DOUBLE_EQ(gps.time_s[0], 20.471648);
  EXPECT_NEAR(gps.lat_deg[0], 63.4170622, 1e-9);  // int32 634170622 x 1e-7
  EXPECT_NEAR(gps.lon_deg[0], 10.4082151, 1e-9);
  EXPECT_NEAR(gps.alt_m[0], 66.814, 1e-9);  // int32 66814 mm
  EXPECT_NEAR(gps.vn[0], 0.047, 1e-6);
  EXPECT_NEAR(gps.ve[0], -0.059, 1e-6);
  EXPECT_NEAR(gps.vd[0], 0.242, 1e-6);
  EXPECT_EQ(gps.status[0], 3);
  EXPECT_NEAR(gps.utc_s[0], 1618986658.600345, 1e-6);  // 2021-04-21 06:30:58.600345 UTC
  ASSERT_TRUE(series.utc_minus_boot_s.has_value());
  EXPECT_NEAR(*series.utc_minus_boot_s, 1618986658.600345 - 20.471648, 1e-6);
  // The UTC clock and the boot clock agree along the log (publication jitter < 20 ms), and the
  // date is after PX4 v1.11.2 (released 2021-01) which wrote the log.
  for (std::size_t i = 0; i < gps.time_s.size(); ++i) {
    EXPECT_NEAR(gps.utc_s[i] - gps.time_s[i], *series.utc_minus_boot_s, 0.02) << i;
  }
  EXPECT_GT(gps.utc_s[0], 1609459200.0);  // 2021-01-01

  // Airspeed: the airspeed topic (IAS), differential pressure matched within 0.1 s from the
  // 1 Hz differential_pressure topic (first sample 21.324594 s, -5.081592559814453 Pa, which
  // coincides with airspeed row 80).
  const auto& airspeed = series.airspeed;
  ASSERT_EQ(airspeed.time_s.size(), 595u);
  EXPECT_FLOAT_EQ(static_cast<float>(airspeed.airspeed_mps[0]), -2.361255407333374f);
  EXPECT_TRUE(std::isnan(airspeed.diff_pressure_pa[0]));
  EXPECT_DOUBLE_EQ(airspeed.time_s[80], 21.324594);
  EXPECT_FLOAT_EQ(static_cast<float>(airspeed.airspeed_mps[80]), -2.8803606033325195f);
  EXPECT_FLOAT_EQ(static_cast<float>(airspeed.diff_pressure_pa[80]), -5.081592559814453f);

  // Baro: vehicle_air_data.
  ASSERT_EQ(series.baro.time_s.size(), 120u);
  EXPECT_DOUBLE_EQ(series.baro.pressure_pa[0], 100294.4921875);
  EXPECT_FLOAT_EQ(static_cast<float>(series.baro.altitude_m[0]), 86.15018463134766f);
  EXPECT_NEAR(series.baro.temperature_k[0], 36.369998931884766 + 273.15, 1e-9);
}

TEST(ULogAutopilot, SitlLogGpsAtTheDefaultHomeAndUtcMatchesTheLogName) {
  const auto series = ExtractFixture("sample_logging_tagged_and_default_params.ulg");
  const auto& gps = series.gps;
  ASSERT_EQ(gps.time_s.size(), 190u);
  EXPECT_EQ(gps.status[0], 0);  // the simulated receiver reports no fix for the first 146 rows
  EXPECT_EQ(gps.status[145], 0);
  EXPECT_EQ(gps.status[146], 2);
  EXPECT_EQ(gps.status.back(), 3);
  for (std::size_t i = 0; i < gps.time_s.size(); ++i) {
    EXPECT_NEAR(gps.lat_deg[i], 47.397742, 2e-6) << i;
    EXPECT_NEAR(gps.lon_deg[i], 8.545594, 2e-6) << i;
    EXPECT_NEAR(gps.alt_m[i], 488.0, 0.1) << i;
  }
  // First fix: row 146, timestamp 8.808 s, UTC 1651221935.754 s.
  ASSERT_TRUE(series.utc_minus_boot_s.has_value());
  EXPECT_NEAR(*series.utc_minus_boot_s, 1651221935.754 - 8.808, 1e-6);
  // The logger opened ./log/2022-04-29/08_45_27.ulg at 0.280 s after boot:
  // 2022-04-29 08:45:27 UTC = 1651221927 Unix seconds.
  EXPECT_NEAR(*series.utc_minus_boot_s + 0.280, 1651221927.0, 1.0);
  // The simulated barometer at the home altitude reads the ISA pressure of 488 m.
  ASSERT_EQ(series.baro.time_s.size(), 202u);
  const double isa_pa = 101325.0 * std::pow(1.0 - 2.25577e-5 * 488.0, 5.25588);
  EXPECT_NEAR(series.baro.pressure_pa[0], isa_pa, 50.0);
  EXPECT_NEAR(series.baro.altitude_m[0], 488.0, 0.5);
  EXPECT_EQ(series.attitude.time_s.size(), 1730u);
  EXPECT_TRUE(series.airspeed.time_s.empty());  // a multicopter SITL: no airspeed sensor
}

TEST(ULogAutopilot, OldLogYawWrapsAndInvalidBaroIsLeftOut) {
  const auto series = ExtractFixture("sample.ulg");
  ASSERT_EQ(series.attitude.time_s.size(), 6461u);
  // reference decoder: roll 2.951755 deg, pitch 6.668236 deg, yaw -33.741467 deg. It does not
  // normalise q, whose norm here is 1 + 1e-7: a difference of up to 1e-5 deg.
  EXPECT_NEAR(series.attitude.roll_deg[0], 2.951755019453396, 1e-5);
  EXPECT_NEAR(series.attitude.pitch_deg[0], 6.668235847160477, 1e-5);
  EXPECT_NEAR(series.attitude.yaw_deg[0], 360.0 - 33.7414672812241, 1e-5);
  for (double yaw : series.attitude.yaw_deg) {
    ASSERT_GE(yaw, 0.0);
    ASSERT_LT(yaw, 360.0);
  }
  // sensor_combined holds the baro part of this 2016 layout, but every row marks it invalid
  // (baro_timestamp_relative = 0x7fffffff; the log says "no barometer found").
  EXPECT_TRUE(series.baro.time_s.empty());
  EXPECT_TRUE(series.gps.time_s.empty());
  EXPECT_FALSE(series.utc_minus_boot_s.has_value());
}

TEST(ULogAutopilot, AirspeedTopicWithOwnDifferentialPressure) {
  // 2017 layout (sample_appended_multiple's definition) with differential_pressure_filtered_pa.
  ULogBuilder b;
  b.Format(
      "airspeed:uint64_t timestamp;float indicated_airspeed_m_s;float true_airspeed_m_s;"
      "float true_airspeed_unfiltered_m_s;float air_temperature_celsius;float confidence;"
      "float differential_pressure_filtered_pa;");
  b.Subscribe(0, 4, "airspeed");
  b.Data(4, ULogBuilder::Le<std::uint64_t>(5'000'000) + ULogBuilder::Le(21.5f) +
                ULogBuilder::Le(22.0f) + ULogBuilder::Le(22.1f) + ULogBuilder::Le(15.0f) +
                ULogBuilder::Le(1.0f) + ULogBuilder::Le(283.25f));
  const auto log = ReadULog(b.bytes());
  ASSERT_TRUE(log.has_value());
  const auto series = ExtractAutopilotFromUlog(*log);
  ASSERT_TRUE(series.has_value()) << series.error().ToString();
  ASSERT_EQ(series->airspeed.time_s.size(), 1u);
  EXPECT_DOUBLE_EQ(series->airspeed.time_s[0], 5.0);
  EXPECT_DOUBLE_EQ(series->airspeed.airspeed_mps[0], 21.5);
  EXPECT_DOUBLE_EQ(series->airspeed.diff_pressure_pa[0], 283.25);
}

TEST(ULogAutopilot, DoubleDegreeGpsOfNewerPx4) {
  // PX4 >= 1.14 sensor_gps: latitude_deg / longitude_deg (double) and altitude_msl_m.
  ULogBuilder b;
  b.Format(
      "sensor_gps:uint64_t timestamp;uint64_t time_utc_usec;double latitude_deg;"
      "double longitude_deg;double altitude_msl_m;float vel_n_m_s;float vel_e_m_s;"
      "float vel_d_m_s;uint8_t fix_type;uint8_t[7] _padding0;");
  b.Subscribe(0, 9, "sensor_gps");
  b.Data(9, ULogBuilder::Le<std::uint64_t>(10'000'000) +
                ULogBuilder::Le<std::uint64_t>(1'700'000'000'500'000) + ULogBuilder::Le(47.5) +
                ULogBuilder::Le(8.25) + ULogBuilder::Le(412.5) + ULogBuilder::Le(1.5f) +
                ULogBuilder::Le(-2.0f) + ULogBuilder::Le(0.25f) + std::string(1, '\3'));
  const auto log = ReadULog(b.bytes());
  ASSERT_TRUE(log.has_value());
  const auto series = ExtractAutopilotFromUlog(*log);
  ASSERT_TRUE(series.has_value());
  ASSERT_EQ(series->gps.time_s.size(), 1u);
  EXPECT_DOUBLE_EQ(series->gps.lat_deg[0], 47.5);
  EXPECT_DOUBLE_EQ(series->gps.lon_deg[0], 8.25);
  EXPECT_DOUBLE_EQ(series->gps.alt_m[0], 412.5);
  EXPECT_DOUBLE_EQ(series->gps.vn[0], 1.5);
  EXPECT_DOUBLE_EQ(series->gps.ve[0], -2.0);
  EXPECT_EQ(series->gps.status[0], 3);
  EXPECT_DOUBLE_EQ(*series->utc_minus_boot_s, 1'700'000'000.5 - 10.0);
}

TEST(ULogAutopilot, QuaternionConventionOnKnownRotations) {
  // A 90 deg yaw (w = cos 45, z = sin 45), then a 30 deg roll about x; a zero quaternion is NaN.
  ULogBuilder b;
  b.Format("vehicle_attitude:uint64_t timestamp;float[4] q;");
  b.Subscribe(0, 1, "vehicle_attitude");
  const auto row = [](std::uint64_t t, float w, float x, float y, float z) {
    return ULogBuilder::Le(t) + ULogBuilder::Le(w) + ULogBuilder::Le(x) + ULogBuilder::Le(y) +
           ULogBuilder::Le(z);
  };
  const float h = static_cast<float>(std::sqrt(0.5));
  b.Data(1, row(1, h, 0, 0, h));
  const double half_roll = std::numbers::pi / 12.0;  // 15 deg
  b.Data(1, row(2, static_cast<float>(std::cos(half_roll)), static_cast<float>(std::sin(half_roll)),
                0, 0));
  b.Data(1, row(3, 0, 0, 0, 0));
  const auto log = ReadULog(b.bytes());
  ASSERT_TRUE(log.has_value());
  const auto series = ExtractAutopilotFromUlog(*log);
  ASSERT_TRUE(series.has_value());
  const auto& a = series->attitude;
  ASSERT_EQ(a.time_s.size(), 3u);
  EXPECT_NEAR(a.yaw_deg[0], 90.0, 1e-5);
  EXPECT_NEAR(a.roll_deg[0], 0.0, 1e-5);
  EXPECT_NEAR(a.roll_deg[1], 30.0, 1e-5);
  EXPECT_NEAR(a.pitch_deg[1], 0.0, 1e-5);
  EXPECT_TRUE(std::isnan(a.roll_deg[2]));
}

TEST(ULogAutopilot, RefusesOtherFormatsAndLogsWithoutAutopilotTopics) {
  logs::FlightLog other;
  other.format = "dataflash";
  const auto wrong = ExtractAutopilotFromUlog(other);
  ASSERT_FALSE(wrong.has_value());
  EXPECT_EQ(wrong.error().code, ErrorCode::kInvalidArgument);

  ULogBuilder b;
  b.Format("cpuload:uint64_t timestamp;float load;");
  b.Subscribe(0, 1, "cpuload");
  b.Data(1, ULogBuilder::Le<std::uint64_t>(1) + ULogBuilder::Le(0.5f));
  const auto log = ReadULog(b.bytes());
  ASSERT_TRUE(log.has_value());
  const auto none = ExtractAutopilotFromUlog(*log);
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().code, ErrorCode::kUnsupported);
}

}  // namespace
}  // namespace probecal::ulog
