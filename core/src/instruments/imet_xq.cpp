#include "probecal/core/instruments/imet_xq.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "civil_time.hpp"
#include "probecal/core/delimited_text.hpp"

namespace probecal::instruments {
namespace {

constexpr double kZeroCelsiusK = 273.15;
constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// Where the fields of one row are, and how they are scaled to Pa, degC, %, deg, m.
struct Mapping {
  std::size_t pressure = kNone, temperature = kNone, humidity = kNone, humidity_temp = kNone;
  std::size_t date = kNone, time = kNone, lon = kNone, lat = kNone, alt = kNone, sats = kNone;
  bool scaled = false;             // variant B: hPa, degC, %, deg, m
  std::vector<std::string> names;  // header names (CSV with a header)
};

struct Scales {
  double pressure, temperature, humidity, lonlat, alt;
};
constexpr Scales kRawScales{1.0, 0.01, 0.1, 1e-7, 1e-3};
constexpr Scales kScaledScales{100.0, 1.0, 1.0, 1.0, 1.0};

Mapping SerialMapping(std::size_t xq) {
  Mapping m;
  m.pressure = xq + 1;
  m.temperature = xq + 2;
  m.humidity = xq + 3;
  m.humidity_temp = xq + 4;
  m.date = xq + 5;
  m.time = xq + 6;
  m.lon = xq + 7;
  m.lat = xq + 8;
  m.alt = xq + 9;
  m.sats = xq + 10;
  return m;
}

std::string ColumnLabel(const Mapping& m, std::size_t index) {
  std::string label = "column " + std::to_string(index + 1);
  if (index < m.names.size() && !m.names[index].empty()) label += " (" + m.names[index] + ")";
  return label;
}

std::unexpected<Error> RowError(std::int64_t line, std::string message) {
  return MakeParseError("", line, std::move(message));
}

struct Sample {
  double time_unix_s, pressure_pa, temperature_k, humidity_pct, humidity_temp_k;
  double lat, lon, alt;
  int sats;
};

// nullopt: a row without a GPS fix.
Result<std::optional<Sample>> ParseRow(const std::vector<std::string>& f, const Mapping& m,
                                       std::int64_t line) {
  std::size_t needed = 0;
  for (std::size_t i : {m.pressure, m.temperature, m.humidity, m.humidity_temp, m.date, m.time,
                        m.lon, m.lat, m.alt}) {
    if (i != kNone) needed = std::max(needed, i + 1);
  }
  if (f.size() < needed) {
    return RowError(line, "expected at least " + std::to_string(needed) + " fields, got " +
                              std::to_string(f.size()));
  }
  const Scales s = m.scaled ? kScaledScales : kRawScales;
  auto number = [&](std::size_t i, double scale) -> Result<double> {
    const auto v = text::ParseDouble(f[i]);
    if (!v || std::isnan(*v)) {
      return RowError(line, ColumnLabel(m, i) + ": not a number: '" + f[i] + "'");
    }
    return *v * scale;
  };
  Sample out{};
  auto lon = number(m.lon, s.lonlat);
  if (!lon) return std::unexpected(lon.error());
  auto lat = number(m.lat, s.lonlat);
  if (!lat) return std::unexpected(lat.error());
  out.sats = -1;
  if (m.sats != kNone && m.sats < f.size() && !f[m.sats].empty()) {
    auto sats = number(m.sats, 1.0);
    if (!sats) return std::unexpected(sats.error());
    if (!(*sats >= 0 && *sats <= 255) || *sats != std::floor(*sats)) {
      return RowError(line,
                      ColumnLabel(m, m.sats) + ": not a satellite count: '" + f[m.sats] + "'");
    }
    out.sats = static_cast<int>(*sats);
  }
  if (*lat == 0.0 && *lon == 0.0 && out.sats <= 0) return std::optional<Sample>{};
  const auto date = civil::ParseDate(f[m.date]);
  if (!date) return RowError(line, ColumnLabel(m, m.date) + ": not a date: '" + f[m.date] + "'");
  const auto clock = civil::ParseClock(f[m.time]);
  if (!clock) return RowError(line, ColumnLabel(m, m.time) + ": not a time: '" + f[m.time] + "'");
  out.time_unix_s =
      static_cast<double>(civil::DaysFromCivil(date->year, date->month, date->day)) * 86400.0 +
      *clock;
  auto p = number(m.pressure, s.pressure);
  if (!p) return std::unexpected(p.error());
  auto t = number(m.temperature, s.temperature);
  if (!t) return std::unexpected(t.error());
  auto rh = number(m.humidity, s.humidity);
  if (!rh) return std::unexpected(rh.error());
  out.humidity_temp_k = std::nan("");
  if (m.humidity_temp != kNone) {
    auto ht = number(m.humidity_temp, s.temperature);
    if (!ht) return std::unexpected(ht.error());
    out.humidity_temp_k = *ht + kZeroCelsiusK;
  }
  auto alt = number(m.alt, s.alt);
  if (!alt) return std::unexpected(alt.error());
  out.pressure_pa = *p;
  out.temperature_k = *t + kZeroCelsiusK;
  out.humidity_pct = *rh;
  out.lat = *lat;
  out.lon = *lon;
  out.alt = *alt;
  return std::optional<Sample>{out};
}

void Append(flight::PtuSeries& s, const Sample& x, bool humidity_temp) {
  s.time_unix_s.push_back(x.time_unix_s);
  s.pressure_pa.push_back(x.pressure_pa);
  s.temperature_k.push_back(x.temperature_k);
  s.relative_humidity_pct.push_back(x.humidity_pct);
  if (humidity_temp) s.humidity_sensor_temperature_k.push_back(x.humidity_temp_k);
  s.lat_deg.push_back(x.lat);
  s.lon_deg.push_back(x.lon);
  s.alt_m.push_back(x.alt);
  s.satellites.push_back(x.sats);
}

std::size_t FindXq(const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i] == "XQ") return i;
  }
  return kNone;
}

