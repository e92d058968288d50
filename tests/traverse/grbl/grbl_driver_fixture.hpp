// The GrblController under test, talking to a simulated Grbl either in memory (DeviceTransport)
// or over a real pseudo-terminal (ServeOnPty + OpenTransport "tty:"), on a VirtualClock. Every
// driver test runs on both links.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "grbl_test_support.hpp"
#include "probecal/traverse/grbl_controller.hpp"
#include "probecal/traverse/simulated_device.hpp"

namespace probecal::traverse::test {

enum class Link { kMemory, kPty };

inline std::string LinkName(const ::testing::TestParamInfo<Link>& info) {
  return info.param == Link::kMemory ? "Memory" : "Pty";
}

// A small, quick machine: stages 2 mm from their negative switches, homing in 0.36 s.
inline GrblDeviceOptions QuickDevice() {
  GrblDeviceOptions o;
  o.settings = {{24, 200.0}, {25, 1000.0}, {27, 0.5}, {130, 100.0}, {131, 100.0}, {132, 100.0}};
  for (auto& axis : o.axes) {
    axis.switch_negative_mm = -0.5;
    axis.switch_positive_mm = 100.5;
    axis.initial_position_mm = 2.0;
  }
  o.positions = std::make_shared<MotorPositions>();
  return o;
}

inline GrblControllerOptions QuickOptions() {
  GrblControllerOptions o;
  o.reply_timeout = Milliseconds{300};
  o.wake_timeout = Milliseconds{300};
  o.homing_poll_wait = Milliseconds{20};
  o.poll_interval = std::chrono::milliseconds(50);
  o.stall_timeout = std::chrono::seconds(1);
  o.homing_timeout = std::chrono::seconds(30);
  return o;
}

class GrblDriverTest : public ::testing::TestWithParam<Link> {
 protected:
  void Start(GrblDeviceOptions device = QuickDevice(),
             GrblControllerOptions options = QuickOptions()) {
    clock_ = std::make_shared<VirtualClock>();
    positions_ = device.positions;
    device_ = std::make_shared<GrblDevice>(std::move(device));
    std::unique_ptr<Transport> transport;
    if (GetParam() == Link::kMemory) {
      auto memory = std::make_unique<DeviceTransport>(device_, clock_);
      memory_ = memory.get();
      transport = std::move(memory);
    } else {
      auto server = ServeOnPty(device_, clock_);
      ASSERT_TRUE(server) << server.error().ToString();
      server_ = std::move(*server);
      auto tty = OpenTransport(server_->port(), GrblSerialSettings());
      ASSERT_TRUE(tty) << tty.error().ToString();
      transport = std::move(*tty);
    }
    port_ = transport->port();
    grbl_ = std::make_unique<GrblController>(std::move(transport), clock_, options);
  }
  void TearDown() override {
    grbl_.reset();
    if (server_) server_->Stop();
  }

  template <class F>
  void WithDevice(F f) {
    if (server_) {
      server_->WithDevice([&](SimulatedDevice& d) { f(static_cast<GrblDevice&>(d)); });
    } else {
      f(*device_);
    }
  }
  void Inject(GrblFault fault) {
    WithDevice([&](GrblDevice& d) { d.InjectFault(fault, clock_->Now()); });
  }
  GrblDeviceSnapshot Snap() {
    GrblDeviceSnapshot s;
    WithDevice([&](GrblDevice& d) { s = d.Snapshot(clock_->Now()); });
    return s;
  }
  // Polls as the axis layer does until the motor is at rest (bounded: 60 s of clock time).
  Result<MotorStatus> WaitForRest(int motor, double step_s = 0.1) {
    Result<MotorStatus> status = grbl_->QueryStatus(motor);
    for (int i = 0; i < 600 && status && status->moving; ++i) {
      clock_->SleepFor(FromSeconds(step_s));
      status = grbl_->QueryStatus(motor);
    }
    EXPECT_TRUE(!status || !status->moving) << "still moving after 60 s";
    return status;
  }
  void ConnectAndHome() {
    auto connected = grbl_->Connect();
    ASSERT_TRUE(connected) << connected.error().ToString();
    ASSERT_TRUE(grbl_->Home(1));
    auto rest = WaitForRest(1);
    ASSERT_TRUE(rest) << rest.error().ToString();
    ASSERT_TRUE(rest->homed);
  }
  // The error names the port: Error::file, so ToString() begins with it.
  void ExpectNamesPort(const Error& e) {
    EXPECT_EQ(e.file, port_) << e.ToString();
    EXPECT_TRUE(e.ToString().starts_with(port_ + ": ")) << e.ToString();
  }

  std::shared_ptr<VirtualClock> clock_;
  std::shared_ptr<GrblDevice> device_;
  std::shared_ptr<MotorPositions> positions_;
  std::unique_ptr<DeviceServer> server_;
  DeviceTransport* memory_ = nullptr;
  std::string port_;
  std::unique_ptr<GrblController> grbl_;
};

}  // namespace probecal::traverse::test
