// GRBL 1.1 codec: error and alarm texts, the formatting of Grbl's lines (used by the simulator)
// and the encoding of the host's commands, with exact steps <-> mm conversion.
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "probecal/traverse/grbl_codec.hpp"

namespace probecal::traverse::grbl {
namespace {

// REFERENCE §6 (gnea/grbl doc/csv/error_codes_en_US.csv, reworded there).
constexpr std::array<std::pair<int, std::string_view>, 36> kErrors = {{
    {1, "expected command letter"},
    {2, "bad number format"},
    {3, "invalid '$' statement"},
    {4, "negative value"},
    {5, "homing not enabled"},
    {6, "step pulse < 3 us"},
    {7, "EEPROM read fail"},
    {8, "not idle"},
    {9, "G-code locked (alarm/jog)"},
    {10, "soft limits need homing"},
    {11, "line overflow"},
    {12, "step rate > 30 kHz"},
    {13, "check door"},
    {14, "line length exceeded (EEPROM)"},
    {15, "jog travel exceeded"},
    {16, "invalid jog command"},
    {17, "laser mode needs PWM"},
    {20, "unsupported command"},
    {21, "modal group violation"},
    {22, "undefined feed rate"},
    {23, "integer value required"},
    {24, "two axis-word commands"},
    {25, "repeated word"},
    {26, "no axis words"},
    {27, "bad line number"},
    {28, "missing value word"},
    {29, "G59.x unsupported"},
    {30, "G53 only with G0/G1"},
    {31, "axis words unused"},
    {32, "arc needs in-plane axis word"},
    {33, "invalid motion target"},
    {34, "invalid arc radius"},
    {35, "arc needs in-plane offset"},
    {36, "unused value words"},
    {37, "G43.1 wrong axis"},
    {38, "tool number too large"},
}};

constexpr std::array<std::pair<int, std::string_view>, 10> kAlarms = {{
    {1, "hard limit (position lost)"},
    {2, "soft limit (position kept)"},
    {3, "reset while moving"},
    {4, "probe not in expected initial state"},
    {5, "probe no contact"},
    {6, "homing reset"},
    {7, "door opened during homing"},
    {8, "pull-off failed to clear switch"},
    {9, "switch not found"},
    {10, "second dual-axis switch not found"},
}};

template <std::size_t N>
std::string Lookup(const std::array<std::pair<int, std::string_view>, N>& table, int code,
                   std::string_view unknown) {
  for (const auto& [number, text] : table) {
    if (number == code) return std::string(text);
  }
  return std::string(unknown) + " " + std::to_string(code);
}

std::string Targets(const std::vector<AxisTarget>& targets) {
  std::string out;
  for (const AxisTarget& t : targets) out += " " + std::string(1, t.axis) + t.value;
  return out;
}

Status CheckMove(const std::vector<AxisTarget>& targets, double feed_mm_min) {
  if (targets.empty()) return MakeError(ErrorCode::kInvalidArgument, "a move needs an axis word");
  for (const AxisTarget& t : targets) {
    if (t.axis != 'X' && t.axis != 'Y' && t.axis != 'Z') {
      return MakeError(ErrorCode::kInvalidArgument,
                       std::string("axis '") + t.axis + "' is not X, Y or Z");
    }
    char* end = nullptr;
    const double v = std::strtod(t.value.c_str(), &end);
    if (t.value.empty() || *end != '\0' || !std::isfinite(v)) {
      return MakeError(ErrorCode::kInvalidArgument, "axis value '" + t.value + "' is no number");
    }
  }
  if (!(feed_mm_min > 0.0 && std::isfinite(feed_mm_min))) {
    return MakeError(ErrorCode::kInvalidArgument, "feed rate must be > 0 mm/min");
  }
  return {};
}

}  // namespace

Result<int> AxisIndexOfMotor(int motor) {
  if (motor < 1 || motor > kAxisCount) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "motor " + std::to_string(motor) +
                         " does not exist: GRBL drives motors 1 (X), 2 (Y) and 3 (Z)");
  }
  return motor - 1;
}

