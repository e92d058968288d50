#include "probecal/calibration/flight_analysis.hpp"

#include <cmath>

#include "probecal/calibration/probe_store.hpp"

namespace probecal::calibration {
namespace {

// Horizontal speed with the gaps (NaN) filled by the neighbours, for the spectra.
std::vector<double> FilledSpeed(const flight::WindSeries& w) {
  std::vector<double> s = w.speed;
  double last = 0.0;
  bool seen = false;
  for (double& v : s) {
    if (std::isfinite(v)) {
      last = v, seen = true;
    } else if (seen) {
      v = last;
    }
  }
  for (double& v : s) {
    if (!std::isfinite(v)) v = 0.0;
  }
  return s;
}

void SpeedSpectrum(const flight::WindSeries& wind, const FlightAnalysisOptions& o, double rate_hz,
                   signal::Spectrum& spectrum, std::vector<std::string>& notes, const char* which) {
  signal::WelchOptions welch;
  welch.segment_length = std::min<std::size_t>(o.spectrum_segment, wind.size() / 4);
  if (welch.segment_length >= 64) {
    auto psd = signal::WelchPsd(FilledSpeed(wind), rate_hz, welch);
    if (psd) {
      auto binned = signal::LogBinSpectrum(*psd, 20);
      if (binned) spectrum = std::move(*binned);
    }
  } else {
    notes.push_back(std::string(which) + ": flight too short for a spectrum");
  }
}

// The levels' wind as the profile plots show it; no levels (or a level's statistics failing)
// leave the profile empty with a note.
std::vector<profile::LevelWind> LevelWinds(const flight::WindSeries& wind, double rate_hz,
                                           const std::vector<profile::Level>& levels,
                                           std::vector<std::string>& notes, const char* which) {
  std::vector<profile::LevelWind> out;
  if (levels.empty()) return out;
  auto p = profile::ComputeFlightProfile(wind, rate_hz, levels);
  if (!p) {
    notes.push_back(std::string(which) + " profile: " + p.error().message);
    return out;
  }
  for (const auto& l : p->levels) out.push_back(profile::SummariseLevelWind(wind, l));
  return out;
}

// The datum of the height axis and its label; MSL without the geoid's undulation is an error.
Status HeightAxis(const flight::FlightConfig& c, HeightDatum datum, FlightAnalysis& a) {
  if (datum == HeightDatum::kGround && c.site.ground_altitude_m) {
    a.height_datum_m = *c.site.ground_altitude_m;
    a.height_label = "height above ground (m)";
    return {};
  }
  if (datum == HeightDatum::kMsl) {
    if (!c.site.geoid_undulation_m) {
      return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                   "site.geoid_undulation_m: heights above MSL need the geoid's "
                                   "undulation at the site (N, EGM96/EGM2008)",
                                   c.source.string(), 0, -1});
    }
    a.height_datum_m = *c.site.geoid_undulation_m;
    a.height_label = "height above MSL (m)";
    return {};
  }
  a.height_datum_m = 0.0;
  a.height_label = "height above the WGS-84 ellipsoid (m)";
  if (datum == HeightDatum::kGround) {
    a.notes.emplace_back(
        "heights are above the WGS-84 ellipsoid (the INS's datum): give site.ground_altitude_m "
        "in the flight configuration for heights above ground");
  }
  return {};
}

// The sonic's mean wind and spread over the flight's time span, at its height when known.
void ReferenceAtItsHeight(const flight::FlightConfig& c, const flight::SonicSeries& sonic,
                          const flight::WindSeries& wind, FlightAnalysis& a) {
  if (wind.size() < 2) return;
  // The sonic during the flight as one interval of the ground reference's statistics.
  const double t0 = wind.time_unix_s.front(), t1 = wind.time_unix_s.back();
  flight::SonicSeries during;
  for (std::size_t i = 0; i < sonic.size(); ++i) {
    if (sonic.time_unix_s[i] < t0 || sonic.time_unix_s[i] > t1) continue;
    during.time_unix_s.push_back(sonic.time_unix_s[i]);
    during.u.push_back(sonic.u[i]), during.v.push_back(sonic.v[i]), during.w.push_back(sonic.w[i]);
  }
  auto interval = profile::ReferenceIntervals(during, t1 - t0 + 1.0);
  if (!interval) {
    a.notes.push_back("ground reference during the flight: " + interval.error().message);
    return;
  }
  const profile::ReferenceInterval& i = interval->front();
  FlightAnalysis::ReferenceWind r;
  r.speed_mps = i.speed_mps;
  r.from_direction_deg = i.from_direction_deg;
  const profile::WindSpread spread = profile::SpreadOf(i.stress, i.speed_mps);
  r.speed_sd_mps = spread.speed_sd_mps;
  r.direction_sd_deg = spread.direction_sd_deg;
  if (c.site.reference_height_m && c.site.ground_altitude_m) {
    r.height_m = *c.site.ground_altitude_m + *c.site.reference_height_m - a.height_datum_m;
  } else {
    a.notes.emplace_back(
        "ground reference: its height is not known (site.reference_height_m and "
        "site.ground_altitude_m), so the profiles do not show it");
  }
  a.reference_wind = r;
}

}  // namespace

