// VXM driver against the simulated controller: connect, home, absolute and relative moves to the
// exact step, Stop and Kill, refusals, and the six injected faults (each one clear error naming
// the port, homed cleared where the position is lost). Runs over every link of vxm_link.hpp.
#include <gtest/gtest.h>

#include <chrono>

#include "vxm_link.hpp"

namespace probecal::traverse::vxm_test {
namespace {

using std::chrono::milliseconds;

// Real time one faulty exchange may take: reply timeout plus resynchronisation, with margin.
constexpr auto kFaultBound = std::chrono::seconds(3);

template <class F>
auto Timed(F&& f, std::chrono::steady_clock::duration& took) {
  const auto start = std::chrono::steady_clock::now();
  auto result = f();
  took = std::chrono::steady_clock::now() - start;
  return result;
}

TEST_P(VxmDriverTest, ConnectsAndReportsAnUnhomedStage) {
  Start();
  EXPECT_EQ(driver_->phase(), VxmController::Phase::kIdle);
  EXPECT_EQ(driver_->model(), "Velmex VXM");
  EXPECT_EQ(driver_->port(), link_.port);
  auto status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_EQ(status->position_steps, 0);  // power-on register
  EXPECT_FALSE(status->homed);
  EXPECT_FALSE(status->moving);
  EXPECT_FALSE(status->limit_negative || status->limit_positive);
}

TEST_P(VxmDriverTest, HomesThenMovesToTheExactStep) {
  Start();
  HomeMotor(1);
  auto status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->position_steps, 0);
  EXPECT_TRUE(status->limit_negative);
  EXPECT_DOUBLE_EQ(device_->PhysicalSteps(1), 0.0);  // on the switch
  ASSERT_TRUE(driver_->MoveAbsolute(1, 400).has_value());
  status = WaitIdle(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_EQ(status->position_steps, 400);
  EXPECT_TRUE(status->homed);
  EXPECT_FALSE(status->limit_negative);
  ASSERT_TRUE(driver_->MoveRelative(1, -150).has_value());
  status = WaitIdle(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_EQ(status->position_steps, 250);
  EXPECT_DOUBLE_EQ(device_->PhysicalSteps(1), 250.0);
  ASSERT_TRUE(driver_->MoveRelative(1, 0).has_value());  // nothing to do
  EXPECT_FALSE(driver_->QueryStatus(1)->moving);
  // The other motor is untouched and still unhomed.
  status = driver_->QueryStatus(2);
  ASSERT_TRUE(status.has_value());
  EXPECT_FALSE(status->homed);
  EXPECT_DOUBLE_EQ(device_->PhysicalSteps(2), 800.0);
}

TEST_P(VxmDriverTest, MoveTakesTheTrapezoidTime) {
  Start();
  HomeMotor(1);
  const Nanoseconds start = clock_->Now();
  ASSERT_TRUE(driver_->MoveAbsolute(1, 400).has_value());  // S2000, A5: 0.3 s
  auto status = WaitIdle(1);
  ASSERT_TRUE(status.has_value());
  const double took = ToSeconds(clock_->Now() - start);
  EXPECT_GE(took, 0.3);
  EXPECT_LT(took, 0.3 + 0.021);  // first poll after the end
}

TEST_P(VxmDriverTest, RefusesAbsoluteMovesBeforeHoming) {
  Start();
  auto refused = driver_->MoveAbsolute(1, 100);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error().code, ErrorCode::kInvalidArgument);
  ExpectNamesPort(refused.error());
  EXPECT_NE(refused.error().message.find("not homed"), std::string::npos);
  clock_->Advance(std::chrono::seconds(1));
  auto status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value());
  EXPECT_FALSE(status->moving);
  EXPECT_DOUBLE_EQ(device_->PhysicalSteps(1), 1500.0);  // nothing moved
  // Relative moves need no reference.
  ASSERT_TRUE(driver_->MoveRelative(1, 300).has_value());
  status = WaitIdle(1);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->position_steps, 300);
  EXPECT_FALSE(status->homed);
}

