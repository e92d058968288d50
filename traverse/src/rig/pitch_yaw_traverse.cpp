#include "probecal/traverse/pitch_yaw_traverse.hpp"

#include "probecal/core/units.hpp"

namespace probecal::traverse {

Status TraverseConfig::Validate() const {
  if (auto ok = pitch.Validate(); !ok) return ok;
  if (auto ok = yaw.Validate(); !ok) return ok;
  if (pitch.motor == yaw.motor) {
    return MakeError(ErrorCode::kInvalidArgument, "pitch and yaw axes use the same motor");
  }
  return kinematics.Validate();
}

PitchYawTraverse::PitchYawTraverse(std::unique_ptr<MotionController> controller,
                                   TraverseConfig config, std::shared_ptr<Clock> clock)
    : controller_(std::move(controller)),
      config_(std::move(config)),
      clock_(std::move(clock)),
      pitch_(config_.pitch, *controller_, clock_),
      yaw_(config_.yaw, *controller_, clock_) {}

Status PitchYawTraverse::Connect() {
  if (auto ok = config_.Validate(); !ok) return ok;
  if (auto ok = controller_->Connect(); !ok) return Guard(ok);
  if (auto ok = pitch_.Configure(); !ok) return Guard(ok);
  return Guard(yaw_.Configure());
}

Status PitchYawTraverse::Guard(Status outcome) {
  if (outcome) return outcome;
  const Error& e = outcome.error();
  // Refused requests and operator stops are not faults: nothing moved that should not have.
  if (estop_ && estop_->latched()) {  // the controller killed every motor
    pitch_.MarkUnhomed();
    yaw_.MarkUnhomed();
    return outcome;
  }
  if (e.code == ErrorCode::kInvalidArgument || e.code == ErrorCode::kCancelled) return outcome;
  (void)controller_->Stop();
  pitch_.MarkUnhomed();
  yaw_.MarkUnhomed();
  Error reported = e;
  if (reported.file.empty()) reported.file = std::string(controller_->port());
  halt_ = reported;
  return std::unexpected(reported);
}

Status PitchYawTraverse::RefuseIfEmergencyStopped() const {
  if (!estop_ || !estop_->latched()) return {};
  return std::unexpected(Error{ErrorCode::kCancelled,
                               "emergency stop latched; release it, then home the traverse",
                               std::string(controller_->port()), 0, -1});
}

Status PitchYawTraverse::RefuseIfHalted() const {
  if (!halt_) return {};
  return std::unexpected(
      Error{ErrorCode::kInvalidArgument,
            "traverse halted after a fault (" + halt_->message + "); home it before moving",
            std::string(controller_->port()), 0, -1});
}

Status PitchYawTraverse::Home(std::stop_token stop) {
  if (auto ok = RefuseIfEmergencyStopped(); !ok) return ok;
  halt_.reset();
  last_pitch_.reset();  // step counts before the reference run mean nothing after it
  last_yaw_.reset();
  // The observer shows both axes during the reference runs too (each unhomed until its own ends).
  if (observer_) (void)QueryStatus();
  if (auto ok = pitch_.Home(stop); !ok) return Guard(ok);
  if (observer_) {  // pitch as it now is (homed) while yaw's run is shown
    if (auto p = pitch_.QueryStatus()) last_pitch_ = *p;
  }
  if (auto ok = yaw_.Home(stop); !ok) return Guard(ok);
  if (observer_) (void)QueryStatus();
  return {};
}

Status PitchYawTraverse::MoveToStage(const StageAngles& stage, std::stop_token stop,
                                     Axis::Reach reach) {
  if (auto ok = RefuseIfEmergencyStopped(); !ok) return ok;
  if (auto ok = RefuseIfHalted(); !ok) return ok;
  if (!pitch_.homed() || !yaw_.homed()) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                 "traverse not homed; home before moving",
                                 std::string(controller_->port()), 0, -1});
  }
  // Both targets checked against the soft limits before either axis moves (issue 23: a yaw out
  // of range must not leave pitch moved); this also tells the observer where both axes stand.
  auto now = QueryStatus();
  if (!now) return Guard(std::unexpected(now.error()));
  if (auto ok = pitch_.CheckTarget(stage.pitch_deg, now->pitch.position_steps, reach); !ok) {
    return ok;
  }
  if (auto ok = yaw_.CheckTarget(stage.yaw_deg, now->yaw.position_steps, reach); !ok) return ok;
  if (auto ok = pitch_.MoveTo(stage.pitch_deg, stop, reach); !ok) return Guard(ok);
  return Guard(yaw_.MoveTo(stage.yaw_deg, stop, reach));
}

Status PitchYawTraverse::MoveToFlow(double alpha_deg, double beta_deg, std::stop_token stop) {
  const StageAngles stage = config_.kinematics.StageFromFlow(
      FlowAngles{units::DegToRad(alpha_deg), units::DegToRad(beta_deg)});
  return MoveToStage(stage, stop);
}

Status PitchYawTraverse::Stop() { return controller_->Stop(); }

void PitchYawTraverse::SetEmergencyStop(std::shared_ptr<EmergencyStop> estop) {
  estop_ = estop;
  pitch_.SetEmergencyStop(estop);
  yaw_.SetEmergencyStop(std::move(estop));
}

Status PitchYawTraverse::KillForEmergencyStop() {
  pitch_.MarkUnhomed();
  yaw_.MarkUnhomed();
  last_pitch_.reset();
  last_yaw_.reset();
  auto ok = controller_->Kill();
  if (ok && estop_) estop_->NoteKill(clock_->Now());
  if (!ok) {
    Error e = ok.error();
    if (e.file.empty()) e.file = std::string(controller_->port());
    e.message =
        "emergency stop: the kill command failed (" + e.message + "); switch the motor power off";
    return std::unexpected(e);
  }
  return {};
}

void PitchYawTraverse::SetMotionObserver(MotionObserver observer) {
  observer_ = std::move(observer);
  if (!observer_) {
    pitch_.SetMotionObserver({});
    yaw_.SetMotionObserver({});
    return;
  }
  pitch_.SetMotionObserver([this](const AxisStatus& s) { Observe(s, true); });
  yaw_.SetMotionObserver([this](const AxisStatus& s) { Observe(s, false); });
}

void PitchYawTraverse::Observe(const AxisStatus& status, bool is_pitch) {
  (is_pitch ? last_pitch_ : last_yaw_) = status;
  if (observer_ && last_pitch_ && last_yaw_) observer_(Compose(*last_pitch_, *last_yaw_));
}

TraverseStatus PitchYawTraverse::Compose(const AxisStatus& pitch, const AxisStatus& yaw) const {
  TraverseStatus s;
  s.pitch = pitch;
  s.yaw = yaw;
  s.flow = config_.kinematics.FlowFromStage(StageAngles{pitch.position_deg, yaw.position_deg});
  s.halted = halt_.has_value();
  return s;
}

Result<TraverseStatus> PitchYawTraverse::QueryStatus() {
  auto p = pitch_.QueryStatus();
  if (!p) return std::unexpected(p.error());
  auto y = yaw_.QueryStatus();
  if (!y) return std::unexpected(y.error());
  last_pitch_ = *p;
  last_yaw_ = *y;
  return Compose(*p, *y);
}

}  // namespace probecal::traverse
