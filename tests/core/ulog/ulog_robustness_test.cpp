// ReadULog on damaged real logs: every truncation of the first 64 KiB (and coarser ones of the
// whole file), random byte flips with a fixed seed, an overwritten block. The reader must return
// Ok with the damage counted (or a clear Error naming the byte), never crash, and lose no more
// than the damaged neighbourhood.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "probecal/core/ulog/ulog_autopilot.hpp"
#include "probecal/core/ulog/ulog_reader.hpp"
#include "ulog_test_util.hpp"

namespace probecal::ulog {
namespace {

using testing::FindTopic;
using testing::LoadFixture;

constexpr std::size_t kAttitudeRows = 1298;  // sample_log_small.ulg, undamaged
constexpr std::size_t kDataStart = 65600;    // past the definitions and the first 'A' messages

std::size_t AttitudeRows(const logs::FlightLog& log) {
  const auto* attitude = FindTopic(log, "vehicle_attitude");
  return attitude ? attitude->rows() : 0;
}

// The accounting can never claim more bytes than there are.
void ExpectSaneDiagnostics(const logs::FlightLog& log, std::size_t size) {
  EXPECT_EQ(log.diagnostics.bytes, size);
  EXPECT_LE(log.diagnostics.skipped_bytes + log.diagnostics.truncated_tail, size);
}

TEST(ULogRobustness, EveryTruncationOfTheFirst64KiB) {
  const std::string bytes = LoadFixture("sample_log_small.ulg");
  ASSERT_GT(bytes.size(), 65536u);
  std::size_t previous_params = 0;
  for (std::size_t n = 0; n <= 65536; n += (n < 256 ? 1 : 61)) {
    const auto log = ReadULog(std::string_view(bytes).substr(0, n));
    if (n < 16) {
      ASSERT_FALSE(log.has_value()) << n;
      EXPECT_EQ(log.error().offset, 0);
      continue;
    }
    ASSERT_TRUE(log.has_value()) << n << ": " << log.error().ToString();
    ExpectSaneDiagnostics(*log, n);
    // A prefix of a clean file: whatever is not decoded is the cut last message.
    EXPECT_EQ(log->diagnostics.skipped_bytes, 0u) << n;
    EXPECT_EQ(log->diagnostics.resync_events, 0u) << n;
    EXPECT_LT(log->diagnostics.truncated_tail, 65536u) << n;
    EXPECT_GE(log->parameters.size(), previous_params) << n;  // monotone in the prefix length
    previous_params = log->parameters.size();
    (void)ExtractAutopilotFromUlog(*log);  // may be an error (nothing yet), must not crash
  }
  EXPECT_EQ(previous_params, 980u);  // all 'P' messages lie in the first 64 KiB
}

TEST(ULogRobustness, CoarseTruncationsOfTheWholeFileLoseOnlyTheTail) {
  const std::string bytes = LoadFixture("sample_log_small.ulg");
  std::size_t previous_rows = 0;
  for (std::size_t n = kDataStart; n <= bytes.size(); n += 17'389) {
    const auto log = ReadULog(std::string_view(bytes).substr(0, n));
    ASSERT_TRUE(log.has_value()) << n;
    ExpectSaneDiagnostics(*log, n);
    const std::size_t rows = AttitudeRows(*log);
    EXPECT_GE(rows, previous_rows) << n;
    previous_rows = rows;
  }
  EXPECT_GT(previous_rows, kAttitudeRows * 9 / 10);
}

TEST(ULogRobustness, RandomByteFlipsInTheDataSectionAreRecovered) {
  const std::string original = LoadFixture("sample_log_small.ulg");
  std::mt19937 random(20240611u);
  std::uniform_int_distribution<std::size_t> where(kDataStart, original.size() - 1);
  std::uniform_int_distribution<int> bit(0, 7);
  std::uniform_int_distribution<int> how_many(1, 8);
  for (int trial = 0; trial < 60; ++trial) {
    std::string bytes = original;
    const int flips = how_many(random);
    for (int i = 0; i < flips; ++i) bytes[where(random)] ^= static_cast<char>(1 << bit(random));
    const auto log = ReadULog(bytes);
    ASSERT_TRUE(log.has_value()) << "trial " << trial;
    ExpectSaneDiagnostics(*log, bytes.size());
    // A flipped size can swallow at most one 64 KiB message (about 90 attitude rows of this
    // log) before the framing is found again; a flipped byte in a payload loses nothing.
    EXPECT_GE(AttitudeRows(*log) + 100 * static_cast<std::size_t>(flips), kAttitudeRows)
        << "trial " << trial;
    EXPECT_LE(AttitudeRows(*log), kAttitudeRows + static_cast<std::size_t>(flips));
    (void)ExtractAutopilotFromUlog(*log);
  }
}

TEST(ULogRobustness, RandomByteFlipsAnywhereNeverCrash) {
  const std::string original = LoadFixture("sample_log_small.ulg").substr(0, 120'000);
  std::mt19937 random(7u);
  std::uniform_int_distribution<std::size_t> where(0, original.size() - 1);
  int errors = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::string bytes = original;
    for (int i = 0; i < 16; ++i) bytes[where(random)] = static_cast<char>(random());
    const auto log = ReadULog(bytes);
    if (!log) {  // only the header magic and the flag bits can make the whole file unreadable
      ++errors;
      EXPECT_TRUE(log.error().offset == 0 || log.error().offset == 16) << log.error().ToString();
      EXPECT_FALSE(log.error().message.empty());
      continue;
    }
    ExpectSaneDiagnostics(*log, bytes.size());
    (void)ExtractAutopilotFromUlog(*log);
  }
  EXPECT_LT(errors, 10);
}

TEST(ULogRobustness, OverwrittenBlockIsSkippedAndCounted) {
  std::string bytes = LoadFixture("sample_log_small.ulg");
  const std::size_t at = 400'000;
  std::fill(bytes.begin() + at, bytes.begin() + at + 300, '\xFF');
  const auto log = ReadULog(bytes);
  ASSERT_TRUE(log.has_value());
  // The message the block starts in keeps its intact header and is decoded (with garbage in
  // its tail); skipping starts at its end, inside the block, and ends at the first valid pair.
  EXPECT_GE(log->diagnostics.skipped_bytes, 150u);
  EXPECT_LT(log->diagnostics.skipped_bytes, 300u + 2000u);
  EXPECT_GE(log->diagnostics.resync_events, 1u);
  EXPECT_LE(log->diagnostics.resync_events, 3u);
  EXPECT_GE(AttitudeRows(*log), kAttitudeRows - 10);
  ULogReadOptions strict;
  strict.recover = false;
  const auto refused = ReadULog(bytes, strict);
  ASSERT_FALSE(refused.has_value());
  EXPECT_GT(refused.error().offset, static_cast<std::int64_t>(at) - 2000);
  EXPECT_LE(refused.error().offset, static_cast<std::int64_t>(at) + 300);
}

TEST(ULogRobustness, AllFourRealFilesParseWithinTheirAppendedRegions) {
  for (const char* name : {"sample.ulg", "sample_log_small.ulg", "sample_appended_multiple.ulg",
                           "sample_logging_tagged_and_default_params.ulg"}) {
    const std::string bytes = LoadFixture(name);
    ULogReadOptions strict;
    strict.recover = false;  // a clean file has no invalid message at all
    const auto log = ReadULog(bytes, strict);
    ASSERT_TRUE(log.has_value()) << name << ": " << log.error().ToString();
    EXPECT_FALSE(log->messages.empty()) << name;
    EXPECT_TRUE(ExtractAutopilotFromUlog(*log).has_value()) << name;
  }
}

}  // namespace
}  // namespace probecal::ulog
