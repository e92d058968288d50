// Helpers of the DataFlash tests: the real fixture logs and hand-built records (bytes written
// here directly, independently of DataFlashWriter).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "probecal/core/logs/flight_log.hpp"

namespace probecal::dataflash::testing {

// Bytes of tests/data/flight/ardupilot/<name>; fails the test when missing.
std::string LoadFixture(const std::string& name);

// An FMT record defining `type` (record length from `format`, computed by the caller).
std::string FmtRecord(std::uint8_t type, std::uint8_t length, std::string_view name,
                      std::string_view format, std::string_view columns);

// Row index of `time_s` in `message` (exact match), or -1.
long FindRow(const logs::LogMessage& message, double time_s);

}  // namespace probecal::dataflash::testing
