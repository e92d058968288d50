// A Transport that talks to a SimulatedDevice in the calling thread: Write hands the bytes to
// Receive at the clock's time, Read polls the device and returns what it produced, at once (it
// never waits, so "no data" costs no real time). Lets driver logic be tested without sockets or
// threads; the loopback TCP and pty tests then show the same drivers over real endpoints.
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/simulated_device.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse::testing {

class DeviceTransport final : public Transport {
 public:
  DeviceTransport(std::shared_ptr<SimulatedDevice> device, std::shared_ptr<Clock> clock,
                  std::string port, std::size_t max_chunk = 4096)
      : device_(std::move(device)),
        clock_(std::move(clock)),
        port_(std::move(port)),
        max_chunk_(max_chunk) {}

  Status Write(std::span<const std::uint8_t> bytes, Milliseconds /*timeout*/) override {
    if (closed_) return Disconnected();
    written_.append(bytes.begin(), bytes.end());
    device_->Receive(bytes, clock_->Now());
    return {};
  }

  Result<std::size_t> Read(std::span<std::uint8_t> buffer, Milliseconds /*timeout*/) override {
    if (closed_) return Disconnected();
    if (device_->WantsDisconnect()) {
      device_->Disconnected(clock_->Now());
      closed_ = true;
      return Disconnected();
    }
    device_->Poll(clock_->Now(), pending_);
    const std::size_t n = std::min({buffer.size(), pending_.size(), max_chunk_});
    std::copy_n(pending_.begin(), n, buffer.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }

  void DiscardInput() override { pending_.clear(); }
  void Close() override { closed_ = true; }
  [[nodiscard]] const std::string& port() const override { return port_; }

  // Everything the driver wrote, in order.
  [[nodiscard]] const std::string& written() const { return written_; }

 private:
  std::unexpected<Error> Disconnected() const {
    return std::unexpected(Error{ErrorCode::kIo, "disconnected", port_, 0, -1});
  }

  std::shared_ptr<SimulatedDevice> device_;
  std::shared_ptr<Clock> clock_;
  std::string port_;
  std::size_t max_chunk_;
  std::vector<std::uint8_t> pending_;
  std::string written_;
  bool closed_ = false;
};

}  // namespace probecal::traverse::testing
