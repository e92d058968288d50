// What the tty: and tcp: transports and the pty and TCP device servers must do alike, run on
// both: round trips, timeouts within their bound, split arrival, raw bytes, disconnects from
// either end, devices driven by a virtual or a real clock, and a reader that does not read.
#include <gtest/gtest.h>

#include <chrono>
#include <numeric>

#include "served_echo.hpp"

namespace probecal::traverse {
namespace {

using namespace std::chrono_literals;
using transport_test::Endpoint;
using transport_test::kReply;
using transport_test::kSilence;
using transport_test::ServedEcho;
using transport_test::Text;
using transport_test::WriteText;
using SteadyTime = std::chrono::steady_clock;

class ServedDevice : public ::testing::TestWithParam<Endpoint> {};

Milliseconds ElapsedSince(SteadyTime::time_point start) {
  return std::chrono::duration_cast<Milliseconds>(SteadyTime::now() - start);
}

TEST_P(ServedDevice, RoundTrip) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  EXPECT_EQ(served.port().rfind(GetParam() == Endpoint::kPty ? "tty:/dev/" : "tcp:127.0.0.1:", 0),
            0U);
  auto t = served.Open();
  ASSERT_TRUE(t);
  EXPECT_EQ(t->port(), served.port());
  ASSERT_TRUE(WriteText(*t, "hello\r"));
  BufferedReader reader(*t);
  auto line = reader.ReadUntil("\r", kReply);
  ASSERT_TRUE(line) << line.error().ToString();
  EXPECT_EQ(*line, "hello");
  EXPECT_EQ(served.With([](transport_test::EchoDevice& d) { return d.received; }), "hello\r");
}

TEST_P(ServedDevice, AllByteValuesPassUnchanged) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  std::vector<std::uint8_t> all(256);
  std::iota(all.begin(), all.end(), std::uint8_t{0});  // includes CR, LF, XON/XOFF, ^C, ^D
  ASSERT_TRUE(t->Write(all, kReply));
  BufferedReader reader(*t);
  auto echoed = reader.ReadExactly(all.size(), kReply);
  ASSERT_TRUE(echoed) << echoed.error().ToString();
  EXPECT_EQ(*echoed, all);
}

TEST_P(ServedDevice, SilentDeviceReadReturnsZeroWithinTheTimeout) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  served.With([](transport_test::EchoDevice& d) { d.echo = false; });
  auto t = served.Open();
  ASSERT_TRUE(t);
  ASSERT_TRUE(WriteText(*t, "ignored\r"));
  std::uint8_t buffer[16];
  const auto start = SteadyTime::now();
  auto got = t->Read(buffer, kSilence);
  const auto elapsed = ElapsedSince(start);
  ASSERT_TRUE(got) << got.error().ToString();
  EXPECT_EQ(*got, 0U);
  EXPECT_GE(elapsed, kSilence - 2ms);
  EXPECT_LT(elapsed, kSilence + 400ms);
}

TEST_P(ServedDevice, ReadUntilTimeoutIsAnErrorNamingThePort) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  served.With([](transport_test::EchoDevice& d) { d.echo = false; });
  auto t = served.Open();
  ASSERT_TRUE(t);
  BufferedReader reader(*t);
  const auto start = SteadyTime::now();
  auto line = reader.ReadUntil("\r", kSilence);
  const auto elapsed = ElapsedSince(start);
  ASSERT_FALSE(line);
  EXPECT_EQ(line.error().code, ErrorCode::kIo);
  EXPECT_EQ(line.error().ToString(), served.port() + ": no reply within 100 ms");
  EXPECT_GE(elapsed, kSilence - 2ms);
  EXPECT_LT(elapsed, kSilence + 400ms);
}

TEST_P(ServedDevice, SplitArrivalIsJoinedAndTheRestKept) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  BufferedReader reader(*t);
  served.With([](transport_test::EchoDevice& d) { d.outbox = "hel"; });
  auto early = reader.ReadUntil("\r\n", 50ms);  // the terminator has not been sent yet
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().file, served.port());
  served.With([](transport_test::EchoDevice& d) { d.outbox = "lo\rnext\n"; });
  EXPECT_EQ(reader.ReadUntil("\r\n", kReply).value(), "hello");
  EXPECT_EQ(reader.ReadUntil("\r\n", kReply).value(), "next");
}

