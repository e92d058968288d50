// Test helpers: EchoDevice, a SimulatedDevice that echoes what it receives and says what a test
// tells it to (now or at a clock time), and WaitUntil, a bounded wait for another thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "probecal/traverse/simulated_device.hpp"

namespace probecal::traverse::transport_test {

class EchoDevice : public SimulatedDevice {
 public:
  void Receive(std::span<const std::uint8_t> bytes, Nanoseconds /*now*/) override {
    received.append(bytes.begin(), bytes.end());
    if (echo) outbox.append(bytes.begin(), bytes.end());
  }
  void Poll(Nanoseconds now, std::vector<std::uint8_t>& out) override {
    out.insert(out.end(), outbox.begin(), outbox.end());
    outbox.clear();
    while (!scheduled.empty() && scheduled.begin()->first <= now) {
      const std::string& text = scheduled.begin()->second;
      out.insert(out.end(), text.begin(), text.end());
      scheduled.erase(scheduled.begin());
    }
    if (stream_per_poll > 0) {  // a streaming device: filler bytes at every Poll
      out.resize(out.size() + stream_per_poll, 'z');
      streamed += stream_per_poll;
    }
  }
  [[nodiscard]] std::optional<Nanoseconds> NextEventTime() const override {
    if (scheduled.empty()) return std::nullopt;
    return scheduled.begin()->first;
  }
  [[nodiscard]] bool WantsDisconnect() const override { return drop; }
  void Disconnected(Nanoseconds /*now*/) override { ++disconnects; }

  // All members are touched by tests only inside DeviceServer::WithDevice.
  bool echo = true;
  bool drop = false;
  int disconnects = 0;
  std::string received;
  std::string outbox;                                 // sent at the next Poll
  std::multimap<Nanoseconds, std::string> scheduled;  // sent once the clock reaches the key
  std::size_t stream_per_poll = 0;
  std::size_t streamed = 0;
};

// Polls `condition` until it holds or `limit` of real time has passed.
template <class Condition>
bool WaitUntil(Condition condition, std::chrono::milliseconds limit = std::chrono::seconds(2)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return condition();
}

inline std::vector<std::uint8_t> Bytes(std::string_view text) { return {text.begin(), text.end()}; }

inline std::string Text(std::span<const std::uint8_t> bytes) {
  return {bytes.begin(), bytes.end()};
}

}  // namespace probecal::traverse::transport_test
