// Test support for the VXM driver: one fixture, two links to the simulated controller.
//   fake: an in-process Transport that hands bytes to the VxmDevice synchronously (no I/O);
//   pty:  ServeOnPty + OpenTransport("tty:..."), the real byte path (vxm_pty_test.cpp).
// The same driver scenarios run over both (TEST_P in vxm_controller_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/transport.hpp"
#include "probecal/traverse/vxm_controller.hpp"
#include "probecal/traverse/vxm_device.hpp"

namespace probecal::traverse::vxm_test {

// Forwards writes to the device at the clock's time; reads poll it. Never waits: a read with
// nothing to deliver returns 0 at once (the driver's own deadline bounds the retries).
class FakeTransport final : public Transport {
 public:
  FakeTransport(std::shared_ptr<VxmDevice> device, std::shared_ptr<Clock> clock)
      : device_(std::move(device)), clock_(std::move(clock)) {}

  Status Write(std::span<const std::uint8_t> bytes, Milliseconds) override {
    if (device_->WantsDisconnect()) return Disconnected();
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (swallow_writes > 0 || (drop_online && text == "F\r")) {
      swallow_writes = std::max(0, swallow_writes - 1);
      return {};
    }
    sent.append(bytes.begin(), bytes.end());
    device_->Receive(bytes, clock_->Now());
    return {};
  }
  Result<std::size_t> Read(std::span<std::uint8_t> buffer, Milliseconds) override {
    if (device_->WantsDisconnect()) return Disconnected();
    std::vector<std::uint8_t> out;
    device_->Poll(clock_->Now(), out);
    pending_.insert(pending_.end(), out.begin(), out.end());
    const std::size_t n = std::min(buffer.size(), pending_.size());
    std::copy_n(pending_.begin(), n, buffer.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }
  void DiscardInput() override {
    std::vector<std::uint8_t> out;
    device_->Poll(clock_->Now(), out);
    pending_.clear();
  }
  void Close() override {}
  [[nodiscard]] const std::string& port() const override { return port_; }

  std::string sent;          // every byte the host wrote
  int swallow_writes = 0;    // drop this many writes (a controller that missed them)
  bool drop_online = false;  // drop every "F\r"

 private:
  std::unexpected<Error> Disconnected() const {
    return std::unexpected(Error{ErrorCode::kIo, "disconnected", port_, 0, -1});
  }
  std::shared_ptr<VxmDevice> device_;
  std::shared_ptr<Clock> clock_;
  std::vector<std::uint8_t> pending_;
  std::string port_ = "fake:vxm";
};

struct Link {
  std::unique_ptr<Transport> transport;
  std::function<void(const std::function<void(VxmDevice&)>&)> with_device;
  std::string port;
  FakeTransport* fake = nullptr;     // set for the fake link
  std::shared_ptr<void> keep_alive;  // the DeviceServer of a pty link
};

struct LinkParam {
  std::string name;
  std::function<Result<Link>(std::shared_ptr<VxmDevice>, std::shared_ptr<VirtualClock>)> make;
  Milliseconds reply_timeout{20};
};

inline void PrintTo(const LinkParam& param, std::ostream* os) { *os << param.name; }

inline Result<Link> MakeFakeLink(std::shared_ptr<VxmDevice> device,
                                 std::shared_ptr<VirtualClock> clock) {
  auto transport = std::make_unique<FakeTransport>(device, clock);
  Link link;
  link.fake = transport.get();
  link.port = transport->port();
  link.with_device = [device](const std::function<void(VxmDevice&)>& f) { f(*device); };
  link.transport = std::move(transport);
  return link;
}

class VxmDriverTest : public ::testing::TestWithParam<LinkParam> {
 protected:
  static VxmDeviceOptions DefaultDevice() {
    VxmDeviceOptions options;
    options.motors = 2;
    options.initial_steps = {1500.0, 800.0, 0.0, 0.0};  // unknown to the driver
    options.limit_positive_steps = {6000.0, 6000.0, 6000.0, 6000.0};
    return options;
  }
  // Builds clock, device, link and driver; connects unless told not to.
  void Start(VxmDeviceOptions device_options = DefaultDevice(), bool connect = true) {
    clock_ = std::make_shared<VirtualClock>();
    device_ = std::make_shared<VxmDevice>(device_options);
    auto link = GetParam().make(device_, clock_);
    ASSERT_TRUE(link.has_value()) << link.error().ToString();
    link_ = std::move(*link);
    VxmControllerOptions options;
    options.motors = 2;
    options.reply_timeout = GetParam().reply_timeout;
    options.limit_settle = Milliseconds(5);
    driver_ = std::make_unique<VxmController>(std::move(link_.transport), clock_, options);
    for (int m = 1; m <= 2; ++m) {
      ASSERT_TRUE(driver_->Configure({m, 2000.0, 20000.0, HomeDirection::kNegative}));
    }
    if (connect) {
      auto connected = driver_->Connect();
      ASSERT_TRUE(connected.has_value()) << connected.error().ToString();
    }
  }
  void TearDown() override {
    driver_.reset();
    link_ = Link{};
  }
  // Polls every 20 ms of clock time until the motor stands still (at most `polls` times).
  Result<MotorStatus> WaitIdle(int motor, int polls = 2000) {
    Result<MotorStatus> status = driver_->QueryStatus(motor);
    for (int i = 0; i < polls && status && status->moving; ++i) {
      clock_->Advance(std::chrono::milliseconds(20));
      status = driver_->QueryStatus(motor);
    }
    return status;
  }
  void HomeMotor(int motor) {
    ASSERT_TRUE(driver_->Home(motor).has_value());
    auto status = WaitIdle(motor);
    ASSERT_TRUE(status.has_value()) << status.error().ToString();
    ASSERT_TRUE(status->homed);
    ASSERT_FALSE(status->moving);
  }
  void WithDevice(const std::function<void(VxmDevice&)>& f) { link_.with_device(f); }
  // The error names the port: Error::file and the rendered message.
  void ExpectNamesPort(const Error& error) {
    EXPECT_EQ(error.file, link_.port);
    EXPECT_EQ(error.ToString().rfind(link_.port + ": ", 0), 0U) << error.ToString();
  }

  std::shared_ptr<VirtualClock> clock_;
  std::shared_ptr<VxmDevice> device_;
  Link link_;
  std::unique_ptr<VxmController> driver_;
};

inline std::string LinkName(const ::testing::TestParamInfo<LinkParam>& info) {
  return info.param.name;
}

}  // namespace probecal::traverse::vxm_test
