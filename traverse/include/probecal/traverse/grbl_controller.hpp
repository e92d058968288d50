// GRBL 1.1 driver (REFERENCE §6): MotionController over a Transport, built on grbl_codec.hpp.
// Motor 1 = X (pitch), 2 = Y (yaw), 3 = Z.
//
// Units: Grbl works in mm; the driver reads $100..$102 (steps/mm) with `$$` at Connect and
// converts exactly: a target of N steps is sent as the shortest mm text that Grbl's own
// read_float + lround(mm x steps/mm) turns back into N (grbl::StepsToMillimetres), and reported
// positions are llround(mm x steps/mm) — exact while a report resolves one step (steps/mm < 1000
// with $13=0), which every per-motor call checks (kUnsupported otherwise, unless
// require_step_resolution is off). Relative moves add to Grbl's float parser position, exact
// while |position| x steps/mm stays below ~10^6 steps.
//
// Connect(): "\r\n\r\n" wake; up to wake_timeout for the boot welcome (an Arduino resets when the
// port opens; one that does not answers ok per empty line); then always a soft reset, whose
// welcome syncs the stream (Grbl flushes its input on reset; a machine left moving stops with
// ALARM:3); version check (1.1x), `$$`, `?`.
//
// Zero: MotorStatus positions count from where homing left the machine, so Home() ends at 0 as
// MotionController promises: the driver takes Grbl's MPos at the end of homing as its origin (it
// is 0 with HOMING_FORCE_SET_ORIGIN; Grbl's default leaves -pull-off, or -max travel + pull-off).
// Before the first homing the origin is MPos 0 (Grbl's power-up count).
//
// Moves are jogs: MoveAbsolute sends `$J=G53 G21 X.. F..` (machine coordinates, whatever the work
// offset), MoveRelative `$J=G91 G21 X.. F..`; the feed is Configure's speed. Jogs leave the G-code
// parser's modes alone and are cancelled without a reset. Grbl answers `ok` when the jog is
// planned, not when it ends: QueryStatus (`?`) tells when the motor is at rest.
//
// Stop(): nothing when Grbl reports Idle; otherwise `!` feed hold. A jog decelerates and is flushed
// (Idle); a G-code move decelerates to Hold:0 and is then flushed by a soft reset (0x18), which
// keeps the position because nothing moves any more. During homing there is no hold: Stop() resets
// (ALARM:6, position lost). Kill(): soft reset at once (ALARM:3 when moving; every motor becomes
// unhomed). Home(m): Grbl homes all axes of its homing cycle with `$H`; Home(1) therefore homes X,
// Y and Z and marks all motors homed when `ok` arrives. `?` is not answered during homing, so
// QueryStatus reports "moving" until `ok` (or an alarm) arrives, waiting homing_poll_wait for it.
//
// State machine (state()):
//   kDisconnected --Connect--> kReady | kAlarm (power-up lock when $22=1)
//   kReady --Move*--> kMoving --QueryStatus sees Idle / Stop--> kReady
//   kReady | kAlarm | kResetRequired --Home--> kHoming --ok--> kReady (all homed)
//                                                      --ALARM:6..9--> kAlarm
//   any --ALARM:1|2 (hard/soft limit)--> kResetRequired: Grbl ignores everything but 0x18; Home()
//        and Kill() reset it first; QueryStatus reports the alarm from memory.
//   any --ALARM:3..9, reset seen, lock message--> kAlarm: only Home() (or an explicit Unlock())
//        leaves it; the driver never sends $X on its own (unlock_at_connect only at Connect, and
//        only for the power-up lock).
//   any --transport disconnected--> kDisconnected.
// "homed" is cleared by every alarm that loses the position (1, 3, 6..10), by a controller reset
// the driver did not ask for (e-stop, power cycle), by Kill(), by a lost or unintelligible reply
// and by a disconnect. Every Error names the port (Error::file); MotorStatus::fault_text too.
// Not thread-safe: one thread drives one controller (the axis layer).
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/grbl_codec.hpp"
#include "probecal/traverse/motion_controller.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {

struct GrblControllerOptions {
  Milliseconds reply_timeout{500};  // real time for each reply
  // Clock time between status polls while Stop() waits (REFERENCE §6: poll at most 5 Hz).
  Nanoseconds poll_interval = std::chrono::milliseconds(200);
  Milliseconds wake_timeout{2500};    // real time for the boot welcome after the wake
  Milliseconds homing_poll_wait{20};  // real time QueryStatus waits for $H's ok
  Nanoseconds stop_timeout = std::chrono::seconds(10);     // clock time to come to rest
  Nanoseconds homing_timeout = std::chrono::seconds(120);  // clock time for $H
  Nanoseconds stall_timeout = std::chrono::seconds(2);     // Run/Jog with an unchanged position
  bool unlock_at_connect = false;       // $X the power-up alarm lock (never after an alarm code)
  bool write_settings = true;           // Configure writes $120.. and $23 when they differ
  bool require_step_resolution = true;  // refuse axes whose reports cannot resolve one step
};

