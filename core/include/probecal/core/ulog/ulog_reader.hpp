// PX4 ULog (.ulg) reader: bytes in, the format-neutral logs::FlightLog out (format "ulog").
//
// What goes where:
//   - one LogMessage per (topic, multi_id) that has data, instance = multi_id, time_s from the
//     top-level `timestamp` field (microseconds since boot); one column per field: arrays become
//     "name[i]", nested types "parent.child" (and "parent[i].child"), `_padding*` fields are
//     skipped, char arrays are text columns (cut at the first NUL);
//   - units: ULog has none; with `infer_units` they come from PX4 field-name suffixes
//     (InferULogUnit below), else empty;
//   - 'P' parameters -> parameters (the latest value in file order; later changes are also noted
//     in text_messages), 'Q' defaults -> info "param_default.system.NAME" /
//     "param_default.airframe.NAME";
//   - 'I' info -> info[name]; 'M' multi-info -> info[name], the parts joined with '\n';
//     info "ulog_version" and "ulog_start_time_us" come from the file header, and with flag bits
//     "ulog_compat_flags", "ulog_incompat_flags" (byte 0) and "ulog_appended_offsets";
//   - 'L' / 'C' logging -> text_messages "12.345678 s INFO: text" ("... INFO tag 3: text");
//   - 'O' dropouts -> diagnostics.dropouts / dropout_ms.
//
// Appended data (flag bits DATA_APPENDED): the main part is read up to the first appended offset,
// then every appended part up to the next offset; a message that would cross an offset is
// dropped (the writer was cut there) and its bytes are counted as skipped.
//
// Recovery rule (options.recover): a message is invalid when its size runs past the end of the
// input, its type is unknown, its content does not parse (format text, info key, wrong fixed
// size, sync magic, log level), it is data for a msg_id without subscription (also counted in
// unknown_records), or its payload is shorter than the format. From the byte after the start of
// the invalid message the reader searches forward, within the current part, for either a sync
// message (3-byte header + magic 2F 73 13 20 25 0C BB 12) or a plausible header: a message that
// passes the same checks (a format definition by its name and first field) and is followed by
// another one that does (or ends exactly at the part's end). It resumes there, adding the
// distance to diagnostics.skipped_bytes and one to resync_events. When nothing is found the rest
// of the part is skipped; a last message that is merely cut short by the end of the input is
// counted in truncated_tail instead. Data for a known subscription whose format cannot be laid
// out (too deep, too large, undefined nested type) counts as unknown_records and skipped_bytes.
//
// Limits: nothing is allocated from a length field before the bytes it describes are present;
// a format is laid out only when its first data message (at least as long as the format)
// arrives, so the number of columns never exceeds the bytes of input.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::ulog {

struct ULogReadOptions {
  bool infer_units = true;  // units from PX4 field-name suffixes (InferULogUnit)
  // true: skip corrupt bytes as described above; false: the first invalid message is an Error
  // (kParse) naming its byte offset. A last message cut short by the end is never an error.
  bool recover = true;
  bool default_parameters_in_info = true;   // 'Q' messages into info
  std::vector<std::string> topics;          // decode only these topics; empty = all
  int max_nesting_depth = 8;                // nested type levels below a topic, 1..32
  std::size_t max_field_name_length = 256;  // a flattened column name longer than this is refused

  [[nodiscard]] Status Validate() const;
};

// Reads a whole .ulg file's bytes. Errors: input shorter than the 16-byte header or without the
// ULog magic (kParse, offset 0), a flag-bits message with unknown incompatible bits (kUnsupported,
// its offset), an invalid message when !options.recover (kParse, its offset), bad options
// (kInvalidArgument). The caller adds the file name with Error::At.
Result<logs::FlightLog> ReadULog(std::string_view bytes, const ULogReadOptions& options = {});

// The unit of a PX4 field by its name suffix (the part after the last '.', without "[i]"):
// timestamp / _us / _usec -> "us", _ms -> "ms", _m_s -> "m/s", _m_s2 -> "m/s^2", _m / _meter ->
// "m", _rad -> "rad", _rad_s -> "rad/s", _deg -> "deg", _pa -> "Pa", _hpa -> "hPa",
// _celsius / _celcius -> "degC", _ga / _gauss -> "gauss", _hz -> "Hz", _v -> "V", _a -> "A",
// _mah -> "mAh"; "" otherwise.
[[nodiscard]] std::string InferULogUnit(std::string_view field_name);

}  // namespace probecal::ulog
