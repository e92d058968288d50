// Reading and validating FLIGHT.json (flight_config.hpp).
#include "probecal/core/flight/flight_config.hpp"

#include <cmath>

#include "probecal/core/file_io.hpp"
#include "probecal/core/json_reader.hpp"

namespace probecal::flight {
namespace {

using json_support::json;
using json_support::Reader;

#define PROBECAL_TRY(expr)                                \
  do {                                                    \
    if (auto _status = (expr); !_status) {                \
      return std::unexpected(std::move(_status).error()); \
    }                                                     \
  } while (false)

std::filesystem::path Resolve(const std::filesystem::path& base, const std::string& p) {
  if (p.empty()) return {};
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : (base / path).lexically_normal();
}

Status ReadCalibration(const Reader& rd, const json& doc, const std::filesystem::path& base,
                       CalibrationSource& out) {
  auto m = rd.Member(doc, "", "calibration");
  if (!m) return std::unexpected(m.error());
  const json& c = **m;
  PROBECAL_TRY(rd.OnlyKnown(c, "calibration", {"file", "probe", "version", "database"}));
  const bool has_file = c.contains("file");
  const bool has_probe = c.contains("probe");
  if (has_file == has_probe) {
    return rd.Fail("calibration",
                   "give either \"file\" (an exported calibration) or \"probe\" "
                   "(a probe of the library, with an optional \"version\")");
  }
  if (has_file) {
    auto f = rd.String(c, "calibration", "file");
    if (!f) return std::unexpected(f.error());
    out.file = Resolve(base, *f);
    return {};
  }
  auto p = rd.String(c, "calibration", "probe");
  if (!p) return std::unexpected(p.error());
  out.probe = *p;
  PROBECAL_TRY(rd.Read(c, "calibration", "version", out.version));
  if (out.version < 0) return rd.Fail("calibration.version", "must be >= 1 (0 or absent: latest)");
  out.database = Resolve(base, rd.OptionalString(c, "database"));
  return {};
}

Status ReadStream(const Reader& rd, const json& streams, const char* key,
                  const std::filesystem::path& base,
                  std::initializer_list<std::string_view> formats, StreamFile& out) {
  if (!streams.contains(key)) return {};
  const std::string path = std::string("streams.") + key;
  const json& s = streams[key];
  PROBECAL_TRY(rd.OnlyKnown(s, path, {"file", "format"}));
  auto f = rd.String(s, path, "file");
  if (!f) return std::unexpected(f.error());
  out.file = Resolve(base, *f);
  out.format = rd.OptionalString(s, "format");
  if (out.format.empty()) out.format = std::string(*formats.begin());
  bool known = false;
  std::string list;
  for (std::string_view k : formats) {
    known = known || k == out.format;
    list += (list.empty() ? "" : ", ") + std::string(k);
  }
  if (!known) return rd.Fail(path + ".format", "'" + out.format + "' is not one of: " + list);
  return {};
}

Status ReadProbeDaq(const Reader& rd, const json& streams, const std::filesystem::path& base,
                    ProbeDaqStream& out) {
  auto m = rd.Member(streams, "streams", "probe_daq");
  if (!m) return std::unexpected(m.error());
  const json& s = **m;
  PROBECAL_TRY(rd.OnlyKnown(s, "streams.probe_daq", {"file", "units", "transducers"}));
  auto f = rd.String(s, "streams.probe_daq", "file");
  if (!f) return std::unexpected(f.error());
  out.file = Resolve(base, *f);
  if (s.contains("units")) {
    auto u = rd.String(s, "streams.probe_daq", "units");
    if (!u) return std::unexpected(u.error());
    out.units = *u;
  }
  if (out.units != "Pa" && out.units != "V") {
    return rd.Fail("streams.probe_daq.units", "expected \"Pa\" or \"V\"");
  }
  if (s.contains("transducers")) {
    const json& t = s["transducers"];
    if (!t.is_array() || t.size() != 5) {
      return rd.Fail("streams.probe_daq.transducers",
                     "expected 5 objects {pa_per_volt, zero_offset_v} for P1..P5");
    }
    std::array<TransducerScale, 5> scales{};
    for (std::size_t i = 0; i < 5; ++i) {
      const std::string path = "streams.probe_daq.transducers[" + std::to_string(i) + "]";
      PROBECAL_TRY(rd.OnlyKnown(t[i], path, {"pa_per_volt", "zero_offset_v"}));
      auto k = rd.Number(t[i], path, "pa_per_volt");
      if (!k) return std::unexpected(k.error());
      scales[i].pa_per_volt = *k;
      PROBECAL_TRY(rd.Read(t[i], path, "zero_offset_v", scales[i].zero_offset_v));
    }
    out.transducers = scales;
  }
  return {};
}

Status ReadVector3(const Reader& rd, const json& doc, const char* key, std::array<double, 3>& out) {
  if (!doc.contains(key)) return {};
  auto v = rd.Numbers(doc, "", key);
  if (!v) return std::unexpected(v.error());
  if (v->size() != 3) return rd.Fail(key, "expected 3 numbers [x, y, z]");
  for (std::size_t i = 0; i < 3; ++i) out[i] = (*v)[i];
  return {};
}

Status ReadReferenceModel(const Reader& rd, const json& s, const std::string& path,
                          ReferenceModel& out) {
  if (!s.contains("reference")) return {};
  const std::string p = path + ".reference";
  const json& r = s["reference"];
  if (!r.is_object()) return rd.Fail(p, "expected an object");
  PROBECAL_TRY(rd.OnlyKnown(
      r, p, {"average", "time_constant_s", "max_time_constant_s", "pitot_behind_probe_m"}));
  PROBECAL_TRY(rd.Read(r, p, "pitot_behind_probe_m", out.pitot_behind_probe_m));
  if (!(std::abs(out.pitot_behind_probe_m) <= 5.0)) {
    return rd.Fail(p + ".pitot_behind_probe_m", "metres within +-5");
  }
  if (r.contains("average")) {
    const json& v = r["average"];
    if (v.is_number()) {
      auto n = rd.Number(r, p, "average");
      if (!n) return std::unexpected(n.error());
      if (!(*n > 0.0 && *n <= 10.0)) return rd.Fail(p + ".average", "seconds in (0, 10]");
      out.average = ReferenceModel::Average::kFixed;
      out.average_s = *n;
    } else {
      const std::string text = v.is_string() ? v.get<std::string>() : std::string();
      if (text == "auto") {
        out.average = ReferenceModel::Average::kAuto;
      } else if (text == "none") {
        out.average = ReferenceModel::Average::kNone;
      } else if (text == "since-previous-record") {
        out.average = ReferenceModel::Average::kSincePreviousRecord;
      } else {
        return rd.Fail(p + ".average",
                       "expected \"auto\", \"none\", \"since-previous-record\" or seconds");
      }
    }
  }
  if (r.contains("time_constant_s")) {
    const json& v = r["time_constant_s"];
    if (v.is_string() && v.get<std::string>() == "estimate") {
      out.time_constant_s.reset();
    } else {
      auto n = rd.Number(r, p, "time_constant_s");
      if (!n) return rd.Fail(p + ".time_constant_s", "expected seconds or \"estimate\"");
      if (!(*n >= 0.0 && *n <= 10.0)) return rd.Fail(p + ".time_constant_s", "seconds in [0, 10]");
      out.time_constant_s = *n;
    }
  }
  PROBECAL_TRY(rd.Read(r, p, "max_time_constant_s", out.max_time_constant_s));
  if (!(out.max_time_constant_s >= 0.0 && out.max_time_constant_s <= 10.0)) {
    return rd.Fail(p + ".max_time_constant_s", "seconds in [0, 10]");
  }
  return {};
}

constexpr double kMaxClockOffsetS = 1e10;

Status ReadStreamAlignment(const Reader& rd, const json& a, const char* key, StreamAlignment& out) {
  if (!a.contains(key)) return {};
  const std::string path = std::string("alignment.") + key;
  const json& s = a[key];
  if (std::string_view(key) == "probe_daq") {
    PROBECAL_TRY(rd.OnlyKnown(
        s, path, {"method", "offset_s", "drift_ppm", "guess_s", "reference", "wind_triangle"}));
    PROBECAL_TRY(ReadReferenceModel(rd, s, path, out.reference));
    PROBECAL_TRY(rd.Read(s, path, "wind_triangle", out.wind_triangle));
  } else {
    PROBECAL_TRY(rd.OnlyKnown(s, path, {"method", "offset_s", "drift_ppm", "guess_s"}));
  }
  if (s.contains("drift_ppm")) {
    auto d = rd.Number(s, path, "drift_ppm");
    if (!d) return std::unexpected(d.error());
    if (!(std::abs(*d) <= 1e4)) return rd.Fail(path + ".drift_ppm", "within +-10000 ppm");
    out.drift_ppm = *d;
  }
  const std::string method = rd.OptionalString(s, "method");
  if (method.empty() || method == "auto") {
    out.method = StreamAlignment::Method::kAuto;
  } else if (method == "correlate") {
    out.method = StreamAlignment::Method::kCorrelate;
  } else if (method == "utc") {
    out.method = StreamAlignment::Method::kUtc;
  } else if (method == "fixed") {
    out.method = StreamAlignment::Method::kFixed;
    auto o = rd.Number(s, path, "offset_s");
    if (!o) return std::unexpected(o.error());
    // A clock offset no logger has (a Unix time against a time since boot is ~1.7e9 s): the
    // field named, not "the records do not overlap" (issue 17).
    if (!(std::abs(*o) <= kMaxClockOffsetS)) {
      return rd.Fail(path + ".offset_s", "must lie within +-1e10 s");
    }
    out.offset_s = *o;
  } else {
    return rd.Fail(path + ".method", "expected auto, correlate, utc or fixed");
  }
  if (s.contains("guess_s")) {
    auto g = rd.Number(s, path, "guess_s");
    if (!g) return std::unexpected(g.error());
    if (!(std::abs(*g) <= kMaxClockOffsetS)) {
      return rd.Fail(path + ".guess_s", "must lie within +-1e10 s");
    }
    out.guess_s = *g;
  }
  return {};
}

Status ReadAlignment(const Reader& rd, const json& doc, AlignmentOptions& out) {
  if (!doc.contains("alignment")) return {};
  const json& a = doc["alignment"];
  PROBECAL_TRY(
      rd.OnlyKnown(a, "alignment",
                   {"max_lag_s", "min_correlation", "max_ambiguity", "gps_record_latency_s",
                    "clock_drift_prior_ppm", "probe_daq", "ins", "ptu"}));
  PROBECAL_TRY(rd.Read(a, "alignment", "clock_drift_prior_ppm", out.clock_drift_prior_ppm));
  if (!(out.clock_drift_prior_ppm >= 0.0 && out.clock_drift_prior_ppm <= 1e4)) {
    return rd.Fail("alignment.clock_drift_prior_ppm", "ppm in [0, 10000]");
  }
  PROBECAL_TRY(rd.Read(a, "alignment", "max_lag_s", out.max_lag_s));
  PROBECAL_TRY(rd.Read(a, "alignment", "gps_record_latency_s", out.gps_record_latency_s));
  if (!(out.gps_record_latency_s >= 0.0 && out.gps_record_latency_s <= 2.0)) {
    return rd.Fail("alignment.gps_record_latency_s", "seconds in [0, 2]");
  }
  PROBECAL_TRY(rd.Read(a, "alignment", "min_correlation", out.min_correlation));
  PROBECAL_TRY(rd.Read(a, "alignment", "max_ambiguity", out.max_ambiguity));
  PROBECAL_TRY(ReadStreamAlignment(rd, a, "probe_daq", out.probe_daq));
  PROBECAL_TRY(ReadStreamAlignment(rd, a, "ins", out.ins));
  PROBECAL_TRY(ReadStreamAlignment(rd, a, "ptu", out.ptu));
  return {};
}

Status ReadMounting(const Reader& rd, const json& doc, std::array<double, 3>& out) {
  if (!doc.contains("probe_mounting_deg")) return {};
  const json& m = doc["probe_mounting_deg"];
  PROBECAL_TRY(rd.OnlyKnown(m, "probe_mounting_deg", {"roll", "pitch", "yaw"}));
  PROBECAL_TRY(rd.Read(m, "probe_mounting_deg", "roll", out[0]));
  PROBECAL_TRY(rd.Read(m, "probe_mounting_deg", "pitch", out[1]));
  PROBECAL_TRY(rd.Read(m, "probe_mounting_deg", "yaw", out[2]));
  return {};
}

Status ReadSite(const Reader& rd, const json& doc, FlightSite& out) {
  if (!doc.contains("site")) return {};
  const json& s = doc["site"];
  PROBECAL_TRY(
      rd.OnlyKnown(s, "site", {"ground_altitude_m", "reference_height_m", "geoid_undulation_m"}));
  for (auto [key, slot] : {std::pair{"ground_altitude_m", &out.ground_altitude_m},
                           std::pair{"reference_height_m", &out.reference_height_m},
                           std::pair{"geoid_undulation_m", &out.geoid_undulation_m}}) {
    if (!s.contains(key)) continue;
    double v = 0.0;
    PROBECAL_TRY(rd.Read(s, "site", key, v));
    *slot = v;
  }
  return {};
}

}  // namespace

Status FlightConfig::Validate() const {
  const auto fail = [this](const std::string& what) -> Status {
    return std::unexpected(Error{ErrorCode::kInvalidArgument, what, source.string(), 0, -1});
  };
  if (probe_daq.file.empty()) return fail("streams.probe_daq: a probe DAQ file is required");
  if (!ins.present()) return fail("streams.ins: an INS file is required");
  if (!autopilot.present()) return fail("streams.autopilot: an autopilot log is required");
  if (probe_daq.units == "V" && !probe_daq.transducers) {
    return fail("streams.probe_daq.transducers: units \"V\" need the transducer map");
  }
  if (probe_daq.transducers) {
    for (const TransducerScale& t : *probe_daq.transducers) {
      if (!std::isfinite(t.pa_per_volt) || t.pa_per_volt == 0.0 ||
          !std::isfinite(t.zero_offset_v)) {
        return fail("streams.probe_daq.transducers: pa_per_volt must be finite and non-zero");
      }
    }
  }
  if (time_reference != "autopilot") {
    return fail("time_reference: only \"autopilot\" is supported (its GPS ties it to UTC)");
  }
  if (!(output_rate_hz >= 1.0 && output_rate_hz <= 1000.0)) {
    return fail("output_rate_hz: must be within 1..1000 Hz");
  }
  for (double v : lever_arm_m) {
    if (!std::isfinite(v) || std::abs(v) > 10.0) return fail("lever_arm_m: |component| <= 10 m");
  }
  for (double v : probe_mounting_deg) {
    if (!std::isfinite(v) || std::abs(v) > 45.0) {
      return fail("probe_mounting_deg: each angle within +-45 deg");
    }
  }
  if (!(alignment.max_lag_s > 0.0 && alignment.max_lag_s <= 3600.0)) {
    return fail("alignment.max_lag_s: must be within (0, 3600] s");
  }
  if (!(alignment.min_correlation > 0.0 && alignment.min_correlation < 1.0)) {
    return fail("alignment.min_correlation: must be within (0, 1)");
  }
  if (!(alignment.max_ambiguity > 0.0 && alignment.max_ambiguity <= 1.0)) {
    return fail("alignment.max_ambiguity: must be within (0, 1]");
  }
  if (time_window_s && !((*time_window_s)[0] < (*time_window_s)[1])) {
    return fail("time_window_s: expected [start, end] with start < end");
  }
  if (site.ground_altitude_m &&
      !(*site.ground_altitude_m >= -500.0 && *site.ground_altitude_m <= 9000.0)) {
    return fail("site.ground_altitude_m: metres above the WGS-84 ellipsoid within -500..9000");
  }
  if (site.reference_height_m &&
      !(*site.reference_height_m >= 0.0 && *site.reference_height_m <= 1000.0)) {
    return fail("site.reference_height_m: metres above ground within 0..1000");
  }
  if (site.geoid_undulation_m &&
      !(*site.geoid_undulation_m >= -120.0 && *site.geoid_undulation_m <= 100.0)) {
    return fail("site.geoid_undulation_m: the geoid above the ellipsoid, -120..100 m on Earth");
  }
  return {};
}

Result<FlightConfig> ParseFlightConfig(std::string_view bytes,
                                       const std::filesystem::path& source) {
  const Reader rd{source.string()};
  auto parsed =
      rd.ParseDocument(bytes, kFlightConfigSchema, kFlightConfigVersion, "flight configuration");
  if (!parsed) return std::unexpected(parsed.error());
  const json& doc = *parsed;
  PROBECAL_TRY(
      rd.OnlyKnown(doc, "",
                   {"schema", "schema_version", "flight_id", "platform_name", "calibration",
                    "streams", "time_reference", "lever_arm_m", "probe_mounting_deg",
                    "output_rate_hz", "alignment", "time_window_s", "site", "truth", "comment"}));
  const std::filesystem::path base = source.parent_path();
  FlightConfig c;
  c.source = source;
  c.flight_id = rd.OptionalString(doc, "flight_id");
  c.platform_name = rd.OptionalString(doc, "platform_name");
  PROBECAL_TRY(ReadCalibration(rd, doc, base, c.calibration));
  auto streams = rd.Member(doc, "", "streams");
  if (!streams) return std::unexpected(streams.error());
  PROBECAL_TRY(
      rd.OnlyKnown(**streams, "streams", {"probe_daq", "ins", "autopilot", "ptu", "sonic"}));
  PROBECAL_TRY(ReadProbeDaq(rd, **streams, base, c.probe_daq));
  PROBECAL_TRY(ReadStream(rd, **streams, "ins", base, {"vn300"}, c.ins));
  PROBECAL_TRY(ReadStream(rd, **streams, "autopilot", base, {"dataflash", "ulog"}, c.autopilot));
  PROBECAL_TRY(ReadStream(rd, **streams, "ptu", base, {"imet-xq"}, c.ptu));
  PROBECAL_TRY(ReadStream(rd, **streams, "sonic", base, {"sonic"}, c.sonic));
  if (doc.contains("time_reference")) {
    auto t = rd.String(doc, "", "time_reference");
    if (!t) return std::unexpected(t.error());
    c.time_reference = *t;
  }
  PROBECAL_TRY(ReadVector3(rd, doc, "lever_arm_m", c.lever_arm_m));
  PROBECAL_TRY(ReadMounting(rd, doc, c.probe_mounting_deg));
  PROBECAL_TRY(rd.Read(doc, "", "output_rate_hz", c.output_rate_hz));
  PROBECAL_TRY(ReadAlignment(rd, doc, c.alignment));
  if (doc.contains("time_window_s")) {
    auto w = rd.Numbers(doc, "", "time_window_s");
    if (!w) return std::unexpected(w.error());
    if (w->size() != 2) return rd.Fail("time_window_s", "expected [start, end]");
    c.time_window_s = std::array<double, 2>{(*w)[0], (*w)[1]};
  }
  PROBECAL_TRY(ReadSite(rd, doc, c.site));
  c.truth = Resolve(base, rd.OptionalString(doc, "truth"));
  PROBECAL_TRY(c.Validate());
  return c;
}

Result<FlightConfig> ReadFlightConfig(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path, kMaxJsonDocumentBytes);
  if (!bytes) return std::unexpected(bytes.error());
  auto config = ParseFlightConfig(*bytes, path);
  // The truth is read only for --json's comparison; a missing one is still a bad config.
  std::error_code ec;
  if (config && !config->truth.empty() && !std::filesystem::is_regular_file(config->truth, ec)) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                 "truth: no such file " + config->truth.string(), path.string(), 0,
                                 -1});
  }
  return config;
}

}  // namespace probecal::flight
