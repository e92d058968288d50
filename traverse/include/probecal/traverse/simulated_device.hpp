// Simulators speak the real wire protocols. A SimulatedDevice is the device side of one protocol
// as a pure, clock-driven state machine (bytes in, bytes out, no I/O); a DeviceServer serves it
// on a real pseudo-terminal or a loopback TCP socket from its own thread, so drivers under test
// talk to it exactly as they talk to hardware.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/clock.hpp"
#include "probecal/core/error.hpp"

namespace probecal::traverse {

class SimulatedDevice {
 public:
  virtual ~SimulatedDevice() = default;
  // Bytes the host sent, at (clock) time `now`.
  virtual void Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) = 0;
  // Appends what the device sends by `now`: replies, asynchronous messages, streamed frames.
  virtual void Poll(Nanoseconds now, std::vector<std::uint8_t>& out) = 0;
  // Earliest time at which Poll would produce output without further input (next streamed frame,
  // end of a move), if any. The server uses it to wait no longer than needed.
  [[nodiscard]] virtual std::optional<Nanoseconds> NextEventTime() const { return std::nullopt; }
  // True once the device wants the connection dropped (injected disconnect).
  [[nodiscard]] virtual bool WantsDisconnect() const { return false; }
  // The host closed its end (TCP) or the server stopped.
  virtual void Disconnected(Nanoseconds /*now*/) {}
};

// Serves one SimulatedDevice. Receive/Poll run on the server thread under a mutex; WithDevice
// runs a function under the same mutex (fault injection, state inspection from tests).
class DeviceServer {
 public:
  virtual ~DeviceServer() = default;
  // "tty:/dev/pts/N" or "tcp:127.0.0.1:PORT": what a driver passes to OpenTransport.
  [[nodiscard]] virtual const std::string& port() const = 0;
  virtual void WithDevice(const std::function<void(SimulatedDevice&)>& f) = 0;
  // Stops the thread (bounded: returns within ~100 ms) and closes the endpoint.
  virtual void Stop() = 0;
};

// A pseudo-terminal pair; the driver opens the slave by its name.
Result<std::unique_ptr<DeviceServer>> ServeOnPty(std::shared_ptr<SimulatedDevice> device,
                                                 std::shared_ptr<Clock> clock);
// Listens on 127.0.0.1:`port` (0 = any free port) and serves one client at a time.
Result<std::unique_ptr<DeviceServer>> ServeOnTcp(std::shared_ptr<SimulatedDevice> device,
                                                 std::shared_ptr<Clock> clock,
                                                 std::uint16_t port = 0);

}  // namespace probecal::traverse
