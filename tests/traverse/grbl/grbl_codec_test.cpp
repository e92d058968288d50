// GRBL 1.1 codec: documented exchanges (REFERENCE §6, gnea/grbl interface.md), every status
// report example, error:N and ALARM:N with their texts, malformed lines rejected clearly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "probecal/traverse/grbl_codec.hpp"

namespace probecal::traverse::grbl {
namespace {

template <class T>
T ParseAs(std::string_view line) {
  auto message = ParseLine(line);
  EXPECT_TRUE(message.has_value()) << line << ": " << message.error().ToString();
  if (!message) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(*message)) << line;
  return std::holds_alternative<T>(*message) ? std::get<T>(*message) : T{};
}

std::string ParseFailure(std::string_view line) {
  auto message = ParseLine(line);
  EXPECT_FALSE(message.has_value()) << "accepted: " << line;
  if (message) return {};
  EXPECT_EQ(message.error().code, ErrorCode::kParse);
  return message.error().message;
}

TEST(GrblCodec, MotorToAxisMappingIsExplicit) {
  EXPECT_EQ(*AxisLetterOfMotor(1), 'X');  // pitch
  EXPECT_EQ(*AxisLetterOfMotor(2), 'Y');  // yaw
  EXPECT_EQ(*AxisLetterOfMotor(3), 'Z');
  EXPECT_EQ(*AxisIndexOfMotor(2), 1);
  EXPECT_FALSE(AxisLetterOfMotor(0));
  auto four = AxisIndexOfMotor(4);
  ASSERT_FALSE(four);
  EXPECT_NE(four.error().message.find("motors 1 (X), 2 (Y) and 3 (Z)"), std::string::npos);
}

TEST(GrblCodec, RealTimeBytes) {
  EXPECT_EQ(kStatusQuery, '?');
  EXPECT_EQ(kCycleStart, '~');
  EXPECT_EQ(kFeedHold, '!');
  EXPECT_EQ(kSoftReset, 0x18);
  EXPECT_EQ(kJogCancel, 0x85);
  EXPECT_EQ(kWake, "\r\n\r\n");
}

// REFERENCE §6 worked exchange: $J=G91 X1.0 F100 -> ok; ? -> <Jog|MPos:0.412,...>; 0x85.
TEST(GrblCodec, WorkedJogExchange) {
  auto jog = EncodeJog(JogMode::kIncremental, {{'X', "1.0"}}, 100.0);
  ASSERT_TRUE(jog);
  EXPECT_EQ(*jog, "$J=G91 G21 X1.0 F100.000\n");
  ParseAs<OkReply>("ok");
  const auto report = ParseAs<StatusReport>("<Jog|MPos:0.412,0.000,0.000|FS:100,0>");
  EXPECT_EQ(report.state, MachineState::kJog);
  EXPECT_TRUE(report.Moving());
  EXPECT_TRUE(report.machine_position);
  EXPECT_EQ(report.position, (std::vector<double>{0.412, 0.0, 0.0}));
  EXPECT_EQ(report.feed, 100.0);
  EXPECT_EQ(report.spindle, 0.0);
  EXPECT_TRUE(report.pins.empty());
}

TEST(GrblCodec, DocumentedStatusReports) {
  auto idle = ParseAs<StatusReport>("<Idle|MPos:0.000,0.000,0.000|FS:0,0>");
  EXPECT_EQ(idle.state, MachineState::kIdle);
  EXPECT_FALSE(idle.Moving());
  // Every field of the documented template, with the documented example values.
  auto full = ParseAs<StatusReport>(
      "<Hold:1|MPos:0.000,-10.000,5.000|Bf:15,128|Ln:99999|FS:500,8000|Pn:XYZPDHRS|"
      "WCO:0.000,1.551,5.664|Ov:100,100,100|A:SCFM>");
  EXPECT_EQ(full.state, MachineState::kHold);
  EXPECT_EQ(full.substate, 1);
  EXPECT_TRUE(full.Moving());
  EXPECT_EQ(full.position, (std::vector<double>{0.0, -10.0, 5.0}));
  EXPECT_EQ(full.buffer, (std::pair{15, 128}));
  EXPECT_EQ(full.line_number, 99999);
  EXPECT_EQ(full.feed, 500.0);
  EXPECT_EQ(full.spindle, 8000.0);
  EXPECT_TRUE(full.Pin('X') && full.Pin('Y') && full.Pin('Z') && full.Pin('P'));
  EXPECT_EQ(full.work_offset, (std::vector<double>{0.0, 1.551, 5.664}));
  EXPECT_EQ(full.overrides, (std::array<int, 3>{100, 100, 100}));
  EXPECT_EQ(full.accessories, "SCFM");
  // Fields in another order, F: without spindle, WPos, Pn:PZ, Buf: (doc's name).
  auto wpos = ParseAs<StatusReport>("<Run|WPos:-2.500,0.000,11.000|Pn:PZ|F:500|Buf:3,100>");
  EXPECT_FALSE(wpos.machine_position);
  EXPECT_EQ(wpos.feed, 500.0);
  EXPECT_FALSE(wpos.spindle);
  EXPECT_TRUE(wpos.Pin('Z') && wpos.Pin('P') && !wpos.Pin('X'));
  EXPECT_EQ(wpos.buffer, (std::pair{3, 100}));
  // A 4th axis and an unknown field of another firmware are kept, not rejected.
  auto four = ParseAs<StatusReport>("<Idle|MPos:1.000,2.000,3.000,4.000|XX:abc>");
  EXPECT_EQ(four.position.size(), 4U);
  ASSERT_EQ(four.other.size(), 1U);
  EXPECT_EQ(four.other[0].first, "XX");
}

TEST(GrblCodec, EveryMachineStateAndSubstate) {
  const std::vector<std::pair<std::string, MachineState>> states = {
      {"Idle", MachineState::kIdle},   {"Run", MachineState::kRun},
      {"Hold:0", MachineState::kHold}, {"Hold:1", MachineState::kHold},
      {"Jog", MachineState::kJog},     {"Alarm", MachineState::kAlarm},
      {"Door:0", MachineState::kDoor}, {"Door:1", MachineState::kDoor},
      {"Door:2", MachineState::kDoor}, {"Door:3", MachineState::kDoor},
      {"Check", MachineState::kCheck}, {"Home", MachineState::kHome},
      {"Sleep", MachineState::kSleep}};
  for (const auto& [text, state] : states) {
    const auto r = ParseAs<StatusReport>("<" + text + "|MPos:0.000,0.000,0.000>");
    EXPECT_EQ(r.state, state) << text;
    EXPECT_EQ(FormatStatusReport(r), "<" + text + "|MPos:0.000,0.000,0.000>");
  }
  EXPECT_FALSE(ParseAs<StatusReport>("<Hold:0|MPos:0,0,0>").Moving());
  EXPECT_TRUE(ParseAs<StatusReport>("<Door:2|MPos:0,0,0>").Moving());
  EXPECT_TRUE(ParseAs<StatusReport>("<Home|MPos:0,0,0>").Moving());
}

TEST(GrblCodec, WorkPositionPlusOffsetIsMachinePosition) {
  auto report = ParseStatusReport("<Idle|WPos:-2.500,0.000,11.000|WCO:1.000,1.551,5.664>");
  ASSERT_TRUE(report);
  auto mpos = MachinePosition(*report, std::nullopt);
  ASSERT_TRUE(mpos);
  EXPECT_DOUBLE_EQ((*mpos)[0], -1.5);
  EXPECT_DOUBLE_EQ((*mpos)[1], 1.551);
  EXPECT_DOUBLE_EQ((*mpos)[2], 16.664);
  // WCO comes only every 10/30 reports: the last one known is used, none known is an error.
  auto later = ParseStatusReport("<Idle|WPos:0.000,0.000,0.000>");
  ASSERT_TRUE(later);
  EXPECT_DOUBLE_EQ((*MachinePosition(*later, report->work_offset))[2], 5.664);
  auto unknown = MachinePosition(*later, std::nullopt);
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("WCO"), std::string::npos);
}

