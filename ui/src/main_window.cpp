#include "probecal/ui/main_window.hpp"

#include <QAction>
#include <QCloseEvent>
#include <QLabel>
#include <QMenuBar>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>

#include "probecal/calibration/probe_store.hpp"
#include "probecal/ui/fit_panel.hpp"
#include "probecal/ui/flight_panel.hpp"
#include "probecal/ui/probe_library_panel.hpp"
#include "probecal/ui/rig_controller.hpp"
#include "probecal/ui/rig_panel.hpp"
#include "probecal/ui/sweep_panel.hpp"

namespace probecal::ui {

MainWindow::MainWindow(const QString& store_path, QWidget* parent) : QMainWindow(parent) {
  QSettings settings;
  store_path_ = store_path;
  if (store_path_.isEmpty())
    store_path_ = settings.value(QStringLiteral("library/path")).toString();
  if (store_path_.isEmpty()) {
    store_path_ = QString::fromStdString(calibration::ProbeStore::DefaultPath().string());
  }
  setWindowTitle(tr("probecal - %1").arg(store_path_));
  rig_ = new RigController(this);
  tabs_ = new QTabWidget(this);
  rig_panel_ = new RigPanel(rig_, this);
  sweep_panel_ = new SweepPanel(rig_, this);
  fit_panel_ = new FitPanel(this);
  library_panel_ = new ProbeLibraryPanel(this);
  tabs_->addTab(rig_panel_, tr("Rig"));
  tabs_->addTab(sweep_panel_, tr("Sweep"));
  tabs_->addTab(fit_panel_, tr("Fit"));
  flight_panel_ = new FlightPanel(this);
  tabs_->addTab(library_panel_, tr("Probe library"));
  tabs_->addTab(flight_panel_, tr("Flight"));
  setCentralWidget(tabs_);

  rig_panel_->setConfigPath(settings.value(QStringLiteral("rig/config")).toString());
  if (settings.contains(QStringLiteral("rig/simulated"))) {
    rig_panel_->setSimulated(settings.value(QStringLiteral("rig/simulated")).toBool());
  }
  sweep_panel_->setStorePath(store_path_);
  fit_panel_->setStorePath(store_path_);
  library_panel_->setStorePath(store_path_);
  flight_panel_->setStorePath(store_path_);
  flight_panel_->setConfigPath(settings.value(QStringLiteral("flight/config")).toString());
  const QString probe = settings.value(QStringLiteral("sweep/probe")).toString();
  if (!probe.isEmpty()) {
    sweep_panel_->setProbeName(probe);
    fit_panel_->setProbeName(probe);
  }
  // File > Quit (Ctrl+Q) closes as the window's close button does: settings saved, the job in
  // progress stopped, the device thread joined.
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  // Ctrl+Q everywhere (the platform's Quit key, which some platforms leave empty, as well).
  QList<QKeySequence> keys{QKeySequence(Qt::CTRL | Qt::Key_Q)};
  const QKeySequence platform(QKeySequence::Quit);
  if (!platform.isEmpty() && platform != keys.front()) keys.push_back(platform);
  quit->setShortcuts(keys);
  quit->setObjectName(QStringLiteral("quit_action"));
  // A simulated rig is unmistakable: the title bar and a permanent badge in the status bar.
  simulated_badge_ = new QLabel(tr(" SIMULATED RIG "), this);
  simulated_badge_->setObjectName(QStringLiteral("simulated_status"));
  simulated_badge_->setStyleSheet(
      QStringLiteral("QLabel { background: #f0c000; color: black; font-weight: bold; }"));
  simulated_badge_->setVisible(false);
  statusBar()->addPermanentWidget(simulated_badge_);
  connect(rig_panel_, &RigPanel::rigOpened, this, [this](const QString& name, bool simulated) {
    statusBar()->showMessage(simulated
                                 ? tr("%1 open (virtual time; no hardware is touched)").arg(name)
                                 : tr("rig %1 open").arg(name));
    simulated_badge_->setVisible(simulated);
    setWindowTitle(simulated ? tr("probecal - %1 - SIMULATED RIG").arg(store_path_)
                             : tr("probecal - %1").arg(store_path_));
  });
  connect(sweep_panel_, &SweepPanel::sweepFinished, this, [this](qint64 id, bool complete) {
    statusBar()->showMessage(complete ? tr("sweep %1 complete").arg(id)
                                      : tr("sweep %1 did not complete").arg(id));
    fit_panel_->setStorePath(store_path_);
    fit_panel_->setProbeName(sweep_panel_->probeName());
  });
  connect(fit_panel_, &FitPanel::calibrationStored, this, [this](const QString& p, int v) {
    statusBar()->showMessage(tr("%1: calibration version %2 stored").arg(p).arg(v));
    library_panel_->refresh();
    library_panel_->selectProbe(p);
  });
  connect(sweep_panel_, &SweepPanel::sweepFinished, library_panel_, &ProbeLibraryPanel::refresh);
  connect(library_panel_, &ProbeLibraryPanel::libraryChanged, this, [this] {
    sweep_panel_->setStorePath(store_path_);
    fit_panel_->setStorePath(store_path_);
  });
  resize(1280, 800);
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  tabs_->setCurrentIndex(settings.value(QStringLiteral("window/tab"), 0).toInt());
}

MainWindow::~MainWindow() = default;

void MainWindow::SaveSettings() const {
  QSettings settings;
  settings.setValue(QStringLiteral("library/path"), store_path_);
  settings.setValue(QStringLiteral("rig/config"), rig_panel_->configPath());
  settings.setValue(QStringLiteral("rig/simulated"), rig_->simulated());
  settings.setValue(QStringLiteral("sweep/probe"), sweep_panel_->probeName());
  settings.setValue(QStringLiteral("flight/config"), flight_panel_->configPath());
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  settings.setValue(QStringLiteral("window/tab"), tabs_->currentIndex());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  SaveSettings();
  rig_->close();  // aborts what runs, joins the device thread
  QMainWindow::closeEvent(event);
}

}  // namespace probecal::ui
