// ReadULog on hand-built ULog bytes: each test sets up one feature or one kind of damage whose
// exact outcome (values, skipped bytes, resync count) follows from the bytes written.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "probecal/core/ulog/ulog_reader.hpp"
#include "ulog_test_util.hpp"

namespace probecal::ulog {
namespace {

using testing::FindColumn;
using testing::FindTopic;
using testing::ULogBuilder;

std::string Le64(std::uint64_t v) { return ULogBuilder::Le(v); }
std::string Le32(std::int32_t v) { return ULogBuilder::Le(v); }

logs::FlightLog Read(const std::string& bytes, const ULogReadOptions& options = {}) {
  auto log = ReadULog(bytes, options);
  EXPECT_TRUE(log.has_value()) << (log ? "" : log.error().ToString());
  return log ? std::move(*log) : logs::FlightLog{};
}

// "t:uint64_t timestamp;int32_t v;" subscribed as msg_id 1 (multi_id 0) and 2 (multi_id 1).
ULogBuilder TwoInstances() {
  ULogBuilder b;
  b.FlagBits();
  b.Format("t:uint64_t timestamp;int32_t v;");
  b.Subscribe(0, 1, "t").Subscribe(1, 2, "t");
  return b;
}

TEST(ULogSynthetic, ArraysTextBoolAndTrailingPaddingNotLogged) {
  ULogBuilder b;
  b.FlagBits();
  b.Format(
      "demo:uint64_t timestamp;float x;int16_t[2] a;char[4] name;bool ok;uint8_t[3] _padding0;");
  b.Subscribe(0, 7, "demo");
  const auto row = [](std::uint64_t t, float x, std::int16_t a0, std::int16_t a1,
                      std::string_view name, char ok) {
    return Le64(t) + ULogBuilder::Le(x) + ULogBuilder::Le(a0) + ULogBuilder::Le(a1) +
           std::string(name) + std::string(1, ok);
  };
  b.Data(7, row(1'500'000, 2.5f, -3, 4, std::string_view("ab\0z", 4), 1));
  b.Data(7, row(2'500'000, -1.0f, 0, 32767, "wxyz", 0) + std::string(3, '\0'));  // with padding
  const auto log = Read(b.bytes());
  EXPECT_EQ(log.diagnostics.skipped_bytes, 0u);
  ASSERT_EQ(log.messages.size(), 1u);
  const auto& m = log.messages[0];
  EXPECT_EQ(m.name, "demo");
  EXPECT_EQ(m.instance, 0);
  ASSERT_EQ(m.rows(), 2u);
  EXPECT_DOUBLE_EQ(m.time_s[0], 1.5);
  EXPECT_DOUBLE_EQ(m.time_s[1], 2.5);
  ASSERT_EQ(m.columns.size(), 6u);  // timestamp, x, a[0], a[1], name, ok
  EXPECT_EQ(m.columns[2].name, "a[0]");
  EXPECT_EQ(FindColumn(m, "x")->values[1], -1.0);
  EXPECT_EQ(FindColumn(m, "a[0]")->values[0], -3.0);
  EXPECT_EQ(FindColumn(m, "a[1]")->values[1], 32767.0);
  const auto* name = FindColumn(m, "name");
  ASSERT_TRUE(name->is_text);
  EXPECT_EQ(name->text[0], "ab");  // cut at the NUL
  EXPECT_EQ(name->text[1], "wxyz");
  EXPECT_TRUE(name->values.empty());
  EXPECT_EQ(FindColumn(m, "ok")->values[0], 1.0);
  EXPECT_EQ(FindColumn(m, "_padding0"), nullptr);
}

TEST(ULogSynthetic, NestedTypesKeepTheirPaddingInsideTheParent) {
  ULogBuilder b;
  b.Format("vec:float x;float y;uint8_t[4] _padding0;");  // 12 bytes when nested
  b.Format("outer:uint64_t timestamp;vec[2] v;vec w;uint16_t tail;");
  b.Subscribe(0, 3, "outer");
  const auto vec = [](float x, float y) {
    return ULogBuilder::Le(x) + ULogBuilder::Le(y) + std::string(4, '\x55');
  };
  b.Data(3, Le64(42) + vec(1, 2) + vec(3, 4) + vec(5, 6) + ULogBuilder::Le<std::uint16_t>(9));
  const auto log = Read(b.bytes());
  ASSERT_EQ(log.messages.size(), 1u);
  const auto& m = log.messages[0];
  ASSERT_EQ(m.columns.size(), 8u);
  EXPECT_EQ(m.columns[1].name, "v[0].x");
  EXPECT_EQ(m.columns[4].name, "v[1].y");
  EXPECT_EQ(m.columns[5].name, "w.x");
  EXPECT_EQ(FindColumn(m, "v[1].x")->values[0], 3.0);
  EXPECT_EQ(FindColumn(m, "w.y")->values[0], 6.0);
  EXPECT_EQ(FindColumn(m, "tail")->values[0], 9.0);
  EXPECT_DOUBLE_EQ(m.time_s[0], 42e-6);
}

TEST(ULogSynthetic, MultiInstancesAndRemovedSubscription) {
  ULogBuilder b = TwoInstances();
  b.Data(1, Le64(1) + Le32(10)).Data(2, Le64(1) + Le32(20)).Data(1, Le64(2) + Le32(11));
  b.Remove(2);
  b.Data(2, Le64(3) + Le32(21));  // 17 bytes for a removed msg_id
  b.Data(1, Le64(4) + Le32(12));
  const auto log = Read(b.bytes());
  const auto* first = FindTopic(log, "t", 0);
  const auto* second = FindTopic(log, "t", 1);
  ASSERT_TRUE(first && second);
  ASSERT_EQ(first->rows(), 3u);
  EXPECT_EQ(FindColumn(*first, "v")->values[2], 12.0);
  ASSERT_EQ(second->rows(), 1u);
  EXPECT_EQ(FindColumn(*second, "v")->values[0], 20.0);
  EXPECT_EQ(log.diagnostics.skipped_bytes, 17u);
  EXPECT_EQ(log.diagnostics.resync_events, 1u);
  EXPECT_EQ(log.diagnostics.unknown_records, 1u);
}

TEST(ULogSynthetic, GarbageBeforeASyncMessageIsSkippedExactly) {
  ULogBuilder b = TwoInstances();
  b.Data(1, Le64(1) + Le32(10));
  b.Raw(std::string(50, '\xEE'));
  b.Sync().Data(1, Le64(2) + Le32(11));
  const auto log = Read(b.bytes());
  EXPECT_EQ(log.diagnostics.skipped_bytes, 50u);
  EXPECT_EQ(log.diagnostics.resync_events, 1u);
  EXPECT_EQ(FindTopic(log, "t", 0)->rows(), 2u);
}

TEST(ULogSynthetic, UnknownTypeShortDataAndBadLevelResyncOnTheNextHeader) {
  // Each damaged message is followed by two valid ones: the recovery rule accepts a header only
  // when the message after it is valid too.
  ULogBuilder b = TwoInstances();
  b.Data(1, Le64(1) + Le32(10));
  b.Message('X', "hello");  // unknown type: 8 bytes
  b.Data(1, Le64(2) + Le32(11)).Data(1, Le64(3) + Le32(12));
  b.Data(1, Le64(4));  // payload 10 < 12: 13 bytes
  b.Data(1, Le64(5) + Le32(13)).Data(1, Le64(6) + Le32(14));
  b.Logging('x', 5, "bad level");  // 3 + 1 + 8 + 9 = 21 bytes
  b.Logging('3', 6, "disk full\n");
  b.Data(1, Le64(7) + Le32(15));
  const auto log = Read(b.bytes());
  EXPECT_EQ(log.diagnostics.skipped_bytes, 8u + 13u + 21u);
  EXPECT_EQ(log.diagnostics.resync_events, 3u);
  const auto* t = FindTopic(log, "t", 0);
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->rows(), 6u);
  EXPECT_EQ(FindColumn(*t, "v")->values[5], 15.0);
  ASSERT_EQ(log.text_messages.size(), 1u);
  EXPECT_EQ(log.text_messages[0], "0.000006 s ERROR: disk full");
}

TEST(ULogSynthetic, DamageInARunOfMessagesSkipsToTheFirstValidPair) {
  ULogBuilder b = TwoInstances();
  b.Message('X', "hello");        // 8 bytes
  b.Data(1, Le64(2) + Le32(11));  // valid, but followed by a damaged one: skipped, 17 bytes
  b.Data(1, Le64(3));             // short: 13 bytes
  b.Data(1, Le64(4) + Le32(12)).Data(1, Le64(5) + Le32(13));
  const auto log = Read(b.bytes());
  EXPECT_EQ(log.diagnostics.skipped_bytes, 8u + 17u + 13u);
  EXPECT_EQ(log.diagnostics.resync_events, 1u);
  EXPECT_EQ(FindTopic(log, "t", 0)->rows(), 2u);
}

TEST(ULogSynthetic, WithoutRecoveryTheFirstInvalidMessageIsAnErrorAtItsOffset) {
  ULogBuilder b = TwoInstances();
  b.Data(1, Le64(1) + Le32(10));
  const std::size_t bad_at = b.size();
  b.Message('X', "hello");
  b.Data(1, Le64(2) + Le32(11));
  ULogReadOptions options;
  options.recover = false;
  const auto log = ReadULog(b.bytes(), options);
  ASSERT_FALSE(log.has_value());
  EXPECT_EQ(log.error().code, ErrorCode::kParse);
  EXPECT_EQ(log.error().offset, static_cast<std::int64_t>(bad_at));
  EXPECT_NE(log.error().message.find("unknown message type"), std::string::npos);
  EXPECT_NE(log.error().At("f.ulg").ToString().find("f.ulg: byte " + std::to_string(bad_at)),
            std::string::npos);
}

TEST(ULogSynthetic, TruncatedLastMessageIsCountedAsTail) {
  ULogBuilder b = TwoInstances();
  b.Data(1, Le64(1) + Le32(10)).Data(1, Le64(2) + Le32(11));
  const std::string cut = b.bytes().substr(0, b.size() - 5);  // the last D loses 5 of 17 bytes
  const auto log = Read(cut);
  EXPECT_EQ(log.diagnostics.truncated_tail, 12u);
  EXPECT_EQ(log.diagnostics.skipped_bytes, 0u);
  EXPECT_EQ(FindTopic(log, "t", 0)->rows(), 1u);
  ULogReadOptions strict;
  strict.recover = false;
  EXPECT_TRUE(ReadULog(cut, strict).has_value());  // a cut tail is no error
}

TEST(ULogSynthetic, AppendedDataAfterACutMessage) {
  // The main part ends inside a D message (7 of its 17 bytes); the appended part starts at the
  // offset named in the flag bits with one more row and an info message.
  ULogBuilder head;
  head.FlagBits(0x01, {0});  // offset patched below
  head.Format("t:uint64_t timestamp;int32_t v;").Subscribe(0, 1, "t");
  head.Data(1, Le64(1) + Le32(10));
  ULogBuilder probe = head;
  probe.Data(1, Le64(2) + Le32(11));
  std::string bytes = probe.bytes().substr(0, head.size() + 7);
  const std::uint64_t offset = bytes.size();
  bytes.replace(16 + 3 + 16, 8, Le64(offset));  // appended_offsets[0]
  ULogBuilder tail(1, 0);
  tail.Data(1, Le64(3) + Le32(12)).Info("char[5] crash", "dump!");
  bytes += tail.bytes().substr(16);  // its messages, without a second file header
  const auto log = Read(bytes);
  EXPECT_EQ(log.info.at("ulog_appended_offsets"), std::to_string(offset));
  EXPECT_EQ(log.diagnostics.skipped_bytes, 7u);
  EXPECT_EQ(log.diagnostics.resync_events, 0u);
  const auto* t = FindTopic(log, "t", 0);
  ASSERT_EQ(t->rows(), 2u);
  EXPECT_EQ(FindColumn(*t, "v")->values[1], 12.0);
  EXPECT_EQ(log.info.at("crash"), "dump!");
}

TEST(ULogSynthetic, UnknownIncompatibleFlagIsUnsupported) {
  ULogBuilder b;
  b.FlagBits(0x03);
  const auto log = ReadULog(b.bytes());
  ASSERT_FALSE(log.has_value());
  EXPECT_EQ(log.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(log.error().offset, 16);
  EXPECT_NE(log.error().message.find("0x02"), std::string::npos);
}

TEST(ULogSynthetic, HostileFormatsAreRefusedWithoutLargeAllocations) {
  ULogBuilder b;
  b.Format("a:uint64_t timestamp;b inner;").Format("b:a back;");                  // a cycle
  b.Format("n0:uint8_t v;").Format("n1:n0[65535] a;").Format("n2:n1[65535] a;");  // 4 GiB
  b.Format("undefined_inner:uint64_t timestamp;nothing x;");
  b.Format("wide:uint64_t timestamp;uint8_t[60000] a;");
  b.Subscribe(0, 1, "a").Subscribe(0, 2, "n2").Subscribe(0, 3, "undefined_inner");
  b.Subscribe(0, 4, "wide");
  b.Data(1, std::string(16, '\0')).Data(2, std::string(16, '\0')).Data(3, std::string(16, '\0'));
  b.Data(4, std::string(10, '\0'));  // shorter than its 60008-byte format
  const auto log = Read(b.bytes());
  EXPECT_TRUE(log.messages.empty());
  EXPECT_EQ(log.diagnostics.unknown_records, 3u);  // a, n2, undefined_inner: no layout
  EXPECT_EQ(log.diagnostics.resync_events, 1u);    // wide: short data
  EXPECT_EQ(log.diagnostics.skipped_bytes, 3u * (3 + 18) + (3 + 12));
}

TEST(ULogSynthetic, NestingDepthAndNameLengthLimits) {
  ULogBuilder b;
  for (int i = 0; i < 11; ++i) {
    b.Format("l" + std::to_string(i) + ":l" + std::to_string(i + 1) + " x;");
  }
  b.Format("l11:uint64_t timestamp;");
  b.Format("long:uint64_t timestamp;float " + std::string(300, 'n') + ";");
  b.Subscribe(0, 1, "l0").Subscribe(0, 2, "long");
  b.Data(1, Le64(5)).Data(2, Le64(5) + ULogBuilder::Le(1.0f));
  const auto shallow = Read(b.bytes());
  EXPECT_TRUE(shallow.messages.empty());  // 11 levels > 8; a 300-character name > 256
  EXPECT_EQ(shallow.diagnostics.unknown_records, 2u);
  ULogReadOptions deep;
  deep.max_nesting_depth = 16;
  deep.max_field_name_length = 512;
  const auto log = Read(b.bytes(), deep);
  const auto* chain = FindTopic(log, "l0");
  ASSERT_NE(chain, nullptr);
  EXPECT_EQ(chain->columns[0].name, "x.x.x.x.x.x.x.x.x.x.x.timestamp");
  EXPECT_TRUE(std::isnan(chain->time_s[0]));  // a nested timestamp is not the row time
  EXPECT_NE(FindTopic(log, "long"), nullptr);
}

TEST(ULogSynthetic, InfoValuesMultiInfoAndParameterChanges) {
  ULogBuilder b;
  b.Info("int32_t answer", Le32(-42));
  b.Info("float ratio", ULogBuilder::Le(0.1f));
  b.Info("char[6] word", std::string("abc\0\0\0", 6));
  b.Info("uint8_t[3] bytes", "\x01\x02\x03");
  b.Info("double d", ULogBuilder::Le(2.5));
  b.Info("char[4] broken", "toolong");  // value size does not match: skipped
  b.MultiInfo(false, "char[3] log", "one").MultiInfo(true, "char[3] log", "two");
  b.ParamFloat("RATE", 0.1f).ParamInt("N", 3);
  b.Format("t:uint64_t timestamp;").Subscribe(0, 1, "t").Data(1, Le64(2'000'000));
  b.ParamInt("N", 4).ParamInt("N", 4);
  const auto log = Read(b.bytes());
  EXPECT_EQ(log.info.at("answer"), "-42");
  EXPECT_EQ(log.info.at("ratio"), "0.1");
  EXPECT_EQ(log.info.at("word"), "abc");
  EXPECT_EQ(log.info.at("bytes"), "1 2 3");
  EXPECT_EQ(log.info.at("d"), "2.5");
  EXPECT_EQ(log.info.count("broken"), 0u);
  EXPECT_EQ(log.diagnostics.skipped_bytes, 3u + 1 + 14 + 7);
  EXPECT_EQ(log.info.at("log"), "one\ntwo");
  EXPECT_EQ(log.parameters.at("RATE"), 0.1);  // the float's shortest decimal, not 0.100000001
  EXPECT_EQ(log.parameters.at("N"), 4.0);     // the latest value
  ASSERT_EQ(log.text_messages.size(), 1u);    // one change (the repeat is no change)
  EXPECT_EQ(log.text_messages[0], "2.000000 s PARAM: N = 4");
}

TEST(ULogSynthetic, TaggedLoggingAndDropouts) {
  ULogBuilder b;
  b.Tagged('4', 9, 1'250'000, "low battery").Dropout(12).Dropout(30);
  const auto log = Read(b.bytes());
  ASSERT_EQ(log.text_messages.size(), 1u);
  EXPECT_EQ(log.text_messages[0], "1.250000 s WARNING tag 9: low battery");
  EXPECT_EQ(log.diagnostics.dropouts, 2u);
  EXPECT_DOUBLE_EQ(log.diagnostics.dropout_ms, 42.0);
}

TEST(ULogSynthetic, ShortOrMisplacedFlagBitsAreSkipped) {
  ULogBuilder b;
  b.Message('B', std::string(20, '\0'));  // flag bits need 40 bytes: 23 bytes skipped
  b.Info("char[3] sys_name", "PX4").Info("char[3] ver_hw", "SIM");
  b.Format("t:uint64_t timestamp;int32_t v;").Subscribe(0, 1, "t");
  b.Data(1, Le64(1) + Le32(10));
  b.FlagBits();  // not directly after the header: 43 bytes skipped
  b.Data(1, Le64(2) + Le32(11)).Data(1, Le64(3) + Le32(12));
  const auto log = Read(b.bytes());
  EXPECT_EQ(log.diagnostics.skipped_bytes, 23u + 43u);
  EXPECT_EQ(log.diagnostics.resync_events, 2u);
  EXPECT_EQ(log.info.at("sys_name"), "PX4");
  EXPECT_EQ(FindTopic(log, "t")->rows(), 3u);
}

TEST(ULogSynthetic, HeaderOnlyAndWrongInputs) {
  const auto header_only = Read(ULogBuilder(0, 77).bytes());
  EXPECT_TRUE(header_only.messages.empty());
  EXPECT_EQ(header_only.info.at("ulog_version"), "0");
  EXPECT_EQ(header_only.info.at("ulog_start_time_us"), "77");

  for (const std::string& input : {std::string{}, ULogBuilder().bytes().substr(0, 15),
                                   std::string("\xA3\x95\x80\x80\x59", 5) + std::string(100, 'x'),
                                   std::string("\x89PNG\r\n\x1a\n") + std::string(64, '\0'),
                                   std::string("timestamp,lat,lon\n1,2,3\n")}) {
    const auto log = ReadULog(input);
    ASSERT_FALSE(log.has_value()) << input.size();
    EXPECT_EQ(log.error().code, ErrorCode::kParse);
    EXPECT_EQ(log.error().offset, 0);
    EXPECT_NE(log.error().message.find("not a ULog file"), std::string::npos);
  }
}

TEST(ULogSynthetic, OptionsValidate) {
  ULogReadOptions options;
  EXPECT_TRUE(options.Validate().has_value());
  options.max_nesting_depth = 0;
  EXPECT_FALSE(options.Validate().has_value());
  EXPECT_FALSE(ReadULog(ULogBuilder().bytes(), options).has_value());
  options = {};
  options.max_field_name_length = 8;
  EXPECT_FALSE(options.Validate().has_value());
  options = {};
  options.topics = {"vehicle_attitude", ""};
  const auto status = options.Validate();
  ASSERT_FALSE(status.has_value());
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace probecal::ulog