TEST_P(VxmDriverTest, StopDeceleratesDuringAMove) {
  Start();
  HomeMotor(1);
  ASSERT_TRUE(driver_->MoveAbsolute(1, 5000).has_value());
  clock_->Advance(milliseconds(1000));  // 100 steps accelerating + 0.9 s at 2000 steps/s
  auto status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->moving);
  EXPECT_EQ(status->position_steps, 1900);
  ASSERT_TRUE(driver_->Stop().has_value());
  EXPECT_EQ(driver_->phase(), VxmController::Phase::kStopping);
  status = WaitIdle(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_FALSE(status->moving);
  EXPECT_EQ(status->position_steps, 2000);  // + v^2 / 2a = 100 steps of braking
  EXPECT_TRUE(status->homed);               // a decelerated stop keeps the count
  EXPECT_EQ(driver_->phase(), VxmController::Phase::kIdle);
}

TEST_P(VxmDriverTest, KillStopsAtOnceAndUnhomes) {
  Start();
  HomeMotor(1);
  ASSERT_TRUE(driver_->MoveAbsolute(1, 5000).has_value());
  clock_->Advance(milliseconds(500));
  ASSERT_TRUE(driver_->Kill().has_value());
  auto status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value());
  EXPECT_FALSE(status->moving);
  EXPECT_EQ(status->position_steps, 900);
  EXPECT_FALSE(status->homed);
  EXPECT_FALSE(driver_->MoveAbsolute(1, 0).has_value());
}

TEST_P(VxmDriverTest, RefusesANewMoveWhileBusy) {
  Start();
  ASSERT_TRUE(driver_->MoveRelative(1, 2000).has_value());
  auto refused = driver_->MoveRelative(2, 10);
  ASSERT_FALSE(refused.has_value());
  ExpectNamesPort(refused.error());
  EXPECT_NE(refused.error().message.find("busy"), std::string::npos);
  auto other = driver_->QueryStatus(2);
  ASSERT_TRUE(other.has_value());
  EXPECT_FALSE(other->moving);  // the program moves motor 1 only
  ASSERT_TRUE(WaitIdle(1).has_value());
  ASSERT_TRUE(driver_->MoveRelative(2, 10).has_value());  // idle again: accepted
}

TEST_P(VxmDriverTest, BadArgumentsAreRefusedWithoutIo) {
  Start();
  const std::string before = link_.fake ? link_.fake->sent : "";
  EXPECT_FALSE(driver_->Configure({3, 2000.0, 8000.0, HomeDirection::kNegative}).has_value());
  EXPECT_FALSE(driver_->Configure({1, 7000.0, 8000.0, HomeDirection::kNegative}).has_value());
  EXPECT_FALSE(driver_->Configure({1, 2000.0, 1.0e6, HomeDirection::kNegative}).has_value());
  EXPECT_FALSE(driver_->QueryStatus(0).has_value());
  auto too_far = driver_->MoveRelative(1, 10'000'000);
  ASSERT_FALSE(too_far.has_value());
  EXPECT_EQ(too_far.error().code, ErrorCode::kInvalidArgument);
  ExpectNamesPort(too_far.error());
  EXPECT_FALSE(driver_->Home(5).has_value());
  if (link_.fake) {
    EXPECT_EQ(link_.fake->sent, before);
  }
  EXPECT_FALSE(device_->running());
}

TEST_P(VxmDriverTest, HomesTowardsThePositiveSwitch) {
  Start();
  ASSERT_TRUE(driver_->Configure({2, 2000.0, 20000.0, HomeDirection::kPositive}).has_value());
  HomeMotor(2);
  auto status = driver_->QueryStatus(2);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->limit_positive);
  EXPECT_EQ(status->position_steps, 0);
  EXPECT_DOUBLE_EQ(device_->PhysicalSteps(2), 6000.0);
  ASSERT_TRUE(driver_->MoveAbsolute(2, -1000).has_value());
  status = WaitIdle(2);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->position_steps, -1000);
}

