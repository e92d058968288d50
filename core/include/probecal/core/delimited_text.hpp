// Pure helpers for delimited text (CSV, TSV, Aeroprobe PCF, instrument exports): split lines and
// fields, parse numbers strictly, and read "name[unit]" column headers. Bytes in, values out;
// no I/O, so every reader built on them is testable on strings.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace probecal::text {

struct Line {
  std::string_view text;    // without the line terminator (LF, CRLF or CR)
  std::int64_t number = 0;  // 1-based
  std::int64_t offset = 0;  // byte offset of the first character
};

// Lines ended by LF, CRLF or CR; a leading UTF-8 byte-order mark is skipped.
std::vector<Line> SplitLines(std::string_view bytes);

// Splits on `delimiter`; fields are trimmed of spaces and tabs (unless the delimiter is a tab, in
// which case only spaces). Double-quoted fields may contain the delimiter; "" is a literal quote.
std::vector<std::string> SplitFields(std::string_view line, char delimiter);

// The whole field must be a finite or infinite decimal number ("nan", "inf" accepted as such).
std::optional<double> ParseDouble(std::string_view field);

std::string_view Trim(std::string_view s);

// "P1[Torr]" -> {"P1", "Torr"}; "T [C]" -> {"T", "C"}; "Ps[Abs,Torr]" -> {"Ps", "Abs,Torr"};
// "time" -> {"time", ""}. Also accepts "name (unit)".
struct ColumnHeader {
  std::string name;
  std::string unit;
};
ColumnHeader ParseColumnHeader(std::string_view field);

// Picks ',', '\t' or ';' from a header line (the most frequent of them; ',' on a tie).
char GuessDelimiter(std::string_view header_line);

}  // namespace probecal::text
