// GrblController: starting jogs, and turning status reports into MotorStatus (position in steps,
// limit pins, alarms, stall detection).
#include <cmath>

#include "probecal/traverse/grbl_controller.hpp"

namespace probecal::traverse {

using grbl::MachineState;

Status GrblController::Jog(int axis, grbl::JogMode mode, std::int64_t steps) {
  const auto i = static_cast<std::size_t>(axis);
  if (auto ok = Drain(); !ok) return ok;
  if (state_ == GrblLinkState::kMoving || origin_pending_) {  // ended? origin after homing?
    auto report = PollStatus();
    if (!report) return std::unexpected(report.error());
    if (*report) {
      if (auto ok = ApplyReport(**report); !ok) return ok;
    }
  }
  switch (state_) {
    case GrblLinkState::kReady:
      break;
    case GrblLinkState::kMoving:
      return Fail(ErrorCode::kInvalidArgument,
                  "a move is in progress: wait until it ends or Stop() it");
    case GrblLinkState::kHoming:
      return Fail(ErrorCode::kInvalidArgument, "homing is in progress");
    case GrblLinkState::kAlarm:
    case GrblLinkState::kResetRequired: {
      const std::string fault = AlarmDescription();
      return Fail(ErrorCode::kInvalidArgument,
                  "the controller is in alarm" +
                      (fault.empty() ? std::string(" (power-up lock)") : " (" + fault + ")") +
                      ": Home() first");
    }
    case GrblLinkState::kDisconnected:
      return RequireConnected();
  }
  const double spm = steps_per_mm(axis);
  const std::int64_t machine_steps =
      mode == grbl::JogMode::kIncremental ? steps : steps + origin_[i];
  auto text = grbl::StepsToMillimetres(machine_steps, spm);
  if (!text) return Fail(text.error().code, text.error().message);
  auto line = grbl::EncodeJog(mode, {{grbl::kAxisLetters[i], *text}}, feed_mm_min_[i]);
  if (!line) return Fail(line.error().code, line.error().message);
  if (auto ok = Command(*line); !ok) return ok;
  const std::int64_t delta = mode == grbl::JogMode::kIncremental ? steps : steps - position_[i];
  direction_[i] = delta > 0 ? 1 : delta < 0 ? -1 : direction_[i];
  last_axis_ = axis;
  stall_position_.reset();
  state_ = GrblLinkState::kMoving;
  return {};
}

Status GrblController::ApplyReport(const grbl::StatusReport& report) {
  if (report.work_offset) work_offset_ = report.work_offset;
  auto mpos = grbl::MachinePosition(report, work_offset_);
  if (!mpos) return Fail(mpos.error().code, mpos.error().message);
  const double unit_mm = settings_[13] != 0.0 ? grbl::kMmPerInch : 1.0;
  std::array<std::int64_t, grbl::kAxisCount> raw{};
  for (std::size_t i = 0; i < grbl::kAxisCount && i < mpos->size(); ++i) {
    raw[i] = grbl::MillimetresToSteps((*mpos)[i] * unit_mm, steps_per_mm(static_cast<int>(i)));
  }
  if (origin_pending_ && report.state == MachineState::kIdle) {
    origin_ = raw;
    origin_pending_ = false;
  }
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) position_[i] = raw[i] - origin_[i];
  last_report_ = report;
  if (report.state == MachineState::kAlarm) {
    state_ = GrblLinkState::kAlarm;
  } else if (state_ == GrblLinkState::kAlarm) {  // unlocked by someone: Grbl is the truth
    alarm_code_ = 0;
    state_ = report.Moving() ? GrblLinkState::kMoving : GrblLinkState::kReady;
  } else if (state_ == GrblLinkState::kMoving && report.state == MachineState::kIdle) {
    state_ = GrblLinkState::kReady;
  } else if (state_ == GrblLinkState::kReady && report.Moving()) {
    state_ = GrblLinkState::kMoving;
  }
  return {};
}

Status GrblController::CheckStall(const grbl::StatusReport& report) {
  if (report.state != MachineState::kRun && report.state != MachineState::kJog) {
    stall_position_.reset();
    return {};
  }
  const Nanoseconds now = clock_->Now();
  if (!stall_position_ || *stall_position_ != position_) {
    stall_position_ = position_;
    stall_since_ = now;
    return {};
  }
  if (now - stall_since_ < options_.stall_timeout) return {};
  const std::string message =
      "motion stalled: Grbl reports " + std::string(grbl::ToString(report.state)) +
      " but the position has not changed for " +
      grbl::FormatNumber(ToSeconds(now - stall_since_), 1) + " s; soft reset sent (position lost)";
  stall_position_.reset();
  Unhome();
  if (auto ok = SoftReset(false); !ok) {
    return Fail(ErrorCode::kIo, message + "; the reset failed too: " + ok.error().message);
  }
  return Fail(ErrorCode::kIo, message);
}

MotorStatus GrblController::StatusOf(int axis) const {
  const auto i = static_cast<std::size_t>(axis);
  MotorStatus s;
  s.position_steps = position_[i];
  s.homed = homed_[i];
  const bool alarm = state_ == GrblLinkState::kAlarm || state_ == GrblLinkState::kResetRequired;
  s.moving = state_ == GrblLinkState::kHoming ||
             (!alarm && last_report_.has_value() && last_report_->Moving());
  bool pin = false;
  if (state_ == GrblLinkState::kResetRequired) {
    pin = alarm_code_ == 1 && last_axis_ == axis;  // no report now: the moving axis hit it
  } else if (state_ != GrblLinkState::kHoming && last_report_) {
    pin = last_report_->Pin(grbl::kAxisLetters[i]);
  }
  if (pin) {
    // One limit input per axis (both switches in parallel): the side the axis last moved
    // towards, else the homing side ($23 bit set = negative).
    int side = direction_[i];
    if (side == 0) {
      const auto mask = settings_.find(23);
      const int bits = mask == settings_.end() ? 0 : static_cast<int>(mask->second);
      side = ((bits >> i) & 1) != 0 ? -1 : 1;
    }
    (side > 0 ? s.limit_positive : s.limit_negative) = true;
  }
  if (alarm_code_ != 0) {
    s.fault_code = alarm_code_;
    s.fault_text = FaultText();
  }
  return s;
}

}  // namespace probecal::traverse
