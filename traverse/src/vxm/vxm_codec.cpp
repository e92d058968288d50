// Velmex VXM codec: encoders, instruction parser and reply decoders (see vxm_codec.hpp).
#include "probecal/traverse/vxm_codec.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace probecal::traverse::vxm {
namespace {

constexpr char kQueries[] = {'X', 'Y', 'Z', 'T'};

std::unexpected<Error> ParseError(std::string message) {
  return MakeError(ErrorCode::kParse, std::move(message));
}

std::unexpected<Error> BadInstruction(std::string_view token, std::string_view why) {
  return ParseError("bad VXM command \"" + EscapeBytes(token) + "\": " + std::string(why));
}

std::optional<std::int64_t> ParseInteger(std::string_view text) {
  std::int64_t value = 0;
  if (text.empty()) return std::nullopt;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

bool IsAsync(char c) { return c == kProgramEnd || c == kOverTravelReport; }

std::string Shown(const std::string& rx) {
  constexpr std::size_t kShown = 16;
  return EscapeBytes(std::string_view(rx).substr(0, kShown)) + (rx.size() > kShown ? "..." : "");
}

}  // namespace

std::string EncodeCommand(char command) { return std::string{command, kLineEnd}; }

char PositionQuery(int motor) {
  return motor >= 1 && motor <= kMaxMotors ? kQueries[motor - 1] : '\0';
}

int MotorOfPositionQuery(char query) {
  for (int m = 1; m <= kMaxMotors; ++m) {
    if (kQueries[m - 1] == query) return m;
  }
  return 0;
}

Result<std::string> EncodeInstruction(const Instruction& in) {
  using Op = Instruction::Op;
  const std::string m = std::to_string(in.motor);
  const std::string x = std::to_string(in.value);
  if (in.op != Op::kOverTravel && (in.motor < 1 || in.motor > kMaxMotors)) {
    return MakeError(ErrorCode::kInvalidArgument, "VXM motor " + m + " outside 1..4");
  }
  auto out_of_range = [&](std::string_view what) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "VXM " + std::string(what) + " " + x + " out of range");
  };
  switch (in.op) {
    case Op::kSpeed:
      if (in.value < kMinSpeedStepsS || in.value > kMaxSpeedStepsS) return out_of_range("speed");
      return "S" + m + "M" + x;
    case Op::kAccel:
      if (in.value < kMinAccelSetting || in.value > kMaxAccelSetting) {
        return out_of_range("acceleration setting");
      }
      return "A" + m + "M" + x;
    case Op::kIndex:
      // I1M0 would run to the positive limit: a zero relative index cannot be encoded.
      if (in.value == 0) return out_of_range("relative index (0 means 'to the limit')");
      if (std::abs(in.value) > kMaxIndexSteps) return out_of_range("relative index");
      return "I" + m + "M" + x;
    case Op::kIndexAbsolute:
      if (std::abs(in.value) > kMaxIndexSteps) return out_of_range("absolute index");
      return "IA" + m + "M" + x;
    case Op::kToPositiveLimit:
      return "I" + m + "M0";
    case Op::kToNegativeLimit:
      return "I" + m + "M-0";
    case Op::kSetZero:
      return "IA" + m + "M-0";
    case Op::kLimitMode:
      if (in.value < -2 || in.value > 2) return out_of_range("limit switch mode");
      return "setL" + m + "M" + x;
    case Op::kOverTravel:
      if (in.value < 0 || in.value > 3) return out_of_range("over-travel setting");
      return "O" + x;
  }
  return out_of_range("command");
}

