// probecal flight correct: FLIGHT.json -> aligned streams -> the in-flight bias correction of
// paper 000 (bias/bias_correction.hpp) -> the corrected wind (NetCDF, CSV) and, with --json, one
// object with the biases and their uncertainties (covariance, spread over disjoint parts, dt's
// systematic part), the objective before and after, the orbit peak's drop, the segment, the
// method, the evaluations and the time of the correction itself; the reference comparison,
// profiles and Monte Carlo wind uncertainty (flight_evidence.hpp), --evidence DIR the series.
#include <QCommandLineParser>
#include <cmath>

#include <cstdio>

#include "cli_support.hpp"
#include "flight_evidence.hpp"
#include "flight_support.hpp"
#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/bias/comparison.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/flight/truth_check.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

constexpr const char* kCommand = "flight correct";

Result<std::optional<std::array<double, 2>>> ParseSegment(const QString& text) {
  if (text.isEmpty() || text == QStringLiteral("auto")) return std::nullopt;
  const QStringList parts = text.split(QLatin1Char(':'));
  bool a = false, b = false;
  if (parts.size() == 2) {
    const double t0 = parts[0].toDouble(&a), t1 = parts[1].toDouble(&b);
    if (a && b) return std::array<double, 2>{t0, t1};
  }
  return MakeError(ErrorCode::kInvalidArgument,
                   "--segment wants T0:T1 (seconds from the flight's first sample) or auto, not '" +
                       text.toStdString() + "'");
}

nlohmann::json ParametersJson(const std::array<double, bias::kParameters>& v) {
  return {{"delta_theta_deg", Num(v[bias::kDeltaTheta])},
          {"delta_phi_deg", Num(v[bias::kDeltaPhi])},
          {"delta_gamma_deg", Num(v[bias::kDeltaGamma])},
          {"zeta", Num(v[bias::kZeta])},
          {"delta_t_s", Num(v[bias::kDeltaT])}};
}

nlohmann::json SummaryJson(const bias::BiasCorrectionSummary& s) {
  const auto& p = s.parameters;
  nlohmann::json j = {{"delta_theta_deg", p.delta_theta_deg},
                      {"delta_phi_deg", p.delta_phi_deg},
                      {"delta_gamma_deg", p.delta_gamma_deg},
                      {"zeta", p.zeta},
                      {"delta_t_s", p.delta_t_s},
                      {"objective", s.objective},
                      {"objective_before", Num(s.objective_before)},
                      {"objective_after", Num(s.objective_after)},
                      {"mean_w_before_mps", Num(s.mean_w_before)},
                      {"mean_w_after_mps", Num(s.mean_w_after)},
                      {"conditioning_axis", s.conditioning_axis},
                      {"segment",
                       {{"t0_s", s.segment.t0_s},
                        {"t1_s", s.segment.t1_s},
                        {"reason", s.segment.reason},
                        {"direction_changes", s.segment.direction_changes}}},
                      {"method", s.method},
                      {"iterations", s.iterations},
                      {"elapsed_s", s.elapsed_s},
                      {"warnings", s.warnings},
                      {"notes", s.notes}};
  if (s.sigma) j["sigma"] = ParametersJson(*s.sigma);
  if (s.sigma_segments) {
    j["sigma_segments"] = ParametersJson(*s.sigma_segments);
    nlohmann::json parts = nlohmann::json::array();
    for (const auto& part : s.part_parameters) {
      parts.push_back(ParametersJson(bias::ToArray(part)));
    }
    j["parts"] = parts;
  }
  // Issue 24: what was applied and why not; the estimate with every parameter free.
  static const char* kNames[] = {"delta_theta_deg", "delta_phi_deg", "delta_gamma_deg", "zeta",
                                 "delta_t_s"};
  nlohmann::json decisions = nlohmann::json::object();
  for (int k = 0; k < bias::kParameters; ++k) {
    const bias::ParameterDecision& d = s.decisions[static_cast<std::size_t>(k)];
    decisions[kNames[k]] = {{"applied", d.applied},
                            {"reason", d.applied ? "determined and significant" : d.reason},
                            {"estimate", Num(d.estimate)},
                            {"sigma", Num(d.sigma)},
                            {"significance", Num(d.significance)}};
  }
  j["decisions"] = decisions;
  j["estimated"] = ParametersJson(bias::ToArray(s.estimated));
  j["delta_t_systematic_s"] = s.dt_systematic_s;
  if (std::isfinite(s.dt_scan_sigma_s)) j["delta_t_scan_sigma_s"] = s.dt_scan_sigma_s;
  j["calibration_floor"] = ParametersJson(s.calibration_floor);
  j["uncertainty"] = ParametersJson(bias::Uncertainty(s));
  if (s.orbit_peak) {
    const auto& o = *s.orbit_peak;
    j["orbit_peak"] = {{"orbit_frequency_hz", o.orbit_frequency_hz},
                       {"resolution_hz", o.resolution_hz},
                       {"before_db", o.before_db},
                       {"after_db", o.after_db},
                       {"drop_db", o.drop_db},
                       {"harmonic_drop_db", o.harmonic_drop_db}};
  }
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& st : s.stages) {
    stages.push_back({{"name", st.name},
                      {"objective", st.objective},
                      {"evaluations", st.evaluations},
                      {"before", Num(st.before)},
                      {"after", Num(st.after)}});
  }
  j["stages"] = stages;
  return j;
}

}  // namespace

