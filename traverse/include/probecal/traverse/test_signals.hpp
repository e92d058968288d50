// A deterministic SimulatedSignals for tests and demos of the scanners: channel c reads
// offset_c + amplitude_c sin(2 pi f_c t + phase_c), t in seconds of the clock. By default
// offset_c = 1000 (c + 1), amplitude 100, f = 1 Hz and phase_c = 0.3 c, so every channel differs
// from every other by far more than a float rounding and every frame from its neighbours.
// Thread-safe (simulators sample from their server threads while tests change channels).
#pragma once

#include <cmath>
#include <mutex>
#include <numbers>
#include <span>
#include <vector>

#include "probecal/traverse/simulated_signals.hpp"

namespace probecal::traverse {

class TestSignals final : public SimulatedSignals {
 public:
  struct Channel {
    double offset = 0.0;
    double amplitude = 0.0;
    double frequency_hz = 0.0;
    double phase_rad = 0.0;
  };

  explicit TestSignals(int channels, double amplitude = 100.0, double frequency_hz = 1.0) {
    for (int c = 0; c < channels; ++c) {
      channels_.push_back({1000.0 * (c + 1), amplitude, frequency_hz, 0.3 * c});
    }
  }

  [[nodiscard]] int channels() const override {
    std::lock_guard lock(mutex_);
    return static_cast<int>(channels_.size());
  }

  void Sample(Nanoseconds t, std::span<double> out) override {
    std::lock_guard lock(mutex_);
    for (std::size_t c = 0; c < out.size() && c < channels_.size(); ++c) {
      out[c] = ValueLocked(c, t);
    }
  }

  // The value channel `c` has at time t (what Sample writes).
  [[nodiscard]] double Value(int c, Nanoseconds t) const {
    std::lock_guard lock(mutex_);
    return ValueLocked(static_cast<std::size_t>(c), t);
  }

  void SetChannel(int c, const Channel& channel) {
    std::lock_guard lock(mutex_);
    channels_.at(static_cast<std::size_t>(c)) = channel;
  }

 private:
  [[nodiscard]] double ValueLocked(std::size_t c, Nanoseconds t) const {
    const Channel& ch = channels_.at(c);
    const double s = ToSeconds(t);
    return ch.offset +
           ch.amplitude * std::sin(2.0 * std::numbers::pi * ch.frequency_hz * s + ch.phase_rad);
  }

  mutable std::mutex mutex_;
  std::vector<Channel> channels_;
};

}  // namespace probecal::traverse
