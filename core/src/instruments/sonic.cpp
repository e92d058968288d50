#include "probecal/core/instruments/sonic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "civil_time.hpp"
#include "csv_preamble.hpp"
#include "probecal/core/delimited_text.hpp"

namespace probecal::instruments {
namespace {

constexpr std::string_view kMagic = "# probecal.sonic v1";
constexpr double kZeroCelsiusK = 273.15;
enum Slot { kTime = 0, kU, kV, kW, kTemp, kSlots };

}  // namespace

Status SonicWriteOptions::Validate() const {
  if (height_m && !std::isfinite(*height_m)) {
    return MakeError(ErrorCode::kInvalidArgument, "height_m must be finite");
  }
  for (const char c : site) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      return MakeError(ErrorCode::kInvalidArgument, "site must be a single-line text");
    }
  }
  return {};
}

Result<SonicFile> ReadSonicFile(std::string_view bytes) {
  csv::LineScanner scanner{bytes};
  auto preamble = csv::ReadPreamble(scanner, kMagic);
  if (!preamble) return std::unexpected(preamble.error());
  const std::int64_t hl = preamble->header_line;
  const std::size_t ho = preamble->header_offset;
  SonicFile file;
  file.metadata = preamble->metadata;
  if (const auto* v = csv::FindMeta(*preamble, "site")) file.site = *v;
  if (const auto* v = csv::FindMeta(*preamble, "height_m")) {
    const auto h = text::ParseDouble(*v);
    if (!h || !std::isfinite(*h)) {
      return csv::LineError(hl, ho, "height_m must be a number, found '" + *v + "'");
    }
    file.height_m = *h;
  }
  const auto& names = preamble->columns;
  std::vector<int> slot(names.size(), -1);
  std::array<bool, kSlots> seen{};
  bool iso_time = false;
  bool celsius = false;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string_view n = names[c];
    int s = -1;
    if (n == "time" || n == "time_unix_s") {
      s = kTime;
      iso_time = n == "time";
    } else if (n == "u_mps") {
      s = kU;
    } else if (n == "v_mps") {
      s = kV;
    } else if (n == "w_mps") {
      s = kW;
    } else if (n == "t_k" || n == "t_degc") {
      s = kTemp;
      celsius = n == "t_degc";
    }
    if (s < 0) {
      return csv::LineError(
          hl, ho,
          "unknown column " + std::to_string(c + 1) + " '" + std::string(n.substr(0, 48)) + "'");
    }
    if (seen[static_cast<std::size_t>(s)]) {
      return csv::LineError(hl, ho, "duplicate column '" + std::string(n) + "'");
    }
    seen[static_cast<std::size_t>(s)] = true;
    slot[c] = s;
  }
  for (const auto& [s, name] : {std::pair{kTime, "time' or 'time_unix_s"}, std::pair{kU, "u_mps"},
                                std::pair{kV, "v_mps"}, std::pair{kW, "w_mps"}}) {
    if (!seen[static_cast<std::size_t>(s)]) {
      return csv::LineError(hl, ho, std::string("missing column '") + name + "'");
    }
  }
  const bool with_temp = seen[kTemp];
  flight::SonicSeries& out = file.series;
  std::string_view line;
  std::size_t offset = 0;
  std::array<double, kSlots> row{};
  double last_time = -std::numeric_limits<double>::infinity();
  while (scanner.Next(line, offset)) {
    if (line.empty()) continue;
    const char* p = line.data();
    const char* end = p + line.size();
    for (std::size_t c = 0; c < slot.size(); ++c) {
      if (c > 0) {
        if (p == end) {
          return csv::LineError(
              scanner.number, offset,
              "expected " + std::to_string(slot.size()) + " columns, found " + std::to_string(c));
        }
        ++p;
      }
      const char* field = p;
      double value = 0.0;
      bool ok = false;
      if (slot[c] == kTime && iso_time) {
        const char* q = p;
        while (q < end && *q != ',') ++q;
        std::string_view text(p, static_cast<std::size_t>(q - p));
        while (!text.empty() && csv::IsBlank(text.front())) text.remove_prefix(1);
        while (!text.empty() && csv::IsBlank(text.back())) text.remove_suffix(1);
        p = q;
        const auto t = civil::ParseIsoUtc(text);
        ok = t.has_value();
        if (ok) value = *t;
      } else {
        ok = csv::NumberField(p, end, value);
      }
      if (!ok) {
        return csv::LineError(
            scanner.number, offset,
            "column " + std::to_string(c + 1) + " (" + std::string(names[c]) + "): " +
                (slot[c] == kTime && iso_time ? "not an ISO 8601 UTC time" : "not a number") +
                ": '" + csv::FieldText(field, end) + "'");
      }
      row[static_cast<std::size_t>(slot[c])] = value;
    }
    if (p != end) {
      return csv::LineError(scanner.number, offset,
                            "more than " + std::to_string(slot.size()) + " columns");
    }
    if (!std::isfinite(row[kTime])) {
      return csv::LineError(scanner.number, offset, "time is not finite");
    }
    if (!(row[kTime] > last_time)) {
      return csv::LineError(scanner.number, offset, "time does not increase");
    }
    last_time = row[kTime];
    out.time_unix_s.push_back(row[kTime]);
    out.u.push_back(row[kU]);
    out.v.push_back(row[kV]);
    out.w.push_back(row[kW]);
    if (with_temp) out.temperature_k.push_back(row[kTemp] + (celsius ? kZeroCelsiusK : 0.0));
  }
  return file;
}

Result<flight::SonicSeries> ReadSonicCsv(std::string_view bytes) {
  auto file = ReadSonicFile(bytes);
  if (!file) return std::unexpected(file.error());
  return std::move(file->series);
}

std::string WriteSonicCsv(const flight::SonicSeries& s, const SonicWriteOptions& options) {
  std::string out;
  out += kMagic;
  out += '\n';
  if (options.height_m && std::isfinite(*options.height_m)) {
    out += "# height_m: ";
    csv::AppendFixed(out, *options.height_m, 3);
    out += '\n';
  }
  if (!options.site.empty()) out += "# site: " + csv::OneLine(options.site) + "\n";
  const bool iso = options.time_format == SonicTimeFormat::kIso8601;
  const bool celsius = options.temperature_unit == SonicTemperatureUnit::kCelsius;
  const bool with_temp = !s.temperature_k.empty();
  out += iso ? "time" : "time_unix_s";
  out += ",u_mps,v_mps,w_mps";
  if (with_temp) out += celsius ? ",t_degc" : ",t_k";
  out += '\n';
  auto at = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = s.time_unix_s[i];
    if (iso) {
      // Years 0..9999 only; the clamp keeps a bad time from overflowing the conversion.
      const double ms =
          std::isfinite(t) ? std::clamp(t, -62135596800.0, 253402300799.0) * 1000.0 : 0.0;
      out += civil::FormatIsoUtcMillis(std::llround(ms));
    } else {
      csv::AppendFixed(out, t, 6);
    }
    for (const auto* column : {&s.u, &s.v, &s.w}) {
      out += ',';
      csv::AppendFixed(out, at(*column, i), 3);
    }
    if (with_temp) {
      out += ',';
      csv::AppendFixed(out, at(s.temperature_k, i) - (celsius ? kZeroCelsiusK : 0.0), 3);
    }
    out += '\n';
  }
  return out;
}

}  // namespace probecal::instruments