std::size_t FindName(const std::vector<std::string>& names, std::string_view name) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  return kNone;
}

// Variant A or B from the header; error when a needed column is missing.
Result<Mapping> HeaderMapping(const std::vector<std::string>& names, std::int64_t line) {
  Mapping m;
  m.names = names;
  const std::string p = "XQ-iMet-XQ ";
  struct Need {
    std::size_t* slot;
    std::vector<std::string> candidates;
    bool required;
  };
  const std::vector<Need> needs = {
      {&m.pressure, {p + "Pressure"}, true},
      {&m.temperature, {p + "Air Temperature"}, true},
      {&m.humidity, {p + "Humidity"}, true},
      {&m.humidity_temp, {p + "Humidity Temp"}, false},
      {&m.date, {p + "Date", "Date"}, true},
      {&m.time, {p + "Time", "Time"}, true},
      {&m.lon, {p + "Longitude", p + "Lon", "Lon"}, true},
      {&m.lat, {p + "Latitude", p + "Lat", "Lat"}, true},
      {&m.alt, {p + "Altitude"}, true},
      {&m.sats, {p + "Sat Count"}, false},
  };
  for (const Need& need : needs) {
    for (const std::string& c : need.candidates) {
      if (*need.slot == kNone) *need.slot = FindName(names, c);
    }
    if (need.required && *need.slot == kNone) {
      return RowError(line, "header has no column '" + need.candidates.front() + "'");
    }
  }
  return m;
}

}  // namespace