TEST_P(ServedDevice, DiscardInputDropsWhatArrived) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  served.With([](transport_test::EchoDevice& d) { d.outbox = "stale\r"; });
  std::uint8_t first = 0;
  ASSERT_EQ(t->Read(std::span(&first, 1), kReply).value(), 1U);  // so the rest is here too
  t->DiscardInput();
  served.With([](transport_test::EchoDevice& d) { d.outbox = "fresh\r"; });
  BufferedReader reader(*t);
  EXPECT_EQ(reader.ReadUntil("\r", kReply).value(), "fresh");
}

TEST_P(ServedDevice, InjectedDisconnectIsReportedToTheDriver) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  served.With([](transport_test::EchoDevice& d) { d.drop = true; });
  std::uint8_t buffer[16];
  const auto start = SteadyTime::now();
  auto got = t->Read(buffer, kReply);
  ASSERT_FALSE(got) << "read " << *got << " bytes";
  EXPECT_LT(ElapsedSince(start), kReply);  // noticed, not timed out
  EXPECT_EQ(got.error().code, ErrorCode::kIo);
  EXPECT_EQ(got.error().file, served.port());
  EXPECT_NE(got.error().message.find("disconnected"), std::string::npos) << got.error().message;
  EXPECT_GE(served.With([](transport_test::EchoDevice& d) { return d.disconnects; }), 1);
}

TEST_P(ServedDevice, StoppedServerIsADisconnectAndStopIsPrompt) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  const auto start = SteadyTime::now();
  served.server().Stop();
  EXPECT_LT(ElapsedSince(start), 100ms);
  served.server().Stop();  // idempotent
  BufferedReader reader(*t);
  auto line = reader.ReadUntil("\r", kReply);
  ASSERT_FALSE(line);
  EXPECT_EQ(line.error().code, ErrorCode::kIo);
  EXPECT_EQ(line.error().file, served.port());
  EXPECT_NE(line.error().message.find("disconnected"), std::string::npos) << line.error().message;
}

TEST_P(ServedDevice, ServerFollowsAVirtualClock) {
  auto clock = std::make_shared<VirtualClock>();
  ServedEcho served(GetParam(), clock);
  ASSERT_TRUE(served.ok()) << served.error();
  served.With([](transport_test::EchoDevice& d) { d.scheduled.emplace(10s, "tick\n"); });
  auto t = served.Open();
  ASSERT_TRUE(t);
  BufferedReader reader(*t);
  auto before = reader.ReadAvailable(50ms);  // virtual time stands still: nothing is due
  ASSERT_TRUE(before) << before.error().ToString();
  EXPECT_TRUE(before->empty());
  clock->Advance(10s);
  EXPECT_EQ(reader.ReadUntil("\n", kReply).value(), "tick");
}

TEST_P(ServedDevice, ServerWakesForTheNextEventOnARealClock) {
  auto clock = std::make_shared<SteadyClock>();
  ServedEcho served(GetParam(), clock);
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  const Nanoseconds due = clock->Now() + 20ms;
  served.With([&](transport_test::EchoDevice& d) { d.scheduled.emplace(due, "tock\n"); });
  BufferedReader reader(*t);
  EXPECT_EQ(reader.ReadUntil("\n", kReply).value(), "tock");
  EXPECT_GE(clock->Now(), due);
}

TEST_P(ServedDevice, ReaderThatDoesNotReadBlocksNeitherDeviceNorStop) {
  ServedEcho served(GetParam());
  ASSERT_TRUE(served.ok()) << served.error();
  auto t = served.Open();
  ASSERT_TRUE(t);
  served.With([](transport_test::EchoDevice& d) { d.stream_per_poll = 1U << 20; });
  // Far more than any kernel buffer holds: the serving loop keeps turning while output is stuck.
  EXPECT_TRUE(transport_test::WaitUntil([&] {
    return served.With([](transport_test::EchoDevice& d) { return d.streamed; }) >= (64U << 20);
  }));
  for (int i = 0; i < 20; ++i) {
    const auto start = SteadyTime::now();
    served.With([](transport_test::EchoDevice& d) { d.outbox += "more"; });
    EXPECT_LT(ElapsedSince(start), 100ms);
  }
  const auto start = SteadyTime::now();
  served.server().Stop();
  EXPECT_LT(ElapsedSince(start), 100ms);
}

INSTANTIATE_TEST_SUITE_P(Endpoints, ServedDevice, ::testing::Values(Endpoint::kPty, Endpoint::kTcp),
                         [](const ::testing::TestParamInfo<Endpoint>& p) {
                           return transport_test::EndpointName(p.param);
                         });

}  // namespace
}  // namespace probecal::traverse
