// Test fixture pieces: an EchoDevice served on a pty or on TCP, with a VirtualClock by default
// (the server follows it; nothing in the tests waits for virtual time to pass by itself).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "echo_device.hpp"
#include "probecal/traverse/simulated_device.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse::transport_test {

enum class Endpoint { kPty, kTcp };

inline std::string EndpointName(Endpoint e) { return e == Endpoint::kPty ? "Pty" : "Tcp"; }

// Short real-time bounds: replies on loopback arrive in well under a millisecond, so these only
// matter when something is wrong (they keep a failing test from hanging).
inline constexpr Milliseconds kReply{1000};
inline constexpr Milliseconds kSilence{100};

class ServedEcho {
 public:
  explicit ServedEcho(Endpoint endpoint, std::shared_ptr<Clock> clock = nullptr)
      : clock_(clock ? std::move(clock) : std::make_shared<VirtualClock>()),
        device_(std::make_shared<EchoDevice>()) {
    auto served =
        endpoint == Endpoint::kPty ? ServeOnPty(device_, clock_) : ServeOnTcp(device_, clock_);
    if (!served) {
      error_ = served.error().ToString();
      return;
    }
    server_ = std::move(*served);
  }

  [[nodiscard]] bool ok() const { return server_ != nullptr; }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const std::string& port() const { return server_->port(); }
  DeviceServer& server() { return *server_; }
  Clock& clock() { return *clock_; }

  // Runs f on the device under the server's mutex.
  template <class F>
  auto With(F f) {
    using R = decltype(f(*device_));
    if constexpr (std::is_void_v<R>) {
      server_->WithDevice([&](SimulatedDevice&) { f(*device_); });
    } else {
      R result{};
      server_->WithDevice([&](SimulatedDevice&) { result = f(*device_); });
      return result;
    }
  }

  std::unique_ptr<Transport> Open(const SerialSettings& settings = {}) {
    auto opened = OpenTransport(port(), settings);
    EXPECT_TRUE(opened) << opened.error().ToString();
    return opened ? std::move(*opened) : nullptr;
  }

 private:
  std::shared_ptr<Clock> clock_;
  std::shared_ptr<EchoDevice> device_;
  std::unique_ptr<DeviceServer> server_;
  std::string error_;
};

inline Status WriteText(Transport& t, std::string_view text) {
  const auto bytes = Bytes(text);
  return t.Write(bytes, kReply);
}

}  // namespace probecal::traverse::transport_test
