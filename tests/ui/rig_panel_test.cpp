// Issue 23: the Rig panel as a technician at a real rig meets it, on the offscreen platform
// against the simulated rigs: choosing a configuration file unticks "Simulated", Open moves
// nothing in the layout, nothing to jog before a rig is open, the jog step survives a restart,
// a simulated session shows in the title and status bars, a sample shows its pressures, the
// move-to form reaches the stage angles of a flow-angle target within one motor step and moves
// nothing for a target outside the soft limits, the e-stop pressed idle, mid-jog and mid-Home
// (VXM, GRBL), and
// Ctrl+Q closes like the window's close button.
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <optional>
#include <utility>

#include "probecal/core/units.hpp"
#include "probecal/traverse/simulated_rig.hpp"
#include "probecal/ui/main_window.hpp"
#include "probecal/ui/rig_controller.hpp"
#include "probecal/ui/rig_panel.hpp"
#include "probecal/ui/termination_signals.hpp"

using namespace probecal;

namespace {

template <class W>
W* Find(QWidget* root, const char* name) {
  auto* w = root->findChild<W*>(QString::fromLatin1(name));
  if (w == nullptr) qFatal("no widget %s", name);
  return w;
}

void Click(QWidget* root, const char* name) {
  auto* b = Find<QPushButton>(root, name);
  QVERIFY2(b->isEnabled(), name);
  QTest::mouseClick(b, Qt::LeftButton);
}

// Where a widget sits in its window.
QRect Geometry(QWidget* w) { return {w->mapTo(w->window(), QPoint(0, 0)), w->size()}; }

}  // namespace

class RigPanelTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  // The simulated rig of `controller` with a DSA3217 scanner.
  static calibration::RigSessionOptions SimulatedRig(traverse::ControllerKind controller) {
    calibration::RigSessionOptions o;
    o.simulated = true;
    o.rig = traverse::DefaultSimulatedRigConfig(controller, traverse::ScannerKind::kDsa3217);
    return o;
  }

  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(dir_.isValid());
  }

  void ChoosingAConfigurationUnticksSimulated() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("a.db")));
    w.show();
    auto* simulated = Find<QCheckBox>(&w, "simulated_rig");
    simulated->setChecked(true);
    auto* path = w.rigPanel()->findChild<QLineEdit*>();
    QVERIFY(path != nullptr);
    QTest::keyClicks(path,
                     QStringLiteral(PROBECAL_SOURCE_DIR "/resources/rigs/lab-vxm-dsa3217.json"));
    QVERIFY(!simulated->isChecked());
    simulated->setChecked(true);
    w.rigPanel()->setConfigPath(
        QStringLiteral(PROBECAL_SOURCE_DIR "/resources/rigs/lab-vxm-dsa3217.json"));
    QVERIFY(!simulated->isChecked());
    w.rigPanel()->setConfigPath(QString());  // none: the simulated rig is offered again
    QVERIFY(simulated->isChecked());
  }

  void OpenMovesNothingAndEnablesTheMotionControls() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("b.db")));
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.tabs()->setCurrentWidget(w.rigPanel());
    w.rigPanel()->setConfigPath(QString());
    QApplication::processEvents();
    const char* const watched[] = {"connect_rig",  "home_rig", "jog_pitch_minus",
                                   "jog_yaw_plus", "move_to",  "emergency_stop"};
    std::vector<QRect> before;
    for (const char* name : watched) before.push_back(Geometry(Find<QWidget>(&w, name)));
    for (const char* name : {"jog_pitch_minus", "jog_pitch_plus", "jog_yaw_minus", "jog_yaw_plus",
                             "move_to", "connect_rig", "home_rig"}) {
      QVERIFY2(!Find<QPushButton>(&w, name)->isEnabled(), name);  // nothing to drive yet
    }
    QVERIFY(!Find<QLabel>(&w, "simulated_status")->isVisible());
    Click(w.rigPanel(), "open_rig");
    QVERIFY2(w.rig()->isOpen(), qPrintable(w.rigPanel()->lastError()));
    QApplication::processEvents();
    for (std::size_t i = 0; i < std::size(watched); ++i) {
      QCOMPARE(Geometry(Find<QWidget>(&w, watched[i])), before[i]);
    }
    for (const char* name : {"jog_pitch_minus", "jog_yaw_plus", "move_to", "connect_rig"}) {
      QVERIFY2(Find<QPushButton>(&w, name)->isEnabled(), name);
    }
    // Simulated: the badge, the title bar and the status bar say so.
    QVERIFY(Find<QLabel>(&w, "simulated_badge")->isVisible());
    QVERIFY(Find<QLabel>(&w, "simulated_status")->isVisible());
    QVERIFY(w.windowTitle().contains(QStringLiteral("SIMULATED")));
  }

  void JogStepSurvivesARestart() {
    {
      ui::MainWindow w(dir_.filePath(QStringLiteral("c.db")));
      Find<QDoubleSpinBox>(&w, "jog_step")->setValue(2.5);
    }
    ui::MainWindow again(dir_.filePath(QStringLiteral("c.db")));
    QCOMPARE(Find<QDoubleSpinBox>(&again, "jog_step")->value(), 2.5);
  }

  void MoveToFlowAnglesAndRefusalOutsideTheLimits() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("d.db")));
    w.show();
    w.rigPanel()->setConfigPath(QString());
    Click(w.rigPanel(), "open_rig");
    QVERIFY(w.rig()->isOpen());
    QSignalSpy jobs(w.rig(), &ui::RigController::jobFinished);
    Click(w.rigPanel(), "connect_rig");
    QVERIFY(jobs.wait(30000));
    Click(w.rigPanel(), "home_rig");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    // The last sample's pressures, at the stage as it stands.
    Click(w.rigPanel(), "sample_rig");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    QTRY_VERIFY_WITH_TIMEOUT(
        Find<QLabel>(&w, "live_pressures")->text().contains(QStringLiteral("P5")), 5000);
    QVERIFY(Find<QLabel>(&w, "live_pressures")->text().contains(QStringLiteral(" q ")));
    traverse::SimulatedRig* sim = w.rig()->session()->simulator();
    const traverse::RigConfig& rig = w.rig()->session()->config();
    const double step = 1.0 / rig.traverse.axes.pitch.steps_per_degree;
    auto* kind = Find<QComboBox>(&w, "target_kind");
    auto* first = Find<QDoubleSpinBox>(&w, "target_first");
    auto* second = Find<QDoubleSpinBox>(&w, "target_second");
    kind->setCurrentIndex(1);  // flow angles
    first->setValue(5.0);
    second->setValue(-3.0);
    Click(w.rigPanel(), "move_to");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    const traverse::StageAngles want = rig.traverse.axes.kinematics.StageFromFlow(
        FlowAngles{units::DegToRad(5.0), units::DegToRad(-3.0)});
    QVERIFY(std::abs(sim->TrueStage().pitch_deg - want.pitch_deg) <= step);
    QVERIFY(std::abs(sim->TrueStage().yaw_deg - want.yaw_deg) <= step);
    // Stage angles outside the yaw limits: refused before pitch moves.
    const traverse::StageAngles at = sim->TrueStage();
    kind->setCurrentIndex(0);
    first->setValue(at.pitch_deg + 4.0);
    second->setValue(rig.traverse.axes.yaw.max_deg + 5.0);
    Click(w.rigPanel(), "move_to");
    QVERIFY(jobs.wait(60000));
    QCOMPARE(jobs.last().at(1).toBool(), false);
    QVERIFY2(jobs.last().at(2).toString().contains(QStringLiteral("soft limits")),
             qPrintable(jobs.last().at(2).toString()));
    QCOMPARE(sim->TrueStage().pitch_deg, at.pitch_deg);
    QCOMPARE(sim->TrueStage().yaw_deg, at.yaw_deg);
  }

  // The e-stop pressed at standstill, during a jog and during Home, on the VXM and the GRBL
  // simulators over their pseudo-terminals (real-time pace, so the press lands mid-move): the
  // kill job is sent and succeeds, a move in progress fails naming the e-stop, no position is
  // shown, a move is refused with the latch as its reason, after Release with "not homed", and
  // after a new Home the stage moves again.
  void EmergencyStopPressed_data() {
    QTest::addColumn<int>("controller");
    QTest::addColumn<QString>("during");
    for (const auto& [name, kind] : {std::pair{"vxm", traverse::ControllerKind::kVxm},
                                     std::pair{"grbl", traverse::ControllerKind::kGrbl}}) {
      for (const char* during : {"idle", "jog", "home"}) {
        QTest::newRow(
            qPrintable(QStringLiteral("%1-%2").arg(QLatin1String(name), QLatin1String(during))))
            << static_cast<int>(kind) << QString::fromLatin1(during);
      }
    }
  }
  void EmergencyStopPressed() {
    QFETCH(int, controller);
    QFETCH(QString, during);
    ui::MainWindow w(dir_.filePath(QStringLiteral("f.db")));
    w.show();
    QVERIFY(w.rig()->open(SimulatedRig(static_cast<traverse::ControllerKind>(controller))));
    QSignalSpy jobs(w.rig(), &ui::RigController::jobFinished);
    QSignalSpy status(w.rig(), &ui::RigController::statusChanged);
    Click(w.rigPanel(), "connect_rig");
    QVERIFY(jobs.wait(30000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    if (during != QLatin1String("home")) {
      Click(w.rigPanel(), "home_rig");
      QVERIFY(jobs.wait(60000));
      QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    }
    Find<QDoubleSpinBox>(&w, "jog_step")->setValue(20.0);
    jobs.clear();
    status.clear();
    w.rig()->session()->SetSimulationPace(1.0);
    if (during != QLatin1String("idle")) {
      const std::string job = during == QLatin1String("jog") ? "jog" : "home";
      Click(w.rigPanel(), during == QLatin1String("jog") ? "jog_pitch_plus" : "home_rig");
      const auto moving = [&] {
        for (const auto& s : status) {
          const auto snap = s.at(0).value<calibration::RigSnapshot>();
          if (snap.in_motion && snap.job == job) return true;
        }
        return false;
      };
      QTRY_VERIFY_WITH_TIMEOUT(moving(), 20000);  // shown while it runs
    }
    QTest::mouseClick(Find<QPushButton>(&w, "emergency_stop"), Qt::LeftButton);
    const auto finished = [&](const char* job) -> std::optional<QList<QVariant>> {
      for (const auto& j : jobs) {
        if (j.at(0).toString() == QLatin1String(job)) return j;
      }
      return std::nullopt;
    };
    QTRY_VERIFY_WITH_TIMEOUT(finished(calibration::RigSession::kEmergencyStopJob).has_value(),
                             20000);
    QVERIFY(finished(calibration::RigSession::kEmergencyStopJob)->at(1).toBool());
    if (during != QLatin1String("idle")) {
      const auto stopped = finished(during == QLatin1String("jog") ? "jog" : "home");
      QVERIFY(stopped.has_value());
      QCOMPARE(stopped->at(1).toBool(), false);
      QVERIFY2(stopped->at(2).toString().contains(QStringLiteral("emergency stop")),
               qPrintable(stopped->at(2).toString()));
    }
    auto* flow = Find<QLabel>(&w, "flow_angles");
    QTRY_VERIFY_WITH_TIMEOUT(flow->text().contains(QStringLiteral("unknown")), 5000);
    QVERIFY(!w.rig()->session()->simulator()->MotorsMoving());
    w.rig()->session()->SetSimulationPace(0.0);
    Find<QDoubleSpinBox>(&w, "jog_step")->setValue(1.0);
    jobs.clear();
    Click(w.rigPanel(), "jog_yaw_plus");
    QVERIFY(jobs.wait(30000));
    QVERIFY2(jobs.last().at(2).toString().contains(QStringLiteral("emergency stop latched")),
             qPrintable(jobs.last().at(2).toString()));
    Click(w.rigPanel(), "release_estop");
    Click(w.rigPanel(), "jog_yaw_plus");
    QVERIFY(jobs.wait(30000));
    QVERIFY2(jobs.last().at(2).toString().contains(QStringLiteral("not homed")),
             qPrintable(jobs.last().at(2).toString()));
    Click(w.rigPanel(), "home_rig");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    Click(w.rigPanel(), "jog_yaw_plus");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    QTRY_VERIFY_WITH_TIMEOUT(flow->text().contains(QStringLiteral("alpha")), 5000);
  }

  // Issue 17 acceptance 4: SIGTERM to the process running the window, mid-jog on the simulated
  // rig, closes it as the close button does: the jog stopped before the devices close, the
  // settings written, and the process lives on to exit normally (no death by the signal).
  void SigtermMidJogClosesLikeTheCloseButton() {
    QSettings().clear();
    ui::MainWindow w(dir_.filePath(QStringLiteral("g.db")));
    ui::TerminationSignals termination(&w);
    QVERIFY(termination.installed());
    w.show();
    QVERIFY(w.rig()->open(SimulatedRig(traverse::ControllerKind::kVxm)));
    QSignalSpy jobs(w.rig(), &ui::RigController::jobFinished);
    QSignalSpy status(w.rig(), &ui::RigController::statusChanged);
    Click(w.rigPanel(), "connect_rig");
    QVERIFY(jobs.wait(30000));
    Click(w.rigPanel(), "home_rig");
    QVERIFY(jobs.wait(60000));
    QVERIFY2(jobs.last().at(1).toBool(), qPrintable(jobs.last().at(2).toString()));
    Find<QDoubleSpinBox>(&w, "jog_step")->setValue(20.0);
    status.clear();
    w.rig()->session()->SetSimulationPace(1.0);
    Click(w.rigPanel(), "jog_pitch_plus");
    const auto jogging = [&] {
      for (const auto& s : status) {
        const auto snap = s.at(0).value<calibration::RigSnapshot>();
        if (snap.in_motion && snap.job == "jog") return true;
      }
      return false;
    };
    QTRY_VERIFY_WITH_TIMEOUT(jogging(), 20000);
    bool closing_seen = false, moving_at_close = true;
    connect(w.rig(), &ui::RigController::aboutToClose, this, [&] {
      closing_seen = true;
      moving_at_close = w.rig()->session()->simulator()->MotorsMoving();
    });
    QSignalSpy received(&termination, &ui::TerminationSignals::received);
    QVERIFY(!QSettings().contains(QStringLiteral("window/geometry")));
    QCOMPARE(::kill(::getpid(), SIGTERM), 0);
    QTRY_VERIFY_WITH_TIMEOUT(!w.isVisible(), 20000);
    QCOMPARE(received.count(), 1);
    QCOMPARE(received.first().at(0).toInt(), SIGTERM);
    QVERIFY(closing_seen);
    QVERIFY(!moving_at_close);  // motion stopped before the devices closed
    QVERIFY(!w.rig()->isOpen());
    QVERIFY(QSettings().contains(QStringLiteral("window/geometry")));  // saved by closeEvent
    QCOMPARE(QSettings().value(QStringLiteral("rig/simulated")).toBool(), true);
  }

  void CtrlQClosesLikeTheCloseButton() {
    ui::MainWindow w(dir_.filePath(QStringLiteral("e.db")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.rigPanel()->setConfigPath(QString());
    Click(w.rigPanel(), "open_rig");
    QVERIFY(w.rig()->isOpen());
    auto* quit = w.findChild<QAction*>(QStringLiteral("quit_action"));
    QVERIFY(quit != nullptr);
    QCOMPARE(quit->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_Q));
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(&w, Qt::Key_Q, Qt::ControlModifier);
    QTRY_VERIFY_WITH_TIMEOUT(!w.isVisible(), 5000);
    QVERIFY(!w.rig()->isOpen());  // the session closed: job stopped, device thread joined
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(RigPanelTest)
#include "rig_panel_test.moc"
