#include "probecal/calibration/rig_session.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "probecal/traverse/rig.hpp"

namespace probecal::calibration {

Status RigSessionOptions::Validate() const {
  // A simulated rig's ports are filled in by the simulator; OpenRig checks the rest then.
  if (!simulated) {
    if (auto ok = rig.Validate(); !ok) return ok;
  }
  if (!(idle_poll_s > 0.0 && idle_poll_s <= 10.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "rig session: idle poll must be in (0, 10] s");
  }
  if (!(motion_publish_s >= 0.0 && motion_publish_s <= 10.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "rig session: motion snapshots must be at most 10 s apart");
  }
  if (!(sim_pace >= 0.0 && sim_pace <= 100.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "rig session: simulation pace must be in [0, 100]");
  }
  if (!(sim_q_pa > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "rig session: simulated q must be > 0 Pa");
  }
  return {};
}

// The device thread: a queue of jobs, the stop source of the one running, idle polls.
class RigSession::Worker {
 public:
  struct Job {
    std::string name;
    std::function<Status(std::stop_token)> run;
  };

  explicit Worker(RigSession& session)
      : session_(session), thread_([this](std::stop_token s) { Loop(s); }) {}
  ~Worker() {
    Cancel();
    thread_.request_stop();
    changed_.notify_all();
    // jthread joins; the job in progress ends at its next cancellation point.
  }

  void Post(Job job) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(job));
    }
    changed_.notify_all();
  }
  void Cancel() {
    std::lock_guard lock(mutex_);
    queue_.clear();
    if (running_) current_stop_.request_stop();
  }
  [[nodiscard]] bool Idle() const {
    std::lock_guard lock(mutex_);
    return queue_.empty() && !running_;
  }
  bool WaitIdle(std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return idle_.wait_for(lock, timeout, [&] { return queue_.empty() && !running_; });
  }

 private:
  void Loop(std::stop_token stop) {
    const auto poll = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::duration<double>(session_.options_.idle_poll_s));
    while (!stop.stop_requested()) {
      std::optional<Job> job;
      std::stop_token job_stop;
      {
        std::unique_lock lock(mutex_);
        if (queue_.empty()) {
          idle_.notify_all();
          changed_.wait_for(lock, poll, [&] { return !queue_.empty() || stop.stop_requested(); });
        }
        if (stop.stop_requested()) break;
        if (!queue_.empty()) {
          job = std::move(queue_.front());
          queue_.pop_front();
          running_ = true;
          current_stop_ = std::stop_source{};
          job_stop = current_stop_.get_token();
        }
      }
      if (!job) {  // idle: virtual time follows real time, then a status poll
        if (auto* v = dynamic_cast<VirtualClock*>(session_.clock_.get())) v->Advance(poll);
        session_.PublishStatus();
        continue;
      }
      session_.job_running_ = job->name;
      session_.last_motion_publish_.reset();
      session_.PublishStatus();
      const Status outcome = job->run(job_stop);
      session_.job_running_.clear();
      if (session_.callbacks_.on_job_done) session_.callbacks_.on_job_done(job->name, outcome);
      session_.PublishStatus();
      {
        std::lock_guard lock(mutex_);
        running_ = false;
      }
      idle_.notify_all();
    }
    std::lock_guard lock(mutex_);
    running_ = false;
    idle_.notify_all();
  }

  RigSession& session_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  mutable std::condition_variable idle_;
  std::deque<Job> queue_;
  bool running_ = false;
  std::stop_source current_stop_;
  std::jthread thread_;  // last: starts after the members above exist
};

Result<std::unique_ptr<RigSession>> RigSession::Open(RigSessionOptions options,
                                                     RigSessionCallbacks callbacks) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  std::unique_ptr<RigSession> s(new RigSession());
  s->callbacks_ = std::move(callbacks);
  s->clock_ = options.clock;
  if (!s->clock_) {
    if (options.simulated) {
      s->clock_ = std::make_shared<VirtualClock>();
    } else {
      s->clock_ = std::make_shared<SteadyClock>();
    }
  }
  if (auto* v = dynamic_cast<VirtualClock*>(s->clock_.get())) v->SetPace(options.sim_pace);
  traverse::RigConfig effective = options.rig;
  if (options.simulated) {
    SweepSetup setup;
    setup.rig = options.rig;
    setup.seed = options.seed;
    setup.sim_probe = options.sim_probe;
    setup.sim_q_pa = options.sim_q_pa;
    auto sim = StartSimulatedRig(setup, s->clock_);
    if (!sim) return std::unexpected(sim.error());
    s->sim_ = std::move(*sim);
    effective = s->sim_->config();
  }
  auto rig = traverse::OpenRig(effective, s->clock_);
  if (!rig) return std::unexpected(rig.error());
  s->rig_ = std::make_unique<traverse::Rig>(std::move(*rig));
  s->rig_->traverse->SetEmergencyStop(s->estop_);
  RigSession* self = s.get();
  s->rig_->traverse->SetMotionObserver(
      [self](const traverse::TraverseStatus& st) { self->PublishMotion(st); });
  s->options_ = std::move(options);
  s->worker_ = std::make_unique<Worker>(*s);
  return s;
}

