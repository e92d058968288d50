// The reader on the three real ArduPlane logs. Known values come from REFERENCE 1.7 (the ATT
// record), SOURCE.txt (message counts, rates, parameters) and an independent Python struct
// decoder written for these tests (GPS rows, truncated tail).
#include <gtest/gtest.h>

#include <cmath>

#include "dataflash_test_util.hpp"
#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/logs/log_summary.hpp"

namespace probecal::dataflash {
namespace {

using testing::FindRow;
using testing::LoadFixture;

logs::FlightLog Read(const std::string& name) {
  const std::string bytes = LoadFixture(name);
  auto log = ReadDataFlash(bytes);
  EXPECT_TRUE(log.has_value()) << name << ": " << (log ? "" : log.error().ToString());
  return log ? std::move(*log) : logs::FlightLog{};
}

double RateHz(const logs::FlightLog& log, const std::string& name) {
  for (const auto& m : logs::SummariseLog(log).messages) {
    if (m.name == name) return m.median_rate_hz;
  }
  return NAN;
}

TEST(DataFlashRealLogs, EveryLogParsesWithoutSkippedBytes) {
  for (const char* name : {"center_0003.bin", "test_log_centre_position.BIN", "pilot_0004.BIN"}) {
    const logs::FlightLog log = Read(name);
    EXPECT_EQ(log.format, "dataflash");
    EXPECT_EQ(log.diagnostics.skipped_bytes, 0u) << name;
    EXPECT_EQ(log.diagnostics.resync_events, 0u) << name;
    EXPECT_EQ(log.diagnostics.unknown_records, 0u) << name;
    ASSERT_NE(log.Find("ATT"), nullptr) << name;
    EXPECT_GT(log.Find("ATT")->rows(), 1000u) << name;
    EXPECT_TRUE(ExtractAutopilot(log).has_value()) << name;
  }
}

TEST(DataFlashRealLogs, WorkedAttRecordOfThePlane408Log) {
  // REFERENCE 1.7: TimeUS 4 069 053 in the 4.0.8 log: Roll -9, Pitch 489, Yaw 15673 centidegrees.
  const logs::FlightLog log = Read("test_log_centre_position.BIN");
  const logs::LogMessage* att = log.Find("ATT");
  ASSERT_NE(att, nullptr);
  EXPECT_EQ(att->instance, -1);
  const long row = FindRow(*att, 4.069053);
  ASSERT_GE(row, 0);
  EXPECT_NEAR(att->Find("Roll")->values[row], -0.09, 1e-12);
  EXPECT_NEAR(att->Find("Pitch")->values[row], 4.89, 1e-12);
  EXPECT_NEAR(att->Find("Yaw")->values[row], 156.73, 1e-12);
  EXPECT_NEAR(att->Find("ErrRP")->values[row], 1.00, 1e-12);
  EXPECT_NEAR(att->Find("ErrYaw")->values[row], 0.64, 1e-12);
  EXPECT_EQ(att->Find("Roll")->unit, "deg");
  EXPECT_EQ(att->Find("Yaw")->unit, "degheading");
  // TimeUS: type Q with FMTU unit s, multiplier F -> seconds.
  EXPECT_EQ(att->Find("TimeUS")->unit, "s");
  EXPECT_DOUBLE_EQ(att->Find("TimeUS")->values[row], 4.069053);
  // The centre log is not in the other 4.x log.
  EXPECT_LT(FindRow(*Read("center_0003.bin").Find("ATT"), 4.069053), 0);
}

TEST(DataFlashRealLogs, CountsAndRatesOfSourceTxt) {
  const logs::FlightLog old_log = Read("test_log_centre_position.BIN");
  EXPECT_EQ(old_log.Find("FMT")->rows(), 174u);
  EXPECT_EQ(old_log.Find("PARM")->rows(), 1129u);
  EXPECT_NEAR(RateHz(old_log, "ATT"), 25.0, 0.5);
  EXPECT_NEAR(RateHz(old_log, "GPS"), 5.0, 0.1);
  EXPECT_NEAR(RateHz(old_log, "ARSP"), 10.0, 0.2);
  EXPECT_NEAR(RateHz(old_log, "IMU"), 50.0, 1.0);
  ASSERT_NE(old_log.Find("IMU2"), nullptr);  // a separate name, not an instance
  EXPECT_EQ(old_log.Find("IMU2")->instance, -1);
  EXPECT_EQ(old_log.parameters.at("ARSPD_TYPE"), 1.0);
  EXPECT_EQ(old_log.info.at("firmware"), "ArduPlane V4.0.8 (ac9a4b9a)");

  const logs::FlightLog new_log = Read("center_0003.bin");
  EXPECT_EQ(new_log.Find("FMT")->rows(), 161u);
  EXPECT_EQ(new_log.Find("FMTU")->rows(), 161u);
  EXPECT_EQ(new_log.Find("UNIT")->rows(), 34u);
  EXPECT_EQ(new_log.Find("MULT")->rows(), 14u);
  const double att_rate = RateHz(new_log, "ATT");
  EXPECT_GT(att_rate, 20.5);
  EXPECT_LT(att_rate, 25.5);
  EXPECT_NEAR(RateHz(new_log, "GPS"), 5.0, 0.1);
  EXPECT_EQ(new_log.parameters.at("ARSPD_USE"), 0.0);
  EXPECT_EQ(new_log.info.at("firmware"), "ArduPlane V4.2.3 (55685c43)");
  EXPECT_EQ(new_log.info.at("VER.Maj"), "4");
  EXPECT_EQ(new_log.info.at("VER.Min"), "2");
  EXPECT_EQ(new_log.info.at("VER.Pat"), "3");
  EXPECT_FALSE(new_log.text_messages.empty());
  EXPECT_EQ(new_log.Find("ARSP"), nullptr);  // defined but never logged (ARSPD_USE 0)
}

TEST(DataFlashRealLogs, InstanceColumnsSplitTheModernLayout) {
  const logs::FlightLog log = Read("center_0003.bin");
  const logs::LogMessage* gps = log.Find("GPS");
  ASSERT_NE(gps, nullptr);
  EXPECT_EQ(gps->instance, 0);
  EXPECT_EQ(log.Find("GPS", 0), gps);
  EXPECT_EQ(log.Find("GPS", 1), nullptr);
  EXPECT_EQ(gps->Find("I")->unit, "instance");
  EXPECT_EQ(gps->rows(), 209u);
  // XKF1 uses 'C' (core) as its instance column.
  ASSERT_NE(log.Find("XKF1"), nullptr);
  EXPECT_GE(log.Find("XKF1")->instance, 0);
  // The 4.0.8 GPS has no instance column.
  EXPECT_EQ(Read("test_log_centre_position.BIN").Find("GPS")->instance, -1);
}

TEST(DataFlashRealLogs, GpsTimeOfThePlane408Log) {
  const logs::FlightLog log = Read("test_log_centre_position.BIN");
  const logs::LogMessage* gps = log.Find("GPS");
  ASSERT_NE(gps, nullptr);
  ASSERT_EQ(gps->rows(), 426u);
  // Row 1 (Python struct decode): TimeUS 4327917, GMS 313405000, GWk 2175, Lat 516418239,
  // Lng -25260246, Alt 607 (cm); row 0 has GWk 0.
  EXPECT_EQ(gps->Find("GWk")->values[0], 0.0);
  EXPECT_EQ(gps->Find("GWk")->values[1], 2175.0);
  EXPECT_EQ(gps->Find("GMS")->values[1], 313405000.0);  // unit '-' in this log: raw ms
  EXPECT_NEAR(gps->Find("Lat")->values[1], 51.6418239, 1e-12);
  EXPECT_NEAR(gps->Find("Lng")->values[1], -2.5260246, 1e-12);
  EXPECT_NEAR(gps->Find("Alt")->values[1], 6.07, 1e-12);
  auto series = ExtractAutopilot(log);
  ASSERT_TRUE(series.has_value());
  // 315964800 + 2175*604800 + 313405.000 - 18 = 1631718187 = 2021-09-15T15:03:07Z.
  EXPECT_TRUE(std::isnan(series->gps.utc_s[0]));
  EXPECT_DOUBLE_EQ(series->gps.utc_s[1], 1631718187.0);
  ASSERT_TRUE(series->utc_minus_boot_s.has_value());
  EXPECT_NEAR(*series->utc_minus_boot_s, 1631718187.0 - 4.327917, 1e-6);
  EXPECT_EQ(series->gps.status[1], 3);
  EXPECT_EQ(series->attitude.time_s.size(), 2129u);
  EXPECT_EQ(series->airspeed.time_s.size(), log.Find("ARSP")->rows());
  EXPECT_NEAR(series->baro.temperature_k[0], log.Find("BARO")->Find("Temp")->values[0] + 273.15,
              1e-9);
}

TEST(DataFlashRealLogs, NoFixStartOfPilot0004) {
  const logs::FlightLog log = Read("pilot_0004.BIN");
  EXPECT_EQ(log.diagnostics.truncated_tail, 3u);  // independent Python framing
  auto series = ExtractAutopilot(log);
  ASSERT_TRUE(series.has_value());
  const auto& gps = series->gps;
  ASSERT_EQ(gps.time_s.size(), 461u);
  for (std::size_t i = 0; i < 35; ++i) EXPECT_TRUE(std::isnan(gps.utc_s[i])) << i;  // GWk 0
  EXPECT_EQ(gps.status[0], 1);
  EXPECT_EQ(gps.lat_deg[0], 0.0);
  // First row with GWk 2347: TimeUS 18377415, GMS 481473000 -> 1735911855 (2025-01-03 13:44:15Z).
  EXPECT_DOUBLE_EQ(gps.utc_s[35], 1735911855.0);
  ASSERT_TRUE(series->utc_minus_boot_s.has_value());
  EXPECT_NEAR(*series->utc_minus_boot_s, 1735911855.0 - 18.377415, 1e-6);
}

}  // namespace
}  // namespace probecal::dataflash
