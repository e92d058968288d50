// Layouts beyond the real fixtures: the 3.1.3 TimeMS layouts (REFERENCE 1.6) written without
// UNIT/MULT/FMTU, instance splitting, float16 'g' from hand-built bytes, 'a' arrays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "dataflash_test_util.hpp"
#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/dataflash/writer.hpp"

namespace probecal::dataflash {
namespace {

TEST(DataFlashLayouts, Copter313TimeMsLog) {
  DataFlashWriter writer(DataFlashWriterOptions{false});
  ASSERT_TRUE(writer.Define({"ATT",
                             "IccccCC",
                             {"TimeMS", "DesRoll", "Roll", "DesPitch", "Pitch", "DesYaw", "Yaw"},
                             "",
                             ""}));
  ASSERT_TRUE(writer.Define({"GPS",
                             "BIHBcLLeeEefI",
                             {"Status", "TimeMS", "Week", "NSats", "HDop", "Lat", "Lng", "RelAlt",
                              "Alt", "Spd", "GCrs", "VZ", "T"},
                             "",
                             ""}));
  ASSERT_TRUE(writer.Define({"BARO", "Iffc", {"TimeMS", "Alt", "Press", "Temp"}, "", ""}));
  // Values as the reader returns them without FMTU: legacy chars scaled, plain fields raw.
  ASSERT_TRUE(
      writer.Append("ATT", std::vector<double>{12340, 1.5, -2.25, 3.0, 4.01, 90.0, 359.99}));
  // GPS at boot 12.5 s: week 1813 (2014-10-18), time of week 504000.2 s.
  ASSERT_TRUE(
      writer.Append("GPS", std::vector<double>{3, 504000200, 1813, 9, 1.52, 47.3977419, 8.5455941,
                                               10.5, 488.13, 4.0, 90.0, -0.5, 12500}));
  ASSERT_TRUE(writer.Append("BARO", std::vector<double>{12600, 10.2, 96312.5, 25.31}));
  auto log = ReadDataFlash(writer.bytes());
  ASSERT_TRUE(log.has_value()) << log.error().ToString();
  EXPECT_EQ(log->Find("FMTU"), nullptr);
  const logs::LogMessage* att = log->Find("ATT");
  ASSERT_NE(att, nullptr);
  EXPECT_DOUBLE_EQ(att->time_s[0], 12.34);
  EXPECT_EQ(att->Find("TimeMS")->unit, "ms");
  EXPECT_EQ(att->Find("TimeMS")->values[0], 12340.0);
  EXPECT_EQ(att->Find("Roll")->unit, "");
  EXPECT_NEAR(att->Find("Roll")->values[0], -2.25, 1e-12);
  EXPECT_NEAR(att->Find("Yaw")->values[0], 359.99, 1e-12);
  const logs::LogMessage* gps = log->Find("GPS");
  ASSERT_NE(gps, nullptr);
  EXPECT_DOUBLE_EQ(gps->time_s[0], 12.5);  // from T (boot ms), not TimeMS (time of week)
  auto series = ExtractAutopilot(*log);
  ASSERT_TRUE(series.has_value()) << series.error().ToString();
  // 315964800 + 1813*604800 + 504000.2 - 16 (the 2014 leap seconds, not pymavlink's 18).
  const double utc = 315964800.0 + 1813 * 604800.0 + 504000.2 - 16.0;
  EXPECT_NEAR(series->gps.utc_s[0], utc, 1e-6);
  EXPECT_NEAR(*series->utc_minus_boot_s, utc - 12.5, 1e-6);
  EXPECT_NEAR(series->gps.vn[0], 0.0, 1e-12);  // 4 m/s towards 90 deg: east
  EXPECT_NEAR(series->gps.ve[0], 4.0, 1e-12);
  EXPECT_NEAR(series->gps.vd[0], -0.5, 1e-12);
  EXPECT_NEAR(series->gps.alt_m[0], 488.13, 1e-9);
  EXPECT_NEAR(series->gps.lat_deg[0], 47.3977419, 1e-12);
  EXPECT_NEAR(series->baro.temperature_k[0], 25.31 + 273.15, 1e-9);
  EXPECT_NEAR(series->baro.pressure_pa[0], 96312.5, 1e-9);
  EXPECT_TRUE(series->airspeed.time_s.empty());  // no ARSP: empty, not an error
}

DataFlashWriter InstancedGps(DataFlashWriterOptions options) {
  DataFlashWriter writer(options);
  const bool units = options.write_units;
  EXPECT_TRUE(writer.Define({"GPS",
                             "QBBIHBcLLeffffB",
                             {"TimeUS", "I", "Status", "GMS", "GWk", "NSats", "HDop", "Lat", "Lng",
                              "Alt", "Spd", "GCrs", "VZ", "Yaw", "U"},
                             units ? "s#---SmDUmnhnh-" : "",
                             units ? "F----0BGGB000--" : ""}));
  for (int i = 0; i < 6; ++i) {
    const double instance = i % 2;
    const double t = units ? 1.0 + 0.1 * i : 1e6 + 1e5 * i;  // seconds with FMTU, else us
    EXPECT_TRUE(writer.Append(
        "GPS", std::vector<double>{t, instance, 3, 1000.0 * i, 2300, 10, 0.9, 10.0 + instance, 20.0,
                                   5.0, 1.0, 0.0, 0.0, 0.0, instance}));
  }
  return writer;
}

TEST(DataFlashLayouts, InstanceColumnSplitsMessagesAndPicksTheUsedReceiver) {
  auto log = ReadDataFlash(InstancedGps({}).bytes());
  ASSERT_TRUE(log.has_value());
  ASSERT_NE(log->Find("GPS", 0), nullptr);
  ASSERT_NE(log->Find("GPS", 1), nullptr);
  EXPECT_EQ(log->Find("GPS")->instance, 0);  // lowest
  EXPECT_EQ(log->Find("GPS", 0)->rows(), 3u);
  EXPECT_EQ(log->Find("GPS", 1)->rows(), 3u);
  EXPECT_DOUBLE_EQ(log->Find("GPS", 1)->time_s[0], 1.1);
  EXPECT_EQ(log->Find("GPS", 1)->Find("Lat")->values[2], 11.0);
  auto series = ExtractAutopilot(*log);
  ASSERT_TRUE(series.has_value());
  ASSERT_EQ(series->gps.lat_deg.size(), 3u);
  EXPECT_EQ(series->gps.lat_deg[0], 11.0);  // instance 1 has U == 1
  EXPECT_TRUE(series->attitude.time_s.empty());

  // Without FMTU the column named "I" marks the instance.
  auto legacy = ReadDataFlash(InstancedGps(DataFlashWriterOptions{false}).bytes());
  ASSERT_TRUE(legacy.has_value());
  EXPECT_NE(legacy->Find("GPS", 1), nullptr);
  EXPECT_DOUBLE_EQ(legacy->Find("GPS", 1)->time_s[0], 1.1);

  DataFlashReadOptions whole;
  whole.split_instances = false;
  auto joined = ReadDataFlash(InstancedGps({}).bytes(), whole);
  ASSERT_TRUE(joined.has_value());
  EXPECT_EQ(joined->Find("GPS")->instance, -1);
  EXPECT_EQ(joined->Find("GPS")->rows(), 6u);
}

TEST(DataFlashLayouts, NeitherAttNorGpsIsAnError) {
  DataFlashWriter writer;
  ASSERT_TRUE(writer.Define({"BARO", "Qfff", {"TimeUS", "Alt", "Press", "Temp"}, "", ""}));
  ASSERT_TRUE(writer.Append("BARO", std::vector<double>{1e6, 1, 2, 3}));
  auto log = ReadDataFlash(writer.bytes());
  ASSERT_TRUE(log.has_value());
  auto series = ExtractAutopilot(*log);
  ASSERT_FALSE(series.has_value());
  EXPECT_NE(series.error().message.find("neither ATT nor GPS"), std::string::npos);
  DataFlashWriter no_roll;
  ASSERT_TRUE(no_roll.Define({"ATT", "Qff", {"TimeUS", "Pitch", "Yaw"}, "", ""}));
  ASSERT_TRUE(no_roll.Append("ATT", std::vector<double>{1e6, 1, 2}));
  auto missing = ExtractAutopilot(*ReadDataFlash(no_roll.bytes()));
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("'Roll'"), std::string::npos);
}

TEST(DataFlashLayouts, Float16FromHandBuiltBytes) {
  // IEEE binary16 bit patterns: 0x3C00 = 1, 0xC100 = -2.5, 0x7BFF = 65504 (largest),
  // 0x0400 = 2^-14 (smallest normal), 0x0001 = 2^-24 (smallest subnormal), 0x7C00 = +inf,
  // 0x3555 = 0.333251953125.
  const std::uint16_t halves[] = {0x3C00, 0xC100, 0x7BFF, 0x0400, 0x0001, 0x7C00, 0x3555};
  std::string bytes =
      testing::FmtRecord(0x81, 3 + 8 + 14, "HALF", "Qggggggg", "TimeUS,A,B,C,D,E,F,G");
  std::string record = "\xA3\x95\x81";
  const std::uint64_t time_us = 2500000;
  record.append(reinterpret_cast<const char*>(&time_us), 8);
  record.append(reinterpret_cast<const char*>(halves), sizeof halves);
  bytes += record;
  auto log = ReadDataFlash(bytes);
  ASSERT_TRUE(log.has_value()) << log.error().ToString();
  const logs::LogMessage* half = log->Find("HALF");
  ASSERT_NE(half, nullptr);
  EXPECT_EQ(half->time_s[0], 2.5);
  const double expected[] = {
      1.0, -2.5, 65504.0, std::ldexp(1.0, -14), std::ldexp(1.0, -24), INFINITY, 0.333251953125};
  const char* names[] = {"A", "B", "C", "D", "E", "F", "G"};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(half->Find(names[k])->values[0], expected[k]) << names[k];

  // The writer's encoder gives the same bit patterns back (and rounds 0.1 to 0x2E66).
  DataFlashWriter writer;
  ASSERT_TRUE(writer.Define({"HALF", "gg", {"A", "B"}, "", ""}));
  ASSERT_TRUE(writer.Append("HALF", std::vector<double>{-2.5, 0.1}));
  const std::string& out = writer.bytes();
  const std::string tail = out.substr(out.size() - 4);
  EXPECT_EQ(tail, std::string("\x00\xC1\x66\x2E", 4));
  auto back = ReadDataFlash(out);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->Find("HALF")->Find("B")->values[0], 0.0999755859375);
  EXPECT_TRUE(std::isnan(back->Find("HALF")->time_s[0]));  // no time field
}