Result<ImetReadResult> ReadImetXqDetailed(std::string_view bytes) {
  const std::vector<text::Line> lines = text::SplitLines(bytes);
  ImetReadResult result;
  std::size_t first = 0;
  while (first < lines.size() && text::Trim(lines[first].text).empty()) ++first;
  if (first == lines.size()) return RowError(1, "empty iMet-XQ file");
  const std::vector<std::string> head = text::SplitFields(lines[first].text, ',');
  bool has_header = false;
  for (const std::string& name : head) has_header |= name.rfind("XQ-iMet-XQ ", 0) == 0;

  Mapping mapping;
  std::size_t data_begin = first;
  if (has_header) {
    auto m = HeaderMapping(head, lines[first].number);
    if (!m) return std::unexpected(m.error());
    mapping = std::move(*m);
    data_begin = first + 1;
    // B vs A: a decimal point in a pressure value, or the PC logger's "COM Elapse" column.
    bool scaled = FindName(head, "COM Elapse") != kNone;
    for (std::size_t i = data_begin; i < lines.size() && !scaled; ++i) {
      const auto f = text::SplitFields(lines[i].text, ',');
      if (mapping.pressure < f.size()) scaled = f[mapping.pressure].find('.') != std::string::npos;
    }
    mapping.scaled = scaled;
    result.format = scaled ? ImetFormat::kCsvPcLogger : ImetFormat::kCsvRawIntegers;
  } else {
    bool serial = false;
    for (std::size_t i = first; i < lines.size() && !serial; ++i) {
      serial = FindXq(text::SplitFields(lines[i].text, ',')) != kNone;
    }
    if (serial) {
      result.format = ImetFormat::kSerialLog;
    } else {
      result.format = ImetFormat::kCsvPositional;
      mapping.pressure = 4;
      mapping.temperature = 5;
      mapping.humidity = 6;
      mapping.date = 8;
      mapping.time = 9;
      mapping.lon = 10;
      mapping.lat = 11;
      mapping.alt = 12;
      mapping.sats = 13;
      if (head.size() < 13) {
        return RowError(lines[first].number,
                        "not an iMet-XQ file: no XQ line, no iMet-XQ header and fewer than 13 "
                        "columns");
      }
      if (!text::ParseDouble(head[4])) data_begin = first + 1;  // a header line, ignored
    }
  }
  const bool with_humidity_temp =
      result.format == ImetFormat::kSerialLog || mapping.humidity_temp != kNone;
  const bool ends_with_newline = !bytes.empty() && (bytes.back() == '\n' || bytes.back() == '\r');
  for (std::size_t i = data_begin; i < lines.size(); ++i) {
    const text::Line& line = lines[i];
    if (text::Trim(line.text).empty()) {
      ++result.skipped_lines;
      continue;
    }
    const std::vector<std::string> fields = text::SplitFields(line.text, ',');
    Mapping serial_mapping;
    const Mapping* m = &mapping;
    if (result.format == ImetFormat::kSerialLog) {
      const std::size_t xq = FindXq(fields);
      if (xq == kNone) {
        ++result.skipped_lines;
        continue;
      }
      serial_mapping = SerialMapping(xq);
      m = &serial_mapping;
    }
    auto row = ParseRow(fields, *m, line.number);
    if (!row) {
      const bool last = i + 1 == lines.size();
      if (result.format == ImetFormat::kSerialLog && last && !ends_with_newline) {
        result.truncated_last_line = true;
        break;
      }
      return std::unexpected(row.error());
    }
    if (!row->has_value()) {
      ++result.no_fix_rows;
      continue;
    }
    Append(result.series, **row, with_humidity_temp);
  }
  return result;
}

Result<flight::PtuSeries> ReadImetXq(std::string_view bytes) {
  auto result = ReadImetXqDetailed(bytes);
  if (!result) return std::unexpected(result.error());
  return std::move(result->series);
}

std::string WriteImetXqLog(const flight::PtuSeries& s) {
  std::string out;
  const std::size_t n = s.size();
  auto at = [](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0; };
  // Rounded, and clamped to what the field width holds (NaN becomes 0).
  auto fixed = [](double v, double scale, long long limit) {
    const double x = v * scale;
    if (!std::isfinite(x)) return 0LL;
    return std::llround(std::clamp(x, static_cast<double>(-limit), static_cast<double>(limit)));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double t = std::isfinite(s.time_unix_s[i]) ? s.time_unix_s[i] : 0.0;
    const long long seconds = std::llround(std::clamp(t, -6e10, 2.5e11));
    long long days = seconds / 86400;
    long long in_day = seconds % 86400;
    if (in_day < 0) {
      in_day += 86400;
      --days;
    }
    const civil::Date d = civil::CivilFromDays(days);
    const double temp_c = at(s.temperature_k, i) - kZeroCelsiusK;
    const double htemp_c =
        (i < s.humidity_sensor_temperature_k.size() ? s.humidity_sensor_temperature_k[i]
                                                    : at(s.temperature_k, i)) -
        kZeroCelsiusK;
    const int sats = i < s.satellites.size() ? std::clamp(s.satellites[i], 0, 99) : 0;
    char line[160];
    std::snprintf(line, sizeof line,
                  "XQ,%+07lld,%+05lld,%+05lld,%+05lld,%04d/%02d/%02d,%02lld:%02lld:%02lld,"
                  "%+011lld,%+011lld,%+09lld,%02d\r\n",
                  fixed(at(s.pressure_pa, i), 1.0, 999999), fixed(temp_c, 100.0, 9999),
                  fixed(at(s.relative_humidity_pct, i), 10.0, 9999), fixed(htemp_c, 100.0, 9999),
                  d.year, d.month, d.day, in_day / 3600, in_day / 60 % 60, in_day % 60,
                  fixed(at(s.lon_deg, i), 1e7, 9999999999LL),
                  fixed(at(s.lat_deg, i), 1e7, 9999999999LL),
                  fixed(at(s.alt_m, i), 1000.0, 99999999), sats);
    out += line;
  }
  return out;
}

}  // namespace probecal::instruments
