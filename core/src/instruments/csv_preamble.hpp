// Internal: the common start of our CSV formats: a magic first line, `# key: value` lines, then
// the header of column names.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csv_scan.hpp"
#include "probecal/core/error.hpp"

namespace probecal::instruments::csv {

inline std::unexpected<Error> LineError(std::int64_t line, std::size_t offset,
                                        std::string message) {
  return std::unexpected(
      Error{ErrorCode::kParse, std::move(message), {}, line, static_cast<std::int64_t>(offset)});
}

struct Preamble {
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<std::string_view> columns;  // header names, trimmed
  std::int64_t header_line = 0;
  std::size_t header_offset = 0;
};

// Consumes lines from `scanner` up to and including the header.
Result<Preamble> ReadPreamble(LineScanner& scanner, std::string_view magic);

// The value of `key` in the metadata (the last one), or nullptr.
const std::string* FindMeta(const Preamble& preamble, std::string_view key);

// Digits to_chars writes for `value` with `decimals` fixed decimals ("nan", "inf", "-inf" for
// non-finite values), appended to `out`.
void AppendFixed(std::string& out, double value, int decimals);

// `text` with CR, LF and other control characters replaced by spaces.
std::string OneLine(std::string_view text);

}  // namespace probecal::instruments::csv
