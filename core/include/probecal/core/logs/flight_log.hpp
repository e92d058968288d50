// A decoded autopilot log (ArduPilot DataFlash or PX4 ULog) in one format-neutral shape: message
// types with typed, scaled columns, so `probecal log info` and `probecal log export` and the
// flight pipeline treat both formats alike.
//
// Columns are stored column-wise. Numeric fields are doubles in the unit named by `unit` (the
// scale of the format character, and of FMTU multipliers where the decoder applies them, is
// already applied); text fields (DataFlash n/N/Z, ULog char arrays) keep their text in `text`.
// Arrays (DataFlash `a`, ULog `float[4] q`) become one column per element: "q[0]", "q[1]", ...
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace probecal::logs {

struct LogColumn {
  std::string name;
  std::string unit;  // "" when the log does not say
  bool is_text = false;
  std::vector<double> values;     // numeric columns (NaN where a value is not representable)
  std::vector<std::string> text;  // text columns
};

struct LogMessage {
  std::string name;   // "ATT", "GPS", "vehicle_attitude"
  int instance = -1;  // ULog multi_id or DataFlash instance column value; -1 when not instanced
  std::vector<double> time_s;      // seconds since boot of every row (TimeUS, TimeMS, timestamp)
  std::vector<LogColumn> columns;  // every field, including the time field itself
  [[nodiscard]] std::size_t rows() const { return time_s.size(); }
  [[nodiscard]] const LogColumn* Find(const std::string& column_name) const;
};

struct LogDiagnostics {
  std::size_t bytes = 0;            // size of the input
  std::size_t skipped_bytes = 0;    // bytes skipped while resynchronising / in corrupt records
  std::size_t resync_events = 0;    // how many times decoding lost and found the framing
  std::size_t truncated_tail = 0;   // bytes of an incomplete last record
  std::size_t dropouts = 0;         // ULog 'O' messages
  double dropout_ms = 0.0;          // total duration the logger reported as lost
  std::size_t unknown_records = 0;  // records of a type without a definition
};

struct FlightLog {
  std::string format;  // "dataflash" or "ulog"
  std::vector<LogMessage>
      messages;  // DataFlash: one per (name, instance); ULog: per (topic, multi_id)
  std::map<std::string, double> parameters;
  std::vector<std::string> text_messages;   // DataFlash MSG, ULog logging 'L'/'C'
  std::map<std::string, std::string> info;  // ULog 'I' info, DataFlash VER/firmware strings
  LogDiagnostics diagnostics;

  // The message with `name` (and `instance` when >= 0; else the lowest instance), or nullptr.
  [[nodiscard]] const LogMessage* Find(const std::string& name, int instance = -1) const;
};

}  // namespace probecal::logs
