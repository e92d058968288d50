// The simulated GRBL 1.1 as a pure state machine: transcripts of bytes in / lines out at given
// (virtual) times, checked against the documented protocol and Grbl's motion profile.
#include <gtest/gtest.h>

#include "grbl_test_support.hpp"

namespace probecal::traverse {
namespace {

using grbl::MachineState;
using test::DeviceHarness;

TEST(GrblDevice, BootsWithWelcomeAndAlarmLockWhenHomingIsEnabled) {
  DeviceHarness h;  // sends the wake, which the booting board swallows
  EXPECT_EQ(h.boot, (Lines{"Grbl 1.1h ['$' for help]", "[MSG:'$H'|'$X' to unlock]"}));
  EXPECT_EQ(h.Send("\n"), (Lines{"ok"}));  // empty lines are answered (streaming sync)
  EXPECT_EQ(h.Status().state, MachineState::kAlarm);

  GrblDeviceOptions no_homing;
  no_homing.settings[22] = 0;
  DeviceHarness idle(no_homing);
  EXPECT_EQ(idle.boot, (Lines{"Grbl 1.1h ['$' for help]"}));
  EXPECT_EQ(idle.Status().state, MachineState::kIdle);
}

TEST(GrblDevice, WithoutAutoResetTheWelcomeComesAtPowerUpAndTheWakeIsAnswered) {
  GrblDeviceOptions options;
  options.reset_on_connect = false;
  GrblDevice device(options);
  std::vector<std::uint8_t> out;
  device.Poll(Nanoseconds{0}, out);
  EXPECT_EQ(test::SplitLines(out),
            (Lines{"Grbl 1.1h ['$' for help]", "[MSG:'$H'|'$X' to unlock]"}));
  const std::string wake(grbl::kWake);
  device.Receive({reinterpret_cast<const std::uint8_t*>(wake.data()), wake.size()}, Nanoseconds{0});
  out.clear();
  device.Poll(Nanoseconds{0}, out);
  EXPECT_EQ(test::SplitLines(out), (Lines{"ok", "ok", "ok", "ok"}));
}

TEST(GrblDevice, AlarmLockRefusesMotionUntilUnlocked) {
  DeviceHarness h;
  EXPECT_EQ(h.Send("G1 X1 F100\n"), (Lines{"error:9"}));
  EXPECT_EQ(h.Send("$J=G91 X1 F100\n"), (Lines{"error:8"}));
  EXPECT_EQ(h.Send("$X\n"), (Lines{"[MSG:Caution: Unlocked]", "ok"}));
  EXPECT_EQ(h.Send("$J=G91 X1 F100\n"), (Lines{"ok"}));
  EXPECT_EQ(h.Status().state, MachineState::kJog);
}

TEST(GrblDevice, SettingsAreListedAndWritten) {
  DeviceHarness h;
  const Lines listing = h.Send("$$\n");
  ASSERT_EQ(listing.size(), 35U);
  EXPECT_EQ(listing.front(), "$0=10");
  EXPECT_EQ(listing[22], "$100=100.000");
  EXPECT_EQ(listing.back(), "ok");
  for (std::size_t i = 0; i + 1 < listing.size(); ++i) {
    auto m = grbl::ParseLine(listing[i]);
    ASSERT_TRUE(m && std::holds_alternative<grbl::SettingLine>(*m)) << listing[i];
  }
  EXPECT_EQ(h.Send("$100=80\n"), (Lines{"ok"}));
  EXPECT_EQ(h.device->Setting(100), 80.0);
  EXPECT_EQ(h.Send("$999=1\n"), (Lines{"error:3"}));
  EXPECT_EQ(h.Send("$100=abc\n"), (Lines{"error:2"}));
  EXPECT_EQ(h.Send("$100=-1\n"), (Lines{"error:4"}));
  EXPECT_EQ(h.Send("$0=2\n"), (Lines{"error:6"}));
  EXPECT_EQ(h.Send("$Q\n"), (Lines{"error:3"}));
  EXPECT_EQ(h.Send("$X\nG1 X10 F600\n$$\n"),
            (Lines{"[MSG:Caution: Unlocked]", "ok", "ok", "error:8"}));
}

// REFERENCE §6 worked exchange against the simulator.
TEST(GrblDevice, WorkedJogExchange) {
  DeviceHarness h;
  h.Unlock();
  EXPECT_EQ(h.Send("$J=G91 X1.0 F100\n"), (Lines{"ok"}));
  h.Advance(0.3);
  const auto jog = h.Status();
  EXPECT_EQ(jog.state, MachineState::kJog);
  EXPECT_GT(jog.position[0], 0.3);
  EXPECT_LT(jog.position[0], 0.6);
  EXPECT_EQ(jog.feed, 100.0);
  EXPECT_TRUE(h.Send(std::string(1, static_cast<char>(grbl::kJogCancel))).empty());
  h.Advance(0.1);
  const auto idle = h.Status();
  EXPECT_EQ(idle.state, MachineState::kIdle);
  EXPECT_LT(idle.position[0], 0.6);
  h.Advance(5.0);
  EXPECT_EQ(h.Status().position[0], idle.position[0]);  // the jog was flushed
}

TEST(GrblDevice, JogFollowsGrblsTrapezoidAndEndsOnTheExactStep) {
  DeviceHarness h;  // 100 steps/mm, 50 mm/s^2: to 10 mm/s in 0.2 s over 1 mm
  h.Unlock();
  EXPECT_EQ(h.Send("$J=G91 G21 X10 F600\n"), (Lines{"ok"}));
  ASSERT_TRUE(h.device->NextEventTime());
  EXPECT_NEAR(ToSeconds(*h.device->NextEventTime() - h.now), 1.2, 1e-6);
  h.Advance(0.1);
  EXPECT_NEAR(h.Status().position[0], 0.25, 1e-3);
  h.Advance(0.5);
  EXPECT_NEAR(h.Status().position[0], 5.0, 1e-3);
  h.Advance(0.6);
  const auto done = h.Status();
  EXPECT_EQ(done.state, MachineState::kIdle);
  EXPECT_EQ(h.device->Snapshot(h.now).machine_steps[0], 1000.0);
  EXPECT_FALSE(h.device->NextEventTime());
}

TEST(GrblDevice, GcodeMovesWithModalState) {
  DeviceHarness h;
  h.Unlock();
  EXPECT_EQ(h.Send("G1 X5\n"), (Lines{"error:22"}));
  EXPECT_EQ(h.Send("G90 G1 X5 F300\n"), (Lines{"ok"}));
  EXPECT_EQ(h.Status().state, MachineState::kRun);
  h.Advance(10.0);
  EXPECT_EQ(h.Send("G91 G0 Y-2\n"), (Lines{"ok"}));
  h.Advance(10.0);
  EXPECT_EQ(h.Send("G20 G1 X1 F10\n"), (Lines{"ok"}));  // still G91: +1 inch
  h.Advance(30.0);
  const auto s = h.device->Snapshot(h.now);
  EXPECT_EQ(s.machine_steps[0], 500.0 + 2540.0);
  EXPECT_EQ(s.machine_steps[1], -200.0);
  EXPECT_EQ(h.Send("G4 P1\n"), (Lines{"error:20"}));
  EXPECT_EQ(h.Send("G0 G1 X1\n"), (Lines{"error:21"}));
  EXPECT_EQ(h.Send("X1 X2\n"), (Lines{"error:25"}));
  EXPECT_EQ(h.Send("1\n"), (Lines{"error:1"}));
  EXPECT_EQ(h.Send("$J=G1 X1 F10\n"), (Lines{"error:16"}));
}

TEST(GrblDevice, PlannerHoldsOneMotionTheNextLineWaitsForIt) {
  DeviceHarness h;
  h.Unlock();
  EXPECT_EQ(h.Send("$J=G91 X2 F600\n$J=G91 X3 F600\n"), (Lines{"ok"}));
  h.Advance(0.3);
  EXPECT_TRUE(h.Drain().empty());
  h.Advance(0.2);  // the first jog (0.4 s) has ended: the second is planned and answered
  EXPECT_EQ(h.Drain(), (Lines{"ok"}));
  h.Advance(2.0);
  EXPECT_EQ(h.device->Snapshot(h.now).machine_steps[0], 500.0);
}

TEST(GrblDevice, FeedHoldDeceleratesHoldsAndResumes) {
  DeviceHarness h;
  h.Unlock();
  EXPECT_EQ(h.Send("G1 X10 F600\n"), (Lines{"ok"}));
  h.Advance(0.5);
  h.Send("!");
  EXPECT_EQ(h.Status().state, MachineState::kHold);
  EXPECT_EQ(h.Status().substate, 1);  // decelerating: 10 mm/s at 50 mm/s^2 takes 0.2 s
  h.Advance(0.25);
  const auto held = h.Status();
  EXPECT_EQ(held.substate, 0);
  EXPECT_NEAR(held.position[0], 4.0 + 1.0, 1e-3);  // 1 + 10*0.3 at the hold, + 1 mm to stop
  h.Advance(3.0);
  EXPECT_EQ(h.Status().position, held.position);
  h.Send("~");
  EXPECT_EQ(h.Status().state, MachineState::kRun);
  h.Advance(3.0);
  EXPECT_EQ(h.Status().state, MachineState::kIdle);
  EXPECT_EQ(h.device->Snapshot(h.now).machine_steps[0], 1000.0);
}

TEST(GrblDevice, FeedHoldCancelsAJog) {
  DeviceHarness h;
  h.Unlock();
  h.Send("$J=G91 X10 F600\n");
  h.Advance(0.5);
  h.Send("!");
  EXPECT_EQ(h.Status().state, MachineState::kJog);
  h.Advance(0.25);
  const auto idle = h.Status();
  EXPECT_EQ(idle.state, MachineState::kIdle);
  EXPECT_NEAR(idle.position[0], 5.0, 1e-2);
}

TEST(GrblDevice, SoftResetWhenIdleKeepsThePosition) {
  DeviceHarness h;
  h.Unlock();
  h.Send("$J=G91 X5 F600\n");
  h.Advance(2.0);
  const auto before = h.device->Snapshot(h.now);
  EXPECT_EQ(h.Send("\x18"), (Lines{"Grbl 1.1h ['$' for help]"}));
  const auto after = h.device->Snapshot(h.now);
  EXPECT_EQ(after.machine_steps, before.machine_steps);
  EXPECT_EQ(after.stage_steps, before.stage_steps);
  EXPECT_EQ(after.state, MachineState::kIdle);
}

TEST(GrblDevice, SoftResetInMotionAlarmsAndLosesThePosition) {
  DeviceHarness h;
  h.Unlock();
  h.Send("$J=G91 X5 F600\n");
  h.Advance(0.3);
  EXPECT_EQ(h.Send("\x18"),
            (Lines{"ALARM:3", "Grbl 1.1h ['$' for help]", "[MSG:'$H'|'$X' to unlock]"}));
  const auto s = h.device->Snapshot(h.now);
  EXPECT_EQ(s.state, MachineState::kAlarm);
  // The stage overran what Grbl counted.
  const double offset_before = 50.0 * 100.0;  // stage at power-up, MPos 0 there
  EXPECT_EQ(s.stage_steps[0] - s.machine_steps[0], offset_before + 5.0);
  h.Advance(1.0);
  EXPECT_EQ(h.device->Snapshot(h.now).machine_steps, s.machine_steps);
}

TEST(GrblDevice, HomingFindsTheSwitchesPullsOffAndSetsTheOrigin) {
  auto positions = std::make_shared<MotorPositions>();
  GrblDeviceOptions options;
  options.positions = positions;
  DeviceHarness h(options);
  EXPECT_TRUE(h.Send("$H\n").empty());
  EXPECT_TRUE(h.Send("?").empty());  // no status reports during homing (interface.md)
  h.Advance(1.0);
  EXPECT_LT(positions->Get(1), 50.0 * 100.0);  // the stage is seeking its switch
  EXPECT_EQ(h.device->Snapshot(h.now).state, MachineState::kHome);
  // seek 51 mm at 500 mm/min, pull-off 1 mm at 500, locate 1 mm at 25, pull-off 1 mm at 500
  const double duration = 51.0 / 500 * 60 + 1.0 / 500 * 60 + 1.0 / 25 * 60 + 1.0 / 500 * 60;
  h.Advance(duration - 1.0 - 0.01);
  EXPECT_TRUE(h.Drain().empty());
  h.Advance(0.02);
  EXPECT_EQ(h.Drain(), (Lines{"ok"}));
  const auto s = h.Status();
  EXPECT_EQ(s.state, MachineState::kIdle);
  EXPECT_EQ(s.position, (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_TRUE(s.pins.empty());
  EXPECT_EQ(positions->Get(1), 0.0);  // true stage position = homed frame
  EXPECT_EQ(positions->Get(2), 0.0);
}

TEST(GrblDevice, HomingWithoutASwitchFailsWithAlarm9) {
  GrblDeviceOptions options;
  options.axes[1].switch_negative_mm.reset();
  DeviceHarness h(options);
  h.Send("$H\n");
  h.Advance(60.0);
  EXPECT_EQ(h.Drain(), (Lines{"ALARM:9", "Grbl 1.1h ['$' for help]", "[MSG:'$H'|'$X' to unlock]"}));
  EXPECT_EQ(h.Status().state, MachineState::kAlarm);
}

TEST(GrblDevice, HardLimitHaltsAndWaitsForAReset) {
  DeviceHarness h;
  h.Home();
  EXPECT_EQ(h.Send("$J=G91 X-5 F600\n"), (Lines{"ok"}));  // the switch is 1 mm below 0
  h.Advance(2.0);
  EXPECT_EQ(h.Drain(), (Lines{"ALARM:1", "[MSG:Reset to continue]"}));
  EXPECT_TRUE(h.device->Snapshot(h.now).waiting_for_reset);
  EXPECT_TRUE(h.Send("?").empty());  // only a reset is served now
  EXPECT_TRUE(h.Send("$X\n").empty());
  EXPECT_EQ(h.Send("\x18"), (Lines{"Grbl 1.1h ['$' for help]", "[MSG:'$H'|'$X' to unlock]"}));
  const auto s = h.Status();
  EXPECT_EQ(s.state, MachineState::kAlarm);
  EXPECT_TRUE(s.Pin('X'));  // still on the switch
  EXPECT_EQ(s.position[0], -1.0);
}

TEST(GrblDevice, SoftLimitsRefuseJogsBeyondTravel) {
  GrblDeviceOptions options;
  options.settings[20] = 1;
  DeviceHarness h(options);
  h.Home();
  EXPECT_EQ(h.Send("$J=G53 X-0.5 F600\n"), (Lines{"error:15"}));
  EXPECT_EQ(h.Send("$J=G53 X199 F600\n"), (Lines{"ok"}));
}

TEST(GrblDevice, WorkPositionReportsWithOffset) {
  GrblDeviceOptions options;
  options.settings[10] = 2;  // WPos and Bf
  options.work_offset_mm = {1.0, 2.0, 3.0};
  options.settings[22] = 0;
  DeviceHarness h(options);
  const auto first = h.Status();
  EXPECT_FALSE(first.machine_position);
  ASSERT_TRUE(first.work_offset);
  EXPECT_EQ(first.position, (std::vector<double>{-1.0, -2.0, -3.0}));
  EXPECT_TRUE(first.buffer);
  const auto second = h.Status();
  EXPECT_FALSE(second.work_offset);  // WCO only every 10 reports
  EXPECT_TRUE(second.overrides);     // Ov in the second report after a reset
}

TEST(GrblDevice, InjectedFaults) {
  DeviceHarness h;
  h.Unlock();
  h.device->InjectFault(GrblFault::kNoReply, h.now);
  EXPECT_TRUE(h.Send("?\n").empty());
  h.device->ClearFaults();
  EXPECT_EQ(h.Send("\n"), (Lines{"ok"}));
  h.device->InjectFault(GrblFault::kGarbage, h.now);
  const Lines garbled = h.Send("\n");
  ASSERT_EQ(garbled.size(), 1U);
  EXPECT_FALSE(grbl::ParseLine(garbled[0]));
  h.device->ClearFaults();
  h.device->InjectFault(GrblFault::kDisconnect, h.now);
  EXPECT_TRUE(h.device->WantsDisconnect());
  h.device->ClearFaults();

  h.Send("$J=G91 X10 F600\n");
  h.Advance(0.5);
  h.device->InjectFault(GrblFault::kStall, h.now);
  const auto stalled = h.Status();
  h.Advance(5.0);
  EXPECT_EQ(h.Status().state, MachineState::kJog);   // still "moving" ...
  EXPECT_EQ(h.Status().position, stalled.position);  // ... but frozen
  h.device->ClearFaults();
  EXPECT_EQ(h.Send("\x18").front(), "ALARM:3");

  h.Unlock();
  h.Send("$J=G91 X1 F600\n");
  h.Advance(0.1);
  h.device->InjectFault(GrblFault::kLimitTrip, h.now);
  EXPECT_EQ(h.Drain(), (Lines{"ALARM:1", "[MSG:Reset to continue]"}));
  h.Send("\x18");
  EXPECT_TRUE(h.Drain().empty());
  h.Unlock();
  h.device->InjectFault(GrblFault::kEStop, h.now);
  EXPECT_EQ(h.Drain(), (Lines{"ALARM:3", "Grbl 1.1h ['$' for help]", "[MSG:'$H'|'$X' to unlock]"}));
  EXPECT_EQ(h.device->Snapshot(h.now).resets, 3);
}

}  // namespace
}  // namespace probecal::traverse
