#include "probecal/core/instruments/probe_daq.hpp"

#include <cmath>
#include <limits>

#include "csv_preamble.hpp"
#include "probecal/core/delimited_text.hpp"

namespace probecal::instruments {
namespace {

constexpr std::string_view kMagic = "# probecal.probe-daq v1";
constexpr int kTime = 0;
constexpr int kReference = 6;             // slots 1..5 are the holes P1..P5
constexpr std::size_t kMinRowBytes = 12;  // "0,0,0,0,0,0\n"

std::vector<double>* HoleColumn(flight::ProbeDaqSeries& s, int hole) {
  switch (hole) {
    case 1:
      return &s.centre;
    case 2:
      return &s.right;
    case 3:
      return &s.left;
    case 4:
      return &s.down;
    case 5:
      return &s.up;
    default:
      return nullptr;
  }
}

bool IsOneLine(std::string_view text) {
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) return false;
  }
  return true;
}

}  // namespace

Status TransducerMap::Validate() const {
  for (std::size_t i = 0; i < holes.size(); ++i) {
    const Channel& c = holes[i];
    if (!std::isfinite(c.pa_per_volt) || c.pa_per_volt == 0.0 || !std::isfinite(c.zero_offset_v)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "transducer map: P" + std::to_string(i + 1) +
                           " needs a finite, non-zero pa_per_volt and a finite zero_offset_v");
    }
  }
  return {};
}

Status ProbeDaqReadOptions::Validate() const {
  if (transducers) return transducers->Validate();
  return {};
}

Status ProbeDaqWriteOptions::Validate() const {
  if (!IsOneLine(device) || !IsOneLine(serial)) {
    return MakeError(ErrorCode::kInvalidArgument, "device and serial must be single-line texts");
  }
  if (sample_rate_hz && !(std::isfinite(*sample_rate_hz) && *sample_rate_hz > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "sample_rate_hz must be finite and > 0");
  }
  return {};
}

