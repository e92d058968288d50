#include "probecal/core/logs/log_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace probecal::logs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double MedianRateHz(const std::vector<double>& times) {
  std::vector<double> steps;
  steps.reserve(times.size());
  double previous = kNaN;
  for (const double t : times) {
    if (!std::isfinite(t)) continue;
    if (std::isfinite(previous) && t > previous) steps.push_back(t - previous);
    previous = t;
  }
  if (steps.empty()) return kNaN;
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  double median = *middle;
  if (steps.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(steps.begin(), middle));
  }
  return 1.0 / median;
}

std::string Label(const MessageSummary& message) {
  return message.instance >= 0 ? message.name + "[" + std::to_string(message.instance) + "]"
                               : message.name;
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

LogSummary SummariseLog(const FlightLog& log) {
  LogSummary summary;
  summary.format = log.format;
  summary.parameters = log.parameters.size();
  summary.text_messages = log.text_messages.size();
  summary.info = log.info;
  summary.diagnostics = log.diagnostics;
  summary.messages.reserve(log.messages.size());
  for (const LogMessage& message : log.messages) {
    MessageSummary entry;
    entry.name = message.name;
    entry.instance = message.instance;
    entry.rows = message.rows();
    entry.median_rate_hz = MedianRateHz(message.time_s);
    entry.first_time_s = kNaN;
    entry.last_time_s = kNaN;
    for (const double t : message.time_s) {
      if (!std::isfinite(t)) continue;
      if (!std::isfinite(entry.first_time_s)) entry.first_time_s = t;
      entry.last_time_s = t;
    }
    // A rate only where the message spans time: records written in a burst (header messages,
    // 89 AHR2 rows within microseconds) have no rate, and a median far above the mean rate is a
    // burst, not the logging rate (issue 17: "111111 Hz").
    const double span = entry.last_time_s - entry.first_time_s;
    const double mean_rate =
        entry.rows >= 2 && span >= 0.1 ? static_cast<double>(entry.rows - 1) / span : kNaN;
    if (!std::isfinite(mean_rate)) {
      entry.median_rate_hz = kNaN;
    } else if (entry.median_rate_hz > 10.0 * mean_rate) {
      entry.median_rate_hz = mean_rate;
    }
    for (const LogColumn& column : message.columns) {
      entry.columns.push_back({column.name, column.unit, column.is_text});
    }
    summary.messages.push_back(std::move(entry));
  }
  return summary;
}

std::string FormatLogSummary(const LogSummary& summary) {
  std::size_t name_width = 7;
  for (const MessageSummary& message : summary.messages) {
    name_width = std::max(name_width, Label(message).size());
  }
  std::string out = "format: " + summary.format + ", " + std::to_string(summary.messages.size()) +
                    " message types, " + std::to_string(summary.parameters) + " parameters, " +
                    std::to_string(summary.text_messages) + " text messages\n";
  for (const auto& [key, value] : summary.info) out += "  " + key + ": " + value + "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-*s %9s %9s %10s %10s  %s\n", static_cast<int>(name_width),
                "message", "rows", "rate_Hz", "first_s", "last_s", "columns");
  out += line;
  for (const MessageSummary& message : summary.messages) {
    std::string columns;
    for (const ColumnSummary& column : message.columns) {
      if (!columns.empty()) columns += ", ";
      columns += column.name;
      if (!column.unit.empty()) columns += " [" + column.unit + "]";
      if (column.is_text) columns += " (text)";
    }
    std::snprintf(line, sizeof line, "%-*s %9zu %9s %10s %10s  ", static_cast<int>(name_width),
                  Label(message).c_str(), message.rows, Fixed(message.median_rate_hz, 2).c_str(),
                  Fixed(message.first_time_s, 3).c_str(), Fixed(message.last_time_s, 3).c_str());
    out += line;
    out += columns;
    out += '\n';
  }
  const LogDiagnostics& d = summary.diagnostics;
  out += "diagnostics: " + std::to_string(d.bytes) + " bytes, " + std::to_string(d.skipped_bytes) +
         " skipped in " + std::to_string(d.resync_events) + " resyncs, " +
         std::to_string(d.unknown_records) + " unknown records, truncated tail " +
         std::to_string(d.truncated_tail) + " bytes, " + std::to_string(d.dropouts) +
         " dropouts (" + Fixed(d.dropout_ms, 1) + " ms)\n";
  return out;
}

nlohmann::json SummaryToJson(const LogSummary& summary) {
  nlohmann::json messages = nlohmann::json::array();
  for (const MessageSummary& message : summary.messages) {
    nlohmann::json columns = nlohmann::json::array();
    for (const ColumnSummary& column : message.columns) {
      columns.push_back({{"name", column.name}, {"unit", column.unit}, {"text", column.is_text}});
    }
    messages.push_back({{"name", message.name},
                        {"instance", message.instance >= 0 ? nlohmann::json(message.instance)
                                                           : nlohmann::json(nullptr)},
                        {"rows", message.rows},
                        {"median_rate_hz", NumberOrNull(message.median_rate_hz)},
                        {"first_time_s", NumberOrNull(message.first_time_s)},
                        {"last_time_s", NumberOrNull(message.last_time_s)},
                        {"columns", std::move(columns)}});
  }
  const LogDiagnostics& d = summary.diagnostics;
  return {{"format", summary.format},
          {"parameters", summary.parameters},
          {"text_messages", summary.text_messages},
          {"info", summary.info},
          {"diagnostics",
           {{"bytes", d.bytes},
            {"skipped_bytes", d.skipped_bytes},
            {"resync_events", d.resync_events},
            {"truncated_tail", d.truncated_tail},
            {"dropouts", d.dropouts},
            {"dropout_ms", d.dropout_ms},
            {"unknown_records", d.unknown_records}}},
          {"messages", std::move(messages)}};
}

std::vector<std::string> DamageWarnings(const LogDiagnostics& d) {
  std::vector<std::string> out;
  if (d.truncated_tail > 0) {
    out.push_back("truncated: the last " + std::to_string(d.truncated_tail) +
                  " bytes are an incomplete record");
  }
  if (d.skipped_bytes > 0) {
    out.push_back(std::to_string(d.skipped_bytes) + " bytes (" +
                  Fixed(100.0 * static_cast<double>(d.skipped_bytes) /
                            static_cast<double>(std::max<std::size_t>(d.bytes, 1)),
                        1) +
                  " %) skipped in " + std::to_string(d.resync_events) + " resyncs (damaged)");
  }
  if (d.unknown_records > 0) {
    out.push_back(std::to_string(d.unknown_records) + " records of types without a definition");
  }
  return out;
}

Status CheckLogUsable(const FlightLog& log) {
  std::size_t rows = 0;
  for (const LogMessage& m : log.messages) rows += m.rows();
  const LogDiagnostics& d = log.diagnostics;
  if (rows == 0) {
    return MakeError(ErrorCode::kParse, "no data messages in the " + log.format +
                                            " log (only a header, or not a log)");
  }
  if (2 * d.skipped_bytes > d.bytes) {
    return MakeError(ErrorCode::kParse,
                     Fixed(100.0 * static_cast<double>(d.skipped_bytes) /
                               static_cast<double>(std::max<std::size_t>(d.bytes, 1)),
                           0) +
                         " % of the bytes are not valid " + log.format +
                         " records: too damaged to read");
  }
  return {};
}

}  // namespace probecal::logs
