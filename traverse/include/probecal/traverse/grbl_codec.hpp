// GRBL 1.1 serial protocol (REFERENCE §6, gnea/grbl doc/markdown/interface.md) as pure
// functions: lines Grbl sends are parsed into values, commands the host sends are encoded into
// bytes. No I/O here; the driver (grbl_controller.hpp) and the simulator (grbl_device.hpp) both
// build on it, so the simulator speaks exactly what the driver understands.
//
// Axes: the traverse drives GRBL's X axis as motor 1 (pitch), Y as motor 2 (yaw), Z as motor 3.
// Units: GRBL works in millimetres ($13 only changes what reports print); the driver commands in
// mm (every command carries G21) and converts steps <-> mm with the $100..$102 steps/mm settings.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::traverse::grbl {

// ---- axes -------------------------------------------------------------------------------------
inline constexpr int kAxisCount = 3;  // X, Y, Z (GRBL 1.1 on an Uno)
inline constexpr std::array<char, kAxisCount> kAxisLetters = {'X', 'Y', 'Z'};
// Motor number (1-based, MotionController numbering) -> axis index 0..2 / letter. 1->X, 2->Y, 3->Z.
Result<int> AxisIndexOfMotor(int motor);
Result<char> AxisLetterOfMotor(int motor);

// ---- real-time bytes: sent alone, never followed by a newline, never answered by ok ------------
inline constexpr std::uint8_t kStatusQuery = '?';
inline constexpr std::uint8_t kCycleStart = '~';  // resume after feed hold
inline constexpr std::uint8_t kFeedHold = '!';
inline constexpr std::uint8_t kSoftReset = 0x18;  // Ctrl-X
inline constexpr std::uint8_t kSafetyDoor = 0x84;
inline constexpr std::uint8_t kJogCancel = 0x85;

// ---- protocol constants ----------------------------------------------------------------------
inline constexpr std::size_t kRxBufferSize = 128;   // doc says 127 usable in one place: count 127
inline constexpr std::size_t kLineBufferSize = 80;  // longest line Grbl parses (error:11 beyond)
inline constexpr int kCoordDecimalsMm = 3;          // positions in reports, $13=0
inline constexpr int kCoordDecimalsInch = 4;        // $13=1
inline constexpr double kMmPerInch = 25.4;
inline constexpr int kMaxNumberDigits = 8;  // Grbl's read_float keeps the first 8 digits
inline constexpr std::string_view kMsgResetToContinue = "Reset to continue";
inline constexpr std::string_view kMsgAlarmLock = "'$H'|'$X' to unlock";
inline constexpr std::string_view kMsgUnlocked = "Caution: Unlocked";

// Texts of error:N and ALARM:N (REFERENCE §6 wording); "unknown error N" / "unknown alarm N".
std::string ErrorText(int code);
std::string AlarmText(int code);
// Alarms after which the machine position cannot be trusted (hard limit, reset in motion, homing
// failures): the driver clears "homed".
bool AlarmLosesPosition(int code);
// Alarms that lock Grbl until a soft reset (hard and soft limit: "[MSG:Reset to continue]").
bool AlarmNeedsReset(int code);

// ---- lines Grbl sends --------------------------------------------------------------------------
enum class MachineState { kIdle, kRun, kHold, kJog, kAlarm, kDoor, kCheck, kHome, kSleep };
std::string_view ToString(MachineState state);  // "Idle", "Run", ...

struct StatusReport {
  MachineState state = MachineState::kIdle;
  int substate = -1;             // Hold:0|1, Door:0..3; -1 when absent
  bool machine_position = true;  // true: MPos, false: WPos
  std::vector<double> position;  // X, Y, Z (a 4th+ value where the firmware has more axes)
  std::optional<std::vector<double>> work_offset;          // WCO
  std::optional<std::pair<int, int>> buffer;               // Bf: planner blocks, RX bytes available
  std::optional<long> line_number;                         // Ln
  std::optional<double> feed;                              // FS first value, or F
  std::optional<double> spindle;                           // FS second value
  std::string pins;                                        // Pn letters, "" when absent
  std::optional<std::array<int, 3>> overrides;             // Ov: feed, rapid, spindle %
  std::string accessories;                                 // A letters
  std::vector<std::pair<std::string, std::string>> other;  // fields of other firmware options

  [[nodiscard]] bool Pin(char letter) const { return pins.find(letter) != std::string::npos; }
  // Run, Jog, Home, Hold:1 (decelerating), Door:2/3: the motors may be turning.
  [[nodiscard]] bool Moving() const;
};

// MPos of the report: MPos itself, or WPos + WCO (the report's WCO, else `last_work_offset`).
Result<std::vector<double>> MachinePosition(const StatusReport& report,
                                            const std::optional<std::vector<double>>& last_wco);

