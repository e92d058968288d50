// Port strings and serial settings: what OpenTransport refuses before touching a device, and
// the errors of devices that are not there. Every error must name the port string.
#include <gtest/gtest.h>

#include <string>

#include "probecal/traverse/transport.hpp"
#include "probecal/traverse/transport_options.hpp"

namespace probecal::traverse {
namespace {

TEST(SerialSettings, DefaultsAndStandardRatesAreValid) {
  EXPECT_TRUE(SerialSettings{}.Validate());
  for (int baud : {1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600}) {
    SerialSettings s;
    s.baud = baud;
    EXPECT_TRUE(s.Validate()) << baud;
  }
  SerialSettings s{.baud = 19200, .data_bits = 7, .parity = 'E', .stop_bits = 2};
  EXPECT_TRUE(s.Validate());
  s.parity = 'O';
  s.data_bits = 5;
  EXPECT_TRUE(s.Validate());
}

TEST(SerialSettings, RejectsEachFieldOutOfRange) {
  const auto invalid = [](SerialSettings s, const std::string& fragment) {
    const Status status = s.Validate();
    ASSERT_FALSE(status);
    EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(status.error().message.find(fragment), std::string::npos) << status.error().message;
  };
  invalid({.baud = 9601}, "baud 9601");
  invalid({.baud = 600}, "baud 600");
  invalid({.baud = 1000000}, "baud 1000000");
  invalid({.data_bits = 4}, "data bits 4");
  invalid({.data_bits = 9}, "data bits 9");
  invalid({.parity = 'M'}, "parity 'M'");
  invalid({.parity = 'n'}, "parity 'n'");
  invalid({.stop_bits = 0}, "stop bits 0");
  invalid({.stop_bits = 3}, "stop bits 3");
}

TEST(OpenTransport, MalformedPortStringsAreInvalidArgumentsNamingTheString) {
  for (const std::string port :
       {"foo", "ftp:host:21", "SERIAL:/dev/ttyS0", "serial:", "tty:", "tcp:", "tcp:host", "tcp::23",
        "tcp:host:", "tcp:host:0", "tcp:host:65536", "tcp:host:12ab", "tcp:host:-1", "tcp:::1:23",
        "tcp:[]:23"}) {
    const auto opened = OpenTransport(port);
    ASSERT_FALSE(opened) << port;
    EXPECT_EQ(opened.error().code, ErrorCode::kInvalidArgument) << port;
    EXPECT_EQ(opened.error().file, port);
    EXPECT_EQ(opened.error().ToString().rfind(port + ": ", 0), 0U) << opened.error().ToString();
    EXPECT_NE(opened.error().message.find("expected serial:<device>"), std::string::npos);
  }
  const auto empty = OpenTransport("");
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(empty.error().message.find("empty port string"), std::string::npos);
}

TEST(OpenTransport, InvalidSettingsAreRefusedBeforeOpeningNamingThePort) {
  const auto opened = OpenTransport("tty:/dev/does-not-exist", SerialSettings{.baud = 12345});
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(opened.error().file, "tty:/dev/does-not-exist");
  EXPECT_NE(opened.error().message.find("baud 12345"), std::string::npos);
}

TEST(OpenTransport, MissingTtyDeviceIsAnIoErrorNamingThePort) {
  const auto opened = OpenTransport("tty:/dev/does-not-exist");
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::kIo);
  EXPECT_EQ(opened.error().file, "tty:/dev/does-not-exist");
  EXPECT_NE(opened.error().message.find("does not exist"), std::string::npos);
}

TEST(OpenTransport, NonTerminalDeviceIsRefused) {
  const auto opened = OpenTransport("tty:/dev/null");
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::kIo);
  EXPECT_EQ(opened.error().file, "tty:/dev/null");
  EXPECT_NE(opened.error().message.find("not a terminal"), std::string::npos);
}

TEST(OpenTransport, NegativeConnectTimeoutIsInvalid) {
  const auto opened =
      OpenTransport("tcp:127.0.0.1:9", {}, TransportOptions{.connect_timeout = Milliseconds{-1}});
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace probecal::traverse
