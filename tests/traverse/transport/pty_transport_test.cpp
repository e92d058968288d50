// tty: on pseudo-terminals: exclusive open (flock), a client that closes and reopens the slave,
// a write that the other side never takes, and the slave's name vanishing with its master.
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <climits>

#include "served_echo.hpp"

namespace probecal::traverse {
namespace {

using namespace std::chrono_literals;
using transport_test::Endpoint;
using transport_test::kReply;
using transport_test::ServedEcho;
using transport_test::WaitUntil;
using transport_test::WriteText;

TEST(PtyTransport, SecondExclusiveOpenIsBusyUntilTheFirstCloses) {
  ServedEcho served(Endpoint::kPty);
  ASSERT_TRUE(served.ok()) << served.error();
  auto first = served.Open();
  ASSERT_TRUE(first);
  auto second = OpenTransport(served.port());
  ASSERT_FALSE(second);
  EXPECT_EQ(second.error().code, ErrorCode::kIo);
  EXPECT_EQ(second.error().file, served.port());
  EXPECT_EQ(second.error().ToString().rfind(served.port() + ": port busy", 0), 0U)
      << second.error().ToString();
  first->Close();
  auto third = OpenTransport(served.port());
  ASSERT_TRUE(third) << third.error().ToString();
  // Destroying the transport releases the lock as well.
  third->reset();
  EXPECT_TRUE(OpenTransport(served.port()));
}

TEST(PtyTransport, NonExclusiveOpenSkipsTheLock) {
  ServedEcho served(Endpoint::kPty);
  ASSERT_TRUE(served.ok()) << served.error();
  auto first = served.Open();
  ASSERT_TRUE(first);
  auto shared = OpenTransport(served.port(), SerialSettings{.exclusive = false});
  EXPECT_TRUE(shared) << shared.error().ToString();
}

TEST(PtyTransport, ClientMayCloseAndReopenTheSlave) {
  ServedEcho served(Endpoint::kPty);
  ASSERT_TRUE(served.ok()) << served.error();
  for (int session = 1; session <= 3; ++session) {
    auto t = served.Open(SerialSettings{.baud = 115200});
    ASSERT_TRUE(t);
    ASSERT_TRUE(WriteText(*t, "ping\n"));
    BufferedReader reader(*t);
    auto line = reader.ReadUntil("\n", kReply);
    ASSERT_TRUE(line) << line.error().ToString();
    EXPECT_EQ(*line, "ping");
    t->Close();
    // The server sees the slave closed (POLLHUP on the master) and tells the device.
    EXPECT_TRUE(WaitUntil([&] {
      return served.With([](transport_test::EchoDevice& d) { return d.disconnects; }) == session;
    }));
  }
}

TEST(PtyTransport, ClosedTransportRefusesIo) {
  ServedEcho served(Endpoint::kPty);
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  t->Close();
  std::uint8_t buffer[4];
  auto got = t->Read(buffer, kReply);
  ASSERT_FALSE(got);
  EXPECT_EQ(got.error().file, served.port());
  EXPECT_FALSE(WriteText(*t, "x"));
}

TEST(PtyTransport, AfterAnInjectedDisconnectThePortIsGone) {
  ServedEcho served(Endpoint::kPty);
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  served.With([](transport_test::EchoDevice& d) { d.drop = true; });
  BufferedReader reader(*t);
  ASSERT_FALSE(reader.ReadUntil("\n", kReply));
  auto write = WriteText(*t, "anyone?\n");
  ASSERT_FALSE(write);
  EXPECT_NE(write.error().message.find("disconnected"), std::string::npos);
  auto again = OpenTransport(served.port());
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, ErrorCode::kIo);
  EXPECT_EQ(again.error().file, served.port());
}

// A pty whose master nobody reads: the slave's buffers fill and the write must give up.
TEST(PtyTransport, WriteThatIsNeverTakenTimesOut) {
  termios raw{};
  ::cfmakeraw(&raw);
  int master = -1;
  int slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, &raw, nullptr), 0);
  char name[PATH_MAX] = {};
  ASSERT_EQ(::ttyname_r(slave, name, sizeof name), 0);
  const std::string port = std::string("tty:") + name;
  auto t = OpenTransport(port);
  ASSERT_TRUE(t) << t.error().ToString();
  const std::vector<std::uint8_t> big(1U << 20, 'w');
  const auto start = std::chrono::steady_clock::now();
  auto written = (*t)->Write(big, 100ms);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  ASSERT_FALSE(written);
  EXPECT_EQ(written.error().file, port);
  EXPECT_NE(written.error().message.find("write timed out after 100 ms"), std::string::npos)
      << written.error().message;
  EXPECT_GE(elapsed, 98ms);
  EXPECT_LT(elapsed, 500ms);
  (*t)->Close();
  ::close(slave);
  ::close(master);
}

}  // namespace
}  // namespace probecal::traverse
