// probecal flight process: FLIGHT.json -> aligned streams -> wind -> CF-1.8 NetCDF (+ CSV).
// The calibration comes from the file the configuration names or from the probe library.
// --json prints one object: the clock offsets found (stream, method, signals, seconds, peak
// correlation), the stage timings, the readers' recoveries, and, for a synthetic flight with a
// truth file, the wind and offset errors against the truth.
#include <QCommandLineParser>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_support.hpp"
#include "commands.hpp"
#include "flight_support.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/flight/truth_check.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

constexpr const char* kCommand = "flight process";

Result<nlohmann::json> TruthJson(const flight::FlightConfig& config,
                                 const flight::FlightProduct& product) {
  auto bytes = ReadFileBytes(config.truth);
  if (!bytes) return std::unexpected(bytes.error());
  auto truth = sim::ReadTruthCsv(*bytes);
  if (!truth) return std::unexpected(truth.error().At(config.truth.string()));
  auto c = flight::CompareWithTruth(product.result.wind, product.aligned, *truth);
  if (!c) return std::unexpected(c.error().At(config.truth.string()));
  const auto comp = [](const flight::ComponentError& e) {
    return nlohmann::json{{"rmse", Num(e.rmse)}, {"bias", Num(e.bias)}};
  };
  nlohmann::json offsets = nlohmann::json::array();
  for (const auto& o : c->offsets) {
    offsets.push_back({{"stream", o.stream},
                       {"found_s", Num(o.found_s)},
                       {"true_s", Num(o.true_s)},
                       {"error_s", Num(o.error_s)},
                       {"uncertainty_s", Num(o.uncertainty_s)},
                       {"max_error_s", Num(o.max_error_s)},
                       {"drift_error_ppm", Num(o.drift_error_ppm)}});
  }
  return nlohmann::json{{"samples", c->samples},       {"eastward", comp(c->east)},
                        {"northward", comp(c->north)}, {"upward", comp(c->up)},
                        {"speed", comp(c->speed)},     {"offsets", offsets}};
}

