// Format detection for autopilot logs (log_file.hpp).
#include "probecal/core/flight/log_file.hpp"

#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/ulog/ulog_reader.hpp"

namespace probecal::flight {

LogFormat DetectLogFormat(std::string_view bytes) {
  return bytes.starts_with("ULog") ? LogFormat::kULog : LogFormat::kDataFlash;
}

Result<logs::FlightLog> ReadAnyFlightLog(std::string_view bytes) {
  return DetectLogFormat(bytes) == LogFormat::kULog ? ulog::ReadULog(bytes)
                                                    : dataflash::ReadDataFlash(bytes);
}

Result<logs::FlightLog> ReadFlightLogFile(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path);
  if (!bytes) return std::unexpected(bytes.error());
  auto log = ReadAnyFlightLog(*bytes);
  if (!log) return std::unexpected(log.error().At(path.string()));
  return log;
}

}  // namespace probecal::flight