TEST(GrblCodec, ErrorRepliesWithTheirTexts) {
  const std::vector<std::pair<int, std::string>> documented = {{1, "expected command letter"},
                                                               {2, "bad number format"},
                                                               {3, "invalid '$' statement"},
                                                               {5, "homing not enabled"},
                                                               {8, "not idle"},
                                                               {9, "G-code locked (alarm/jog)"},
                                                               {11, "line overflow"},
                                                               {15, "jog travel exceeded"},
                                                               {16, "invalid jog command"},
                                                               {20, "unsupported command"},
                                                               {22, "undefined feed rate"},
                                                               {38, "tool number too large"}};
  for (const auto& [code, text] : documented) {
    EXPECT_EQ(ParseAs<ErrorReply>("error:" + std::to_string(code)).code, code);
    EXPECT_EQ(ErrorText(code), text);
    EXPECT_EQ(FormatError(code), "error:" + std::to_string(code));
  }
  for (int code : {1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 20,
                   21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38}) {
    EXPECT_EQ(ErrorText(code).find("unknown"), std::string::npos) << code;
  }
  EXPECT_EQ(ErrorText(18), "unknown error 18");
}

TEST(GrblCodec, AlarmMessagesWithTheirTexts) {
  const std::vector<std::pair<int, std::string>> alarms = {
      {1, "hard limit (position lost)"}, {2, "soft limit (position kept)"},
      {3, "reset while moving"},         {4, "probe not in expected initial state"},
      {5, "probe no contact"},           {6, "homing reset"},
      {7, "door opened during homing"},  {8, "pull-off failed to clear switch"},
      {9, "switch not found"},           {10, "second dual-axis switch not found"}};
  for (const auto& [code, text] : alarms) {
    EXPECT_EQ(ParseAs<AlarmMessage>(FormatAlarm(code)).code, code);
    EXPECT_EQ(AlarmText(code), text);
  }
  EXPECT_EQ(AlarmText(11), "unknown alarm 11");
  EXPECT_TRUE(AlarmLosesPosition(1) && AlarmLosesPosition(3) && AlarmLosesPosition(9));
  EXPECT_FALSE(AlarmLosesPosition(2));
  EXPECT_TRUE(AlarmNeedsReset(1) && AlarmNeedsReset(2) && !AlarmNeedsReset(3));
}

