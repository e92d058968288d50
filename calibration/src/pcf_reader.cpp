#include "probecal/calibration/pcf_reader.hpp"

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

Result<Columns> MapColumns(const text::Line& line, int ports, const std::string& src) {
  const auto fields = text::SplitFields(line.text, '\t');
  Columns c;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].empty()) continue;  // trailing tab
    if (i >= c.scale.size()) return MakeParseError(src, line.number, "too many columns");
    c.count = i + 1;
    const text::ColumnHeader h = text::ParseColumnHeader(fields[i]);
    const int col = static_cast<int>(i);
    std::string unit = h.unit;
    if (unit.starts_with("Abs,")) unit = unit.substr(4);
    auto pressure = [&](int& slot) -> Status {
      auto u = units::ParsePressureUnit(unit);
      if (!u) return std::unexpected(u.error().At(src, line.number));
      slot = col;
      c.scale[i] = units::PascalPer(*u);
      return {};
    };
    Status ok;
    if (h.name == "Theta") {
      c.cone = col;
    } else if (h.name == "Phi") {
      c.roll = col;
    } else if (h.name == "Pt") {
      ok = pressure(c.total);
    } else if (h.name == "Ps") {
      if (h.unit.rfind("Abs", 0) != 0) {
        return MakeParseError(src, line.number, "column Ps must be absolute ([Abs,unit])");
      }
      ok = pressure(c.static_abs);
    } else if (h.name == "Ts") {
      auto u = units::ParseTemperatureUnit(h.unit);
      if (!u) return std::unexpected(u.error().At(src, line.number));
      c.t_unit = *u;
      c.temperature = col;
    } else if (h.name.size() == 2 && h.name[0] == 'P' && h.name[1] >= '1' && h.name[1] <= '6') {
      const int k = h.name[1] - '1';
      if (k < ports) ok = pressure(c.port[k]);
    }
    if (!ok) return std::unexpected(ok.error());
  }
  auto need = [&](int col, const char* name) -> Status {
    if (col >= 0) return {};
    return MakeParseError(src, line.number, std::string("missing column ") + name);
  };
  for (auto [col, name] :
       {std::pair{c.cone, "Theta"}, std::pair{c.roll, "Phi"}, std::pair{c.total, "Pt"},
        std::pair{c.static_abs, "Ps"}, std::pair{c.temperature, "Ts"}}) {
    if (auto ok = need(col, name); !ok) return std::unexpected(ok.error());
  }
  for (int k = 0; k < ports; ++k) {
    const std::string name = "P" + std::to_string(k + 1);
    if (auto ok = need(c.port[k], name.c_str()); !ok) return std::unexpected(ok.error());
  }
  return c;
}

}  // namespace

Result<PcfFile> ParsePcf(std::string_view bytes, std::string_view source_name) {
  const std::string src(source_name);
  PcfFile f;
  f.source = src;
  const auto lines = text::SplitLines(bytes);
  if (lines.empty()) return MakeParseError(src, 0, "empty file");
  if (text::Trim(lines[0].text) != "FileType=PCF") {
    return MakeParseError(src, 1, "not a PCF file (first line must be FileType=PCF)");
  }
  int nhl = 0, cal_pts = -1, tst_pts = -1;
  std::size_t i = 0;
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
    if (key == "NHL")
      ok = as_int(nhl);
    else if (key == "CalPts")
      ok = as_int(cal_pts);
    else if (key == "TstPts")
      ok = as_int(tst_pts);
    else if (key == "NP")
      ok = as_int(f.ports);
    else if (key == "Serial")
      f.serial = value;
    else if (key == "Date")
      f.date = value;
    else if (key == "Facility")
      f.facility = value;
    else if (key == "PortNumbering")
      f.port_numbering = value;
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
    return MakeParseError(src, lines[i].number,
                          "NP=" + std::to_string(f.ports) + ": only five-hole probes (NP 5 or 6)");
  }
  if (nhl != 0 && lines[i].number != nhl) {
    return MakeParseError(src, lines[i].number,
                          "column header found on line " + std::to_string(lines[i].number) +
                              " but NHL=" + std::to_string(nhl));
  }
  auto columns = MapColumns(lines[i], f.ports, src);
  if (!columns) return std::unexpected(columns.error());
  const Columns& c = *columns;
  ++i;

  const std::size_t expected =
      static_cast<std::size_t>(cal_pts) + static_cast<std::size_t>(tst_pts);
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
