// Time as the rig sees it. Device drivers, simulators and the sweep runner take a Clock, so tests
// and demos run in virtual time: there, SleepFor advances the clock at once instead of waiting,
// and simulators compute their state from Now(). Real time uses std::chrono::steady_clock.
// Sleeps are cancellable through std::stop_token (cooperative cancel, bounded shutdown).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <stop_token>
#include <string>
#include <string_view>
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
  // Drivers note each write of `bytes` to the device on `port` before they write (the device
  // may take them in before Write returns), and call ForgetInFlight when the write failed; a
  // VirtualClock will not move on before the simulator behind that port has taken them in
  // (see VirtualClock). No-ops here.
  virtual void NoteSent(std::string_view /*port*/, std::size_t /*bytes*/) {}
  virtual void ForgetInFlight(std::string_view /*port*/) {}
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
  // Pacing for demos and operator-facing tests: each SleepFor(d) first waits d * pace of real time
  // (cancellable), so 1.0 runs the simulation in real time and 0.1 ten times faster. 0 (the
  // default): no waiting at all.
  void SetPace(double real_seconds_per_virtual_second);

  // Simulators on other threads register a function that returns once they have taken in every
  // byte already sent to them. Advance calls them all first, so virtual time never runs ahead
  // of a message in flight and a run is reproducible however the threads are scheduled.
  int AddQuiescer(std::function<void()> quiescer);
  void RemoveQuiescer(int id);
  // The in-flight ledger. A byte a driver wrote may sit in the kernel (a pty's flip buffer, the
  // loopback softirq) where no FIONREAD sees it yet; if the clock moved on meanwhile, the
  // simulator would take the command in late and the run would depend on scheduling (issue-4
  // CI flake: a SCAN received half a second of virtual time late). So drivers count what they
  // sent (NoteSent), the simulator's server what it took in (NoteReceived), and Advance first
  // waits, at most kDeliveryWait of real time (SetDeliveryWait), until every port has received what
  // was sent. Only ports a simulator's server tracks count (TrackPort, at its start; UntrackPort at
  // its stop): a driver talking to a fake transport in a test has nobody to deliver to.
  // ForgetInFlight (a disconnect or a new connection): what was in flight is lost.
  static constexpr std::chrono::milliseconds kDeliveryWait{1000};
  void SetDeliveryWait(std::chrono::milliseconds wait) { delivery_wait_ = wait; }
  void NoteSent(std::string_view port, std::size_t bytes) override;
  void NoteReceived(std::string_view port, std::size_t bytes);
  void TrackPort(std::string_view port);
  void UntrackPort(std::string_view port);
  void ForgetInFlight(std::string_view port) override;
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
  struct InFlight {
    std::uint64_t sent = 0;
    std::uint64_t received = 0;
  };
  std::mutex ledger_mutex_;
  std::condition_variable ledger_changed_;
  std::map<std::string, InFlight, std::less<>> ledger_;
  std::atomic<std::chrono::milliseconds> delivery_wait_{kDeliveryWait};
  std::atomic<double> pace_{0.0};
};

}  // namespace probecal