TEST(GrblCodec, PushMessages) {
  EXPECT_EQ(ParseAs<WelcomeMessage>("Grbl 1.1h ['$' for help]").version, "1.1h");
  EXPECT_EQ(ParseAs<WelcomeMessage>("Grbl 0.9j ['$' for help]").version, "0.9j");
  EXPECT_EQ(FormatWelcome("1.1f"), "Grbl 1.1f ['$' for help]");
  const auto reset = ParseAs<FeedbackMessage>("[MSG:Reset to continue]");
  EXPECT_EQ(reset.type, "MSG");
  EXPECT_EQ(reset.text, kMsgResetToContinue);
  EXPECT_EQ(ParseAs<FeedbackMessage>("[MSG:'$H'|'$X' to unlock]").text, kMsgAlarmLock);
  EXPECT_EQ(ParseAs<FeedbackMessage>("[MSG:Caution: Unlocked]").text, kMsgUnlocked);
  EXPECT_EQ(ParseAs<FeedbackMessage>("[GC:G0 G54 G17 G21 G90 G94 M0 M5 M9 T0 F0. S0.]").type, "GC");
  EXPECT_EQ(ParseAs<FeedbackMessage>("[VER:v1.1d.20161014:Some string]").text,
            "v1.1d.20161014:Some string");
  EXPECT_EQ(ParseAs<FeedbackMessage>("[PRB:0.000,0.000,0.000:0]").type, "PRB");
  const auto startup = ParseAs<StartupLineResult>(">G54G20:ok");
  EXPECT_EQ(startup.line, "G54G20");
  EXPECT_EQ(startup.error_code, 0);
  EXPECT_EQ(ParseAs<StartupLineResult>(">G54G20:error:20").error_code, 20);
  EXPECT_EQ(ParseAs<StartupLineSetting>("$N0=G54").line, "G54");
  EXPECT_EQ(ParseAs<StartupLineSetting>("$N1=").index, 1);
}

