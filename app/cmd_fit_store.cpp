// `probecal fit --probe NAME`: the fit of a library probe's sweeps, stored as its next version.
#include <cmath>
#include <cstdio>

#include "cli_support.hpp"
#include "fit_options.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/calibration_uncertainty.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/library_fit.hpp"
#include "probecal/core/file_io.hpp"
#include "store_support.hpp"

namespace probecal::app {

int FitFromStore(const QCommandLineParser& parser, const calibration::FitOptions& options,
                 const QStringList& arguments) {
  // -o is checked before a version is stored: a refused output must not leave a new version.
  const std::string out = PathValue(parser, QStringLiteral("output"));
  const std::string db_path = parser.isSet(QStringLiteral("db"))
                                  ? PathValue(parser, QStringLiteral("db"))
                                  : calibration::ProbeStore::DefaultPath().string();
  if (int rc = RefuseOutput("fit", out, {db_path}); rc != 0) return rc;
  auto store = OpenStore(parser);
  if (!store) return Fail("fit", store.error());
  std::vector<std::int64_t> ids;
  for (const QString& id : parser.values(QStringLiteral("sweep"))) {
    bool ok = false;
    ids.push_back(id.toLongLong(&ok));
    if (!ok) return FailUsage("fit", QStringLiteral("--sweep needs a sweep id, not '%1'").arg(id));
  }
  auto input = calibration::GatherSweepsForFit(
      *store, parser.value(QStringLiteral("probe")).toStdString(), ids);
  if (!input) return Fail("fit", input.error());
  for (const auto& note : input->notes) std::fprintf(stderr, "probecal fit: %s\n", note.c_str());
  const auto& description = input->description;
  const auto& speeds = input->speeds;
  const auto& scatter = input->scatter;
  const auto& sweep_ids = input->sweep_ids;
  const auto* probe = &input->probe;
  auto fit = calibration::FitProbeCalibration(
      description, speeds, options, StderrProgress(parser.isSet(QStringLiteral("progress"))));
  if (!fit) return Fail("fit", fit.error());
  auto doc = calibration::MakeDocument(*fit, MakeProvenance({}, arguments));
  bool draws_ok = false, sigma_ok = false;
  calibration::UncertaintyOptions uo;
  uo.draws = parser.value(QStringLiteral("uncertainty-draws")).toInt(&draws_ok);
  uo.transducer_sigma_pa = parser.value(QStringLiteral("transducer-sigma-pa")).toDouble(&sigma_ok);
  if (!draws_ok || !sigma_ok) {
    return FailUsage("fit",
                     QStringLiteral("--uncertainty-draws and --transducer-sigma-pa need numbers"));
  }
  if (uo.draws > 0 && fit->gate.passed) {
    auto u = calibration::PropagateCalibrationUncertainty(
        description, speeds, scatter, options, uo,
        StderrProgress(parser.isSet(QStringLiteral("progress"))));
    if (!u) return Fail("fit", u.error());
    doc.uncertainty = std::move(*u);
  }
  int version = 0;
  if (fit->gate.passed) {
    auto stored = store->AddCalibration(probe->id, doc, sweep_ids);
    if (!stored) return Fail("fit", stored.error(), kExitFailure);
    version = stored->version;
    if (!out.empty()) {
      if (auto ok = WriteFileAtomically(out, calibration::WriteCalibrationJson(doc)); !ok) {
        return Fail("fit", ok.error(), kExitFailure);
      }
    }
  }
  if (parser.isSet(QStringLiteral("json"))) {
    std::string summary =
        calibration::FitSummaryJson(*fit, fit->gate.passed ? out : "", probe->name);
    std::fputs(summary.c_str(), stdout);
  } else {
    PrintFitReport(*fit, options.validation_max_cone_deg, parser.isSet(QStringLiteral("bins")),
                   probe->name);
  }
  if (doc.uncertainty) {
    const auto& u = *doc.uncertainty;
    std::fprintf(parser.isSet(QStringLiteral("json")) ? stderr : stdout,
                 "uncertainty of the calibration (%d draws, transducers %.2f Pa): median / max "
                 "sigma alpha %.4f / %.4f deg, beta %.4f / %.4f deg, |U| %.3f / %.3f %%\n",
                 u.draws, u.transducer_sigma_pa, u.median_sigma_alpha_deg, u.max_sigma_alpha_deg,
                 u.median_sigma_beta_deg, u.max_sigma_beta_deg, 100 * u.median_sigma_speed_rel,
                 100 * u.max_sigma_speed_rel);
  }
  if (version > 0) {
    std::fprintf(parser.isSet(QStringLiteral("json")) ? stderr : stdout,
                 "stored as %s version %d\n", probe->name.c_str(), version);
  }
  return fit->gate.passed ? kExitOk : kExitGateFailed;
}

}  // namespace probecal::app
