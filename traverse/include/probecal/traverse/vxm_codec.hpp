// The Velmex VXM wire protocol (REFERENCE §5) as pure functions: commands and program strings
// out, replies in, no I/O. The driver (vxm_controller.hpp) and the simulator (vxm_device.hpp)
// both use this file, so the two sides cannot drift apart. Facts marked UNVERIFIED in the
// REFERENCE are the named constants below.
//
// Replies are taken from a receive buffer (std::string of raw bytes): the VXM sends '^' when a
// program ends and 'O' when a limit switch stops a motor (with O1/O3), at any time, so every
// Take* function first strips such asynchronous characters and counts them in AsyncEvents.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal::traverse::vxm {

inline constexpr int kMaxMotors = 4;            // motors 1..4 = X, Y, Z, T
inline constexpr char kLineEnd = '\r';          // drivers end every line with CR [drv]
inline constexpr char kProgramEnd = '^';        // sent when a program finishes [drv]
inline constexpr char kOverTravelReport = 'O';  // sent on a limit hit when O1/O3 is set [src]
inline constexpr int kPositionDigits = 7;       // "+0000400": UNVERIFIED (driver parsing)
inline constexpr std::size_t kMaxPositionDigits = 10;      // decoder accepts 1..10 digits
inline constexpr std::int64_t kMaxIndexSteps = 9'999'999;  // what 7 digits can report
inline constexpr int kMinSpeedStepsS = 1;  // S range: UNVERIFIED (drivers allow ..6000)
inline constexpr int kMaxSpeedStepsS = 6000;
inline constexpr int kMinAccelSetting = 1;  // A range 1..127 [drv]
inline constexpr int kMaxAccelSetting = 127;
inline constexpr double kAccelUnitStepsS2 = 4000.0;  // 1 A unit: UNVERIFIED (one comment)

// The one-character answer to 'V'.
enum class ControllerState : char {
  kReady = 'R',    // on-line, no program running
  kBusy = 'B',     // a program is running
  kJog = 'J',      // jog / local mode (power-on state, or after a reset or emergency stop)
  kJogging = 'b',  // jogging or slewing from the front panel
};

// Immediate single-character commands (sent alone, followed by CR).
inline constexpr char kOnline = 'F';      // on-line mode, echo off (the driver uses this)
inline constexpr char kOnlineEcho = 'E';  // on-line mode, echo on
inline constexpr char kQuitOnline = 'Q';
inline constexpr char kJogMode = 'J';
inline constexpr char kClear = 'C';
inline constexpr char kRun = 'R';
inline constexpr char kNull = 'N';
inline constexpr char kKill = 'K';
inline constexpr char kDecelerate = 'D';
inline constexpr char kVerify = 'V';
inline constexpr char kLimitQuery = '?';
// Reset to power-on state; drivers disagree on the spelling (UNVERIFIED): the simulator accepts
// both, the driver never sends it.
inline constexpr std::string_view kResetSpellings[] = {"res", "rst"};

// "X\r" style line for an immediate command.
[[nodiscard]] std::string EncodeCommand(char command);
// 'X', 'Y', 'Z', 'T' for motors 1..4; '\0' outside.
[[nodiscard]] char PositionQuery(int motor);
// Motor 1..4 for 'X'..'T', 0 otherwise.
[[nodiscard]] int MotorOfPositionQuery(char query);

// One stored program command (REFERENCE §5.2) or a setting command (O, setL).
struct Instruction {
  enum class Op {
    kSpeed,            // SmMx, steps/s
    kAccel,            // AmMx, 1..127
    kIndex,            // ImMx, relative, x != 0
    kIndexAbsolute,    // IAmMx (IAmM0 = go to absolute zero)
    kToPositiveLimit,  // ImM0
    kToNegativeLimit,  // ImM-0
    kSetZero,          // IAmM-0: current position becomes absolute zero
    kLimitMode,        // setLmMx, x in -2..2
    kOverTravel,       // Ox, x in 0..3 (immediate on the VXM)
  };
  Op op = Op::kIndex;
  int motor = 1;           // unused by kOverTravel
  std::int64_t value = 0;  // steps, steps/s, setting

  friend bool operator==(const Instruction&, const Instruction&) = default;
};

[[nodiscard]] Result<std::string> EncodeInstruction(const Instruction& instruction);
// Parses one comma/space-separated token ("S1M2000", "IA1M-0", "O3", "setL1M0").
[[nodiscard]] Result<Instruction> ParseInstruction(std::string_view token);
// "C,<i1>,<i2>,...,R\r": clear, store the program, run it.
[[nodiscard]] Result<std::string> EncodeProgram(std::span<const Instruction> program);

// A/S settings from physical units (MotorSettings): nearest setting, A clamped to >= 1.
[[nodiscard]] Result<int> SpeedSetting(double speed_steps_s);
[[nodiscard]] Result<int> AccelSetting(double accel_steps_s2);

// ---- replies ----------------------------------------------------------------------------------

// "+0000400\r" (sign, kPositionDigits digits, CR) for the simulator.
[[nodiscard]] std::string EncodePosition(std::int64_t steps);
// "+0000400" or "-0000123" without the CR; the digit count is accepted loosely (1..10).
[[nodiscard]] Result<std::int64_t> DecodePosition(std::string_view text);
[[nodiscard]] Result<ControllerState> DecodeStatus(char c);

// The '?' byte: bit 7..0 = Limit4+, 4-, 3+, 3-, 2+, 2-, 1+, 1-; a bit is 1 when the input is
// high = inactive (REFERENCE §5.3). Arrays are indexed by motor - 1.
struct LimitInputs {
  bool positive[kMaxMotors] = {};
  bool negative[kMaxMotors] = {};
  friend bool operator==(const LimitInputs&, const LimitInputs&) = default;
};
[[nodiscard]] LimitInputs DecodeLimits(std::uint8_t byte);
[[nodiscard]] std::uint8_t EncodeLimits(const LimitInputs& limits);

struct AsyncEvents {
  int program_finished = 0;  // '^' seen
  int over_travel = 0;       // 'O' seen
};

// Strips asynchronous '^'/'O' (and stray CR/LF) from the front of rx; returns how many.
std::size_t TakeAsync(std::string& rx, AsyncEvents& events);
// The answer to 'V'. nullopt: not complete yet. With echo, a leading echoed 'V' is skipped.
Result<std::optional<ControllerState>> TakeStatusReply(std::string& rx, AsyncEvents& events,
                                                       bool echo = false);
// The answer to 'X'/'Y'/'Z'/'T' (query = that letter), consumed up to and including its CR.
Result<std::optional<std::int64_t>> TakePositionReply(std::string& rx, char query,
                                                      AsyncEvents& events, bool echo = false);
// The answer to '?'. Any byte is a valid limit byte, so a lone '^' or 'O' is ambiguous: it is
// taken as the reply only when `settled` (the caller waited and nothing followed); otherwise
// nullopt. When more bytes follow a '^'/'O', the leading ones are asynchronous.
Result<std::optional<std::uint8_t>> TakeLimitReply(std::string& rx, AsyncEvents& events,
                                                   bool settled, bool echo = false);

// Printable rendering of received bytes for error messages, C-style: "+00a\x8f\r".
[[nodiscard]] std::string EscapeBytes(std::string_view bytes);

}  // namespace probecal::traverse::vxm
