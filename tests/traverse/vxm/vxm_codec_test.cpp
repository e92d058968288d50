// Velmex VXM codec: transcripts of the documented exchanges (REFERENCE §5.4), program strings,
// position / status / limit replies, asynchronous '^' and 'O', and garbled replies.
#include "probecal/traverse/vxm_codec.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace probecal::traverse::vxm {
namespace {

using Op = Instruction::Op;

TEST(VxmCodec, WorkedExchangeHostSideBytes) {
  // REFERENCE 5.4: F CR / C,S1M2000,I1M400,R CR / X CR / V CR
  EXPECT_EQ(EncodeCommand(kOnline), "F\r");
  const std::vector<Instruction> program{{Op::kSpeed, 1, 2000}, {Op::kIndex, 1, 400}};
  EXPECT_EQ(EncodeProgram(program).value(), "C,S1M2000,I1M400,R\r");
  EXPECT_EQ(EncodeCommand(PositionQuery(1)), "X\r");
  EXPECT_EQ(EncodeCommand(kVerify), "V\r");
}

TEST(VxmCodec, WorkedExchangeDeviceSideBytes) {
  // '^' after the move, "+0000400" CR for X, 'R' for V.
  std::string rx = "^+0000400\rR";
  AsyncEvents events;
  auto position = TakePositionReply(rx, 'X', events);
  ASSERT_TRUE(position.has_value()) << position.error().ToString();
  EXPECT_EQ(position->value(), 400);
  EXPECT_EQ(events.program_finished, 1);
  auto state = TakeStatusReply(rx, events);
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->value(), ControllerState::kReady);
  EXPECT_TRUE(rx.empty());
  EXPECT_EQ(EncodePosition(400), "+0000400\r");
}

TEST(VxmCodec, ProgramStringsTheDriverSends) {
  const std::vector<Instruction> move{
      {Op::kSpeed, 1, 2000}, {Op::kAccel, 1, 5}, {Op::kIndex, 1, 400}};
  EXPECT_EQ(EncodeProgram(move).value(), "C,S1M2000,A1M5,I1M400,R\r");
  const std::vector<Instruction> home{{Op::kSpeed, 2, 1500},
                                      {Op::kAccel, 2, 2},
                                      {Op::kToNegativeLimit, 2, 0},
                                      {Op::kSetZero, 2, 0}};
  EXPECT_EQ(EncodeProgram(home).value(), "C,S2M1500,A2M2,I2M-0,IA2M-0,R\r");
  EXPECT_EQ(EncodeInstruction({Op::kToPositiveLimit, 3, 0}).value(), "I3M0");
  EXPECT_EQ(EncodeInstruction({Op::kIndexAbsolute, 1, -1234}).value(), "IA1M-1234");
  EXPECT_EQ(EncodeInstruction({Op::kIndexAbsolute, 1, 0}).value(), "IA1M0");
  EXPECT_EQ(EncodeInstruction({Op::kIndex, 4, -7}).value(), "I4M-7");
  EXPECT_EQ(EncodeInstruction({Op::kLimitMode, 1, -2}).value(), "setL1M-2");
  EXPECT_EQ(EncodeInstruction({Op::kOverTravel, 0, 3}).value(), "O3");
}

TEST(VxmCodec, RefusesValuesTheControllerWouldMisread) {
  // I1M0 means "run to the + limit": a zero relative move must never be encoded.
  EXPECT_FALSE(EncodeInstruction({Op::kIndex, 1, 0}).has_value());
  EXPECT_FALSE(EncodeInstruction({Op::kSpeed, 1, 0}).has_value());
  EXPECT_FALSE(EncodeInstruction({Op::kSpeed, 1, kMaxSpeedStepsS + 1}).has_value());
  EXPECT_FALSE(EncodeInstruction({Op::kAccel, 1, 128}).has_value());
  EXPECT_FALSE(EncodeInstruction({Op::kIndex, 5, 10}).has_value());
  EXPECT_FALSE(EncodeInstruction({Op::kIndexAbsolute, 1, kMaxIndexSteps + 1}).has_value());
  EXPECT_FALSE(EncodeInstruction({Op::kOverTravel, 0, 4}).has_value());
  const std::vector<Instruction> bad{{Op::kIndex, 1, 0}};
  EXPECT_FALSE(EncodeProgram(bad).has_value());
}

