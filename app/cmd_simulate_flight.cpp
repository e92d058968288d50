// probecal simulate-flight: a synthetic flight with a known wind, written in the real file
// formats (probe DAQ CSV, VN-300 binary, DataFlash, iMet-XQ, sonic CSV), with its truth, a
// calibration of the simulated probe and a FLIGHT.json that `probecal flight process` takes.
// The scenario is a JSON file (resources/flights/*.json, sim/options.hpp) or the defaults, and a
// few options override it.
#include <QCommandLineParser>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/calibration/synthetic_flight_files.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"

namespace probecal::app {
namespace {

constexpr const char* kCommand = "simulate-flight";

Result<sim::FlightSimulationOptions> Scenario(const QCommandLineParser& parser) {
  sim::FlightSimulationOptions o;
  if (parser.isSet(QStringLiteral("scenario"))) {
    const std::string path = parser.value(QStringLiteral("scenario")).toStdString();
    auto bytes = ReadFileBytes(path);
    if (!bytes) return std::unexpected(bytes.error());
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(*bytes);
    } catch (const nlohmann::json::parse_error& e) {
      return std::unexpected(Error{ErrorCode::kParse, std::string("invalid JSON: ") + e.what(),
                                   path, 0, static_cast<std::int64_t>(e.byte)});
    } catch (const nlohmann::json::exception& e) {  // a number beyond a double, ...
      return std::unexpected(
          Error{ErrorCode::kParse, std::string("invalid JSON: ") + e.what(), path, 0, -1});
    }
    auto parsed = sim::ParseSimulationOptions(doc);
    if (!parsed) return std::unexpected(parsed.error().At(path));
    o = std::move(*parsed);
  }
  if (parser.isSet(QStringLiteral("duration"))) {
    bool ok = false;
    o.duration_s = parser.value(QStringLiteral("duration")).toDouble(&ok);
    if (!ok) return MakeError(ErrorCode::kInvalidArgument, "--duration: expected seconds");
  }
  if (parser.isSet(QStringLiteral("seed"))) {
    bool ok = false;
    o.seed = parser.value(QStringLiteral("seed")).toULongLong(&ok);
    if (!ok) return MakeError(ErrorCode::kInvalidArgument, "--seed: expected an integer");
  }
  if (parser.isSet(QStringLiteral("biases"))) {
    const QString b = parser.value(QStringLiteral("biases"));
    if (b == QStringLiteral("paper000")) {
      o.biases = sim::BiasOptions::Paper000();
    } else if (b == QStringLiteral("none")) {
      o.biases = {};
    } else {
      return MakeError(ErrorCode::kInvalidArgument, "--biases: paper000 or none");
    }
  }
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  return o;
}

}  // namespace

int RunSimulateFlight(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Simulate a UAS flight with a known wind field and write every sensor's file in its real "
      "format, a truth file, a calibration of the simulated probe and FLIGHT.json."));
  parser.addOption({QStringLiteral("scenario"), QStringLiteral("Scenario JSON (sim options)."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("duration"), QStringLiteral("Flight duration override."),
                    QStringLiteral("s")});
  parser.addOption(
      {QStringLiteral("seed"), QStringLiteral("Random seed override."), QStringLiteral("N")});
  parser.addOption({QStringLiteral("biases"),
                    QStringLiteral("Injected biases: paper000 (Δθ −6.4°, Δφ 0.9°, Δγ 2.1°, "
                                   "ζ 1.07, Δt −0.045 s) or none."),
                    QStringLiteral("SET")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Output folder (created)."),
                    QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("progress"),
                    QStringLiteral("Progress line on stderr even when it is not a terminal.")});
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  if (!parser.isSet(QStringLiteral("output"))) {
    return FailUsage(kCommand, QStringLiteral("-o DIR is required"));
  }
  const std::filesystem::path dir = PathValue(parser, QStringLiteral("output"));
  if (std::error_code ec;
      std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    return Fail(kCommand, Error{ErrorCode::kInvalidArgument,
                                "-o: exists and is not a folder (simulate-flight writes a folder "
                                "of files)",
                                dir.string(), 0, -1});
  }
  auto options = Scenario(parser);
  if (!options) return Fail(kCommand, options.error());

  auto flight =
      sim::SimulateFlight(*options, StderrProgress(parser.isSet(QStringLiteral("progress"))));
  if (!flight) return Fail(kCommand, flight.error());
  const sim::SyntheticFlightFiles names;
  auto fit =
      calibration::WriteSyntheticFlightFiles(*flight, dir, MakeProvenance({}, arguments), names);
  if (!fit) return Fail(kCommand, fit.error(), kExitFailure);
  std::printf("simulate-flight: %s, %.0f s, %zu probe samples, %zu INS samples -> %s\n",
              std::string(sim::ToString(options->trajectory.kind)).c_str(), options->duration_s,
              flight->probe_daq.size(), flight->ins.size(), (dir / names.config).string().c_str());
  std::printf("  calibration of the simulated probe: validation RMSE alpha %.4f, beta %.4f deg\n",
              fit->validation.alpha_deg.rmse, fit->validation.beta_deg.rmse);
  return kExitOk;
}

}  // namespace probecal::app
