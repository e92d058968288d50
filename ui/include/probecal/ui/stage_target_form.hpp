// The Rig panel's "move to" form: a target as stage angles (pitch, yaw) or as the flow angles
// (alpha, beta) the probe should see, turned into stage angles by the rig's kinematics on the
// device thread. The traverse checks both axes against their soft limits before either moves,
// so a target out of range moves nothing and says which axis (issue 23).
#pragma once

#include <QGroupBox>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace probecal::ui {

class StageTargetForm : public QGroupBox {
  Q_OBJECT

 public:
  explicit StageTargetForm(QWidget* parent = nullptr);
  [[nodiscard]] bool flowAngles() const;  // the target is (alpha, beta), not (pitch, yaw)
  [[nodiscard]] double first() const;     // pitch or alpha, degrees
  [[nodiscard]] double second() const;    // yaw or beta, degrees
  void setTarget(bool flow_angles, double first_deg, double second_deg);
  void setMoveEnabled(bool enabled);

 Q_SIGNALS:
  void moveRequested(bool flow_angles, double first_deg, double second_deg);

 private:
  void UpdateLabels();

  QComboBox* kind_;
  QDoubleSpinBox* first_;
  QDoubleSpinBox* second_;
  QLabel* first_label_;
  QLabel* second_label_;
  QPushButton* move_;
};

}  // namespace probecal::ui
