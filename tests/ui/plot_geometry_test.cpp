// The plots' geometry and export, as the GUI panels and the PDF reports draw them (issue 20):
// legends that name only what is shown and cover no data, fitted surfaces masked outside the
// calibrated region, error maps with whole bins; every plot exports PNG and PDF.
#include <QFileInfo>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <vector>

#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/calibration/sweep_point.hpp"
#include "probecal/ui/calibration_plots.hpp"
#include "probecal/ui/legend_placement.hpp"
#include "probecal/ui/live_trace_plot.hpp"
#include "probecal/ui/plot_view.hpp"

using namespace probecal;

class PlotGeometryTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() { QVERIFY(dir_.isValid()); }

  // Issue 20: the measured grid's legend names only the kinds of point it shows (no empty
  // "drift re-visits" entry on a sweep without references).
  void Issue20GridLegendHasNoEmptyEntries() {
    ui::PlotView plot;
    plot.resize(640, 400);
    std::vector<calibration::SweepPoint> points(3);
    points[0].kind = calibration::PointKind::kGrid;
    points[1].kind = calibration::PointKind::kValidation;
    points[2].kind = calibration::PointKind::kGrid;
    for (std::size_t k = 0; k < points.size(); ++k) {
      points[k].alpha_deg = static_cast<double>(k);
      points[k].beta_deg = -static_cast<double>(k);
    }
    const auto names = [&plot] {
      QStringList n;
      for (int i = 0; i < plot.legend->itemCount(); ++i) {
        auto* item = qobject_cast<QCPPlottableLegendItem*>(plot.legend->item(i));
        if (item != nullptr) n << item->plottable()->name();
      }
      return n;
    };
    ui::DrawMeasuredGrid(&plot, points);
    QCOMPARE(names(), (QStringList{QStringLiteral("grid (fitted)"),
                                   QStringLiteral("validation (held out)")}));
    points.push_back(points[0]);
    points.back().kind = calibration::PointKind::kReference;
    ui::DrawMeasuredGrid(&plot, points);
    QCOMPARE(names().size(), 3);
    QVERIFY(names().contains(QStringLiteral("drift re-visits")));
  }

  // Issue 20: a fitted surface's map is empty outside the calibrated region, corners included
  // (a polynomial folding back into the cone there drew specks), and the validation error map
  // shows its outer bins whole (the axes ended at their centres).
  void Issue20SurfaceMaskAndWholeErrorBins() {
    auto pcf = calibration::ReadPcfFile(PROBECAL_SOURCE_DIR
                                        "/tests/data/calibration/aeroprobe-nasa-16328/16328-3/"
                                        "16328-3_M100.csv");
    QVERIFY(pcf.has_value());
    const ProbeDescription probe = calibration::ProbeFromPcf(*pcf);
    auto fit = calibration::FitProbeCalibration(
        probe, {calibration::SpeedDataFromPcf(*pcf, probe.ports)}, calibration::FitOptions{});
    QVERIFY(fit.has_value());
    ui::PlotView plot;
    plot.resize(500, 500);
    QVERIFY(ui::DrawCoefficientSurface(&plot, fit->calibration.speeds.front(),
                                       SurfaceOutput::kAlpha, QStringLiteral("alpha")));
    auto* map = qobject_cast<QCPColorMap*>(plot.plottable(0));
    QVERIFY(map != nullptr);
    const int n = map->data()->keySize();
    int corner_cells = 0;
    for (int ci : {0, n - 6}) {
      for (int cj : {0, n - 6}) {
        for (int i = ci; i < ci + 6; ++i) {
          for (int j = cj; j < cj + 6; ++j) corner_cells += std::isfinite(map->data()->cell(i, j));
        }
      }
    }
    QCOMPARE(corner_cells, 0);
    QVERIFY(std::isfinite(map->data()->cell(n / 2, n / 2)));

    ValidationReport report;
    report.bin_width_deg = 5.0;
    for (double a : {-20.0, -15.0, 10.0, 15.0}) {
      AngleBinStats bin;
      bin.alpha_lo_deg = a, bin.alpha_hi_deg = a + 5.0;
      bin.beta_lo_deg = -a / 2.0 - 5.0, bin.beta_hi_deg = -a / 2.0;
      bin.alpha_deg.rmse = bin.beta_deg.rmse = 0.01 + 1e-3 * a;
      report.bins.push_back(bin);
    }
    ui::DrawErrorMap(&plot, report, true, QStringLiteral("alpha RMSE"));
    QCOMPARE(plot.yAxis->range().lower, -20.0);
    QCOMPARE(plot.yAxis->range().upper, 20.0);
    QCOMPARE(plot.xAxis->range().lower, -12.5);
    QCOMPARE(plot.xAxis->range().upper, 10.0);
  }

  // Issue 20: legends cover no data, on the measured grid (a disc of points with the legend
  // wider than its empty corners) and on traces that fill the whole axis rect, at a report's
  // plot size and at another.
  void Issue20LegendsCoverNoData() {
    std::vector<calibration::SweepPoint> points;
    for (int a = -20; a <= 20; a += 2) {
      for (int b = -20; b <= 20; b += 2) {
        if (a * a + b * b > 400) continue;
        calibration::SweepPoint p;
        p.kind =
            (a + b) % 8 == 0 ? calibration::PointKind::kValidation : calibration::PointKind::kGrid;
        p.alpha_deg = a, p.beta_deg = b;
        points.push_back(p);
      }
    }
    for (const QSize size : {QSize(330, 280), QSize(640, 300)}) {
      ui::PlotView grid;
      ui::DrawMeasuredGrid(&grid, points);
      ui::PlaceLegendClear(&grid, size);
      QCOMPARE(ui::PointsUnderLegend(&grid, size), 0);
      QVERIFY(grid.yAxis->range().contains(20.0) && grid.yAxis->range().contains(-20.0));

      ui::PlotView trace;
      for (int g = 0; g < 2; ++g) {
        QCPGraph* line = trace.addGraph();
        line->setName(g == 0 ? QStringLiteral("INS ground speed") : QStringLiteral("airspeed"));
        for (int i = 0; i <= 2000; ++i) {
          line->addData(0.1 * i, 18.0 + 3.0 * std::sin(0.01 * i + g));
        }
      }
      trace.legend->setVisible(true);
      trace.rescaleAxes();
      QVERIFY(ui::PointsUnderLegend(&trace, size) > 0);  // where QCustomPlot puts it
      ui::PlaceLegendClear(&trace, size);
      QCOMPARE(ui::PointsUnderLegend(&trace, size), 0);
      ui::PlaceLegendClear(&trace, size);  // again: the room is not made twice
      QVERIFY(trace.yAxis->range().upper < 21.0 + 0.6 * 6.0);
    }
  }

  // Every plot exports PNG and PDF.
  void PlotsExportPngAndPdf() {
    ui::LiveTracePlot plot({QStringLiteral("a"), QStringLiteral("b")});
    plot.resize(640, 400);
    const std::vector<double> t{0.0, 0.1, 0.2}, a{1, 2, 3}, b{3, 2, 1};
    plot.append(t, {a, b});
    QVERIFY(plot.refresh());
    for (const char* name : {"trace.png", "trace.pdf"}) {
      const QString path = dir_.filePath(QString::fromLatin1(name));
      QVERIFY(plot.exportTo(path).has_value());
      QVERIFY(QFileInfo(path).size() > 1000);
    }
    QVERIFY(!plot.exportTo(dir_.filePath(QStringLiteral("trace.txt"))).has_value());
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(PlotGeometryTest)
#include "plot_geometry_test.moc"
