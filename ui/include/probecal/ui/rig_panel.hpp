// The Rig panel: open a rig from its configuration (or the simulated rig, with a SIMULATED
// badge), connect, home, jog either axis or move to stage or flow angles, live positions (unknown
// until homed) with homed and limit state, the flow angles, the last sample's pressures, and the
// emergency stop, which works whatever is running (it latches, kills, unhomes; Release re-arms,
// then home).
// With no rig configured yet it offers the simulated rig, so a newcomer can sweep at once.
#pragma once

#include <QWidget>

#include <optional>
#include <vector>

#include "probecal/calibration/rig_session.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace probecal::ui {

class RigController;

class RigPanel : public QWidget {
  Q_OBJECT

 public:
  RigPanel(RigController* rig, QWidget* parent = nullptr);

  // The rig configuration file (empty: the default simulated rig).
  void setConfigPath(const QString& path);
  [[nodiscard]] QString configPath() const;
  void setSimulated(bool simulated);
  // Real seconds per rig second of the simulated rig's virtual time (0: as fast as it goes).
  [[nodiscard]] double simulationPace() const;
  // Opens the rig as the panel is set up; false (and the error shown) when it failed.
  bool openRig();
  [[nodiscard]] QPushButton* emergencyStopButton() const { return estop_; }
  [[nodiscard]] QString lastError() const { return last_error_; }

 Q_SIGNALS:
  void rigOpened(const QString& description, bool simulated);

 private:
  void OnStatus(const probecal::calibration::RigSnapshot& snapshot);
  void OnJobFinished(const QString& job, bool ok, const QString& message);
  void ShowError(const QString& message);
  void UpdateEnabled();

  RigController* rig_;
  QLineEdit* config_path_;
  QCheckBox* simulated_;
  QComboBox* sim_speed_;
  QLabel* badge_;
  QLabel* first_start_;
  QPushButton* open_;
  QPushButton* connect_;
  QPushButton* home_;
  QDoubleSpinBox* jog_step_;
  QLabel* pitch_;
  QLabel* yaw_;
  QLabel* flow_;
  QLabel* pressures_;
  class StageTargetForm* target_;
  std::vector<QPushButton*> motion_buttons_;  // the jogs: enabled once a rig is open
  std::optional<double> clock_origin_s_;      // rig clock at the first snapshot after Open
  QLabel* state_;
  QLabel* message_;
  QPushButton* estop_;
  QPushButton* release_;
  QString last_error_;
};

}  // namespace probecal::ui
