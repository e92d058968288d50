#include <gtest/gtest.h>

#include <string>

#include "probecal/core/delimited_text.hpp"
#include "probecal/core/instruments/imet_xq.hpp"
#include "test_files.hpp"

namespace probecal::instruments {
namespace {

// REFERENCE 3.1 worked example: a no-fix record.
constexpr const char* kNoFix =
    "XQ,+095204,+2447,+0279,+2609,2015/10/18,01:44:20,+0000000000,+0000000000,-00017000,00";
// The same PTU values with a fix (lon 68.6848852, lat 60.8923753, 63.713 m, 5 satellites).
constexpr const char* kFix =
    "XQ,+095204,+2447,+0279,+2609,2022/06/16,17:02:10,+0686848852,+0608923753,+00063713,05";
constexpr double kT0 = 1655398930.0;  // 2022-06-16T17:02:10Z (calendar.timegm)

TEST(ImetXq, SerialWorkedExample) {
  const std::string log = std::string(kNoFix) + "\r\n" + kFix + "\r\n";
  auto r = ReadImetXqDetailed(log);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->format, ImetFormat::kSerialLog);
  EXPECT_EQ(r->no_fix_rows, 1u);
  const flight::PtuSeries& s = r->series;
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s.pressure_pa[0], 95204.0);           // 952.04 hPa
  EXPECT_DOUBLE_EQ(s.temperature_k[0], 24.47 + 273.15);  // 24.47 degC
  EXPECT_DOUBLE_EQ(s.relative_humidity_pct[0], 27.9);
  ASSERT_EQ(s.humidity_sensor_temperature_k.size(), 1u);
  EXPECT_DOUBLE_EQ(s.humidity_sensor_temperature_k[0], 26.09 + 273.15);
  EXPECT_DOUBLE_EQ(s.lon_deg[0], 68.6848852);  // longitude comes first on the line
  EXPECT_DOUBLE_EQ(s.lat_deg[0], 60.8923753);
  EXPECT_DOUBLE_EQ(s.alt_m[0], 63.713);
  EXPECT_EQ(s.satellites[0], 5);
  EXPECT_DOUBLE_EQ(s.time_unix_s[0], kT0);
}

TEST(ImetXq, SerialLogWithAdcPrefixPartialLinesAndTruncatedTail) {
  const std::string log = std::string("0,+0000000000,-00017000,00\n") +  // mid-line start
                          "123,456," + kFix + "\n" + kNoFix + "\n" + "XQ,+0952";
  auto r = ReadImetXqDetailed(log);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->series.size(), 1u);
  EXPECT_EQ(r->skipped_lines, 1u);
  EXPECT_EQ(r->no_fix_rows, 1u);
  EXPECT_TRUE(r->truncated_last_line);
  EXPECT_DOUBLE_EQ(r->series.pressure_pa[0], 95204.0);
}

TEST(ImetXq, SerialErrorsNameLineAndColumn) {
  std::string bad(kFix);
  bad.replace(3, 7, "+09x204");
  auto r = ReadImetXq(std::string(kFix) + "\n" + bad + "\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 2);
  EXPECT_NE(r.error().message.find("column 2"), std::string::npos) << r.error().message;
  std::string date(kFix);
  date.replace(29, 10, "2022/13/16");
  auto d = ReadImetXq(date + "\n");
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().line, 1);
  EXPECT_NE(d.error().message.find("not a date"), std::string::npos) << d.error().message;
}

