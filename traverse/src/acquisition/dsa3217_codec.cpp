// DSA3217 commands, LIST reply lines, timing and binary packets (see dsa3217_codec.hpp).
#include "probecal/traverse/dsa3217_codec.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "byte_order.hpp"

namespace probecal::traverse::dsa3217 {
namespace {

using namespace acquisition_detail;  // NOLINT(google-build-using-namespace)

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Splits off the first whitespace-separated token.
std::string_view NextToken(std::string_view& rest) {
  rest = Trim(rest);
  std::size_t end = 0;
  while (end < rest.size() && !std::isspace(static_cast<unsigned char>(rest[end]))) ++end;
  std::string_view token = rest.substr(0, end);
  rest = Trim(rest.substr(end));
  return token;
}

std::optional<long long> ParseInteger(std::string_view s) {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

Status IntegerIn(std::string_view name, std::string_view value, long long lo, long long hi) {
  const auto v = ParseInteger(value);
  if (!v || *v < lo || *v > hi) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DSA3217: SET " + std::string(name) + " " + std::string(value) +
                         ": value outside " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return {};
}

struct VerbName {
  Verb verb;
  std::string_view name;
};
constexpr std::array<VerbName, 10> kVerbs = {{{Verb::kSet, "SET"},
                                              {Verb::kScan, "SCAN"},
                                              {Verb::kStop, "STOP"},
                                              {Verb::kCalz, "CALZ"},
                                              {Verb::kList, "LIST"},
                                              {Verb::kVersion, "VERSION"},
                                              {Verb::kStatus, "STATUS"},
                                              {Verb::kClear, "CLEAR"},
                                              {Verb::kError, "ERROR"},
                                              {Verb::kSave, "SAVE"}}};

constexpr auto kOrder = kByteOrder;

}  // namespace

std::size_t PacketSize(int type) {
  switch (type) {
    case kTypeRaw:
      return kRawPacketSize;
    case kTypeEu:
      return kEuPacketSize;
    case kTypeRawTime:
      return kRawTimePacketSize;
    case kTypeEuTime:
      return kEuTimePacketSize;
    case kTypeEuFloatTemp:
      return kEuFloatTempPacketSize;
    case kTypeStatus:
      return kStatusPacketSize;
    default:
      return 0;
  }
}

Status ValidatePeriod(int period_us) {
  if (period_us < kMinPeriodUs || period_us > kMaxPeriodUs) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DSA3217: PERIOD " + std::to_string(period_us) + " us outside 125..65535");
  }
  return {};
}

Status ValidateAverage(int average) {
  if (average < kMinAverage || average > kMaxAverage) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DSA3217: AVG " + std::to_string(average) + " outside 1..240");
  }
  return {};
}

Result<Timing> ChooseTiming(double rate_hz, int min_average) {
  if (!(rate_hz > 0.0 && std::isfinite(rate_hz))) {
    return MakeError(ErrorCode::kInvalidArgument, "DSA3217: frame rate must be > 0 Hz");
  }
  if (auto ok = ValidateAverage(min_average); !ok) return std::unexpected(ok.error());
  for (int average = min_average; average <= kMaxAverage; ++average) {
    const double period = 1e6 / (kChannels * average * rate_hz);
    const double rounded = std::round(period);
    if (period < kMinPeriodUs * (1.0 - 1e-12)) {
      const double max_rate = FrameRateHz(kMinPeriodUs, min_average);
      return MakeError(ErrorCode::kInvalidArgument,
                       "DSA3217: " + std::to_string(rate_hz) + " Hz is above the fastest rate " +
                           std::to_string(max_rate) + " Hz at AVG " + std::to_string(min_average));
    }
    if (rounded <= kMaxPeriodUs) return Timing{static_cast<int>(rounded), average};
  }
  return MakeError(ErrorCode::kInvalidArgument,
                   "DSA3217: " + std::to_string(rate_hz) + " Hz is below the slowest rate " +
                       std::to_string(FrameRateHz(kMaxPeriodUs, kMaxAverage)) + " Hz");
}

