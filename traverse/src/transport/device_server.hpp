// The part of ServeOnPty and ServeOnTcp that does not depend on the endpoint: the serving
// thread (std::jthread, stopped through its stop_token plus an eventfd that interrupts the wait),
// the device mutex shared with WithDevice, the wait between turns of the loop, and the queue of
// bytes the device sent that the endpoint has not taken yet.
#pragma once

#include <poll.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "probecal/traverse/simulated_device.hpp"

namespace probecal::traverse::detail {

// One turn of the serving loop waits at most this long (real time) for input, so the device
// follows a VirtualClock that another thread advances, and Stop() is noticed at once anyway.
inline constexpr Nanoseconds kServerTick = std::chrono::milliseconds(2);
// Device output the client does not read is kept up to this size, then dropped (as a real
// host's buffer overruns); the device never blocks on a slow reader.
inline constexpr std::size_t kMaxPendingOutput = std::size_t{1} << 20;

class DeviceServerBase : public DeviceServer {
 public:
  DeviceServerBase(std::shared_ptr<SimulatedDevice> device, std::shared_ptr<Clock> clock);
  // Subclasses call Stop() in their own destructor (the thread runs their Serve).
  ~DeviceServerBase() override;
  DeviceServerBase(const DeviceServerBase&) = delete;
  DeviceServerBase& operator=(const DeviceServerBase&) = delete;

  [[nodiscard]] const std::string& port() const override { return port_; }
  void WithDevice(const std::function<void(SimulatedDevice&)>& f) override;
  void Stop() override;

 protected:
  // Names the endpoint and starts the thread running Serve().
  Status Start(std::string port);
  // The loop; returns when `stop` is requested, after closing the endpoint.
  virtual void Serve(std::stop_token stop) = 0;

  // Waits until one of `fds` (at most 2) is ready, Stop() or WithDevice() wakes the thread, or
  // the tick (shorter when a real-clock device has an event due sooner) has passed. Sets revents.
  void Wait(std::span<pollfd> fds);
  void DeviceReceive(std::span<const std::uint8_t> bytes);
  // The serving thread holds this from "is there input" to the end of DeviceReceive, and names
  // its input descriptor, so a virtual clock can wait until the device has taken in everything
  // sent to it (Quiesce) before it moves time on.
  std::mutex& input_mutex() { return input_mutex_; }
  void SetInputFd(int fd) { input_fd_ = fd; }
  // device->Poll(now) appended to `pending`, trimmed to kMaxPendingOutput.
  void DevicePoll(std::vector<std::uint8_t>& pending);
  bool DeviceWantsDisconnect();
  // Tells the device (and forgets the bytes in flight on the old connection).
  void DeviceDisconnected();
  // A client connected: bytes noted as sent before are not for this connection.
  void NewConnection();

  // Writes what `fd` accepts now; false when the peer is gone.
  static bool Flush(int fd, std::vector<std::uint8_t>& pending, bool is_socket);

 private:
  void Wake();

  std::shared_ptr<SimulatedDevice> device_;
  std::shared_ptr<Clock> clock_;
  VirtualClock* virtual_clock_ = nullptr;  // clock_ when it is virtual
  std::string port_;
  std::mutex device_mutex_;
  std::mutex input_mutex_;
  std::atomic<int> input_fd_{-1};
  int quiescer_id_ = -1;
  void Quiesce();
  std::mutex stop_mutex_;
  int wake_fd_ = -1;
  std::optional<Nanoseconds> next_event_;  // serving thread only
  std::jthread thread_;
};

}  // namespace probecal::traverse::detail