TEST(VxmCodec, ParsesEveryInstructionItEncodes) {
  const std::vector<Instruction> all{{Op::kSpeed, 1, 2000},        {Op::kAccel, 2, 127},
                                     {Op::kIndex, 3, -400},        {Op::kIndexAbsolute, 4, 9000},
                                     {Op::kIndexAbsolute, 1, 0},   {Op::kToPositiveLimit, 2, 0},
                                     {Op::kToNegativeLimit, 1, 0}, {Op::kSetZero, 3, 0},
                                     {Op::kLimitMode, 1, 2},       {Op::kOverTravel, 0, 1}};
  for (const Instruction& in : all) {
    const std::string text = EncodeInstruction(in).value();
    auto parsed = ParseInstruction(text);
    ASSERT_TRUE(parsed.has_value()) << text << ": " << parsed.error().ToString();
    EXPECT_EQ(*parsed, in) << text;
  }
  EXPECT_EQ(ParseInstruction("I1M0")->op, Op::kToPositiveLimit);
  EXPECT_EQ(ParseInstruction("I1M-0")->op, Op::kToNegativeLimit);
  EXPECT_EQ(ParseInstruction("IA1M-0")->op, Op::kSetZero);
}

TEST(VxmCodec, BadTokensNameWhatWasReceived) {
  for (const char* token : {"I5M3", "S1M", "Q1", "I1Mx", "S1M9000", "A1M0", "O7", "setL1M3"}) {
    auto parsed = ParseInstruction(token);
    ASSERT_FALSE(parsed.has_value()) << token;
    EXPECT_EQ(parsed.error().code, ErrorCode::kParse);
    EXPECT_NE(parsed.error().message.find(token), std::string::npos) << parsed.error().message;
  }
}

TEST(VxmCodec, SettingsFromPhysicalUnits) {
  EXPECT_EQ(SpeedSetting(2000.4).value(), 2000);
  EXPECT_FALSE(SpeedSetting(0.2).has_value());
  EXPECT_FALSE(SpeedSetting(6001.0).has_value());
  EXPECT_EQ(AccelSetting(8000.0).value(), 2);  // 2 units of 4000 steps/s^2 (UNVERIFIED)
  EXPECT_EQ(AccelSetting(20000.0).value(), 5);
  EXPECT_EQ(AccelSetting(1000.0).value(), 1);  // below one unit: the smallest setting
  EXPECT_FALSE(AccelSetting(128 * kAccelUnitStepsS2).has_value());
}

TEST(VxmCodec, PositionReplies) {
  EXPECT_EQ(EncodePosition(-123), "-0000123\r");
  EXPECT_EQ(EncodePosition(0), "+0000000\r");
  EXPECT_EQ(DecodePosition("+0000400").value(), 400);
  EXPECT_EQ(DecodePosition("-0000123").value(), -123);
  EXPECT_EQ(DecodePosition("+400").value(), 400);  // digit count accepted loosely
  EXPECT_EQ(DecodePosition("-0000001234").value(), -1234);
  for (const char* bad : {"", "+", "0000400", "+00a0400", "+00000000400", " +0000400"}) {
    EXPECT_FALSE(DecodePosition(bad).has_value()) << bad;
  }
}

TEST(VxmCodec, StatusReplies) {
  EXPECT_EQ(DecodeStatus('R').value(), ControllerState::kReady);
  EXPECT_EQ(DecodeStatus('B').value(), ControllerState::kBusy);
  EXPECT_EQ(DecodeStatus('J').value(), ControllerState::kJog);
  EXPECT_EQ(DecodeStatus('b').value(), ControllerState::kJogging);
  auto bad = DecodeStatus('r');
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("\"r\""), std::string::npos) << bad.error().message;
}

TEST(VxmCodec, LimitBytesAsInTheManual) {
  EXPECT_EQ(DecodeLimits(255), LimitInputs{});     // none active or connected
  const LimitInputs one_plus = DecodeLimits(253);  // "Limit 1+ low"
  EXPECT_TRUE(one_plus.positive[0]);
  EXPECT_FALSE(one_plus.negative[0]);
  for (int m = 1; m < kMaxMotors; ++m) EXPECT_FALSE(one_plus.positive[m] || one_plus.negative[m]);
  EXPECT_TRUE(DecodeLimits(254).negative[0]);
  const LimitInputs four_minus = DecodeLimits(0b10111111);
  EXPECT_TRUE(four_minus.negative[3]);
  EXPECT_FALSE(four_minus.positive[3]);
  const LimitInputs all = DecodeLimits(0);
  for (int m = 0; m < kMaxMotors; ++m) EXPECT_TRUE(all.positive[m] && all.negative[m]);
  for (int b = 0; b < 256; ++b) EXPECT_EQ(EncodeLimits(DecodeLimits(b)), b);
}

