// Simulated Velmex VXM controller (see vxm_device.hpp for the model).
#include "probecal/traverse/vxm_device.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace probecal::traverse {
namespace {

using vxm::Instruction;

constexpr Nanoseconds kNever = Nanoseconds::max();
constexpr Nanoseconds kPublishInterval = std::chrono::milliseconds(10);
constexpr std::size_t kMaxToken = 32;

bool IsDelimiter(char c) { return c == ',' || c == ' ' || c == '\r' || c == '\n'; }
bool IsImmediate(char c) {
  return std::string_view("FEQJCRNKDVXYZT?").find(c) != std::string_view::npos;
}

}  // namespace

Status VxmDeviceOptions::Validate() const {
  if (motors < 1 || motors > vxm::kMaxMotors) {
    return MakeError(ErrorCode::kInvalidArgument, "VXM simulator: motors must be 1..4");
  }
  for (int m = 0; m < motors; ++m) {
    if (!(limit_negative_steps[m] < limit_positive_steps[m])) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "VXM simulator: motor " + std::to_string(m + 1) +
                           " negative limit must lie below the positive limit");
    }
  }
  if (!(accel_unit_steps_s2 > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "VXM simulator: acceleration unit must be > 0");
  }
  return {};
}

VxmDevice::VxmDevice(VxmDeviceOptions options) : options_(std::move(options)) {
  options_.motors = std::clamp(options_.motors, 1, vxm::kMaxMotors);
  random_state_ = options_.seed != 0 ? options_.seed : 1;
  for (std::size_t m = 0; m < motors_.size(); ++m) {
    Motor& motor = motors_[m];
    motor.speed = options_.power_on_speed_steps_s;
    motor.accel = options_.power_on_accel_setting;
    const double lo = options_.limit_negative_steps[m];
    const double hi = options_.limit_positive_steps[m];
    const double fraction = static_cast<double>(NextRandom() % 1000) / 1000.0;
    motor.position = options_.initial_steps ? (*options_.initial_steps)[m]
                                            : std::round(lo + (hi - lo) * (0.2 + 0.6 * fraction));
    motor.offset = motor.position;  // every register reads 0 at power-on
  }
}

void VxmDevice::Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) {
  std::lock_guard lock(mutex_);
  AdvanceTo(now);
  ApplyPendingFaults(now);
  for (std::uint8_t b : bytes) HandleByte(static_cast<char>(b), now);
  Publish(now);
}

void VxmDevice::Poll(Nanoseconds now, std::vector<std::uint8_t>& out) {
  std::lock_guard lock(mutex_);
  AdvanceTo(now);
  ApplyPendingFaults(now);
  Publish(now);
  out.insert(out.end(), outbox_.begin(), outbox_.end());
  outbox_.clear();
}

std::optional<Nanoseconds> VxmDevice::NextEventTime() const {
  std::lock_guard lock(mutex_);
  if (!outbox_.empty() || pending_estop_ || pending_stall_motor_ || pending_trip_motor_) {
    return last_now_;
  }
  if (!running_ || !segment_.active || segment_.t_end == kNever) return std::nullopt;
  return std::min(segment_.t_end, last_now_ + kPublishInterval);
}

bool VxmDevice::WantsDisconnect() const {
  std::lock_guard lock(mutex_);
  return disconnect_;
}

// ---- program execution ------------------------------------------------------------------------

void VxmDevice::AdvanceTo(Nanoseconds now) {
  last_now_ = std::max(last_now_, now);
  while (running_) {
    if (segment_.active) {
      if (segment_.t_end > now) break;
      cursor_ = segment_.t_end;
      FinishSegment();
      continue;
    }
    if (pc_ >= running_program_.size()) {
      EndProgram(caret_at_end_);
      break;
    }
    const Instruction in = running_program_[pc_++];
    Execute(in, cursor_);
  }
}

