// The rig as a session for the GUI (or any caller that wants the rig on its own thread): the
// simulator when asked, the opened rig, and one device thread that runs the jobs posted to it one
// at a time (connect, home, jog, move, a sweep) and polls the traverse between jobs. Everything
// it learns comes back through callbacks on that thread (the GUI turns them into queued signals).
// The emergency stop, pause, resume and abort work from any thread while a job runs. Destruction
// aborts the job in progress and joins the thread; the job's own cancel bounds the wait.
//
// Time: on a VirtualClock (simulated rig) jobs run as fast as the simulators answer, and while
// idle the session advances virtual time with real time, so the simulated tunnel lives on.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "probecal/calibration/sweep_runner.hpp"
#include "probecal/calibration/sweep_setup.hpp"
#include "probecal/traverse/emergency_stop.hpp"
#include "probecal/traverse/pitch_yaw_traverse.hpp"

namespace probecal::calibration {

struct RigSessionOptions {
  traverse::RigConfig rig;
  bool simulated = false;  // start the in-process simulator of `rig` (its ports replaced)
  std::uint64_t seed = 1;
  std::string sim_probe;  // PCF of the simulated probe; empty: the hemisphere
  double sim_q_pa = 600.0;
  std::shared_ptr<Clock> clock;  // default: a VirtualClock when simulated, else the steady clock
  double idle_poll_s = 0.25;     // status polls while idle (real seconds)
  // While a move runs, a snapshot with the positions at most this often (real seconds; 0: at
  // every poll of the axis), so the operator sees the stage travel.
  double motion_publish_s = 0.05;
  // Simulated rig: real seconds per rig second (VirtualClock::SetPace); 0 runs as fast as the
  // simulators answer, 1 in real time (an operator watching, the e-stop test).
  double sim_pace = 0.0;

  [[nodiscard]] Status Validate() const;
};

struct RigSnapshot {
  double time_s = 0.0;                             // rig clock
  std::optional<traverse::TraverseStatus> status;  // empty before the first successful poll
  bool estop_latched = false;
  std::optional<double> estop_press_s;  // rig clock when the latched e-stop was pressed
  std::optional<double> estop_kill_s;   // rig clock when it killed a move, if one was running
  bool connected = false;
  std::string job;  // the job running, empty when idle
  // The snapshot was taken by a move in progress (its positions then change while the job runs).
  bool in_motion = false;
};

struct RigSessionCallbacks {  // all called on the device thread
  std::function<void(const RigSnapshot&)> on_status;
  std::function<void(const std::string& job, const Status& outcome)> on_job_done;
  std::function<void(const SweepEvent&)> on_sweep_event;
  std::function<void(const traverse::RigSamples&)> on_samples;
  std::function<void(std::int64_t sweep_id, const SweepRunSummary&)> on_sweep_finished;
};

struct SweepRequest {
  std::filesystem::path store;
  SweepPlan plan;          // of a new sweep
  std::string probe_name;  // of a new sweep
  std::optional<std::int64_t> resume_id;
  SweepRunOptions options;
  // The operator's answer on a real rig (the simulator covers its probe itself); device thread.
  std::function<Status(OperatorRequest)> operator_request;
};

enum class StageAxis { kPitch, kYaw };

class RigSession {
 public:
  static Result<std::unique_ptr<RigSession>> Open(RigSessionOptions options,
                                                  RigSessionCallbacks callbacks);
  ~RigSession();
  RigSession(const RigSession&) = delete;
  RigSession& operator=(const RigSession&) = delete;

  // Jobs, queued and run in order on the device thread; each reports through on_job_done.
  void Connect();
  void Home();
  void Jog(StageAxis axis, double delta_deg);
  void MoveToStage(traverse::StageAngles stage);
  // The stage angles at which the probe sees (alpha, beta), degrees (the rig's kinematics).
  void MoveToFlow(double alpha_deg, double beta_deg);
  // Samples the scanner for `seconds` (0.1-60 s) at the stage as it stands (job "sample"); the
  // samples arrive through on_samples, as a sweep's do.
  void Sample(double seconds);
  // Checks the request and creates (or, for a resume, reopens) the sweep record here, so that a
  // bad plan or an unknown probe comes back at once; the sweep then runs as a job.
  Result<std::int64_t> StartSweep(SweepRequest request);

  void PauseSweep();
  void ResumeSweep();
  void Abort();  // the job in progress (decelerating stop) and every queued job
  // Latches the emergency stop: the move in progress is killed at its next poll, the job and
  // the queue are cancelled, the controller is sent its kill command even when nothing moves
  // (job kEmergencyStopJob), both axes are unhomed, and nothing moves until ReleaseEmergencyStop
  // and a new Home.
  void EmergencyStop();
  static constexpr const char* kEmergencyStopJob = "emergency stop";
  void ReleaseEmergencyStop();
  [[nodiscard]] bool emergency_stop_latched() const { return estop_->latched(); }

  // Changes the simulated rig's pace while it runs (see RigSessionOptions::sim_pace).
  void SetSimulationPace(double real_seconds_per_rig_second);

  [[nodiscard]] bool Idle() const;
  bool WaitIdle(std::chrono::milliseconds real_timeout) const;
  [[nodiscard]] bool simulated() const { return sim_ != nullptr; }
  [[nodiscard]] traverse::SimulatedRig* simulator() const { return sim_.get(); }
  [[nodiscard]] const std::shared_ptr<Clock>& clock() const { return clock_; }
  [[nodiscard]] const traverse::RigConfig& config() const { return options_.rig; }

 private:
  class Worker;
  RigSession() = default;
  void Post(std::string name, std::function<Status(std::stop_token)> job);
  // Device thread: the snapshot common to both (clock, e-stop, connection, job running); idle,
  // PublishStatus polls the traverse; during a move PublishMotion passes the axes' last poll.
  [[nodiscard]] RigSnapshot Snapshot() const;
  void PublishStatus();
  void PublishMotion(const traverse::TraverseStatus& status);

  RigSessionOptions options_;
  RigSessionCallbacks callbacks_;
  std::shared_ptr<Clock> clock_;
  std::shared_ptr<traverse::EmergencyStop> estop_ = std::make_shared<traverse::EmergencyStop>();
  std::unique_ptr<traverse::SimulatedRig> sim_;
  std::unique_ptr<traverse::Rig> rig_;
  std::unique_ptr<Worker> worker_;
  std::atomic<bool> connected_{false};
  std::string job_running_;                                                   // device thread
  std::optional<std::chrono::steady_clock::time_point> last_motion_publish_;  // device thread
  std::shared_ptr<SweepControl> sweep_control_;  // of the sweep running, if any
  std::mutex sweep_mutex_;
};

}  // namespace probecal::calibration