Result<ProbeDaqFile> ReadProbeDaqFile(std::string_view bytes, const ProbeDaqReadOptions& options) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  csv::LineScanner scanner{bytes};
  auto preamble = csv::ReadPreamble(scanner, kMagic);
  if (!preamble) return std::unexpected(preamble.error());
  const std::int64_t hl = preamble->header_line;
  const std::size_t ho = preamble->header_offset;
  ProbeDaqFile file;
  file.metadata = preamble->metadata;
  if (const auto* v = csv::FindMeta(*preamble, "device")) file.device = *v;
  if (const auto* v = csv::FindMeta(*preamble, "serial")) file.serial = *v;
  if (const auto* v = csv::FindMeta(*preamble, "sample_rate_hz")) {
    const auto rate = text::ParseDouble(*v);
    if (!rate || !std::isfinite(*rate) || *rate <= 0.0) {
      return csv::LineError(hl, ho, "sample_rate_hz must be a number > 0, found '" + *v + "'");
    }
    file.sample_rate_hz = *rate;
  }
  const std::string* declared_units = csv::FindMeta(*preamble, "units");
  if (declared_units && *declared_units != "Pa" && *declared_units != "V") {
    return csv::LineError(hl, ho, "units must be Pa or V, found '" + *declared_units + "'");
  }

  // Header: which slot each column fills.
  const auto& names = preamble->columns;
  std::vector<int> slot(names.size(), -1);
  std::array<bool, 7> seen{};
  std::string units;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string_view name = names[c];
    int s = -1;
    std::string unit;
    if (name == "time_s") {
      s = kTime;
    } else if (name == "p_ref_abs_pa") {
      s = kReference;
    } else if (name.size() >= 4 && name[0] == 'p' && name[1] >= '1' && name[1] <= '5' &&
               name[2] == '_' && (name.substr(3) == "pa" || name.substr(3) == "v")) {
      s = name[1] - '0';
      unit = name.substr(3) == "pa" ? "Pa" : "V";
    }
    if (s < 0) {
      return csv::LineError(
          hl, ho,
          "unknown column " + std::to_string(c + 1) + " '" + std::string(name.substr(0, 48)) + "'");
    }
    if (seen[static_cast<std::size_t>(s)]) {
      return csv::LineError(hl, ho, "duplicate column '" + std::string(name) + "'");
    }
    if (!unit.empty()) {
      if (!units.empty() && unit != units) {
        return csv::LineError(hl, ho, "hole columns mix Pa and V");
      }
      units = unit;
    }
    seen[static_cast<std::size_t>(s)] = true;
    slot[c] = s;
  }
  for (int s = 0; s < 6; ++s) {
    if (!seen[static_cast<std::size_t>(s)]) {
      return csv::LineError(hl, ho,
                            s == kTime ? std::string("missing column 'time_s'")
                                       : "missing column 'p" + std::to_string(s) + "_pa' (or _v)");
    }
  }
  if (declared_units && *declared_units != units) {
    return csv::LineError(hl, ho,
                          "'# units: " + *declared_units + "' but the columns are in " + units);
  }
  const bool volts = units == "V";
  if (volts && !options.transducers) {
    return csv::LineError(hl, ho, "file is in volts: a transducer map is needed");
  }
  file.units = units;
  const bool with_reference = seen[kReference];

  flight::ProbeDaqSeries& s = file.series;
  const std::size_t estimate = (bytes.size() - scanner.pos) / kMinRowBytes / 3 + 1;
  s.time_s.reserve(estimate);
  for (int h = 1; h <= 5; ++h) HoleColumn(s, h)->reserve(estimate);
  if (with_reference) s.reference_pa.reserve(estimate);

  std::string_view line;
  std::size_t offset = 0;
  std::array<double, 7> row{};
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
        ++p;  // the ','
      }
      const char* field = p;
      double value = 0.0;
      if (!csv::NumberField(p, end, value)) {
        return csv::LineError(scanner.number, offset,
                              "column " + std::to_string(c + 1) + " (" + std::string(names[c]) +
                                  "): not a number: '" + csv::FieldText(field, end) + "'");
      }
      row[static_cast<std::size_t>(slot[c])] = value;
    }
    if (p != end) {
      return csv::LineError(scanner.number, offset,
                            "more than " + std::to_string(slot.size()) + " columns");
    }
    const double t = row[kTime];
    if (!std::isfinite(t)) {
      return csv::LineError(scanner.number, offset, "time_s is not finite");
    }
    if (!(t > last_time)) {
      return csv::LineError(scanner.number, offset, "time_s does not increase");
    }
    last_time = t;
    s.time_s.push_back(t);
    for (int h = 1; h <= 5; ++h) {
      double v = row[static_cast<std::size_t>(h)];
      if (volts) {
        const auto& ch = options.transducers->holes[static_cast<std::size_t>(h - 1)];
        v = (v - ch.zero_offset_v) * ch.pa_per_volt;
      }
      HoleColumn(s, h)->push_back(v);
    }
    if (with_reference) {
      // An absolute pressure at or below vacuum is a broken channel or a gauge reading in the
      // absolute column, never air (it gave 322 m/s with no word before, issue 17).
      if (!(row[kReference] > 0.0) && !std::isnan(row[kReference])) {
        return csv::LineError(scanner.number, offset,
                              "p_ref_abs_pa: an absolute pressure must be > 0 Pa, not " +
                                  csv::FieldText(line.data(), line.data() + line.size()));
      }
      s.reference_pa.push_back(row[kReference]);
    }
  }
  if (s.time_s.empty()) return csv::LineError(hl, ho, "no samples after the column header");
  return file;
}

Result<flight::ProbeDaqSeries> ReadProbeDaqCsv(std::string_view bytes,
                                               const ProbeDaqReadOptions& options) {
  auto file = ReadProbeDaqFile(bytes, options);
  if (!file) return std::unexpected(file.error());
  return std::move(file->series);
}

std::string WriteProbeDaqCsv(const flight::ProbeDaqSeries& s, const ProbeDaqWriteOptions& options) {
  std::string out;
  const std::size_t n = s.size();
  const bool with_reference = !s.reference_pa.empty();
  out.reserve(128 + n * (with_reference ? 80 : 66));
  out += kMagic;
  out += '\n';
  if (!options.device.empty()) out += "# device: " + csv::OneLine(options.device) + "\n";
  if (!options.serial.empty()) out += "# serial: " + csv::OneLine(options.serial) + "\n";
  if (options.sample_rate_hz && std::isfinite(*options.sample_rate_hz) &&
      *options.sample_rate_hz > 0.0) {
    out += "# sample_rate_hz: ";
    csv::AppendFixed(out, *options.sample_rate_hz, 6);
    out += '\n';
  }
  out += "# units: Pa\n";
  out += with_reference ? "time_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa,p_ref_abs_pa\n"
                        : "time_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa\n";
  auto at = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
  };
  for (std::size_t i = 0; i < n; ++i) {
    csv::AppendFixed(out, s.time_s[i], 6);
    for (const auto* column : {&s.centre, &s.right, &s.left, &s.down, &s.up}) {
      out += ',';
      csv::AppendFixed(out, at(*column, i), 3);
    }
    if (with_reference) {
      out += ',';
      csv::AppendFixed(out, at(s.reference_pa, i), 3);
    }
    out += '\n';
  }
  return out;
}

}  // namespace probecal::instruments