std::string FormatCommand(const Command& command) {
  std::string out;
  for (const auto& v : kVerbs) {
    if (v.verb == command.verb) out = std::string(v.name);
  }
  if (command.verb == Verb::kSet) {
    out += " " + command.name + " " + command.value;
  } else if (command.verb == Verb::kList) {
    out += " " + command.name;
  }
  out += kCommandTerminator;
  return out;
}

std::string FormatSet(std::string_view name, std::string_view value) {
  return FormatCommand(Command(Verb::kSet, std::string(name), std::string(value)));
}

std::string FormatSet(std::string_view name, int value) {
  return FormatSet(name, std::to_string(value));
}

Result<Command> ParseCommand(std::string_view line) {
  std::string_view rest = line;
  const std::string verb_text = Upper(NextToken(rest));
  if (verb_text.empty()) return MakeError(ErrorCode::kParse, "DSA3217: empty command");
  const auto* found = std::ranges::find(kVerbs, verb_text, &VerbName::name);
  if (found == kVerbs.end()) {
    return MakeError(ErrorCode::kParse, "DSA3217: unknown command '" + verb_text + "'");
  }
  Command command(found->verb);
  if (command.verb == Verb::kSet) {
    command.name = Upper(NextToken(rest));
    command.value = std::string(rest);
    if (command.name.empty() || command.value.empty()) {
      return MakeError(ErrorCode::kParse, "DSA3217: SET needs a name and a value");
    }
  } else if (command.verb == Verb::kList) {
    command.name = Upper(NextToken(rest));
    if (command.name.empty()) return MakeError(ErrorCode::kParse, "DSA3217: LIST needs a group");
    if (!rest.empty()) command.name += " " + Upper(rest);  // LIST ALL RANGES, ...
  } else if (!rest.empty()) {
    return MakeError(ErrorCode::kParse, "DSA3217: " + verb_text + " takes no argument");
  }
  return command;
}

bool IsValidUnit(std::string_view unit) {
  const std::string u = Upper(unit);
  return std::ranges::find(kUnits, std::string_view(u)) != kUnits.end();
}

Status ValidateSetting(std::string_view name, std::string_view value) {
  const std::string n = Upper(name);
  if (n == "EU") return IntegerIn(n, value, 0, 2);
  if (n == "AVG") return IntegerIn(n, value, kMinAverage, kMaxAverage);
  if (n == "PERIOD") return IntegerIn(n, value, kMinPeriodUs, kMaxPeriodUs);
  if (n == "FPS") return IntegerIn(n, value, 0, std::numeric_limits<std::int32_t>::max());
  if (n == "BIN" || n == "XSCANTRIG") return IntegerIn(n, value, 0, 1);
  if (n == "TIME") return IntegerIn(n, value, 0, 3);
  if (n == "UNITSCAN" && !IsValidUnit(value)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DSA3217: SET UNITSCAN " + std::string(value) + ": unknown unit");
  }
  return {};
}

std::string FormatSettingLine(const Setting& setting) {
  return "SET " + setting.name + " " + setting.value + "\r\n";
}

Result<Setting> ParseSettingLine(std::string_view line) {
  std::string_view rest = line;
  if (Upper(NextToken(rest)) != "SET") {
    return MakeError(ErrorCode::kParse,
                     "DSA3217: not a 'SET <NAME> <VALUE>' line: '" + std::string(line) + "'");
  }
  Setting setting;
  setting.name = Upper(NextToken(rest));
  setting.value = std::string(rest);
  if (setting.name.empty()) {
    return MakeError(ErrorCode::kParse,
                     "DSA3217: setting line without a name: '" + std::string(line) + "'");
  }
  return setting;
}

std::optional<double> Frame::time_s() const {
  if (time_unit == kTimeUnitUs) return static_cast<double>(time) * 1e-6;
  if (time_unit == kTimeUnitMs) return static_cast<double>(time) * 1e-3;
  return std::nullopt;
}

