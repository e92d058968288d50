// Issue 20: every panel of the workstation at its default size (1400 x 900) and every plot of the
// flight report, checked from QCustomPlot's own geometry and the tables' font metrics: no legend
// over a plotted point or segment, every point and error bar inside its axis rect, an empty plot
// showing its placeholder (not empty axes), no table text elided, no horizontal scroll bar. The
// flight is a short stepped flight with the paper's biases (three loiter levels, a sonic at 15 m).
#include <QComboBox>
#include <QCoreApplication>
#include <QScrollBar>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <nlohmann/json.hpp>

#include "layout_checks.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "probecal/calibration/synthetic_flight_files.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/ui/fit_panel.hpp"
#include "probecal/ui/flight_panel.hpp"
#include "probecal/ui/flight_report.hpp"
#include "probecal/ui/legend_placement.hpp"
#include "probecal/ui/main_window.hpp"
#include "probecal/ui/plot_view.hpp"

using namespace probecal;

using probecal::ui_test::PlotProblems;
using probecal::ui_test::WindowProblems;

class LayoutGeometryTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() { QVERIFY(dir_.isValid()); }

  // Issue 20: before any data, every panel's plots say what will appear there.
  void Issue20EmptyPanelsShowPlaceholdersAndFit() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("empty.db")));
    w.resize(1400, 900);
    w.show();
    const QStringList problems = WindowProblems(w);
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));
  }

  // Issue 20: a processed stepped flight in the Flight panel and its report: legends clear of
  // the data, points inside their axes, the profiles per level with the height above ground and
  // the ground reference at its height.
  void Issue20FlightPanelAndReportGeometry() {
    auto scenario = nlohmann::json::parse(
        ReadFileBytes(PROBECAL_SOURCE_DIR "/resources/flights/stepped-turbulent.json").value());
    scenario["duration_s"] = 330;
    scenario["trajectory"]["levels"] = nlohmann::json::parse(
        R"([{"altitude_agl_m": 25, "dwell_s": 100}, {"altitude_agl_m": 60, "dwell_s": 90},
            {"altitude_agl_m": 100, "dwell_s": 90}])");
    auto options = sim::ParseSimulationOptions(scenario);
    QVERIFY2(options.has_value(), options ? "" : options.error().ToString().c_str());
    auto flight = sim::SimulateFlight(*options);
    QVERIFY(flight.has_value());
    const QString dir = dir_.filePath(QStringLiteral("stepped"));
    QVERIFY(calibration::WriteSyntheticFlightFiles(*flight, dir.toStdString(), {}).has_value());

    ui::MainWindow w(dir_.filePath(QStringLiteral("flight.db")));
    w.resize(1400, 900);
    w.show();
    ui::FlightPanel* panel = w.flightPanel();
    panel->setConfigPath(dir + QStringLiteral("/flight.json"));
    QSignalSpy done(panel, &ui::FlightPanel::processingFinished);
    QVERIFY(panel->startProcessing());
    QVERIFY(done.wait(300000));
    QVERIFY2(done.last().at(0).toBool(), qPrintable(panel->lastError()));
    const calibration::FlightAnalysis& a = *panel->outcome().analysis;
    QCOMPARE(a.profile_before.size(), std::size_t{3});
    QCOMPARE(a.profile_after.size(), std::size_t{3});
    QCOMPARE(QString::fromStdString(a.height_label), QStringLiteral("height above ground (m)"));
    for (std::size_t k = 0; k < 3; ++k) {
      const double truth[] = {25.0, 60.0, 100.0};
      QVERIFY(std::abs(a.profile_before[k].altitude_m - a.height_datum_m - truth[k]) < 3.0);
      QVERIFY(a.profile_before[k].speed_sem_mps > 0.0);
      QVERIFY(a.profile_before[k].speed_sem_mps < a.profile_before[k].speed_sd_mps);
    }
    QVERIFY(a.reference_wind && a.reference_wind->height_m);
    QCOMPARE(*a.reference_wind->height_m, 15.0);

    // The clock offsets with their uncertainties and the reference's lag (issue 24) in the panel.
    QCOMPARE(panel->offsetTable()->rowCount(), static_cast<int>(a.aligned.offsets.size()));
    QVERIFY(panel->offsetTable()->rowCount() >= 2);
    QVERIFY(panel->offsetTable()->item(0, 0)->toolTip().size() > 5);  // the signals tied
    const auto probe =
        panel->offsetTable()->findItems(QStringLiteral("probe_daq"), Qt::MatchExactly);
    QCOMPARE(probe.size(), 1);
    const QString lag = panel->offsetTable()->item(probe[0]->row(), 5)->text();
    QVERIFY2(lag.contains(QStringLiteral("±")), qPrintable(lag));
    QStringList problems = WindowProblems(w);
    const auto report = ui::BuildFlightReport(a);
    int k = 0;
    for (const auto& plot : report->plotViews()) {
      problems << PlotProblems(plot.get(), QStringLiteral("flight report plot %1").arg(k++));
    }
    QVERIFY(k >= 5);
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));
  }

  // Issue 20: the Fit panel starts on a probe of the library (it started empty while the Sweep
  // panel preselected Kirk).
  void Issue20FitPanelStartsOnALibraryProbe() {
    const QString db = dir_.filePath(QStringLiteral("probes.db"));
    {
      auto store = calibration::ProbeStore::Open(db.toStdString());
      QVERIFY(store.has_value());
      calibration::ProbeRecord spock;
      spock.name = "Spock";
      QVERIFY(store->AddProbe(spock).has_value());
    }
    ui::MainWindow w(db);
    const auto* box = w.fitPanel()->findChild<QComboBox*>(QStringLiteral("fit_probe"));
    QVERIFY(box != nullptr);
    QCOMPARE(box->currentText(), QStringLiteral("Spock"));
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(LayoutGeometryTest)
#include "layout_geometry_test.moc"
