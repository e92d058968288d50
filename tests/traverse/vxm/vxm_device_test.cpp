// Simulated VXM: the worked exchange of REFERENCE 5.4 byte for byte, trapezoid timing, homing,
// limit switches, K / D / N / C, modes, and every injected fault. Pure: no I/O, explicit times.
#include "probecal/traverse/vxm_device.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace probecal::traverse {
namespace {

class Bench {
 public:
  explicit Bench(VxmDeviceOptions options) : device(std::move(options)) {}
  // Bytes the host sends at the current time; returns what the device answered by then.
  std::string Send(std::string_view text) {
    device.Receive(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), now);
    return Poll();
  }
  std::string Poll() {
    std::vector<std::uint8_t> out;
    device.Poll(now, out);
    return std::string(out.begin(), out.end());
  }
  std::string At(double seconds) {
    now = FromSeconds(seconds);
    return Poll();
  }
  VxmDevice device;
  Nanoseconds now{0};
};

VxmDeviceOptions Options(double initial1 = 1000.0) {
  VxmDeviceOptions options;
  options.motors = 2;
  options.initial_steps = {initial1, 3000.0, 0.0, 0.0};
  options.power_on_accel_setting = 5;  // 5 x 4000 steps/s^2
  return options;
}

TEST(VxmDevice, WorkedExchangeByteForByte) {
  Bench b(Options());
  EXPECT_EQ(b.Send("F\r"), "");
  EXPECT_EQ(b.Send("C,S1M2000,I1M400,R\r"), "");
  // 400 steps at 2000 steps/s and 20000 steps/s^2: 0.1 s up, 0.1 s cruise, 0.1 s down.
  EXPECT_EQ(b.At(0.2999), "");
  EXPECT_EQ(b.At(0.3001), "^");
  EXPECT_EQ(b.Send("X\r"), "+0000400\r");
  EXPECT_EQ(b.Send("V\r"), "R");
}

TEST(VxmDevice, TrapezoidPositionsDuringTheMove) {
  Bench b(Options());
  b.Send("F\r");
  b.Send("C,S1M2000,A1M5,I1M400,R\r");
  b.At(0.1);  // end of the acceleration: 0.5 * 20000 * 0.1^2 = 100 steps
  EXPECT_EQ(b.Send("X"), "+0000100\r");
  EXPECT_EQ(b.Send("V"), "B");
  b.At(0.2);  // + 0.1 s at 2000 steps/s
  EXPECT_EQ(b.Send("X"), "+0000300\r");
  b.At(0.25);  // 400 - 0.5 * 20000 * 0.05^2 = 375
  EXPECT_EQ(b.Send("X"), "+0000375\r");
  EXPECT_EQ(b.At(0.31), "^");
  EXPECT_DOUBLE_EQ(b.device.PhysicalSteps(1), 1400.0);
}

TEST(VxmDevice, ShortMoveIsTriangular) {
  Bench b(Options());
  b.Send("F,C,S1M2000,A1M5,I1M-100,R\r");
  // Never reaches 2000 steps/s: t = 2 sqrt(100 / 20000) = 0.1414 s.
  EXPECT_EQ(b.At(0.141), "");
  EXPECT_EQ(b.At(0.142), "^");
  EXPECT_EQ(b.Send("X"), "-0000100\r");
}

TEST(VxmDevice, HomingRunsToTheNegativeSwitchAndZeroes) {
  Bench b(Options(5000.0));
  b.Send("F\r");
  b.Send("O1\r");
  EXPECT_EQ(b.Send("X"), "+0000000\r");  // power-on register, whatever the stage position
  b.Send("C,S1M2000,A1M5,I1M-0,IA1M-0,R\r");
  b.At(1.0);  // 100 steps accelerating, then 0.9 s at 2000 steps/s
  EXPECT_EQ(b.Send("X"), "-0001900\r");
  EXPECT_EQ(b.Send("V"), "B");
  // 5000 steps: 0.1 s + 4900 / 2000 s = 2.55 s; the switch stops it without deceleration.
  EXPECT_EQ(b.At(2.549), "");
  EXPECT_EQ(b.At(2.551), "O^");  // 'O' because O1; homing never stops the program
  EXPECT_EQ(b.Send("X"), "+0000000\r");
  EXPECT_EQ(b.Send("?"), std::string(1, '\xfe'));  // Limit 1- active
  EXPECT_DOUBLE_EQ(b.device.PhysicalSteps(1), 0.0);
  b.Send("C,S1M2000,A1M5,IA1M400,R\r");
  b.At(3.0);
  EXPECT_EQ(b.Send("X"), "+0000400\r");
  EXPECT_EQ(b.Send("?"), std::string(1, '\xff'));
}

