// The operator's emergency stop: a latch that any thread (the GUI's button, a signal handler) may
// set. The device thread's motion loops poll it with their stop token: a latched emergency stop
// kills the motors (immediate stop, no deceleration ramp; the step count is no longer trusted,
// so both axes become unhomed) instead of the decelerating stop of an abort. While latched, every
// move and reference run is refused; Release() re-arms the rig, and the traverse must be homed.
// Every press counts (presses()): an axis homed before the latest press is unhomed whether or not
// a move was running to see it (issue 23: an e-stop pressed at standstill left both axes homed).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>

#include "probecal/core/clock.hpp"

namespace probecal::traverse {

class EmergencyStop {
 public:
  // `at`: the rig-clock time of the press (kept for the log and the latency tests).
  void Trigger(Nanoseconds at = Nanoseconds{0}) {
    killed_at_ns_.store(kNever, std::memory_order_relaxed);
    triggered_at_ns_.store(at.count(), std::memory_order_relaxed);
    presses_.fetch_add(1, std::memory_order_acq_rel);
    latched_.store(true, std::memory_order_release);
  }
  // How many times it has been pressed (an axis remembers the count it was homed at).
  [[nodiscard]] std::uint64_t presses() const { return presses_.load(std::memory_order_acquire); }
  [[nodiscard]] Nanoseconds triggered_at() const {
    return Nanoseconds{triggered_at_ns_.load(std::memory_order_acquire)};
  }
  void Release() { latched_.store(false, std::memory_order_release); }
  [[nodiscard]] bool latched() const { return latched_.load(std::memory_order_acquire); }
  // The motion loop that killed the motors notes the rig-clock time it did so (the first kill
  // after Trigger counts), for the operator's log and the e-stop latency tests.
  void NoteKill(Nanoseconds at) {
    std::int64_t never = kNever;
    killed_at_ns_.compare_exchange_strong(never, at.count(), std::memory_order_acq_rel);
  }
  [[nodiscard]] std::optional<Nanoseconds> killed_at() const {
    const std::int64_t t = killed_at_ns_.load(std::memory_order_acquire);
    if (t == kNever) return std::nullopt;
    return Nanoseconds{t};
  }

 private:
  static constexpr std::int64_t kNever = INT64_MIN;
  std::atomic<bool> latched_{false};
  std::atomic<std::uint64_t> presses_{0};
  std::atomic<std::int64_t> killed_at_ns_{kNever};
  std::atomic<std::int64_t> triggered_at_ns_{0};
};

}  // namespace probecal::traverse
