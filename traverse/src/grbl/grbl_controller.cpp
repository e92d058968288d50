// GrblController: the MotionController operations and the state machine described in
// grbl_controller.hpp. The exchange itself (lines, push messages, resets) is in
// grbl_controller_io.cpp.
#include "probecal/traverse/grbl_controller.hpp"

#include <cmath>

namespace probecal::traverse {

using grbl::MachineState;

std::string_view ToString(GrblLinkState state) {
  switch (state) {
    case GrblLinkState::kDisconnected:
      return "disconnected";
    case GrblLinkState::kReady:
      return "ready";
    case GrblLinkState::kMoving:
      return "moving";
    case GrblLinkState::kHoming:
      return "homing";
    case GrblLinkState::kAlarm:
      return "alarm";
    case GrblLinkState::kResetRequired:
      return "reset required";
  }
  return "?";
}

GrblController::GrblController(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                               GrblControllerOptions options)
    : transport_(std::move(transport)), clock_(std::move(clock)), options_(options) {}

double GrblController::steps_per_mm(int axis_index) const {
  const auto it = settings_.find(100 + axis_index);
  return it == settings_.end() ? 0.0 : it->second;
}

Status GrblController::RequireConnected() const {
  if (state_ == GrblLinkState::kDisconnected) {
    return Fail(ErrorCode::kIo, "not connected to Grbl (Connect() first)");
  }
  return {};
}

Result<int> GrblController::Axis(int motor) {
  auto axis = grbl::AxisIndexOfMotor(motor);
  if (!axis) return Fail(ErrorCode::kInvalidArgument, axis.error().message);
  const double spm = steps_per_mm(*axis);
  if (options_.require_step_resolution && state_ != GrblLinkState::kDisconnected &&
      !grbl::ReportResolvesSteps(spm, settings_[13] != 0.0)) {
    return Fail(ErrorCode::kUnsupported,
                std::string("axis ") + grbl::kAxisLetters[static_cast<std::size_t>(*axis)] + ": " +
                    grbl::FormatNumber(spm, 3) +
                    " steps/mm are finer than Grbl's status reports resolve (one step must be "
                    "more than 0.001 mm, $13=0)");
  }
  return axis;
}

std::string GrblController::AlarmDescription() const {
  if (alarm_code_ == 0) return reset_seen_ ? "the controller reset" : "";
  std::string text = "ALARM:" + std::to_string(alarm_code_) + " " + grbl::AlarmText(alarm_code_);
  if (grbl::AlarmNeedsReset(alarm_code_)) text += " [MSG:Reset to continue]";
  if (reset_seen_) text += "; the controller reset (position lost)";
  return text;
}

std::string GrblController::FaultText() const {
  const std::string alarm = AlarmDescription();
  return alarm.empty() ? alarm : std::string(port()) + ": " + alarm;
}

Status GrblController::ReadSettings() {
  settings_.clear();
  if (auto ok = Command(grbl::EncodeSettingsQuery()); !ok) return ok;
  for (int n : {13, 22, 23, 100, 101, 102}) {
    if (!settings_.contains(n)) {
      return Fail(ErrorCode::kParse, "'$$' listed no $" + std::to_string(n));
    }
  }
  for (int axis = 0; axis < grbl::kAxisCount; ++axis) {
    if (!(steps_per_mm(axis) > 0.0)) {
      return Fail(ErrorCode::kInvalidArgument,
                  "$" + std::to_string(100 + axis) + " steps/mm must be > 0");
    }
    feed_mm_min_[static_cast<std::size_t>(axis)] =
        MotorSettings{}.speed_steps_s / steps_per_mm(axis) * 60.0;
  }
  return {};
}

Status GrblController::Connect() {
  state_ = GrblLinkState::kDisconnected;
  Unhome();
  alarm_code_ = 0;
  reset_seen_ = false;
  expect_welcome_ = false;
  homing_error_.reset();
  last_report_.reset();
  stall_position_.reset();
  direction_ = {};
  origin_ = {};
  origin_pending_ = false;
  input_.clear();
  transport_->DiscardInput();
  resync_ = false;
  const auto fail = [&](const Error& e) {
    state_ = GrblLinkState::kDisconnected;
    return std::unexpected(e);
  };
  // Wake: an Arduino resets when the port opens and greets after its bootloader; one that does
  // not reset answers each empty line with ok. Either way a soft reset then syncs the stream.
  if (auto ok = Write(grbl::kWake); !ok) return fail(ok.error());
  const auto deadline = Clk::now() + options_.wake_timeout;
  while (true) {
    auto line = ReadLine(deadline);
    if (!line) return fail(line.error());
    if (!*line) break;
    auto message = grbl::ParseLine(**line);
    if (message && std::holds_alternative<grbl::WelcomeMessage>(*message)) break;
  }
  state_ = GrblLinkState::kReady;  // for Note(): the resets below are the driver's own
  if (auto ok = SoftReset(false); !ok) return fail(ok.error());
  if (!version_.starts_with("1.1")) {
    return fail(
        Fail(ErrorCode::kUnsupported, "Grbl " + version_ + " answers; this driver speaks Grbl 1.1")
            .error());
  }
  if (auto ok = ReadSettings(); !ok) return fail(ok.error());
  auto report = PollStatus();
  if (!report) return fail(report.error());
  if (*report) {
    if (auto ok = ApplyReport(**report); !ok) return fail(ok.error());
  }
  if (state_ == GrblLinkState::kAlarm && alarm_code_ == 0 && options_.unlock_at_connect) {
    return Unlock();
  }
  return {};
}

Status GrblController::Configure(const MotorSettings& settings) {
  if (auto ok = settings.Validate(); !ok) return Fail(ok.error().code, ok.error().message);
  if (auto ok = RequireConnected(); !ok) return ok;
  auto axis = Axis(settings.motor);
  if (!axis) return std::unexpected(axis.error());
  const auto i = static_cast<std::size_t>(*axis);
  const double spm = steps_per_mm(*axis);
  feed_mm_min_[i] = settings.speed_steps_s / spm * 60.0;  // Grbl caps it at $110.. itself
  const int accel_setting = 120 + *axis;
  const double accel = settings.accel_steps_s2 / spm;
  const int mask = static_cast<int>(settings_[23]);
  const int bit = 1 << *axis;  // $23 bit set: this axis homes towards negative
  const int want_mask = settings.home == HomeDirection::kNegative ? (mask | bit) : (mask & ~bit);
  const bool accel_differs =
      std::abs(accel - settings_[accel_setting]) > 1e-3 * std::max(1.0, accel);
  if (!accel_differs && want_mask == mask) return {};
  if (!options_.write_settings) {
    return Fail(ErrorCode::kInvalidArgument,
                "motor " + std::to_string(settings.motor) + " asks for $" +
                    std::to_string(accel_setting) + "=" + grbl::FormatNumber(accel, 3) +
                    " and $23=" + std::to_string(want_mask) + "; the controller has " +
                    grbl::FormatNumber(settings_[accel_setting], 3) + " and " +
                    std::to_string(mask) + " (write_settings is off)");
  }
  if (auto ok = Drain(); !ok) return ok;
  if (state_ != GrblLinkState::kReady && state_ != GrblLinkState::kAlarm) {
    return Fail(ErrorCode::kInvalidArgument, "settings can be written only at rest (state " +
                                                 std::string(ToString(state_)) + ")");
  }
  if (accel_differs) {
    if (auto ok = Command(grbl::EncodeSettingWrite(accel_setting, accel, 3)); !ok) return ok;
    settings_[accel_setting] = std::stod(grbl::FormatNumber(accel, 3));
  }
  if (want_mask != mask) {
    if (auto ok = Command(grbl::EncodeSettingWrite(23, want_mask, 0)); !ok) return ok;
    settings_[23] = want_mask;
  }
  return {};
}

Status GrblController::Unlock() {
  if (auto ok = RequireConnected(); !ok) return ok;
  if (auto ok = Drain(); !ok) return ok;
  if (state_ == GrblLinkState::kResetRequired) {
    if (auto ok = SoftReset(false); !ok) return ok;
  }
  if (auto ok = Command(grbl::EncodeUnlock()); !ok) return ok;
  alarm_code_ = 0;
  reset_seen_ = false;
  state_ = GrblLinkState::kReady;
  return {};
}

Status GrblController::Home(int motor) {
  if (auto ok = RequireConnected(); !ok) return ok;
  if (auto axis = Axis(motor); !axis) return std::unexpected(axis.error());
  if (state_ == GrblLinkState::kHoming) return {};  // the running cycle homes every axis
  if (auto ok = Drain(); !ok) return ok;
  if (state_ == GrblLinkState::kMoving) {
    auto report = PollStatus();
    if (!report) return std::unexpected(report.error());
    if (*report) {
      if (auto ok = ApplyReport(**report); !ok) return ok;
    }
    if (state_ == GrblLinkState::kMoving) {
      return Fail(ErrorCode::kInvalidArgument, "cannot home while a move is in progress");
    }
  }
  if (settings_[22] == 0.0) {
    return Fail(ErrorCode::kUnsupported, "homing is disabled on the controller ($22=0)");
  }
  if (state_ == GrblLinkState::kResetRequired) {
    if (auto ok = SoftReset(false); !ok) return ok;
  }
  if (auto ok = Write(grbl::EncodeHome()); !ok) return ok;
  Unhome();
  // $H is GRBL's way out of an alarm: the alarm before it (e.g. ALARM:6 after an emergency stop
  // killed the previous homing cycle) is not this cycle's fault (issue 23).
  alarm_code_ = 0;
  reset_seen_ = false;
  homing_error_.reset();
  origin_pending_ = false;
  stall_position_.reset();
  direction_ = {};
  homing_started_ = clock_->Now();
  state_ = GrblLinkState::kHoming;
  return {};
}

Status GrblController::MoveAbsolute(int motor, std::int64_t steps) {
  auto axis = Axis(motor);
  if (!axis) return std::unexpected(axis.error());
  if (auto ok = RequireConnected(); !ok) return ok;
  if (!homed_[static_cast<std::size_t>(*axis)]) {
    return Fail(ErrorCode::kInvalidArgument,
                "motor " + std::to_string(motor) + " (" +
                    grbl::kAxisLetters[static_cast<std::size_t>(*axis)] +
                    ") is not homed: an absolute move needs a reference (Home() first)");
  }
  return Jog(*axis, grbl::JogMode::kMachineAbsolute, steps);
}

Status GrblController::MoveRelative(int motor, std::int64_t steps) {
  auto axis = Axis(motor);
  if (!axis) return std::unexpected(axis.error());
  if (auto ok = RequireConnected(); !ok) return ok;
  return Jog(*axis, grbl::JogMode::kIncremental, steps);
}

Status GrblController::Stop() {
  if (auto ok = RequireConnected(); !ok) return ok;
  if (auto ok = Drain(); !ok) return ok;
  if (state_ == GrblLinkState::kHoming) return SoftReset(false);  // no hold in a homing cycle
  if (state_ == GrblLinkState::kAlarm || state_ == GrblLinkState::kResetRequired) return {};
  if (state_ == GrblLinkState::kReady) {  // at rest already? then leave Grbl alone
    auto report = PollStatus();
    if (!report) return std::unexpected(report.error());
    if (!*report) return {};
    if (auto ok = ApplyReport(**report); !ok) return ok;
    if ((*report)->state == MachineState::kIdle) return {};
  }
  if (auto ok = Write(std::string(1, static_cast<char>(grbl::kFeedHold))); !ok) return ok;
  const Nanoseconds deadline = clock_->Now() + options_.stop_timeout;
  while (true) {
    auto report = PollStatus();
    if (!report) return std::unexpected(report.error());
    if (!*report) return {};  // an alarm stopped it
    if (auto ok = ApplyReport(**report); !ok) return ok;
    const grbl::StatusReport& r = **report;
    if (r.state == MachineState::kHold && r.substate == 0) {
      if (auto ok = SoftReset(true); !ok) return ok;  // flush the held block, keep the position
      return {};
    }
    if (r.state == MachineState::kIdle) {  // a jog: cancelled and flushed by the hold
      state_ = GrblLinkState::kReady;
      return {};
    }
    if (r.state == MachineState::kAlarm) return {};
    if (clock_->Now() >= deadline) {
      (void)SoftReset(false);
      return Fail(ErrorCode::kIo, "still " + std::string(grbl::ToString(r.state)) + " " +
                                      std::to_string(ToSeconds(options_.stop_timeout)) +
                                      " s after a feed hold; soft reset sent (position lost)");
    }
    clock_->SleepFor(options_.poll_interval);
  }
}

Status GrblController::Kill() {
  if (auto ok = RequireConnected(); !ok) return ok;
  if (auto ok = Drain(); !ok) return ok;
  if (auto ok = SoftReset(false); !ok) return ok;
  auto report = PollStatus();
  if (!report) return std::unexpected(report.error());
  if (*report) return ApplyReport(**report);
  return {};
}

Result<MotorStatus> GrblController::QueryStatus(int motor) {
  auto axis = Axis(motor);
  if (!axis) return std::unexpected(axis.error());
  if (auto ok = RequireConnected(); !ok) return std::unexpected(ok.error());
  const bool homing = state_ == GrblLinkState::kHoming;
  if (auto ok = Drain(homing ? options_.homing_poll_wait : Milliseconds{0}); !ok) {
    return std::unexpected(ok.error());
  }
  if (homing_error_) {
    const std::string why = *homing_error_;
    homing_error_.reset();
    return Fail(ErrorCode::kIo, why);
  }
  if (state_ == GrblLinkState::kHoming) {
    if (clock_->Now() - homing_started_ > options_.homing_timeout) {
      (void)SoftReset(false);
      return Fail(ErrorCode::kIo, "homing did not finish within " +
                                      std::to_string(ToSeconds(options_.homing_timeout)) +
                                      " s; soft reset sent");
    }
    return StatusOf(*axis);
  }
  if (state_ != GrblLinkState::kResetRequired) {
    auto report = PollStatus();
    if (!report) return std::unexpected(report.error());
    if (*report) {
      if (auto ok = ApplyReport(**report); !ok) return std::unexpected(ok.error());
      if (auto ok = CheckStall(**report); !ok) return std::unexpected(ok.error());
    }
  }
  return StatusOf(*axis);
}

}  // namespace probecal::traverse