TEST_P(VxmDriverTest, MovingIntoTheSwitchIsALimitHit) {
  Start();
  HomeMotor(1);
  ASSERT_TRUE(driver_->MoveAbsolute(1, 200).has_value());
  ASSERT_TRUE(WaitIdle(1).has_value());
  ASSERT_TRUE(driver_->MoveRelative(1, -500).has_value());  // the switch is 200 steps away
  auto status = WaitIdle(1);
  ASSERT_FALSE(status.has_value());
  ExpectNamesPort(status.error());
  EXPECT_NE(status.error().message.find("limit switch"), std::string::npos);
  status = driver_->QueryStatus(1);  // reported once; the state stays visible
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_FALSE(status->homed);
  EXPECT_TRUE(status->limit_negative);
  EXPECT_EQ(status->position_steps, 0);  // stopped on the home switch, 200 steps short
}

// ---- injected faults --------------------------------------------------------------------------

TEST_P(VxmDriverTest, FaultNoReply) {
  Start();
  HomeMotor(1);
  ASSERT_TRUE(driver_->MoveAbsolute(1, 3000).has_value());
  WithDevice([](VxmDevice& d) { d.SetNoReply(true); });
  std::chrono::steady_clock::duration took{};
  auto status = Timed([&] { return driver_->QueryStatus(1); }, took);
  ASSERT_FALSE(status.has_value());
  ExpectNamesPort(status.error());
  EXPECT_NE(status.error().message.find("no reply to 'V' within"), std::string::npos)
      << status.error().message;
  EXPECT_LT(took, kFaultBound);
  WithDevice([](VxmDevice& d) { d.ClearFaults(); });
  clock_->Advance(std::chrono::seconds(5));
  status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_FALSE(status->homed);              // the count can no longer be trusted
  EXPECT_EQ(status->position_steps, 3000);  // the motor went on moving
}

TEST_P(VxmDriverTest, FaultGarbage) {
  Start();
  HomeMotor(1);
  WithDevice([](VxmDevice& d) { d.InjectGarbage(); });
  std::chrono::steady_clock::duration took{};
  auto status = Timed([&] { return driver_->QueryStatus(1); }, took);
  ASSERT_FALSE(status.has_value());
  ExpectNamesPort(status.error());
  EXPECT_EQ(status.error().code, ErrorCode::kParse);
  EXPECT_NE(status.error().message.find("bad reply to 'V': \"\\x"), std::string::npos)
      << status.error().message;
  EXPECT_LT(took, kFaultBound);
  status = driver_->QueryStatus(1);  // resynchronised: the next exchange is clean
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_FALSE(status->homed);
}

TEST_P(VxmDriverTest, FaultDisconnect) {
  Start();
  HomeMotor(1);
  WithDevice([](VxmDevice& d) { d.InjectDisconnect(); });
  std::chrono::steady_clock::duration took{};
  auto status = Timed(
      [&] {
        // The server may need a moment to drop the line; each attempt is bounded.
        Result<MotorStatus> s = driver_->QueryStatus(1);
        for (int i = 0; i < 20 && s; ++i) s = driver_->QueryStatus(1);
        return s;
      },
      took);
  ASSERT_FALSE(status.has_value());
  ExpectNamesPort(status.error());
  EXPECT_EQ(status.error().code, ErrorCode::kIo);
  EXPECT_NE(status.error().message.find("disconnected"), std::string::npos)
      << status.error().message;
  EXPECT_LT(took, kFaultBound);
  EXPECT_FALSE(driver_->MoveAbsolute(1, 10).has_value());  // unhomed now
}

