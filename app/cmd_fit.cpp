// probecal fit: fit one probe's calibration from Aeroprobe PCF files (one per speed), judge it on
// the files' validation points, print the validation table (or --json), write CAL.json.
#include <QCommandLineParser>

#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>

#include "cli_support.hpp"
#include "commands.hpp"
#include "fit_options.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/core/file_io.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

void PrintStatsRow(const char* name, const ErrorStats& s, double scale) {
  std::printf("  %-10s %9s %9s %9s %9s %5zu\n", name, Fixed(s.rmse * scale, 4).c_str(),
              Fixed(s.p95_abs * scale, 4).c_str(), Fixed(s.max_abs * scale, 4).c_str(),
              Fixed(s.bias * scale, 4).c_str(), s.n);
}

// A speed's source as the table shows it: a file by its name; a library speed's sweeps as
// "sweep 1 (16328-3_M100.csv) + sweep 2 (…)", each stored source by its file name.
std::string ShortSource(const std::string& source) {
  if (!source.starts_with("sweep ")) return std::filesystem::path(source).filename().string();
  std::string out;
  std::size_t at = 0;
  while (at < source.size()) {
    const std::size_t open = source.find(" (", at);
    const std::size_t close = open == std::string::npos ? open : source.find(')', open);
    if (close == std::string::npos) {
      out += source.substr(at);
      break;
    }
    std::string inside = source.substr(open + 2, close - open - 2);
    if (inside.starts_with("pcf:")) inside.erase(0, 4);
    out +=
        source.substr(at, open + 2 - at) + std::filesystem::path(inside).filename().string() + ")";
    at = close + 1;
  }
  return out;
}

}  // namespace

void PrintFitReport(const calibration::FitResult& fit, double max_cone, bool bins,
                    std::string_view probe_name) {
  const ProbeCalibration& cal = fit.calibration;
  const std::string probe = probe_name.empty() || probe_name == cal.probe.serial
                                ? cal.probe.serial
                                : std::string(probe_name) + " (serial " + cal.probe.serial + ")";
  std::printf("probe %s  method %s  coefficients %s  speeds %zu\n", probe.c_str(),
              MethodsToText(cal.speeds.front().methods).c_str(),
              std::string(ToString(cal.coefficients)).c_str(), cal.speeds.size());
  std::printf("  %-28s %6s %6s %6s  orders(alpha beta Cpt Cps, p = poly, l = local)\n", "source",
              "Mach", "n_fit", "n_val");
  for (std::size_t k = 0; k < fit.speeds.size(); ++k) {
    const auto& r = fit.speeds[k];
    const std::string name = ShortSource(r.source);
    std::string orders;
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      orders += std::to_string(r.orders[j]) + (r.methods[j] == SurfaceMethod::kLocal ? "l " : "p ");
    }
    std::printf("  %-28s %6s %6zu %6zu  %s\n", name.c_str(),
                Fixed(cal.speeds[k].conditions.mach, 4).c_str(), r.n_fit, r.n_validation,
                orders.c_str());
  }
  std::printf("validation on %zu points the fit never saw (cone <= %s deg)\n",
              fit.validation.n_points, Fixed(max_cone, 1).c_str());
  std::printf("  %-10s %9s %9s %9s %9s %5s\n", "output", "RMSE", "p95", "max", "bias", "n");
  PrintStatsRow("alpha[deg]", fit.validation.alpha_deg, 1.0);
  PrintStatsRow("beta[deg]", fit.validation.beta_deg, 1.0);
  PrintStatsRow("q[%]", fit.validation.q_rel, 100.0);
  if (bins) {
    std::printf("per bin (%s deg): alpha range, beta range, n, RMSE alpha, beta [deg], q [%%]\n",
                Fixed(fit.validation.bin_width_deg, 1).c_str());
    for (const auto& b : fit.validation.bins) {
      std::printf("  [%6.1f,%6.1f) [%6.1f,%6.1f) %4zu %8s %8s %8s\n", b.alpha_lo_deg,
                  b.alpha_hi_deg, b.beta_lo_deg, b.beta_hi_deg, b.alpha_deg.n,
                  Fixed(b.alpha_deg.rmse, 4).c_str(), Fixed(b.beta_deg.rmse, 4).c_str(),
                  Fixed(100 * b.q_rel.rmse, 3).c_str());
    }
  }
  if (fit.validation_without_flagged.n_points != fit.validation.n_points) {
    std::printf("without the %zu flagged validation points\n",
                fit.validation.n_points - fit.validation_without_flagged.n_points);
    PrintStatsRow("alpha[deg]", fit.validation_without_flagged.alpha_deg, 1.0);
    PrintStatsRow("beta[deg]", fit.validation_without_flagged.beta_deg, 1.0);
    PrintStatsRow("q[%]", fit.validation_without_flagged.q_rel, 100.0);
  }
  for (const auto& r : fit.speeds) {
    for (auto [list, what] : {std::pair{&r.flagged_fit, "calibration point left out"},
                              std::pair{&r.flagged_validation, "validation point flagged"}}) {
      for (const calibration::FlaggedPoint& p : *list) {
        std::printf("%s: line %lld (alpha %s, beta %s deg): %s: %s\n",
                    ShortSource(r.source).c_str(), static_cast<long long>(p.line),
                    Fixed(p.alpha_deg, 2).c_str(), Fixed(p.beta_deg, 2).c_str(), what,
                    p.reason.c_str());
      }
    }
  }
  for (const auto& w : fit.warnings) std::printf("warning: %s\n", w.c_str());
  if (!fit.gate.passed) {
    for (const auto& f : fit.gate.failures) std::printf("gate FAILED: %s\n", f.c_str());
  }
}

