// serial: (libserialport): port listing, the missing-port error, and the pseudo-terminal error
// that points to "tty:". A real port can be exercised by setting PROBECAL_TEST_SERIAL_PORT,
// e.g. to "serial:/dev/ttyUSB0" (nothing may be attached that sends unasked).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "served_echo.hpp"

namespace probecal::traverse {
namespace {

using namespace std::chrono_literals;

TEST(SerialTransport, ListingSucceedsAndNamesSerialPorts) {
  auto ports = ListSerialPorts();
  ASSERT_TRUE(ports) << ports.error().ToString();  // an empty list is fine
  for (const SerialPortInfo& info : *ports) {
    EXPECT_EQ(info.port.rfind("serial:/", 0), 0U) << info.port;
    EXPECT_TRUE(info.transport == "native" || info.transport == "usb" ||
                info.transport == "bluetooth")
        << info.transport;
  }
}

TEST(SerialTransport, MissingPortIsAnIoErrorNamingThePort) {
  auto opened = OpenTransport("serial:/dev/does-not-exist");
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::kIo);
  EXPECT_EQ(opened.error().ToString(),
            "serial:/dev/does-not-exist: cannot open: device does not exist");
}

TEST(SerialTransport, PseudoTerminalIsRefusedWithAPointerToTty) {
  transport_test::ServedEcho served(transport_test::Endpoint::kPty);
  ASSERT_TRUE(served.ok()) << served.error();
  const std::string device = served.port().substr(std::string("tty:").size());
  auto opened = OpenTransport("serial:" + device);
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::kIo);
  EXPECT_EQ(opened.error().file, "serial:" + device);
  EXPECT_NE(opened.error().message.find("libserialport cannot open pseudo-terminals"),
            std::string::npos)
      << opened.error().message;
  EXPECT_NE(opened.error().message.find("\"tty:" + device + "\""), std::string::npos);
  // ... and the suggested port string works.
  EXPECT_TRUE(OpenTransport(served.port()));
}

TEST(SerialTransport, NonSerialCharacterDeviceIsRefused) {
  auto opened = OpenTransport("serial:/dev/null");
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::kIo);
  EXPECT_EQ(opened.error().file, "serial:/dev/null");
}

TEST(SerialTransport, RealPortFromTheEnvironment) {
  const char* port = std::getenv("PROBECAL_TEST_SERIAL_PORT");
  if (port == nullptr || *port == '\0') GTEST_SKIP() << "PROBECAL_TEST_SERIAL_PORT not set";
  auto first = OpenTransport(port, SerialSettings{.baud = 115200});
  ASSERT_TRUE(first) << first.error().ToString();
  auto second = OpenTransport(port);
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("port busy"), std::string::npos);
  std::uint8_t buffer[64];
  const auto start = std::chrono::steady_clock::now();
  auto got = (*first)->Read(buffer, 50ms);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 500ms);
  ASSERT_TRUE(got) << got.error().ToString();
  const std::uint8_t cr = '\r';
  const auto write_start = std::chrono::steady_clock::now();
  auto written = (*first)->Write(std::span(&cr, 1), 200ms);  // sent, or timed out: bounded
  EXPECT_LT(std::chrono::steady_clock::now() - write_start, 1s);
  if (!written) {
    EXPECT_EQ(written.error().file, port);
  }
  (*first)->DiscardInput();
  (*first)->Close();
  EXPECT_TRUE(OpenTransport(port));
}

}  // namespace
}  // namespace probecal::traverse
