// core's Clock implementations as the servers and drivers use them: virtual sleeps advance at
// once, a stop_token ends a real sleep promptly, WaitForAdvance wakes on Advance or times out.
#include "probecal/core/clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace probecal {
namespace {

using namespace std::chrono_literals;
using SteadyTime = std::chrono::steady_clock;

TEST(VirtualClock, SleepForAdvancesAtOnce) {
  VirtualClock clock(5s);
  EXPECT_TRUE(clock.IsVirtual());
  EXPECT_EQ(clock.Now(), 5s);
  const auto start = SteadyTime::now();
  EXPECT_TRUE(clock.SleepFor(3600s));
  EXPECT_LT(SteadyTime::now() - start, 100ms);
  EXPECT_EQ(clock.Now(), 3605s);
  clock.Advance(250ms);
  EXPECT_EQ(clock.Now(), 3605250ms);
  EXPECT_TRUE(clock.SleepFor(-1s));  // no going back
  EXPECT_EQ(clock.Now(), 3605250ms);
}

TEST(VirtualClock, SleepWithAStopRequestedDoesNotAdvance) {
  VirtualClock clock;
  std::stop_source stop;
  stop.request_stop();
  EXPECT_FALSE(clock.SleepFor(1s, stop.get_token()));
  EXPECT_EQ(clock.Now(), 0s);
}

TEST(VirtualClock, WaitForAdvanceWakesWhenAnotherThreadAdvances) {
  VirtualClock clock;
  std::jthread advancer([&] { clock.Advance(2s); });
  const auto start = SteadyTime::now();
  EXPECT_EQ(clock.WaitForAdvance(0s, 5000ms), 2s);
  EXPECT_LT(SteadyTime::now() - start, 2000ms);
}

TEST(VirtualClock, WaitForAdvanceReturnsAtOnceWhenAlreadyPast) {
  VirtualClock clock(10s);
  const auto start = SteadyTime::now();
  EXPECT_EQ(clock.WaitForAdvance(9s, 5000ms), 10s);
  EXPECT_LT(SteadyTime::now() - start, 100ms);
}

TEST(VirtualClock, WaitForAdvanceTimesOutWithoutAdvance) {
  VirtualClock clock(1s);
  const auto start = SteadyTime::now();
  EXPECT_EQ(clock.WaitForAdvance(1s, 20ms), 1s);
  const auto elapsed = SteadyTime::now() - start;
  EXPECT_GE(elapsed, 19ms);
  EXPECT_LT(elapsed, 500ms);
}

TEST(SteadyClock, SleepsAndIsMonotonic) {
  SteadyClock clock;
  EXPECT_FALSE(clock.IsVirtual());
  const Nanoseconds before = clock.Now();
  EXPECT_TRUE(clock.SleepFor(5ms));
  EXPECT_GE(clock.Now() - before, 5ms);
}

TEST(SteadyClock, StopTokenCancelsASleepPromptly) {
  SteadyClock clock;
  std::stop_source stop;
  const auto start = SteadyTime::now();
  std::jthread canceller([&] { stop.request_stop(); });
  EXPECT_FALSE(clock.SleepFor(30s, stop.get_token()));
  EXPECT_LT(SteadyTime::now() - start, 2s);
}

TEST(SteadyClock, StopRequestedBeforeTheSleepReturnsFalse) {
  SteadyClock clock;
  std::stop_source stop;
  stop.request_stop();
  EXPECT_FALSE(clock.SleepFor(30s, stop.get_token()));
  EXPECT_FALSE(clock.SleepFor(0s, stop.get_token()));
}

}  // namespace
}  // namespace probecal
