// SweepPanel: starting and resuming sweeps, and the reactions to the runner's queued signals.
#include <QComboBox>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>

#include <cmath>

#include "probecal/calibration/probe_store.hpp"
#include "probecal/ui/live_trace_plot.hpp"
#include "probecal/ui/sweep_panel.hpp"
#include "widget_support.hpp"

namespace probecal::ui {

bool SweepPanel::startSweep() {
  if (!rig_->session()) {
    ShowError(tr("open a rig first (Rig panel)"));
    return false;
  }
  const std::string name = probeName().toStdString();
  if (name.empty()) {
    ShowError(tr("name the probe (e.g. Kirk)"));
    return false;
  }
  {  // a new probe goes into the library first
    auto store = calibration::ProbeStore::Open(store_path_.toStdString());
    if (!store) {
      ShowError(QString::fromStdString(store.error().ToString()));
      return false;
    }
    if (!store->FindProbe(name)) {
      calibration::ProbeRecord r;
      r.name = name;
      if (auto added = store->AddProbe(r); !added) {
        ShowError(QString::fromStdString(added.error().ToString()));
        return false;
      }
    }
  }
  calibration::SweepRequest request;
  request.store = store_path_.toStdString();
  request.plan = plan();
  request.probe_name = name;
  auto id = rig_->session()->StartSweep(std::move(request));
  if (!id) {
    ShowError(QString::fromStdString(id.error().ToString()));
    return false;
  }
  sweep_id_ = *id;
  points_received_ = 0;
  pressures_->clear();
  UpdatePreview();  // the planned grid, before the state says running
  spider_->graph(0)->data()->clear();
  grid_->graph(1)->data()->clear();
  SetState(State::kRunning);
  message_->setText(tr("sweep %1 started").arg(sweep_id_));
  return true;
}

bool SweepPanel::resumeSweep(qint64 id) {
  if (!rig_->session()) {
    ShowError(tr("open a rig first (Rig panel)"));
    return false;
  }
  calibration::SweepRequest request;
  request.store = store_path_.toStdString();
  request.resume_id = id;
  auto started = rig_->session()->StartSweep(std::move(request));
  if (!started) {
    ShowError(QString::fromStdString(started.error().ToString()));
    return false;
  }
  sweep_id_ = id;
  points_received_ = 0;
  pressures_->clear();
  SetState(State::kRunning);
  message_->setText(tr("sweep %1 resuming").arg(id));
  return true;
}

void SweepPanel::RefreshInterrupted() {
  interrupted_->clear();
  if (store_path_.isEmpty()) return;
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return;
  auto probe = store->FindProbe(probeName().toStdString());
  if (!probe) return;
  auto sweeps = store->ListSweeps(probe->id);
  if (!sweeps) return;
  for (const auto& s : *sweeps) {
    if (s.status == calibration::SweepStatus::kComplete) continue;
    interrupted_->addItem(tr("sweep %1 (%2, %3)")
                              .arg(s.id)
                              .arg(QString::fromStdString(std::string(ToString(s.status))))
                              .arg(QString::fromStdString(s.source)),
                          QVariant::fromValue<qlonglong>(s.id));
  }
  resume_interrupted_->setEnabled(interrupted_->count() > 0 && state_ != State::kRunning &&
                                  state_ != State::kPaused);
}

void SweepPanel::OnSweepEvent(const SweepEventData& e) {
  using Kind = calibration::SweepEvent::Kind;
  if (e.kind == Kind::kPaused) SetState(State::kPaused);
  if (e.kind == Kind::kResumed) SetState(State::kRunning);
  progress_->setMaximum(std::max(e.total, 1));
  progress_->setValue(e.done);
  QString text = e.stage;
  if (e.eta_s > 0.0) text += tr("   ETA %1 s (rig clock)").arg(std::lround(e.eta_s));
  stage_->setText(text);
  if (e.kind == Kind::kPoint && e.point) {
    ++points_received_;
    AddMeasuredPoint(*e.point);
  }
}

void SweepPanel::OnSamples(const SampleBatch& s) {
  if (!s || s->size() == 0) return;
  std::vector<std::span<const double>> channels;
  for (const auto& hole : s->hole_pa) channels.emplace_back(hole);
  channels.emplace_back(s->dynamic_pa);
  pressures_->append(s->device_time_s, channels);
}

void SweepPanel::OnFinished(qint64 sweep_id, const calibration::SweepRunSummary& summary) {
  const bool complete = summary.status == calibration::SweepStatus::kComplete;
  SetState(State::kFinished);
  pressures_->refresh();
  const QString status = QString::fromStdString(std::string(ToString(summary.status)));
  message_->setText(tr("sweep %1 %2: %3 points measured, %4 already stored, %5 s on the rig clock"
                       "%6")
                        .arg(sweep_id)
                        .arg(status)
                        .arg(summary.committed)
                        .arg(summary.skipped)
                        .arg(summary.elapsed_s, 0, 'f', 0)
                        .arg(summary.message.empty()
                                 ? QString()
                                 : QStringLiteral("\n") + QString::fromStdString(summary.message)));
  if (!complete) last_error_ = QString::fromStdString(summary.message);
  RefreshInterrupted();
  Q_EMIT sweepFinished(sweep_id, complete);
}

void SweepPanel::SetState(State state) {
  state_ = state;
  const bool active = state == State::kRunning || state == State::kPaused;
  start_->setEnabled(!active);
  pause_->setEnabled(state == State::kRunning);
  resume_->setEnabled(state == State::kPaused);
  abort_->setEnabled(active);
  resume_interrupted_->setEnabled(!active && interrupted_->count() > 0);
}

void SweepPanel::ShowError(const QString& message) {
  last_error_ = message;
  message_->setText(ErrorHtml(message));
}

}  // namespace probecal::ui