TEST(VxmDevice, PositiveHomingSeesTheOtherSwitch) {
  VxmDeviceOptions options = Options(19000.0);
  Bench b(options);
  b.Send("F,C,S1M2000,A1M5,I1M0,R\r");
  b.At(2.0);
  EXPECT_EQ(b.Send("X"), "+0001000\r");
  EXPECT_EQ(b.Send("?"), std::string(1, '\xfd'));  // 253 = Limit 1+ active
}

TEST(VxmDevice, LimitStopsTheMotorAndO3EndsTheProgram) {
  for (int setting : {0, 3}) {
    Bench b(Options(1000.0));
    b.Send("F\r");
    b.Send("O" + std::to_string(setting) + "\r");
    b.Send("C,S1M2000,A1M5,I1M-2000,I1M500,R\r");
    const std::string out = b.At(5.0);
    if (setting == 3) {
      EXPECT_EQ(out, "O^");
      EXPECT_EQ(b.Send("X"), "-0001000\r");  // stopped on the switch, I1M500 never ran
    } else {
      EXPECT_EQ(out, "^");  // not told; the program went on
      EXPECT_EQ(b.Send("X"), "-0000500\r");
    }
    EXPECT_EQ(b.Send("O\r"), std::to_string(setting) + "\r");
  }
}

TEST(VxmDevice, KillStopsAtOnceWithoutCaret) {
  Bench b(Options());
  b.Send("F,C,S1M2000,A1M5,I1M400,R\r");
  b.At(0.2);
  EXPECT_EQ(b.Send("K"), "");
  EXPECT_EQ(b.Send("V"), "R");
  EXPECT_EQ(b.Send("X"), "+0000300\r");
  EXPECT_EQ(b.At(1.0), "");
  EXPECT_EQ(b.Send("X"), "+0000300\r");
}

TEST(VxmDevice, DecelerateBringsTheMotorToRest) {
  Bench b(Options());
  b.Send("F,C,S1M2000,A1M5,I1M10000,R\r");
  b.At(1.0);
  EXPECT_EQ(b.Send("X"), "+0001900\r");
  EXPECT_EQ(b.Send("D"), "");
  b.At(1.05);  // braking: 2000 steps/s to 0 in 0.1 s over 100 steps
  EXPECT_EQ(b.Send("V"), "B");
  EXPECT_EQ(b.Send("X"), "+0001975\r");
  EXPECT_EQ(b.At(1.11), "");  // no '^' after D
  EXPECT_EQ(b.Send("V"), "R");
  EXPECT_EQ(b.Send("X"), "+0002000\r");
}

TEST(VxmDevice, NullClearAndRunOnlyOnline) {
  Bench b(Options());
  EXPECT_EQ(b.Send("V"), "J");  // power-on jog mode
  b.Send("C,S1M2000,I1M400,R\r");
  EXPECT_FALSE(b.device.running());  // ignored off-line
  b.Send("F\r");
  b.Send("C,S1M2000,I1M400\r");
  b.Send("C\r");
  EXPECT_EQ(b.Send("R\r"), "^");  // an empty program ends at once
  EXPECT_EQ(b.Send("X"), "+0000000\r");
  b.Send("C,I1M400,R\r");
  EXPECT_EQ(b.At(2.0), "^");
  b.Send("N\r");
  EXPECT_EQ(b.Send("X"), "+0000000\r");
  EXPECT_DOUBLE_EQ(b.device.PhysicalSteps(1), 1400.0);
  b.Send("Q\r");
  EXPECT_EQ(b.Send("V"), "J");
}

TEST(VxmDevice, EchoModeEchoesCommandCharacters) {
  Bench b(Options());
  b.Send("E\r");
  EXPECT_EQ(b.Send("X\r"), "X+0000000\r");
  EXPECT_EQ(b.Send("V\r"), "VR");
  b.Send("F\r");
  EXPECT_EQ(b.Send("V\r"), "R");
}

TEST(VxmDevice, ResetReturnsToPowerOnState) {
  Bench b(Options());
  b.Send("F,C,I1M400,R\r");
  b.At(1.0);
  b.Send("rst\r");
  EXPECT_EQ(b.Send("V"), "J");
  EXPECT_EQ(b.Send("X"), "+0000000\r");
}

