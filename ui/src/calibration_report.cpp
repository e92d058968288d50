#include "probecal/ui/calibration_report.hpp"

#include <cmath>
#include <filesystem>

#include "probecal/ui/calibration_plots.hpp"
#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {
namespace {

QString Num(double v, int digits) {
  return std::isfinite(v) ? QString::number(v, 'f', digits) : QStringLiteral("-");
}

QString Str(const std::string& s) { return QString::fromStdString(s); }

std::unique_ptr<PlotView> NewPlot() {
  auto plot = std::make_unique<PlotView>();
  plot->setAttribute(Qt::WA_DontShowOnScreen);
  return plot;
}

void ValidationTable(ReportWriter& r, const ValidationReport& v) {
  QList<QStringList> rows{{QStringLiteral("output"), QStringLiteral("n"), QStringLiteral("RMSE"),
                           QStringLiteral("max |e|"), QStringLiteral("p95 |e|"),
                           QStringLiteral("bias"), QStringLiteral("unresolved")}};
  const struct {
    const char* name;
    const ErrorStats* e;
    double scale;
    int digits;
  } outputs[] = {{"alpha (deg)", &v.alpha_deg, 1.0, 4},
                 {"beta (deg)", &v.beta_deg, 1.0, 4},
                 {"q (%)", &v.q_rel, 100.0, 3}};
  for (const auto& o : outputs) {
    rows.push_back({QString::fromLatin1(o.name), QString::number(o.e->n),
                    Num(o.scale * o.e->rmse, o.digits), Num(o.scale * o.e->max_abs, o.digits),
                    Num(o.scale * o.e->p95_abs, o.digits), Num(o.scale * o.e->bias, o.digits),
                    QString::number(o.e->invalid)});
  }
  r.table(rows, {0.22, 0.1, 0.13, 0.13, 0.13, 0.13, 0.16});
}

QString MethodLetter(SurfaceMethod m) {
  return m == SurfaceMethod::kLocal ? QStringLiteral("l") : QStringLiteral("p");
}

// Issue 21: the points the outlier pass flagged, and the validation without the flagged ones.
void FlaggedPoints(ReportWriter& r, const std::vector<calibration::SpeedFitReport>& reports) {
  QList<QStringList> rows{{QStringLiteral("file"), QStringLiteral("line"), QStringLiteral("alpha"),
                           QStringLiteral("beta"), QStringLiteral("set"),
                           QStringLiteral("reason")}};
  for (const auto& s : reports) {
    for (auto [list, set] : {std::pair{&s.flagged_fit, "left out of the fit"},
                             std::pair{&s.flagged_validation, "validation"}}) {
      for (const auto& p : *list) {
        rows.push_back({Str(std::filesystem::path(s.source).filename().string()),
                        QString::number(p.line), Num(p.alpha_deg, 2), Num(p.beta_deg, 2),
                        QString::fromLatin1(set), Str(p.reason)});
      }
    }
  }
  if (rows.size() == 1) return;
  r.heading(QStringLiteral("Points flagged as bad"));
  r.table(rows, {0.2, 0.07, 0.08, 0.08, 0.17, 0.4});
  for (const auto& s : reports) {
    if (s.flagged_validation.empty()) continue;
    r.paragraph(QStringLiteral("%1 without its %2 flagged validation point(s):")
                    .arg(Str(std::filesystem::path(s.source).filename().string()))
                    .arg(s.flagged_validation.size()));
    ValidationTable(r, s.validation_without_flagged);
  }
}

}  // namespace

