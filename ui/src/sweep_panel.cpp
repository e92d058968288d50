#include "probecal/ui/sweep_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QVBoxLayout>

#include <cmath>

#include "probecal/calibration/probe_store.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/traverse/simulated_rig.hpp"
#include "probecal/ui/live_trace_plot.hpp"
#include "probecal/ui/plot_view.hpp"
#include "widget_support.hpp"

namespace probecal::ui {
namespace {

QDoubleSpinBox* AngleBox(QWidget* parent, double lo, double hi, double value) {
  auto* b = new QDoubleSpinBox(parent);
  b->setRange(lo, hi);
  b->setDecimals(2);
  b->setSingleStep(0.5);
  b->setValue(value);
  return b;
}

QString Duration(double s) {
  if (s >= 3600.0) return QStringLiteral("%1 h").arg(s / 3600.0, 0, 'f', 1);
  if (s >= 120.0) return QStringLiteral("%1 min").arg(s / 60.0, 0, 'f', 1);
  return QStringLiteral("%1 s").arg(s, 0, 'f', 0);
}

}  // namespace

SweepPanel::SweepPanel(RigController* rig, QWidget* parent) : QWidget(parent), rig_(rig) {
  auto* layout = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  left->addWidget(BuildPlanEditor());

  auto* run = new QGroupBox(tr("Run"), this);
  auto* run_grid = new QGridLayout(run);
  start_ = new QPushButton(tr("Start sweep"), this);
  pause_ = new QPushButton(tr("Pause"), this);
  resume_ = new QPushButton(tr("Resume"), this);
  abort_ = new QPushButton(tr("Abort"), this);
  start_->setObjectName(QStringLiteral("start_sweep"));
  pause_->setObjectName(QStringLiteral("pause_sweep"));
  resume_->setObjectName(QStringLiteral("resume_sweep"));
  abort_->setObjectName(QStringLiteral("abort_sweep"));
  run_grid->addWidget(start_, 0, 0);
  run_grid->addWidget(pause_, 0, 1);
  run_grid->addWidget(resume_, 0, 2);
  run_grid->addWidget(abort_, 0, 3);
  interrupted_ = new QComboBox(this);
  resume_interrupted_ = new QPushButton(tr("Resume interrupted"), this);
  run_grid->addWidget(interrupted_, 1, 0, 1, 3);
  run_grid->addWidget(resume_interrupted_, 1, 3);
  progress_ = new QProgressBar(this);
  stage_ = new QLabel(this);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  run_grid->addWidget(progress_, 2, 0, 1, 4);
  run_grid->addWidget(stage_, 3, 0, 1, 4);
  run_grid->addWidget(message_, 4, 0, 1, 4);
  left->addWidget(run);
  left->addStretch();
  layout->addLayout(left, 0);

  SetupPlots();
  auto* plots = new QSplitter(Qt::Vertical, this);
  plots->addWidget(pressures_);
  auto* lower = new QSplitter(Qt::Horizontal, plots);
  lower->addWidget(spider_);
  lower->addWidget(grid_);
  plots->addWidget(lower);
  layout->addWidget(plots, 1);

  connect(start_, &QPushButton::clicked, this, [this] { startSweep(); });
  connect(pause_, &QPushButton::clicked, this, [this] {
    if (rig_->session()) rig_->session()->PauseSweep();
  });
  connect(resume_, &QPushButton::clicked, this, [this] {
    if (rig_->session()) rig_->session()->ResumeSweep();
  });
  connect(abort_, &QPushButton::clicked, this, [this] {
    if (rig_->session()) rig_->session()->Abort();
  });
  connect(resume_interrupted_, &QPushButton::clicked, this, [this] {
    bool ok = false;
    const qint64 id = interrupted_->currentData().toLongLong(&ok);
    if (ok) resumeSweep(id);
  });
  connect(rig_, &RigController::sweepEvent, this, &SweepPanel::OnSweepEvent);
  connect(rig_, &RigController::samplesArrived, this, &SweepPanel::OnSamples);
  connect(rig_, &RigController::sweepFinished, this, &SweepPanel::OnFinished);
  connect(rig_, &RigController::opened, this, [this] { UpdatePreview(); });
  setPlan(base_plan_);
  SetState(State::kIdle);
}

QWidget* SweepPanel::BuildPlanEditor() {
  auto* box = new QGroupBox(tr("Plan"), this);
  auto* form = new QFormLayout(box);
  probe_ = new QComboBox(this);
  probe_->setEditable(true);
  form->addRow(tr("Probe"), probe_);
  pitch_from_ = AngleBox(this, -90, 90, -15), pitch_to_ = AngleBox(this, -90, 90, 15);
  pitch_step_ = AngleBox(this, 0.05, 45, 1);
  yaw_from_ = AngleBox(this, -90, 90, -18), yaw_to_ = AngleBox(this, -90, 90, 18);
  yaw_step_ = AngleBox(this, 0.05, 45, 1);
  auto range_row = [this](QDoubleSpinBox* a, QDoubleSpinBox* b, QDoubleSpinBox* c) {
    auto* row = new QHBoxLayout;
    row->addWidget(a);
    row->addWidget(new QLabel(tr("to"), this));
    row->addWidget(b);
    row->addWidget(new QLabel(tr("step"), this));
    row->addWidget(c);
    return row;
  };
  form->addRow(tr("Pitch (stage deg)"), range_row(pitch_from_, pitch_to_, pitch_step_));
  form->addRow(tr("Yaw (stage deg)"), range_row(yaw_from_, yaw_to_, yaw_step_));
  settle_ = AngleBox(this, 0.0, 60.0, 1.0);
  settle_->setSuffix(tr(" s"));
  dwell_ = AngleBox(this, 0.05, 120.0, 5.0);
  dwell_->setSuffix(tr(" s"));
  form->addRow(tr("Settle"), settle_);
  form->addRow(tr("Dwell"), dwell_);
  order_ = new QComboBox(this);
  order_->addItem(tr("serpentine"));
  order_->addItem(tr("raster"));
  form->addRow(tr("Order"), order_);
  reference_every_ = new QSpinBox(this);
  reference_every_->setRange(0, 10000);
  reference_every_->setSpecialValueText(tr("never"));
  form->addRow(tr("Re-visit (0,0) every"), reference_every_);
  auto* files = new QHBoxLayout;
  auto* load = new QPushButton(tr("Load plan..."), this);
  auto* save = new QPushButton(tr("Save plan..."), this);
  files->addWidget(load);
  files->addWidget(save);
  form->addRow(QString(), files);
  preview_ = new QLabel(this);
  preview_->setObjectName(QStringLiteral("plan_preview"));
  form->addRow(tr("Preview"), preview_);
  for (auto* b :
       {pitch_from_, pitch_to_, pitch_step_, yaw_from_, yaw_to_, yaw_step_, settle_, dwell_}) {
    connect(b, &QDoubleSpinBox::valueChanged, this, [this] { UpdatePreview(); });
  }
  connect(order_, &QComboBox::currentIndexChanged, this, [this] { UpdatePreview(); });
  connect(reference_every_, &QSpinBox::valueChanged, this, [this] { UpdatePreview(); });
  connect(probe_, &QComboBox::currentTextChanged, this, [this] { RefreshInterrupted(); });
  connect(load, &QPushButton::clicked, this, [this] {
    const QString path = OpenFileName(this, tr("Sweep plan"), tr("Plan (*.json)"));
    if (path.isEmpty()) return;
    auto p = calibration::ReadSweepPlan(path.toStdString());
    if (!p) return ShowError(QString::fromStdString(p.error().ToString()));
    setPlan(*p);
  });
  connect(save, &QPushButton::clicked, this, [this] {
    const QString path = SaveFileName(this, tr("Sweep plan"), tr("Plan (*.json)"));
    if (path.isEmpty()) return;
    if (auto ok = WriteFileAtomically(path.toStdString(), calibration::WriteSweepPlan(plan()));
        !ok) {
      ShowError(QString::fromStdString(ok.error().ToString()));
    }
  });
  return box;
}

void SweepPanel::setStorePath(const QString& path) {
  store_path_ = path;
  if (auto ok = FillProbeNames(probe_, path, QStringLiteral("Kirk")); !ok) {
    return ShowError(QString::fromStdString(ok.error().ToString()));
  }
  RefreshInterrupted();
}

void SweepPanel::setProbeName(const QString& name) { probe_->setCurrentText(name); }

QString SweepPanel::probeName() const { return probe_->currentText().trimmed(); }

void SweepPanel::setPlan(const calibration::SweepPlan& p) {
  base_plan_ = p;
  const QSignalBlocker blocks[] = {QSignalBlocker(pitch_from_), QSignalBlocker(pitch_to_),
                                   QSignalBlocker(pitch_step_), QSignalBlocker(yaw_from_),
                                   QSignalBlocker(yaw_to_),     QSignalBlocker(yaw_step_),
                                   QSignalBlocker(settle_),     QSignalBlocker(dwell_)};
  pitch_from_->setValue(p.grid.pitch.from_deg), pitch_to_->setValue(p.grid.pitch.to_deg);
  pitch_step_->setValue(p.grid.pitch.step_deg);
  yaw_from_->setValue(p.grid.yaw.from_deg), yaw_to_->setValue(p.grid.yaw.to_deg);
  yaw_step_->setValue(p.grid.yaw.step_deg);
  settle_->setValue(p.settle.time_s);
  dwell_->setValue(p.dwell.mode == calibration::DwellPolicy::Mode::kFixed ? p.dwell.time_s
                                                                          : p.dwell.min_s);
  order_->setCurrentIndex(p.order == calibration::PointOrder::kRaster ? 1 : 0);
  reference_every_->setValue(p.reference_every);
  UpdatePreview();
}

calibration::SweepPlan SweepPanel::plan() const {
  calibration::SweepPlan p = base_plan_;
  p.grid.kind = calibration::SweepGrid::Kind::kPitchYaw;
  p.grid.pitch = {pitch_from_->value(), pitch_to_->value(), pitch_step_->value()};
  p.grid.yaw = {yaw_from_->value(), yaw_to_->value(), yaw_step_->value()};
  p.settle.time_s = settle_->value();
  if (p.dwell.mode == calibration::DwellPolicy::Mode::kFixed) {
    p.dwell.time_s = dwell_->value();
  } else {
    p.dwell.min_s = dwell_->value();
  }
  p.order = order_->currentIndex() == 1 ? calibration::PointOrder::kRaster
                                        : calibration::PointOrder::kSerpentine;
  p.reference_every = reference_every_->value();
  return p;
}

void SweepPanel::UpdatePreview() {
  const calibration::SweepPlan p = plan();
  const traverse::RigConfig rig =
      rig_->session() ? rig_->session()->config()
                      : traverse::DefaultSimulatedRigConfig(traverse::ControllerKind::kVxm,
                                                            traverse::ScannerKind::kDsa3217);
  if (auto ok = p.Validate(); !ok) {
    preview_->setText(QString::fromStdString(ok.error().message));
    return;
  }
  auto points = calibration::ExpandPlanForRig(p, rig.traverse.axes);
  if (!points) {
    preview_->setText(QString::fromStdString(points.error().message));
    return;
  }
  const auto& a = rig.traverse.axes;
  const auto pv = calibration::Preview(p, *points, {a.pitch.speed_deg_s, a.pitch.accel_deg_s2},
                                       {a.yaw.speed_deg_s, a.yaw.accel_deg_s2});
  preview_->setText(tr("%1 points (grid %2, references %3, validation %4)\n"
                       "travel pitch %5 deg, yaw %6 deg; about %7")
                        .arg(pv.points)
                        .arg(pv.grid_points)
                        .arg(pv.reference_points)
                        .arg(pv.validation_points)
                        .arg(pv.pitch_travel_deg, 0, 'f', 0)
                        .arg(pv.yaw_travel_deg, 0, 'f', 0)
                        .arg(Duration(pv.estimated_s)));
  if (state_ != State::kRunning && state_ != State::kPaused) ShowPlannedGrid(*points);
}

}  // namespace probecal::ui
