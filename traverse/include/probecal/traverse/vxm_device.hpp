// Simulated Velmex VXM controller (REFERENCE §5): the device side of the protocol as a pure,
// clock-driven SimulatedDevice, served on a pty by ServeOnPty. It reuses vxm_codec.hpp.
//
// Model:
// - Power-on state is jog mode (V answers 'J'); F / E enter on-line mode (E echoes every command
//   character except CR/LF, UNVERIFIED). Program commands and R are ignored unless on-line.
// - Input is a byte stream: a single-character immediate command (F E Q J C R N K D V X Y Z T ?)
//   acts as soon as it arrives at the start of a token; other tokens (S, A, I, IA, setL, O, res,
//   rst) end at ',', ' ', CR or LF. Program tokens are stored; R runs the stored program once.
//   While a program runs, program tokens are ignored. Unknown tokens are ignored silently.
// - Instructions run one after another. A move is a trapezoid: speed S (steps/s), acceleration
//   A * accel_unit_steps_s2. Time comes only from the `now` passed to Receive/Poll.
// - Stage positions are physical steps; each motor's position register reads physical - offset.
//   At power-on every register reads 0 while the stage stands at initial_steps (unknown to the
//   host). IAmM-0 and N move the offset. Limit switches sit at physical positions; reaching one
//   stops the motor at once, sends 'O' with O1/O3 and ends the program with O2/O3 (except
//   ImM0 / ImM-0 homing, which run to the switch and never stop the program).
// - '^' is sent when a program ends by itself (also when O2/O3 ended it); not after K, D or an
//   emergency stop (UNVERIFIED: the REFERENCE says only "when it finishes").
// - V: 'J' off-line, 'B' while a program runs (also while a stalled motor never arrives), else
//   'R'. X/Y/Z/T: sign + 7 digits + CR, also during motion. '?': the limit byte (§5.3).
//   'O' alone answers the over-travel setting as one digit + CR (UNVERIFIED format).
// Faults are injected by the thread-safe setters below (tests call them via
// DeviceServer::WithDevice); the ones that act on motion take effect at the `now` of the next
// Receive/Poll. ClearFaults() removes all of them (a stalled program still needs K).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "probecal/traverse/simulated_device.hpp"
#include "probecal/traverse/simulated_signals.hpp"
#include "probecal/traverse/vxm_codec.hpp"
#include "probecal/traverse/vxm_motion.hpp"

namespace probecal::traverse {

struct VxmDeviceOptions {
  int motors = 2;  // 1..4
  // Physical positions of the switches, steps, per motor (index motor - 1).
  std::array<double, 4> limit_negative_steps{0.0, 0.0, 0.0, 0.0};
  std::array<double, 4> limit_positive_steps{20000.0, 20000.0, 20000.0, 20000.0};
  // Physical start positions; default: deterministic pseudo-random between the switches
  // (a stage that was never homed), derived from `seed`.
  std::optional<std::array<double, 4>> initial_steps;
  std::uint32_t seed = 20240611;
  double accel_unit_steps_s2 = vxm::kAccelUnitStepsS2;  // UNVERIFIED unit of A
  int power_on_speed_steps_s = 2000;                    // UNVERIFIED defaults
  int power_on_accel_setting = 2;
  // Receives the physical positions (steps) of motors 1..motors on every Receive/Poll.
  std::shared_ptr<MotorPositions> positions;

  [[nodiscard]] Status Validate() const;
};

class VxmDevice final : public SimulatedDevice {
 public:
  explicit VxmDevice(VxmDeviceOptions options = {});

  void Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) override;
  void Poll(Nanoseconds now, std::vector<std::uint8_t>& out) override;
  [[nodiscard]] std::optional<Nanoseconds> NextEventTime() const override;
  [[nodiscard]] bool WantsDisconnect() const override;

  // ---- fault injection (thread-safe; effective at the next Receive/Poll time) ----
  // Stop answering (all output is dropped) while motion goes on.
  void SetNoReply(bool on);
  // Answer the next query (V, X..T, ?, O) with pseudo-random bytes instead of the reply.
  void InjectGarbage();
  void InjectDisconnect();
  // A limit switch of `motor` activates now (latched until ClearFaults): the motor stops.
  void TripLimit(int motor, bool positive);
  // `motor` stops moving; the running program never ends (V keeps answering 'B').
  void Stall(int motor);
  // All motors stop at once, the program is aborted, the controller drops to jog mode.
  void EmergencyStop();
  void ClearFaults();

  // ---- inspection (thread-safe) ----
  [[nodiscard]] double PhysicalSteps(int motor) const;  // at the last Receive/Poll time
  [[nodiscard]] bool online() const;
  [[nodiscard]] bool running() const;

 private:
  struct Motor {
    double position = 0.0;  // physical steps, valid while the motor has no active segment
    double offset = 0.0;    // register = physical - offset
    int speed = 2000;
    int accel = 2;
    int limit_mode = 0;
    bool tripped_negative = false;
    bool tripped_positive = false;
    bool stalled = false;
  };

  void AdvanceTo(Nanoseconds now);
  void HandleByte(char c, Nanoseconds now);
  void HandleImmediate(char c, Nanoseconds now);
  void HandleToken(const std::string& token, Nanoseconds now);
  void Execute(const vxm::Instruction& in, Nanoseconds at);
  void StartMove(int motor, double direction, double distance, bool homing, Nanoseconds at,
                 double start_speed = 0.0);
  void FinishSegment();
  void EndProgram(bool send_caret);
  void StopAll(Nanoseconds now);  // immediate stop, program aborted
  void Decelerate(Nanoseconds now);
  void ApplyPendingFaults(Nanoseconds now);
  void Reply(std::string_view bytes);
  void ReplyQuery(std::string_view reply);
  void Publish(Nanoseconds now);
  [[nodiscard]] double Physical(int motor, Nanoseconds t) const;
  [[nodiscard]] bool LimitActive(int motor, bool positive, double position) const;
  [[nodiscard]] std::uint32_t NextRandom();

  mutable std::mutex mutex_;
  VxmDeviceOptions options_;
  std::array<Motor, 4> motors_{};
  bool online_ = false;
  bool echo_ = false;
  int over_travel_ = 0;
  std::string token_;
  std::vector<vxm::Instruction> program_;
  std::vector<vxm::Instruction> running_program_;
  std::size_t pc_ = 0;
  bool running_ = false;
  bool caret_at_end_ = true;
  Nanoseconds cursor_{0};  // time at which the next instruction starts
  Nanoseconds last_now_{0};
  vxm::MotionSegment segment_;
  std::vector<std::uint8_t> outbox_;
  bool no_reply_ = false;
  bool garbage_next_ = false;
  bool disconnect_ = false;
  int pending_trip_motor_ = 0;
  bool pending_trip_positive_ = false;
  int pending_stall_motor_ = 0;
  bool pending_estop_ = false;
  std::uint32_t random_state_ = 1;
};

}  // namespace probecal::traverse
