// GrblController against the simulated Grbl, in memory and over a real pseudo-terminal: connect,
// home, moves to the exact step, stop and kill, configuration, refusals.
#include <gtest/gtest.h>

#include "grbl_driver_fixture.hpp"

namespace probecal::traverse::test {
namespace {

using grbl::MachineState;

TEST_P(GrblDriverTest, ConnectWakesResetsAndReadsTheSettings) {
  Start();
  auto connected = grbl_->Connect();
  ASSERT_TRUE(connected) << connected.error().ToString();
  EXPECT_EQ(grbl_->firmware_version(), "1.1h");
  EXPECT_EQ(grbl_->state(), GrblLinkState::kAlarm);  // $22=1: power-up alarm lock
  EXPECT_EQ(grbl_->steps_per_mm(0), 100.0);
  EXPECT_EQ(grbl_->settings().at(27), 0.5);
  EXPECT_EQ(grbl_->model(), "GRBL 1.1");
  auto status = grbl_->QueryStatus(1);
  ASSERT_TRUE(status) << status.error().ToString();
  EXPECT_FALSE(status->homed);
  EXPECT_FALSE(status->moving);
  EXPECT_EQ(status->fault_code, 0);
  if (memory_) {
    EXPECT_TRUE(memory_->written_.starts_with("\r\n\r\n\x18$$\n?"));
  }
}

TEST_P(GrblDriverTest, ConnectWithoutAutoResetSyncsWithASoftReset) {
  GrblDeviceOptions device = QuickDevice();
  device.reset_on_connect = false;  // the wake is answered by ok ok ok ok, no welcome
  Start(device);
  auto connected = grbl_->Connect();
  ASSERT_TRUE(connected) << connected.error().ToString();
  EXPECT_EQ(grbl_->state(), GrblLinkState::kAlarm);
  EXPECT_EQ(Snap().resets, 1);
}

TEST_P(GrblDriverTest, ConnectFailsClearlyWhenNothingAnswers) {
  Start();
  Inject(GrblFault::kNoReply);
  const auto started = std::chrono::steady_clock::now();
  auto connected = grbl_->Connect();
  ASSERT_FALSE(connected);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(3));
  ExpectNamesPort(connected.error());
  EXPECT_NE(connected.error().message.find("no reply to soft reset (0x18)"), std::string::npos);
  EXPECT_EQ(grbl_->state(), GrblLinkState::kDisconnected);
  EXPECT_FALSE(grbl_->QueryStatus(1));
}

TEST_P(GrblDriverTest, PowerUpLockIsUnlockedOnlyWhenAllowed) {
  Start();
  ASSERT_TRUE(grbl_->Connect());
  auto refused = grbl_->MoveRelative(1, 100);
  ASSERT_FALSE(refused);
  ExpectNamesPort(refused.error());
  EXPECT_NE(refused.error().message.find("alarm (power-up lock): Home() first"), std::string::npos);

  GrblControllerOptions options = QuickOptions();
  options.unlock_at_connect = true;
  TearDown();
  Start(QuickDevice(), options);
  ASSERT_TRUE(grbl_->Connect());
  EXPECT_EQ(grbl_->state(), GrblLinkState::kReady);
  ASSERT_TRUE(grbl_->MoveRelative(1, 100));  // relative moves need no reference
  auto rest = WaitForRest(1);
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->position_steps, 100);
  EXPECT_FALSE(rest->homed);
}

TEST_P(GrblDriverTest, NoAbsoluteMoveBeforeHoming) {
  GrblControllerOptions options = QuickOptions();
  options.unlock_at_connect = true;
  Start(QuickDevice(), options);
  ASSERT_TRUE(grbl_->Connect());
  auto refused = grbl_->MoveAbsolute(1, 100);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kInvalidArgument);
  ExpectNamesPort(refused.error());
  EXPECT_NE(refused.error().message.find("motor 1 (X) is not homed"), std::string::npos);
  clock_->SleepFor(std::chrono::seconds(1));
  EXPECT_EQ(Snap().machine_steps[0], 0.0);  // nothing was sent
  if (memory_) {
    EXPECT_EQ(memory_->written_.find("$J="), std::string::npos);
  }
}

