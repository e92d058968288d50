// probecal flight profile: FLIGHT.json -> the wind (corrected by stored biases, by a correction
// of this flight, or as measured) -> loiter levels (automatic or --levels) -> boundary-layer
// statistics per level (core/profile) -> CF NetCDF profile file, CSV and a JSON report with the
// ground reference's interval statistics and, with --with, the agreement with a second aircraft.
#include <QCommandLineParser>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "flight_support.hpp"
#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/output/profile_netcdf.hpp"
#include "probecal/core/profile/flight_profile.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

constexpr const char* kCommand = "flight profile";

Result<std::vector<std::array<double, 2>>> ParseSpans(const QString& text) {
  std::vector<std::array<double, 2>> spans;
  for (const QString& part : text.split(QLatin1Char(','), Qt::SkipEmptyParts)) {
    const QStringList ends = part.split(QLatin1Char(':'));
    bool a = false, b = false;
    if (ends.size() == 2) {
      const double t0 = ends[0].toDouble(&a), t1 = ends[1].toDouble(&b);
      if (a && b) {
        spans.push_back({t0, t1});
        continue;
      }
    }
    return MakeError(ErrorCode::kInvalidArgument,
                     "--levels wants T0:T1[,T0:T1...] (seconds from the flight's first sample), "
                     "not '" +
                         part.toStdString() + "'");
  }
  return spans;
}

struct FlightInput {
  flight::FlightConfig config;
  ResolvedCalibration calibration;
  flight::FlightStreams streams;
  flight::AlignedFlight aligned;
  flight::WindSeries wind;
  std::vector<std::string> corrections;
};

// Reads, aligns and computes the wind of one flight, applying the stored biases or a correction.
Result<FlightInput> LoadWind(const std::string& path, const QCommandLineParser& parser,
                             const std::optional<calibration::AircraftBiasRecord>& record,
                             bool correct, const ProgressCallback& progress) {
  FlightInput in;
  auto config = flight::ReadFlightConfig(path);
  if (!config) return std::unexpected(config.error());
  in.config = std::move(*config);
  auto cal = ResolveCalibration(in.config, parser);
  if (!cal) return std::unexpected(cal.error());
  in.calibration = std::move(*cal);
  auto streams = flight::LoadFlightStreams(in.config, progress);
  if (!streams) return std::unexpected(streams.error());
  in.streams = std::move(*streams);
  auto aligned =
      flight::AlignFlight(in.config, in.streams, in.calibration.document.calibration, progress);
  if (!aligned) return std::unexpected(aligned.error());
  in.aligned = std::move(*aligned);
  flight::BiasParameters biases;
  if (record) {
    biases = ToBiases(*record);
    in.corrections.push_back(DescribeStoredBiases(*record));
  } else if (correct) {
    auto s = bias::EstimateBiases(in.config, in.aligned, in.calibration.document.calibration, {},
                                  progress);
    if (!s) return std::unexpected(s.error().At(path));
    biases = s->parameters;
    char text[200];
    std::snprintf(text, sizeof text,
                  "bias correction (paper 000 %s) of this flight: dtheta %.3f deg; dphi %.3f deg; "
                  "dgamma %.3f deg; zeta %.5f; dt %.4f s",
                  s->method.c_str(), biases.delta_theta_deg, biases.delta_phi_deg,
                  biases.delta_gamma_deg, biases.zeta, biases.delta_t_s);
    in.corrections.emplace_back(text);
  }
  auto wind =
      flight::ComputeFlightWind(in.config, in.aligned, in.calibration.document.calibration, biases);
  if (!wind) return std::unexpected(wind.error());
  in.wind = std::move(wind->wind);
  return in;
}

nlohmann::json StressJson(const profile::ReynoldsStress& r) {
  return {{"u1u1", r.u1u1}, {"u2u2", r.u2u2}, {"u3u3", r.u3u3},
          {"u1u2", r.u1u2}, {"u1u3", r.u1u3}, {"u2u3", r.u2u3}};
}

nlohmann::json LevelsJson(const profile::FlightProfile& p, double t0) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& l : p.levels) {
    out.push_back(
        {{"kind", std::string(profile::ToString(l.level.kind))},
         {"visit", l.level.visit},
         {"t0_s", l.level.t0_s - t0},
         {"t1_s", l.level.t1_s - t0},
         {"altitude_m", l.level.altitude_mean_m},
         {"altitude_sd_m", l.level.altitude_sd_m},
         {"samples", l.samples},
         {"wind_speed_mps", Num(l.speed_mps)},
         {"wind_from_direction_deg", Num(l.from_direction_deg)},
         {"tke_m2_s2", Num(l.tke_m2_s2)},
         {"reynolds_stress_m2_s2", StressJson(l.stress)},
         {"theta_v_mean_k", Num(l.theta_v_mean_k)},
         {"theta_v_variance_k2", Num(l.theta_v_variance_k2)},
         {"mixing_ratio", Num(l.mixing_ratio_mean)},
         {"integral_length_m", Num(l.integral_length_m)},
         {"kolmogorov_m", Num(l.kolmogorov_m)},
         {"spectral_slopes",
          {Num(l.spectral_slope[0]), Num(l.spectral_slope[1]), Num(l.spectral_slope[2])}}});
  }
  return out;
}

