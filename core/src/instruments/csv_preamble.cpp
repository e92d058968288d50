#include "csv_preamble.hpp"

#include <charconv>
#include <cmath>

namespace probecal::instruments::csv {
namespace {

std::string_view TrimBlanks(std::string_view v) {
  while (!v.empty() && IsBlank(v.front())) v.remove_prefix(1);
  while (!v.empty() && IsBlank(v.back())) v.remove_suffix(1);
  return v;
}

// "# probecal.probe-daq v1" -> "probe DAQ"-like words for the message: the name between the dot
// and the version.
std::string KindOf(std::string_view magic) {
  const auto dot = magic.find('.');
  const auto space = magic.rfind(' ');
  if (dot == std::string_view::npos || space == std::string_view::npos || space < dot) {
    return std::string(magic);
  }
  std::string kind(magic.substr(dot + 1, space - dot - 1));
  for (char& c : kind) c = c == '-' ? ' ' : c;
  if (kind == "probe daq") kind = "probe DAQ";
  return kind;
}

}  // namespace

Result<Preamble> ReadPreamble(LineScanner& scanner, std::string_view magic) {
  Preamble out;
  std::string_view line;
  std::size_t offset = 0;
  if (!scanner.Next(line, offset)) {
    return LineError(1, 0, "empty file: expected '" + std::string(magic) + "'");
  }
  if (line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // UTF-8 byte order mark
  if (TrimBlanks(line) != magic) {
    // Not echoed: a foreign file's first line may be anything (a password file's, say).
    return LineError(scanner.number, offset,
                     "not a " + std::string(KindOf(magic)) + " file (first line is not '" +
                         std::string(magic) + "')");
  }
  while (scanner.Next(line, offset)) {
    const std::string_view t = TrimBlanks(line);
    if (t.empty()) continue;
    if (t.front() == '#') {
      const std::string_view body = TrimBlanks(t.substr(1));
      const std::size_t colon = body.find(':');
      if (colon != std::string_view::npos) {
        out.metadata.emplace_back(std::string(TrimBlanks(body.substr(0, colon))),
                                  std::string(TrimBlanks(body.substr(colon + 1))));
      }
      continue;
    }
    out.header_line = scanner.number;
    out.header_offset = offset;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = t.find(',', start);
      out.columns.push_back(TrimBlanks(t.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return out;
  }
  return LineError(scanner.number + 1, scanner.bytes.size(), "no header line");
}

const std::string* FindMeta(const Preamble& preamble, std::string_view key) {
  const std::string* found = nullptr;
  for (const auto& [k, v] : preamble.metadata) {
    if (k == key) found = &v;
  }
  return found;
}

void AppendFixed(std::string& out, double value, int decimals) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  if (std::isinf(value)) {
    out += value < 0 ? "-inf" : "inf";
    return;
  }
  char buffer[400];
  const auto [ptr, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (ec != std::errc{}) {
    out += "nan";
    return;
  }
  out.append(buffer, ptr);
}

std::string OneLine(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = ' ';
  }
  return out;
}

}  // namespace probecal::instruments::csv