TEST(ImetXq, RealPcLoggerExportVariantB) {
  const std::string csv = testing::ReadFixture("instruments/imet/xq2_pc_logger_excerpt.csv");
  ASSERT_FALSE(csv.empty());
  const auto lines = text::SplitLines(csv);
  // 46 header names and a trailing comma; 47 fields per data row.
  EXPECT_EQ(text::SplitFields(lines[0].text, ',').size(), 47u);
  EXPECT_EQ(text::SplitFields(lines[0].text, ',').back(), "");
  auto r = ReadImetXqDetailed(csv);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->format, ImetFormat::kCsvPcLogger);
  EXPECT_EQ(r->no_fix_rows, 1u);
  const flight::PtuSeries& s = r->series;
  ASSERT_EQ(s.size(), 5u);
  EXPECT_DOUBLE_EQ(s.time_unix_s[0], kT0);       // XQ date/time, not the host Time column
  EXPECT_DOUBLE_EQ(s.pressure_pa[0], 100261.0);  // 1002.61 hPa
  EXPECT_DOUBLE_EQ(s.temperature_k[0], 19.0 + 273.15);
  EXPECT_DOUBLE_EQ(s.relative_humidity_pct[0], 38.5);
  EXPECT_DOUBLE_EQ(s.humidity_sensor_temperature_k[0], 20.98 + 273.15);
  EXPECT_DOUBLE_EQ(s.lon_deg[0], 68.6848852);
  EXPECT_DOUBLE_EQ(s.lat_deg[0], 60.8923753);
  EXPECT_DOUBLE_EQ(s.alt_m[0], -63.713);
  EXPECT_EQ(s.satellites[0], 5);
  EXPECT_DOUBLE_EQ(s.time_unix_s[4], kT0 + 29.0);
  EXPECT_DOUBLE_EQ(s.alt_m[4], 41.374);
  EXPECT_EQ(s.satellites[4], 7);
}

std::string VariantBHeader() {
  std::string h = "Time,COM Elapse";
  for (int slot = 0; slot < 34; ++slot) h += ",slot" + std::to_string(slot);
  for (const char* name : {"Pressure", "Air Temperature", "Humidity", "Humidity Temp", "Date",
                           "Time", "Longitude", "Latitude", "Altitude", "Sat Count"}) {
    h += std::string(",XQ-iMet-XQ ") + name;
  }
  return h + ",";
}

TEST(ImetXq, ConstructedVariantBWithDayFirstDates) {
  const std::string header = VariantBHeader();
  ASSERT_EQ(text::SplitFields(header, ',').size(), 47u);
  std::string zeros;
  for (int i = 0; i < 34; ++i) zeros += ",0";
  std::string csv = header + "\n";
  csv += "2026.06.01 12:00:00.0100,0.000" + zeros +
         ",987.65,-5.25,81.5,-4.75,01.06.2026,12:00:00,-122.25,37.5,15.5,9,\n";
  csv += "2026.06.01 12:00:00.0400,0.030" + zeros +
         ",987.6,-5.3,81.4,-4.8,01-06-2026,12:00:01,-122.25,37.5,16,9,\n";
  auto r = ReadImetXqDetailed(csv);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->format, ImetFormat::kCsvPcLogger);
  ASSERT_EQ(r->series.size(), 2u);
  EXPECT_DOUBLE_EQ(r->series.time_unix_s[0], 1780315200.0);  // 2026-06-01T12:00:00Z
  EXPECT_DOUBLE_EQ(r->series.time_unix_s[1], 1780315201.0);
  EXPECT_DOUBLE_EQ(r->series.pressure_pa[0], 98765.0);
  EXPECT_DOUBLE_EQ(r->series.temperature_k[0], 273.15 - 5.25);
  EXPECT_DOUBLE_EQ(r->series.lon_deg[0], -122.25);
}

TEST(ImetXq, VariantARawIntegersWithHeaderNames) {
  const std::string csv =
      "ID,Date,Time,XQ-iMet-XQ Pressure,XQ-iMet-XQ Air Temperature,XQ-iMet-XQ Humidity,"
      "XQ-iMet-XQ Humidity Temp,XQ-iMet-XQ Longitude,XQ-iMet-XQ Latitude,XQ-iMet-XQ Altitude\n"
      "XQ,2022/06/16,17:02:10,100261,1900,385,2098,686848852,608923753,-63713\n"
      "XQ,2022.06.16,17:02:11,100266,1896,385,2097,686848705,608923603,-67588\n"
      "XQ,2015/10/18,00:00:17,100215,2573,330,2532,0,0,-17000\n";
  auto r = ReadImetXqDetailed(csv);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->format, ImetFormat::kCsvRawIntegers);
  EXPECT_EQ(r->no_fix_rows, 1u);
  const flight::PtuSeries& s = r->series;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.time_unix_s[0], kT0);
  EXPECT_DOUBLE_EQ(s.time_unix_s[1], kT0 + 1);
  EXPECT_DOUBLE_EQ(s.pressure_pa[0], 100261.0);
  EXPECT_DOUBLE_EQ(s.temperature_k[1], 18.96 + 273.15);
  EXPECT_DOUBLE_EQ(s.relative_humidity_pct[0], 38.5);
  EXPECT_DOUBLE_EQ(s.lat_deg[1], 60.8923603);
  EXPECT_DOUBLE_EQ(s.alt_m[1], -67.588);
  EXPECT_EQ(s.satellites[0], -1);  // no satellite column in this export
}