std::unique_ptr<ReportWriter> BuildCalibrationReport(const calibration::CalibrationReportData& d) {
  const auto& doc = d.document;
  const auto& cal = doc.calibration;
  const QString title = QStringLiteral("Calibration report: probe %1, version %2")
                            .arg(Str(d.probe.name))
                            .arg(d.record.version);
  auto r = std::make_unique<ReportWriter>(title);
  r->heading(title);
  QString about = QStringLiteral(
                      "Probe %1 (serial %2, %3). Coefficients %4, %5 surfaces, %6 speed(s). "
                      "Created %7 by %8.")
                      .arg(Str(d.probe.name), Str(cal.probe.serial), Str(cal.probe.model),
                           Str(std::string(ToString(cal.coefficients))), Str(d.record.method))
                      .arg(cal.speeds.size())
                      .arg(Str(doc.provenance.created_utc), Str(doc.provenance.software));
  if (!d.sweeps.empty()) {
    QStringList sweeps;
    for (const auto& s : d.sweeps) {
      sweeps << QStringLiteral("%1 (%2, %3 points)")
                    .arg(s.id)
                    .arg(Str(s.source))
                    .arg(s.planned_points);
    }
    about += QStringLiteral(" Fitted from sweep(s) ") + sweeps.join(QStringLiteral(", ")) + '.';
  }
  r->paragraph(about);

  r->heading(QStringLiteral("Conditions"));
  QList<QStringList> conditions{
      {QStringLiteral("Mach (nom.)"), QStringLiteral("q Pa"), QStringLiteral("p kPa"),
       QStringLiteral("T K"), QStringLiteral("rho"), QStringLiteral("U m/s"), QStringLiteral("Re"),
       QStringLiteral("fit"), QStringLiteral("cone"), QStringLiteral("orders a/b/t/s")}};
  for (const auto& s : cal.speeds) {
    const auto& c = s.conditions;
    const auto o = s.Orders();
    conditions.push_back(
        {QStringLiteral("%1 (%2)").arg(Num(c.mach, 4), Num(c.mach_nominal, 2)),
         Num(c.dynamic_pressure_pa, 1), Num(c.static_pressure_pa / 1000.0, 2),
         Num(c.temperature_k, 1), Num(c.density_kg_m3, 4), Num(c.speed_m_s, 2),
         std::isfinite(c.reynolds) ? QString::number(c.reynolds, 'g', 3) : QStringLiteral("-"),
         QString::number(s.n_fit), Num(s.max_cone_deg, 1),
         QStringLiteral("%1%5/%2%6/%3%7/%4%8")
             .arg(o[0])
             .arg(o[1])
             .arg(o[2])
             .arg(o[3])
             .arg(MethodLetter(s.methods[0]), MethodLetter(s.methods[1]),
                  MethodLetter(s.methods[2]), MethodLetter(s.methods[3]))});
  }
  r->table(conditions, {0.15, 0.08, 0.08, 0.07, 0.08, 0.08, 0.1, 0.07, 0.08, 0.21});
  r->paragraph(
      QStringLiteral("rho in kg/m3; fit: fit points; cone: widest calibrated cone angle "
                     "(deg); orders of the alpha, beta, Cp_total and Cp_static "
                     "surfaces, p = polynomial order, l = local degree (chosen per output by "
                     "leave-one-out cross-validation with method auto)."));

  if (doc.validation) {
    r->heading(QStringLiteral("Validation on points the fit never saw"));
    ValidationTable(*r, *doc.validation);
  }
  FlaggedPoints(*r, doc.speed_reports);
  for (const auto& w : doc.warnings) r->paragraph(QStringLiteral("Warning: ") + Str(w));
  if (doc.uncertainty) {
    const auto& u = *doc.uncertainty;
    r->paragraph(QStringLiteral("Uncertainty of the fit (%1 Monte Carlo draws, transducers %2 Pa): "
                                "median / max sigma alpha %3 / %4 deg, beta %5 / %6 deg, |U| %7 / "
                                "%8 %.")
                     .arg(u.draws)
                     .arg(Num(u.transducer_sigma_pa, 2), Num(u.median_sigma_alpha_deg, 4),
                          Num(u.max_sigma_alpha_deg, 4), Num(u.median_sigma_beta_deg, 4),
                          Num(u.max_sigma_beta_deg, 4), Num(100 * u.median_sigma_speed_rel, 3),
                          Num(100 * u.max_sigma_speed_rel, 3)));
  }

  if (!d.points.empty()) {
    r->heading(QStringLiteral("Calibration grid and coefficients"));
    std::vector<std::unique_ptr<PlotView>> row;
    row.push_back(NewPlot());
    DrawMeasuredGrid(row.back().get(), d.points);
    row.push_back(NewPlot());
    DrawSpider(row.back().get(), d.points, cal.coefficients, cal.probe.ports);
    r->plots(std::move(row), 300);
  }
  for (std::size_t k = 0; k < cal.speeds.size() && k < 3; ++k) {
    const auto& s = cal.speeds[k];
    r->heading(QStringLiteral("Fitted surfaces at Mach %1").arg(Num(s.conditions.mach, 3)));
    std::vector<std::unique_ptr<PlotView>> row;
    row.push_back(NewPlot());
    DrawCoefficientSurface(row.back().get(), s, SurfaceOutput::kAlpha,
                           QStringLiteral("alpha (deg)"));
    row.push_back(NewPlot());
    DrawCoefficientSurface(row.back().get(), s, SurfaceOutput::kBeta, QStringLiteral("beta (deg)"));
    r->plots(std::move(row), 280);
  }
  if (doc.validation && !doc.validation->bins.empty()) {
    r->heading(
        QStringLiteral("Validation error per %1 deg bin").arg(doc.validation->bin_width_deg));
    std::vector<std::unique_ptr<PlotView>> row;
    row.push_back(NewPlot());
    DrawErrorMap(row.back().get(), *doc.validation, true, QStringLiteral("alpha RMSE (deg)"));
    row.push_back(NewPlot());
    DrawErrorMap(row.back().get(), *doc.validation, false, QStringLiteral("beta RMSE (deg)"));
    r->plots(std::move(row), 280);
  }

  r->heading(QStringLiteral("Provenance"));
  QList<QStringList> sources{
      {QStringLiteral("source"), QStringLiteral("sha256"), QStringLiteral("bytes")}};
  for (const auto& s : doc.provenance.sources) {
    sources.push_back({Str(s.path), Str(s.sha256.substr(0, 16)), QString::number(s.bytes)});
  }
  if (sources.size() > 1) r->table(sources, {0.6, 0.25, 0.15});
  r->paragraph(QStringLiteral("Command: ") + Str(doc.provenance.command));
  r->paragraph(QStringLiteral("Library record: calibration id %1, probe id %2, created %3.")
                   .arg(d.record.id)
                   .arg(d.probe.id)
                   .arg(Str(d.record.created_utc)));
  return r;
}

}  // namespace probecal::ui
