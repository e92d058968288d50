// Simulated VXM: fault injection, inspection and the garbage generator (see vxm_device.hpp).
#include <cmath>

#include "probecal/traverse/vxm_device.hpp"

namespace probecal::traverse {
namespace {

constexpr Nanoseconds kNever = Nanoseconds::max();
constexpr std::size_t kGarbageBytes = 6;

}  // namespace

void VxmDevice::SetNoReply(bool on) {
  std::lock_guard lock(mutex_);
  no_reply_ = on;
}
void VxmDevice::InjectGarbage() {
  std::lock_guard lock(mutex_);
  garbage_next_ = true;
}
void VxmDevice::InjectDisconnect() {
  std::lock_guard lock(mutex_);
  disconnect_ = true;
}
void VxmDevice::TripLimit(int motor, bool positive) {
  std::lock_guard lock(mutex_);
  if (motor < 1 || motor > options_.motors) return;
  pending_trip_motor_ = motor;
  pending_trip_positive_ = positive;
}
void VxmDevice::Stall(int motor) {
  std::lock_guard lock(mutex_);
  if (motor >= 1 && motor <= options_.motors) pending_stall_motor_ = motor;
}
void VxmDevice::EmergencyStop() {
  std::lock_guard lock(mutex_);
  pending_estop_ = true;
}
void VxmDevice::ClearFaults() {
  std::lock_guard lock(mutex_);
  no_reply_ = garbage_next_ = disconnect_ = pending_estop_ = false;
  pending_trip_motor_ = pending_stall_motor_ = 0;
  for (Motor& motor : motors_)
    motor.tripped_negative = motor.tripped_positive = motor.stalled = false;
}

double VxmDevice::PhysicalSteps(int motor) const {
  std::lock_guard lock(mutex_);
  return motor >= 1 && motor <= options_.motors ? Physical(motor, last_now_) : 0.0;
}
bool VxmDevice::online() const {
  std::lock_guard lock(mutex_);
  return online_;
}
bool VxmDevice::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

void VxmDevice::ApplyPendingFaults(Nanoseconds now) {
  if (pending_stall_motor_ != 0) {
    const int m = std::exchange(pending_stall_motor_, 0);
    motors_[static_cast<std::size_t>(m - 1)].stalled = true;
    if (segment_.active && segment_.motor == m && !segment_.stalled) {
      segment_.frozen_at = std::round(segment_.PositionAt(now));
      segment_.stalled = true;
      segment_.t_end = kNever;
    }
  }
  if (pending_trip_motor_ != 0) {
    const int m = std::exchange(pending_trip_motor_, 0);
    Motor& motor = motors_[static_cast<std::size_t>(m - 1)];
    (pending_trip_positive_ ? motor.tripped_positive : motor.tripped_negative) = true;
    if (segment_.active && segment_.motor == m) {  // the switch stops the motor here and now
      const double here = std::round(segment_.PositionAt(now));
      segment_.stalled = false;
      segment_.end_distance = std::abs(here - segment_.start);
      segment_.t_end = now;
      segment_.hits_limit = true;
      AdvanceTo(now);
    }
  }
  if (pending_estop_) {
    pending_estop_ = false;
    StopAll(now);
    online_ = false;
    echo_ = false;
  }
}

void VxmDevice::ReplyQuery(std::string_view reply) {
  if (!garbage_next_) {
    Reply(reply);
    return;
  }
  garbage_next_ = false;
  std::string garbage;
  for (std::size_t i = 0; i < kGarbageBytes; ++i) {
    const std::uint32_t r = NextRandom();
    // The first byte is never a valid reply start, so every query sees a garbled answer.
    garbage += static_cast<char>(i == 0 ? 0x80U | (r & 0x7FU) : r & 0xFFU);
  }
  Reply(garbage);
}

std::uint32_t VxmDevice::NextRandom() {  // xorshift32: deterministic, seedable
  std::uint32_t x = random_state_;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  random_state_ = x;
  return x;
}

}  // namespace probecal::traverse