Status FlightAnalysisOptions::Validate() const {
  if (!(reference_average_s >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "flight analysis: reference average >= 0 s");
  }
  return {};
}

Result<ResolvedCalibration> ResolveFlightCalibration(
    const flight::FlightConfig& config, const std::filesystem::path& default_database) {
  ResolvedCalibration r;
  const flight::CalibrationSource& c = config.calibration;
  if (!c.FromDatabase()) {
    auto doc = ReadCalibrationFile(c.file);
    if (!doc) return std::unexpected(doc.error());
    r.document = std::move(*doc);
    r.probe_name = r.document.calibration.probe.serial;
    r.version = "file";
    r.source = c.file.string();
    return r;
  }
  auto store = ProbeStore::Open(c.database.empty() ? default_database : c.database,
                                ProbeStore::Access::kExisting);
  if (!store) return std::unexpected(store.error());
  auto probe = store->FindProbe(c.probe);
  if (!probe) return std::unexpected(probe.error().At(config.source.string()));
  std::optional<int> version;
  if (c.version > 0) version = c.version;
  auto record = store->GetCalibration(probe->id, version);
  if (!record) return std::unexpected(record.error());
  const std::string where =
      store->path().string() + "#" + c.probe + "/v" + std::to_string(record->version);
  auto doc = ParseCalibrationJson(record->document_json, where);
  if (!doc) return std::unexpected(doc.error());
  r.document = std::move(*doc);
  r.probe_name = c.probe;
  r.version = std::to_string(record->version);
  r.source = "database:" + where;
  return r;
}

Result<FlightAnalysis> AnalyseFlight(const std::filesystem::path& config_path,
                                     const FlightAnalysisOptions& options,
                                     const ProgressCallback& progress) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  FlightAnalysis a;
  auto config = flight::ReadFlightConfig(config_path);
  if (!config) return std::unexpected(config.error());
  a.config = std::move(*config);
  auto cal = ResolveFlightCalibration(a.config, options.default_database);
  if (!cal) return std::unexpected(cal.error());
  a.calibration = std::move(*cal);
  const ProbeCalibration& calibration = a.calibration.document.calibration;
  auto streams = flight::LoadFlightStreams(a.config, progress);
  if (!streams) return std::unexpected(streams.error());
  auto aligned = flight::AlignFlight(a.config, *streams, calibration, progress);
  if (!aligned) return std::unexpected(aligned.error());
  a.aligned = std::move(*aligned);
  a.reference = streams->sonic;
  auto before = flight::ComputeFlightWind(a.config, a.aligned, calibration, {});
  if (!before) return std::unexpected(before.error());
  a.before = std::move(before->wind);
  const double rate = a.aligned.output_rate_hz;
  SpeedSpectrum(a.before, options, rate, a.spectrum_before, a.notes, "before");
  if (auto ok = HeightAxis(a.config, options.height_datum, a); !ok) {
    return std::unexpected(ok.error());
  }
  std::vector<profile::Level> levels;
  if (a.before.size() > 0) {
    auto found = profile::FindLevels(a.before.time_unix_s, a.before.altitude_m);
    if (found) {
      levels = std::move(*found);
    } else {
      a.notes.push_back("profile: " + found.error().message);
    }
  }
  a.profile_before = LevelWinds(a.before, rate, levels, a.notes, "before");
  if (options.correct) {
    auto summary = bias::EstimateBiases(a.config, a.aligned, calibration, options.bias, progress);
    if (!summary) return std::unexpected(summary.error());
    auto after = flight::ComputeFlightWind(a.config, a.aligned, calibration, summary->parameters);
    if (!after) return std::unexpected(after.error());
    a.correction = std::move(*summary);
    a.after = std::move(after->wind);
    SpeedSpectrum(*a.after, options, rate, a.spectrum_after, a.notes, "after");
    a.profile_after = LevelWinds(*a.after, rate, levels, a.notes, "after");
  }
  if (a.reference) {
    ReferenceAtItsHeight(a.config, *a.reference, a.before, a);
    auto b = bias::CompareWithReference(a.before, *a.reference, options.reference_average_s);
    if (b) {
      a.reference_before = *b;
    } else {
      a.notes.push_back("reference comparison: " + b.error().message);
    }
    if (a.after) {
      auto c = bias::CompareWithReference(*a.after, *a.reference, options.reference_average_s);
      if (c) a.reference_after = *c;
    }
  }
  return a;
}

}  // namespace probecal::calibration
