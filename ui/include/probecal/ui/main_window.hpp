// The workstation's main window: one tab per panel (Rig, Sweep, Fit, ...) around one rig
// controller and one probe library. Settings (last rig, simulated or not, library, probe,
// window geometry) persist with QSettings. On first start, with no rig configured, the Rig panel
// offers the simulated rig; a simulated rig shows in the title and status bars. File > Quit
// (Ctrl+Q) closes like the window's close button.
#pragma once

#include <QMainWindow>

class QLabel;
class QTabWidget;

namespace probecal::ui {

class FitPanel;
class FlightPanel;
class ProbeLibraryPanel;
class RigController;
class RigPanel;
class SweepPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // store_path empty: the library of the settings, else the default library.
  explicit MainWindow(const QString& store_path = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  [[nodiscard]] RigController* rig() const { return rig_; }
  [[nodiscard]] RigPanel* rigPanel() const { return rig_panel_; }
  [[nodiscard]] SweepPanel* sweepPanel() const { return sweep_panel_; }
  [[nodiscard]] FitPanel* fitPanel() const { return fit_panel_; }
  [[nodiscard]] ProbeLibraryPanel* libraryPanel() const { return library_panel_; }
  [[nodiscard]] FlightPanel* flightPanel() const { return flight_panel_; }
  [[nodiscard]] QTabWidget* tabs() const { return tabs_; }
  [[nodiscard]] QString storePath() const { return store_path_; }

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void SaveSettings() const;

  QString store_path_;
  RigController* rig_;
  QTabWidget* tabs_;
  RigPanel* rig_panel_;
  SweepPanel* sweep_panel_;
  FitPanel* fit_panel_;
  ProbeLibraryPanel* library_panel_;
  FlightPanel* flight_panel_;
  QLabel* simulated_badge_;
};

}  // namespace probecal::ui
