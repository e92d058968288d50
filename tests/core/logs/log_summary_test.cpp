// FlightLog lookups and the summary on hand-built logs whose numbers are known, and on one real
// DataFlash log.
#include <gtest/gtest.h>

#include <cmath>

#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/logs/log_summary.hpp"

namespace probecal::logs {
namespace {

LogMessage Message(std::string name, int instance, std::vector<double> times) {
  LogMessage m;
  m.name = std::move(name);
  m.instance = instance;
  m.time_s = std::move(times);
  LogColumn time{"TimeUS", "s", false, m.time_s, {}};
  m.columns.push_back(time);
  return m;
}

FlightLog HandLog() {
  FlightLog log;
  log.format = "ulog";
  // 10 Hz with one 0.5 s gap: median step 0.1 s -> 10 Hz.
  log.messages.push_back(Message("ATT", -1, {0.0, 0.1, 0.2, 0.3, 0.8, 0.9, 1.0}));
  log.messages.back().columns.push_back({"Roll", "deg", false, {1, 2, 3, 4, 5, 6, 7}, {}});
  log.messages.push_back(Message("GPS", 1, {0.0, 0.2, 0.4, 0.6}));
  log.messages.push_back(Message("GPS", 0, {0.05, 0.25}));
  log.messages.push_back(Message("FMT", -1, {NAN, NAN}));
  log.messages.back().columns.push_back({"Name", "", true, {}, {"ATT", "GPS"}});
  log.parameters["A"] = 1.0;
  log.text_messages = {"hello"};
  log.diagnostics.bytes = 1234;
  log.diagnostics.skipped_bytes = 5;
  log.diagnostics.resync_events = 1;
  return log;
}

TEST(FlightLog, FindMessagesAndColumns) {
  const FlightLog log = HandLog();
  ASSERT_NE(log.Find("GPS"), nullptr);
  EXPECT_EQ(log.Find("GPS")->instance, 0);  // lowest instance
  EXPECT_EQ(log.Find("GPS", 1)->rows(), 4u);
  EXPECT_EQ(log.Find("GPS", 2), nullptr);
  EXPECT_EQ(log.Find("NOPE"), nullptr);
  EXPECT_EQ(log.Find("ATT")->Find("Roll")->values[2], 3.0);
  EXPECT_EQ(log.Find("ATT")->Find("Pitch"), nullptr);
}

TEST(LogSummary, RatesSpansAndColumns) {
  const LogSummary summary = SummariseLog(HandLog());
  ASSERT_EQ(summary.messages.size(), 4u);
  const MessageSummary& att = summary.messages[0];
  EXPECT_EQ(att.rows, 7u);
  EXPECT_NEAR(att.median_rate_hz, 10.0, 1e-9);
  EXPECT_EQ(att.first_time_s, 0.0);
  EXPECT_EQ(att.last_time_s, 1.0);
  ASSERT_EQ(att.columns.size(), 2u);
  EXPECT_EQ(att.columns[1].unit, "deg");
  EXPECT_NEAR(summary.messages[1].median_rate_hz, 5.0, 1e-9);
  EXPECT_NEAR(summary.messages[2].median_rate_hz, 5.0, 1e-9);  // one step of 0.2 s
  EXPECT_TRUE(std::isnan(summary.messages[3].median_rate_hz));
  EXPECT_TRUE(std::isnan(summary.messages[3].first_time_s));
  EXPECT_EQ(summary.parameters, 1u);
  EXPECT_EQ(summary.text_messages, 1u);
  EXPECT_EQ(summary.diagnostics.skipped_bytes, 5u);
}

TEST(LogSummary, TextTableIsAligned) {
  const std::string text = FormatLogSummary(SummariseLog(HandLog()));
  EXPECT_NE(text.find("format: ulog, 4 message types, 1 parameters, 1 text messages"),
            std::string::npos);
  // Each message line starts with its label padded to one width.
  const auto line_of = [&](const std::string& label) {
    const auto at = text.find("\n" + label + " ");
    EXPECT_NE(at, std::string::npos) << label;
    return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  };
  const std::string att = line_of("ATT");
  const std::string gps = line_of("GPS[1]");
  EXPECT_NE(att.find("10.00"), std::string::npos);
  EXPECT_NE(att.find("Roll [deg]"), std::string::npos);
  EXPECT_EQ(att.find("10.00") + 1, gps.find(" 5.00") + 1);  // right-aligned rate column
  EXPECT_NE(line_of("FMT").find("Name (text)"), std::string::npos);
  EXPECT_NE(text.find("5 skipped in 1 resyncs"), std::string::npos);
}

TEST(LogSummary, Json) {
  const nlohmann::json json = SummaryToJson(SummariseLog(HandLog()));
  EXPECT_EQ(json["format"], "ulog");
  ASSERT_EQ(json["messages"].size(), 4u);
  EXPECT_TRUE(json["messages"][0]["instance"].is_null());
  EXPECT_EQ(json["messages"][1]["instance"], 1);
  EXPECT_NEAR(json["messages"][0]["median_rate_hz"].get<double>(), 10.0, 1e-9);
  EXPECT_TRUE(json["messages"][3]["first_time_s"].is_null());
  EXPECT_EQ(json["messages"][0]["columns"][1]["unit"], "deg");
  EXPECT_EQ(json["diagnostics"]["resync_events"], 1);
  EXPECT_EQ(json["diagnostics"]["bytes"], 1234);
}

TEST(LogSummary, RealDataFlashLog) {
  auto bytes = ReadFileBytes(std::string(PROBECAL_TEST_DATA_DIR) +
                             "/flight/ardupilot/test_log_centre_position.BIN");
  ASSERT_TRUE(bytes.has_value());
  auto log = dataflash::ReadDataFlash(*bytes);
  ASSERT_TRUE(log.has_value());
  const LogSummary summary = SummariseLog(*log);
  bool found = false;
  for (const MessageSummary& m : summary.messages) {
    if (m.name != "GPS") continue;
    found = true;
    EXPECT_EQ(m.rows, 426u);
    EXPECT_NEAR(m.median_rate_hz, 5.0, 0.05);
    EXPECT_NEAR(m.first_time_s, 4.12788, 1e-9);  // TimeUS 4127880 (Python decode)
  }
  EXPECT_TRUE(found);
  EXPECT_NE(FormatLogSummary(summary).find("firmware: ArduPlane V4.0.8 (ac9a4b9a)"),
            std::string::npos);
  EXPECT_NO_THROW((void)SummaryToJson(summary).dump());
}

}  // namespace
}  // namespace probecal::logs
