// Internal: the allocation-free line and field scanning of our own CSV formats (probe DAQ,
// sonic), fast enough for a 20-minute 1 kHz file: one pass for line ends, std::from_chars for
// numbers, no std::string per field.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace probecal::instruments::csv {

struct LineScanner {
  std::string_view bytes;
  std::size_t pos = 0;
  std::int64_t number = 0;  // of the line last returned (1-based)

  // The next line without its terminator (LF, CRLF or CR); false at the end.
  bool Next(std::string_view& line, std::size_t& offset) {
    if (pos >= bytes.size()) return false;
    const char* begin = bytes.data() + pos;
    const char* end = bytes.data() + bytes.size();
    const char* q = begin;
    while (q < end && *q != '\n' && *q != '\r') ++q;
    line = std::string_view(begin, static_cast<std::size_t>(q - begin));
    offset = pos;
    ++number;
    if (q < end && *q == '\r' && q + 1 < end && q[1] == '\n') ++q;
    pos = static_cast<std::size_t>(q - bytes.data()) + (q < end ? 1 : 0);
    return true;
  }
};

inline bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// The field starting at `p`, up to the next ',' or `end`, trimmed (for error messages and text
// fields); at most 48 characters.
inline std::string FieldText(const char* p, const char* end) {
  const char* q = p;
  while (q < end && *q != ',') ++q;
  std::string_view v(p, static_cast<std::size_t>(q - p));
  while (!v.empty() && IsBlank(v.front())) v.remove_prefix(1);
  while (!v.empty() && IsBlank(v.back())) v.remove_suffix(1);
  std::string out(v.substr(0, 48));
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E) c = '?';
  }
  return out;
}

// Parses a number at `p` (blanks around it, an optional '+') and stops at the next ',' or
// `end`. False when the field is not exactly a number.
inline bool NumberField(const char*& p, const char* end, double& out) {
  while (p < end && IsBlank(*p)) ++p;
  if (p < end && *p == '+') {
    ++p;
    if (p < end && (*p == '+' || *p == '-')) return false;
  }
  const auto [ptr, ec] = std::from_chars(p, end, out);
  if (ec != std::errc{}) return false;
  p = ptr;
  while (p < end && IsBlank(*p)) ++p;
  return p == end || *p == ',';
}

}  // namespace probecal::instruments::csv