void VxmDevice::Execute(const Instruction& in, Nanoseconds at) {
  using Op = Instruction::Op;
  if (in.op != Op::kOverTravel && (in.motor < 1 || in.motor > options_.motors)) return;
  Motor& motor = motors_[static_cast<std::size_t>(std::max(in.motor, 1) - 1)];
  const auto steps = static_cast<double>(in.value);
  switch (in.op) {
    case Op::kSpeed:
      motor.speed = static_cast<int>(in.value);
      break;
    case Op::kAccel:
      motor.accel = static_cast<int>(in.value);
      break;
    case Op::kIndex:
      StartMove(in.motor, steps < 0 ? -1.0 : 1.0, std::abs(steps), false, at);
      break;
    case Op::kIndexAbsolute: {
      const double delta = steps + motor.offset - motor.position;
      StartMove(in.motor, delta < 0 ? -1.0 : 1.0, std::abs(delta), false, at);
      break;
    }
    case Op::kToPositiveLimit:
      StartMove(in.motor, 1.0, vxm::MotionProfile::kInfinite, true, at);
      break;
    case Op::kToNegativeLimit:
      StartMove(in.motor, -1.0, vxm::MotionProfile::kInfinite, true, at);
      break;
    case Op::kSetZero:
      motor.offset = motor.position;
      break;
    case Op::kLimitMode:
      motor.limit_mode = static_cast<int>(in.value);
      break;
    case Op::kOverTravel:
      over_travel_ = static_cast<int>(in.value);
      break;
  }
}

void VxmDevice::StartMove(int m, double direction, double distance, bool homing, Nanoseconds at,
                          double start_speed) {
  Motor& motor = motors_[static_cast<std::size_t>(m - 1)];
  const auto i = static_cast<std::size_t>(m - 1);
  vxm::MotionSegment seg;
  seg.active = true;
  seg.motor = m;
  seg.start = motor.position;
  seg.direction = direction;
  seg.homing = homing;
  seg.t0 = at;
  seg.profile = vxm::MotionProfile(start_speed, motor.speed,
                                   motor.accel * options_.accel_unit_steps_s2, distance);
  const bool tripped = direction > 0 ? motor.tripped_positive : motor.tripped_negative;
  const double to_limit =
      tripped ? 0.0
              : std::max(0.0, direction > 0 ? options_.limit_positive_steps[i] - motor.position
                                            : motor.position - options_.limit_negative_steps[i]);
  if (distance > 0.0 && to_limit <= distance) {  // the switch stops the motor first
    seg.hits_limit = true;
    seg.end_distance = to_limit;
  } else {
    seg.end_distance = distance;
  }
  const double seconds = seg.profile.TimeAt(seg.end_distance);
  seg.t_end = distance == 0.0 ? at : std::isfinite(seconds) ? at + FromSeconds(seconds) : kNever;
  if (motor.stalled) {
    seg.stalled = true;
    seg.frozen_at = motor.position;
    seg.t_end = kNever;
  }
  segment_ = seg;
}

void VxmDevice::FinishSegment() {
  Motor& motor = motors_[static_cast<std::size_t>(segment_.motor - 1)];
  motor.position = segment_.start + segment_.direction * segment_.end_distance;
  segment_.active = false;
  if (!segment_.hits_limit) return;
  if (over_travel_ & 1) Reply(std::string_view(&vxm::kOverTravelReport, 1));
  if (!segment_.homing && (over_travel_ & 2)) {  // O2/O3: the limit ends the program
    running_program_.clear();
    pc_ = 0;
  }
}

void VxmDevice::EndProgram(bool send_caret) {
  running_ = false;
  running_program_.clear();
  pc_ = 0;
  caret_at_end_ = true;
  if (send_caret) Reply(std::string_view(&vxm::kProgramEnd, 1));
}

void VxmDevice::StopAll(Nanoseconds now) {
  if (segment_.active) {
    motors_[static_cast<std::size_t>(segment_.motor - 1)].position =
        std::round(segment_.PositionAt(now));
    segment_.active = false;
  }
  if (running_) EndProgram(false);
}

void VxmDevice::Decelerate(Nanoseconds now) {
  if (!running_) return;
  running_program_.clear();
  pc_ = 0;
  caret_at_end_ = false;
  if (!segment_.active) {
    EndProgram(false);
    return;
  }
  if (segment_.stalled) return;  // a stalled motor never comes to rest: stays busy
  const int m = segment_.motor;
  Motor& motor = motors_[static_cast<std::size_t>(m - 1)];
  const double position = segment_.PositionAt(now);
  const double speed = segment_.profile.SpeedAt(ToSeconds(now - segment_.t0));
  const double a = motor.accel * options_.accel_unit_steps_s2;
  const double end = std::round(position + segment_.direction * speed * speed / (2.0 * a));
  motor.position = position;
  StartMove(m, segment_.direction, std::abs(end - position), false, now, speed);
}

// ---- commands ---------------------------------------------------------------------------------