TEST(GrblCodec, SettingsListingOfTheDoc) {
  const std::string listing =
      "$0=10\n$1=25\n$2=0\n$3=0\n$4=0\n$5=0\n$6=0\n$10=255\n$11=0.010\n$12=0.002\n$13=0\n"
      "$20=0\n$21=0\n$22=0\n$23=0\n$24=25.000\n$25=500.000\n$26=250\n$27=1.000\n$30=1000\n"
      "$31=0\n$32=0\n$100=250.000\n$101=250.000\n$102=250.000\n$110=500.000\n$111=500.000\n"
      "$112=500.000\n$120=10.000\n$121=10.000\n$122=10.000\n$130=200.000\n$131=200.000\n"
      "$132=200.000\nok";
  std::map<int, double> settings;
  std::size_t start = 0;
  bool ok = false;
  while (start < listing.size()) {
    const std::size_t end = listing.find('\n', start);
    const std::string line = listing.substr(start, end - start);
    start = end == std::string::npos ? listing.size() : end + 1;
    auto m = ParseLine(line);
    ASSERT_TRUE(m) << m.error().ToString();
    if (std::holds_alternative<OkReply>(*m)) ok = true;
    if (auto* s = std::get_if<SettingLine>(&*m)) settings[s->number] = s->value;
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(settings.size(), 34U);
  EXPECT_DOUBLE_EQ(settings[11], 0.01);
  EXPECT_DOUBLE_EQ(settings[101], 250.0);
  EXPECT_DOUBLE_EQ(settings[132], 200.0);
  EXPECT_EQ(FormatSetting(100, 250.0, 3), "$100=250.000");
  EXPECT_EQ(EncodeSettingWrite(23, 3, 0), "$23=3\n");
}

TEST(GrblCodec, MalformedLinesAreRejectedClearly) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<Idle|MPos:0.000,0.000>", "3 to 6 numbers"},
      {"<Idle|MPos:0.000,abc,0.000>", "3 to 6 numbers"},
      {"<Idle|MPos:nan,0.000,0.000>", "3 to 6 numbers"},
      {"<Idle|MPos:0.000,0.000,0.000", "enclosed in < >"},
      {"<Bogus|MPos:0.000,0.000,0.000>", "unknown machine state 'Bogus'"},
      {"<Hold:7|MPos:0.000,0.000,0.000>", "invalid sub-state 'Hold:7'"},
      {"<Idle:1|MPos:0.000,0.000,0.000>", "invalid sub-state"},
      {"<Idle|FS:0,0|MPos:0.000,0.000,0.000>", "second field must be MPos: or WPos:"},
      {"<Idle>", "needs a state and a position"},
      {"<Idle|MPos:1,2,3|Pn:Q>", "invalid Pn field"},
      {"<Idle|MPos:1,2,3|WCO:1,2>", "invalid WCO field"},
      {"<Idle|MPos:1,2,3|FS:1>", "invalid FS field"},
      {"<Idle|MPos:1,2,3||FS:0,0>", "not type:value"},
      {"<Idle|MPos:1,2,3|FS:0,0|FS:0,0>", "field FS repeated"},
      {"error:", "error code"},
      {"error:abc", "error code"},
      {"ALARM:x", "alarm code"},
      {"okay", "not a Grbl 1.1 response"},
      {"Grbl 1.1h", "welcome message"},
      {"[MSG Reset]", "[TYPE:text]"},
      {"$100=abc", "$N=value"},
      {"", "empty line"},
  };
  for (const auto& [line, why] : cases) {
    const std::string message = ParseFailure(line);
    EXPECT_NE(message.find(why), std::string::npos) << line << " -> " << message;
  }
  // Garbage bytes are quoted printably.
  const std::string garbage("\xF8\x1B~\x92g", 5);
  EXPECT_NE(ParseFailure(garbage).find("'\\xF8\\x1B~\\x92g'"), std::string::npos);
}

TEST(GrblCodec, MoveEncoders) {
  EXPECT_EQ(*EncodeJog(JogMode::kMachineAbsolute, {{'Y', "-12.345"}}, 600.0),
            "$J=G53 G21 Y-12.345 F600.000\n");
  EXPECT_EQ(*EncodeLinearMove(true, {{'X', "10.000"}, {'Z', "1.5"}}, 1200.0),
            "G90 G1 X10.000 Z1.5 F1200.000\n");
  EXPECT_EQ(*EncodeLinearMove(false, {{'X', "-1"}}, 10.0), "G91 G1 X-1 F10.000\n");
  EXPECT_EQ(EncodeHome(), "$H\n");
  EXPECT_EQ(EncodeUnlock(), "$X\n");
  EXPECT_EQ(EncodeSettingsQuery(), "$$\n");
  EXPECT_FALSE(EncodeJog(JogMode::kIncremental, {}, 100.0));
  EXPECT_FALSE(EncodeJog(JogMode::kIncremental, {{'A', "1"}}, 100.0));
  EXPECT_FALSE(EncodeJog(JogMode::kIncremental, {{'X', "1"}}, 0.0));
  EXPECT_FALSE(EncodeJog(JogMode::kIncremental, {{'X', "1x"}}, 10.0));
}