int RunFit(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Fit a five-hole-probe calibration from Aeroprobe PCF files (one file per "
                     "speed of one probe), validated on the files' independent test points."));
  parser.addOption({QStringLiteral("pcf"), QStringLiteral("Calibration file (repeat for speeds)."),
                    QStringLiteral("FILE")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Write the calibration to this JSON file."),
                    QStringLiteral("CAL.json")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print a JSON summary to stdout.")});
  parser.addOption({QStringLiteral("bins"), QStringLiteral("Also print the per-bin table.")});
  parser.addOption({QStringLiteral("tip-diameter-mm"),
                    QStringLiteral("Probe tip diameter (enables Reynolds numbers)."),
                    QStringLiteral("mm")});
  parser.addOption(
      {QStringLiteral("progress"), QStringLiteral("Progress line even without a tty.")});
  parser.addOption({QStringLiteral("probe"),
                    QStringLiteral("Fit from this library probe's sweeps; store a new version."),
                    QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("sweep"),
                    QStringLiteral("With --probe: use this sweep (repeat; default: all complete)."),
                    QStringLiteral("ID")});
  parser.addOption({QStringLiteral("uncertainty-draws"),
                    QStringLiteral("With --probe: Monte Carlo draws of the calibration's "
                                   "uncertainty map (40; 0: none)."),
                    QStringLiteral("N"), QStringLiteral("40")});
  parser.addOption({QStringLiteral("transducer-sigma-pa"),
                    QStringLiteral("With --probe: transducer accuracy, 1 sigma (0.5 Pa)."),
                    QStringLiteral("PA"), QStringLiteral("0.5")});
  AddDbOption(parser);
  AddFitOptions(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  auto options = ReadFitOptions(parser);
  if (!options) return Fail("fit", options.error());
  if (parser.isSet(QStringLiteral("probe"))) return FitFromStore(parser, *options, arguments);
  const QStringList files = parser.values(QStringLiteral("pcf"));
  if (files.isEmpty()) {
    return FailUsage("fit", QStringLiteral("give --pcf FILE (repeat for speeds) or --probe NAME"));
  }

  std::vector<calibration::SpeedData> speeds;
  std::vector<std::string> sources;
  for (const QString& f : files) sources.push_back(PathBytes(f));
  if (int rc = RefuseOutput("fit", PathValue(parser, QStringLiteral("output")), sources); rc != 0) {
    return rc;
  }
  ProbeDescription probe;
  std::set<long> machs;
  for (const std::string& f : sources) {
    auto pcf = calibration::ReadPcfFile(f);
    if (!pcf) return Fail("fit", pcf.error());
    if (speeds.empty()) {
      probe = calibration::ProbeFromPcf(*pcf);
    } else if (pcf->serial != probe.serial) {
      return Fail("fit", Error{ErrorCode::kInvalidArgument,
                               "serial " + pcf->serial + " differs from " + probe.serial +
                                   ": one calibration is made from files of one probe",
                               pcf->source, 0, -1});
    }
    if (!machs.insert(std::lround(pcf->mach_nominal * 1e4)).second) {
      return Fail("fit", Error{ErrorCode::kInvalidArgument,
                               "a second file at nominal Mach " + Fixed(pcf->mach_nominal, 3),
                               pcf->source, 0, -1});
    }
    speeds.push_back(calibration::SpeedDataFromPcf(*pcf, probe.ports));
  }
  if (parser.isSet(QStringLiteral("tip-diameter-mm"))) {
    bool ok = false;
    const double mm = parser.value(QStringLiteral("tip-diameter-mm")).toDouble(&ok);
    if (!ok || !(mm > 0.0))
      return FailUsage("fit", QStringLiteral("--tip-diameter-mm must be > 0"));
    probe.tip.diameter_m = mm * 1e-3;
  }
  auto fit = calibration::FitProbeCalibration(
      probe, speeds, *options, StderrProgress(parser.isSet(QStringLiteral("progress"))));
  if (!fit) return Fail("fit", fit.error());

  // A calibration that misses its acceptance gate is reported but never written.
  const std::string out_path =
      fit->gate.passed ? PathValue(parser, QStringLiteral("output")) : std::string();
  if (!out_path.empty()) {
    const auto doc = calibration::MakeDocument(*fit, MakeProvenance(sources, arguments));
    if (auto ok = WriteFileAtomically(out_path, calibration::WriteCalibrationJson(doc)); !ok) {
      return Fail("fit", ok.error(), kExitFailure);
    }
  }
  if (parser.isSet(QStringLiteral("json"))) {
    std::fputs(calibration::FitSummaryJson(*fit, out_path).c_str(), stdout);
  } else {
    PrintFitReport(*fit, options->validation_max_cone_deg, parser.isSet(QStringLiteral("bins")));
    if (!out_path.empty()) std::printf("calibration written to %s\n", out_path.c_str());
  }
  return fit->gate.passed ? kExitOk : kExitGateFailed;
}

}  // namespace probecal::app
