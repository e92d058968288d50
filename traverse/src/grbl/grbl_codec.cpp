// Parsing of the lines Grbl 1.1 sends: responses, push messages and status reports.
#include <charconv>
#include <cmath>
#include <cstdio>

#include "probecal/traverse/grbl_codec.hpp"

namespace probecal::traverse::grbl {
namespace {

std::unexpected<Error> Bad(std::string_view line, const std::string& why) {
  return MakeError(ErrorCode::kParse, "malformed Grbl line '" + Printable(line) + "': " + why);
}

std::optional<double> ToDouble(std::string_view text) {
  if (text.empty() || text.front() == '+') return std::nullopt;
  double value = 0.0;
  const auto [ptr, ec] =
      std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::fixed);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<long> ToLong(std::string_view text) {
  if (text.empty() || text.front() == '+') return std::nullopt;
  long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

std::vector<std::string_view> Split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

std::optional<std::vector<double>> ToNumbers(std::string_view text, std::size_t min_count,
                                             std::size_t max_count) {
  std::vector<double> values;
  for (std::string_view part : Split(text, ',')) {
    const auto value = ToDouble(part);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  if (values.size() < min_count || values.size() > max_count) return std::nullopt;
  return values;
}

bool OnlyLetters(std::string_view text, std::string_view allowed) {
  if (text.empty()) return false;
  for (char c : text) {
    if (allowed.find(c) == std::string_view::npos) return false;
  }
  return true;
}

Result<std::pair<MachineState, int>> ParseState(std::string_view line, std::string_view field) {
  static constexpr std::array<std::pair<std::string_view, MachineState>, 9> kStates = {{
      {"Idle", MachineState::kIdle},
      {"Run", MachineState::kRun},
      {"Hold", MachineState::kHold},
      {"Jog", MachineState::kJog},
      {"Alarm", MachineState::kAlarm},
      {"Door", MachineState::kDoor},
      {"Check", MachineState::kCheck},
      {"Home", MachineState::kHome},
      {"Sleep", MachineState::kSleep},
  }};
  const std::size_t colon = field.find(':');
  const std::string_view name = field.substr(0, colon);
  for (const auto& [text, state] : kStates) {
    if (name != text) continue;
    if (colon == std::string_view::npos) return std::pair{state, -1};
    const auto sub = ToLong(field.substr(colon + 1));
    const int max_sub = state == MachineState::kHold ? 1 : state == MachineState::kDoor ? 3 : -1;
    if (!sub || *sub < 0 || *sub > max_sub) {
      return Bad(line, "invalid sub-state '" + std::string(field) + "'");
    }
    return std::pair{state, static_cast<int>(*sub)};
  }
  return Bad(line, "unknown machine state '" + std::string(field) + "'");
}

// One "type:values" field after the position; fills `report`.
Status ParseField(std::string_view line, std::string_view field, StatusReport& report) {
  const std::size_t colon = field.find(':');
  if (field.empty() || colon == std::string_view::npos || colon == 0) {
    return Bad(line, "field '" + std::string(field) + "' is not type:value");
  }
  const std::string_view type = field.substr(0, colon);
  const std::string_view value = field.substr(colon + 1);
  const auto bad = [&] { return Bad(line, "invalid " + std::string(type) + " field"); };
  if (type == "WCO") {
    auto numbers = ToNumbers(value, report.position.size(), report.position.size());
    if (!numbers) return bad();
    report.work_offset = std::move(*numbers);
  } else if (type == "Bf" || type == "Buf") {
    auto numbers = ToNumbers(value, 2, 2);
    if (!numbers) return bad();
    report.buffer = std::pair{static_cast<int>((*numbers)[0]), static_cast<int>((*numbers)[1])};
  } else if (type == "Ln") {
    const auto number = ToLong(value);
    if (!number || *number < 0) return bad();
    report.line_number = *number;
  } else if (type == "FS" || type == "F") {
    const std::size_t count = type == "FS" ? 2 : 1;
    auto numbers = ToNumbers(value, count, count);
    if (!numbers) return bad();
    report.feed = (*numbers)[0];
    if (count == 2) report.spindle = (*numbers)[1];
  } else if (type == "Pn") {
    if (!OnlyLetters(value, "XYZABCPDHRS")) return bad();
    report.pins = std::string(value);
  } else if (type == "Ov") {
    auto numbers = ToNumbers(value, 3, 3);
    if (!numbers) return bad();
    report.overrides =
        std::array<int, 3>{static_cast<int>((*numbers)[0]), static_cast<int>((*numbers)[1]),
                           static_cast<int>((*numbers)[2])};
  } else if (type == "A") {
    if (!OnlyLetters(value, "SCFM")) return bad();
    report.accessories = std::string(value);
  } else {
    report.other.emplace_back(std::string(type), std::string(value));
  }
  return {};
}

}  // namespace

std::string Printable(std::string_view bytes) {
  std::string out;
  const std::size_t n = std::min<std::size_t>(bytes.size(), 60);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    }
  }
  if (bytes.size() > n) out += "...";
  return out;
}

bool StatusReport::Moving() const {
  switch (state) {
    case MachineState::kRun:
    case MachineState::kJog:
    case MachineState::kHome:
      return true;
    case MachineState::kHold:
      return substate == 1;
    case MachineState::kDoor:
      return substate == 2 || substate == 3;
    default:
      return false;
  }
}

Result<StatusReport> ParseStatusReport(std::string_view line) {
  if (line.size() < 2 || line.front() != '<' || line.back() != '>') {
    return Bad(line, "a status report is enclosed in < >");
  }
  const std::vector<std::string_view> fields = Split(line.substr(1, line.size() - 2), '|');
  if (fields.size() < 2) return Bad(line, "a status report needs a state and a position");
  StatusReport report;
  auto state = ParseState(line, fields[0]);
  if (!state) return std::unexpected(state.error());
  report.state = state->first;
  report.substate = state->second;

  const std::string_view position = fields[1];
  if (position.starts_with("MPos:")) {
    report.machine_position = true;
  } else if (position.starts_with("WPos:")) {
    report.machine_position = false;
  } else {
    return Bad(line, "second field must be MPos: or WPos:");
  }
  auto values = ToNumbers(position.substr(5), 3, 6);
  if (!values) return Bad(line, "position needs 3 to 6 numbers");
  report.position = std::move(*values);

  std::vector<std::string_view> seen;
  for (std::size_t i = 2; i < fields.size(); ++i) {
    const std::string_view type = fields[i].substr(0, fields[i].find(':'));
    for (std::string_view s : seen) {
      if (s == type) return Bad(line, "field " + std::string(type) + " repeated");
    }
    seen.push_back(type);
    if (auto ok = ParseField(line, fields[i], report); !ok) return std::unexpected(ok.error());
  }
  return report;
}

Result<std::vector<double>> MachinePosition(const StatusReport& report,
                                            const std::optional<std::vector<double>>& last_wco) {
  if (report.machine_position) return report.position;
  const auto& wco = report.work_offset ? report.work_offset : last_wco;
  if (!wco || wco->size() != report.position.size()) {
    return MakeError(ErrorCode::kParse,
                     "status report gives WPos but no work offset (WCO) is known yet");
  }
  std::vector<double> mpos = report.position;
  for (std::size_t i = 0; i < mpos.size(); ++i) mpos[i] += (*wco)[i];  // WPos = MPos - WCO
  return mpos;
}

Result<Message> ParseLine(std::string_view line) {
  if (line == "ok") return OkReply{};
  if (line.empty()) return Bad(line, "empty line");
  const auto code_after = [&](std::string_view prefix) -> std::optional<int> {
    const auto number = ToLong(line.substr(prefix.size()));
    if (!number || *number < 0 || *number > 255) return std::nullopt;
    return static_cast<int>(*number);
  };
  if (line.starts_with("error:")) {
    const auto code = code_after("error:");
    if (!code) return Bad(line, "error code must be a number 0..255");
    return ErrorReply{*code};
  }
  if (line.starts_with("ALARM:")) {
    const auto code = code_after("ALARM:");
    if (!code) return Bad(line, "alarm code must be a number 0..255");
    return AlarmMessage{*code};
  }
  if (line.front() == '<') {
    auto report = ParseStatusReport(line);
    if (!report) return std::unexpected(report.error());
    return std::move(*report);
  }
  if (line.starts_with("Grbl ")) {
    constexpr std::string_view kTail = " ['$' for help]";
    if (!line.ends_with(kTail) || line.size() <= 5 + kTail.size()) {
      return Bad(line, "welcome message must read \"Grbl X.Xx ['$' for help]\"");
    }
    const std::string_view version = line.substr(5, line.size() - 5 - kTail.size());
    if (version.find(' ') != std::string_view::npos) return Bad(line, "version has spaces");
    return WelcomeMessage{std::string(version)};
  }
  if (line.front() == '[') {
    const std::size_t colon = line.find(':');
    if (line.back() != ']' || colon == std::string_view::npos || colon == 1) {
      return Bad(line, "feedback message must read [TYPE:text]");
    }
    return FeedbackMessage{std::string(line.substr(1, colon - 1)),
                           std::string(line.substr(colon + 1, line.size() - colon - 2))};
  }
  if (line.front() == '$') {
    const std::size_t equals = line.find('=');
    if (equals == std::string_view::npos) return Bad(line, "setting must read $N=value");
    if (line.size() > 2 && line[1] == 'N') {
      const auto index = ToLong(line.substr(2, equals - 2));
      if (!index || *index < 0) return Bad(line, "startup line must read $Nx=line");
      return StartupLineSetting{static_cast<int>(*index), std::string(line.substr(equals + 1))};
    }
    const auto number = ToLong(line.substr(1, equals - 1));
    const auto value = ToDouble(line.substr(equals + 1));
    if (!number || *number < 0 || *number > 255 || !value) {
      return Bad(line, "setting must read $N=value with N 0..255 and a number");
    }
    return SettingLine{static_cast<int>(*number), *value};
  }
  if (line.front() == '>') {
    const std::size_t mark = line.rfind(":ok");
    if (mark != std::string_view::npos && mark + 3 == line.size()) {
      return StartupLineResult{std::string(line.substr(1, mark - 1)), 0};
    }
    const std::size_t err = line.rfind(":error:");
    const auto code = err == std::string_view::npos ? std::nullopt : ToLong(line.substr(err + 7));
    if (!code || *code <= 0) return Bad(line, "startup line result must end in :ok or :error:N");
    return StartupLineResult{std::string(line.substr(1, err - 1)), static_cast<int>(*code)};
  }
  return Bad(line, "not a Grbl 1.1 response or push message");
}

}  // namespace probecal::traverse::grbl