TEST(GrblCodec, StatusReportRoundTrip) {
  StatusReport r;
  r.state = MachineState::kHold;
  r.substate = 0;
  r.position = {1.5, -0.0001, 200.0};
  r.feed = 0.0;
  r.spindle = 0.0;
  r.pins = "XZ";
  r.work_offset = std::vector<double>{0.0, 0.0, 0.0};
  const std::string text = FormatStatusReport(r);
  EXPECT_EQ(text, "<Hold:0|MPos:1.500,-0.000,200.000|FS:0,0|Pn:XZ|WCO:0.000,0.000,0.000>");
  auto back = ParseStatusReport(text);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pins, "XZ");
  EXPECT_EQ(back->position[1], 0.0);
  r.position[1] = 0.25;
  auto again = ParseStatusReport(FormatStatusReport(r));
  ASSERT_TRUE(again);
  EXPECT_EQ(FormatStatusReport(*again), FormatStatusReport(r));
  EXPECT_EQ(FormatNumber(-0.0, 3), "0.000");
}

TEST(GrblCodec, ReadGrblFloatKeepsEightDigitsInFloat) {
  const auto read = [](std::string_view text, std::size_t expect_pos) {
    std::size_t pos = 0;
    const auto v = ReadGrblFloat(text, pos);
    EXPECT_EQ(pos, v ? expect_pos : 0U) << text;
    return v.value_or(-999.0);
  };
  EXPECT_EQ(read("1.5", 3), 1.5);
  EXPECT_EQ(read("-.5", 3), -0.5);
  EXPECT_EQ(read("1e5", 1), 1.0);
  EXPECT_EQ(read("123456789", 9), static_cast<double>(12345678.0F * 10.0F));  // 9th dropped
  EXPECT_FLOAT_EQ(static_cast<float>(read("0.00000012345", 13)), 1e-7F);      // zeros count too
  std::size_t pos = 0;
  EXPECT_FALSE(ReadGrblFloat(".", pos));
  EXPECT_FALSE(ReadGrblFloat("-X", pos));
  EXPECT_EQ(GrblStepsOf(49.38, 250.0), 12345);
}

// Steps -> mm text -> Grbl's read_float and lround(mm * steps/mm) in float gives back exactly the
// step count, over +-1 m of travel, also for steps/mm without a finite decimal expansion.
TEST(GrblCodec, StepsToMillimetresIsExact) {
  std::mt19937 random(7);
  for (double spm : {250.0, 80.0, 100.0, 88.889, 3.3333333, 800.0, 999.0}) {
    const auto range = static_cast<std::int64_t>(1000.0 * spm);
    std::uniform_int_distribution<std::int64_t> steps(-range, range);
    for (int i = 0; i < 2000; ++i) {
      const std::int64_t s = steps(random);
      auto text = StepsToMillimetres(s, spm);
      ASSERT_TRUE(text) << spm << " " << s << ": " << text.error().ToString();
      std::size_t pos = 0;
      EXPECT_EQ(GrblStepsOf(*ReadGrblFloat(*text, pos), spm), s) << *text;
    }
  }
  EXPECT_EQ(*StepsToMillimetres(12345, 250.0), "49.380");
  EXPECT_EQ(*StepsToMillimetres(-1, 80.0), "-0.013");  // -1.04 steps: rounds to -1
  EXPECT_EQ(MillimetresToSteps(49.38, 250.0), 12345);
  auto too_long = StepsToMillimetres(1'000'000'000'000, 1.0);
  ASSERT_FALSE(too_long);
  EXPECT_NE(too_long.error().message.find("cannot be written exactly"), std::string::npos);
  EXPECT_FALSE(StepsToMillimetres(1, 0.0));
  EXPECT_TRUE(ReportResolvesSteps(999.0, false));
  EXPECT_FALSE(ReportResolvesSteps(1000.0, false));
  EXPECT_FALSE(ReportResolvesSteps(400.0, true));  // 0.0001 in = 0.00254 mm
}

}  // namespace
}  // namespace probecal::traverse::grbl
