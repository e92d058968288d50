// tcp: against the TCP device server and against bare sockets: one client at a time, refused
// and timed-out connects, a port already taken, and a write the peer never reads.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>

#include "probecal/traverse/transport_options.hpp"
#include "served_echo.hpp"

namespace probecal::traverse {
namespace {

using namespace std::chrono_literals;
using transport_test::EchoDevice;
using transport_test::Endpoint;
using transport_test::kReply;
using transport_test::kSilence;
using transport_test::ServedEcho;
using transport_test::WaitUntil;
using transport_test::WriteText;

// A loopback listener that never accepts (backlog 0) or accepts and never reads.
class BareListener {
 public:
  explicit BareListener(int backlog) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&address), length) == 0 &&
          ::listen(fd_, backlog) == 0 &&
          ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) == 0;
    port_ = "tcp:127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  }
  ~BareListener() {
    if (accepted_ >= 0) ::close(accepted_);
    if (fd_ >= 0) ::close(fd_);
  }
  BareListener(const BareListener&) = delete;
  BareListener& operator=(const BareListener&) = delete;
  bool Accept() { return (accepted_ = ::accept(fd_, nullptr, nullptr)) >= 0; }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] const std::string& port() const { return port_; }

 private:
  int fd_ = -1;
  int accepted_ = -1;
  bool ok_ = false;
  std::string port_;
};

TEST(TcpTransport, ClientsAreServedOneAfterTheOther) {
  ServedEcho served(Endpoint::kTcp);
  ASSERT_TRUE(served.ok()) << served.error();
  auto first = served.Open();
  auto second = served.Open();  // connects (listen backlog) but waits for its turn
  ASSERT_TRUE(first && second);
  ASSERT_TRUE(WriteText(*first, "one\n"));
  BufferedReader first_reader(*first);
  EXPECT_EQ(first_reader.ReadUntil("\n", kReply).value(), "one");
  ASSERT_TRUE(WriteText(*second, "two\n"));
  BufferedReader second_reader(*second);
  EXPECT_FALSE(second_reader.ReadUntil("\n", kSilence));  // not served yet
  first->Close();
  EXPECT_EQ(second_reader.ReadUntil("\n", kReply).value(), "two");
  EXPECT_EQ(served.With([](EchoDevice& d) { return d.disconnects; }), 1);
}

TEST(TcpTransport, ServerAcceptsAgainAfterAnInjectedDisconnect) {
  ServedEcho served(Endpoint::kTcp);
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  served.With([](EchoDevice& d) { d.drop = true; });
  BufferedReader reader(*t);
  auto dropped = reader.ReadUntil("\n", kReply);
  ASSERT_FALSE(dropped);
  EXPECT_NE(dropped.error().message.find("disconnected"), std::string::npos);
  served.With([](EchoDevice& d) { d.drop = false; });
  auto again = served.Open();
  ASSERT_TRUE(again);
  ASSERT_TRUE(WriteText(*again, "back\n"));
  BufferedReader again_reader(*again);
  EXPECT_EQ(again_reader.ReadUntil("\n", kReply).value(), "back");
}

TEST(TcpTransport, ConnectAfterStopIsRefusedNamingThePort) {
  ServedEcho served(Endpoint::kTcp);
  ASSERT_TRUE(served.ok()) << served.error();
  served.server().Stop();
  auto refused = OpenTransport(served.port());
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kIo);
  EXPECT_EQ(refused.error().ToString(), served.port() + ": connection refused (is the device on?)");
}

TEST(TcpTransport, ServingOnAPortInUseFails) {
  ServedEcho served(Endpoint::kTcp);
  ASSERT_TRUE(served.ok()) << served.error();
  const auto number =
      static_cast<std::uint16_t>(std::stoi(served.port().substr(served.port().rfind(':') + 1)));
  auto clash = ServeOnTcp(std::make_shared<EchoDevice>(), std::make_shared<VirtualClock>(), number);
  ASSERT_FALSE(clash);
  EXPECT_EQ(clash.error().file, served.port());
  EXPECT_NE(clash.error().message.find("cannot listen"), std::string::npos);
}

TEST(TcpTransport, ConnectTimesOutWithinTheOption) {
  BareListener listener(0);
  ASSERT_TRUE(listener.ok());
  const TransportOptions options{.connect_timeout = 100ms};
  auto queued = OpenTransport(listener.port(), {}, options);  // fills the accept queue
  ASSERT_TRUE(queued) << queued.error().ToString();
  const auto start = std::chrono::steady_clock::now();
  auto late = OpenTransport(listener.port(), {}, options);  // its SYN is dropped
  const auto elapsed = std::chrono::steady_clock::now() - start;
  ASSERT_FALSE(late);
  EXPECT_EQ(late.error().ToString(), listener.port() + ": connect timed out after 100 ms");
  EXPECT_GE(elapsed, 98ms);
  EXPECT_LT(elapsed, 500ms);
}

TEST(TcpTransport, WriteThePeerNeverReadsTimesOut) {
  BareListener listener(1);
  ASSERT_TRUE(listener.ok());
  auto t = OpenTransport(listener.port());
  ASSERT_TRUE(t) << t.error().ToString();
  ASSERT_TRUE(listener.Accept());
  const std::vector<std::uint8_t> big(64U << 20, 'w');  // more than both socket buffers
  const auto start = std::chrono::steady_clock::now();
  auto written = (*t)->Write(big, 100ms);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  ASSERT_FALSE(written);
  EXPECT_NE(written.error().message.find("write timed out after 100 ms"), std::string::npos)
      << written.error().message;
  EXPECT_GE(elapsed, 98ms);
  EXPECT_LT(elapsed, 500ms);
}

TEST(TcpTransport, BracketedIpv6HostIsParsed) {
  auto opened = OpenTransport("tcp:[::1]:1", {}, TransportOptions{.connect_timeout = 200ms});
  if (opened) GTEST_SKIP() << "something listens on [::1]:1";
  EXPECT_EQ(opened.error().code, ErrorCode::kIo);  // refused or no IPv6, not a syntax error
  EXPECT_EQ(opened.error().file, "tcp:[::1]:1");
}

}  // namespace
}  // namespace probecal::traverse