int RunProcess(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Process a flight: align the streams of FLIGHT.json, apply the probe calibration, compute "
      "the wind (paper 001 Eq. 12) and write CF-1.8 NetCDF (and CSV)."));
  parser.addOption({QStringLiteral("config"), QStringLiteral("Flight configuration."),
                    QStringLiteral("FLIGHT.json")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("NetCDF output."),
                    QStringLiteral("OUT.nc")});
  parser.addOption(
      {QStringLiteral("csv"), QStringLiteral("Also write CSV."), QStringLiteral("OUT.csv")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print a JSON report on stdout.")});
  parser.addOption({QStringLiteral("progress"),
                    QStringLiteral("Progress line on stderr even when it is not a terminal.")});
  AddBiasesFromOption(parser);
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  const QString config_path = parser.value(QStringLiteral("config"));
  const QString out_path = parser.value(QStringLiteral("output"));
  auto record = StoredBiases(parser);
  if (!record) return Fail(kCommand, record.error());
  if (config_path.isEmpty() || out_path.isEmpty()) {
    return FailUsage(kCommand, QStringLiteral("--config and -o are required"));
  }
  auto config = flight::ReadFlightConfig(PathBytes(config_path));
  if (!config) return Fail(kCommand, config.error());
  const std::string out_file = PathBytes(out_path);
  const std::string csv_file = PathValue(parser, QStringLiteral("csv"));
  for (const std::string& out : {out_file, csv_file}) {
    if (int rc = RefuseOutput(kCommand, out, FlightInputs(*config)); rc != 0) return rc;
  }
  if (!csv_file.empty() &&
      std::filesystem::weakly_canonical(csv_file) == std::filesystem::weakly_canonical(out_file)) {
    return FailUsage(kCommand, QStringLiteral("-o and --csv name the same file"));
  }
  auto cal = ResolveCalibration(*config, parser);
  if (!cal) return Fail(kCommand, cal.error());
  const auto t0 = std::chrono::steady_clock::now();
  auto product = flight::ProcessFlight(*config, cal->document.calibration,
                                       StderrProgress(parser.isSet(QStringLiteral("progress"))));
  if (!product) return Fail(kCommand, product.error());
  std::vector<std::string> corrections;
  if (*record) {
    auto corrected = flight::ComputeFlightWind(*config, product->aligned, cal->document.calibration,
                                               ToBiases(**record));
    if (!corrected) return Fail(kCommand, corrected.error());
    product->result = std::move(*corrected);
    corrections.push_back(DescribeStoredBiases(**record));
  }

  const flight::WindProvenance prov = MakeProvenance(*config, *cal, arguments, corrections);
  const flight::WindSeries& wind = product->result.wind;
  const auto t1 = std::chrono::steady_clock::now();
  if (auto ok = WriteWindFiles(out_file, csv_file, wind, prov); !ok) {
    return Fail(kCommand, ok.error(), kExitFailure);
  }
  const auto t2 = std::chrono::steady_clock::now();
  const auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  const ApplySummary& apply = product->result.apply;
  if (parser.isSet(QStringLiteral("json"))) {
    nlohmann::json j = {{"config", config_path.toStdString()},
                        {"output", out_path.toStdString()},
                        {"samples", wind.size()},
                        {"output_rate_hz", config->output_rate_hz},
                        {"offsets", ClockOffsetsJson(product->aligned)},
                        {"utc_minus_reference_s", Num(product->aligned.utc_minus_reference_s)},
                        {"utc_uncertainty_s", Num(product->aligned.utc_uncertainty_s)},
                        {"utc_drift_ppm", Num(product->aligned.utc.drift_ppm)},
                        {"warnings", product->aligned.warnings},
                        {"probe",
                         {{"samples", apply.samples},
                          {"low_denominator", apply.low_denominator},
                          {"outside_cone", apply.outside_cone},
                          {"outside_speed", apply.outside_speed},
                          {"invalid", apply.invalid}}},
                        {"timings_s",
                         {{"read", product->read_s},
                          {"align", product->align_s},
                          {"wind", product->wind_s},
                          {"write", secs(t1, t2)},
                          {"total", secs(t0, t2)}}},
                        {"notes", product->notes}};
    if (*record) j["bias_record"] = StoredBiasesJson(**record);
    if (!config->truth.empty()) {
      auto truth = TruthJson(*config, *product);
      if (!truth) return Fail(kCommand, truth.error());
      j["truth"] = *truth;
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("flight %s: %zu samples at %s Hz -> %s\n", config->flight_id.c_str(), wind.size(),
                Fixed(config->output_rate_hz, 0).c_str(), qPrintable(out_path));
    for (const flight::ClockOffset& c : product->aligned.offsets) {
      std::printf("  %-10s %-9s offset %+12.4f s +- %.1f ms, drift %+.1f ppm  peak %.3f  %s\n",
                  c.stream.c_str(), c.method.c_str(), c.offset_s, 1e3 * c.uncertainty_s,
                  c.drift_ppm, c.peak_correlation, c.signals.c_str());
    }
    for (const std::string& w : product->aligned.warnings) {
      std::printf("  warning: %s\n", w.c_str());
    }
    for (const std::string& n : product->notes) std::printf("  note: %s\n", n.c_str());
    std::printf("  %.2f s (read %.2f, align %.2f, wind %.2f, write %.2f)\n", secs(t0, t2),
                product->read_s, product->align_s, product->wind_s, secs(t1, t2));
  }
  return kExitOk;
}

}  // namespace

int RunFlight(const QStringList& arguments) {
  const QString sub = arguments.size() > 1 ? arguments[1] : QString();
  QStringList rest = arguments.mid(1);
  if (sub == QStringLiteral("process")) return RunProcess(rest);
  if (sub == QStringLiteral("correct")) return RunFlightCorrect(rest);
  if (sub == QStringLiteral("profile")) return RunFlightProfile(rest);
  std::fprintf(stderr,
               "usage: probecal flight process --config FLIGHT.json -o OUT.nc [--csv OUT.csv] "
               "[--json]\n"
               "       probecal flight correct --config FLIGHT.json [--segment T0:T1|auto]\n"
               "           [--method staged|joint|paper] [--objective conditioned|variance]\n"
               "           [--json] [-o OUT.nc] [--csv OUT.csv]\n"
               "       probecal flight profile --config FLIGHT.json -o PROFILE.nc [--csv P.csv]\n"
               "           [--levels T0:T1,...] [--correct | --biases-from AIRCRAFT[:ID]]\n"
               "           [--with FLIGHT2.json] [--json]\n");
  return sub.isEmpty() || sub == QStringLiteral("--help") ? kExitOk : kExitBadInput;
}

}  // namespace probecal::app
