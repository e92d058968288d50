// Serial streamer codec: CRC check value, frame layout and round trips, the stream decoder on
// frames mixed with reply lines, garbage and bad CRCs, and the ASCII command set.
#include "probecal/traverse/streamer_codec.hpp"

#include <gtest/gtest.h>

namespace probecal::traverse::streamer {
namespace {

std::vector<std::uint8_t> Bytes(std::string_view s) { return {s.begin(), s.end()}; }

void Append(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& more) {
  out.insert(out.end(), more.begin(), more.end());
}

Frame Sample(std::uint32_t sequence, PayloadType type = PayloadType::kPascalF32) {
  Frame f;
  f.type = type;
  f.sequence = sequence;
  f.time_us = 1'000'000ULL * sequence + 123;
  f.values = {101325.0, -12.5, 0.25};
  return f;
}

TEST(StreamerCodec, CrcCheckValue) {
  EXPECT_EQ(Crc16Xmodem(Bytes("123456789")), 0x31C3);
  EXPECT_EQ(Crc16Xmodem({}), 0x0000);
  // Running value: split input gives the same CRC.
  EXPECT_EQ(Crc16Xmodem(Bytes("6789"), Crc16Xmodem(Bytes("12345"))), 0x31C3);
}

TEST(StreamerCodec, FrameLayoutMatchesTheDocument) {
  Frame f;
  f.type = PayloadType::kPascalF32;
  f.sequence = 0x01020304;
  f.time_us = 0x1122334455667788ULL;
  f.values = {1.0, -2.0};
  const auto b = EncodeFrame(f);
  ASSERT_EQ(b.size(), FrameSize(2));
  ASSERT_EQ(b.size(), 27U);
  const std::vector<std::uint8_t> head = {0xA5, 0x5A, 0x01, 0x01, 0x02, 0x04, 0x03, 0x02, 0x01,
                                          0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00,
                                          0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xC0};
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.begin() + 25), head);
  const std::uint16_t crc = Crc16Xmodem(std::span(b).subspan(2, 23));
  EXPECT_EQ(b[25], crc & 0xFF);  // CRC little-endian
  EXPECT_EQ(b[26], crc >> 8);
}

TEST(StreamerCodec, RoundTripsEveryPayloadType) {
  for (auto type : {PayloadType::kPascalF32, PayloadType::kVoltsF32, PayloadType::kCountsI32}) {
    Frame f = Sample(7, type);
    if (type == PayloadType::kCountsI32) f.values = {-2147483648.0, 32767.0, 12.4};
    auto back = DecodeFrame(EncodeFrame(f));
    ASSERT_TRUE(back) << back.error().ToString();
    EXPECT_EQ(back->type, type);
    EXPECT_EQ(back->sequence, 7U);
    EXPECT_EQ(back->time_us, f.time_us);
    ASSERT_EQ(back->values.size(), 3U);
    if (type == PayloadType::kCountsI32) {
      EXPECT_EQ(back->values, (std::vector<double>{-2147483648.0, 32767.0, 12.0}));
    } else {
      EXPECT_EQ(back->values, f.values);  // all exactly representable in f32
    }
  }
  EXPECT_EQ(QuantityOf(PayloadType::kVoltsF32), ScanQuantity::kVolts);
  EXPECT_EQ(QuantityOf(PayloadType::kCountsI32), ScanQuantity::kCounts);
}

TEST(StreamerCodec, DecodeRejectsCorruption) {
  auto b = EncodeFrame(Sample(1));
  auto flipped = b;
  flipped[20] ^= 0x01;
  EXPECT_NE(DecodeFrame(flipped).error().message.find("CRC"), std::string::npos);
  auto version = b;
  version[2] = 2;
  EXPECT_FALSE(DecodeFrame(version));
  EXPECT_FALSE(DecodeFrame(std::span(b).first(b.size() - 1)));
}

TEST(StreamerDecoder, SeparatesFramesAndRepliesArrivingInPieces) {
  std::vector<std::uint8_t> stream = Bytes("OK 500\r\n");
  Append(stream, EncodeFrame(Sample(0)));
  Append(stream, EncodeFrame(Sample(1)));
  Append(stream, Bytes("OK\n"));
  Append(stream, EncodeFrame(Sample(2)));
  StreamDecoder decoder;
  std::vector<Event> got;
  for (std::size_t i = 0; i < stream.size(); i += 5) {
    decoder.Append(std::span(stream).subspan(i, std::min<std::size_t>(5, stream.size() - i)));
    while (auto e = decoder.Next()) got.push_back(std::move(*e));
  }
  ASSERT_EQ(got.size(), 5U);
  EXPECT_EQ(got[0].line, "OK 500");
  EXPECT_EQ(got[1].kind, Event::Kind::kFrame);
  EXPECT_EQ(got[1].offset, 8);
  EXPECT_EQ(got[2].frame.sequence, 1U);
  EXPECT_EQ(got[3].line, "OK");
  EXPECT_EQ(got[4].frame.values, Sample(2).values);
  EXPECT_EQ(decoder.crc_errors(), 0U);
}