TEST_P(GrblDriverTest, HomeHomesAllAxesThenMovesReachTheExactStep) {
  Start();
  ASSERT_TRUE(grbl_->Connect());
  ASSERT_TRUE(grbl_->Home(1));
  EXPECT_EQ(grbl_->state(), GrblLinkState::kHoming);
  auto homing = grbl_->QueryStatus(1);
  ASSERT_TRUE(homing);
  EXPECT_TRUE(homing->moving);
  EXPECT_FALSE(homing->homed);
  ASSERT_TRUE(grbl_->Home(2));  // joins the running cycle
  auto homed = WaitForRest(1);
  ASSERT_TRUE(homed) << homed.error().ToString();
  for (int motor : {1, 2, 3}) {
    auto s = grbl_->QueryStatus(motor);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->homed) << motor;
    EXPECT_EQ(s->position_steps, 0);
  }
  ASSERT_TRUE(grbl_->MoveAbsolute(1, 4321));
  auto moving = grbl_->QueryStatus(1);
  ASSERT_TRUE(moving);
  EXPECT_TRUE(moving->moving);
  auto at = WaitForRest(1);
  ASSERT_TRUE(at);
  EXPECT_EQ(at->position_steps, 4321);
  EXPECT_EQ(Snap().machine_steps[0], 4321.0);
  EXPECT_EQ(positions_->Get(1), 4321.0);  // the stage itself is there
  ASSERT_TRUE(grbl_->MoveRelative(2, -37));
  EXPECT_EQ(WaitForRest(2)->position_steps, -37);
  ASSERT_TRUE(grbl_->MoveRelative(1, -321));
  EXPECT_EQ(WaitForRest(1)->position_steps, 4000);
  ASSERT_TRUE(grbl_->MoveAbsolute(1, 4000));  // no motion
  EXPECT_EQ(WaitForRest(1)->position_steps, 4000);
  if (memory_) {
    EXPECT_NE(memory_->written_.find("$J=G53 G21 X43.210 F1200.000\n"), std::string::npos);
    EXPECT_NE(memory_->written_.find("$J=G91 G21 Y-0.370 F1200.000\n"), std::string::npos);
  }
}

TEST_P(GrblDriverTest, HomingEndsAtZeroAlsoWithGrblsDefaultOrigin) {
  GrblDeviceOptions device = QuickDevice();
  device.homing_force_set_origin = false;  // Grbl leaves MPos = -max travel + pull-off
  Start(device);
  ConnectAndHome();
  EXPECT_EQ(Snap().machine_steps[0], -9950.0);
  EXPECT_EQ(grbl_->QueryStatus(1)->position_steps, 0);
  ASSERT_TRUE(grbl_->MoveAbsolute(1, 1234));
  EXPECT_EQ(WaitForRest(1)->position_steps, 1234);
  EXPECT_EQ(Snap().machine_steps[0], -9950.0 + 1234.0);
  EXPECT_EQ(positions_->Get(1), 1234.0);  // the stage, in the homed frame
}

TEST_P(GrblDriverTest, StepsPerMmWithoutFiniteDecimalsStayExact) {
  GrblDeviceOptions device = QuickDevice();
  device.settings[100] = 88.889;
  Start(device);
  ConnectAndHome();
  for (std::int64_t target : {3001, 1, 2999, 777}) {
    ASSERT_TRUE(grbl_->MoveAbsolute(1, target));
    EXPECT_EQ(WaitForRest(1)->position_steps, target);
    EXPECT_EQ(Snap().machine_steps[0], static_cast<double>(target));
  }
  ASSERT_TRUE(grbl_->MoveRelative(1, 7));
  EXPECT_EQ(WaitForRest(1)->position_steps, 784);
}

TEST_P(GrblDriverTest, StopDuringAJogDeceleratesAndKeepsTheReference) {
  Start();
  ConnectAndHome();
  ASSERT_TRUE(grbl_->MoveAbsolute(1, 8000));
  clock_->SleepFor(std::chrono::seconds(1));
  ASSERT_TRUE(grbl_->QueryStatus(1)->moving);
  auto stopped = grbl_->Stop();
  ASSERT_TRUE(stopped) << stopped.error().ToString();
  EXPECT_EQ(grbl_->state(), GrblLinkState::kReady);
  auto rest = grbl_->QueryStatus(1);
  ASSERT_TRUE(rest);
  EXPECT_FALSE(rest->moving);
  EXPECT_TRUE(rest->homed);
  EXPECT_GT(rest->position_steps, 1000);
  EXPECT_LT(rest->position_steps, 8000);
  EXPECT_EQ(Snap().resets, 1);  // the Connect reset only: a jog needs none
  clock_->SleepFor(std::chrono::seconds(5));
  EXPECT_EQ(grbl_->QueryStatus(1)->position_steps, rest->position_steps);
  ASSERT_TRUE(grbl_->MoveAbsolute(1, 100));
  EXPECT_EQ(WaitForRest(1)->position_steps, 100);
  ASSERT_TRUE(grbl_->Stop());  // at rest: no hold, no reset
  EXPECT_EQ(Snap().resets, 1);
  EXPECT_EQ(Snap().state, MachineState::kIdle);
}

