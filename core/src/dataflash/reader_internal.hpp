// Internals of the DataFlash reader shared by its two translation units: the framing pass
// (record boundaries, FMT/FMTU/UNIT/MULT) and the decoding pass (rows into columns).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "format_chars.hpp"
#include "probecal/core/dataflash/reader.hpp"

namespace probecal::dataflash::detail {

inline constexpr std::uint8_t kHead1 = 0xA3;
inline constexpr std::uint8_t kHead2 = 0x95;
inline constexpr std::uint8_t kFmtType = 0x80;
inline constexpr std::size_t kFmtLength = 89;

// One decoding step: a field (or one element of an 'a' array) into one column.
struct FieldOp {
  FieldKind kind = FieldKind::kU8;
  std::uint16_t offset = 0;  // within the payload (after the 3 header bytes)
  std::uint16_t column = 0;  // first column of the field
  double scale = 1.0;        // raw -> output value
};

struct Definition {
  std::uint8_t type = 0;
  std::uint8_t length = 0;  // whole record, header included
  std::string name, format;
  std::vector<std::string> labels;  // one per field
  std::string unit_ids, mult_ids;   // FMTU, one id per field (may be shorter)
  bool has_fmtu = false;
  // Set by FinaliseDefinitions:
  std::vector<FieldOp> ops;
  std::vector<std::string> column_names, column_units;
  std::vector<bool> column_is_text;
  int time_field = -1;  // index into ops
  double time_scale = 0.0;
  int instance_field = -1;  // index into ops
};

struct RecordRef {
  std::uint32_t offset;  // of the head byte
  std::uint32_t index;   // definition after framing; slot after slot assignment
};

struct Framing {
  std::vector<Definition> defs;  // defs[0] is the FMT bootstrap
  std::vector<RecordRef> records;
  std::array<std::string, 256> unit_labels{};
  std::array<bool, 256> has_unit_label{};
  std::array<double, 256> multipliers{};
  std::array<bool, 256> has_multiplier{};
  logs::LogDiagnostics diagnostics;
};

// Pass 1: record boundaries and the log's own definitions. Errors only for non-DataFlash input.
Result<Framing> FrameLog(std::string_view bytes, const DataFlashReadOptions& options);

// Column layout, scales, units, time and instance fields of every definition with records.
void FinaliseDefinitions(Framing& framing, const DataFlashReadOptions& options);

}  // namespace probecal::dataflash::detail
