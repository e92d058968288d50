// The merged CSV on a hand-built log (exact expected text) and on a real DataFlash log.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/logs/log_export.hpp"

namespace probecal::logs {
namespace {

FlightLog HandLog() {
  FlightLog log;
  LogMessage att;
  att.name = "ATT";
  att.time_s = {0.0, 0.1, 0.2};
  att.columns.push_back({"Roll", "deg", false, {1.5, -2.0, 3.25}, {}});
  LogMessage gps0;
  gps0.name = "GPS";
  gps0.instance = 0;
  gps0.time_s = {0.2, 0.1};  // out of order on purpose
  gps0.columns.push_back({"Lat", "deg", false, {51.25, 51.5}, {}});
  gps0.columns.push_back({"Note", "", true, {}, {"a,b", "say \"hi\""}});
  LogMessage gps1 = gps0;
  gps1.instance = 1;
  gps1.time_s = {0.3, 0.4};
  log.messages = {att, gps0, gps1};
  return log;
}

TEST(MergedCsv, UnionOfTimesWithEmptyCells) {
  const std::string names[] = {"ATT", "GPS[0]"};
  auto csv = ExportMergedCsv(HandLog(), names);
  ASSERT_TRUE(csv.has_value()) << csv.error().ToString();
  EXPECT_EQ(*csv,
            "time_s,ATT.Roll [deg],GPS[0].Lat [deg],GPS[0].Note\n"
            "0,1.5,,\n"
            "0.1,-2,51.5,\"say \"\"hi\"\"\"\n"
            "0.2,3.25,51.25,\"a,b\"\n");
}

TEST(MergedCsv, AllInstancesOfAName) {
  const std::string names[] = {"GPS"};
  auto csv = ExportMergedCsv(HandLog(), names);
  ASSERT_TRUE(csv.has_value());
  EXPECT_EQ(csv->substr(0, csv->find('\n')),
            "time_s,GPS[0].Lat [deg],GPS[0].Note,GPS[1].Lat [deg],GPS[1].Note");
  EXPECT_EQ(std::count(csv->begin(), csv->end(), '\n'), 5);  // header + 0.1 0.2 0.3 0.4
}

TEST(MergedCsv, UnknownNameListsTheAvailableOnes) {
  const std::string names[] = {"ATT", "BARO"};
  auto csv = ExportMergedCsv(HandLog(), names);
  ASSERT_FALSE(csv.has_value());
  EXPECT_NE(csv.error().message.find("'BARO'"), std::string::npos);
  EXPECT_NE(csv.error().message.find("available: ATT, GPS"), std::string::npos);
  const std::string bad_instance[] = {"GPS[7]"};
  EXPECT_FALSE(ExportMergedCsv(HandLog(), bad_instance).has_value());
  EXPECT_FALSE(ExportMergedCsv(HandLog(), {}).has_value());
}

TEST(MergedCsv, RealDataFlashAttAndGps) {
  auto bytes = ReadFileBytes(std::string(PROBECAL_TEST_DATA_DIR) +
                             "/flight/ardupilot/test_log_centre_position.BIN");
  ASSERT_TRUE(bytes.has_value());
  auto log = dataflash::ReadDataFlash(*bytes);
  ASSERT_TRUE(log.has_value());
  const std::string names[] = {"ATT", "GPS"};
  auto csv = ExportMergedCsv(*log, names);
  ASSERT_TRUE(csv.has_value());
  std::set<double> times(log->Find("ATT")->time_s.begin(), log->Find("ATT")->time_s.end());
  times.insert(log->Find("GPS")->time_s.begin(), log->Find("GPS")->time_s.end());
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv->begin(), csv->end(), '\n')), times.size() + 1);
  const std::string header = csv->substr(0, csv->find('\n'));
  EXPECT_EQ(header.rfind("time_s,ATT.TimeUS [s],ATT.DesRoll [deg],ATT.Roll [deg]", 0), 0u);
  EXPECT_NE(header.find(",GPS.Lat [deglatitude],"), std::string::npos);
  // REFERENCE 1.7's ATT record as a CSV row (no GPS row at that time: empty GPS cells).
  EXPECT_NE(csv->find("\n4.069053,4.069053,0,-0.09,0,4.89,0,156.73,1,0.64,,"), std::string::npos);
}

}  // namespace
}  // namespace probecal::logs