TEST(VxmDevice, PublishesPhysicalPositions) {
  VxmDeviceOptions options = Options(1000.0);
  options.positions = std::make_shared<MotorPositions>();
  Bench b(options);
  b.Send("F,C,S1M2000,A1M5,I1M400,R\r");
  b.At(0.1);
  EXPECT_DOUBLE_EQ(options.positions->Get(1), 1100.0);
  EXPECT_DOUBLE_EQ(options.positions->Get(2), 3000.0);
  EXPECT_EQ(b.device.NextEventTime().value(), FromSeconds(0.1) + std::chrono::milliseconds(10));
}

TEST(VxmDevice, UnhomedStartPositionIsDeterministicPerSeed) {
  VxmDeviceOptions a;
  VxmDeviceOptions c;
  c.seed = 7;
  const VxmDevice first(a), second(a), other(c);
  EXPECT_EQ(first.PhysicalSteps(1), second.PhysicalSteps(1));
  EXPECT_NE(first.PhysicalSteps(1), other.PhysicalSteps(1));
  EXPECT_GT(first.PhysicalSteps(1), a.limit_negative_steps[0]);
  EXPECT_LT(first.PhysicalSteps(1), a.limit_positive_steps[0]);
  VxmDeviceOptions bad;
  bad.limit_positive_steps[0] = -5.0;
  EXPECT_FALSE(bad.Validate().has_value());
}

// ---- faults -----------------------------------------------------------------------------------

TEST(VxmDevice, NoReplyKeepsMoving) {
  Bench b(Options());
  b.Send("F,C,S1M2000,A1M5,I1M400,R\r");
  b.device.SetNoReply(true);
  EXPECT_EQ(b.Send("V"), "");
  EXPECT_EQ(b.At(1.0), "");  // not even the '^'
  b.device.SetNoReply(false);
  EXPECT_EQ(b.Send("X"), "+0000400\r");
}

TEST(VxmDevice, GarbageAnswersTheNextQueryOnly) {
  Bench b(Options());
  b.Send("F\r");
  b.device.InjectGarbage();
  const std::string garbage = b.Send("V");
  ASSERT_EQ(garbage.size(), 6U);
  EXPECT_GE(static_cast<unsigned char>(garbage[0]), 0x80U);
  EXPECT_EQ(b.Send("V"), "R");
}

TEST(VxmDevice, DisconnectIsRequested) {
  Bench b(Options());
  EXPECT_FALSE(b.device.WantsDisconnect());
  b.device.InjectDisconnect();
  EXPECT_TRUE(b.device.WantsDisconnect());
  b.device.ClearFaults();
  EXPECT_FALSE(b.device.WantsDisconnect());
}

TEST(VxmDevice, TrippedLimitStopsTheMovingMotor) {
  Bench b(Options());
  b.Send("F,O3,C,S1M2000,A1M5,I1M400,R\r");
  b.At(0.2);
  b.device.TripLimit(1, true);
  EXPECT_EQ(b.Poll(), "O^");
  EXPECT_EQ(b.Send("X"), "+0000300\r");
  EXPECT_EQ(b.Send("?"), std::string(1, '\xfd'));
  EXPECT_EQ(b.Send("C,I1M100,R\r"), "O^");  // blocked at once towards the active switch
  EXPECT_EQ(b.Send("X"), "+0000300\r");
}

TEST(VxmDevice, StalledMotorFreezesButStaysBusy) {
  Bench b(Options());
  b.Send("F,C,S1M2000,A1M5,I1M400,R\r");
  b.At(0.1);
  b.device.Stall(1);
  b.Poll();
  EXPECT_EQ(b.At(10.0), "");
  EXPECT_EQ(b.Send("V"), "B");
  EXPECT_EQ(b.Send("X"), "+0000100\r");
  EXPECT_EQ(b.Send("D"), "");  // cannot decelerate a motor that does not move
  EXPECT_EQ(b.Send("V"), "B");
  b.Send("K");
  EXPECT_EQ(b.Send("V"), "R");
}

TEST(VxmDevice, EmergencyStopDropsToJogMode) {
  Bench b(Options());
  b.Send("F,C,S1M2000,A1M5,I1M400,R\r");
  b.At(0.2);
  b.device.EmergencyStop();
  EXPECT_EQ(b.Poll(), "");
  EXPECT_EQ(b.Send("V"), "J");
  EXPECT_EQ(b.Send("X"), "+0000300\r");
  EXPECT_EQ(b.At(1.0), "");
  EXPECT_EQ(b.Send("X"), "+0000300\r");
  b.Send("F\r");
  EXPECT_EQ(b.Send("V"), "R");
}

}  // namespace
}  // namespace probecal::traverse