// The serial line Grbl 1.1 uses (grbl/config.h: 115200 baud; 8N1): pass to OpenTransport.
inline SerialSettings GrblSerialSettings() {
  SerialSettings settings;
  settings.baud = 115200;
  return settings;
}

enum class GrblLinkState { kDisconnected, kReady, kMoving, kHoming, kAlarm, kResetRequired };
std::string_view ToString(GrblLinkState state);

class GrblController final : public MotionController {
 public:
  GrblController(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                 GrblControllerOptions options = {});

  Status Connect() override;
  Status Configure(const MotorSettings& settings) override;
  Status Home(int motor) override;
  Status MoveAbsolute(int motor, std::int64_t steps) override;
  Status MoveRelative(int motor, std::int64_t steps) override;
  Status Stop() override;
  Status Kill() override;
  Result<MotorStatus> QueryStatus(int motor) override;
  [[nodiscard]] std::string_view port() const override { return transport_->port(); }
  [[nodiscard]] std::string_view model() const override { return "GRBL 1.1"; }

  // Operator's explicit unlock ($X) of an alarm: motion is allowed again, motors stay unhomed.
  Status Unlock();
  [[nodiscard]] GrblLinkState state() const { return state_; }
  [[nodiscard]] const std::string& firmware_version() const { return version_; }
  [[nodiscard]] double steps_per_mm(int axis_index) const;
  [[nodiscard]] const std::map<int, double>& settings() const { return settings_; }

 private:
  using Clk = std::chrono::steady_clock;
  // grbl_controller_io.cpp
  std::unexpected<Error> Fail(ErrorCode code, const std::string& message) const;
  Status Write(std::string_view bytes);
  Result<std::optional<std::string>> ReadLine(Clk::time_point deadline);
  Result<grbl::Message> ReadMessage(std::string_view what, Milliseconds timeout);
  Status Drain(Milliseconds wait = Milliseconds{0});
  void Note(const grbl::Message& message);
  Status Command(const std::string& line);
  Result<std::optional<grbl::StatusReport>> PollStatus();
  Status SoftReset(bool keeps_position);
  std::unexpected<Error> LinkFailure(const Error& error);
  // grbl_controller.cpp
  Result<int> Axis(int motor);
  Status RequireConnected() const;
  Status Jog(int axis, grbl::JogMode mode, std::int64_t steps);
  Status ApplyReport(const grbl::StatusReport& report);
  Status CheckStall(const grbl::StatusReport& report);
  MotorStatus StatusOf(int axis) const;
  std::string AlarmDescription() const;  // "ALARM:1 hard limit ...", "" when none
  std::string FaultText() const;         // the same, prefixed by the port
  void Unhome() { homed_ = {}; }
  Status ReadSettings();

  std::unique_ptr<Transport> transport_;
  std::shared_ptr<Clock> clock_;
  GrblControllerOptions options_;
  std::string input_;  // bytes read, not yet a complete line

  GrblLinkState state_ = GrblLinkState::kDisconnected;
  std::string version_;
  std::map<int, double> settings_;
  std::array<bool, grbl::kAxisCount> homed_{};
  std::array<double, grbl::kAxisCount> feed_mm_min_{};
  std::array<int, grbl::kAxisCount> direction_{};          // of the last move: attributes a Pn pin
  int last_axis_ = -1;                                     // axis of the last move (hard limit)
  std::array<std::int64_t, grbl::kAxisCount> position_{};  // from origin_, steps
  std::array<std::int64_t, grbl::kAxisCount> origin_{};    // MPos (steps) after homing
  bool origin_pending_ = false;  // homing ended: take the next report's MPos as origin
  std::optional<std::vector<double>> work_offset_;
  std::optional<grbl::StatusReport> last_report_;
  int alarm_code_ = 0;
  bool reset_seen_ = false;      // the controller restarted without being asked
  bool expect_welcome_ = false;  // a soft reset the driver sent
  bool resync_ = false;          // discard input before the next exchange
  std::optional<std::string> homing_error_;
  Nanoseconds homing_started_{0};
  std::optional<std::array<std::int64_t, grbl::kAxisCount>> stall_position_;
  Nanoseconds stall_since_{0};
};

}  // namespace probecal::traverse