Result<char> AxisLetterOfMotor(int motor) {
  auto index = AxisIndexOfMotor(motor);
  if (!index) return std::unexpected(index.error());
  return kAxisLetters[static_cast<std::size_t>(*index)];
}

std::string ErrorText(int code) { return Lookup(kErrors, code, "unknown error"); }
std::string AlarmText(int code) { return Lookup(kAlarms, code, "unknown alarm"); }
bool AlarmLosesPosition(int code) { return code == 1 || code == 3 || (code >= 6 && code <= 10); }
bool AlarmNeedsReset(int code) { return code == 1 || code == 2; }

std::string_view ToString(MachineState state) {
  switch (state) {
    case MachineState::kIdle:
      return "Idle";
    case MachineState::kRun:
      return "Run";
    case MachineState::kHold:
      return "Hold";
    case MachineState::kJog:
      return "Jog";
    case MachineState::kAlarm:
      return "Alarm";
    case MachineState::kDoor:
      return "Door";
    case MachineState::kCheck:
      return "Check";
    case MachineState::kHome:
      return "Home";
    case MachineState::kSleep:
      return "Sleep";
  }
  return "?";
}

std::string FormatNumber(double value, int decimals) {
  char buffer[64];
  if (value == 0.0) value = 0.0;  // no "-0.000" for an exact negative zero
  const auto [ptr, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (ec != std::errc()) return "0";
  return std::string(buffer, ptr);
}

std::string FormatStatusReport(const StatusReport& r, int decimals) {
  const auto list = [&](const std::vector<double>& values, int places) {
    std::string out;
    for (std::size_t i = 0; i < values.size(); ++i) {
      out += (i ? "," : "") + FormatNumber(values[i], places);
    }
    return out;
  };
  std::string out = "<" + std::string(ToString(r.state));
  if (r.substate >= 0) out += ":" + std::to_string(r.substate);
  out += (r.machine_position ? "|MPos:" : "|WPos:") + list(r.position, decimals);
  if (r.buffer) {
    out += "|Bf:" + std::to_string(r.buffer->first) + "," + std::to_string(r.buffer->second);
  }
  if (r.line_number) out += "|Ln:" + std::to_string(*r.line_number);
  if (r.feed && r.spindle) {
    out += "|FS:" + FormatNumber(*r.feed, 0) + "," + FormatNumber(*r.spindle, 0);
  } else if (r.feed) {
    out += "|F:" + FormatNumber(*r.feed, 0);
  }
  if (!r.pins.empty()) out += "|Pn:" + r.pins;
  if (r.work_offset) out += "|WCO:" + list(*r.work_offset, decimals);
  if (r.overrides) {
    out += "|Ov:" + std::to_string((*r.overrides)[0]) + "," + std::to_string((*r.overrides)[1]) +
           "," + std::to_string((*r.overrides)[2]);
  }
  if (!r.accessories.empty()) out += "|A:" + r.accessories;
  for (const auto& [type, value] : r.other) out += "|" + type + ":" + value;
  return out + ">";
}

std::string FormatWelcome(std::string_view version) {
  return "Grbl " + std::string(version) + " ['$' for help]";
}
std::string FormatError(int code) { return "error:" + std::to_string(code); }
std::string FormatAlarm(int code) { return "ALARM:" + std::to_string(code); }
std::string FormatFeedback(std::string_view type, std::string_view text) {
  return "[" + std::string(type) + ":" + std::string(text) + "]";
}
std::string FormatSetting(int number, double value, int decimals) {
  return "$" + std::to_string(number) + "=" + FormatNumber(value, decimals);
}

std::string EncodeLine(std::string_view command) { return std::string(command) + "\n"; }
std::string EncodeHome() { return "$H\n"; }
std::string EncodeUnlock() { return "$X\n"; }
std::string EncodeSettingsQuery() { return "$$\n"; }
std::string EncodeSettingWrite(int number, double value, int decimals) {
  return FormatSetting(number, value, decimals) + "\n";
}

Result<std::string> EncodeJog(JogMode mode, const std::vector<AxisTarget>& targets,
                              double feed_mm_min) {
  if (auto ok = CheckMove(targets, feed_mm_min); !ok) return std::unexpected(ok.error());
  const std::string_view distance = mode == JogMode::kIncremental ? "G91" : "G53";
  return "$J=" + std::string(distance) + " G21" + Targets(targets) + " F" +
         FormatNumber(feed_mm_min, 3) + "\n";
}

Result<std::string> EncodeLinearMove(bool absolute, const std::vector<AxisTarget>& targets,
                                     double feed_mm_min) {
  if (auto ok = CheckMove(targets, feed_mm_min); !ok) return std::unexpected(ok.error());
  return std::string(absolute ? "G90" : "G91") + " G1" + Targets(targets) + " F" +
         FormatNumber(feed_mm_min, 3) + "\n";
}

Result<std::string> StepsToMillimetres(std::int64_t steps, double steps_per_mm) {
  if (!(steps_per_mm > 0.0 && std::isfinite(steps_per_mm))) {
    return MakeError(ErrorCode::kInvalidArgument, "steps per mm must be > 0");
  }
  const double mm = static_cast<double>(steps) / steps_per_mm;
  for (int decimals = 3; decimals <= 6; ++decimals) {
    const std::string text = FormatNumber(mm, decimals);
    std::size_t pos = 0;
    const auto parsed = ReadGrblFloat(text, pos);
    if (parsed && pos == text.size() && GrblStepsOf(*parsed, steps_per_mm) == steps) return text;
  }
  return MakeError(ErrorCode::kInvalidArgument, std::to_string(steps) + " steps at " +
                                                    FormatNumber(steps_per_mm, 3) +
                                                    " steps/mm cannot be written exactly in " +
                                                    std::to_string(kMaxNumberDigits) + " digits");
}

std::optional<double> ReadGrblFloat(std::string_view text, std::size_t& pos) {
  std::size_t i = pos;
  bool negative = false;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) negative = text[i++] == '-';
  std::uint32_t intval = 0;
  int exp = 0;
  int ndigit = 0;
  bool decimal = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      ++ndigit;
      if (ndigit <= kMaxNumberDigits) {
        if (decimal) --exp;
        intval = intval * 10 + static_cast<std::uint32_t>(c - '0');
      } else if (!decimal) {
        ++exp;  // overflow digits before the point are dropped but scale
      }
    } else if (c == '.' && !decimal) {
      decimal = true;
    } else {
      break;
    }
  }
  if (ndigit == 0) return std::nullopt;
  pos = i;
  float value = static_cast<float>(intval);
  if (value != 0.0F) {
    while (exp <= -2) {
      value *= 0.01F;
      exp += 2;
    }
    if (exp < 0) {
      value *= 0.1F;
    } else {
      for (; exp > 0; --exp) value *= 10.0F;
    }
  }
  return negative ? -static_cast<double>(value) : static_cast<double>(value);
}

std::int64_t GrblStepsOf(double mm, double steps_per_mm) {
  return std::llround(static_cast<float>(mm) * static_cast<float>(steps_per_mm));
}

std::int64_t MillimetresToSteps(double mm, double steps_per_mm) {
  return std::llround(mm * steps_per_mm);
}

bool ReportResolvesSteps(double steps_per_mm, bool report_inches) {
  const double quantum_mm = report_inches ? kMmPerInch * 1e-4 : 1e-3;
  return steps_per_mm * quantum_mm < 1.0;
}

}  // namespace probecal::traverse::grbl