TEST_P(VxmDriverTest, FaultLimitTrip) {
  Start();
  HomeMotor(1);
  ASSERT_TRUE(driver_->MoveAbsolute(1, 3000).has_value());
  clock_->Advance(milliseconds(500));
  ASSERT_TRUE(driver_->QueryStatus(1)->moving);
  WithDevice([](VxmDevice& d) { d.TripLimit(1, true); });
  clock_->Advance(milliseconds(20));
  auto status = WaitIdle(1, 10);
  ASSERT_FALSE(status.has_value());
  ExpectNamesPort(status.error());
  EXPECT_NE(status.error().message.find("limit switch"), std::string::npos)
      << status.error().message;
  status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_FALSE(status->moving);
  EXPECT_FALSE(status->homed);
  EXPECT_TRUE(status->limit_positive);
  EXPECT_LT(status->position_steps, 3000);
}

TEST_P(VxmDriverTest, FaultStallShowsBusyWithAFrozenPosition) {
  Start();
  HomeMotor(1);
  ASSERT_TRUE(driver_->MoveAbsolute(1, 3000).has_value());
  clock_->Advance(milliseconds(500));
  WithDevice([](VxmDevice& d) { d.Stall(1); });
  clock_->Advance(milliseconds(20));
  auto first = driver_->QueryStatus(1);
  ASSERT_TRUE(first.has_value()) << first.error().ToString();
  clock_->Advance(std::chrono::seconds(30));  // far longer than the move needs
  auto later = driver_->QueryStatus(1);
  ASSERT_TRUE(later.has_value()) << later.error().ToString();
  EXPECT_TRUE(later->moving);  // the controller still says 'B'
  EXPECT_EQ(later->position_steps, first->position_steps);
  EXPECT_LT(later->position_steps, 3000);
  // The axis layer's motion timeout ends it with Kill, which unhomes.
  ASSERT_TRUE(driver_->Kill().has_value());
  later = driver_->QueryStatus(1);
  ASSERT_TRUE(later.has_value());
  EXPECT_FALSE(later->moving);
  EXPECT_FALSE(later->homed);
}

TEST_P(VxmDriverTest, FaultEmergencyStop) {
  Start();
  HomeMotor(1);
  ASSERT_TRUE(driver_->MoveAbsolute(1, 3000).has_value());
  clock_->Advance(milliseconds(500));
  WithDevice([](VxmDevice& d) { d.EmergencyStop(); });
  clock_->Advance(milliseconds(20));
  std::chrono::steady_clock::duration took{};
  auto status = Timed([&] { return driver_->QueryStatus(1); }, took);
  ASSERT_FALSE(status.has_value());
  ExpectNamesPort(status.error());
  EXPECT_NE(status.error().message.find("'J'"), std::string::npos) << status.error().message;
  EXPECT_LT(took, kFaultBound);
  EXPECT_EQ(driver_->phase(), VxmController::Phase::kOffline);
  EXPECT_FALSE(driver_->QueryStatus(1).has_value());  // until reconnected
  ASSERT_TRUE(driver_->Connect().has_value());
  status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_FALSE(status->homed);
  EXPECT_FALSE(status->moving);
  EXPECT_FALSE(driver_->MoveAbsolute(1, 10).has_value());
}

INSTANTIATE_TEST_SUITE_P(Fake, VxmDriverTest,
                         ::testing::Values(LinkParam{"fake", MakeFakeLink, Milliseconds(20)}),
                         LinkName);

// ---- fake link only: the exact bytes the driver writes ----------------------------------------

class VxmDriverBytes : public VxmDriverTest {};

