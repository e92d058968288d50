// DSA3217 codec: commands, LIST lines, timing, packet layouts (REFERENCE 7.2/7.3) and the stream
// splitter on mixed ASCII/binary input with garbage.
#include "probecal/traverse/dsa3217_codec.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace probecal::traverse::dsa3217 {
namespace {

std::vector<std::uint8_t> Bytes(std::string_view s) { return {s.begin(), s.end()}; }

void Append(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& more) {
  out.insert(out.end(), more.begin(), more.end());
}

Frame SampleFrame(int type, std::uint32_t number) {
  Frame f;
  f.type = type;
  f.frame_number = number;
  for (int c = 0; c < kChannels; ++c) {
    f.pressure[static_cast<std::size_t>(c)] = 1000.5F * static_cast<float>(c + 1);
    f.temperature_raw[static_cast<std::size_t>(c)] = static_cast<std::int16_t>(-100 + c);
    f.temperature[static_cast<std::size_t>(c)] = 20.25F + static_cast<float>(c);
  }
  if (type == kTypeEuTime) {
    f.time = 128000U * number;
    f.time_unit = kTimeUnitUs;
  }
  return f;
}

TEST(Dsa3217Codec, FormatsAndParsesCommands) {
  EXPECT_EQ(FormatSet("PERIOD", 125), "SET PERIOD 125\r\n");
  EXPECT_EQ(FormatCommand(Command(Verb::kScan)), "SCAN\r\n");
  EXPECT_EQ(FormatCommand(Command(Verb::kList, "S")), "LIST S\r\n");
  const std::vector<Command> all = {Command(Verb::kSet, "EU", "1"),
                                    Command(Verb::kSet, "UNITSCAN", "PA"),
                                    Command(Verb::kSet, "XSCANTRIG", "0"),
                                    Command(Verb::kScan),
                                    Command(Verb::kStop),
                                    Command(Verb::kCalz),
                                    Command(Verb::kList, "I"),
                                    Command(Verb::kVersion),
                                    Command(Verb::kStatus),
                                    Command(Verb::kClear),
                                    Command(Verb::kError),
                                    Command(Verb::kSave)};
  for (const auto& c : all) {
    std::string line = FormatCommand(c);
    ASSERT_TRUE(line.ends_with("\r\n"));
    line.resize(line.size() - 2);
    auto parsed = ParseCommand(line);
    ASSERT_TRUE(parsed) << line;
    EXPECT_EQ(*parsed, c) << line;
  }
  auto lower = ParseCommand("  set  avg   16 ");
  ASSERT_TRUE(lower);
  EXPECT_EQ(lower->name, "AVG");
  EXPECT_EQ(lower->value, "16");
  EXPECT_FALSE(ParseCommand("FLY AWAY"));
  EXPECT_FALSE(ParseCommand("SET PERIOD"));
  EXPECT_FALSE(ParseCommand("SCAN NOW"));
}

TEST(Dsa3217Codec, SettingLinesAndValidation) {
  EXPECT_EQ(FormatSettingLine({"MODEL", "3217"}), "SET MODEL 3217\r\n");
  auto s = ParseSettingLine("SET UNITSCAN PA");
  ASSERT_TRUE(s);
  EXPECT_EQ(*s, (Setting{"UNITSCAN", "PA"}));
  EXPECT_FALSE(ParseSettingLine("VERSION 1.23"));
  EXPECT_TRUE(ValidateSetting("PERIOD", "125"));
  EXPECT_FALSE(ValidateSetting("PERIOD", "124"));
  EXPECT_FALSE(ValidateSetting("PERIOD", "65536"));
  EXPECT_TRUE(ValidateSetting("AVG", "240"));
  EXPECT_FALSE(ValidateSetting("AVG", "0"));
  EXPECT_FALSE(ValidateSetting("AVG", "241"));
  EXPECT_FALSE(ValidateSetting("EU", "3"));
  EXPECT_TRUE(ValidateSetting("UNITSCAN", "psi"));
  EXPECT_FALSE(ValidateSetting("UNITSCAN", "FURLONG"));
  EXPECT_FALSE(ValidateSetting("FPS", "-1"));
  EXPECT_FALSE(ValidatePeriod(100));
  EXPECT_FALSE(ValidateAverage(300));
}

TEST(Dsa3217Codec, FrameIntervalAndTimingChoice) {
  EXPECT_EQ(FrameIntervalUs(125, 1), 2000);    // 500 frames/s
  EXPECT_EQ(FrameIntervalUs(500, 10), 80000);  // 12.5 Hz (REFERENCE 7.1)
  EXPECT_DOUBLE_EQ(FrameRateHz(500, 10), 12.5);

  auto fast = ChooseTiming(500.0, 1);
  ASSERT_TRUE(fast);
  EXPECT_EQ(fast->period_us, 125);
  EXPECT_EQ(fast->average, 1);
  auto hundred = ChooseTiming(100.0, 2);
  ASSERT_TRUE(hundred);
  EXPECT_EQ(hundred->period_us, 313);  // 1e6 / (16 * 2 * 100) = 312.5 -> 313
  EXPECT_EQ(hundred->average, 2);
  EXPECT_NEAR(hundred->rate_hz(), 100.0, 0.4);
  EXPECT_DOUBLE_EQ(hundred->rate_hz(), 1e6 / (16.0 * 313 * 2));
  // Slow rates raise AVG so PERIOD stays <= 65535.
  auto slow = ChooseTiming(0.5, 1);
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->average, 2);
  EXPECT_EQ(slow->period_us, 62500);
  EXPECT_FALSE(ChooseTiming(501.0, 1));  // above 500/AVG
  EXPECT_FALSE(ChooseTiming(300.0, 2));  // 250 Hz is the limit at AVG 2
  EXPECT_FALSE(ChooseTiming(0.001, 1));  // below 1e6 / (16 x 65535 x 240)
  EXPECT_FALSE(ChooseTiming(100.0, 0));
  EXPECT_FALSE(ChooseTiming(-1.0, 1));
}