void VxmDevice::HandleByte(char c, Nanoseconds now) {
  if (echo_ && online_ && c != '\r' && c != '\n') Reply(std::string_view(&c, 1));
  if (IsDelimiter(c)) {
    if (!token_.empty()) HandleToken(std::exchange(token_, {}), now);
    return;
  }
  if (token_.empty() && IsImmediate(c)) {
    HandleImmediate(c, now);
    return;
  }
  if (token_.size() < kMaxToken) token_ += c;
}

void VxmDevice::HandleImmediate(char c, Nanoseconds now) {
  switch (c) {
    case vxm::kOnline:
    case vxm::kOnlineEcho:
      online_ = true;
      echo_ = c == vxm::kOnlineEcho;
      return;
    case vxm::kQuitOnline:
    case vxm::kJogMode:
      online_ = echo_ = false;
      return;
    case vxm::kClear:
      if (online_) program_.clear();
      return;
    case vxm::kRun:
      if (online_ && !running_) {
        running_program_ = program_;
        pc_ = 0;
        running_ = true;
        caret_at_end_ = true;
        cursor_ = now;
        AdvanceTo(now);
      }
      return;
    case vxm::kNull:
      if (!online_) return;
      for (int m = 1; m <= options_.motors; ++m) {
        motors_[static_cast<std::size_t>(m - 1)].offset = Physical(m, now);
      }
      return;
    case vxm::kKill:
      StopAll(now);
      return;
    case vxm::kDecelerate:
      Decelerate(now);
      return;
    case vxm::kVerify: {
      const auto state = !online_   ? vxm::ControllerState::kJog
                         : running_ ? vxm::ControllerState::kBusy
                                    : vxm::ControllerState::kReady;
      const char reply = static_cast<char>(state);
      ReplyQuery(std::string_view(&reply, 1));
      return;
    }
    case vxm::kLimitQuery: {
      vxm::LimitInputs limits;
      for (int m = 1; m <= options_.motors; ++m) {
        const double p = Physical(m, now);
        limits.negative[m - 1] = LimitActive(m, false, p);
        limits.positive[m - 1] = LimitActive(m, true, p);
      }
      const char reply = static_cast<char>(vxm::EncodeLimits(limits));
      ReplyQuery(std::string_view(&reply, 1));
      return;
    }
    default: {  // X, Y, Z, T
      const int m = vxm::MotorOfPositionQuery(c);
      const double reg = m <= options_.motors
                             ? Physical(m, now) - motors_[static_cast<std::size_t>(m - 1)].offset
                             : 0.0;
      ReplyQuery(vxm::EncodePosition(std::llround(reg)));
      return;
    }
  }
}

void VxmDevice::HandleToken(const std::string& token, Nanoseconds now) {
  for (std::string_view reset : vxm::kResetSpellings) {
    if (token == reset) {  // power-on state: jog mode, no program, registers zero
      StopAll(now);
      online_ = echo_ = false;
      program_.clear();
      for (Motor& motor : motors_) motor.offset = motor.position;
      return;
    }
  }
  if (token == "O") {
    ReplyQuery(std::to_string(over_travel_) + vxm::kLineEnd);
    return;
  }
  auto in = vxm::ParseInstruction(token);
  if (!in) return;  // unknown or malformed: ignored
  if (in->op == Instruction::Op::kOverTravel || in->op == Instruction::Op::kLimitMode) {
    Execute(*in, now);  // immediate settings (reserved memory) [src]
    return;
  }
  if (online_ && !running_) program_.push_back(*in);
}

void VxmDevice::Reply(std::string_view bytes) {
  if (!no_reply_) outbox_.insert(outbox_.end(), bytes.begin(), bytes.end());
}

void VxmDevice::Publish(Nanoseconds now) {
  if (!options_.positions) return;
  for (int m = 1; m <= options_.motors; ++m) options_.positions->Set(m, Physical(m, now));
}

double VxmDevice::Physical(int motor, Nanoseconds t) const {
  if (segment_.active && segment_.motor == motor) return segment_.PositionAt(t);
  return motors_[static_cast<std::size_t>(motor - 1)].position;
}

bool VxmDevice::LimitActive(int motor, bool positive, double position) const {
  const auto i = static_cast<std::size_t>(motor - 1);
  const Motor& m = motors_[i];
  return positive ? m.tripped_positive || position >= options_.limit_positive_steps[i]
                  : m.tripped_negative || position <= options_.limit_negative_steps[i];
}

}  // namespace probecal::traverse
