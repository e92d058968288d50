// The six injected faults of the simulated Grbl, each during a move: the driver gives one clear
// error naming the port within a bounded time (clock and real), and clears "homed" where the
// position is lost. Runs in memory and over a real pseudo-terminal.
#include <gtest/gtest.h>

#include "grbl_driver_fixture.hpp"

namespace probecal::traverse::test {
namespace {

class GrblFaultTest : public GrblDriverTest {
 protected:
  // Homes, starts a long jog on X, lets it run, injects the fault.
  void MoveThenInject(GrblFault fault) {
    Start();
    ConnectAndHome();
    ASSERT_TRUE(grbl_->MoveAbsolute(1, 6000));
    clock_->SleepFor(std::chrono::milliseconds(300));
    ASSERT_TRUE(grbl_->QueryStatus(1)->moving);
    Inject(fault);
    started_ = clock_->Now();
    real_started_ = std::chrono::steady_clock::now();
  }
  // Polls until an error or a fault shows; at most 5 s of clock time.
  Result<MotorStatus> PollUntilReported() {
    Result<MotorStatus> status = grbl_->QueryStatus(1);
    while (status && status->fault_code == 0 &&
           clock_->Now() - started_ < std::chrono::seconds(5)) {
      clock_->SleepFor(std::chrono::milliseconds(50));
      status = grbl_->QueryStatus(1);
    }
    EXPECT_LT(std::chrono::steady_clock::now() - real_started_, std::chrono::seconds(3));
    return status;
  }
  void ExpectError(const Result<MotorStatus>& status, std::string_view text) {
    ASSERT_FALSE(status) << "no error, fault_code " << status->fault_code;
    ExpectNamesPort(status.error());
    EXPECT_NE(status.error().message.find(text), std::string::npos) << status.error().ToString();
  }
  void ExpectFault(const Result<MotorStatus>& status, int code, std::string_view text) {
    ASSERT_TRUE(status) << status.error().ToString();
    EXPECT_EQ(status->fault_code, code);
    EXPECT_TRUE(status->fault_text.starts_with(port_ + ": ")) << status->fault_text;
    EXPECT_NE(status->fault_text.find(text), std::string::npos) << status->fault_text;
    EXPECT_FALSE(status->moving);
  }
  bool AnyHomed() {
    bool homed = false;
    for (int motor : {1, 2, 3}) {
      auto s = grbl_->QueryStatus(motor);
      homed = homed || (s && s->homed);
    }
    return homed;
  }

