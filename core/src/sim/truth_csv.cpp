#include "probecal/core/sim/truth_csv.hpp"

#include <charconv>
#include <cmath>
#include <utility>

#include "probecal/core/delimited_text.hpp"

namespace probecal::sim {
namespace {

using Column = std::vector<double> FlightTruth::*;

constexpr std::pair<const char*, Column> kColumns[] = {
    {"time_unix_s", &FlightTruth::time_unix_s},
    {"lat_deg", &FlightTruth::lat_deg},
    {"lon_deg", &FlightTruth::lon_deg},
    {"alt_msl_m", &FlightTruth::alt_msl_m},
    {"height_agl_m", &FlightTruth::height_agl_m},
    {"wind_east", &FlightTruth::wind_east},
    {"wind_north", &FlightTruth::wind_north},
    {"wind_up", &FlightTruth::wind_up},
    {"roll_deg", &FlightTruth::roll_deg},
    {"pitch_deg", &FlightTruth::pitch_deg},
    {"yaw_deg", &FlightTruth::yaw_deg},
    {"p_rad_s", &FlightTruth::p_rad_s},
    {"q_rad_s", &FlightTruth::q_rad_s},
    {"r_rad_s", &FlightTruth::r_rad_s},
    {"vn", &FlightTruth::vn},
    {"ve", &FlightTruth::ve},
    {"vd", &FlightTruth::vd},
    {"alpha_deg", &FlightTruth::alpha_deg},
    {"beta_deg", &FlightTruth::beta_deg},
    {"airspeed_mps", &FlightTruth::airspeed_mps},
    {"dynamic_pressure_pa", &FlightTruth::dynamic_pressure_pa},
    {"static_pressure_pa", &FlightTruth::static_pressure_pa},
    {"temperature_k", &FlightTruth::temperature_k},
    {"relative_humidity_pct", &FlightTruth::relative_humidity_pct},
};
constexpr std::string_view kMagic = "# probecal synthetic flight truth, version 1";

void Append(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::unexpected<Error> Fail(std::int64_t line, const std::string& what) {
  return MakeParseError("", line, what);
}

// Numbers of a metadata line "# key,a,b,..." (exactly `count` of them after `skip` text fields).
Result<std::vector<double>> MetaNumbers(const std::vector<std::string>& fields, std::size_t skip,
                                        std::size_t count, std::int64_t line) {
  if (fields.size() != skip + count) {
    return Fail(line, "expected " + std::to_string(count) + " numbers after '" + fields[0] + "'");
  }
  std::vector<double> out;
  for (std::size_t i = skip; i < fields.size(); ++i) {
    const auto v = text::ParseDouble(fields[i]);
    if (!v) return Fail(line, "field " + std::to_string(i + 1) + " is not a number");
    out.push_back(*v);
  }
  return out;
}

}  // namespace

std::string WriteTruthCsv(const SyntheticFlight& flight) {
  std::string out;
  const FlightTruth& t = flight.truth;
  out.reserve(64 + t.size() * 24 * 14);
  out += kMagic;
  out += '\n';
  for (const ClockTruth& c : flight.clocks) {
    out += "# clock," + c.sensor + ",";
    Append(out, c.reading_at_start_s);
    out += ',';
    Append(out, c.offset_s);
    out += ',';
    Append(out, c.drift_ppm);
    out += '\n';
  }
  const BiasOptions& b = flight.options.biases;
  out += "# biases";
  for (double v : {b.dtheta_deg, b.dphi_deg, b.dgamma_deg, b.zeta, b.dt_s}) {
    out += ',';
    Append(out, v);
  }
  out += "\n# lever_arm_m";
  for (double v : flight.options.aircraft.lever_arm_m) {
    out += ',';
    Append(out, v);
  }
  const AircraftOptions& a = flight.options.aircraft;
  out += "\n# probe_mounting_deg";
  for (double v : {a.probe_roll_deg, a.probe_pitch_deg, a.probe_yaw_deg}) {
    out += ',';
    Append(out, v);
  }
  out += '\n';
  for (std::size_t c = 0; c < std::size(kColumns); ++c) {
    if (c > 0) out += ',';
    out += kColumns[c].first;
  }
  out += '\n';
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (std::size_t c = 0; c < std::size(kColumns); ++c) {
      if (c > 0) out += ',';
      Append(out, (t.*(kColumns[c].second))[i]);
    }
    out += '\n';
  }
  return out;
}

Result<TruthFile> ReadTruthCsv(std::string_view bytes) {
  TruthFile file;
  const std::vector<text::Line> lines = text::SplitLines(bytes);
  if (lines.empty() || text::Trim(lines[0].text) != kMagic) {
    return Fail(1, "not a probecal truth file (first line must be '" + std::string(kMagic) + "')");
  }
  std::size_t i = 1;
  for (; i < lines.size() && !lines[i].text.empty() && lines[i].text[0] == '#'; ++i) {
    const std::int64_t ln = lines[i].number;
    auto fields = text::SplitFields(lines[i].text.substr(1), ',');
    if (fields.empty()) continue;
    const std::string& key = fields[0];
    if (key == "clock") {
      if (fields.size() < 2) return Fail(ln, "clock line without a sensor name");
      auto v = MetaNumbers(fields, 2, 3, ln);
      if (!v) return std::unexpected(v.error());
      file.clocks.push_back({fields[1], (*v)[0], (*v)[1], (*v)[2]});
    } else if (key == "biases") {
      auto v = MetaNumbers(fields, 1, 5, ln);
      if (!v) return std::unexpected(v.error());
      file.biases = {(*v)[0], (*v)[1], (*v)[2], (*v)[3], (*v)[4]};
    } else if (key == "lever_arm_m" || key == "probe_mounting_deg") {
      auto v = MetaNumbers(fields, 1, 3, ln);
      if (!v) return std::unexpected(v.error());
      auto& slot = key == "lever_arm_m" ? file.lever_arm_m : file.probe_mounting_deg;
      for (std::size_t k = 0; k < 3; ++k) slot[k] = (*v)[k];
    }  // other comments are ignored
  }
  if (i >= lines.size()) return Fail(static_cast<std::int64_t>(lines.size()), "no header line");
  const std::vector<std::string> header = text::SplitFields(lines[i].text, ',');
  const std::int64_t header_line = lines[i].number;
  std::vector<int> where(header.size(), -1);  // header field -> column of kColumns
  for (std::size_t c = 0; c < std::size(kColumns); ++c) {
    bool found = false;
    for (std::size_t f = 0; f < header.size(); ++f) {
      if (header[f] == kColumns[c].first) {
        if (found)
          return Fail(header_line, std::string("column '") + kColumns[c].first + "' appears twice");
        where[f] = static_cast<int>(c);
        found = true;
      }
    }
    if (!found) return Fail(header_line, std::string("missing column '") + kColumns[c].first + "'");
  }
  for (++i; i < lines.size(); ++i) {
    if (text::Trim(lines[i].text).empty()) continue;
    const std::int64_t ln = lines[i].number;
    const std::vector<std::string> fields = text::SplitFields(lines[i].text, ',');
    if (fields.size() != header.size()) {
      return Fail(ln, "expected " + std::to_string(header.size()) + " fields, found " +
                          std::to_string(fields.size()));
    }
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (where[f] < 0) continue;
      const auto v = text::ParseDouble(fields[f]);
      if (!v) return Fail(ln, "column '" + header[f] + "' is not a number");
      (file.truth.*(kColumns[static_cast<std::size_t>(where[f])].second)).push_back(*v);
    }
  }
  return file;
}

}  // namespace probecal::sim
