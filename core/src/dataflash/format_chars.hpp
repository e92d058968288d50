// The DataFlash format characters (REFERENCE 1.3) and the standard UNIT/MULT ids (1.4), shared by
// the reader and the writer. Private to core/src/dataflash.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace probecal::dataflash::detail {

enum class FieldKind : std::uint8_t {
  kI8,
  kU8,
  kI16,
  kU16,
  kI32,
  kU32,
  kI64,
  kU64,
  kF32,
  kF64,
  kF16,
  kChar4,
  kChar16,
  kChar64,
  kI16Array32,  // 'a': int16[32], one column per element
};

struct FormatChar {
  FieldKind kind;
  std::uint8_t size;  // bytes in the record
  double scale;       // implied scale of the character (1 for plain types)
  bool legacy;        // c C e E L: the scale is part of the character
};

// The character's description, or nullptr for a character outside REFERENCE 1.3.
const FormatChar* LookupFormatChar(char c);

inline bool IsText(FieldKind kind) {
  return kind == FieldKind::kChar4 || kind == FieldKind::kChar16 || kind == FieldKind::kChar64;
}
inline bool IsInteger(FieldKind kind) {
  return kind != FieldKind::kF32 && kind != FieldKind::kF64 && kind != FieldKind::kF16 &&
         !IsText(kind);
}

double HalfToDouble(std::uint16_t half);
std::uint16_t DoubleToHalf(double value);

// Standard ArduPilot unit labels and multipliers by id ('\0' / NaN when the id is not standard);
// used by the writer and by the reader when a log names an id its UNIT/MULT records do not define.
const char* StandardUnitLabel(char id);
double StandardMultiplier(char id);  // NaN when unknown; 0 means "no multiplier" (1)

// Text field bytes up to the first NUL; bytes outside printable ASCII become '?', so every
// string that leaves the reader is safe in CSV and JSON.
std::string SanitisedText(const char* bytes, std::size_t size);

template <class T>
inline T LoadLe(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));  // the build targets little-endian hosts (x86-64, aarch64)
  return value;
}

}  // namespace probecal::dataflash::detail