RigSession::~RigSession() {
  worker_.reset();  // cancels and joins before the rig and the simulator go
  rig_.reset();
  if (sim_) sim_->Stop();
}

void RigSession::Post(std::string name, std::function<Status(std::stop_token)> job) {
  worker_->Post({std::move(name), std::move(job)});
}

RigSnapshot RigSession::Snapshot() const {
  RigSnapshot snap;
  snap.time_s = ToSeconds(clock_->Now());
  snap.estop_latched = estop_->latched();
  if (snap.estop_latched) {
    snap.estop_press_s = ToSeconds(estop_->triggered_at());
    if (auto k = estop_->killed_at()) snap.estop_kill_s = ToSeconds(*k);
  }
  snap.connected = connected_;
  snap.job = job_running_;
  return snap;
}

void RigSession::PublishStatus() {
  if (!callbacks_.on_status) return;
  RigSnapshot snap = Snapshot();
  if (connected_ && job_running_.empty()) {  // a job's own moves report through PublishMotion
    auto st = rig_->traverse->QueryStatus();
    if (st) snap.status = *st;
  }
  callbacks_.on_status(snap);
}

void RigSession::PublishMotion(const traverse::TraverseStatus& status) {
  if (!callbacks_.on_status) return;
  const auto now = std::chrono::steady_clock::now();
  const auto gap = std::chrono::duration<double>(options_.motion_publish_s);
  if (last_motion_publish_ && now - *last_motion_publish_ < gap) return;
  last_motion_publish_ = now;
  RigSnapshot snap = Snapshot();
  snap.status = status;
  snap.in_motion = true;
  callbacks_.on_status(snap);
}

void RigSession::Connect() {
  Post("connect", [this](std::stop_token) {
    auto ok = traverse::ConnectRig(*rig_);
    connected_ = ok.has_value();
    return ok;
  });
}

void RigSession::Home() {
  Post("home", [this](std::stop_token stop) { return rig_->traverse->Home(stop); });
}

void RigSession::Jog(StageAxis axis, double delta_deg) {
  Post("jog", [this, axis, delta_deg](std::stop_token stop) -> Status {
    auto st = rig_->traverse->QueryStatus();
    if (!st) return std::unexpected(st.error());
    traverse::StageAngles target{st->pitch.position_deg, st->yaw.position_deg};
    (axis == StageAxis::kPitch ? target.pitch_deg : target.yaw_deg) += delta_deg;
    // A jog may retreat from a switch towards the soft limits in steps (Axis::Reach).
    return rig_->traverse->MoveToStage(target, stop, traverse::Axis::Reach::kRetreat);
  });
}

void RigSession::MoveToStage(traverse::StageAngles stage) {
  Post("move",
       [this, stage](std::stop_token stop) { return rig_->traverse->MoveToStage(stage, stop); });
}

void RigSession::MoveToFlow(double alpha_deg, double beta_deg) {
  Post("move", [this, alpha_deg, beta_deg](std::stop_token stop) {
    return rig_->traverse->MoveToFlow(alpha_deg, beta_deg, stop);
  });
}

void RigSession::Sample(double seconds) {
  Post("sample", [this, seconds](std::stop_token stop) -> Status {
    if (!(seconds >= 0.1 && seconds <= 60.0)) {
      return MakeError(ErrorCode::kInvalidArgument, "sample: the duration must be 0.1-60 s");
    }
    auto samples = traverse::SampleRig(*rig_, seconds, stop);
    if (!samples) return std::unexpected(samples.error());
    if (callbacks_.on_samples) callbacks_.on_samples(*samples);
    return {};
  });
}

void RigSession::Abort() {
  worker_->Cancel();
  std::lock_guard lock(sweep_mutex_);
  if (sweep_control_) sweep_control_->Abort();
}

void RigSession::EmergencyStop() {
  estop_->Trigger(clock_->Now());
  Abort();
  // A move in progress is killed at its next poll; a traverse standing still gets the kill here,
  // next on the device thread (after the cancelled job, if one runs). Both axes are unhomed by
  // the press itself (EmergencyStop::presses), whatever reaches the controller.
  if (connected_) {
    Post(kEmergencyStopJob,
         [this](std::stop_token) { return rig_->traverse->KillForEmergencyStop(); });
  }
}

void RigSession::SetSimulationPace(double pace) {
  if (auto* v = dynamic_cast<VirtualClock*>(clock_.get())) v->SetPace(pace);
}

void RigSession::ReleaseEmergencyStop() { estop_->Release(); }

bool RigSession::Idle() const { return worker_->Idle(); }

bool RigSession::WaitIdle(std::chrono::milliseconds real_timeout) const {
  return worker_->WaitIdle(real_timeout);
}

}  // namespace probecal::calibration