Result<Instruction> ParseInstruction(std::string_view token) {
  using Op = Instruction::Op;
  if (token.size() >= 2 && token[0] == 'O') {
    auto x = ParseInteger(token.substr(1));
    if (!x || *x < 0 || *x > 3) return BadInstruction(token, "over-travel setting not 0..3");
    return Instruction{Op::kOverTravel, 0, *x};
  }
  std::string_view head;
  for (std::string_view h : {"setL", "IA", "I", "S", "A"}) {
    if (token.starts_with(h)) {
      head = h;
      break;
    }
  }
  if (head.empty()) return BadInstruction(token, "unknown command");
  std::string_view rest = token.substr(head.size());
  if (rest.size() < 3 || rest[0] < '1' || rest[0] > '4' || rest[1] != 'M') {
    return BadInstruction(token, "expected <motor 1..4>M<value>");
  }
  const int motor = rest[0] - '0';
  const std::string_view value = rest.substr(2);
  if (head == "I" || head == "IA") {
    const bool absolute = head == "IA";
    if (value == "-0") return Instruction{absolute ? Op::kSetZero : Op::kToNegativeLimit, motor, 0};
    auto x = ParseInteger(value);
    if (!x) return BadInstruction(token, "index is not an integer");
    if (std::abs(*x) > kMaxIndexSteps) return BadInstruction(token, "index out of range");
    if (!absolute && *x == 0) return Instruction{Op::kToPositiveLimit, motor, 0};
    return Instruction{absolute ? Op::kIndexAbsolute : Op::kIndex, motor, *x};
  }
  auto x = ParseInteger(value);
  if (!x) return BadInstruction(token, "value is not an integer");
  if (head == "S") {
    if (*x < kMinSpeedStepsS || *x > kMaxSpeedStepsS) return BadInstruction(token, "bad speed");
    return Instruction{Op::kSpeed, motor, *x};
  }
  if (head == "A") {
    if (*x < kMinAccelSetting || *x > kMaxAccelSetting) {
      return BadInstruction(token, "acceleration setting not 1..127");
    }
    return Instruction{Op::kAccel, motor, *x};
  }
  if (*x < -2 || *x > 2) return BadInstruction(token, "limit switch mode not -2..2");
  return Instruction{Op::kLimitMode, motor, *x};
}

Result<std::string> EncodeProgram(std::span<const Instruction> program) {
  std::string line(1, kClear);
  for (const Instruction& in : program) {
    auto text = EncodeInstruction(in);
    if (!text) return std::unexpected(text.error());
    line += ',';
    line += *text;
  }
  line += ",R";
  line += kLineEnd;
  return line;
}

Result<int> SpeedSetting(double speed_steps_s) {
  const double s = std::round(speed_steps_s);
  if (!(s >= kMinSpeedStepsS && s <= kMaxSpeedStepsS)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "VXM speed " + std::to_string(speed_steps_s) + " steps/s outside " +
                         std::to_string(kMinSpeedStepsS) + ".." + std::to_string(kMaxSpeedStepsS));
  }
  return static_cast<int>(s);
}

Result<int> AccelSetting(double accel_steps_s2) {
  const double a = std::round(accel_steps_s2 / kAccelUnitStepsS2);
  if (!(accel_steps_s2 > 0.0) || !(a <= kMaxAccelSetting)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "VXM acceleration " + std::to_string(accel_steps_s2) +
                         " steps/s^2 outside the settings 1..127 (1 unit = " +
                         std::to_string(static_cast<int>(kAccelUnitStepsS2)) + " steps/s^2)");
  }
  return std::max(static_cast<int>(a), kMinAccelSetting);
}

std::string EncodePosition(std::int64_t steps) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%c%0*lld%c", steps < 0 ? '-' : '+', kPositionDigits,
                static_cast<long long>(steps < 0 ? -steps : steps), kLineEnd);
  return digits;
}

Result<std::int64_t> DecodePosition(std::string_view text) {
  if (text.size() < 2 || (text[0] != '+' && text[0] != '-') ||
      text.size() - 1 > kMaxPositionDigits) {
    return ParseError("bad VXM position reply \"" + EscapeBytes(text) + "\"");
  }
  std::int64_t value = 0;
  for (char c : text.substr(1)) {
    if (c < '0' || c > '9') {
      return ParseError("bad VXM position reply \"" + EscapeBytes(text) + "\"");
    }
    value = value * 10 + (c - '0');
  }
  return text[0] == '-' ? -value : value;
}

Result<ControllerState> DecodeStatus(char c) {
  switch (c) {
    case 'R':
    case 'B':
    case 'J':
    case 'b':
      return static_cast<ControllerState>(c);
    default:
      return ParseError("bad VXM status reply \"" + EscapeBytes(std::string_view(&c, 1)) +
                        "\" (expected R, B, J or b)");
  }
}

