#include "format_chars.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <limits>

namespace probecal::dataflash::detail {

static_assert(std::endian::native == std::endian::little, "DataFlash decoding assumes a LE host");

namespace {

constexpr std::array<FormatChar, 128> BuildTable() {
  std::array<FormatChar, 128> table{};
  for (auto& entry : table) entry = FormatChar{FieldKind::kU8, 0, 0.0, false};  // size 0: unknown
  table['b'] = {FieldKind::kI8, 1, 1.0, false};
  table['B'] = {FieldKind::kU8, 1, 1.0, false};
  table['M'] = {FieldKind::kU8, 1, 1.0, false};  // flight mode: uint8 in ArduPilot
  table['h'] = {FieldKind::kI16, 2, 1.0, false};
  table['H'] = {FieldKind::kU16, 2, 1.0, false};
  table['i'] = {FieldKind::kI32, 4, 1.0, false};
  table['I'] = {FieldKind::kU32, 4, 1.0, false};
  table['q'] = {FieldKind::kI64, 8, 1.0, false};
  table['Q'] = {FieldKind::kU64, 8, 1.0, false};
  table['f'] = {FieldKind::kF32, 4, 1.0, false};
  table['d'] = {FieldKind::kF64, 8, 1.0, false};
  table['g'] = {FieldKind::kF16, 2, 1.0, false};
  table['n'] = {FieldKind::kChar4, 4, 1.0, false};
  table['N'] = {FieldKind::kChar16, 16, 1.0, false};
  table['Z'] = {FieldKind::kChar64, 64, 1.0, false};
  table['a'] = {FieldKind::kI16Array32, 64, 1.0, false};
  table['c'] = {FieldKind::kI16, 2, 0.01, true};
  table['C'] = {FieldKind::kU16, 2, 0.01, true};
  table['e'] = {FieldKind::kI32, 4, 0.01, true};
  table['E'] = {FieldKind::kU32, 4, 0.01, true};
  table['L'] = {FieldKind::kI32, 4, 1e-7, true};
  return table;
}

constexpr std::array<FormatChar, 128> kTable = BuildTable();

}  // namespace

const FormatChar* LookupFormatChar(char c) {
  const auto index = static_cast<unsigned char>(c);
  if (index >= kTable.size() || kTable[index].size == 0) return nullptr;
  return &kTable[index];
}

double HalfToDouble(std::uint16_t half) {
  const int sign = (half >> 15) & 1;
  const int exponent = (half >> 10) & 0x1F;
  const int mantissa = half & 0x3FF;
  double value;
  if (exponent == 0) {
    value = std::ldexp(static_cast<double>(mantissa), -24);  // subnormal (or zero)
  } else if (exponent == 31) {
    value = mantissa == 0 ? std::numeric_limits<double>::infinity()
                          : std::numeric_limits<double>::quiet_NaN();
  } else {
    value = std::ldexp(static_cast<double>(mantissa + 1024), exponent - 25);
  }
  return sign ? -value : value;
}

std::uint16_t DoubleToHalf(double value) {
  // Through float: float -> half with round-to-nearest-even on the 13 dropped mantissa bits.
  const float f = static_cast<float>(value);
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
  const std::uint16_t sign = static_cast<std::uint16_t>((bits >> 16) & 0x8000);
  const std::uint32_t abs_bits = bits & 0x7FFFFFFF;
  if (abs_bits > 0x7F800000) return sign | 0x7E00;   // NaN
  if (abs_bits >= 0x477FF000) return sign | 0x7C00;  // overflow -> inf
  if (abs_bits < 0x38800000) {                       // subnormal half or zero
    const float magnitude = std::bit_cast<float>(abs_bits);
    return sign | static_cast<std::uint16_t>(std::nearbyint(magnitude * 16777216.0f));
  }
  std::uint32_t rounded = abs_bits + 0xFFF + ((abs_bits >> 13) & 1);  // round to nearest even
  rounded -= 0x38000000;                                              // rebias 127 -> 15
  return sign | static_cast<std::uint16_t>(rounded >> 13);
}

const char* StandardUnitLabel(char id) {
  switch (id) {
    case '-':
      return "";
    case '?':
      return "UNKNOWN";
    case 'A':
      return "A";
    case 'a':
      return "Ah";
    case 'd':
      return "deg";
    case 'b':
      return "B";
    case 'k':
      return "deg/s";
    case 'D':
      return "deglatitude";
    case 'e':
      return "deg/s/s";
    case 'E':
      return "rad/s";
    case 'G':
      return "Gauss";
    case 'h':
      return "degheading";
    case 'i':
      return "A.s";
    case 'J':
      return "W.s";
    case 'l':
      return "l";
    case 'L':
      return "rad/s/s";
    case 'm':
      return "m";
    case 'n':
      return "m/s";
    case 'o':
      return "m/s/s";
    case 'O':
      return "degC";
    case '%':
      return "%";
    case 'S':
      return "satellites";
    case 's':
      return "s";
    case 'q':
      return "rpm";
    case 'r':
      return "rad";
    case 'U':
      return "deglongitude";
    case 'u':
      return "ppm";
    case 'v':
      return "V";
    case 'P':
      return "Pa";
    case 'w':
      return "Ohm";
    case 'W':
      return "Watt";
    case 'X':
      return "W.h";
    case 'Y':
      return "us";
    case 'z':
      return "Hz";
    case '#':
      return "instance";
    default:
      return nullptr;
  }
}

double StandardMultiplier(char id) {
  switch (id) {
    case '-':
      return 0.0;
    case '?':
      return 1.0;
    case '2':
      return 1e2;
    case '1':
      return 1e1;
    case '0':
      return 1.0;
    case 'A':
      return 1e-1;
    case 'B':
      return 1e-2;
    case 'C':
      return 1e-3;
    case 'D':
      return 1e-4;
    case 'E':
      return 1e-5;
    case 'F':
      return 1e-6;
    case 'G':
      return 1e-7;
    case 'I':
      return 1e-9;
    case '!':
      return 3.6;
    case '/':
      return 3600.0;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

std::string SanitisedText(const char* bytes, std::size_t size) {
  const void* nul = std::memchr(bytes, 0, size);
  const std::size_t length =
      nul ? static_cast<std::size_t>(static_cast<const char*>(nul) - bytes) : size;
  std::string text(bytes, length);
  for (char& c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7E) c = '?';
  }
  return text;
}

}  // namespace probecal::dataflash::detail
