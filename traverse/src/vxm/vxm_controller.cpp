// Velmex VXM driver (see vxm_controller.hpp for the state machine).
#include "probecal/traverse/vxm_controller.hpp"

#include <algorithm>
#include <array>

namespace probecal::traverse {
namespace {

using vxm::ControllerState;
using vxm::Instruction;

std::string MotorName(int m) { return "motor " + std::to_string(m); }
int Sign(std::int64_t x) { return x < 0 ? -1 : x > 0 ? 1 : 0; }

}  // namespace

Status VxmControllerOptions::Validate() const {
  auto bad = [](std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, "VXM driver option: " + what);
  };
  if (motors < 1 || motors > vxm::kMaxMotors) return bad("motors must be 1..4");
  if (reply_timeout <= Milliseconds::zero() || write_timeout <= Milliseconds::zero()) {
    return bad("timeouts must be > 0");
  }
  if (poll_interval <= Nanoseconds::zero()) return bad("poll interval must be > 0");
  if (online_attempts < 1) return bad("online attempts must be >= 1");
  if (over_travel_setting < 0 || over_travel_setting > 3) return bad("O setting must be 0..3");
  return {};
}

VxmController::VxmController(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                             VxmControllerOptions options)
    : transport_(std::move(transport)),
      clock_(std::move(clock)),
      options_(options),
      port_(transport_ ? transport_->port() : std::string("vxm")) {}

// ---- MotionController -------------------------------------------------------------------------

Status VxmController::Connect() {
  if (!transport_) return Fail(ErrorCode::kIo, "no transport");
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error().At(port_));
  phase_ = Phase::kOffline;
  UnhomeAll();
  transport_->DiscardInput();
  rx_.clear();
  events_ = {};
  if (auto sent = Send(vxm::EncodeCommand(vxm::kOnline)); !sent) return sent;
  int jog_answers = 0;
  const Nanoseconds start = clock_->Now();
  for (;;) {
    auto state = QueryState();
    if (!state) return std::unexpected(state.error());
    if (*state == ControllerState::kReady) break;
    if (*state == ControllerState::kJog) {
      if (++jog_answers >= options_.online_attempts) {
        return Fail(ErrorCode::kIo, "controller stays in jog mode: 'V' answered 'J' after " +
                                        std::to_string(jog_answers) + " attempts with 'F'");
      }
      if (auto sent = Send(vxm::EncodeCommand(vxm::kOnline)); !sent) return sent;
      continue;
    }
    if (clock_->Now() - start >= options_.ready_timeout) {
      return Fail(ErrorCode::kIo, "controller stays busy: 'V' answered 'B' for " +
                                      std::to_string(ToSeconds(options_.ready_timeout)) + " s");
    }
    clock_->SleepFor(options_.poll_interval);
  }
  auto setting =
      vxm::EncodeInstruction({Instruction::Op::kOverTravel, 0, options_.over_travel_setting});
  if (!setting) return std::unexpected(setting.error().At(port_));
  if (auto sent = Send(*setting + vxm::kLineEnd); !sent) return sent;
  phase_ = Phase::kIdle;
  active_motor_ = 0;
  return {};
}

Status VxmController::CheckMotor(int motor) const {
  if (motor < 1 || motor > options_.motors) {
    return Fail(ErrorCode::kInvalidArgument,
                MotorName(motor) + " outside 1.." + std::to_string(options_.motors));
  }
  return {};
}

Status VxmController::Configure(const MotorSettings& settings) {
  if (auto valid = settings.Validate(); !valid) return std::unexpected(valid.error().At(port_));
  if (auto ok = CheckMotor(settings.motor); !ok) return ok;
  auto speed = vxm::SpeedSetting(settings.speed_steps_s);
  if (!speed) return std::unexpected(speed.error().At(port_));
  auto accel = vxm::AccelSetting(settings.accel_steps_s2);
  if (!accel) return std::unexpected(accel.error().At(port_));
  Axis& axis = axes_[static_cast<std::size_t>(settings.motor - 1)];
  axis.speed = *speed;
  axis.accel = *accel;
  axis.home = settings.home;
  return {};
}

