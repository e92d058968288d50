#include "probecal/core/clock.hpp"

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
  if (d > Nanoseconds::zero()) Advance(d);
  return true;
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

void VirtualClock::Advance(Nanoseconds d) {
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
