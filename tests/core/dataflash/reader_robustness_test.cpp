// The reader on damaged and foreign input: empty, not DataFlash, every truncation, inserted
// garbage, unknown type ids, random byte flips. Either Ok with counted recovery or a clear Error.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "dataflash_test_util.hpp"
#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/dataflash/writer.hpp"

namespace probecal::dataflash {
namespace {

using testing::LoadFixture;

std::string SmallLog() {
  flight::AutopilotSeries s;
  for (int i = 0; i < 20; ++i) {
    s.attitude.time_s.push_back(1.0 + 0.04 * i);
    s.attitude.roll_deg.push_back(i);
    s.attitude.pitch_deg.push_back(-i);
    s.attitude.yaw_deg.push_back(10.0 * i);
  }
  for (int i = 0; i < 4; ++i) {
    s.gps.time_s.push_back(1.0 + 0.2 * i);
    s.gps.lat_deg.push_back(51.6);
    s.gps.lon_deg.push_back(-2.5);
    s.gps.alt_m.push_back(100.0);
    s.gps.vn.push_back(1.0);
    s.gps.ve.push_back(2.0);
    s.gps.vd.push_back(0.5);
    s.gps.utc_s.push_back(1754702411.2 + 0.2 * i);
    s.gps.status.push_back(3);
  }
  return EncodeAutopilotDataFlash(s, {});
}

TEST(DataFlashRobustness, EmptyInputIsAClearError) {
  auto log = ReadDataFlash("");
  ASSERT_FALSE(log.has_value());
  EXPECT_EQ(log.error().code, ErrorCode::kParse);
  EXPECT_NE(log.error().message.find("empty"), std::string::npos);
}

TEST(DataFlashRobustness, ForeignFilesAreRejected) {
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\rIHDR\0\0\0\x10\0\0\0\x10\x08\x02\0\0\0", 21);
  for (int i = 0; i < 4000; ++i) png += static_cast<char>((i * 37) & 0xFF);
  const std::string text(100000, 'x');
  for (const std::string& input : {png, text}) {
    auto log = ReadDataFlash(input);
    ASSERT_FALSE(log.has_value());
    EXPECT_EQ(log.error().message.rfind("not a DataFlash log: no FMT record in the first ", 0), 0u)
        << log.error().message;
  }
  auto log = ReadDataFlash(text);
  EXPECT_NE(log.error().message.find("65536 bytes"), std::string::npos) << log.error().message;
  EXPECT_EQ(log.error().At("photo.png").ToString().rfind("photo.png: byte 0: not a DataFlash", 0),
            0u);
}

TEST(DataFlashRobustness, OptionsValidate) {
  DataFlashReadOptions options;
  EXPECT_TRUE(options.Validate().has_value());
  options.header_search_bytes = 10;
  EXPECT_FALSE(options.Validate().has_value());
  EXPECT_FALSE(ReadDataFlash(SmallLog(), options).has_value());
}

TEST(DataFlashRobustness, EveryPrefixOfASmallLog) {
  const std::string bytes = SmallLog();
  auto full = ReadDataFlash(bytes);
  ASSERT_TRUE(full.has_value());
  const std::size_t att_rows = full->Find("ATT")->rows();
  ASSERT_EQ(att_rows, 20u);
  std::size_t previous_rows = 0;
  for (std::size_t n = 0; n <= bytes.size(); ++n) {
    auto log = ReadDataFlash(std::string_view(bytes).substr(0, n));
    if (n < 89) {
      EXPECT_FALSE(log.has_value()) << n;
      continue;
    }
    ASSERT_TRUE(log.has_value()) << n << ": " << log.error().ToString();
    EXPECT_EQ(log->diagnostics.skipped_bytes, 0u) << n;
    EXPECT_EQ(log->diagnostics.resync_events, 0u) << n;
    const logs::LogMessage* att = log->Find("ATT");
    const std::size_t rows = att ? att->rows() : 0;
    EXPECT_GE(rows, previous_rows) << n;
    EXPECT_LE(rows, att_rows) << n;
    previous_rows = rows;
    (void)ExtractAutopilot(*log);
  }
  EXPECT_EQ(previous_rows, att_rows);
}

TEST(DataFlashRobustness, PrefixesOfARealLogCountTheTruncatedTail) {
  const std::string bytes = LoadFixture("test_log_centre_position.BIN").substr(0, 20000);
  for (std::size_t n = 89; n <= bytes.size(); n += 7) {
    auto log = ReadDataFlash(std::string_view(bytes).substr(0, n));
    ASSERT_TRUE(log.has_value()) << n;
    EXPECT_EQ(log->diagnostics.skipped_bytes, 0u) << n;
    EXPECT_LT(log->diagnostics.truncated_tail, 256u) << n;
  }
}

TEST(DataFlashRobustness, InsertedGarbageIsSkippedAndCounted) {
  const std::string original = LoadFixture("test_log_centre_position.BIN");
  auto clean = ReadDataFlash(original);
  ASSERT_TRUE(clean.has_value());
  // The 4.0.8 ATT FMT record starts at byte 3827 (89 bytes): 3916 is a record boundary.
  std::string damaged = original;
  damaged.insert(3916, std::string(37, '\x11'));
  auto log = ReadDataFlash(damaged);
  ASSERT_TRUE(log.has_value());
  EXPECT_EQ(log->diagnostics.skipped_bytes, 37u);
  EXPECT_EQ(log->diagnostics.resync_events, 1u);
  EXPECT_EQ(log->Find("ATT")->rows(), clean->Find("ATT")->rows());
  EXPECT_EQ(log->Find("GPS")->rows(), clean->Find("GPS")->rows());
  // A head with an undefined type id: one unknown record, its 3 + 5 bytes skipped.
  damaged = original;
  damaged.insert(3916, std::string("\xA3\x95\x07\x01\x02\x03\x04\x05", 8));
  log = ReadDataFlash(damaged);
  ASSERT_TRUE(log.has_value());
  EXPECT_EQ(log->diagnostics.unknown_records, 1u);
  EXPECT_EQ(log->diagnostics.skipped_bytes, 8u);
  EXPECT_EQ(log->Find("ATT")->rows(), clean->Find("ATT")->rows());
}

TEST(DataFlashRobustness, CorruptFmtRecordIsNotADefinition) {
  // An FMT whose length disagrees with its format (Q + B = 12 bytes, says 20).
  std::string bytes = testing::FmtRecord(0x81, 20, "BAD", "QB", "TimeUS,X");
  bytes += testing::FmtRecord(0x82, 12, "GOOD", "QB", "TimeUS,X");
  bytes += std::string("\xA3\x95\x82\x40\x42\x0F\0\0\0\0\0\x07", 12);  // TimeUS 1000000, X 7
  auto log = ReadDataFlash(bytes);
  ASSERT_TRUE(log.has_value());
  EXPECT_EQ(log->Find("BAD"), nullptr);
  EXPECT_EQ(log->diagnostics.skipped_bytes, 89u);
  const logs::LogMessage* good = log->Find("GOOD");
  ASSERT_NE(good, nullptr);
  EXPECT_EQ(good->time_s[0], 1.0);  // no FMTU: raw microseconds -> time_s in seconds
  EXPECT_EQ(good->Find("TimeUS")->unit, "us");
  EXPECT_EQ(good->Find("TimeUS")->values[0], 1e6);
  EXPECT_EQ(good->Find("X")->values[0], 7.0);
}

TEST(DataFlashRobustness, RandomByteFlipsNeverCrash) {
  const std::string original = LoadFixture("center_0003.bin").substr(0, 200000);
  auto clean = ReadDataFlash(original);
  ASSERT_TRUE(clean.has_value());
  std::mt19937 rng(20240917);
  std::uniform_int_distribution<std::size_t> where(0, original.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  std::size_t ok = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::string damaged = original;
    for (int k = 0; k < 50; ++k) damaged[where(rng)] = static_cast<char>(byte(rng));
    auto log = ReadDataFlash(damaged);
    if (!log) {
      EXPECT_FALSE(log.error().message.empty());
      continue;
    }
    ++ok;
    const auto& d = log->diagnostics;
    EXPECT_EQ(d.bytes, damaged.size());
    EXPECT_LE(d.skipped_bytes + d.truncated_tail, damaged.size());
    (void)ExtractAutopilot(*log);
    if (const logs::LogMessage* att = log->Find("ATT")) {
      EXPECT_LE(att->rows(), clean->Find("ATT")->rows() + 5);
    }
  }
  EXPECT_GT(ok, 20u);  // 50 flips in 200 kB rarely hit the first FMT records
}

TEST(DataFlashRobustness, FuzzFindingsStayFixed) {
  // Inputs the fuzzer once crashed on (tests/data/flight/ardupilot/fuzz-regressions):
  //   gps-status-beyond-int.bin: a GPS Status of 3.3e74 (float-typed field) cast to int (UB).
  const std::filesystem::path dir =
      std::filesystem::path(PROBECAL_TEST_DATA_DIR) / "flight/ardupilot/fuzz-regressions";
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".bin") continue;
    ++files;
    const std::string bytes = LoadFixture("fuzz-regressions/" + entry.path().filename().string());
    auto log = ReadDataFlash(bytes);
    if (!log) continue;
    auto series = ExtractAutopilot(*log);
    if (series) {
      for (const int status : series->gps.status) {
        EXPECT_GE(status, 0);
        EXPECT_LE(status, 255);
      }
    }
  }
  EXPECT_GE(files, 1u);
}

}  // namespace
}  // namespace probecal::dataflash
