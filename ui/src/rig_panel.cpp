#include "probecal/ui/rig_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>

#include "probecal/core/units.hpp"
#include "probecal/traverse/simulated_rig.hpp"
#include "probecal/ui/plot_view.hpp"
#include "probecal/ui/rig_controller.hpp"
#include "probecal/ui/stage_target_form.hpp"
#include "widget_support.hpp"

namespace probecal::ui {
namespace {

// Hidden, a widget keeps its place in the layout, so what is around it does not move.
void RetainSizeWhenHidden(QWidget* w) {
  QSizePolicy p = w->sizePolicy();
  p.setRetainSizeWhenHidden(true);
  w->setSizePolicy(p);
}

// Before homing (and after an emergency stop or a fault) the controller's count is relative to
// wherever it started: no position is shown, only the raw count, labelled (issue 23).
QString AxisText(const traverse::AxisStatus& a) {
  QString s = a.known_position_deg()
                  ? QStringLiteral("%1 deg  homed").arg(*a.known_position_deg(), 0, 'f', 3)
                  : QStringLiteral("unknown  NOT HOMED  (controller count %1 steps)")
                        .arg(static_cast<qlonglong>(a.position_steps));
  if (a.moving) s += QStringLiteral("  moving");
  if (a.limit_negative) s += QStringLiteral("  LIMIT -");
  if (a.limit_positive) s += QStringLiteral("  LIMIT +");
  return s;
}

}  // namespace

RigPanel::RigPanel(RigController* rig, QWidget* parent) : QWidget(parent), rig_(rig) {
  auto* layout = new QVBoxLayout(this);
  first_start_ = new QLabel(
      tr("No rig is configured yet. Try the <b>simulated rig</b>: it speaks the real protocols "
         "and runs in virtual time, so a whole sweep takes seconds."),
      this);
  first_start_->setWordWrap(true);
  first_start_->setVisible(false);
  first_start_->setObjectName(QStringLiteral("first_start_hint"));
  RetainSizeWhenHidden(first_start_);  // the panel must not move when Open hides it (issue 23)
  layout->addWidget(first_start_);

  auto* open_box = new QGroupBox(tr("Rig"), this);
  auto* form = new QFormLayout(open_box);
  auto* path_row = new QHBoxLayout;
  config_path_ = new QLineEdit(this);
  config_path_->setPlaceholderText(tr("rig configuration (JSON); empty: default simulated rig"));
  auto* browse = new QPushButton(tr("Browse..."), this);
  path_row->addWidget(config_path_);
  path_row->addWidget(browse);
  form->addRow(tr("Configuration"), path_row);
  auto* open_row = new QHBoxLayout;
  simulated_ = new QCheckBox(tr("Simulated rig (virtual time)"), this);
  open_ = new QPushButton(tr("Open rig"), this);
  simulated_->setObjectName(QStringLiteral("simulated_rig"));
  open_->setObjectName(QStringLiteral("open_rig"));
  badge_ = new QLabel(tr("SIMULATED"), this);
  badge_->setObjectName(QStringLiteral("simulated_badge"));
  badge_->setStyleSheet(QStringLiteral(
      "QLabel { background: #f0c000; color: black; font-weight: bold; padding: 2px 8px; }"));
  badge_->setVisible(false);
  RetainSizeWhenHidden(badge_);
  sim_speed_ = new QComboBox(this);
  sim_speed_->setObjectName(QStringLiteral("sim_speed"));
  sim_speed_->addItem(tr("as fast as possible"), 0.0);
  sim_speed_->addItem(tr("10x real time"), 0.1);
  sim_speed_->addItem(tr("real time"), 1.0);
  sim_speed_->setToolTip(tr("How fast the simulated rig's virtual time runs"));
  open_row->addWidget(simulated_);
  open_row->addWidget(sim_speed_);
  open_row->addWidget(open_);
  open_row->addWidget(badge_);
  open_row->addStretch();
  form->addRow(QString(), open_row);
  layout->addWidget(open_box);

  auto* motion = new QGroupBox(tr("Traverse"), this);
  auto* grid = new QGridLayout(motion);
  connect_ = new QPushButton(tr("Connect"), this);
  home_ = new QPushButton(tr("Home"), this);
  connect_->setObjectName(QStringLiteral("connect_rig"));
  home_->setObjectName(QStringLiteral("home_rig"));
  jog_step_ = new QDoubleSpinBox(this);
  jog_step_->setObjectName(QStringLiteral("jog_step"));
  jog_step_->setRange(0.01, 20.0);
  jog_step_->setValue(QSettings().value(QStringLiteral("rig/jog_step"), 1.0).toDouble());
  jog_step_->setSuffix(tr(" deg"));
  grid->addWidget(connect_, 0, 0);
  grid->addWidget(home_, 0, 1);
  grid->addWidget(new QLabel(tr("Jog step"), this), 0, 2);
  grid->addWidget(jog_step_, 0, 3);
  pitch_ = new QLabel(tr("-"), this);
  yaw_ = new QLabel(tr("-"), this);
  const struct {
    const char* name;
    calibration::StageAxis axis;
    QLabel* label;
  } axes[] = {{"Pitch", calibration::StageAxis::kPitch, pitch_},
              {"Yaw", calibration::StageAxis::kYaw, yaw_}};
  int row = 1;
  for (const auto& a : axes) {
    auto* minus = new QPushButton(QStringLiteral("%1 -").arg(tr(a.name)), this);
    auto* plus = new QPushButton(QStringLiteral("%1 +").arg(tr(a.name)), this);
    minus->setObjectName(QStringLiteral("jog_%1_minus").arg(QString::fromLatin1(a.name).toLower()));
    plus->setObjectName(QStringLiteral("jog_%1_plus").arg(QString::fromLatin1(a.name).toLower()));
    grid->addWidget(minus, row, 0);
    grid->addWidget(plus, row, 1);
    motion_buttons_.push_back(minus);
    motion_buttons_.push_back(plus);
    grid->addWidget(a.label, row, 2, 1, 2);
    const auto axis = a.axis;
    connect(minus, &QPushButton::clicked, this, [this, axis] {
      if (rig_->session()) rig_->session()->Jog(axis, -jog_step_->value());
    });
    connect(plus, &QPushButton::clicked, this, [this, axis] {
      if (rig_->session()) rig_->session()->Jog(axis, jog_step_->value());
    });
    ++row;
  }
  flow_ = new QLabel(tr("-"), this);
  flow_->setObjectName(QStringLiteral("flow_angles"));
  flow_->setToolTip(
      tr("The flow angles the probe sees at these stage angles (the rig's "
         "kinematics)"));
  grid->addWidget(new QLabel(tr("Flow angles"), this), row, 0, 1, 2);
  grid->addWidget(flow_, row, 2, 1, 2);
  ++row;
  state_ = new QLabel(this);
  grid->addWidget(state_, row, 0, 1, 4);
  layout->addWidget(motion);
  target_ = new StageTargetForm(this);
  layout->addWidget(target_);
  auto* sample_row = new QHBoxLayout;
  auto* sample = new QPushButton(tr("Sample 1 s"), this);
  sample->setObjectName(QStringLiteral("sample_rig"));
  sample->setToolTip(tr("Read the scanner for one second at the stage as it stands"));
  motion_buttons_.push_back(sample);
  pressures_ = new QLabel(tr("pressures: none yet (P1..P5 and q of the last sample)"), this);
  sample_row->addWidget(sample);
  sample_row->addWidget(pressures_, 1);
  connect(sample, &QPushButton::clicked, this, [this] {
    if (rig_->session()) rig_->session()->Sample(1.0);
  });
  pressures_->setObjectName(QStringLiteral("live_pressures"));
  layout->addLayout(sample_row);

  auto* stop_row = new QHBoxLayout;
  estop_ = new QPushButton(tr("EMERGENCY STOP"), this);
  estop_->setObjectName(QStringLiteral("emergency_stop"));
  estop_->setMinimumHeight(64);
  estop_->setStyleSheet(QStringLiteral(
      "QPushButton { background: #c00000; color: white; font-size: 18px; font-weight: bold; }"));
  release_ = new QPushButton(tr("Release e-stop"), this);
  release_->setObjectName(QStringLiteral("release_estop"));
  stop_row->addWidget(estop_, 3);
  stop_row->addWidget(release_, 1);
  layout->addLayout(stop_row);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  layout->addWidget(message_);
  layout->addStretch();

  connect(browse, &QPushButton::clicked, this, [this] {
    const QString path =
        OpenFileName(this, tr("Rig configuration"), tr("Rig configuration (*.json)"));
    if (!path.isEmpty()) {
      config_path_->setText(path);
      simulated_->setChecked(false);
    }
  });
  connect(open_, &QPushButton::clicked, this, [this] { openRig(); });
  // A configuration file chosen means the real rig it describes (issue 23: the box stayed ticked
  // and Open started the simulator instead).
  connect(config_path_, &QLineEdit::textEdited, this, [this](const QString& text) {
    if (!text.isEmpty()) simulated_->setChecked(false);
  });
  connect(jog_step_, &QDoubleSpinBox::valueChanged, this,
          [](double v) { QSettings().setValue(QStringLiteral("rig/jog_step"), v); });
  connect(target_, &StageTargetForm::moveRequested, this, [this](bool flow, double a, double b) {
    if (!rig_->session()) return;
    if (flow) {
      rig_->session()->MoveToFlow(a, b);
    } else {
      rig_->session()->MoveToStage({a, b});
    }
  });
  connect(rig_, &RigController::samplesArrived, this, [this](const SampleBatch& b) {
    if (!b || b->size() == 0) return;
    const std::size_t i = b->size() - 1;
    QString text = tr("last sample:");
    for (int h = 0; h < 5; ++h) {
      text += QStringLiteral("  P%1 %2").arg(h + 1).arg(b->hole_pa[h][i], 0, 'f', 1);
    }
    text += tr("  q %1 Pa").arg(b->dynamic_pa[i], 0, 'f', 1);
    pressures_->setText(text);
  });
  connect(sim_speed_, &QComboBox::currentIndexChanged, this, [this] {
    if (rig_->session()) rig_->session()->SetSimulationPace(simulationPace());
  });
  connect(connect_, &QPushButton::clicked, this, [this] {
    if (rig_->session()) rig_->session()->Connect();
  });
  connect(home_, &QPushButton::clicked, this, [this] {
    if (rig_->session()) rig_->session()->Home();
  });
  // Direct call (not queued): the session latches and cancels from this thread at once.
  connect(estop_, &QPushButton::pressed, this, [this] {
    if (rig_->session()) rig_->session()->EmergencyStop();
    message_->setText(
        tr("EMERGENCY STOP latched: killing the motors; both axes unhomed. Release, then home."));
  });
  connect(release_, &QPushButton::clicked, this, [this] {
    if (rig_->session()) rig_->session()->ReleaseEmergencyStop();
    message_->setText(tr("Emergency stop released; home the traverse before moving."));
  });
  connect(rig_, &RigController::statusChanged, this, &RigPanel::OnStatus);
  connect(rig_, &RigController::jobFinished, this, &RigPanel::OnJobFinished);
  // During a sweep the device thread is busy: the points carry the measured stage angles.
  connect(rig_, &RigController::sweepEvent, this, [this](const SweepEventData& e) {
    if (!e.point) return;
    pitch_->setText(tr("%1 deg  (sweep point %2)")
                        .arg(e.point->measured_pitch_deg, 0, 'f', 3)
                        .arg(e.point->index));
    yaw_->setText(tr("%1 deg").arg(e.point->measured_yaw_deg, 0, 'f', 3));
  });
  connect(rig_, &RigController::opened, this, &RigPanel::UpdateEnabled);
  connect(rig_, &RigController::closed, this, &RigPanel::UpdateEnabled);
  UpdateEnabled();
}

void RigPanel::setConfigPath(const QString& path) {
  config_path_->setText(path);
  first_start_->setVisible(path.isEmpty());
  simulated_->setChecked(path.isEmpty());
}

QString RigPanel::configPath() const { return config_path_->text(); }

void RigPanel::setSimulated(bool simulated) { simulated_->setChecked(simulated); }

double RigPanel::simulationPace() const { return sim_speed_->currentData().toDouble(); }

bool RigPanel::openRig() {
  calibration::RigSessionOptions o;
  o.simulated = simulated_->isChecked();
  o.sim_pace = simulationPace();
  const QString path = config_path_->text();
  if (path.isEmpty()) {
    if (!o.simulated) {
      ShowError(tr("choose a rig configuration, or the simulated rig"));
      return false;
    }
    o.rig = traverse::DefaultSimulatedRigConfig(traverse::ControllerKind::kVxm,
                                                traverse::ScannerKind::kDsa3217);
  } else {
    auto config = traverse::ReadRigConfig(path.toStdString());
    if (!config) {
      ShowError(QString::fromStdString(config.error().ToString()));
      return false;
    }
    o.rig = *config;
  }
  const std::string name = o.rig.name;
  if (auto ok = rig_->open(std::move(o)); !ok) {
    ShowError(QString::fromStdString(ok.error().ToString()));
    return false;
  }
  badge_->setVisible(rig_->simulated());
  first_start_->setVisible(false);
  clock_origin_s_.reset();
  last_error_.clear();
  message_->setText(
      tr("Rig %1 open%2. Connect, then home.")
          .arg(QString::fromStdString(name), rig_->simulated() ? tr(" (simulated)") : QString()));
  Q_EMIT rigOpened(QString::fromStdString(name), rig_->simulated());
  return true;
}

void RigPanel::OnStatus(const calibration::RigSnapshot& s) {
  if (s.status) {
    pitch_->setText(AxisText(s.status->pitch));
    yaw_->setText(AxisText(s.status->yaw));
    flow_->setText(s.status->positions_known()
                       ? tr("alpha %1 deg   beta %2 deg")
                             .arg(units::RadToDeg(s.status->flow.alpha_rad), 0, 'f', 3)
                             .arg(units::RadToDeg(s.status->flow.beta_rad), 0, 'f', 3)
                       : tr("unknown (home the traverse)"));
  }
  QString state = s.connected ? tr("connected") : tr("not connected");
  if (!s.job.empty()) state += tr("  |  running: %1").arg(QString::fromStdString(s.job));
  if (s.estop_latched) state += tr("  |  E-STOP LATCHED");
  // (A real rig's clock counts from the machine's boot: shown from the opening of the rig.)
  if (!clock_origin_s_) clock_origin_s_ = s.time_s;
  state += tr("  |  %1 s since the rig was opened").arg(s.time_s - *clock_origin_s_, 0, 'f', 1);
  state_->setText(state);
}

void RigPanel::OnJobFinished(const QString& job, bool ok, const QString& message) {
  if (ok && job == QLatin1String(calibration::RigSession::kEmergencyStopJob)) {
    message_->setText(
        tr("EMERGENCY STOP latched: motors killed, both axes unhomed. Release, "
           "then home."));
  } else if (ok) {
    message_->setText(tr("%1: done").arg(job));
  } else {
    ShowError(tr("%1: %2").arg(job, message));
  }
}

void RigPanel::ShowError(const QString& message) {
  last_error_ = message;
  message_->setText(ErrorHtml(message));
}

void RigPanel::UpdateEnabled() {
  const bool open = rig_->isOpen();
  connect_->setEnabled(open);
  home_->setEnabled(open);
  release_->setEnabled(open);
  for (QPushButton* b : motion_buttons_) b->setEnabled(open);  // nothing to jog before Open
  target_->setMoveEnabled(open);
  badge_->setVisible(rig_->simulated());
}

}  // namespace probecal::ui
