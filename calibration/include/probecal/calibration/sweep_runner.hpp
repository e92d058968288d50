// The calibration sweep runner: connect -> home -> zero (probe covered) -> wait for a steady
// tunnel -> for each planned point: move, settle, sample (fixed or adaptive dwell), reduce,
// commit to the store -> zero after (optional). Every committed point is final: a crash loses at
// most the point being measured, and RunSweep on the same sweep id resumes (re-homes, re-visits
// the last committed point so the tube lag history is as in an uninterrupted run, then skips
// every committed point). On a fault the rig is stopped, what was measured is kept and the sweep
// is marked failed with the fault. Pause, resume and abort come through SweepControl; progress
// and points through SweepHooks. Runs on the rig's clock (virtual time in tests and demos).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <stop_token>
#include <string>
#include <vector>

#include "probecal/calibration/probe_store.hpp"
#include "probecal/calibration/sweep_plan.hpp"
#include "probecal/calibration/sweep_reduction.hpp"
#include "probecal/traverse/rig.hpp"

namespace probecal::calibration {

// Thread-safe control of a running sweep (GUI buttons, CLI signals).
class SweepControl {
 public:
  void Pause();
  void Resume();
  void Abort();
  [[nodiscard]] bool paused() const;
  [[nodiscard]] bool aborted() const;
  [[nodiscard]] std::stop_token token() const { return stop_.get_token(); }
  // Blocks while paused; false when aborted.
  bool WaitWhilePaused();

 private:
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  bool paused_ = false;
  std::stop_source stop_;
};

enum class OperatorRequest { kCoverProbe, kUncoverProbe };

struct SweepEvent {
  enum class Kind { kStage, kPoint, kPaused, kResumed };
  Kind kind = Kind::kStage;
  std::string stage;  // "connect", "home", "zero", "tunnel", "point 12/961", ...
  int done = 0;       // points committed (this run and earlier)
  int total = 0;
  double eta_s = 0.0;                 // of the remaining points, rig-clock seconds
  const SweepPoint* point = nullptr;  // kPoint: the point just committed
};

struct SweepHooks {
  // Asks the operator (or the simulator) to cover / uncover the probe; an error aborts.
  std::function<Status(OperatorRequest)> operator_request;
  // Called before each point is measured (the simulator's per-point determinism).
  std::function<void(int index)> begin_point;
  // Progress and points; called on the runner's thread.
  std::function<void(const SweepEvent&)> on_event;
  // Every stretch of converted samples as it is read (live plots); on the runner's thread.
  std::function<void(const traverse::RigSamples&)> on_samples;
};

struct SweepRunSummary {
  SweepStatus status = SweepStatus::kFailed;
  int planned = 0;
  int committed = 0;       // points stored by this run
  int skipped = 0;         // points already stored (resume)
  double elapsed_s = 0.0;  // rig clock
  std::string message;     // the fault or the reason
};

struct SweepRunOptions {
  ReductionOptions reduction;
  bool keep_raw_samples = true;
};

SweepRunSummary RunSweep(traverse::Rig& rig, const SweepPlan& plan,
                         const std::vector<PlannedPoint>& points, ProbeStore& store,
                         std::int64_t sweep_id, Clock& clock, const SweepRunOptions& options,
                         const SweepHooks& hooks, SweepControl& control);

}  // namespace probecal::calibration