TEST(ImetXq, VariantAErrorNamesTheColumn) {
  const std::string csv =
      "ID,Date,Time,XQ-iMet-XQ Pressure,XQ-iMet-XQ Air Temperature,XQ-iMet-XQ Humidity,"
      "XQ-iMet-XQ Longitude,XQ-iMet-XQ Latitude,XQ-iMet-XQ Altitude\n"
      "XQ,2022/06/16,17:02:10,100261,19oo,385,686848852,608923753,-63713\n";
  auto r = ReadImetXq(csv);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 2);
  EXPECT_NE(r.error().message.find("column 5 (XQ-iMet-XQ Air Temperature)"), std::string::npos)
      << r.error().message;
  auto missing = ReadImetXq("ID,Date,Time,XQ-iMet-XQ Pressure\nXQ,1,2,3\n");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().line, 1);
  EXPECT_NE(missing.error().message.find("XQ-iMet-XQ Air Temperature"), std::string::npos);
}

TEST(ImetXq, VariantCPositional) {
  const std::string csv =
      "a,b,c,d,P,T,RH,HT,date,time,lon,lat,alt\n"
      "1,2,3,4,100261,1900,385,2098,16-06-2022,17:02:10,686848852,608923753,-63713\n";
  auto r = ReadImetXqDetailed(csv);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->format, ImetFormat::kCsvPositional);
  ASSERT_EQ(r->series.size(), 1u);
  EXPECT_DOUBLE_EQ(r->series.time_unix_s[0], kT0);
  EXPECT_DOUBLE_EQ(r->series.pressure_pa[0], 100261.0);
  EXPECT_DOUBLE_EQ(r->series.lon_deg[0], 68.6848852);
  EXPECT_TRUE(r->series.humidity_sensor_temperature_k.empty());
}

TEST(ImetXq, NotAnImetFile) {
  auto r = ReadImetXq("time,u,v\n1,2,3\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 1);
  EXPECT_FALSE(ReadImetXq(""));
  EXPECT_FALSE(ReadImetXq("\n\n"));
}

TEST(ImetXq, WriterFormatAndRoundTrip) {
  flight::PtuSeries s;
  s.time_unix_s = {kT0, kT0 + 1.0};
  s.pressure_pa = {95204.0, 95199.6};
  s.temperature_k = {24.47 + 273.15, 273.15 - 12.345};
  s.relative_humidity_pct = {27.9, 100.0};
  s.humidity_sensor_temperature_k = {26.09 + 273.15, 273.15 - 10.0};
  s.lon_deg = {68.6848852, -122.123456789};
  s.lat_deg = {60.8923753, -33.5};
  s.alt_m = {63.713, -5.0004};
  s.satellites = {5, 12};
  const std::string log = WriteImetXqLog(s);
  EXPECT_EQ(log.substr(0, log.find('\r')), kFix);
  auto r = ReadImetXqDetailed(log);
  ASSERT_TRUE(r) << r.error().ToString();
  const flight::PtuSeries& out = r->series;
  ASSERT_EQ(out.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out.time_unix_s[i], s.time_unix_s[i]);
    EXPECT_NEAR(out.pressure_pa[i], s.pressure_pa[i], 0.5);
    EXPECT_NEAR(out.temperature_k[i], s.temperature_k[i], 0.005 + 1e-9);
    EXPECT_NEAR(out.relative_humidity_pct[i], s.relative_humidity_pct[i], 0.05 + 1e-9);
    EXPECT_NEAR(out.humidity_sensor_temperature_k[i], s.humidity_sensor_temperature_k[i], 0.005);
    EXPECT_NEAR(out.lon_deg[i], s.lon_deg[i], 0.5e-7 + 1e-12);
    EXPECT_NEAR(out.lat_deg[i], s.lat_deg[i], 0.5e-7 + 1e-12);
    EXPECT_NEAR(out.alt_m[i], s.alt_m[i], 0.0005 + 1e-12);
    EXPECT_EQ(out.satellites[i], s.satellites[i]);
  }
  EXPECT_EQ(WriteImetXqLog(out), log);  // a second pass changes nothing
}

}  // namespace
}  // namespace probecal::instruments