Status VxmController::EnsureIdle() {
  if (phase_ == Phase::kOffline) return Fail(ErrorCode::kIo, "not connected (call Connect)");
  if (phase_ == Phase::kIdle) return {};
  auto state = QueryState();
  if (!state) return std::unexpected(state.error());
  if (*state == ControllerState::kJog) {
    phase_ = Phase::kOffline;
    UnhomeAll();
    return Fail(ErrorCode::kIo, "controller left on-line mode ('V' answered 'J'); reconnect");
  }
  if (*state != ControllerState::kReady) {
    return Fail(ErrorCode::kInvalidArgument, "controller busy: a program is still running");
  }
  if (phase_ == Phase::kLost || active_motor_ == 0) {
    phase_ = Phase::kIdle;
    return {};
  }
  const int motor = active_motor_;
  auto position = QueryPosition(motor);
  if (!position) return std::unexpected(position.error());
  auto byte = QueryLimits();
  if (!byte) return std::unexpected(byte.error());
  return Finish(motor, vxm::DecodeLimits(*byte), *position);
}

Status VxmController::StartProgram(int motor, std::span<const Instruction> motion, Phase phase,
                                   int direction) {
  Axis& axis = axes_[static_cast<std::size_t>(motor - 1)];
  std::vector<Instruction> program{{Instruction::Op::kSpeed, motor, axis.speed},
                                   {Instruction::Op::kAccel, motor, axis.accel}};
  program.insert(program.end(), motion.begin(), motion.end());
  auto line = vxm::EncodeProgram(program);  // refuse bad values before any I/O
  if (!line) return std::unexpected(line.error().At(port_));
  if (auto ok = EnsureIdle(); !ok) return ok;
  if (auto drained = Drain(); !drained) return drained;
  events_ = {};
  if (phase == Phase::kHoming) axis.homed = false;
  if (auto sent = Send(*line); !sent) return sent;
  phase_ = phase;
  active_motor_ = motor;
  direction_ = direction;
  limit_reported_ = false;
  return Confirm("the program");
}

Status VxmController::Confirm(std::string_view what) {
  auto state = QueryState();
  if (!state) return std::unexpected(state.error());
  if (*state == ControllerState::kJog) {
    phase_ = Phase::kOffline;
    UnhomeAll();
    return Fail(ErrorCode::kIo, "controller answered 'J' to 'V' after " + std::string(what) +
                                    ": it left on-line mode (reset or emergency stop); all "
                                    "motors unhomed");
  }
  return {};
}

Status VxmController::Home(int motor) {
  if (auto ok = CheckMotor(motor); !ok) return ok;
  const Axis& axis = axes_[static_cast<std::size_t>(motor - 1)];
  const bool negative = axis.home == HomeDirection::kNegative;
  const std::array<Instruction, 2> motion{
      Instruction{negative ? Instruction::Op::kToNegativeLimit : Instruction::Op::kToPositiveLimit,
                  motor, 0},
      Instruction{Instruction::Op::kSetZero, motor, 0}};
  return StartProgram(motor, motion, Phase::kHoming, negative ? -1 : 1);
}

Status VxmController::MoveAbsolute(int motor, std::int64_t steps) {
  if (auto ok = CheckMotor(motor); !ok) return ok;
  const Axis& axis = axes_[static_cast<std::size_t>(motor - 1)];
  if (!axis.homed) {
    return Fail(ErrorCode::kInvalidArgument,
                MotorName(motor) + " is not homed: absolute moves need a reference run (Home)");
  }
  const int direction = axis.last_position ? Sign(steps - *axis.last_position) : 0;
  const Instruction move{Instruction::Op::kIndexAbsolute, motor, steps};
  return StartProgram(motor, std::span(&move, 1), Phase::kMoving, direction);
}

Status VxmController::MoveRelative(int motor, std::int64_t steps) {
  if (auto ok = CheckMotor(motor); !ok) return ok;
  if (steps == 0) return {};
  const Instruction move{Instruction::Op::kIndex, motor, steps};
  return StartProgram(motor, std::span(&move, 1), Phase::kMoving, Sign(steps));
}

// Stop and Kill are sent whatever the phase (a safety action must not wait for a handshake);
// off-line there is nothing to confirm.
Status VxmController::Stop() {
  if (auto sent = Send(vxm::EncodeCommand(vxm::kDecelerate)); !sent) return sent;
  if (phase_ == Phase::kOffline) return {};
  if (phase_ == Phase::kHoming || phase_ == Phase::kMoving) phase_ = Phase::kStopping;
  return Confirm("'D'");
}