TEST(DataFlashLayouts, ArrayFieldBecomesThirtyTwoColumns) {
  DataFlashWriter writer;
  ASSERT_TRUE(writer.Define({"ISBD", "QHa", {"TimeUS", "N", "data"}, "", ""}));
  std::vector<double> values = {1e6, 7};
  for (int j = 0; j < 32; ++j) values.push_back(j * 100 - 1600);
  ASSERT_TRUE(writer.Append("ISBD", values));
  auto log = ReadDataFlash(writer.bytes());
  ASSERT_TRUE(log.has_value());
  const logs::LogMessage* m = log->Find("ISBD");
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->columns.size(), 34u);
  EXPECT_EQ(m->columns[2].name, "data[0]");
  EXPECT_EQ(m->columns[33].name, "data[31]");
  EXPECT_EQ(m->Find("data[31]")->values[0], 31 * 100 - 1600);
  EXPECT_EQ(m->Find("data[0]")->values[0], -1600);
}

TEST(DataFlashLayouts, PlainFieldMultiplierGivesSi) {
  // 4.7 GPS GMS: type I, unit s, multiplier C -> seconds; GWk 2378 / GMS 523229200 as
  // REFERENCE 1.5.
  DataFlashWriter writer;
  ASSERT_TRUE(writer.Define({"GPS",
                             "QBBIHBcLLeffffB",
                             {"TimeUS", "I", "Status", "GMS", "GWk", "NSats", "HDop", "Lat", "Lng",
                              "Alt", "Spd", "GCrs", "VZ", "Yaw", "U"},
                             "s#-s-SmDUmnhnh-",
                             "F--C-0BGGB000--"}));
  ASSERT_TRUE(writer.Append("GPS", std::vector<double>{3.0, 0, 6, 523229.2, 2378, 20, 0.6, -35.36,
                                                       149.16, 584.0, 0, 0, 0, 0, 1}));
  auto log = ReadDataFlash(writer.bytes());
  ASSERT_TRUE(log.has_value());
  const logs::LogColumn* gms = log->Find("GPS")->Find("GMS");
  EXPECT_EQ(gms->unit, "s");
  EXPECT_NEAR(gms->values[0], 523229.2, 1e-9);
  // The stored raw value is the integer 523229200 ms.
  auto series = ExtractAutopilot(*log);
  ASSERT_TRUE(series.has_value());
  EXPECT_NEAR(series->gps.utc_s[0], 1754702411.2, 1e-6);
}

}  // namespace
}  // namespace probecal::dataflash