TEST(VxmCodec, StatusReplyStripsAsynchronousCharacters) {
  AsyncEvents events;
  std::string rx = "O^B";
  EXPECT_EQ(TakeStatusReply(rx, events)->value(), ControllerState::kBusy);
  EXPECT_EQ(events.over_travel, 1);
  EXPECT_EQ(events.program_finished, 1);
  rx = "^";
  EXPECT_FALSE(TakeStatusReply(rx, events)->has_value());  // not complete yet
  rx = "VR";
  EXPECT_EQ(TakeStatusReply(rx, events, /*echo=*/true)->value(), ControllerState::kReady);
  rx = "VR";
  EXPECT_FALSE(TakeStatusReply(rx, events).has_value());  // without E mode 'V' is garbage
}

TEST(VxmCodec, GarbledStatusReplyIsNamed) {
  AsyncEvents events;
  std::string rx = "\x8f\x12Z";
  auto state = TakeStatusReply(rx, events);
  ASSERT_FALSE(state.has_value());
  EXPECT_EQ(state.error().code, ErrorCode::kParse);
  EXPECT_NE(state.error().message.find("\\x8f\\x12Z"), std::string::npos) << state.error().message;
  EXPECT_NE(state.error().message.find("'V'"), std::string::npos);
}

TEST(VxmCodec, PositionReplyInPiecesWithEchoAndCaret) {
  AsyncEvents events;
  std::string rx = "+00004";
  EXPECT_FALSE(TakePositionReply(rx, 'X', events)->has_value());
  rx += "00\rR";
  EXPECT_EQ(TakePositionReply(rx, 'X', events)->value(), 400);
  EXPECT_EQ(rx, "R");  // the next reply stays in the buffer
  rx = "^-0000123\r";
  EXPECT_EQ(TakePositionReply(rx, 'Y', events)->value(), -123);
  rx = "T+0000042\r";  // E mode: the echoed command letter comes first
  EXPECT_EQ(TakePositionReply(rx, 'T', events, /*echo=*/true)->value(), 42);
}

TEST(VxmCodec, GarbledPositionRepliesFailAtTheFirstBadByte) {
  AsyncEvents events;
  for (std::string rx : {std::string("+00\x8f"), std::string("\xa5+0000400\r"),
                         std::string("+123456789012"), std::string("R")}) {
    const std::string copy = rx;
    auto position = TakePositionReply(rx, 'X', events);
    ASSERT_FALSE(position.has_value()) << EscapeBytes(copy);
    EXPECT_NE(position.error().message.find("'X'"), std::string::npos);
  }
}

TEST(VxmCodec, LimitReplyAmbiguousCaret) {
  AsyncEvents events;
  std::string rx = "\xfd";
  EXPECT_EQ(TakeLimitReply(rx, events, false)->value(), 253);
  rx = "^";  // could be the program-end character or the limit byte 94
  EXPECT_FALSE(TakeLimitReply(rx, events, /*settled=*/false)->has_value());
  EXPECT_EQ(TakeLimitReply(rx, events, /*settled=*/true)->value(), '^');
  EXPECT_EQ(events.program_finished, 0);
  rx = "O^\xff";
  EXPECT_EQ(TakeLimitReply(rx, events, false)->value(), 255);
  EXPECT_EQ(events.over_travel, 1);
  EXPECT_EQ(events.program_finished, 1);
  rx = "?\xfe";
  EXPECT_EQ(TakeLimitReply(rx, events, false, /*echo=*/true)->value(), 254);
}

TEST(VxmCodec, EscapesUnprintableBytes) {
  EXPECT_EQ(EscapeBytes("+00a\x8f\r\n\"\\"), "+00a\\x8f\\r\\n\\\"\\\\");
  EXPECT_EQ(EscapeBytes(std::string(1, '\0')), "\\x00");
}

}  // namespace
}  // namespace probecal::traverse::vxm
