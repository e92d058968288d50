// Test helpers for the GRBL area: a harness that drives a GrblDevice directly (bytes in, lines
// out, virtual time), and a Transport that hands bytes to a GrblDevice synchronously so the driver
// can be tested without a pseudo-terminal.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/grbl_codec.hpp"
#include "probecal/traverse/grbl_device.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {

using Lines = std::vector<std::string>;

namespace test {

inline Lines SplitLines(const std::vector<std::uint8_t>& bytes) {
  Lines lines;
  std::string line;
  for (const std::uint8_t b : bytes) {
    if (b == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(line);
      line.clear();
    } else {
      line += static_cast<char>(b);
    }
  }
  return lines;
}

struct DeviceHarness {
  explicit DeviceHarness(GrblDeviceOptions options = {})
      : device(std::make_shared<GrblDevice>(std::move(options))) {
    boot = Send(std::string(grbl::kWake));
  }

  Lines Send(const std::string& bytes) {
    device->Receive({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, now);
    return Drain();
  }
  Lines Drain() {
    device->Poll(now, pending);
    Lines lines = SplitLines(pending);
    pending.clear();
    return lines;
  }
  void Advance(double seconds) {
    now += FromSeconds(seconds);
    device->Poll(now, pending);  // publishes positions; output kept for Drain
  }
  grbl::StatusReport Status() {
    const Lines lines = Send("?");
    for (const std::string& line : lines) {
      if (line.starts_with("<")) {
        auto report = grbl::ParseStatusReport(line);
        EXPECT_TRUE(report) << line;
        if (report) return *report;
      }
    }
    ADD_FAILURE() << "no status report";
    return {};
  }
  void Unlock() {
    const Lines lines = Send("$X\n");
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines.back(), "ok");
  }
  void Home() {
    Send("$H\n");
    Advance(120.0);
    EXPECT_EQ(Drain(), (Lines{"ok"}));
  }

  std::shared_ptr<GrblDevice> device;
  Nanoseconds now{0};
  std::vector<std::uint8_t> pending;
  Lines boot;
};

// A Transport that forwards to a GrblDevice at once (clock time of `clock`). Reads never wait:
// when the device has nothing to say, Read returns 0 bytes at once, as a real transport does when
// its timeout runs out.
class DeviceTransport final : public Transport {
 public:
  DeviceTransport(std::shared_ptr<GrblDevice> device, std::shared_ptr<Clock> clock,
                  std::string port = "sim:grbl")
      : device_(std::move(device)), clock_(std::move(clock)), port_(std::move(port)) {}

  Status Write(std::span<const std::uint8_t> bytes, Milliseconds /*timeout*/) override {
    if (closed_ || device_->WantsDisconnect()) return Disconnected();
    written_.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    device_->Receive(bytes, clock_->Now());
    return {};
  }
  Result<std::size_t> Read(std::span<std::uint8_t> buffer, Milliseconds /*timeout*/) override {
    if (closed_ || device_->WantsDisconnect()) return Disconnected();
    if (input_.empty()) device_->Poll(clock_->Now(), input_);
    const std::size_t n = std::min(buffer.size(), input_.size());
    std::copy_n(input_.begin(), n, buffer.begin());
    input_.erase(input_.begin(), input_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }
  void DiscardInput() override {
    device_->Poll(clock_->Now(), input_);
    input_.clear();
  }
  void Close() override { closed_ = true; }
  [[nodiscard]] const std::string& port() const override { return port_; }

  std::string written_;  // everything the driver sent

 private:
  std::unexpected<Error> Disconnected() const {
    return std::unexpected(Error{ErrorCode::kIo, "disconnected", port_, 0, -1});
  }
  std::shared_ptr<GrblDevice> device_;
  std::shared_ptr<Clock> clock_;
  std::string port_;
  std::vector<std::uint8_t> input_;
  bool closed_ = false;
};

}  // namespace test
}  // namespace probecal::traverse
