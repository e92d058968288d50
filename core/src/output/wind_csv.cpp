// WriteWindCsv / ReadWindCsv: the CSV form of the wind product (wind_csv.hpp).
#include "probecal/core/output/wind_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "probecal/core/delimited_text.hpp"
#include "wind_variables.hpp"

namespace probecal::output {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct ProvenanceKey {
  const char* key;
  std::string flight::WindProvenance::*member;  // nullptr: corrections_applied
};
constexpr ProvenanceKey kProvenanceKeys[] = {
    {"probe_name", &flight::WindProvenance::probe_name},
    {"calibration_version", &flight::WindProvenance::calibration_version},
    {"calibration_source", &flight::WindProvenance::calibration_source},
    {"corrections_applied", nullptr},
    {"software_version", &flight::WindProvenance::software_version},
    {"flight_id", &flight::WindProvenance::flight_id},
    {"platform_name", &flight::WindProvenance::platform_name},
    {"history", &flight::WindProvenance::history},
};

void AppendHeaderLine(std::string& out, const char* key, std::string_view value) {
  out += "# ";
  out += key;
  out += ": ";
  for (const char ch : value) out.push_back(ch == '\n' || ch == '\r' ? ' ' : ch);
  out += '\n';
}

void AppendNumber(std::string& out, double value, int decimals) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  if (std::isinf(value)) {
    out += value > 0 ? "inf" : "-inf";
    return;
  }
  char buffer[512];
  auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc{}) {  // |value| too large for fixed notation in the buffer
    result = std::to_chars(buffer, buffer + sizeof buffer, value);
  }
  out.append(buffer, result.ptr);
}

// Fields of one data line (no quoting in this format).
void SplitCommas(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(text::Trim(line.substr(start)));
      return;
    }
    fields.push_back(text::Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

void ReadHeaderLine(std::string_view comment, flight::WindProvenance& p) {
  const std::size_t colon = comment.find(':');
  if (colon == std::string_view::npos) return;
  const std::string_view key = text::Trim(comment.substr(0, colon));
  const std::string_view value = text::Trim(comment.substr(colon + 1));
  for (const ProvenanceKey& k : kProvenanceKeys) {
    if (key != k.key) continue;
    if (k.member != nullptr) {
      p.*k.member = std::string(value);
      return;
    }
    p.corrections_applied.clear();
    std::vector<std::string_view> items;
    SplitCommas(value, items);
    for (const std::string_view item : items) {
      if (!item.empty()) p.corrections_applied.emplace_back(item);
    }
    return;
  }
}

}  // namespace

std::string WriteWindCsv(const flight::WindSeries& series,
                         const flight::WindProvenance& provenance) {
  const auto variables = detail::WindVariables();
  const std::size_t n = series.size();
  std::string out;
  out.reserve(512 + n * 200);
  out += "# probecal wind series (docs/wind-file.md)\n";
  for (const ProvenanceKey& k : kProvenanceKeys) {
    if (k.member != nullptr) {
      AppendHeaderLine(out, k.key, provenance.*k.member);
      continue;
    }
    std::string joined;
    for (const std::string& c : provenance.corrections_applied) {
      if (!joined.empty()) joined += ", ";
      joined += c;
    }
    AppendHeaderLine(out, k.key, joined);
  }
  for (const detail::WindVariable& v : variables) {
    out += v.csv_name;
    out += ',';
  }
  out += detail::kFlagsCsvName;
  out += '\n';
  for (std::size_t i = 0; i < n; ++i) {
    for (const detail::WindVariable& v : variables) {
      const std::vector<double>& column = series.*v.member;
      AppendNumber(out, i < column.size() ? column[i] : kNan, v.csv_decimals);
      out += ',';
    }
    const std::uint32_t flags = i < series.flags.size() ? series.flags[i] : 0U;
    char buffer[16];
    out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, flags).ptr);
    out += '\n';
  }
  return out;
}

Result<flight::WindSeries> ReadWindCsv(std::string_view text_bytes,
                                       flight::WindProvenance* provenance) {
  const auto variables = detail::WindVariables();
  const std::size_t n_columns = variables.size() + 1;  // + flags
  flight::WindProvenance p;
  flight::WindSeries series;
  std::vector<std::size_t> index_of;  // header position of each column, flags last
  std::size_t header_fields = 0;
  std::vector<std::string_view> fields;
  std::int64_t header_line = 0;

  for (const text::Line& line : text::SplitLines(text_bytes)) {
    const std::string_view trimmed = text::Trim(line.text);
    if (trimmed.empty()) continue;
    if (trimmed.front() == '#') {
      if (header_line == 0) ReadHeaderLine(trimmed.substr(1), p);
      continue;
    }
    SplitCommas(trimmed, fields);
    if (header_line == 0) {
      header_line = line.number;
      header_fields = fields.size();
      constexpr std::size_t kMissing = std::numeric_limits<std::size_t>::max();
      index_of.assign(n_columns, kMissing);
      for (std::size_t f = 0; f < fields.size(); ++f) {
        for (std::size_t c = 0; c < n_columns; ++c) {
          const char* name = c < variables.size() ? variables[c].csv_name : detail::kFlagsCsvName;
          if (fields[f] != name) continue;
          if (index_of[c] != kMissing) {
            return MakeParseError({}, line.number, "column '" + std::string(name) + "' twice");
          }
          index_of[c] = f;
        }
      }
      for (std::size_t c = 0; c < n_columns; ++c) {
        if (index_of[c] == kMissing) {
          const char* name = c < variables.size() ? variables[c].csv_name : detail::kFlagsCsvName;
          return MakeParseError({}, line.number,
                                "header row lacks the column '" + std::string(name) + "'");
        }
      }
      continue;
    }
    if (fields.size() != header_fields) {
      return MakeParseError({}, line.number,
                            "row has " + std::to_string(fields.size()) + " fields, the header " +
                                std::to_string(header_fields));
    }
    for (std::size_t c = 0; c < variables.size(); ++c) {
      const std::string_view field = fields[index_of[c]];
      const std::optional<double> value = text::ParseDouble(field);
      if (!value) {
        return MakeParseError({}, line.number,
                              std::string("column ") + variables[c].csv_name + ": '" +
                                  std::string(field.substr(0, 40)) + "' is not a number");
      }
      (series.*variables[c].member).push_back(*value);
    }
    const std::string_view field = fields[index_of[variables.size()]];
    std::uint32_t flags = 0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), flags);
    if (field.empty() || ec != std::errc{} || ptr != field.data() + field.size()) {
      return MakeParseError({}, line.number,
                            std::string("column ") + detail::kFlagsCsvName + ": '" +
                                std::string(field.substr(0, 40)) +
                                "' is not an unsigned 32-bit integer");
    }
    series.flags.push_back(flags);
  }
  if (header_line == 0) return MakeParseError({}, 0, "no header row");
  if (provenance != nullptr) *provenance = std::move(p);
  return series;
}

}  // namespace probecal::output
