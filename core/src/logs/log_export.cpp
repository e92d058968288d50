#include "probecal/core/logs/log_export.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <set>

namespace probecal::logs {
namespace {

struct Selected {
  const LogMessage* message;
  std::vector<std::size_t> order;  // rows with a finite time, sorted by time (stable)
  std::size_t cursor = 0;
};

void AppendNumber(std::string& out, double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void AppendText(std::string& out, const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) {
    out += text;
    return;
  }
  out += '"';
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::string Available(const FlightLog& log) {
  std::set<std::string> names;
  for (const LogMessage& message : log.messages) names.insert(message.name);
  std::string list;
  for (const std::string& name : names) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list.empty() ? "(none)" : list;
}

// "GPS" -> every instance; "GPS[1]" -> instance 1. False when nothing matches.
bool Select(const FlightLog& log, const std::string& request, std::vector<Selected>& out) {
  std::string name = request;
  int instance = -2;  // -2: every instance
  if (const auto open = request.find('['); open != std::string::npos && request.back() == ']') {
    name = request.substr(0, open);
    const std::string digits = request.substr(open + 1, request.size() - open - 2);
    int value = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc{} || ptr != digits.data() + digits.size() || digits.empty()) return false;
    instance = value;
  }
  bool found = false;
  for (const LogMessage& message : log.messages) {
    if (message.name != name || (instance != -2 && message.instance != instance)) continue;
    found = true;
    if (std::any_of(out.begin(), out.end(),
                    [&](const Selected& s) { return s.message == &message; })) {
      continue;
    }
    Selected selected{&message, {}, 0};
    for (std::size_t row = 0; row < message.rows(); ++row) {
      if (std::isfinite(message.time_s[row])) selected.order.push_back(row);
    }
    std::sort(selected.order.begin(), selected.order.end(), [&](std::size_t a, std::size_t b) {
      const double ta = message.time_s[a], tb = message.time_s[b];
      return ta != tb ? ta < tb : a < b;  // equal times keep the log's order
    });
    out.push_back(std::move(selected));
  }
  return found;
}

}  // namespace

Result<std::string> ExportMergedCsv(const FlightLog& log,
                                    std::span<const std::string> message_names) {
  if (message_names.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "merged CSV: no message names given (available: " + Available(log) + ")");
  }
  std::vector<Selected> selected;
  for (const std::string& name : message_names) {
    if (!Select(log, name, selected)) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          "merged CSV: no message '" + name + "' in the log (available: " + Available(log) + ")");
    }
  }
  std::string out = "time_s";
  for (const Selected& s : selected) {
    const LogMessage& message = *s.message;
    const std::string prefix = message.instance >= 0
                                   ? message.name + "[" + std::to_string(message.instance) + "]."
                                   : message.name + ".";
    for (const LogColumn& column : message.columns) {
      std::string header = prefix + column.name;
      if (!column.unit.empty()) header += " [" + column.unit + "]";
      out += ',';
      AppendText(out, header);
    }
  }
  out += '\n';
  while (true) {
    double t = std::numeric_limits<double>::infinity();
    for (const Selected& s : selected) {
      if (s.cursor < s.order.size()) t = std::min(t, s.message->time_s[s.order[s.cursor]]);
    }
    if (!std::isfinite(t)) break;
    AppendNumber(out, t);
    for (Selected& s : selected) {
      const LogMessage& message = *s.message;
      const bool here = s.cursor < s.order.size() && message.time_s[s.order[s.cursor]] == t;
      const std::size_t row = here ? s.order[s.cursor] : 0;
      for (const LogColumn& column : message.columns) {
        out += ',';
        if (!here) continue;
        if (column.is_text) {
          if (row < column.text.size()) AppendText(out, column.text[row]);
        } else if (row < column.values.size()) {
          AppendNumber(out, column.values[row]);
        }
      }
      if (here) ++s.cursor;
    }
    out += '\n';
  }
  return out;
}

}  // namespace probecal::logs