TEST(Dsa3217Codec, FrameRoundTripsForAllTypes) {
  for (int type : {kTypeEu, kTypeEuTime, kTypeEuFloatTemp}) {
    const Frame f = SampleFrame(type, 77);
    const auto bytes = EncodeFrame(f);
    EXPECT_EQ(bytes.size(), PacketSize(type));
    auto back = DecodeFrame(bytes);
    ASSERT_TRUE(back) << back.error().ToString();
    EXPECT_EQ(back->type, type);
    EXPECT_EQ(back->frame_number, 77U);
    EXPECT_EQ(back->pressure, f.pressure);
    if (type == kTypeEuFloatTemp) {
      EXPECT_EQ(back->temperature, f.temperature);
    } else {
      EXPECT_EQ(back->temperature_raw, f.temperature_raw);
    }
    EXPECT_EQ(back->time, f.time);
    EXPECT_EQ(back->time_unit, f.time_unit);
  }
  EXPECT_EQ(PacketSize(kTypeEu), 104U);
  EXPECT_EQ(PacketSize(kTypeEuTime), 112U);
  EXPECT_EQ(PacketSize(kTypeEuFloatTemp), 136U);
}

// REFERENCE 7.3: SET PERIOD 500, AVG 16, TIME 1 -> 112-byte frames starting 07 00 00 00, then the
// frame number LE, 64 bytes of float Pa, ...; time increments 128000 us.
TEST(Dsa3217Codec, WorkedExampleBytes) {
  Frame f;
  f.type = kTypeEuTime;
  f.frame_number = 2;
  f.pressure[0] = 101325.0F;  // 0x47C5E680
  f.pressure[15] = -1.5F;     // 0xBFC00000
  f.time = 256000;            // second frame: 2 x 128000 us = 0x0003E800
  f.time_unit = kTimeUnitUs;
  const auto b = EncodeFrame(f);
  ASSERT_EQ(b.size(), 112U);
  const std::vector<std::uint8_t> head = {0x07, 0x00, 0x00, 0x00, 0x02, 0x00,
                                          0x00, 0x00, 0x80, 0xE6, 0xC5, 0x47};
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.begin() + 12), head);
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin() + 68, b.begin() + 72),
            (std::vector<std::uint8_t>{0x00, 0x00, 0xC0, 0xBF}));
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin() + 104, b.end()),
            (std::vector<std::uint8_t>{0x00, 0xE8, 0x03, 0x00, 0x01, 0x00, 0x00, 0x00}));
  EXPECT_EQ(FrameIntervalUs(500, 16), 128000);
  EXPECT_DOUBLE_EQ(*DecodeFrame(b)->time_s(), 0.256);
}

TEST(Dsa3217Codec, DecodeRejectsWrongSizesTypesAndUnits) {
  auto b = EncodeFrame(SampleFrame(kTypeEuTime, 1));
  EXPECT_FALSE(DecodeFrame(std::span(b).first(111)));
  b[108] = 3;  // time unit neither us nor ms
  EXPECT_FALSE(DecodeFrame(b));
  const auto status = EncodeStatusPacket("READY");
  EXPECT_EQ(DecodeFrame(status).error().code, ErrorCode::kUnsupported);
  auto text = DecodeStatusPacket(status);
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, "READY");
}

