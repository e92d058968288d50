// An autopilot log of either format, recognised by its first bytes: PX4 ULog ("ULog" magic) or
// ArduPilot DataFlash (records starting 0xA3 0x95). Used by `probecal log info|export`.
#pragma once

#include <filesystem>
#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::flight {

enum class LogFormat { kDataFlash, kULog };

// kULog when the bytes start with the ULog magic, else kDataFlash (whose reader explains what
// it could not find).
LogFormat DetectLogFormat(std::string_view bytes);

Result<logs::FlightLog> ReadAnyFlightLog(std::string_view bytes);
Result<logs::FlightLog> ReadFlightLogFile(const std::filesystem::path& path);

}  // namespace probecal::flight