std::vector<std::uint8_t> EncodeFrame(const Frame& frame) {
  std::vector<std::uint8_t> out;
  out.reserve(kEuFloatTempPacketSize);
  PutU16<kOrder>(out, static_cast<std::uint16_t>(frame.type));
  PutU16<kOrder>(out, 0);
  PutU32<kOrder>(out, frame.frame_number);
  for (float p : frame.pressure) PutF32<kOrder>(out, p);
  if (frame.type == kTypeEuFloatTemp) {
    for (float t : frame.temperature) PutF32<kOrder>(out, t);
    return out;
  }
  for (std::int16_t t : frame.temperature_raw) PutU16<kOrder>(out, static_cast<std::uint16_t>(t));
  if (frame.type == kTypeEuTime) {
    PutU32<kOrder>(out, frame.time);
    PutU32<kOrder>(out, static_cast<std::uint32_t>(frame.time_unit));
  }
  return out;
}

Result<Frame> DecodeFrame(std::span<const std::uint8_t> packet) {
  if (packet.size() < 2) return MakeError(ErrorCode::kParse, "DSA3217: packet shorter than 2 B");
  Frame frame;
  frame.type = static_cast<std::int16_t>(GetU16<kOrder>(packet, 0));
  if (frame.type != kTypeEu && frame.type != kTypeEuTime && frame.type != kTypeEuFloatTemp) {
    return MakeError(ErrorCode::kUnsupported,
                     "DSA3217: packet type " + std::to_string(frame.type) + " is not an EU frame");
  }
  if (packet.size() != PacketSize(frame.type)) {
    return MakeError(ErrorCode::kParse, "DSA3217: packet type " + std::to_string(frame.type) +
                                            " of " + std::to_string(packet.size()) +
                                            " bytes, expected " +
                                            std::to_string(PacketSize(frame.type)));
  }
  frame.frame_number = GetU32<kOrder>(packet, 4);
  for (int c = 0; c < kChannels; ++c) {
    frame.pressure[static_cast<std::size_t>(c)] =
        GetF32<kOrder>(packet, 8 + 4 * static_cast<std::size_t>(c));
  }
  if (frame.type == kTypeEuFloatTemp) {
    for (int c = 0; c < kChannels; ++c) {
      frame.temperature[static_cast<std::size_t>(c)] =
          GetF32<kOrder>(packet, 72 + 4 * static_cast<std::size_t>(c));
    }
    return frame;
  }
  for (int c = 0; c < kChannels; ++c) {
    frame.temperature_raw[static_cast<std::size_t>(c)] =
        static_cast<std::int16_t>(GetU16<kOrder>(packet, 72 + 2 * static_cast<std::size_t>(c)));
  }
  if (frame.type == kTypeEuTime) {
    frame.time = GetU32<kOrder>(packet, 104);
    frame.time_unit = static_cast<std::int32_t>(GetU32<kOrder>(packet, 108));
    if (frame.time_unit != kTimeUnitUs && frame.time_unit != kTimeUnitMs) {
      return MakeError(ErrorCode::kParse,
                       "DSA3217: time unit " + std::to_string(frame.time_unit) + " not 1 or 2");
    }
  }
  return frame;
}

std::vector<std::uint8_t> EncodeStatusPacket(std::string_view text) {
  std::vector<std::uint8_t> out;
  out.reserve(kStatusPacketSize);
  PutU16<kOrder>(out, static_cast<std::uint16_t>(kTypeStatus));
  out.resize(kStatusPacketSize, 0);
  for (std::size_t i = 0; i < kStatusTextSize && i < text.size(); ++i) {
    out[kStatusTextOffset + i] = static_cast<std::uint8_t>(text[i]);
  }
  return out;
}

Result<std::string> DecodeStatusPacket(std::span<const std::uint8_t> packet) {
  if (packet.size() != kStatusPacketSize) {
    return MakeError(ErrorCode::kParse, "DSA3217: status packet of " +
                                            std::to_string(packet.size()) + " bytes, expected 180");
  }
  std::string text;
  for (std::size_t i = 0; i < kStatusTextSize; ++i) {
    const auto c = packet[kStatusTextOffset + i];
    if (c == 0) break;
    text.push_back(static_cast<char>(c));
  }
  return std::string(Trim(text));
}

}  // namespace probecal::traverse::dsa3217
