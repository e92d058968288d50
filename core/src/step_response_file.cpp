// Step-response CSV: reader (pure, on bytes) and writer. Header handling follows the apply input
// tables (calibration/src/pressure_table.cpp): "name[unit]" headers through
// text::ParseColumnHeader, pressure units through units::ParsePressureUnit, strict numbers through
// text::ParseDouble.
#include "probecal/core/step_response_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>

#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/units.hpp"

namespace probecal {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  std::ranges::transform(out, out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

struct PressureColumn {
  std::size_t index = 0;
  std::string header;
  std::string name;
  double scale = 1.0;  // to Pa
};

std::string Listing(const std::vector<PressureColumn>& columns) {
  std::string s;
  for (const auto& c : columns) s += (s.empty() ? "" : ", ") + c.header;
  return s;
}

bool Skipped(std::string_view line) {
  const std::string_view body = text::Trim(line);
  return body.empty() || body.front() == '#';
}

std::string FormatNumber(double v, int fixed_decimals) {
  char buf[64];
  const auto [end, ec] =
      fixed_decimals < 0
          ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
          : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, fixed_decimals);
  return ec == std::errc{} ? std::string(buf, end) : std::string("nan");
}

}  // namespace

Result<StepRecord> ParseStepResponseCsv(std::string_view bytes, std::string_view source,
                                        std::string_view column) {
  const std::string src(source);
  const auto lines = text::SplitLines(bytes);
  std::size_t i = 0;
  while (i < lines.size() && Skipped(lines[i].text)) ++i;
  if (i >= lines.size()) return MakeParseError(src, 0, "empty file (no header line)");
  const text::Line& header = lines[i];
  const char delim = text::GuessDelimiter(header.text);
  const auto fields = text::SplitFields(header.text, delim);

  std::optional<std::size_t> time_index;
  double time_scale = 1.0;
  std::vector<PressureColumn> pressures;
  for (std::size_t c = 0; c < fields.size(); ++c) {
    if (fields[c].empty()) return MakeParseError(src, header.number, "empty column name in header");
    const text::ColumnHeader h = text::ParseColumnHeader(fields[c]);
    const std::string name = Lower(h.name);
    if (name == "time" || name == "t") {
      if (time_index) return MakeParseError(src, header.number, "two time columns");
      const std::string unit = Lower(h.unit);
      if (unit != "s" && unit != "ms") {
        return MakeParseError(
            src, header.number,
            "time column '" + fields[c] + "' needs the unit s or ms, e.g. " + h.name + "[s]");
      }
      time_index = c;
      time_scale = unit == "ms" ? 1e-3 : 1.0;
      continue;
    }
    if (h.unit.empty()) continue;
    if (auto u = units::ParsePressureUnit(h.unit)) {
      pressures.push_back({c, fields[c], h.name, units::PascalPer(*u)});
    }
  }
  if (!time_index) {
    return MakeParseError(src, header.number, "no time column (time[s] or t[s]) in the header");
  }
  if (pressures.empty()) {
    return MakeParseError(src, header.number,
                          "no pressure column with a unit (e.g. p[Pa], P1[kPa]) in the header");
  }
  const PressureColumn* chosen = nullptr;
  if (column.empty()) {
    if (pressures.size() > 1) {
      return MakeParseError(src, header.number,
                            std::to_string(pressures.size()) + " pressure columns (" +
                                Listing(pressures) + "): choose one with --column NAME");
    }
    chosen = &pressures.front();
  } else {
    const std::string want = Lower(text::Trim(column));
    for (const auto& p : pressures) {
      if (Lower(p.header) == want || Lower(p.name) == want) {
        chosen = &p;
        break;
      }
    }
    if (chosen == nullptr) {
      return MakeParseError(
          src, header.number,
          "no pressure column '" + std::string(column) + "' (found: " + Listing(pressures) + ")");
    }
  }

  StepRecord r;
  r.source = src;
  r.column = chosen->header;
  r.unit = "Pa";
  for (++i; i < lines.size(); ++i) {
    if (Skipped(lines[i].text)) continue;
    const auto row = text::SplitFields(lines[i].text, delim);
    if (row.size() != fields.size()) {
      return MakeParseError(src, lines[i].number,
                            "expected " + std::to_string(fields.size()) + " fields, found " +
                                std::to_string(row.size()) +
                                (row.size() < fields.size() ? " (truncated row?)" : ""));
    }
    auto number = [&](std::size_t c) -> Result<double> {
      const auto v = text::ParseDouble(row[c]);
      if (!v || !std::isfinite(*v)) {
        return MakeParseError(
            src, lines[i].number,
            "column '" + fields[c] + "': '" + row[c] + "' is not a finite number");
      }
      return *v;
    };
    auto t = number(*time_index);
    if (!t) return std::unexpected(t.error());
    auto v = number(chosen->index);
    if (!v) return std::unexpected(v.error());
    const double time = *t * time_scale;
    if (!r.time_s.empty() && !(time > r.time_s.back())) {
      return MakeParseError(src, lines[i].number,
                            "time " + row[*time_index] +
                                " is not after the previous row's: time must increase strictly");
    }
    r.time_s.push_back(time);
    r.value.push_back(*v * chosen->scale);
  }
  if (r.time_s.empty()) return MakeParseError(src, header.number, "no data rows after the header");
  return r;
}

Result<StepRecord> ReadStepResponseFile(const std::filesystem::path& path,
                                        std::string_view column) {
  auto bytes = ReadFileBytes(path);
  if (!bytes) return std::unexpected(bytes.error().At(path.string()));
  return ParseStepResponseCsv(*bytes, path.string(), column);
}

std::string FormatStepResponseCsv(const StepRecord& record, std::string_view comment) {
  std::string out;
  std::size_t start = 0;
  while (start < comment.size()) {
    const std::size_t end = std::min(comment.find('\n', start), comment.size());
    out += "# ";
    out += comment.substr(start, end - start);
    out += '\n';
    start = end + 1;
  }
  // The values are in record.unit whatever unit the source column had.
  const std::string name = text::ParseColumnHeader(record.column).name;
  const std::string value_header =
      (name.empty() ? std::string("p") : name) + "[" + record.unit + "]";
  out += "time[s]," + value_header + "\n";
  for (std::size_t k = 0; k < record.time_s.size() && k < record.value.size(); ++k) {
    double t = std::round((record.time_s[k] - record.step_time_s) * 1e9) / 1e9;
    if (t == 0.0) t = 0.0;  // no "-0"
    out += FormatNumber(t, -1) + "," + FormatNumber(record.value[k], 4) + "\n";
  }
  return out;
}

}  // namespace probecal