TEST_P(VxmDriverBytes, ConnectSendsOnlineVerifyAndOverTravel) {
  Start();
  EXPECT_EQ(link_.fake->sent, "F\rV\rO3\r");
  link_.fake->sent.clear();
  HomeMotor(1);
  EXPECT_EQ(link_.fake->sent.substr(0, 32), "C,S1M2000,A1M5,I1M-0,IA1M-0,R\rV\r");
  link_.fake->sent.clear();
  ASSERT_TRUE(driver_->MoveAbsolute(1, 400).has_value());
  ASSERT_TRUE(driver_->Stop().has_value());
  EXPECT_EQ(link_.fake->sent, "C,S1M2000,A1M5,IA1M400,R\rV\rD\rV\r");
  ASSERT_TRUE(WaitIdle(1).has_value());
  link_.fake->sent.clear();
  ASSERT_TRUE(driver_->QueryStatus(2).has_value());
  EXPECT_EQ(link_.fake->sent, "V\rY\r?\r");
}

TEST_P(VxmDriverBytes, ConnectResendsFWhenTheControllerAnswersJ) {
  Start(DefaultDevice(), /*connect=*/false);
  link_.fake->swallow_writes = 1;  // the first F is lost: V answers 'J'
  ASSERT_TRUE(driver_->Connect().has_value());
  EXPECT_EQ(link_.fake->sent, "V\rF\rV\rO3\r");
}

TEST_P(VxmDriverBytes, ConnectGivesUpOnAControllerStuckInJogMode) {
  Start(DefaultDevice(), /*connect=*/false);
  link_.fake->drop_online = true;  // every F is lost: V keeps answering 'J'
  auto connected = driver_->Connect();
  ASSERT_FALSE(connected.has_value());
  ExpectNamesPort(connected.error());
  EXPECT_NE(connected.error().message.find("jog mode"), std::string::npos);
  EXPECT_EQ(link_.fake->sent, "V\rV\rV\r");  // three attempts (options.online_attempts)
}

TEST_P(VxmDriverBytes, ConnectWaitsForARunningProgram) {
  Start(DefaultDevice(), /*connect=*/false);
  const std::string program = "F,C,S1M2000,A1M5,I1M400,R\r";
  device_->Receive(std::span(reinterpret_cast<const std::uint8_t*>(program.data()), program.size()),
                   clock_->Now());
  ASSERT_TRUE(driver_->Connect().has_value());
  EXPECT_GE(ToSeconds(clock_->Now()), 0.3);  // polled on the clock until 'R'
  EXPECT_FALSE(device_->running());
}

TEST_P(VxmDriverBytes, LimitByteThatLooksLikeTheProgramEndCharacter) {
  // Limits 1-, 3+ and 4+ active give the byte 0b01011110 = '^': the driver must take a lone '^'
  // after '?' as the reply once nothing follows within limit_settle.
  VxmDeviceOptions options = DefaultDevice();
  options.motors = 4;
  options.initial_steps = {1500.0, 800.0, 6000.0, 6000.0};
  Start(options);
  HomeMotor(1);
  link_.fake->sent.clear();
  auto status = driver_->QueryStatus(1);
  ASSERT_TRUE(status.has_value()) << status.error().ToString();
  EXPECT_TRUE(status->limit_negative);
  EXPECT_FALSE(status->limit_positive);
  EXPECT_TRUE(status->homed);
  EXPECT_EQ(link_.fake->sent, "V\rX\r?\r");
}

TEST_P(VxmDriverBytes, KillIsSentEvenOffLine) {
  Start();
  WithDevice([](VxmDevice& d) { d.EmergencyStop(); });
  ASSERT_FALSE(driver_->QueryStatus(1).has_value());  // 'J': off-line now
  link_.fake->sent.clear();
  ASSERT_TRUE(driver_->Kill().has_value());
  ASSERT_TRUE(driver_->Stop().has_value());
  EXPECT_EQ(link_.fake->sent, "K\rD\r");
}

INSTANTIATE_TEST_SUITE_P(Fake, VxmDriverBytes,
                         ::testing::Values(LinkParam{"fake", MakeFakeLink, Milliseconds(20)}),
                         LinkName);

}  // namespace
}  // namespace probecal::traverse::vxm_test
