#include "probecal/core/clock.hpp"

#include <algorithm>
#include <thread>

namespace probecal {

Nanoseconds SteadyClock::Now() const {
  return std::chrono::duration_cast<Nanoseconds>(
      std::chrono::steady_clock::now().time_since_epoch());
}

bool SteadyClock::SleepFor(Nanoseconds d, std::stop_token stop) {
  if (d <= Nanoseconds::zero()) return !stop.stop_requested();
  std::mutex m;
  std::condition_variable_any cv;
  std::unique_lock lock(m);
  // The predicate never holds: the wait ends when the time is up or a stop is requested.
  cv.wait_for(lock, stop, d, [] { return false; });
  return !stop.stop_requested();
}

bool VirtualClock::SleepFor(Nanoseconds d, std::stop_token stop) {
  if (stop.stop_requested()) return false;
  if (d <= Nanoseconds::zero()) return true;
  if (const double pace = pace_.load(); pace > 0.0) {
    SteadyClock real;
    if (!real.SleepFor(std::chrono::duration_cast<Nanoseconds>(d * pace), stop)) return false;
  }
  Advance(d);
  return true;
}

void VirtualClock::SetPace(double real_seconds_per_virtual_second) {
  pace_.store(real_seconds_per_virtual_second > 0.0 ? real_seconds_per_virtual_second : 0.0);
}

int VirtualClock::AddQuiescer(std::function<void()> quiescer) {
  std::lock_guard lock(quiescers_mutex_);
  quiescers_.emplace_back(next_quiescer_, std::move(quiescer));
  return next_quiescer_++;
}

void VirtualClock::RemoveQuiescer(int id) {
  std::lock_guard lock(quiescers_mutex_);
  std::erase_if(quiescers_, [id](const auto& q) { return q.first == id; });
}

void VirtualClock::NoteSent(std::string_view port, std::size_t bytes) {
  std::lock_guard lock(ledger_mutex_);
  auto it = ledger_.find(port);
  if (it != ledger_.end()) it->second.sent += bytes;
}

void VirtualClock::TrackPort(std::string_view port) {
  std::lock_guard lock(ledger_mutex_);
  ledger_.insert_or_assign(std::string(port), InFlight{});
}

void VirtualClock::UntrackPort(std::string_view port) {
  {
    std::lock_guard lock(ledger_mutex_);
    if (auto it = ledger_.find(port); it != ledger_.end()) ledger_.erase(it);
  }
  ledger_changed_.notify_all();
}

void VirtualClock::NoteReceived(std::string_view port, std::size_t bytes) {
  {
    std::lock_guard lock(ledger_mutex_);
    auto it = ledger_.find(port);
    if (it == ledger_.end()) return;  // not tracked
    // Never beyond what was noted: bytes from a forgotten connection give no credit.
    it->second.received = std::min(it->second.received + bytes, it->second.sent);
  }
  ledger_changed_.notify_all();
}

void VirtualClock::ForgetInFlight(std::string_view port) {
  {
    std::lock_guard lock(ledger_mutex_);
    auto it = ledger_.find(port);
    if (it == ledger_.end()) return;
    it->second.received = it->second.sent;
  }
  ledger_changed_.notify_all();
}

void VirtualClock::Advance(Nanoseconds d) {
  {
    std::unique_lock lock(ledger_mutex_);
    ledger_changed_.wait_for(lock, delivery_wait_.load(), [this] {
      return std::ranges::all_of(ledger_,
                                 [](const auto& p) { return p.second.received >= p.second.sent; });
    });
  }
  {
    std::lock_guard lock(quiescers_mutex_);
    for (const auto& q : quiescers_) q.second();
  }
  {
    std::lock_guard lock(mutex_);
    now_.fetch_add(d.count());
  }
  changed_.notify_all();
}

Nanoseconds VirtualClock::WaitForAdvance(Nanoseconds since,
                                         std::chrono::milliseconds real_timeout) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, real_timeout, [&] { return now_.load() > since.count(); });
  return Now();
}

}  // namespace probecal
