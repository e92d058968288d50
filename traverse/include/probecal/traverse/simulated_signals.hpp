// What simulated devices share: a simulated motion controller publishes its motor positions, a
// simulated scanner samples signals (hole pressures of a probe in a tunnel, or test patterns)
// that may depend on them. Both are thread-safe: each DeviceServer runs on its own thread.
#pragma once

#include <array>
#include <mutex>
#include <span>

#include "probecal/core/clock.hpp"

namespace probecal::traverse {

// Channel values a simulated scanner measures, in the scanner's own units.
class SimulatedSignals {
 public:
  virtual ~SimulatedSignals() = default;
  [[nodiscard]] virtual int channels() const = 0;
  // Values of all channels at time t; out.size() == channels(). Thread-safe.
  virtual void Sample(Nanoseconds t, std::span<double> out) = 0;
};

// Motor positions in steps (motors 1..4), written by a simulated controller as it moves.
class MotorPositions {
 public:
  void Set(int motor, double steps) {
    std::lock_guard lock(mutex_);
    steps_.at(static_cast<std::size_t>(motor)) = steps;
  }
  [[nodiscard]] double Get(int motor) const {
    std::lock_guard lock(mutex_);
    return steps_.at(static_cast<std::size_t>(motor));
  }

 private:
  mutable std::mutex mutex_;
  std::array<double, 5> steps_{};  // index 0 unused
};

}  // namespace probecal::traverse