TEST_P(GrblDriverTest, StopDuringAGcodeMoveHoldsThenFlushesWithAReset) {
  Start();
  ConnectAndHome();
  WithDevice([&](GrblDevice& d) {  // a G-code move started by someone else
    const std::string line = "G90 G1 X30 F600\n";
    d.Receive({reinterpret_cast<const std::uint8_t*>(line.data()), line.size()}, clock_->Now());
  });
  clock_->SleepFor(std::chrono::seconds(1));
  auto running = grbl_->QueryStatus(1);
  ASSERT_TRUE(running) << running.error().ToString();
  EXPECT_TRUE(running->moving);
  ASSERT_TRUE(grbl_->Stop());
  const auto s = Snap();
  EXPECT_EQ(s.state, MachineState::kIdle);
  EXPECT_EQ(s.resets, 2);      // the flush
  EXPECT_EQ(s.last_alarm, 0);  // at Hold:0 a reset keeps the position
  auto rest = grbl_->QueryStatus(1);
  ASSERT_TRUE(rest);
  EXPECT_TRUE(rest->homed);
  EXPECT_EQ(rest->position_steps, static_cast<std::int64_t>(s.machine_steps[0]));
  EXPECT_LT(rest->position_steps, 3000);
}

TEST_P(GrblDriverTest, KillResetsAndUnhomesEveryMotor) {
  Start();
  ConnectAndHome();
  ASSERT_TRUE(grbl_->MoveRelative(1, 3000));
  clock_->SleepFor(std::chrono::milliseconds(500));
  ASSERT_TRUE(grbl_->Kill());
  EXPECT_EQ(grbl_->state(), GrblLinkState::kAlarm);
  for (int motor : {1, 2}) {
    auto s = grbl_->QueryStatus(motor);
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->homed);
    EXPECT_FALSE(s->moving);
    EXPECT_EQ(s->fault_code, 3);
    EXPECT_NE(s->fault_text.find(port_ + ": ALARM:3 reset while moving"), std::string::npos);
  }
  ASSERT_TRUE(grbl_->Unlock());             // the operator's explicit decision
  EXPECT_FALSE(grbl_->MoveAbsolute(1, 0));  // still no reference
  ASSERT_TRUE(grbl_->MoveRelative(1, -10));
  EXPECT_TRUE(WaitForRest(1));
}

TEST_P(GrblDriverTest, ConfigureSetsFeedAndWritesAccelerationAndHomingDirection) {
  Start();
  ASSERT_TRUE(grbl_->Connect());
  MotorSettings settings;
  settings.motor = 1;
  settings.speed_steps_s = 500.0;
  settings.accel_steps_s2 = 3000.0;
  settings.home = HomeDirection::kPositive;
  auto configured = grbl_->Configure(settings);
  ASSERT_TRUE(configured) << configured.error().ToString();
  double accel = 0.0, mask = 0.0;
  WithDevice([&](GrblDevice& d) { accel = d.Setting(120), mask = d.Setting(23); });
  EXPECT_EQ(accel, 30.0);
  EXPECT_EQ(mask, 6.0);  // X homes towards positive now
  settings.home = HomeDirection::kNegative;
  ASSERT_TRUE(grbl_->Configure(settings));
  ASSERT_TRUE(grbl_->Unlock());
  ASSERT_TRUE(grbl_->MoveRelative(1, 2000));
  if (memory_) {
    EXPECT_NE(memory_->written_.find("X20.000 F300.000"), std::string::npos);
  }
  clock_->SleepFor(std::chrono::seconds(2));  // 500 steps/s: not there yet
  auto moving = grbl_->QueryStatus(1);
  ASSERT_TRUE(moving);
  EXPECT_TRUE(moving->moving);
  EXPECT_LT(moving->position_steps, 1100);

  GrblControllerOptions options = QuickOptions();
  options.write_settings = false;
  TearDown();
  Start(QuickDevice(), options);
  ASSERT_TRUE(grbl_->Connect());
  auto refused = grbl_->Configure(settings);
  ASSERT_FALSE(refused);
  ExpectNamesPort(refused.error());
  EXPECT_NE(refused.error().message.find("write_settings is off"), std::string::npos);
}

TEST_P(GrblDriverTest, RefusesMotorsGrblDoesNotHave) {
  Start();
  ASSERT_TRUE(grbl_->Connect());
  for (int motor : {0, 4}) {
    auto s = grbl_->QueryStatus(motor);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
    ExpectNamesPort(s.error());
    EXPECT_FALSE(grbl_->MoveRelative(motor, 1));
    EXPECT_FALSE(grbl_->Home(motor));
  }
}

TEST_P(GrblDriverTest, RefusesAxesFinerThanTheReportsResolve) {
  GrblDeviceOptions device = QuickDevice();
  device.settings[101] = 1600.0;  // 0.000625 mm per step: '?' prints 0.001 mm
  Start(device);
  ASSERT_TRUE(grbl_->Connect());
  auto refused = grbl_->QueryStatus(2);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kUnsupported);
  ExpectNamesPort(refused.error());
  EXPECT_TRUE(grbl_->QueryStatus(1));
}

INSTANTIATE_TEST_SUITE_P(Links, GrblDriverTest, ::testing::Values(Link::kMemory, Link::kPty),
                         LinkName);

}  // namespace
}  // namespace probecal::traverse::test
