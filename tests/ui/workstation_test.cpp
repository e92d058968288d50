// Issue #8 acceptance 1 and 2: the real widgets of the workstation, driven by clicks on the
// offscreen platform, against the simulated rig in virtual time. A sweep is started, its points
// arrive, it is paused and resumed, finishes, is fitted and stored, without the CLI; the
// emergency stop pressed in the GUI kills a move within 100 ms of simulated time.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

#include <nlohmann/json.hpp>

#include "probecal/core/file_io.hpp"

#include "layout_checks.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/calibration_report.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "probecal/calibration/sweep_plan.hpp"
#include "probecal/calibration/synthetic_flight_files.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/traverse/simulated_rig.hpp"
#include "probecal/ui/calibration_report.hpp"
#include "probecal/ui/fit_panel.hpp"
#include "probecal/ui/flight_panel.hpp"
#include "probecal/ui/live_trace_plot.hpp"
#include "probecal/ui/main_window.hpp"
#include "probecal/ui/plot_view.hpp"
#include "probecal/ui/probe_library_panel.hpp"
#include "probecal/ui/rig_controller.hpp"
#include "probecal/ui/rig_panel.hpp"
#include "probecal/ui/sweep_panel.hpp"

using namespace probecal;

namespace {

QPushButton* Button(QWidget* root, const char* name) {
  auto* b = root->findChild<QPushButton*>(QString::fromLatin1(name));
  if (b == nullptr) qFatal("no button %s", name);
  return b;
}

void Click(QWidget* root, const char* name) {
  QPushButton* b = Button(root, name);
  QVERIFY2(b->isEnabled(), name);
  QTest::mouseClick(b, Qt::LeftButton);
}

// The demo plan, coarser: 8 x 8 grid points, 5 x 5 held-out validation points, 2 re-visits.
calibration::SweepPlan SmallPlan() {
  auto plan = calibration::ReadSweepPlan(PROBECAL_SOURCE_DIR "/resources/plans/demo-coarse.json");
  if (!plan) qFatal("demo plan: %s", plan.error().ToString().c_str());
  plan->grid.pitch = {-14, 14, 4};
  plan->grid.yaw = {-14, 14, 4};
  plan->validation->pitch = {-12, 12, 6};
  plan->validation->yaw = {-12, 12, 6};
  return *plan;
}

// Opens the simulated rig from the Rig panel, connects and homes it with the buttons.
void OpenConnectHome(ui::MainWindow& w) {
  w.tabs()->setCurrentWidget(w.rigPanel());
  w.findChild<QCheckBox*>(QStringLiteral("simulated_rig"))->setChecked(true);
  Click(w.rigPanel(), "open_rig");
  QVERIFY2(w.rig()->isOpen(), qPrintable(w.rigPanel()->lastError()));
  QVERIFY(w.findChild<QLabel*>(QStringLiteral("simulated_badge"))->isVisible());
  QSignalSpy jobs(w.rig(), &ui::RigController::jobFinished);
  Click(w.rigPanel(), "connect_rig");
  QVERIFY(jobs.wait(30000));
  QCOMPARE(jobs.last().at(1).toBool(), true);
  Click(w.rigPanel(), "home_rig");
  QVERIFY(jobs.wait(60000));
  QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
}

}  // namespace

class WorkstationTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // QSettings of the tests stay apart
    QVERIFY(dir_.isValid());
  }

  // Acceptance 1.
  void SweepPauseResumeFitStore() {
    const QString db = dir_.filePath(QStringLiteral("sweep.db"));
    ui::MainWindow w(db);
    w.resize(1400, 900);
    w.show();
    OpenConnectHome(w);
    if (QTest::currentTestFailed()) return;

    ui::SweepPanel* sweep = w.sweepPanel();
    w.tabs()->setCurrentWidget(sweep);
    sweep->setProbeName(QStringLiteral("Kirk"));
    sweep->setPlan(SmallPlan());
    const QString preview = sweep->findChild<QLabel*>(QStringLiteral("plan_preview"))->text();
    QVERIFY2(preview.startsWith(QStringLiteral("91 points (grid 64, references 2, validation 25)")),
             qPrintable(preview));
    QSignalSpy finished(sweep, &ui::SweepPanel::sweepFinished);
    Click(sweep, "start_sweep");
    QVERIFY2(sweep->state() == ui::SweepPanel::State::kRunning, qPrintable(sweep->lastError()));

    QTRY_VERIFY_WITH_TIMEOUT(sweep->pointsReceived() >= 5, 60000);
    Click(sweep, "pause_sweep");
    QTRY_VERIFY_WITH_TIMEOUT(sweep->state() == ui::SweepPanel::State::kPaused, 30000);
    const int at_pause = sweep->pointsReceived();
    QTest::qWait(300);  // paused: nothing arrives (the runner waits at its checkpoint)
    QCOMPARE(sweep->pointsReceived(), at_pause);
    QVERIFY(Button(sweep, "resume_sweep")->isEnabled());
    Click(sweep, "resume_sweep");
    QTRY_VERIFY_WITH_TIMEOUT(sweep->state() == ui::SweepPanel::State::kRunning, 30000);

    QVERIFY(finished.wait(300000));
    QCOMPARE(finished.last().at(1).toBool(), true);
    QCOMPARE(sweep->pointsReceived(), 91);
    QVERIFY(sweep->pressurePlot()->stats().received > 0);
    QCOMPARE(sweep->pressurePlot()->graph(0)->dataCount(),
             static_cast<int>(sweep->pressurePlot()->stats().in_window));
    QCOMPARE(sweep->spiderPlot()->graph(0)->dataCount(), 91);
    QCOMPARE(sweep->gridPlot()->graph(1)->dataCount(), 91);

    ui::FitPanel* fit = w.fitPanel();
    w.tabs()->setCurrentWidget(fit);
    QSignalSpy fitted(fit, &ui::FitPanel::fitFinished);
    Click(fit, "fit");
    QVERIFY(fitted.wait(120000));
    QVERIFY2(fitted.last().at(0).toBool(), qPrintable(fit->lastError()));
    const auto& result = *fit->outcome().fit;
    QVERIFY(result.gate.passed);
    QCOMPARE(result.n_validation, std::size_t{25});
    QVERIFY(result.validation.alpha_deg.rmse < 0.2);
    QVERIFY(result.validation.beta_deg.rmse < 0.2);
    Click(fit, "accept");
    QCOMPARE(fit->storedVersion(), 1);
    // Issue 20: the Sweep panel with its 91 points and the Fit panel with its surfaces and error
    // maps, at the default size: legends clear, points inside, tables readable.
    const QStringList problems = ui_test::WindowProblems(w);
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));

    auto store = calibration::ProbeStore::Open(db.toStdString());
    QVERIFY(store.has_value());
    auto probe = store->FindProbe("Kirk");
    QVERIFY(probe.has_value());
    auto versions = store->ListCalibrations(probe->id);
    QVERIFY(versions.has_value());
    QCOMPARE(versions->size(), std::size_t{1});
    auto sweeps = store->ListSweeps(probe->id);
    QCOMPARE(sweeps->size(), std::size_t{1});
    QCOMPARE(sweeps->front().status, calibration::SweepStatus::kComplete);
  }

  // Acceptance 2: the GUI's emergency stop kills a move within 100 ms of simulated time.
  void EmergencyStopKillsMotionWithin100ms() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("estop.db")));
    w.show();
    OpenConnectHome(w);
    if (QTest::currentTestFailed()) return;
    traverse::SimulatedRig* sim = w.rig()->session()->simulator();
    const auto clock = w.rig()->session()->clock();
    const double start = sim->TrueStage().pitch_deg;  // at the home switch, -20 deg
    // Real time from here on: the press happens within milliseconds of the decision to press.
    w.findChild<QComboBox*>(QStringLiteral("sim_speed"))->setCurrentIndex(2);
    w.findChild<QDoubleSpinBox*>(QStringLiteral("jog_step"))->setValue(20.0);
    QSignalSpy jobs(w.rig(), &ui::RigController::jobFinished);
    QSignalSpy status(w.rig(), &ui::RigController::statusChanged);
    Click(w.rigPanel(), "jog_pitch_plus");
    // Wait (real time, no event loop needed) for the cruise: past the 0.6 deg of acceleration.
    QElapsedTimer real;
    real.start();
    while (sim->TrueStage().pitch_deg < start + 2.0 && real.elapsed() < 30000) {
      QThread::usleep(100);
    }
    QVERIFY(sim->MotorsMoving());
    const double t_press = probecal::ToSeconds(clock->Now());
    const double at_press = sim->TrueStage().pitch_deg;
    QTest::mouseClick(Button(w.rigPanel(), "emergency_stop"), Qt::LeftButton);
    QVERIFY(w.rig()->session()->emergency_stop_latched());
    QVERIFY(jobs.wait(30000));
    // The killed jog first, then the kill the press sent as its own job (issue 23).
    QCOMPARE(jobs.first().at(0).toString(), QStringLiteral("jog"));
    QCOMPARE(jobs.first().at(1).toBool(), false);
    QVERIFY(jobs.first().at(2).toString().contains(QStringLiteral("emergency stop")));
    // The Rig panel followed the jog while it ran: snapshots of the move in progress.
    int in_motion = 0;
    for (const auto& s : status) {
      const auto snap = s.at(0).value<calibration::RigSnapshot>();
      if (!snap.in_motion || !snap.status) continue;
      QCOMPARE(QString::fromStdString(snap.job), QStringLiteral("jog"));
      const double p = snap.status->pitch.position_deg;
      QVERIFY2(p >= start - 1e-6 && p < start + 19.0, qPrintable(QString::number(p)));
      ++in_motion;
    }
    QVERIFY(in_motion >= 1);  // at most one per 50 ms of real time (RigSession tests count them)
    // The first snapshot after the job: taken right after the kill, before any idle time.
    // The first snapshot after the job carries the press and kill times of the latch.
    auto latch = [&]() -> std::optional<calibration::RigSnapshot> {
      for (const auto& s : status) {
        const auto snap = s.at(0).value<calibration::RigSnapshot>();
        if (snap.job.empty() && snap.estop_kill_s) return snap;
      }
      return std::nullopt;
    };
    QTRY_VERIFY_WITH_TIMEOUT(latch().has_value(), 5000);
    const double pressed = *latch()->estop_press_s;
    const double killed = *latch()->estop_kill_s;
    QVERIFY2(
        pressed >= t_press && pressed - t_press < 0.050,
        qPrintable(QStringLiteral("press registered %1 s after the click").arg(pressed - t_press)));
    QVERIFY2(killed >= pressed && killed - pressed <= 0.100,
             qPrintable(QStringLiteral("killed %1 s after the press").arg(killed - pressed)));
    qInfo("e-stop: motors killed %.3f s (rig clock) after the press", killed - pressed);
    QVERIFY(!sim->MotorsMoving());
    const double travelled = sim->TrueStage().pitch_deg - at_press;
    QVERIFY2(travelled < 6.0 * 0.150,  // 6 deg/s; the published position may lag one poll
             qPrintable(QStringLiteral("travelled %1 deg after the press").arg(travelled)));
    QVERIFY(sim->TrueStage().pitch_deg < start + 19.0);  // nowhere near the jog's target

    // The press also sends the kill as its own job (issue 23); wait for it before going on.
    auto killed_job = [&] {
      for (const auto& j : jobs) {
        if (j.at(0).toString() == QLatin1String(calibration::RigSession::kEmergencyStopJob)) {
          return j.at(1).toBool();
        }
      }
      return false;
    };
    QTRY_VERIFY_WITH_TIMEOUT(killed_job(), 30000);
    QVERIFY(w.rig()->session()->Idle());
    // Latched: nothing moves; after release the traverse must be homed again.
    Click(w.rigPanel(), "jog_pitch_plus");
    QVERIFY(jobs.wait(30000));
    QCOMPARE(jobs.last().at(1).toBool(), false);
    Click(w.rigPanel(), "release_estop");
    Click(w.rigPanel(), "jog_pitch_plus");
    QVERIFY(jobs.wait(30000));
    QCOMPARE(jobs.last().at(1).toBool(), false);
    QVERIFY(jobs.last().at(2).toString().contains(QStringLiteral("home")));
    Click(w.rigPanel(), "home_rig");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    // From the reference switches (beyond the soft limits) a small jog of one axis works: it
    // moves towards the range and leaves the other axis at its switch.
    w.findChild<QComboBox*>(QStringLiteral("sim_speed"))->setCurrentIndex(0);
    w.findChild<QDoubleSpinBox*>(QStringLiteral("jog_step"))->setValue(1.0);
    const traverse::StageAngles home = sim->TrueStage();
    Click(w.rigPanel(), "jog_pitch_plus");
    QVERIFY(jobs.wait(30000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    QVERIFY(std::abs(sim->TrueStage().pitch_deg - (home.pitch_deg + 1.0)) < 0.05);
    QVERIFY(std::abs(sim->TrueStage().yaw_deg - home.yaw_deg) < 1e-9);
  }

  // Issue 23: the emergency stop pressed while the stage stands still kills the motors (its own
  // job), unhomes both axes (the panel shows no position, no flow angles), and every move is
  // refused with the first reason that applies; Home then shows the stage as it travels.
  void EmergencyStopAtStandstillUnhomesAndNamesTheReason() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("estop-idle.db")));
    w.show();
    OpenConnectHome(w);
    if (QTest::currentTestFailed()) return;
    auto* flow = w.rigPanel()->findChild<QLabel*>(QStringLiteral("flow_angles"));
    QVERIFY(flow != nullptr);
    QTRY_VERIFY_WITH_TIMEOUT(flow->text().contains(QStringLiteral("alpha")), 5000);
    QSignalSpy jobs(w.rig(), &ui::RigController::jobFinished);
    QTest::mouseClick(Button(w.rigPanel(), "emergency_stop"), Qt::LeftButton);
    QVERIFY(jobs.wait(30000));
    QCOMPARE(jobs.last().at(0).toString(),
             QString::fromLatin1(calibration::RigSession::kEmergencyStopJob));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    QTRY_VERIFY_WITH_TIMEOUT(flow->text().contains(QStringLiteral("unknown")), 5000);
    const auto labels = w.rigPanel()->findChildren<QLabel*>();
    const auto shows = [&](const QString& text) {
      for (const QLabel* l : labels) {
        if (l->text().contains(text)) return true;
      }
      return false;
    };
    QTRY_VERIFY_WITH_TIMEOUT(shows(QStringLiteral("unknown  NOT HOMED")), 5000);
    Click(w.rigPanel(), "jog_yaw_plus");
    QVERIFY(jobs.wait(30000));
    QCOMPARE(jobs.last().at(1).toBool(), false);
    QVERIFY2(jobs.last().at(2).toString().contains(QStringLiteral("emergency stop latched")),
             qPrintable(jobs.last().at(2).toString()));
    Click(w.rigPanel(), "release_estop");
    Click(w.rigPanel(), "jog_yaw_plus");
    QVERIFY(jobs.wait(30000));
    QCOMPARE(jobs.last().at(1).toBool(), false);
    QVERIFY2(jobs.last().at(2).toString().contains(QStringLiteral("not homed")),
             qPrintable(jobs.last().at(2).toString()));
    QSignalSpy status(w.rig(), &ui::RigController::statusChanged);
    Click(w.rigPanel(), "home_rig");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    int homing = 0;
    for (const auto& s : status) {
      const auto snap = s.at(0).value<calibration::RigSnapshot>();
      if (snap.in_motion && snap.job == "home" && snap.status) {
        QVERIFY(!snap.status->positions_known());
        ++homing;
      }
    }
    QVERIFY2(homing >= 1, "the reference run was not shown while it ran");
    QTRY_VERIFY_WITH_TIMEOUT(flow->text().contains(QStringLiteral("alpha")), 5000);
    QVERIFY(shows(QStringLiteral("deg  homed")));
  }

  // The Probe library panel: add a probe, import a real Aeroprobe PCF file as its sweep, fit two
  // versions in the Fit panel (polynomial, local), compare them, export each format.
  void ProbeLibraryImportFitCompareExport() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("library.db")));
    w.resize(1400, 900);
    w.show();
    ui::ProbeLibraryPanel* lib = w.libraryPanel();
    w.tabs()->setCurrentWidget(lib);
    QVERIFY(lib->addProbe(QStringLiteral("Spock"), QStringLiteral("16328-1")).has_value());
    QCOMPARE(lib->selectedProbe(), QStringLiteral("Spock"));
    const QString pcf = QStringLiteral(PROBECAL_SOURCE_DIR
                                       "/tests/data/calibration/aeroprobe-nasa-16328/16328-1/"
                                       "16328-1_M100.csv");
    QVERIFY(lib->importPcf(pcf).has_value());
    const auto again = lib->importPcf(pcf);  // the same file twice is refused
    QVERIFY(!again.has_value());
    QVERIFY2(again.error().message.find("sweep") != std::string::npos,
             again.error().message.c_str());

    ui::FitPanel* fit = w.fitPanel();
    fit->setProbeName(QStringLiteral("Spock"));
    QSignalSpy fitted(fit, &ui::FitPanel::fitFinished);
    for (int method = 0; method < 2; ++method) {
      fit->findChild<QComboBox*>(QStringLiteral("fit_method"))->setCurrentIndex(method);
      Click(fit, "fit");
      QVERIFY(fitted.wait(120000));
      QVERIFY2(fitted.last().at(0).toBool(), qPrintable(fit->lastError()));
      Click(fit, "accept");
      QCOMPARE(fit->storedVersion(), method + 1);
    }
    lib->refresh();
    lib->selectProbe(QStringLiteral("Spock"));
    QCOMPARE(lib->versionCount(), 2);
    QCOMPARE(lib->selectedVersion(), std::optional<int>(2));
    QVERIFY(lib->details().contains(QStringLiteral("95 held-out points")));
    QVERIFY(lib->compareVersions(1, 2).has_value());
    QVERIFY(lib->comparePlot()->plottableCount() == 1);
    // Issue 20: every panel with a real calibration in it, and every plot of its report.
    QStringList problems = ui_test::WindowProblems(w);
    {
      auto store =
          calibration::ProbeStore::Open(dir_.filePath(QStringLiteral("library.db")).toStdString());
      QVERIFY(store.has_value());
      auto data = calibration::LoadCalibrationReport(*store, "Spock", 2);
      QVERIFY2(data.has_value(), data ? "" : data.error().ToString().c_str());
      const auto report = ui::BuildCalibrationReport(*data);
      int k = 0;
      for (const auto& plot : report->plotViews()) {
        problems << ui_test::PlotProblems(plot.get(),
                                          QStringLiteral("calibration report plot %1").arg(k++));
      }
      QVERIFY(k >= 4);
    }
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));
    for (const char* name : {"spock-v1.json", "spock-v1.csv", "spock-v1.mat"}) {
      const QString path = dir_.filePath(QString::fromLatin1(name));
      QVERIFY(lib->exportVersion(1, path).has_value());
      QVERIFY(QFileInfo(path).size() > 500);
    }
    auto json = calibration::ReadCalibrationFile(
        dir_.filePath(QStringLiteral("spock-v1.json")).toStdString());
    QVERIFY(json.has_value());
    QCOMPARE(json->calibration.probe.serial, std::string("16328-1"));
    QVERIFY(!lib->exportVersion(1, dir_.filePath(QStringLiteral("spock.txt"))).has_value());
  }

  // The Flight panel on a synthetic 6-minute orbit with the paper's biases injected: processed off
  // the UI thread, the Delta-epsilon table shows the biases recovered.
  void FlightPanelCorrectsASyntheticOrbit() {
    auto scenario = nlohmann::json::parse(
        probecal::ReadFileBytes(PROBECAL_SOURCE_DIR "/resources/flights/orbit-laminar.json")
            .value());
    auto options = sim::ParseSimulationOptions(scenario);
    QVERIFY2(options.has_value(), options ? "" : options.error().ToString().c_str());
    options->duration_s = 360.0;
    options->biases = sim::BiasOptions::Paper000();
    auto flight = sim::SimulateFlight(*options);
    QVERIFY(flight.has_value());
    const QString dir = dir_.filePath(QStringLiteral("flight"));
    QVERIFY(calibration::WriteSyntheticFlightFiles(*flight, dir.toStdString(), {}).has_value());

    ui::MainWindow w(dir_.filePath(QStringLiteral("flight.db")));
    w.show();
    ui::FlightPanel* panel = w.flightPanel();
    w.tabs()->setCurrentWidget(panel);
    panel->setConfigPath(dir + QStringLiteral("/flight.json"));
    QSignalSpy done(panel, &ui::FlightPanel::processingFinished);
    Click(panel, "process_flight");
    QVERIFY(panel->busy());
    QVERIFY(done.wait(300000));
    QVERIFY2(done.last().at(0).toBool(), qPrintable(panel->lastError()));
    const auto& correction = *panel->outcome().analysis->correction;
    QVERIFY(std::abs(correction.parameters.delta_theta_deg - (-6.4)) < 0.2);
    QVERIFY(std::abs(correction.parameters.delta_gamma_deg - 2.1) < 0.2);
    QVERIFY(std::abs(correction.parameters.zeta - 1.07) < 0.01);
    QCOMPARE(panel->biasTable()->rowCount(), 5);
    QVERIFY(panel->biasTable()->item(0, 1)->text().startsWith(QStringLiteral("-6.")));
  }

  // First start: no rig configured -> the simulated rig is offered and chosen.
  void FirstStartOffersTheSimulatedRig() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("first.db")));
    w.show();
    QVERIFY(w.findChild<QLabel*>(QStringLiteral("first_start_hint"))->isVisible());
    QVERIFY(w.findChild<QCheckBox*>(QStringLiteral("simulated_rig"))->isChecked());
  }

  // A bad rig configuration is named in the panel; no session is opened.
  void BadRigConfigurationIsNamed() {
    const QString path = dir_.filePath(QStringLiteral("broken-rig.json"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"schema\": \"probecal.rig\", \"traverse\": ");
    f.close();
    ui::MainWindow w(dir_.filePath(QStringLiteral("bad.db")));
    w.rigPanel()->setConfigPath(path);
    w.findChild<QCheckBox*>(QStringLiteral("simulated_rig"))->setChecked(false);
    Click(w.rigPanel(), "open_rig");
    QVERIFY(!w.rig()->isOpen());
    QVERIFY2(w.rigPanel()->lastError().contains(QStringLiteral("broken-rig.json")),
             qPrintable(w.rigPanel()->lastError()));
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(WorkstationTest)
#include "workstation_test.moc"
