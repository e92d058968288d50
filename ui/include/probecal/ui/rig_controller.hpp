// The GUI's handle on the rig: owns a calibration::RigSession (whose device thread does all the
// talking to the hardware or the simulator) and turns its callbacks into queued Qt signals, so
// slots run on the UI thread and nothing the device thread holds is touched there. Shared by
// the Rig and Sweep panels. Buttons call the session's thread-safe controls directly (the
// emergency stop never waits for a queue).
#pragma once

#include <QMetaType>
#include <QObject>
#include <QString>

#include <memory>
#include <optional>

#include "probecal/calibration/rig_session.hpp"

namespace probecal::ui {

// A sweep event with its point copied (the runner's pointer is only valid in the callback).
struct SweepEventData {
  calibration::SweepEvent::Kind kind = calibration::SweepEvent::Kind::kStage;
  QString stage;
  int done = 0;
  int total = 0;
  double eta_s = 0.0;
  std::optional<calibration::SweepPoint> point;
};

// A stretch of samples (shared: one copy for every receiver).
using SampleBatch = std::shared_ptr<const traverse::RigSamples>;

class RigController : public QObject {
  Q_OBJECT

 public:
  explicit RigController(QObject* parent = nullptr);
  ~RigController() override;

  // Opens a session (closing the one open); the error names the port or the config.
  Status open(calibration::RigSessionOptions options);
  void close();
  [[nodiscard]] bool isOpen() const { return session_ != nullptr; }
  [[nodiscard]] bool simulated() const { return session_ && session_->simulated(); }
  // The open session, or nullptr.
  [[nodiscard]] calibration::RigSession* session() const { return session_.get(); }

 Q_SIGNALS:
  void opened();
  // After the running job was aborted and the device thread went idle (the motion stopped), just
  // before the session and its devices go.
  void aboutToClose();
  void closed();
  void statusChanged(const probecal::calibration::RigSnapshot& snapshot);
  void jobFinished(const QString& job, bool ok, const QString& message);
  void sweepEvent(const probecal::ui::SweepEventData& event);
  void samplesArrived(const probecal::ui::SampleBatch& samples);
  void sweepFinished(qint64 sweep_id, const probecal::calibration::SweepRunSummary& summary);

 private:
  std::unique_ptr<calibration::RigSession> session_;
};

}  // namespace probecal::ui

Q_DECLARE_METATYPE(probecal::calibration::RigSnapshot)
Q_DECLARE_METATYPE(probecal::ui::SweepEventData)
Q_DECLARE_METATYPE(probecal::ui::SampleBatch)
Q_DECLARE_METATYPE(probecal::calibration::SweepRunSummary)
