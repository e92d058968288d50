// Velmex VXM driver: MotionController over a Transport (REFERENCE §5), using vxm_codec.hpp.
// Each Home/Move sends one program line "C,S..,A..,<moves>,R"; QueryStatus polls V, the
// motor's position (X/Y/Z/T) and the limit byte '?'. The controller is used from one thread.
//
// State machine (phase_):
//   kOffline  --Connect(): F, V until 'R' ('J': F again; 'B': wait), O<setting>--> kIdle
//   kIdle     --Home(m)-->         kHoming(m)   (homed[m] cleared)
//   kIdle     --MoveAbsolute/MoveRelative(m)--> kMoving(m)
//   kHoming/kMoving --Stop() (D)--> kStopping(m)
//   kHoming/kMoving/kStopping --QueryStatus sees V = 'R'--> kIdle; on leaving kHoming the
//             motor is homed when its home switch is active and its register reads 0
//   kMoving   --'O' received, or the switch ahead active at the end--> error once, homed[m]
//             cleared (a limit stopped the move: the step count no longer matches the stage)
//   any       --Kill() (K)--> kIdle, every motor unhomed
//   any       --V = 'J' (reset or emergency stop)--> kOffline, every motor unhomed, error
//   any       --no reply, garbled reply, transport error--> kLost, every motor unhomed, error;
//             kLost behaves like kIdle once V answers 'R' (while 'B', every motor is "moving")
// A Home/Move outside kIdle first asks V and is refused while the controller is busy. Every
// program, D and K is followed by a V, so a command returns only once the controller has read
// it (the move starts at a known time; a dead line fails the command itself).
// Asynchronous '^' (program end) and 'O' (limit hit, with O1/O3) may arrive before any reply;
// they are stripped and counted (vxm::TakeAsync). Every Error names the port (Error::file).
// A limit hit is reported as an Error once (MotorStatus::fault_code stays 0: the VXM has no
// fault codes); later polls show the switch in limit_negative / limit_positive and homed false.
// Stop() and Kill() are sent in any phase, even off-line (safety first).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/motion_controller.hpp"
#include "probecal/traverse/transport.hpp"
#include "probecal/traverse/vxm_codec.hpp"

namespace probecal::traverse {

struct VxmControllerOptions {
  int motors = 4;                   // motors 1..motors may be used
  Milliseconds reply_timeout{500};  // real time for each reply
  Milliseconds write_timeout{500};
  Nanoseconds poll_interval = std::chrono::milliseconds(50);  // Connect's V polling (Clock)
  Nanoseconds ready_timeout = std::chrono::seconds(10);       // Clock time Connect waits for 'R'
  int online_attempts = 3;         // F re-sent this often when V answers 'J'
  Milliseconds limit_settle{30};   // lone '^'/'O' before a '?' reply: wait this long
  Milliseconds resync_quiet{20};   // after a garbled reply: discard until this quiet
  Milliseconds resync_limit{200};  // ... but at most this long
  int over_travel_setting = 3;     // O3: send 'O' and stop the program on a limit hit

  [[nodiscard]] Status Validate() const;
};

class VxmController final : public MotionController {
 public:
  VxmController(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                VxmControllerOptions options = {});

  Status Connect() override;
  Status Configure(const MotorSettings& settings) override;
  Status Home(int motor) override;
  Status MoveAbsolute(int motor, std::int64_t steps) override;
  // A zero-step move succeeds without sending anything (I1M0 would mean "to the + limit").
  Status MoveRelative(int motor, std::int64_t steps) override;
  Status Stop() override;
  Status Kill() override;
  Result<MotorStatus> QueryStatus(int motor) override;
  [[nodiscard]] std::string_view port() const override { return port_; }
  [[nodiscard]] std::string_view model() const override { return "Velmex VXM"; }

  enum class Phase { kOffline, kIdle, kHoming, kMoving, kStopping, kLost };
  [[nodiscard]] Phase phase() const { return phase_; }

 private:
  struct Axis {
    int speed = 2000;  // S setting
    int accel = 2;     // A setting
    HomeDirection home = HomeDirection::kNegative;
    bool homed = false;
    std::optional<std::int64_t> last_position;
  };

  Status CheckMotor(int motor) const;
  Status EnsureIdle();
  Status StartProgram(int motor, std::span<const vxm::Instruction> motion, Phase phase,
                      int direction);
  Status Send(std::string_view line);
  Status Confirm(std::string_view what);  // V after a command: heard, and still on-line
  Status Drain();
  Result<vxm::ControllerState> QueryState();
  Result<std::int64_t> QueryPosition(int motor);
  Result<std::uint8_t> QueryLimits();
  Result<std::size_t> ReadSome(Milliseconds timeout, char query);
  template <class T, class Take>
  Result<T> Ask(char query, Take&& take);
  Status Finish(int motor, const vxm::LimitInputs& limits, std::int64_t position);
  std::unexpected<Error> Fail(ErrorCode code, std::string message) const;
  std::unexpected<Error> Lost(ErrorCode code, std::string message);
  std::unexpected<Error> Garbled(const Error& codec_error);
  void UnhomeAll();

  std::unique_ptr<Transport> transport_;
  std::shared_ptr<Clock> clock_;
  VxmControllerOptions options_;
  std::string port_;
  std::array<Axis, vxm::kMaxMotors> axes_{};
  Phase phase_ = Phase::kOffline;
  int active_motor_ = 0;  // motor of the running program; 0 = unknown
  int direction_ = 0;     // its direction (+1/-1), 0 = unknown
  bool limit_reported_ = false;
  std::string rx_;  // received, not yet parsed
  vxm::AsyncEvents events_;
};

}  // namespace probecal::traverse
