// ArduPilot DataFlash (.bin) reader: bytes in, a format-neutral logs::FlightLog out (REFERENCE 1).
// Pure: no file access (the caller reads the file and adds its name with Error::At).
//
// Decisions (what the values mean):
//   - Message layouts come only from the log's own FMT records (parsed by position: the 3.x logs
//     label FMT's own columns differently). Type ids are per file; messages are keyed by name.
//   - Values come out in SI-style units: the implied scale of the legacy characters (c C e E x0.01,
//     L x1e-7) is applied once (their FMTU multiplier only restates it); for plain-typed fields
//     (b B h H i I q Q f d g) the FMTU multiplier is applied, so TimeUS (Q, unit s, mult F) comes
//     out in seconds and GPS GMS (I, unit s, mult C) in seconds. Units are the log's UNIT labels.
//     Without FMTU (3.x logs) only the format character's scale applies and units stay empty
//     (except TimeUS "us" / TimeMS "ms"): plain fields are raw. A MULT value within float precision
//     of a standard id's value (ArduPilot logs 1e-6 as 9.99999997e-07) is taken as exact.
//   - Instances: a field with FMTU unit '#' (or, for a type without FMTU, a column named "I" or
//     "Instance") splits the message into one LogMessage per instance value (0..255 as in
//     ArduPilot; other values still get their own LogMessage). GPS2/IMU2 are separate names.
//   - Time: LogMessage::time_s from TimeUS (us) or TimeMS (ms) since boot; the 3.x GPS layout
//     (TimeMS = GPS time of week, T = boot ms) takes its time from T. Rows without a time field
//     (FMT itself) have time NaN.
//   - PARM -> parameters (last value wins), MSG -> text_messages, VER columns -> info["VER.<col>"]
//     and info["firmware"] (VER FWS, else the first MSG starting "Ardu").
//   - Text fields stop at the first NUL; bytes outside printable ASCII become '?'.
//   - Messages appear sorted by (name, instance); types defined but never logged are left out.
//
// Recovery (REFERENCE 1.1, as pymavlink): where the two head bytes 0xA3 0x95 are missing or the
// type id has no FMT yet, the reader advances one byte and tries again. Diagnostics count the
// skipped bytes, each loss of framing (resync_events), each head with an undefined type id
// (unknown_records) and an incomplete last record (truncated_tail). An FMT record whose format
// has an unknown character or whose length disagrees with its format is treated as corrupt bytes.
// Allocation is bounded by the input size: rows are counted in a first pass over the framing.
#pragma once

#include <cstddef>
#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::dataflash {

struct DataFlashReadOptions {
  // A log must hold a valid FMT record (other than the FMT bootstrap) starting within this many
  // bytes; otherwise the input is rejected as "not a DataFlash log".
  std::size_t header_search_bytes = 65536;
  bool split_instances = true;  // false: one LogMessage per name, the instance column kept

  [[nodiscard]] Status Validate() const;
};

Result<logs::FlightLog> ReadDataFlash(std::string_view bytes, const DataFlashReadOptions& = {});

}  // namespace probecal::dataflash