Status VxmController::Kill() {
  UnhomeAll();
  if (auto sent = Send(vxm::EncodeCommand(vxm::kKill)); !sent) return sent;
  if (phase_ == Phase::kOffline) return {};
  phase_ = Phase::kIdle;
  active_motor_ = 0;
  return Confirm("'K'");
}

Status VxmController::Finish(int motor, const vxm::LimitInputs& limits, std::int64_t position) {
  const Phase was = phase_;
  phase_ = Phase::kIdle;
  active_motor_ = 0;
  Axis& axis = axes_[static_cast<std::size_t>(motor - 1)];
  axis.last_position = position;
  const bool negative = limits.negative[motor - 1];
  const bool positive = limits.positive[motor - 1];
  if (was == Phase::kHoming) {
    const bool at_switch = axis.home == HomeDirection::kNegative ? negative : positive;
    axis.homed = at_switch && position == 0;
    if (!axis.homed) {
      return Fail(ErrorCode::kIo, "homing of " + MotorName(motor) +
                                      " ended without its reference switch active (position " +
                                      std::to_string(position) + "); motor unhomed");
    }
    return {};
  }
  if (was == Phase::kMoving && !limit_reported_) {
    const bool hit =
        events_.over_travel > 0 || (direction_ < 0 && negative) || (direction_ > 0 && positive);
    if (hit) {
      axis.homed = false;
      const char* side = negative ? "negative " : positive ? "positive " : "";
      return Fail(ErrorCode::kIo, MotorName(motor) + " was stopped by its " + side +
                                      "limit switch during a move at position " +
                                      std::to_string(position) + "; motor unhomed");
    }
  }
  return {};
}

Result<MotorStatus> VxmController::QueryStatus(int motor) {
  if (auto ok = CheckMotor(motor); !ok) return std::unexpected(ok.error());
  if (phase_ == Phase::kOffline) return Fail(ErrorCode::kIo, "not connected (call Connect)");
  auto state = QueryState();
  if (!state) return std::unexpected(state.error());
  if (*state == ControllerState::kJog) {
    phase_ = Phase::kOffline;
    UnhomeAll();
    return Fail(ErrorCode::kIo,
                "controller answered 'J' to 'V': it left on-line mode (reset or emergency "
                "stop); all motors unhomed");
  }
  auto position = QueryPosition(motor);
  if (!position) return std::unexpected(position.error());
  auto byte = QueryLimits();
  if (!byte) return std::unexpected(byte.error());
  const vxm::LimitInputs limits = vxm::DecodeLimits(*byte);
  axes_[static_cast<std::size_t>(motor - 1)].last_position = *position;
  const bool busy = *state == ControllerState::kBusy || *state == ControllerState::kJogging;
  const bool in_program =
      phase_ == Phase::kHoming || phase_ == Phase::kMoving || phase_ == Phase::kStopping;
  if (busy && phase_ == Phase::kMoving && events_.over_travel > 0 && !limit_reported_) {
    limit_reported_ = true;  // O1: the program goes on, but the move was cut short
    axes_[static_cast<std::size_t>(active_motor_ - 1)].homed = false;
    return Fail(ErrorCode::kIo, MotorName(active_motor_) +
                                    " hit a limit switch during a move ('O' received); motor "
                                    "unhomed");
  }
  if (!busy && in_program) {
    const int active = active_motor_;
    std::int64_t active_position = *position;
    if (active != motor) {
      auto other = QueryPosition(active);
      if (!other) return std::unexpected(other.error());
      active_position = *other;
    }
    if (auto done = Finish(active, limits, active_position); !done) {
      return std::unexpected(done.error());
    }
  } else if (!busy && phase_ == Phase::kLost) {
    phase_ = Phase::kIdle;
  }
  MotorStatus status;
  status.position_steps = *position;
  status.moving = busy && (active_motor_ == 0 || active_motor_ == motor);
  status.homed = axes_[static_cast<std::size_t>(motor - 1)].homed;
  status.limit_negative = limits.negative[motor - 1];
  status.limit_positive = limits.positive[motor - 1];
  return status;
}

}  // namespace probecal::traverse
