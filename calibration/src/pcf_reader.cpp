#include "probecal/calibration/pcf_reader.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>

#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

std::optional<int> ParseInt(std::string_view text) {
  text = text::Trim(text);
  int v = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || p != text.data() + text.size()) return std::nullopt;
  return v;
}

struct Columns {
  int cone = -1, roll = -1, total = -1, static_abs = -1, temperature = -1;
  std::array<int, 6> port = {-1, -1, -1, -1, -1, -1};
  std::array<double, 16> scale{};  // Pa per unit, per column index (pressures only)
  units::TemperatureUnit t_unit = units::TemperatureUnit::kCelsius;
  std::size_t count = 0;
};

std::string Lower(std::string_view text) {
  std::string out(text);
  for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

// Columns by position (REFERENCE 4.1: names vary between files, "Ps" / "Po", "Ts" / "To", quoted
// or not; the layout does not): Theta, Phi, P1..P<NP>, Pt, Ps (absolute), T. Units come from each
// header's brackets, else from the Units= line (pressure first, temperature second).
Result<Columns> MapColumns(const text::Line& line, int ports, std::string_view units_line,
                           std::int64_t units_line_number, const std::string& src) {
  auto fields = text::SplitFields(line.text, '\t');
  while (!fields.empty() && fields.back().empty()) fields.pop_back();
  const std::size_t expected = static_cast<std::size_t>(ports) + 5;
  if (fields.size() != expected) {
    return MakeParseError(src, line.number,
                          "expected " + std::to_string(expected) + " columns (Theta, Phi, P1..P" +
                              std::to_string(ports) + ", Pt, Ps, T), found " +
                              std::to_string(fields.size()));
  }
  std::vector<std::string> default_units;
  for (const auto& u : text::SplitFields(std::string(text::Trim(units_line)), ' ')) {
    if (!u.empty()) default_units.push_back(u);
  }
  const std::string default_pressure = default_units.empty() ? "Torr" : default_units[0];
  const std::string default_temperature = default_units.size() < 2 ? "C" : default_units[1];
  Columns c;
  c.count = expected;
  c.cone = 0;
  c.roll = 1;
  for (int k = 0; k < ports; ++k) c.port[k] = 2 + k;
  c.total = 2 + ports;
  c.static_abs = 3 + ports;
  c.temperature = 4 + ports;
  const text::ColumnHeader first = text::ParseColumnHeader(fields[0]);
  const text::ColumnHeader second = text::ParseColumnHeader(fields[1]);
  if (Lower(first.name) != "theta" || Lower(second.name) != "phi") {
    return MakeParseError(src, line.number,
                          "columns 1-2 are '" + fields[0] + "', '" + fields[1] +
                              "'; a PCF file starts with Theta[deg], Phi[deg]");
  }
  for (int col = 2; col <= c.static_abs; ++col) {
    const text::ColumnHeader h = text::ParseColumnHeader(fields[col]);
    std::string unit = h.unit.empty() ? default_pressure : h.unit;
    if (Lower(unit).starts_with("abs,")) unit = unit.substr(4);
    auto u = units::ParsePressureUnit(unit);
    if (!u) {
      return MakeParseError(
          src, line.number,
          "column " + std::to_string(col + 1) + " '" + fields[col] + "': " + u.error().message);
    }
    // Brackets and the Units= line must agree: a silent choice between two stated units would
    // scale every pressure by the wrong factor.
    if (!h.unit.empty() && !default_units.empty()) {
      const auto stated = units::ParsePressureUnit(default_pressure);
      if (stated && *stated != *u) {
        return MakeParseError(src, line.number,
                              "column " + std::to_string(col + 1) + " '" + fields[col] +
                                  "' contradicts Units=" + default_pressure + " (line " +
                                  std::to_string(units_line_number) + ")");
      }
    }
    c.scale[col] = units::PascalPer(*u);
  }
  const text::ColumnHeader t = text::ParseColumnHeader(fields[c.temperature]);
  auto tu = units::ParseTemperatureUnit(t.unit.empty() ? default_temperature : t.unit);
  if (!tu) {
    return MakeParseError(src, line.number,
                          "column '" + fields[c.temperature] + "': " + tu.error().message);
  }
  c.t_unit = *tu;
  return c;
}

}  // namespace

