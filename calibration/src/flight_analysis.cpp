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

void Evidence(const flight::WindSeries& wind, const FlightAnalysisOptions& o, double rate_hz,
              signal::Spectrum& spectrum, std::vector<bias::ProfileBin>& profile,
              std::vector<std::string>& notes, const char* which) {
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
  auto p = bias::AltitudeProfile(wind, o.profile_bin_m);
  if (p) {
    profile = std::move(*p);
  } else {
    notes.push_back(std::string(which) + " profile: " + p.error().message);
  }
}

}  // namespace

Status FlightAnalysisOptions::Validate() const {
  if (!(profile_bin_m > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "flight analysis: profile bin must be > 0 m");
  }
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
  Evidence(a.before, options, rate, a.spectrum_before, a.profile_before, a.notes, "before");
  if (options.correct) {
    auto summary = bias::EstimateBiases(a.config, a.aligned, calibration, options.bias, progress);
    if (!summary) return std::unexpected(summary.error());
    auto after = flight::ComputeFlightWind(a.config, a.aligned, calibration, summary->parameters);
    if (!after) return std::unexpected(after.error());
    a.correction = std::move(*summary);
    a.after = std::move(after->wind);
    Evidence(*a.after, options, rate, a.spectrum_after, a.profile_after, a.notes, "after");
  }
  if (a.reference) {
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
