#include "probecal/core/delimited_text.hpp"

#include <charconv>
#include <cmath>

namespace probecal::text {

std::vector<Line> SplitLines(std::string_view bytes) {
  std::vector<Line> lines;
  // A UTF-8 byte-order mark (spreadsheet exports write one) is not part of the first line.
  std::size_t start = bytes.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  std::int64_t number = 1;
  const std::size_t n = bytes.size();
  while (start < n) {
    std::size_t end = start;
    while (end < n && bytes[end] != '\n' && bytes[end] != '\r') ++end;
    lines.push_back(
        Line{bytes.substr(start, end - start), number++, static_cast<std::int64_t>(start)});
    if (end < n && bytes[end] == '\r' && end + 1 < n && bytes[end + 1] == '\n') ++end;
    start = end + 1;
  }
  return lines;
}

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> SplitFields(std::string_view line, char delimiter) {
  std::vector<std::string> fields;
  std::string current;
  bool quoted = false;
  bool was_quoted = false;
  auto flush = [&] {
    if (was_quoted) {
      fields.push_back(current);
    } else {
      std::string_view v(current);
      if (delimiter == '\t') {
        const auto a = v.find_first_not_of(' ');
        const auto b = v.find_last_not_of(' ');
        v = a == std::string_view::npos ? std::string_view{} : v.substr(a, b - a + 1);
      } else {
        v = Trim(v);
      }
      fields.emplace_back(v);
    }
    current.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        current += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        current += ch;
      }
    } else if (was_quoted && (ch == ' ' || (ch == '\t' && delimiter != '\t'))) {
      // Padding after a closing quote belongs to no field.
    } else if (ch == '"' && Trim(current).empty()) {
      quoted = true;
      was_quoted = true;
      current.clear();
    } else if (ch == delimiter) {
      flush();
    } else {
      current += ch;
    }
  }
  flush();
  return fields;
}

std::optional<double> ParseDouble(std::string_view field) {
  field = Trim(field);
  if (field.empty()) return std::nullopt;
  if (field.front() == '+') {
    field.remove_prefix(1);
    if (field.empty() || field.front() == '-' || field.front() == '+') return std::nullopt;
  }
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || ptr != field.data() + field.size()) return std::nullopt;
  return value;
}

ColumnHeader ParseColumnHeader(std::string_view field) {
  field = Trim(field);
  for (const auto& [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    const auto a = field.find(open);
    const auto b = field.rfind(close);
    if (a != std::string_view::npos && b != std::string_view::npos && b > a &&
        b == field.size() - 1) {
      return ColumnHeader{std::string(Trim(field.substr(0, a))),
                          std::string(Trim(field.substr(a + 1, b - a - 1)))};
    }
  }
  return ColumnHeader{std::string(field), {}};
}

char GuessDelimiter(std::string_view header_line) {
  std::size_t best_count = 0;
  char best = ',';
  for (char d : {',', '\t', ';'}) {
    std::size_t count = 0;
    for (char c : header_line) count += (c == d) ? 1 : 0;
    if (count > best_count) {
      best_count = count;
      best = d;
    }
  }
  return best;
}

}  // namespace probecal::text