  Nanoseconds started_{0};
  std::chrono::steady_clock::time_point real_started_;
};

TEST_P(GrblFaultTest, NoReply) {
  MoveThenInject(GrblFault::kNoReply);
  const auto status = PollUntilReported();
  ExpectError(status, "no reply to '?' within 300 ms");
  EXPECT_EQ(status.error().code, ErrorCode::kIo);
  WithDevice([](GrblDevice& d) { d.ClearFaults(); });
  auto later = grbl_->QueryStatus(1);  // the link recovers; the reference does not
  ASSERT_TRUE(later) << later.error().ToString();
  EXPECT_FALSE(later->homed);
}

TEST_P(GrblFaultTest, GarbageBytes) {
  MoveThenInject(GrblFault::kGarbage);
  const auto status = PollUntilReported();
  ExpectError(status, "unintelligible reply to '?'");
  EXPECT_EQ(status.error().code, ErrorCode::kParse);
  EXPECT_NE(status.error().message.find("\\xF8\\x1B~"), std::string::npos);
  WithDevice([](GrblDevice& d) { d.ClearFaults(); });
  EXPECT_FALSE(AnyHomed());
}

TEST_P(GrblFaultTest, Disconnect) {
  MoveThenInject(GrblFault::kDisconnect);
  const auto status = PollUntilReported();
  ExpectError(status, "disconnected");
  EXPECT_EQ(grbl_->state(), GrblLinkState::kDisconnected);
  auto again = grbl_->QueryStatus(1);
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("not connected"), std::string::npos);
  ExpectNamesPort(again.error());
}

TEST_P(GrblFaultTest, LimitTrip) {
  MoveThenInject(GrblFault::kLimitTrip);
  const auto status = PollUntilReported();
  ExpectFault(status, 1, "ALARM:1 hard limit (position lost) [MSG:Reset to continue]");
  EXPECT_FALSE(status->homed);
  EXPECT_TRUE(status->limit_positive);  // X was moving towards positive
  EXPECT_EQ(grbl_->state(), GrblLinkState::kResetRequired);
  auto refused = grbl_->MoveRelative(1, -100);
  ASSERT_FALSE(refused);
  ExpectNamesPort(refused.error());
  EXPECT_NE(refused.error().message.find("ALARM:1"), std::string::npos);
  // Homing resets Grbl first and clears the alarm.
  ASSERT_TRUE(grbl_->Home(1));
  auto homed = WaitForRest(1);
  ASSERT_TRUE(homed) << homed.error().ToString();
  EXPECT_TRUE(homed->homed);
  EXPECT_EQ(homed->fault_code, 0);
}

TEST_P(GrblFaultTest, HardLimitSwitchReachedByAMove) {
  Start();
  ConnectAndHome();
  ASSERT_TRUE(grbl_->MoveRelative(2, -200));  // the Y switch is 50 steps below 0
  const auto status = WaitForRest(2);
  ExpectFault(status, 1, "ALARM:1 hard limit");
  EXPECT_TRUE(status->limit_negative);
  EXPECT_FALSE(status->homed);
}

TEST_P(GrblFaultTest, Stall) {
  MoveThenInject(GrblFault::kStall);
  const auto status = PollUntilReported();
  ExpectError(status, "motion stalled: Grbl reports Jog but the position has not changed");
  EXPECT_LE(clock_->Now() - started_, std::chrono::milliseconds(1200));
  EXPECT_FALSE(AnyHomed());
  const auto s = Snap();
  EXPECT_EQ(s.state, grbl::MachineState::kAlarm);  // the driver reset the frozen controller
  EXPECT_EQ(s.last_alarm, 3);
}

TEST_P(GrblFaultTest, EmergencyStop) {
  MoveThenInject(GrblFault::kEStop);
  const auto status = PollUntilReported();
  ExpectFault(status, 3, "ALARM:3 reset while moving; the controller reset (position lost)");
  EXPECT_FALSE(AnyHomed());
  auto refused = grbl_->MoveAbsolute(1, 0);
  ASSERT_FALSE(refused);
  ExpectNamesPort(refused.error());
}

TEST_P(GrblFaultTest, HomingWithoutASwitchReportsAlarm9) {
  GrblDeviceOptions device = QuickDevice();
  device.axes[1].switch_negative_mm.reset();
  Start(device);
  ASSERT_TRUE(grbl_->Connect());
  ASSERT_TRUE(grbl_->Home(1));
  const auto status = WaitForRest(1);  // 1.5 x 100 mm at 1000 mm/min: 9 s
  ExpectFault(status, 9, "ALARM:9 switch not found");
  EXPECT_FALSE(status->homed);
  EXPECT_EQ(grbl_->state(), GrblLinkState::kAlarm);
}

TEST_P(GrblFaultTest, HomingThatNeverEndsTimesOut) {
  GrblControllerOptions options = QuickOptions();
  options.homing_timeout = std::chrono::seconds(2);
  Start(QuickDevice(), options);
  ASSERT_TRUE(grbl_->Connect());
  ASSERT_TRUE(grbl_->Home(1));
  Inject(GrblFault::kStall);  // the cycle freezes: no ok ever
  Result<MotorStatus> status = grbl_->QueryStatus(1);
  for (int i = 0; i < 100 && status && status->moving; ++i) {
    clock_->SleepFor(std::chrono::milliseconds(100));
    status = grbl_->QueryStatus(1);
  }
  ExpectError(status, "homing did not finish within 2");
  EXPECT_EQ(Snap().last_alarm, 6);  // the driver reset the cycle
  EXPECT_FALSE(AnyHomed());
}

// Issue 23: an emergency stop (Kill: soft reset) during the homing cycle leaves GRBL in
// ALARM:6; the next Home is the way out and must not fail on that old alarm.
TEST_P(GrblFaultTest, HomeAfterAKillDuringHomingSucceeds) {
  Start();
  ASSERT_TRUE(grbl_->Connect());
  ASSERT_TRUE(grbl_->Home(1));
  clock_->SleepFor(std::chrono::milliseconds(300));
  ASSERT_TRUE(grbl_->QueryStatus(1)->moving);
  ASSERT_TRUE(grbl_->Kill());
  EXPECT_FALSE(AnyHomed());
  EXPECT_EQ(Snap().last_alarm, 6);
  ASSERT_TRUE(grbl_->Home(1));
  // Every poll of the new cycle is clean (the axis layer stops at the first fault it sees).
  Result<MotorStatus> status = grbl_->QueryStatus(1);
  for (int i = 0; i < 600 && status && status->moving; ++i) {
    EXPECT_EQ(status->fault_code, 0) << status->fault_text;
    clock_->SleepFor(std::chrono::milliseconds(100));
    status = grbl_->QueryStatus(1);
  }
  ASSERT_TRUE(status) << status.error().ToString();
  EXPECT_EQ(status->fault_code, 0) << status->fault_text;
  EXPECT_TRUE(status->homed);
}

INSTANTIATE_TEST_SUITE_P(Links, GrblFaultTest, ::testing::Values(Link::kMemory, Link::kPty),
                         LinkName);

}  // namespace
}  // namespace probecal::traverse::test