int RunFlightCorrect(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("In-flight bias correction (paper 000)."));
  parser.addOption({QStringLiteral("config"), QStringLiteral("Flight configuration."),
                    QStringLiteral("FLIGHT.json")});
  parser.addOption({QStringLiteral("segment"),
                    QStringLiteral("Calibration segment T0:T1 (s from the first sample) or auto."),
                    QStringLiteral("T0:T1|auto"), QStringLiteral("auto")});
  parser.addOption({QStringLiteral("method"), QStringLiteral("staged (default), joint or paper."),
                    QStringLiteral("METHOD"), QStringLiteral("staged")});
  parser.addOption({QStringLiteral("objective"),
                    QStringLiteral("conditioned (Eq. 14, default) or variance (Eq. 15)."),
                    QStringLiteral("OBJECTIVE"), QStringLiteral("conditioned")});
  parser.addOption(
      {QStringLiteral("spread"),
       QStringLiteral("Also correct N disjoint parts of the segment; their spread is a "
                      "second uncertainty (0: off)."),
       QStringLiteral("N"), QStringLiteral("3")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Corrected wind, NetCDF."),
                    QStringLiteral("OUT.nc")});
  parser.addOption(
      {QStringLiteral("csv"), QStringLiteral("Corrected wind, CSV."), QStringLiteral("OUT.csv")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print a JSON report on stdout.")});
  parser.addOption(
      {QStringLiteral("evidence"),
       QStringLiteral("Write the series behind the evidence into DIR: wind and yaw before and "
                      "after, spectra of the horizontal speed, altitude profiles (CSV)."),
       QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("monte-carlo"),
                    QStringLiteral("Wind uncertainty from N Monte Carlo draws (INS accuracy, "
                                   "calibration, the biases' uncertainty); 0: off."),
                    QStringLiteral("N"), QStringLiteral("0")});
  parser.addOption({QStringLiteral("profile-bin"),
                    QStringLiteral("Altitude bin of the profiles, m."), QStringLiteral("M"),
                    QStringLiteral("10")});
  parser.addOption({QStringLiteral("reference-average"),
                    QStringLiteral("Block length of the means compared with the ground "
                                   "reference, s (0: every reference sample)."),
                    QStringLiteral("S"), QStringLiteral("60")});
  parser.addOption({QStringLiteral("store"),
                    QStringLiteral("Store the biases found in the library as a record of the "
                                   "aircraft (flight process --biases-from applies it).")});
  parser.addOption({QStringLiteral("aircraft"),
                    QStringLiteral("The aircraft --store files the record under (default: the "
                                   "flight's platform_name)."),
                    QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("progress"),
                    QStringLiteral("Progress line on stderr even when it is not a terminal.")});
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  const QString config_path = parser.value(QStringLiteral("config"));
  if (config_path.isEmpty()) return FailUsage(kCommand, QStringLiteral("--config is required"));
  bias::BiasCorrectionOptions options;
  auto segment = ParseSegment(parser.value(QStringLiteral("segment")));
  if (!segment) return Fail(kCommand, segment.error());
  options.segment_s = *segment;
  auto method = bias::ParseBiasMethod(parser.value(QStringLiteral("method")).toStdString());
  if (!method) return Fail(kCommand, method.error());
  options.method = *method;
  auto objective =
      bias::ParseBiasObjective(parser.value(QStringLiteral("objective")).toStdString());
  if (!objective) return Fail(kCommand, objective.error());
  options.objective = *objective;
  bool spread_ok = false;
  options.spread_parts = parser.value(QStringLiteral("spread")).toInt(&spread_ok);
  if (!spread_ok || options.spread_parts < 0) {
    return FailUsage(kCommand, QStringLiteral("--spread wants a count >= 0"));
  }
  if (auto ok = options.Validate(); !ok) return Fail(kCommand, ok.error());
  bool mc_ok = false, bin_ok = false, avg_ok = false;
  const int draws = parser.value(QStringLiteral("monte-carlo")).toInt(&mc_ok);
  const double bin_m = parser.value(QStringLiteral("profile-bin")).toDouble(&bin_ok);
  const double average_s = parser.value(QStringLiteral("reference-average")).toDouble(&avg_ok);
  if (!mc_ok || (draws != 0 && draws < 10)) {
    return FailUsage(kCommand, QStringLiteral("--monte-carlo wants 0 or a count >= 10"));
  }
  if (!bin_ok || !(bin_m > 0.0)) return FailUsage(kCommand, QStringLiteral("--profile-bin > 0"));
  if (!avg_ok || !(average_s >= 0.0)) {
    return FailUsage(kCommand, QStringLiteral("--reference-average >= 0"));
  }

  auto config = flight::ReadFlightConfig(PathBytes(config_path));
  if (!config) return Fail(kCommand, config.error());
  // Every output is checked, and the library opened, before anything is written: a run that
  // fails leaves no output behind (issue 17).
  for (const QString& name : {QStringLiteral("output"), QStringLiteral("csv")}) {
    if (int rc = RefuseOutput(kCommand, PathValue(parser, name), FlightInputs(*config)); rc) {
      return rc;
    }
  }
  if (const std::string dir = PathValue(parser, QStringLiteral("evidence")); !dir.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
      return Fail(kCommand, Error{ErrorCode::kInvalidArgument,
                                  "--evidence: exists and is not a folder", dir, 0, -1});
    }
  }
  std::optional<calibration::ProbeStore> library;
  if (parser.isSet(QStringLiteral("store"))) {
    auto store = OpenStore(parser, calibration::ProbeStore::Access::kCreate);
    if (!store) return Fail(kCommand, store.error());
    library.emplace(std::move(*store));
  }
  auto cal = ResolveCalibration(*config, parser);
  if (!cal) return Fail(kCommand, cal.error());
  const auto progress = StderrProgress(parser.isSet(QStringLiteral("progress")));
  auto streams = flight::LoadFlightStreams(*config, progress);
  if (!streams) return Fail(kCommand, streams.error());
  auto aligned = flight::AlignFlight(*config, *streams, cal->document.calibration, progress);
  if (!aligned) return Fail(kCommand, aligned.error());
  auto summary =
      bias::EstimateBiases(*config, *aligned, cal->document.calibration, options, progress);
  if (!summary) return Fail(kCommand, summary.error().At(config_path.toStdString()));
  auto corrected =
      flight::ComputeFlightWind(*config, *aligned, cal->document.calibration, summary->parameters);
  if (!corrected) return Fail(kCommand, corrected.error());
  auto uncorrected = flight::ComputeFlightWind(*config, *aligned, cal->document.calibration, {});
  if (!uncorrected) return Fail(kCommand, uncorrected.error());
  std::optional<bias::WindUncertainty> uncertainty;
  if (draws > 0) {
    bias::WindUncertaintyOptions mo;
    mo.draws = draws;
    auto u = bias::MonteCarloWindUncertainty(*config, *aligned, cal->document.calibration,
                                             summary->parameters, bias::Uncertainty(*summary), mo,
                                             progress);
    if (!u) return Fail(kCommand, u.error());
    uncertainty = std::move(*u);
  }
  EvidenceInput evidence;
  evidence.before = &uncorrected->wind;
  evidence.after = &corrected->wind;
  evidence.reference = streams->sonic ? &*streams->sonic : nullptr;
  evidence.uncertainty = uncertainty ? &*uncertainty : nullptr;
  evidence.output_rate_hz = aligned->output_rate_hz;
  evidence.profile_bin_m = bin_m;
  evidence.reference_average_s = average_s;
  if (summary->orbit_peak) evidence.orbit_frequency_hz = summary->orbit_peak->orbit_frequency_hz;
  const QString evidence_dir = parser.value(QStringLiteral("evidence"));

  const QString out_path = parser.value(QStringLiteral("output"));
  if (!out_path.isEmpty()) {
    const auto& p = summary->parameters;
    char text[200];
    std::snprintf(text, sizeof text,
                  "bias correction (paper 000 %s): dtheta %.3f deg; dphi %.3f deg; dgamma %.3f "
                  "deg; zeta %.5f; dt %.4f s",
                  summary->method.c_str(), p.delta_theta_deg, p.delta_phi_deg, p.delta_gamma_deg,
                  p.zeta, p.delta_t_s);
    const flight::WindProvenance prov = MakeProvenance(*config, *cal, arguments, {text});
    if (auto ok = WriteWindFiles(PathBytes(out_path), PathValue(parser, QStringLiteral("csv")),
                                 corrected->wind, prov);
        !ok) {
      return Fail(kCommand, ok.error(), kExitFailure);
    }
  }
  if (!evidence_dir.isEmpty()) {
    if (auto ok = WriteEvidenceFiles(PathBytes(evidence_dir), evidence); !ok) {
      return Fail(kCommand, ok.error(), kExitFailure);
    }
  }
  std::optional<calibration::AircraftBiasRecord> stored;
  if (library) {
    calibration::ProbeStore* store = &*library;
    calibration::AircraftBiasRecord r;
    r.aircraft = parser.isSet(QStringLiteral("aircraft"))
                     ? parser.value(QStringLiteral("aircraft")).toStdString()
                     : config->platform_name;
    r.flight_id = config->flight_id;
    r.method = summary->method;
    r.objective = summary->objective;
    r.segment_t0_s = summary->segment.t0_s;
    r.segment_t1_s = summary->segment.t1_s;
    const auto& p = summary->parameters;
    r.delta_theta_deg = p.delta_theta_deg;
    r.delta_phi_deg = p.delta_phi_deg;
    r.delta_gamma_deg = p.delta_gamma_deg;
    r.zeta = p.zeta;
    r.delta_t_s = p.delta_t_s;
    r.uncertainty = bias::Uncertainty(*summary);
    r.probe_name = cal->probe_name;
    r.calibration_version = cal->version;
    auto added = store->AddAircraftBias(r);
    if (!added) return Fail(kCommand, added.error(), kExitFailure);
    stored = *added;
  }
  if (parser.isSet(QStringLiteral("json"))) {
    nlohmann::json j = SummaryJson(*summary);
    j.update(EvidenceJson(evidence));
    // The clocks delta_t_s is relative to (the probe's offset already holds any lag the
    // alignment found).
    j["clock_offsets"] = ClockOffsetsJson(*aligned);
    j["alignment_warnings"] = aligned->warnings;
    if (stored) j["stored_record"] = {{"aircraft", stored->aircraft}, {"id", stored->id}};
    j["config"] = config_path.toStdString();
    if (!out_path.isEmpty()) j["output"] = out_path.toStdString();
    if (!config->truth.empty()) {
      auto bytes = ReadFileBytes(config->truth);
      if (!bytes) return Fail(kCommand, bytes.error());
      auto truth = sim::ReadTruthCsv(*bytes);
      if (!truth) return Fail(kCommand, truth.error().At(config->truth.string()));
      auto cmp = flight::CompareWithTruth(corrected->wind, *aligned, *truth, 8.0);
      if (!cmp) return Fail(kCommand, cmp.error());
      j["truth"] = {{"rmse_east_mps", cmp->east.rmse},
                    {"rmse_north_mps", cmp->north.rmse},
                    {"rmse_up_mps", cmp->up.rmse},
                    {"injected",
                     {{"delta_theta_deg", truth->biases.dtheta_deg},
                      {"delta_phi_deg", truth->biases.dphi_deg},
                      {"delta_gamma_deg", truth->biases.dgamma_deg},
                      {"zeta", truth->biases.zeta},
                      {"delta_t_s", truth->biases.dt_s}}}};
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    const auto& p = summary->parameters;
    std::printf("flight %s: bias correction (%s, %s) on %.1f-%.1f s\n", config->flight_id.c_str(),
                summary->method.c_str(), summary->objective.c_str(), summary->segment.t0_s,
                summary->segment.t1_s);
    std::printf("  dtheta %+.3f deg  dphi %+.3f deg  dgamma %+.3f deg  zeta %.5f  dt %+.4f s\n",
                p.delta_theta_deg, p.delta_phi_deg, p.delta_gamma_deg, p.zeta, p.delta_t_s);
    const auto u = bias::Uncertainty(*summary);
    std::printf("  +-     %.3f deg        %.3f deg         %.3f deg        %.5f     %.4f s\n",
                u[bias::kDeltaTheta], u[bias::kDeltaPhi], u[bias::kDeltaGamma], u[bias::kZeta],
                u[bias::kDeltaT]);
    if (summary->orbit_peak) {
      std::printf("  orbit %.4f Hz: wind speed peak %.1f -> %.1f dB (drop %.1f dB)\n",
                  summary->orbit_peak->orbit_frequency_hz, summary->orbit_peak->before_db,
                  summary->orbit_peak->after_db, summary->orbit_peak->drop_db);
    }
    std::printf("  objective %.4g -> %.4g, |<W>| %.3f -> %.3f m/s, %d evaluations, %.2f s\n",
                summary->objective_before, summary->objective_after, summary->mean_w_before,
                summary->mean_w_after, summary->iterations, summary->elapsed_s);
    static const char* kShort[] = {"dtheta", "dphi", "dgamma", "zeta", "dt"};
    for (int k = 0; k < bias::kParameters; ++k) {
      const bias::ParameterDecision& d = summary->decisions[static_cast<std::size_t>(k)];
      if (!d.applied) std::printf("  %s not applied: %s\n", kShort[k], d.reason.c_str());
    }
    for (const flight::ClockOffset& c : aligned->offsets) {
      if (c.stream == "probe_daq") {
        std::printf("  dt is relative to the probe clock offset %+.4f s +- %.1f ms (%s)\n",
                    c.offset_s, 1e3 * c.uncertainty_s, c.method.c_str());
      }
    }
    for (const auto& w : summary->warnings) std::printf("  warning: %s\n", w.c_str());
    for (const auto& w : aligned->warnings) std::printf("  warning: %s\n", w.c_str());
  }
  return kExitOk;
}

}  // namespace probecal::app
