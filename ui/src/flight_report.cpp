#include "probecal/ui/flight_report.hpp"

#include <cmath>

#include "probecal/ui/flight_plots.hpp"
#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {
namespace {

QString Str(const std::string& s) { return QString::fromStdString(s); }
QString Num(double v, int digits) {
  return std::isfinite(v) ? QString::number(v, 'f', digits) : QStringLiteral("-");
}

std::unique_ptr<PlotView> NewPlot() {
  auto plot = std::make_unique<PlotView>();
  plot->setAttribute(Qt::WA_DontShowOnScreen);
  return plot;
}

}  // namespace

std::unique_ptr<ReportWriter> BuildFlightReport(const calibration::FlightAnalysis& a) {
  const QString title = QStringLiteral("Flight report: %1").arg(Str(a.config.flight_id));
  auto r = std::make_unique<ReportWriter>(title);
  r->heading(title);
  const double duration =
      a.before.size() > 1 ? a.before.time_unix_s.back() - a.before.time_unix_s.front() : 0.0;
  r->paragraph(QStringLiteral("Platform %1. %2 wind samples at %3 Hz over %4 s. Calibration: probe "
                              "%5, %6 (%7). Configuration %8.")
                   .arg(Str(a.config.platform_name))
                   .arg(a.before.size())
                   .arg(a.aligned.output_rate_hz)
                   .arg(Num(duration, 1), Str(a.calibration.probe_name),
                        a.calibration.version == "file"
                            ? QStringLiteral("calibration file")
                            : QStringLiteral("version ") + Str(a.calibration.version),
                        Str(a.calibration.source), Str(a.config.source.string())));
  r->heading(QStringLiteral("Time alignment"));
  r->table(OffsetTableRows(a), {0.1, 0.09, 0.14, 0.09, 0.08, 0.12, 0.38});
  for (const std::string& w : a.aligned.warnings)
    r->paragraph(QStringLiteral("Warning: ") + Str(w));

  if (a.correction) {
    const auto& c = *a.correction;
    r->heading(QStringLiteral("In-flight bias correction (Al-Ghussain & Bailey)"));
    r->paragraph(QStringLiteral("Method %1, objective %2, segment %3-%4 s (%5). Corrected = "
                                "measured + delta; Q = zeta Q_m; U_m(t) = U_m(t_m + dt).")
                     .arg(Str(c.method), Str(c.objective), Num(c.segment.t0_s, 0),
                          Num(c.segment.t1_s, 0), Str(c.segment.reason)));
    r->table(BiasTableRows(a), {0.36, 0.16, 0.18, 0.3});
    QString evidence = QStringLiteral("Objective %1 -> %2; mean vertical wind %3 -> %4 m/s.")
                           .arg(Num(c.objective_before, 4), Num(c.objective_after, 4),
                                Num(c.mean_w_before, 3), Num(c.mean_w_after, 3));
    if (c.orbit_peak) {
      evidence += QStringLiteral(
                      " Orbit at %1 Hz: the wind speed's peak there fell by %2 dB (first "
                      "harmonic %3 dB).")
                      .arg(Num(c.orbit_peak->orbit_frequency_hz, 4), Num(c.orbit_peak->drop_db, 1),
                           Num(c.orbit_peak->harmonic_drop_db, 1));
    }
    r->paragraph(evidence);
    for (const auto& w : c.warnings) r->paragraph(QStringLiteral("Warning: ") + Str(w));
  }

  r->heading(QStringLiteral("Wind"));
  {
    std::vector<std::unique_ptr<PlotView>> row;
    row.push_back(NewPlot());
    DrawWindBeforeAfter(row.back().get(), a);
    r->plots(std::move(row), 260);
  }
  {
    std::vector<std::unique_ptr<PlotView>> row;
    row.push_back(NewPlot());
    DrawAlignedStreams(row.back().get(), a);
    r->plots(std::move(row), 220);
  }
  r->heading(QStringLiteral("Spectra"));
  {
    std::vector<std::unique_ptr<PlotView>> row;
    row.push_back(NewPlot());
    DrawSpeedSpectra(row.back().get(), a);
    r->plots(std::move(row), 240);
  }
  r->heading(QStringLiteral("Wind profile of the loiter levels"));
  r->paragraph(
      QStringLiteral(
          "Per level: the mean (point), the spread of the samples (1 sigma, thin bar) and the "
          "uncertainty of the mean (thick bar: the spread over the root of the level's independent "
          "samples, from its integral length scale); before and after the correction drawn a small "
          "height offset apart. Height axis: %1.")
          .arg(Str(a.height_label)));
  {
    std::vector<std::unique_ptr<PlotView>> row;
    row.push_back(NewPlot());
    DrawWindProfile(row.back().get(), a, ProfileQuantity::kSpeed);
    row.push_back(NewPlot());
    DrawWindProfile(row.back().get(), a, ProfileQuantity::kDirection);
    r->plots(std::move(row), 320);
  }
  if (a.reference_before || a.reference_after) {
    r->heading(QStringLiteral("Ground reference (%1-s vector means)")
                   .arg(a.reference_before ? a.reference_before->average_s
                                           : a.reference_after->average_s));
    r->table(ReferenceTableRows(a), {0.26, 0.1, 0.17, 0.13, 0.12, 0.22});
  }
  for (const auto& n : a.notes) r->paragraph(QStringLiteral("Note: ") + Str(n));
  return r;
}

}  // namespace probecal::ui
