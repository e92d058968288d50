// InterMet iMet-XQ / iMet-XQ2 sonde logs (REFERENCE 3): the PTU + GPS reference of a flight.
// No vendor specification exists; the reader accepts the four shapes seen in public code and
// files, recognised by their content (not by the file name):
//   serial   raw serial lines "XQ,+PPPPPP,+TTTT,+HHHH,+tttt,YYYY/MM/DD,hh:mm:ss,+lon,+lat,±alt,SS"
//            (the XQ token is located, so ADC values before it are allowed), integer scalings;
//   A        CSV with header names ("XQ-iMet-XQ Pressure", ...) and raw integer values;
//   B        PC-logger CSV export (46 header names, trailing comma, values already scaled; the
//            host `Time` column is ignored, time comes from "XQ-iMet-XQ Date"/"Time");
//   C        positional CSV (columns 5 P, 6 T, 7 RH, 9 date, 10 time, 11 lon, 12 lat, 13 alt).
// Rows without a GPS fix (latitude = longitude = 0 and no satellites: the sonde then reports
// its default date 2015/10/18) carry no usable time and are dropped and counted.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::instruments {

enum class ImetFormat { kSerialLog, kCsvRawIntegers, kCsvPcLogger, kCsvPositional };

struct ImetReadResult {
  flight::PtuSeries series;  // Pa, K, %RH, deg, m; satellites -1 where the file has no count
  ImetFormat format = ImetFormat::kSerialLog;
  std::size_t no_fix_rows = 0;       // dropped: no GPS fix
  std::size_t skipped_lines = 0;     // serial log: lines without an XQ token; blank lines
  bool truncated_last_line = false;  // serial log: an unterminated, malformed last line dropped
};

// Errors name the line (Error::line) and the column (number and name) in the message.
Result<ImetReadResult> ReadImetXqDetailed(std::string_view bytes);
Result<flight::PtuSeries> ReadImetXq(std::string_view bytes);

// One raw serial line per sample (CR LF), with the serial scalings: time to 1 s, pressure to
// 1 Pa, temperatures to 0.01 K, humidity to 0.1 %, lat/lon to 1e-7 deg, altitude to 1 mm. The
// humidity-sensor temperature is written as the air temperature when the series has none;
// satellites outside 0..99 are written as 0 (and 99).
std::string WriteImetXqLog(const flight::PtuSeries& series);

}  // namespace probecal::instruments