Result<profile::FlightProfile> ProfileOf(const FlightInput& in,
                                         const std::vector<std::array<double, 2>>& spans) {
  const auto& t = in.wind.time_unix_s;
  if (t.empty()) return MakeError(ErrorCode::kInvalidArgument, "the flight has no wind samples");
  Result<std::vector<profile::Level>> levels;
  if (spans.empty()) {
    levels = profile::FindLevels(t, in.wind.altitude_m);
  } else {
    std::vector<std::array<double, 2>> unix_spans;
    for (const auto& s : spans) unix_spans.push_back({t.front() + s[0], t.front() + s[1]});
    levels = profile::LevelsFromSpans(t, in.wind.altitude_m, unix_spans);
  }
  if (!levels) return std::unexpected(levels.error());
  return profile::ComputeFlightProfile(in.wind, in.aligned.output_rate_hz, *levels);
}

}  // namespace

int RunFlightProfile(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Boundary-layer statistics of a flight (paper 001 section 3): loiter levels, mean wind, "
      "Reynolds stresses in the mean-wind frame, k, theta_v, mixing ratio, spectra, length "
      "scales; CF NetCDF profile file."));
  parser.addOption({QStringLiteral("config"), QStringLiteral("Flight configuration."),
                    QStringLiteral("FLIGHT.json")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Profile, CF NetCDF."),
                    QStringLiteral("PROFILE.nc")});
  parser.addOption({QStringLiteral("csv"), QStringLiteral("Also write the levels as CSV."),
                    QStringLiteral("PROFILE.csv")});
  parser.addOption({QStringLiteral("spectra"),
                    QStringLiteral("Write the spectra of u1, u2, u3 per level with the -5/3 "
                                   "reference and the probe's frequency response (from the "
                                   "library, when it has one for the probe) as CSV."),
                    QStringLiteral("SPECTRA.csv")});
  parser.addOption({QStringLiteral("levels"),
                    QStringLiteral("The levels as time spans (s from the first sample) instead "
                                   "of finding them."),
                    QStringLiteral("T0:T1,...")});
  parser.addOption({QStringLiteral("correct"),
                    QStringLiteral("Run the bias correction (staged, automatic segment) first.")});
  AddBiasesFromOption(parser);
  parser.addOption({QStringLiteral("reference-interval"),
                    QStringLiteral("Interval of the ground reference's statistics, s."),
                    QStringLiteral("S"), QStringLiteral("300")});
  parser.addOption({QStringLiteral("with"),
                    QStringLiteral("A second aircraft's flight flown together: the agreement "
                                   "where their levels overlap in altitude."),
                    QStringLiteral("FLIGHT2.json")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print a JSON report on stdout.")});
  parser.addOption({QStringLiteral("progress"),
                    QStringLiteral("Progress line on stderr even when it is not a terminal.")});
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  const QString config_path = parser.value(QStringLiteral("config"));
  const QString out_path = parser.value(QStringLiteral("output"));
  if (config_path.isEmpty() || out_path.isEmpty()) {
    return FailUsage(kCommand, QStringLiteral("--config and -o are required"));
  }
  auto spans = ParseSpans(parser.value(QStringLiteral("levels")));
  if (!spans) return Fail(kCommand, spans.error());
  bool interval_ok = false;
  const double interval_s =
      parser.value(QStringLiteral("reference-interval")).toDouble(&interval_ok);
  if (!interval_ok || !(interval_s > 0.0)) {
    return FailUsage(kCommand, QStringLiteral("--reference-interval wants seconds > 0"));
  }
  auto record = StoredBiases(parser);
  if (!record) return Fail(kCommand, record.error());
  const bool correct = parser.isSet(QStringLiteral("correct"));
  if (correct && *record) {
    return FailUsage(kCommand, QStringLiteral("--correct and --biases-from exclude each other"));
  }
  const auto progress = StderrProgress(parser.isSet(QStringLiteral("progress")));
  auto in = LoadWind(config_path.toStdString(), parser, *record, correct, progress);
  if (!in) return Fail(kCommand, in.error());
  for (const QString& name :
       {QStringLiteral("output"), QStringLiteral("csv"), QStringLiteral("spectra")}) {
    if (int rc = RefuseOutput(kCommand, PathValue(parser, name), FlightInputs(in->config)); rc) {
      return rc;
    }
  }
  auto prof = ProfileOf(*in, *spans);
  if (!prof) return Fail(kCommand, prof.error().At(config_path.toStdString()));
  std::optional<FlightInput> other;
  std::optional<profile::FlightProfile> other_profile;
  if (const QString with = parser.value(QStringLiteral("with")); !with.isEmpty()) {
    auto o = LoadWind(with.toStdString(), parser, std::nullopt, correct, progress);
    if (!o) return Fail(kCommand, o.error());
    auto op = ProfileOf(*o, {});
    if (!op) return Fail(kCommand, op.error().At(with.toStdString()));
    other = std::move(*o);
    other_profile = std::move(*op);
  }

  const flight::WindProvenance prov =
      MakeProvenance(in->config, in->calibration, arguments, in->corrections);
  if (auto ok = output::WriteProfileNetcdf(PathBytes(out_path), *prof, prov); !ok) {
    return Fail(kCommand, ok.error(), kExitFailure);
  }
  if (const QString csv = parser.value(QStringLiteral("csv")); !csv.isEmpty()) {
    if (auto ok = WriteFileAtomically(PathBytes(csv), output::WriteProfileCsv(*prof)); !ok) {
      std::error_code ec;
      std::filesystem::remove(PathBytes(out_path), ec);  // nothing half-written
      return Fail(kCommand, ok.error(), kExitFailure);
    }
  }
  std::vector<std::string> notes = prof->notes;
  if (const QString spectra = parser.value(QStringLiteral("spectra")); !spectra.isEmpty()) {
    // The probe's measured frequency response, when the library has one.
    std::optional<FrequencyResponse> response;
    if (auto store = OpenStore(parser)) {
      if (auto probe = store->FindProbe(in->calibration.probe_name)) {
        if (auto fr = store->LatestFrequencyResponse(probe->id); fr && *fr) response = **fr;
      }
    }
    if (!response) {
      notes.push_back("no measured frequency response of probe '" + in->calibration.probe_name +
                      "' in the library: the spectra file has no probe_power_gain column");
    }
    const profile::LevelStatisticsOptions defaults;
    if (auto ok = WriteFileAtomically(
            PathBytes(spectra),
            output::WriteSpectraCsv(*prof, defaults.inertial_lo_hz, defaults.inertial_hi_hz,
                                    response ? &*response : nullptr));
        !ok) {
      return Fail(kCommand, ok.error(), kExitFailure);
    }
  }
  const double t0 = in->wind.time_unix_s.front();
  if (parser.isSet(QStringLiteral("json"))) {
    nlohmann::json j = {{"config", config_path.toStdString()},
                        {"output", out_path.toStdString()},
                        {"levels", LevelsJson(*prof, t0)},
                        {"corrections", in->corrections},
                        {"notes", notes}};
    nlohmann::json trend = nlohmann::json::array();
    for (const auto& t : prof->trend) {
      trend.push_back({{"altitude_m", t.altitude_m},
                       {"visits", t.visits},
                       {"wind_speed_mps", Num(t.speed_mps)},
                       {"wind_from_direction_deg", Num(t.from_direction_deg)},
                       {"tke_m2_s2", Num(t.tke_m2_s2)},
                       {"theta_v_mean_k", Num(t.theta_v_mean_k)}});
    }
    j["trend"] = trend;
    if (in->streams.sonic) {
      auto intervals = profile::ReferenceIntervals(*in->streams.sonic, interval_s);
      if (intervals) {
        nlohmann::json r = nlohmann::json::array();
        for (const auto& i : *intervals) {
          r.push_back({{"t0_s", i.t0_unix_s - t0},
                       {"t1_s", i.t1_unix_s - t0},
                       {"samples", i.samples},
                       {"wind_speed_mps", i.speed_mps},
                       {"wind_from_direction_deg", i.from_direction_deg},
                       {"tke_m2_s2", i.stress.Tke()},
                       {"reynolds_stress_m2_s2", StressJson(i.stress)}});
        }
        j["reference"] = r;
      } else {
        j["reference_note"] = intervals.error().message;
      }
    }
    if (other_profile) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& g : profile::CompareAircraft(*prof, *other_profile)) {
        a.push_back({{"altitude_m", g.altitude_a_m},
                     {"altitude_other_m", g.altitude_b_m},
                     {"wind_speed_difference_mps", g.speed_difference_mps},
                     {"wind_direction_difference_deg", g.direction_difference_deg},
                     {"tke_difference_m2_s2", g.tke_difference_m2_s2},
                     {"time_offset_s", g.time_offset_s}});
      }
      j["with"] = {{"config", parser.value(QStringLiteral("with")).toStdString()},
                   {"agreement", a}};
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("flight %s: %zu levels -> %s\n", in->config.flight_id.c_str(), prof->levels.size(),
                qPrintable(out_path));
    for (const auto& l : prof->levels) {
      std::printf("  %-7s %7.1f-%7.1f s  %7.1f m  %5.2f m/s from %5.1f deg  k %.3f  u1u3 %+.4f\n",
                  std::string(profile::ToString(l.level.kind)).c_str(), l.level.t0_s - t0,
                  l.level.t1_s - t0, l.level.altitude_mean_m, l.speed_mps, l.from_direction_deg,
                  l.tke_m2_s2, l.stress.u1u3);
    }
  }
  return kExitOk;
}

}  // namespace probecal::app
