// VirtualClock: sleeps advance at once, quiescers run before time moves, and (issue-4 CI flake,
// "no complete block within 2500 ms (45 of 50 frames)") the clock does not move on while bytes
// a driver noted as sent have not reached the simulator behind that port.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "probecal/core/clock.hpp"

namespace probecal {
namespace {

using namespace std::chrono_literals;

TEST(VirtualClock, SleepAdvancesAtOnceAndStopIsHonoured) {
  VirtualClock clock;
  EXPECT_TRUE(clock.SleepFor(2s));
  EXPECT_EQ(clock.Now(), 2s);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_FALSE(clock.SleepFor(1s, stop.get_token()));
  EXPECT_EQ(clock.Now(), 2s);
}

TEST(VirtualClock, AdvanceWaitsUntilWhatWasSentIsReceived) {
  VirtualClock clock;
  clock.SetDeliveryWait(600s);  // far beyond any scheduling delay: only delivery releases it
  clock.TrackPort("tcp:127.0.0.1:1");
  clock.NoteSent("tcp:127.0.0.1:1", 5);
  std::atomic<bool> delivered{false};
  std::atomic<bool> quiesced_after_delivery{false};
  clock.AddQuiescer([&] { quiesced_after_delivery = delivered.load(); });
  std::jthread advancer([&] { clock.Advance(1s); });
  clock.NoteReceived("tcp:127.0.0.1:1", 3);  // not all of it yet
  EXPECT_EQ(clock.Now(), 0s);
  delivered = true;
  clock.NoteReceived("tcp:127.0.0.1:1", 2);
  advancer.join();
  EXPECT_TRUE(quiesced_after_delivery);
  EXPECT_EQ(clock.Now(), 1s);
}

TEST(VirtualClock, ForgottenBytesInFlightDoNotHoldTheClock) {
  VirtualClock clock;
  clock.SetDeliveryWait(600s);
  clock.TrackPort("tty:/dev/pts/9");
  clock.NoteSent("tty:/dev/pts/9", 7);
  clock.ForgetInFlight("tty:/dev/pts/9");  // the connection they were on is gone
  clock.Advance(1s);
  EXPECT_EQ(clock.Now(), 1s);
}

TEST(VirtualClock, UntrackedPortsAndCreditBeyondTheNotesDoNotCount) {
  VirtualClock clock;
  clock.SetDeliveryWait(600s);
  clock.NoteSent("tty:fake", 100);  // no simulator serves this port: nobody to wait for
  clock.Advance(1s);
  clock.TrackPort("tty:b");
  clock.NoteSent("tty:b", 2);
  clock.NoteReceived("tty:b", 10);  // more than noted (a connection forgotten meanwhile)
  clock.NoteSent("tty:b", 4);       // so these are still in flight
  std::jthread advancer([&] { clock.Advance(1s); });
  clock.NoteReceived("tty:b", 4);
  advancer.join();
  EXPECT_EQ(clock.Now(), 2s);
}

TEST(VirtualClock, AnUndeliveredByteHoldsTheClockOnlyForTheBoundedWait) {
  VirtualClock clock;
  clock.SetDeliveryWait(1ms);  // a simulator that never reads must not stop time for good
  clock.TrackPort("tty:c");
  clock.NoteSent("tty:c", 1);
  clock.Advance(1s);
  EXPECT_EQ(clock.Now(), 1s);
}

}  // namespace
}  // namespace probecal