struct OkReply {};
struct ErrorReply {
  int code = 0;
};
struct AlarmMessage {
  int code = 0;
};
struct WelcomeMessage {
  std::string version;  // "1.1h"
};
struct FeedbackMessage {  // [MSG:...], [GC:...], [HLP:...], [VER:...], [echo:...], [G54:...] ...
  std::string type;       // "MSG", "GC", ...
  std::string text;
};
struct SettingLine {  // $N=value from $$
  int number = 0;
  double value = 0.0;
};
struct StartupLineSetting {  // $Nx=line from $N
  int index = 0;
  std::string line;
};
struct StartupLineResult {  // >line:ok or >line:error:N
  std::string line;
  int error_code = 0;  // 0 = ok
};
using Message = std::variant<OkReply, ErrorReply, AlarmMessage, WelcomeMessage, FeedbackMessage,
                             SettingLine, StartupLineSetting, StartupLineResult, StatusReport>;

// One line without its CR LF. Anything that is not one of the documented messages is an Error
// (kParse) whose text quotes the line (non-printable bytes as \xHH).
Result<Message> ParseLine(std::string_view line);
Result<StatusReport> ParseStatusReport(std::string_view line);
// Quotes a line for error messages: printable ASCII kept, everything else \xHH, at most 60 bytes.
std::string Printable(std::string_view bytes);

// Encoders used by the simulator (and by tests); each returns the line without CR LF.
std::string FormatStatusReport(const StatusReport& report, int decimals = kCoordDecimalsMm);
std::string FormatWelcome(std::string_view version);  // "Grbl 1.1h ['$' for help]"
std::string FormatError(int code);                    // "error:9"
std::string FormatAlarm(int code);                    // "ALARM:1"
std::string FormatFeedback(std::string_view type, std::string_view text);  // "[MSG:...]"
std::string FormatSetting(int number, double value, int decimals);         // "$100=250.000"
// Fixed-point text as Grbl prints it ("-0.000" only for negative values that round to zero).
std::string FormatNumber(double value, int decimals);

// ---- commands the host sends (each line ends with LF) -------------------------------------------
inline constexpr std::string_view kWake = "\r\n\r\n";  // Grbl answers each empty line with ok
std::string EncodeLine(std::string_view command);      // command + "\n"
std::string EncodeHome();                              // "$H\n"
std::string EncodeUnlock();                            // "$X\n"
std::string EncodeSettingsQuery();                     // "$$\n"
std::string EncodeSettingWrite(int number, double value, int decimals = 3);

struct AxisTarget {
  char axis = 'X';
  std::string value;  // mm, already formatted (see StepsToMillimetres)
};
enum class JogMode {
  kIncremental,      // $J=G91 G21 X.. F..: relative to the current position
  kMachineAbsolute,  // $J=G53 G21 X.. F..: absolute in machine coordinates (MPos), whatever WCO
};
// "$J=G91 G21 X1.000 F600.000\n". feed_mm_min > 0; at least one axis; letters X, Y, Z.
Result<std::string> EncodeJog(JogMode mode, const std::vector<AxisTarget>& targets,
                              double feed_mm_min);
// "G90 G1 X10.000 F600.000\n" (G91 when !absolute). A G-code move, not a jog: it changes the
// parser's modal state and is stopped by feed hold + soft reset (the driver uses jogs).
Result<std::string> EncodeLinearMove(bool absolute, const std::vector<AxisTarget>& targets,
                                     double feed_mm_min);

// ---- steps <-> millimetres ---------------------------------------------------------------------
// Grbl's read_float (nuts_bolts.c) on an 8-bit AVR: optional sign, digits with at most one '.',
// no exponent; only the first kMaxNumberDigits digits count (leading zeros included), the rest
// are dropped; arithmetic in float. Advances `pos`; nullopt when there is no digit.
std::optional<double> ReadGrblFloat(std::string_view text, std::size_t& pos);
// Grbl's mm -> steps of a target: lround(mm * steps_per_mm), both float.
std::int64_t GrblStepsOf(double mm, double steps_per_mm);
// The shortest text with 3 to 6 decimals that Grbl (ReadGrblFloat, GrblStepsOf) turns into
// exactly `steps`, or an Error (kInvalidArgument) when there is none.
Result<std::string> StepsToMillimetres(std::int64_t steps, double steps_per_mm);
// A reported position back to steps: llround(mm * steps_per_mm). Exact as long as the report
// resolves a step, i.e. steps_per_mm * 10^-decimals < 1 (see ReportResolvesSteps).
std::int64_t MillimetresToSteps(double mm, double steps_per_mm);
bool ReportResolvesSteps(double steps_per_mm, bool report_inches);

}  // namespace probecal::traverse::grbl