TEST(Dsa3217Splitter, SeparatesLinesAndPacketsArrivingInPieces) {
  std::vector<std::uint8_t> stream = Bytes("SET MODEL 3217\r\nVERSION 1.23\n\r");
  Append(stream, EncodeFrame(SampleFrame(kTypeEuTime, 1)));
  Append(stream, Bytes("SET AVG 1\n"));
  Append(stream, EncodeFrame(SampleFrame(kTypeEu, 2)));
  Append(stream, EncodeStatusPacket("SCAN"));
  Append(stream, Bytes("LAST\r"));
  StreamSplitter splitter;
  std::vector<Packet> got;
  for (std::size_t i = 0; i < stream.size(); i += 7) {  // 7-byte pieces cut everything
    splitter.Append(std::span(stream).subspan(i, std::min<std::size_t>(7, stream.size() - i)));
    while (auto p = splitter.Next()) got.push_back(std::move(*p));
  }
  ASSERT_EQ(got.size(), 7U);
  EXPECT_EQ(got[0].line, "SET MODEL 3217");
  EXPECT_EQ(got[1].line, "VERSION 1.23");
  EXPECT_EQ(got[2].kind, Packet::Kind::kBinary);
  EXPECT_EQ(got[2].type, kTypeEuTime);
  EXPECT_EQ(got[2].offset, 30);
  EXPECT_EQ(got[2].bytes.size(), 112U);
  EXPECT_EQ(got[3].line, "SET AVG 1");
  EXPECT_EQ(got[4].type, kTypeEu);
  EXPECT_EQ(got[5].type, kTypeStatus);
  EXPECT_EQ(got[6].line, "LAST");
  for (const auto& p : got) EXPECT_NE(p.kind, Packet::Kind::kGarbage);
  EXPECT_EQ(DecodeFrame(got[4].bytes)->frame_number, 2U);
}

TEST(Dsa3217Splitter, ResynchronisesOnGarbageAndNamesTheOffset) {
  std::vector<std::uint8_t> stream = EncodeFrame(SampleFrame(kTypeEuTime, 1));
  const std::vector<std::uint8_t> junk = {0xFF, 0x00, 0x13, 0x41, 0x80, 0x07, 0x05};
  Append(stream, junk);  // 0x07 0x05: a control byte not followed by 0x00
  Append(stream, EncodeFrame(SampleFrame(kTypeEuTime, 2)));
  auto bad_unit = EncodeFrame(SampleFrame(kTypeEuTime, 3));
  bad_unit[104] = 0x44;  // time 0x41424344, unit '3': looks like a 0x07 packet, is not one
  bad_unit[105] = 0x43;
  bad_unit[106] = 0x42;
  bad_unit[107] = 0x41;
  bad_unit[108] = 0x33;
  Append(stream, bad_unit);
  Append(stream, Bytes("OK\n"));
  StreamSplitter splitter;
  splitter.Append(stream);
  std::vector<Packet> got;
  while (auto p = splitter.Next()) got.push_back(std::move(*p));
  ASSERT_GE(got.size(), 4U);
  EXPECT_EQ(got[0].kind, Packet::Kind::kBinary);
  ASSERT_EQ(got[1].kind, Packet::Kind::kGarbage);
  EXPECT_EQ(got[1].offset, 112);
  EXPECT_EQ(got[1].error.offset, 112);
  EXPECT_EQ(got[1].bytes, junk);
  EXPECT_EQ(got[1].error.code, ErrorCode::kParse);
  EXPECT_NE(got[1].error.message.find("7 bytes"), std::string::npos) << got[1].error.message;
  EXPECT_EQ(got[2].kind, Packet::Kind::kBinary);
  EXPECT_EQ(DecodeFrame(got[2].bytes)->frame_number, 2U);
  // The fake packet is garbage (parts of it may pass for lines); the reply after it survives.
  EXPECT_EQ(got.back().kind, Packet::Kind::kLine);
  EXPECT_EQ(got.back().line, "OK");
  std::size_t garbage_bytes = 0;
  for (std::size_t i = 3; i + 1 < got.size(); ++i) {
    EXPECT_NE(got[i].kind, Packet::Kind::kBinary);
    if (got[i].kind == Packet::Kind::kGarbage) garbage_bytes += got[i].bytes.size();
  }
  EXPECT_GT(garbage_bytes, 0U);
  EXPECT_EQ(splitter.buffered(), 0U);
}

TEST(Dsa3217Splitter, OverlongLineIsGarbage) {
  StreamSplitter splitter(16);
  splitter.Append(Bytes(std::string(40, 'A') + "\nOK\n"));
  std::vector<Packet> got;
  while (auto p = splitter.Next()) got.push_back(std::move(*p));
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.front().kind, Packet::Kind::kGarbage);
  EXPECT_EQ(got.back().line, "OK");
}

TEST(Dsa3217Splitter, WaitsForTheRestOfAPacket) {
  const auto frame = EncodeFrame(SampleFrame(kTypeEuTime, 5));
  StreamSplitter splitter;
  splitter.Append(std::span(frame).first(111));
  EXPECT_FALSE(splitter.Next());
  splitter.Append(std::span(frame).last(1));
  auto p = splitter.Next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, Packet::Kind::kBinary);
  EXPECT_EQ(splitter.offset(), 112);
}

}  // namespace
}  // namespace probecal::traverse::dsa3217
