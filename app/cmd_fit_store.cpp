// `probecal fit --probe NAME`: the fit of a library probe's sweeps, stored as its next version.
#include <cmath>
#include <cstdio>
#include <map>

#include "cli_support.hpp"
#include "fit_options.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/calibration_uncertainty.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/sweep_fit_data.hpp"
#include "probecal/core/file_io.hpp"
#include "store_support.hpp"

namespace probecal::app {

int FitFromStore(const QCommandLineParser& parser, const calibration::FitOptions& options,
                 const QStringList& arguments) {
  auto store = OpenStore(parser);
  if (!store) return Fail("fit", store.error());
  auto probe = store->FindProbe(parser.value(QStringLiteral("probe")).toStdString());
  if (!probe) return Fail("fit", probe.error());
  auto sweeps = store->ListSweeps(probe->id);
  if (!sweeps) return Fail("fit", sweeps.error(), kExitFailure);
  std::vector<calibration::SweepRecord> chosen;
  const QStringList ids = parser.values(QStringLiteral("sweep"));
  for (const auto& s : *sweeps) {
    const bool named = ids.contains(QString::number(s.id));
    if (ids.isEmpty() ? s.status == calibration::SweepStatus::kComplete : named) {
      chosen.push_back(s);
    }
  }
  for (const QString& id : ids) {
    const bool found = std::any_of(chosen.begin(), chosen.end(),
                                   [&](const auto& s) { return QString::number(s.id) == id; });
    if (!found) {
      return Fail("fit", MakeError(ErrorCode::kInvalidArgument,
                                   "probe " + probe->name + " has no sweep " + id.toStdString())
                             .error());
    }
  }
  if (chosen.empty()) {
    return Fail("fit", MakeError(ErrorCode::kInvalidArgument,
                                 "probe " + probe->name + " has no complete sweep to fit")
                           .error());
  }
  ProbeDescription description;
  description.serial = probe->serial.empty() ? probe->name : probe->serial;
  description.model = "five-hole probe " + probe->name;
  description.ports = PortMap::AeroprobeStandard();
  description.notes = probe->notes;
  // One speed per nominal Mach (0.005 wide): repeated sweeps at one speed are pooled.
  std::map<long, calibration::SpeedData> by_mach;
  std::map<long, std::vector<calibration::PointScatter>> scatter_by_mach;
  std::vector<std::int64_t> sweep_ids;
  std::vector<std::string> sources;
  for (const auto& s : chosen) {
    auto points = store->LoadPoints(s.id);
    if (!points) return Fail("fit", points.error(), kExitFailure);
    int skipped = 0;
    std::vector<calibration::PointScatter> scatter;
    calibration::SpeedData d = calibration::SpeedDataFromSweep(
        *points, description.ports, "sweep " + std::to_string(s.id) + " (" + s.source + ")",
        &skipped, &scatter);
    if (skipped > 0) {
      std::fprintf(stderr,
                   "probecal fit: sweep %lld: %d points without complete pressures skipped\n",
                   static_cast<long long>(s.id), skipped);
    }
    const long key = std::lround(d.mach_nominal / 0.005);
    auto& sc = scatter_by_mach[key];
    sc.insert(sc.end(), scatter.begin(), scatter.end());
    auto [it, fresh] = by_mach.try_emplace(key, d);
    if (!fresh) {
      auto append = [](calibration::CalibrationPoints& to,
                       const calibration::CalibrationPoints& from) {
        auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
        cat(to.alpha_deg, from.alpha_deg), cat(to.beta_deg, from.beta_deg);
        cat(to.cone_deg, from.cone_deg), cat(to.roll_deg, from.roll_deg);
        cat(to.centre, from.centre), cat(to.right, from.right), cat(to.left, from.left);
        cat(to.down, from.down), cat(to.up, from.up);
        cat(to.total_pressure, from.total_pressure), cat(to.static_pressure, from.static_pressure);
        cat(to.reference_abs, from.reference_abs), cat(to.temperature_k, from.temperature_k);
        cat(to.relative_humidity, from.relative_humidity), cat(to.source_line, from.source_line);
      };
      append(it->second.fit, d.fit);
      append(it->second.validation, d.validation);
      it->second.source += " + " + d.source;
    }
    sweep_ids.push_back(s.id);
    sources.push_back(store->path().string() + "#sweep=" + std::to_string(s.id));
  }
  std::vector<calibration::SpeedData> speeds;
  std::vector<std::vector<calibration::PointScatter>> scatter;
  for (auto& [key, d] : by_mach) {
    speeds.push_back(std::move(d));
    scatter.push_back(std::move(scatter_by_mach[key]));
  }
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
    const std::string out = parser.value(QStringLiteral("output")).toStdString();
    if (!out.empty()) {
      if (auto ok = WriteFileAtomically(out, calibration::WriteCalibrationJson(doc)); !ok) {
        return Fail("fit", ok.error(), kExitFailure);
      }
    }
  }
  if (parser.isSet(QStringLiteral("json"))) {
    std::string summary = calibration::FitSummaryJson(*fit, "");
    std::fputs(summary.c_str(), stdout);
  } else {
    PrintFitReport(*fit, options.validation_max_cone_deg, parser.isSet(QStringLiteral("bins")));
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
