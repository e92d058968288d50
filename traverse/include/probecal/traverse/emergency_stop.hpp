// The operator's emergency stop: a latch that any thread (the GUI's button, a signal handler) may
// set. The device thread's motion loops poll it with their stop token: a latched emergency stop
// kills the motors (immediate stop, no deceleration ramp; the step count is no longer trusted,
// so both axes become unhomed) instead of the decelerating stop of an abort. While latched, every
// move and reference run is refused; Release() re-arms the rig, and the traverse must be homed.
#pragma once

#include <atomic>

namespace probecal::traverse {

class EmergencyStop {
 public:
  void Trigger() { latched_.store(true, std::memory_order_release); }
  void Release() { latched_.store(false, std::memory_order_release); }
  [[nodiscard]] bool latched() const { return latched_.load(std::memory_order_acquire); }

 private:
  std::atomic<bool> latched_{false};
};

}  // namespace probecal::traverse