Result<PcfFile> ParsePcf(std::string_view bytes, std::string_view source_name) {
  const std::string src(source_name);
  PcfFile f;
  f.source = src;
  const auto lines = text::SplitLines(bytes);
  if (lines.empty()) return MakeParseError(src, 0, "empty file");
  int nhl = 0, cal_pts = -1, tst_pts = -1;
  std::int64_t nhl_line = 0, cal_line = 0, tst_line = 0, np_line = 0, units_line_number = 0;
  std::size_t i = 0;
  std::string units_line;
  const std::string_view first = text::Trim(lines[0].text);
  if (first != "FileType=PCF") {
    // One real Makani file has a corrupted first line; accept it when line 2 is the header's.
    const bool header_follows = lines.size() > 1 && text::Trim(lines[1].text).starts_with("NHL=");
    if (first.find('=') != std::string_view::npos || !header_follows) {
      return MakeParseError(src, 1, "not a PCF file (first line must be FileType=PCF)");
    }
    f.warnings.push_back(src + ":1: first line is not FileType=PCF; read as a PCF header");
    i = 1;
  }
  for (; i < lines.size(); ++i) {
    const std::string_view t = text::Trim(lines[i].text);
    const auto eq = t.find('=');
    if (eq == std::string_view::npos) break;
    std::string key(t.substr(0, eq));
    std::string value(text::Trim(t.substr(eq + 1)));
    auto as_int = [&](int& out) -> Status {
      auto v = ParseInt(value);
      if (!v || *v < 0) {
        return MakeParseError(src, lines[i].number, key + " must be a non-negative integer");
      }
      out = *v;
      return {};
    };
    Status ok;
    const std::int64_t at = lines[i].number;
    if (key == "NHL")
      ok = as_int(nhl), nhl_line = at;
    else if (key == "CalPts")
      ok = as_int(cal_pts), cal_line = at;
    else if (key == "TstPts")
      ok = as_int(tst_pts), tst_line = at;
    else if (key == "NP")
      ok = as_int(f.ports), np_line = at;
    else if (key == "Serial")
      f.serial = value;
    else if (key == "Date")
      f.date = value;
    else if (key == "Facility")
      f.facility = value;
    else if (key == "PortNumbering")
      f.port_numbering = value;
    else if (key == "Units")
      units_line = value, units_line_number = at;
    else if (key == "Mach") {
      auto m = text::ParseDouble(value);
      if (!m || !(*m >= 0.0 && *m < 1.0)) {
        return MakeParseError(src, lines[i].number, "Mach must be a number in [0, 1)");
      }
      f.mach_nominal = *m;
    }
    if (!ok) return std::unexpected(ok.error());
    f.header.emplace_back(std::move(key), std::move(value));
  }
  if (i >= lines.size()) return MakeParseError(src, lines.back().number, "no column header line");
  if (cal_pts < 0 || tst_pts < 0) {
    return MakeParseError(src, lines[i].number, "header lacks CalPts or TstPts");
  }
  if (f.ports < 5 || f.ports > 6) {
    return MakeParseError(src, np_line != 0 ? np_line : lines[i].number,
                          "NP=" + std::to_string(f.ports) + ": only five-hole probes (NP 5 or 6)");
  }
  if (nhl != 0 && lines[i].number != nhl) {
    return MakeParseError(src, nhl_line,
                          "column header found on line " + std::to_string(lines[i].number) +
                              " but NHL=" + std::to_string(nhl));
  }
  auto columns = MapColumns(lines[i], f.ports, units_line, units_line_number, src);
  if (!columns) return std::unexpected(columns.error());
  const Columns& c = *columns;
  ++i;

  const std::size_t expected =
      static_cast<std::size_t>(cal_pts) + static_cast<std::size_t>(tst_pts);
  // The counts are promises of the header, not facts: the file must prove them (a CalPts of 2e9
  // in a 61 kB file must not allocate 2e9 points).
  const std::size_t data_lines = lines.size() - i;
  if (expected > data_lines) {
    const bool cal_wrong = static_cast<std::size_t>(cal_pts) > data_lines;
    return MakeParseError(src, cal_wrong ? cal_line : tst_line,
                          std::string(cal_wrong ? "CalPts " + std::to_string(cal_pts)
                                                : "TstPts " + std::to_string(tst_pts)) +
                              ": the header promises " + std::to_string(expected) +
                              " rows but the file holds " + std::to_string(data_lines) +
                              " lines after the column header");
  }
  std::vector<PcfPoint> points;
  points.reserve(expected);
  for (; i < lines.size(); ++i) {
    if (text::Trim(lines[i].text).empty()) continue;
    auto fields = text::SplitFields(lines[i].text, '\t');
    while (!fields.empty() && fields.back().empty()) fields.pop_back();
    if (fields.size() != c.count) {
      return MakeParseError(src, lines[i].number,
                            "expected " + std::to_string(c.count) + " fields, found " +
                                std::to_string(fields.size()) + " (truncated row?)");
    }
    std::array<double, 16> v{};
    for (std::size_t k = 0; k < fields.size(); ++k) {
      auto d = text::ParseDouble(fields[k]);
      if (!d || !std::isfinite(*d)) {
        return MakeParseError(
            src, lines[i].number,
            "field " + std::to_string(k + 1) + " '" + fields[k] + "' is not a finite number");
      }
      v[k] = *d;
    }
    PcfPoint p;
    p.line = lines[i].number;
    p.cone_deg = v[c.cone];
    p.roll_deg = v[c.roll];
    for (int k = 0; k < f.ports; ++k) p.port_pa[k] = v[c.port[k]] * c.scale[c.port[k]];
    p.total_pa = v[c.total] * c.scale[c.total];
    p.static_abs_pa = v[c.static_abs] * c.scale[c.static_abs];
    p.temperature_k = units::ToKelvin(v[c.temperature], c.t_unit);
    bool finite = std::isfinite(p.total_pa) && std::isfinite(p.static_abs_pa) &&
                  std::isfinite(p.temperature_k);
    for (int k = 0; k < f.ports; ++k) finite = finite && std::isfinite(p.port_pa[k]);
    if (!finite) {
      return MakeParseError(src, lines[i].number,
                            "a pressure or temperature overflows in SI units");
    }
    if (!(p.cone_deg >= 0.0 && p.cone_deg < 90.0) || !(p.static_abs_pa > 0.0) ||
        !(p.temperature_k > 0.0)) {
      return MakeParseError(src, lines[i].number,
                            "cone angle outside [0, 90) deg, or non-positive Ps or Ts");
    }
    points.push_back(p);
  }
  if (points.size() != expected) {
    return MakeParseError(src, lines.back().number,
                          "header promises " + std::to_string(expected) + " rows (CalPts " +
                              std::to_string(cal_pts) + " + TstPts " + std::to_string(tst_pts) +
                              "), file has " + std::to_string(points.size()));
  }
  f.calibration.assign(points.begin(), points.begin() + cal_pts);
  f.validation.assign(points.begin() + cal_pts, points.end());
  return f;
}

Result<PcfFile> ReadPcfFile(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path);
  if (!bytes) return std::unexpected(bytes.error());
  return ParsePcf(*bytes, path.string());
}

}  // namespace probecal::calibration
