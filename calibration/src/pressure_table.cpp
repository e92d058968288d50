#include "probecal/calibration/pressure_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>

#include "probecal/core/delimited_text.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

std::string Lower(std::string s) {
  std::ranges::transform(s, s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// What one input column feeds, and the factor to SI.
struct ColumnRole {
  enum Kind { kHole, kReference, kTemperature, kHumidity, kPassThrough } kind = kPassThrough;
  int hole = 0;  // 0..4 for kHole
  double scale = 1.0;
  units::TemperatureUnit t_unit = units::TemperatureUnit::kKelvin;
  std::string header;
};

Result<ColumnRole> Classify(const std::string& field, const std::string& src, std::int64_t line) {
  const text::ColumnHeader h = text::ParseColumnHeader(field);
  const std::string name = Lower(h.name);
  ColumnRole r;
  r.header = field;
  auto pressure_unit = [&]() -> Status {
    if (h.unit.empty()) {
      return MakeParseError(
          src, line, "column '" + field + "' needs a pressure unit, e.g. " + h.name + "[Pa]");
    }
    auto u = units::ParsePressureUnit(h.unit);
    if (!u) return MakeParseError(src, line, "column '" + field + "': " + u.error().message);
    r.scale = units::PascalPer(*u);
    return {};
  };
  if (name.size() == 2 && name[0] == 'p' && name[1] >= '1' && name[1] <= '5') {
    r.kind = ColumnRole::kHole;
    r.hole = name[1] - '1';
    if (auto ok = pressure_unit(); !ok) return std::unexpected(ok.error());
  } else if (name == "pref") {
    r.kind = ColumnRole::kReference;
    if (auto ok = pressure_unit(); !ok) return std::unexpected(ok.error());
  } else if (name == "t") {
    r.kind = ColumnRole::kTemperature;
    auto u = units::ParseTemperatureUnit(h.unit);
    if (!u) return MakeParseError(src, line, "column '" + field + "': " + u.error().message);
    r.t_unit = *u;
  } else if (name == "rh") {
    r.kind = ColumnRole::kHumidity;
    if (!h.unit.empty() && h.unit != "%") {
      return MakeParseError(src, line, "column '" + field + "': relative humidity is in %");
    }
  }
  return r;
}

}  // namespace

Status CheckFirstLineLength(std::string_view first_bytes, std::string_view source) {
  if (first_bytes.size() > kMaxTableHeaderBytes &&
      first_bytes.substr(0, kMaxTableHeaderBytes + 1).find_first_of("\r\n") ==
          std::string_view::npos) {
    return MakeParseError(std::string(source), 1,
                          "line is longer than " + std::to_string(kMaxTableHeaderBytes) +
                              " bytes: not a header line");
  }
  return {};
}

Result<PressureTable> ParsePressureTable(std::string_view bytes, std::string_view source) {
  const std::string src(source);
  constexpr std::size_t kMaxHeaderBytes = kMaxTableHeaderBytes;
  if (auto ok = CheckFirstLineLength(bytes, source); !ok) return std::unexpected(ok.error());
  const auto lines = text::SplitLines(bytes);
  std::size_t i = 0;
  while (i < lines.size() &&
         (text::Trim(lines[i].text).empty() || text::Trim(lines[i].text).front() == '#')) {
    ++i;
  }
  if (i >= lines.size()) return MakeParseError(src, 0, "empty file (no header line)");
  const text::Line& header = lines[i];
  // A header names a few dozen columns; a line of megabytes is not one (a 200 MB one-line file
  // took 3 GB to be told "empty column name").
  if (header.text.size() > kMaxHeaderBytes) {
    return MakeParseError(src, header.number,
                          "line is " + std::to_string(header.text.size()) +
                              " bytes long: not a header line (at most " +
                              std::to_string(kMaxHeaderBytes) + ")");
  }
  const char delim = text::GuessDelimiter(header.text);
  const auto names = text::SplitFields(header.text, delim);
  std::vector<ColumnRole> roles;
  std::array<bool, 5> have_hole{};
  std::array<bool, 5> seen{};  // by ColumnRole::Kind
  PressureTable t;
  for (const auto& field : names) {
    if (field.empty()) return MakeParseError(src, header.number, "empty column name in header");
    auto r = Classify(field, src, header.number);
    if (!r) return std::unexpected(r.error());
    if (r->kind == ColumnRole::kHole) {
      if (have_hole[r->hole]) {
        return MakeParseError(src, header.number,
                              "column P" + std::to_string(r->hole + 1) + " appears twice");
      }
      have_hole[r->hole] = true;
    }
    if (r->kind == ColumnRole::kReference || r->kind == ColumnRole::kTemperature ||
        r->kind == ColumnRole::kHumidity) {
      if (seen[r->kind]) {
        return MakeParseError(src, header.number, "column '" + field + "' appears twice");
      }
      seen[r->kind] = true;
    }
    if (r->kind == ColumnRole::kPassThrough) t.passthrough_headers.push_back(field);
    roles.push_back(*r);
  }
  for (int h = 0; h < 5; ++h) {
    if (!have_hole[h]) {
      return MakeParseError(src, header.number,
                            "missing column P" + std::to_string(h + 1) + "[unit]");
    }
  }
  t.passthrough.resize(t.passthrough_headers.size());
  for (++i; i < lines.size(); ++i) {
    const std::string_view body = text::Trim(lines[i].text);
    if (body.empty() || body.front() == '#') continue;
    const auto fields = text::SplitFields(lines[i].text, delim);
    if (fields.size() != roles.size()) {
      return MakeParseError(src, lines[i].number,
                            "expected " + std::to_string(roles.size()) + " fields, found " +
                                std::to_string(fields.size()) +
                                (fields.size() < roles.size() ? " (truncated row?)" : ""));
    }
    std::size_t pass = 0;
    for (std::size_t c = 0; c < roles.size(); ++c) {
      const ColumnRole& r = roles[c];
      if (r.kind == ColumnRole::kPassThrough) {
        t.passthrough[pass++].push_back(fields[c]);
        continue;
      }
      const auto v = text::ParseDouble(fields[c]);
      if (!v || !std::isfinite(*v)) {
        return MakeParseError(
            src, lines[i].number,
            "column '" + r.header + "': '" + fields[c] + "' is not a finite number");
      }
      switch (r.kind) {
        case ColumnRole::kHole:
          t.hole_pa[r.hole].push_back(*v * r.scale);
          break;
        case ColumnRole::kReference:
          if (!(*v > 0.0)) {
            return MakeParseError(src, lines[i].number,
                                  "column '" + r.header + "': an absolute pressure must be > 0");
          }
          t.reference_abs_pa.push_back(*v * r.scale);
          break;
        case ColumnRole::kTemperature:
          t.temperature_k.push_back(units::ToKelvin(*v, r.t_unit));
          if (!(t.temperature_k.back() > 0.0)) {
            return MakeParseError(src, lines[i].number,
                                  "column '" + r.header + "': temperature below absolute zero");
          }
          break;
        case ColumnRole::kHumidity:
          t.relative_humidity.push_back(*v);
          break;
        case ColumnRole::kPassThrough:
          break;
      }
    }
    ++t.rows;
  }
  if (t.rows == 0) return MakeParseError(src, header.number, "no data rows after the header");
  return t;
}

PressureSeries SeriesFor(const PressureTable& t, const PortMap& ports) {
  PressureSeries s;
  auto hole = [&](int number) { return std::span<const double>(t.hole_pa[number - 1]); };
  s.centre = hole(ports.centre);
  s.right = hole(ports.right);
  s.left = hole(ports.left);
  s.down = hole(ports.down);
  s.up = hole(ports.up);
  s.reference_pressure = t.reference_abs_pa;
  s.temperature_k = t.temperature_k;
  s.relative_humidity = t.relative_humidity;
  return s;
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc{} ? std::string(buf, ptr) : std::string("nan");
}

std::string FormatFlowTable(const PressureTable& t, const FlowSolution& f) {
  const bool with_abs = !t.reference_abs_pa.empty();
  std::string out;
  auto quoted = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const auto& h : t.passthrough_headers) out += quoted(h) + ",";
  out += "alpha[deg],beta[deg],q[Pa],Ps[Pa],P0[Pa],";
  if (with_abs) out += "Ps_abs[Pa],";
  out += "U[m/s],u[m/s],v[m/s],w[m/s],flags\n";
  for (std::size_t r = 0; r < f.size(); ++r) {
    for (const auto& col : t.passthrough) out += quoted(col[r]) + ",";
    for (double v : {f.alpha_deg[r], f.beta_deg[r], f.dynamic_pressure[r], f.static_pressure[r],
                     f.total_pressure[r]}) {
      out += FormatNumber(v) + ",";
    }
    if (with_abs) out += FormatNumber(f.static_pressure_abs[r]) + ",";
    for (double v : {f.speed[r], f.u[r], f.v[r], f.w[r]}) out += FormatNumber(v) + ",";
    out += std::to_string(f.flags[r]) + "\n";
  }
  return out;
}

}  // namespace probecal::calibration
