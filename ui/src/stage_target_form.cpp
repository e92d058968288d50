#include "probecal/ui/stage_target_form.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>

namespace probecal::ui {

StageTargetForm::StageTargetForm(QWidget* parent) : QGroupBox(tr("Move to"), parent) {
  auto* grid = new QGridLayout(this);
  kind_ = new QComboBox(this);
  kind_->setObjectName(QStringLiteral("target_kind"));
  kind_->addItem(tr("stage angles (pitch, yaw)"));
  kind_->addItem(tr("flow angles (alpha, beta)"));
  kind_->setToolTip(
      tr("Flow angles are the angles the probe sees; the rig's kinematics gives the stage "
         "angles for them"));
  const auto spin = [this](const char* name) {
    auto* s = new QDoubleSpinBox(this);
    s->setObjectName(QString::fromLatin1(name));
    s->setRange(-90.0, 90.0);  // the traverse checks its own soft limits before anything moves
    s->setDecimals(3);
    s->setSingleStep(0.5);
    s->setSuffix(tr(" deg"));
    return s;
  };
  first_ = spin("target_first");
  second_ = spin("target_second");
  first_label_ = new QLabel(this);
  second_label_ = new QLabel(this);
  move_ = new QPushButton(tr("Move"), this);
  move_->setObjectName(QStringLiteral("move_to"));
  grid->addWidget(kind_, 0, 0, 1, 5);
  grid->addWidget(first_label_, 1, 0);
  grid->addWidget(first_, 1, 1);
  grid->addWidget(second_label_, 1, 2);
  grid->addWidget(second_, 1, 3);
  grid->addWidget(move_, 1, 4);
  UpdateLabels();
  connect(kind_, &QComboBox::currentIndexChanged, this, [this] { UpdateLabels(); });
  connect(move_, &QPushButton::clicked, this,
          [this] { Q_EMIT moveRequested(flowAngles(), first(), second()); });
}

bool StageTargetForm::flowAngles() const { return kind_->currentIndex() == 1; }
double StageTargetForm::first() const { return first_->value(); }
double StageTargetForm::second() const { return second_->value(); }

void StageTargetForm::setTarget(bool flow_angles, double first_deg, double second_deg) {
  kind_->setCurrentIndex(flow_angles ? 1 : 0);
  first_->setValue(first_deg);
  second_->setValue(second_deg);
}

void StageTargetForm::setMoveEnabled(bool enabled) { move_->setEnabled(enabled); }

void StageTargetForm::UpdateLabels() {
  first_label_->setText(flowAngles() ? tr("alpha") : tr("pitch"));
  second_label_->setText(flowAngles() ? tr("beta") : tr("yaw"));
}

}  // namespace probecal::ui
