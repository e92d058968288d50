// Time as the rig sees it. Device drivers, simulators and the sweep runner take a Clock, so tests
// and demos run in virtual time: there, SleepFor advances the clock at once instead of waiting,
// and simulators compute their state from Now(). Real time uses std::chrono::steady_clock.
// Sleeps are cancellable through std::stop_token (cooperative cancel, bounded shutdown).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <stop_token>
#include <utility>
#include <vector>

namespace probecal {

using Nanoseconds = std::chrono::nanoseconds;

inline constexpr double ToSeconds(Nanoseconds t) {
  return std::chrono::duration<double>(t).count();
}
inline Nanoseconds FromSeconds(double s) {
  return std::chrono::duration_cast<Nanoseconds>(std::chrono::duration<double>(s));
}

class Clock {
 public:
  virtual ~Clock() = default;
  // Time since the clock's epoch (arbitrary, monotonic).
  [[nodiscard]] virtual Nanoseconds Now() const = 0;
  // Waits `d`; false when `stop` was requested first. A virtual clock advances by `d` at once.
  virtual bool SleepFor(Nanoseconds d, std::stop_token stop = {}) = 0;
  [[nodiscard]] virtual bool IsVirtual() const = 0;
};

class SteadyClock final : public Clock {
 public:
  [[nodiscard]] Nanoseconds Now() const override;
  bool SleepFor(Nanoseconds d, std::stop_token stop = {}) override;
  [[nodiscard]] bool IsVirtual() const override { return false; }
};

// Starts at `start`; moves only when someone sleeps on it or calls Advance. Thread-safe.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(Nanoseconds start = Nanoseconds{0}) : now_(start.count()) {}
  [[nodiscard]] Nanoseconds Now() const override { return Nanoseconds{now_.load()}; }
  bool SleepFor(Nanoseconds d, std::stop_token stop = {}) override;
  [[nodiscard]] bool IsVirtual() const override { return true; }

  void Advance(Nanoseconds d);

  // Simulators on other threads register a function that returns once they have taken in every
  // byte already sent to them. Advance calls them all first, so virtual time never runs ahead
  // of a message in flight and a run is reproducible however the threads are scheduled.
  int AddQuiescer(std::function<void()> quiescer);
  void RemoveQuiescer(int id);
  // For simulators: blocks (at most `real_timeout` of real time) until Now() > `since`; returns
  // Now(). Lets a device thread follow virtual time without spinning.
  Nanoseconds WaitForAdvance(Nanoseconds since, std::chrono::milliseconds real_timeout) const;

 private:
  std::atomic<std::int64_t> now_;
  mutable std::mutex mutex_;
  std::mutex quiescers_mutex_;
  std::vector<std::pair<int, std::function<void()>>> quiescers_;
  int next_quiescer_ = 0;
  mutable std::condition_variable changed_;
};

}  // namespace probecal
