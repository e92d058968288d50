// What is in a decoded autopilot log, format-neutral (DataFlash or ULog): per message type and
// instance the row count, median rate, time span and columns with units, plus the decoder's
// diagnostics. Text for `probecal log info`, JSON for tools.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "probecal/core/error.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::logs {

struct ColumnSummary {
  std::string name;
  std::string unit;
  bool is_text = false;
};

struct MessageSummary {
  std::string name;
  int instance = -1;
  std::size_t rows = 0;
  double median_rate_hz = 0.0;  // 1 / median of the positive time steps; NaN with < 2 times
  double first_time_s = 0.0;    // NaN when the message has no time stamps
  double last_time_s = 0.0;
  std::vector<ColumnSummary> columns;
};

struct LogSummary {
  std::string format;
  std::vector<MessageSummary> messages;  // in the log's order
  std::size_t parameters = 0;
  std::size_t text_messages = 0;
  std::map<std::string, std::string> info;
  LogDiagnostics diagnostics;
};

LogSummary SummariseLog(const FlightLog& log);

// An aligned text table: one line per message (name[instance], rows, rate, first, last, columns
// with units), then the diagnostics.
std::string FormatLogSummary(const LogSummary& summary);

// {"format", "parameters", "text_messages", "info", "diagnostics": {...}, "messages": [{"name",
// "instance" (null when not instanced), "rows", "median_rate_hz", "first_time_s", "last_time_s"
// (null when not finite), "columns": [{"name", "unit", "text"}]}]}
nlohmann::json SummaryToJson(const LogSummary& summary);

// One line per kind of damage the decoder recovered from (truncated tail, skipped bytes,
// records without a definition): what `log info` and `log export` print (issue 17).
std::vector<std::string> DamageWarnings(const LogDiagnostics& diagnostics);

// A log with no data messages (a header-only ULog) or with more than half its bytes skipped is
// not usable: an error, not a summary of nothing.
Status CheckLogUsable(const FlightLog& log);

}  // namespace probecal::logs