LimitInputs DecodeLimits(std::uint8_t byte) {
  LimitInputs limits;
  for (int m = 0; m < kMaxMotors; ++m) {
    limits.negative[m] = (byte & (1U << (2 * m))) == 0;
    limits.positive[m] = (byte & (1U << (2 * m + 1))) == 0;
  }
  return limits;
}

std::uint8_t EncodeLimits(const LimitInputs& limits) {
  unsigned byte = 0xFF;
  for (int m = 0; m < kMaxMotors; ++m) {
    if (limits.negative[m]) byte &= ~(1U << (2 * m));
    if (limits.positive[m]) byte &= ~(1U << (2 * m + 1));
  }
  return static_cast<std::uint8_t>(byte);
}

std::size_t TakeAsync(std::string& rx, AsyncEvents& events) {
  std::size_t n = 0;
  while (n < rx.size()) {
    const char c = rx[n];
    if (c == kProgramEnd) {
      ++events.program_finished;
    } else if (c == kOverTravelReport) {
      ++events.over_travel;
    } else if (c != '\r' && c != '\n') {
      break;
    }
    ++n;
  }
  rx.erase(0, n);
  return n;
}

Result<std::optional<ControllerState>> TakeStatusReply(std::string& rx, AsyncEvents& events,
                                                       bool echo) {
  TakeAsync(rx, events);
  if (echo && !rx.empty() && rx[0] == kVerify) {
    rx.erase(0, 1);
    TakeAsync(rx, events);
  }
  if (rx.empty()) return std::optional<ControllerState>{};
  auto state = DecodeStatus(rx[0]);
  if (!state) return ParseError("bad reply to 'V': \"" + Shown(rx) + "\" (expected R, B, J or b)");
  rx.erase(0, 1);
  return std::optional<ControllerState>{*state};
}

Result<std::optional<std::int64_t>> TakePositionReply(std::string& rx, char query,
                                                      AsyncEvents& events, bool echo) {
  TakeAsync(rx, events);
  if (echo && !rx.empty() && rx[0] == query) {
    rx.erase(0, 1);
    TakeAsync(rx, events);
  }
  auto bad = [&] {
    return ParseError(std::string("bad reply to '") + query + "': \"" + Shown(rx) +
                      "\" (expected sign, digits, CR)");
  };
  if (rx.empty()) return std::optional<std::int64_t>{};
  if (rx[0] != '+' && rx[0] != '-') return bad();
  for (std::size_t i = 1; i < rx.size(); ++i) {
    const char c = rx[i];
    if (c == kLineEnd) {
      auto value = DecodePosition(std::string_view(rx).substr(0, i));
      if (!value) return bad();
      rx.erase(0, i + 1);
      return std::optional<std::int64_t>{*value};
    }
    if (c < '0' || c > '9' || i > kMaxPositionDigits) return bad();
  }
  return std::optional<std::int64_t>{};
}

Result<std::optional<std::uint8_t>> TakeLimitReply(std::string& rx, AsyncEvents& events,
                                                   bool settled, bool echo) {
  if (echo && !rx.empty() && rx[0] == kLimitQuery) rx.erase(0, 1);
  while (rx.size() >= 2 && IsAsync(rx[0])) {
    ++(rx[0] == kProgramEnd ? events.program_finished : events.over_travel);
    rx.erase(0, 1);
  }
  if (rx.empty() || (rx.size() == 1 && IsAsync(rx[0]) && !settled)) {
    return std::optional<std::uint8_t>{};
  }
  const auto byte = static_cast<std::uint8_t>(rx[0]);
  rx.erase(0, 1);
  return std::optional<std::uint8_t>{byte};
}

std::string EscapeBytes(std::string_view bytes) {
  std::string out;
  for (char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\r') {
      out += "\\r";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\\' || c == '"') {
      out += '\\';
      out += ch;
    } else if (c >= 0x20 && c < 0x7F) {
      out += ch;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out;
}

}  // namespace probecal::traverse::vxm
