// One merged CSV of chosen message types of a FlightLog (any format), for spreadsheets and
// plotting: column time_s, then one column per field named "MSG.Field [unit]" (or
// "MSG[inst].Field [unit]" for instanced messages; no brackets when the unit is unknown).
// Rows at the sorted union of the messages' time stamps; a cell is empty where its message has no
// row at that time (a message with two rows at one time gives two CSV rows). Rows whose time is
// not finite are left out. Numbers in shortest round-trip form; text cells quoted when needed.
#pragma once

#include <span>
#include <string>

#include "probecal/core/error.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::logs {

// `message_names`: "GPS" (every instance of GPS) or "GPS[1]" (that instance). An unknown name is
// an error listing the available ones.
Result<std::string> ExportMergedCsv(const FlightLog& log,
                                    std::span<const std::string> message_names);

}  // namespace probecal::logs
