// libFuzzer target: the DataFlash reader, the autopilot extraction and the log summary/export on
// arbitrary bytes. Any crash, sanitizer report or exception is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/logs/log_export.hpp"
#include "probecal/core/logs/log_summary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto log = probecal::dataflash::ReadDataFlash(bytes);
  if (!log) return 0;
  (void)probecal::dataflash::ExtractAutopilot(*log);
  const probecal::logs::LogSummary summary = probecal::logs::SummariseLog(*log);
  // The text and JSON forms cost ~100x the parse: only for small inputs (coverage is the same),
  // so the campaign reaches its ten million executions.
  if (size < 1024) {
    (void)probecal::logs::FormatLogSummary(summary);
    (void)probecal::logs::SummaryToJson(summary).dump();
  }
  if (!log->messages.empty() && size < 8192) {
    const std::string names[] = {log->messages.front().name, log->messages.back().name};
    (void)probecal::logs::ExportMergedCsv(*log, names);
  }
  return 0;
}
