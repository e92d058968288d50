#include "probecal/ui/rig_controller.hpp"

#include <QMetaObject>

namespace probecal::ui {

RigController::RigController(QObject* parent) : QObject(parent) {
  qRegisterMetaType<probecal::calibration::RigSnapshot>();
  qRegisterMetaType<probecal::ui::SweepEventData>();
  qRegisterMetaType<probecal::ui::SampleBatch>();
  qRegisterMetaType<probecal::calibration::SweepRunSummary>();
}

RigController::~RigController() { close(); }

Status RigController::open(calibration::RigSessionOptions options) {
  close();
  // Every callback runs on the device thread and only queues a call on this object's thread;
  // queued calls still pending when this object is gone are dropped by Qt.
  calibration::RigSessionCallbacks cb;
  cb.on_status = [this](const calibration::RigSnapshot& s) {
    QMetaObject::invokeMethod(
        this, [this, s] { Q_EMIT statusChanged(s); }, Qt::QueuedConnection);
  };
  cb.on_job_done = [this](const std::string& job, const Status& outcome) {
    const QString name = QString::fromStdString(job);
    const QString message =
        outcome ? QString() : QString::fromStdString(outcome.error().ToString());
    const bool ok = outcome.has_value();
    QMetaObject::invokeMethod(
        this, [this, name, ok, message] { Q_EMIT jobFinished(name, ok, message); },
        Qt::QueuedConnection);
  };
  cb.on_sweep_event = [this](const calibration::SweepEvent& e) {
    SweepEventData d;
    d.kind = e.kind;
    d.stage = QString::fromStdString(e.stage);
    d.done = e.done;
    d.total = e.total;
    d.eta_s = e.eta_s;
    if (e.point != nullptr) d.point = *e.point;
    QMetaObject::invokeMethod(
        this, [this, d] { Q_EMIT sweepEvent(d); }, Qt::QueuedConnection);
  };
  cb.on_samples = [this](const traverse::RigSamples& s) {
    auto copy = std::make_shared<const traverse::RigSamples>(s);
    QMetaObject::invokeMethod(
        this, [this, copy] { Q_EMIT samplesArrived(copy); }, Qt::QueuedConnection);
  };
  cb.on_sweep_finished = [this](std::int64_t id, const calibration::SweepRunSummary& summary) {
    QMetaObject::invokeMethod(
        this, [this, id, summary] { Q_EMIT sweepFinished(id, summary); }, Qt::QueuedConnection);
  };
  auto session = calibration::RigSession::Open(std::move(options), std::move(cb));
  if (!session) return std::unexpected(session.error());
  session_ = std::move(*session);
  Q_EMIT opened();
  return {};
}

void RigController::close() {
  if (!session_) return;
  session_->Abort();  // a closing window must not leave the traverse moving
  session_->WaitIdle(std::chrono::seconds(10));  // the cancelled job stops the axes
  Q_EMIT aboutToClose();
  session_.reset();  // joins the device thread
  Q_EMIT closed();
}

}  // namespace probecal::ui
