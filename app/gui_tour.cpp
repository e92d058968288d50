// `probecal gui --tour DIR [--plan PLAN.json]`: drives the workstation through a session on the
// simulated rig (open, connect, home; a sweep of probe Kirk; fit and accept two versions and
// compare them; the flight of --flight processed and bias-corrected) and saves a
// screenshot of each panel into DIR as the display shows it (run it under Xvfb: see
// scripts/screenshots.sh). Settings go to a temporary folder, not the user's.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QEventLoop>
#include <QPixmap>
#include <QScreen>
#include <QSettings>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTimer>

#include <cstdio>
#include <functional>

#include "gui_tour.hpp"
#include "probecal/ui/fit_panel.hpp"
#include "probecal/ui/flight_panel.hpp"
#include "probecal/ui/main_window.hpp"
#include "probecal/ui/probe_library_panel.hpp"
#include "probecal/ui/rig_controller.hpp"
#include "probecal/ui/rig_panel.hpp"
#include "probecal/ui/sweep_panel.hpp"

namespace probecal::app {
namespace {

// Runs the event loop until `done` holds (checked every 20 ms) or `seconds` pass.
bool RunUntil(const std::function<bool()>& done, double seconds) {
  QEventLoop loop;
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
    if (done()) loop.quit();
  });
  QTimer::singleShot(static_cast<int>(seconds * 1000), &loop, &QEventLoop::quit);
  poll.start(20);
  loop.exec();
  return done();
}

bool Shoot(ui::MainWindow& w, QWidget* panel, const QString& path) {
  w.tabs()->setCurrentWidget(panel);
  RunUntil([] { return false; }, 0.4);  // let the layout and the plots settle
  const QPixmap shot = w.screen()->grabWindow(w.winId());
  const bool ok = shot.save(path, "PNG");
  std::fprintf(stderr, "tour: %s %s\n", qPrintable(path), ok ? "written" : "NOT written");
  return ok;
}

}  // namespace

int RunGuiTour(const QString& dir, const QString& db, const QString& plan_path,
               const QString& flight_path) {
  QTemporaryDir settings;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings.path());
  QDir().mkpath(dir);
  ui::MainWindow w(db);
  w.resize(1400, 860);
  w.show();
  auto fail = [](const char* what) {
    std::fprintf(stderr, "tour: %s\n", what);
    return 1;
  };
  bool job_ok = false;
  int jobs = 0;
  QObject::connect(w.rig(), &ui::RigController::jobFinished,
                   [&](const QString&, bool ok, const QString& message) {
                     job_ok = ok;
                     ++jobs;
                     if (!ok) std::fprintf(stderr, "tour: job failed: %s\n", qPrintable(message));
                   });
  w.rigPanel()->setSimulated(true);
  if (!w.rigPanel()->openRig()) return fail("could not open the simulated rig");
  w.rig()->session()->Connect();
  w.rig()->session()->Home();
  if (!RunUntil([&] { return jobs >= 2; }, 120) || !job_ok) return fail("connect/home failed");
  RunUntil([] { return false; }, 0.6);  // an idle status poll shows the homed positions
  if (!Shoot(w, w.rigPanel(), dir + QStringLiteral("/panel-rig.png"))) return 1;

  ui::SweepPanel* sweep = w.sweepPanel();
  w.tabs()->setCurrentWidget(sweep);
  sweep->setProbeName(QStringLiteral("Kirk"));
  if (!plan_path.isEmpty()) {
    auto plan = calibration::ReadSweepPlan(plan_path.toStdString());
    if (!plan) return fail(plan.error().ToString().c_str());
    sweep->setPlan(*plan);
  }
  bool finished = false, complete = false;
  QObject::connect(sweep, &ui::SweepPanel::sweepFinished, [&](qint64, bool c) {
    finished = true;
    complete = c;
  });
  if (!sweep->startSweep()) return fail(qPrintable(sweep->lastError()));
  RunUntil([&] { return sweep->pointsReceived() >= 150 || finished; }, 300);
  w.rig()->session()->PauseSweep();  // hold still for the picture
  RunUntil([&] { return sweep->state() == ui::SweepPanel::State::kPaused || finished; }, 30);
  if (!Shoot(w, sweep, dir + QStringLiteral("/panel-sweep.png"))) return 1;
  w.rig()->session()->ResumeSweep();
  if (!RunUntil([&] { return finished; }, 600) || !complete) return fail("the sweep failed");

  ui::FitPanel* fit = w.fitPanel();
  fit->setProbeName(QStringLiteral("Kirk"));
  bool fitted = false, fit_ok = false;
  QObject::connect(fit, &ui::FitPanel::fitFinished, [&](bool ok) {
    fitted = true;
    fit_ok = ok;
  });
  w.tabs()->setCurrentWidget(fit);
  if (!fit->startFit()) return fail(qPrintable(fit->lastError()));
  if (!RunUntil([&] { return fitted; }, 300) || !fit_ok) return fail(qPrintable(fit->lastError()));
  if (!fit->acceptFit()) return fail(qPrintable(fit->lastError()));
  if (!Shoot(w, fit, dir + QStringLiteral("/panel-fit.png"))) return 1;

  // A second version with the local surfaces, compared with the first in the library.
  fit->findChild<QComboBox*>(QStringLiteral("fit_method"))->setCurrentIndex(2);
  fitted = false;
  if (!fit->startFit()) return fail(qPrintable(fit->lastError()));
  if (!RunUntil([&] { return fitted; }, 300) || !fit_ok) return fail(qPrintable(fit->lastError()));
  if (!fit->acceptFit()) return fail(qPrintable(fit->lastError()));
  ui::ProbeLibraryPanel* library = w.libraryPanel();
  library->refresh();
  library->selectProbe(QStringLiteral("Kirk"));
  if (auto ok = library->compareVersions(1, 2); !ok) return fail(ok.error().ToString().c_str());
  if (!Shoot(w, library, dir + QStringLiteral("/panel-library.png"))) return 1;

  if (!flight_path.isEmpty()) {
    ui::FlightPanel* flight = w.flightPanel();
    w.tabs()->setCurrentWidget(flight);
    flight->setConfigPath(flight_path);
    bool processed = false, processed_ok = false;
    QObject::connect(flight, &ui::FlightPanel::processingFinished, [&](bool ok) {
      processed = true;
      processed_ok = ok;
    });
    if (!flight->startProcessing()) return fail(qPrintable(flight->lastError()));
    if (!RunUntil([&] { return processed; }, 600) || !processed_ok) {
      return fail(qPrintable(flight->lastError()));
    }
    if (!Shoot(w, flight, dir + QStringLiteral("/panel-flight.png"))) return 1;
  }
  w.close();
  return 0;
}

}  // namespace probecal::app