TEST(StreamerDecoder, ResynchronisesAfterGarbageAndBadCrc) {
  std::vector<std::uint8_t> stream = EncodeFrame(Sample(0));
  const std::size_t frame_size = stream.size();
  Append(stream, {0x00, 0xA5, 0x13, 0xFF});  // 0xA5 not followed by 0x5A
  auto bad = EncodeFrame(Sample(1));
  bad[bad.size() - 1] ^= 0xFF;
  Append(stream, bad);
  Append(stream, EncodeFrame(Sample(2)));
  StreamDecoder decoder;
  decoder.Append(stream);
  std::vector<Event> got;
  while (auto e = decoder.Next()) got.push_back(std::move(*e));
  std::vector<std::uint32_t> sequences;
  std::vector<Error> errors;
  for (const auto& e : got) {
    if (e.kind == Event::Kind::kFrame) sequences.push_back(e.frame.sequence);
    if (e.kind == Event::Kind::kError) errors.push_back(e.error);
  }
  EXPECT_EQ(sequences, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_EQ(decoder.crc_errors(), 1U);
  ASSERT_GE(errors.size(), 2U);
  EXPECT_EQ(errors[0].offset, static_cast<std::int64_t>(frame_size));  // the garbage run
  EXPECT_NE(errors[0].message.find("4 bytes"), std::string::npos) << errors[0].message;
  EXPECT_EQ(errors[1].offset, static_cast<std::int64_t>(frame_size + 4));  // the bad frame
  EXPECT_NE(errors[1].message.find("CRC"), std::string::npos);
  EXPECT_EQ(decoder.offset(), static_cast<std::int64_t>(stream.size()));
}

TEST(StreamerDecoder, ImpossibleHeaderIsSkipped) {
  auto bad = EncodeFrame(Sample(3));
  bad[4] = 0;  // zero channels
  std::vector<std::uint8_t> stream = bad;
  Append(stream, EncodeFrame(Sample(4)));
  StreamDecoder decoder;
  decoder.Append(stream);
  std::vector<std::uint32_t> sequences;
  while (auto e = decoder.Next()) {
    if (e->kind == Event::Kind::kFrame) sequences.push_back(e->frame.sequence);
  }
  EXPECT_EQ(sequences, (std::vector<std::uint32_t>{4}));
  EXPECT_EQ(decoder.header_errors(), 1U);
}

TEST(StreamerCommands, FormatAndParse) {
  const std::vector<Command> all = {Command(Verb::kIdQuery), Command(Verb::kRate, 333.5),
                                    Command(Verb::kChannels, 0.0, {4, 0, 7}), Command(Verb::kStart),
                                    Command(Verb::kStop)};
  for (const auto& c : all) {
    const std::string line = FormatCommand(c);
    ASSERT_TRUE(line.ends_with("\n"));
    auto back = ParseCommand(line.substr(0, line.size() - 1));
    ASSERT_TRUE(back) << line;
    EXPECT_EQ(*back, c) << line;
  }
  EXPECT_EQ(FormatCommand(Command(Verb::kChannels, 0.0, {4, 0, 7})), "CHANNELS 4,0,7\n");
  EXPECT_EQ(FormatCommand(Command(Verb::kRate, 500.0)), "RATE 500\n");
  EXPECT_FALSE(ParseCommand("RATE -3"));
  EXPECT_FALSE(ParseCommand("RATE fast"));
  EXPECT_FALSE(ParseCommand("CHANNELS"));
  EXPECT_FALSE(ParseCommand("CHANNELS 1,,2"));
  EXPECT_FALSE(ParseCommand("START NOW"));
  EXPECT_FALSE(ParseCommand("JUMP"));

  EXPECT_EQ(FormatReply({true, ""}), "OK\n");
  EXPECT_EQ(FormatReply({false, "busy"}), "ERR busy\n");
  EXPECT_EQ(*ParseReply("OK 499.5"), (Reply{true, "499.5"}));
  EXPECT_EQ(*ParseReply("ERR no such channel"), (Reply{false, "no such channel"}));
  EXPECT_FALSE(ParseReply("OKAY"));

  const Identity id{"mcu-daq", 8, 1000.0};
  EXPECT_EQ(FormatIdentity(id), "model=mcu-daq channels=8 max_rate_hz=1000");
  EXPECT_EQ(*ParseIdentity("channels=8 fw=1.2 max_rate_hz=1000 model=mcu-daq"), id);
  EXPECT_FALSE(ParseIdentity("model=x channels=0 max_rate_hz=10"));
}

}  // namespace
}  // namespace probecal::traverse::streamer
