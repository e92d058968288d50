// A simulated GRBL 1.1 controller (REFERENCE §6) as a SimulatedDevice: it speaks the real
// protocol through the same codec as the driver (grbl_codec.hpp), so GrblController is tested
// over a real pseudo-terminal exactly as it talks to an Arduino running Grbl.
//
// What is modelled: the welcome at power-up/connection and after a soft reset; the alarm lock at
// power-up when homing is enabled ($22=1) until $H or $X; settings $0..$132 ($$, $N=value);
// one line answered by ok or error:N at a time, with a planner of ONE motion (a second motion line
// waits, unanswered, until the first has finished — Grbl does the same when its 16-block planner
// is full); G90/G91, G20/G21, G53, G0/G1 and $J= jogs moving all axes on one straight line with
// Grbl's trapezoid (acceleration from $120.., rate from F and $110..); `?` status reports (MPos or
// WPos by $10, WCO/Ov refresh, Bf, FS, Pn); `!` feed hold (Hold:1 while decelerating, then Hold:0;
// a jog is cancelled instead), `~` resume, 0x85 jog cancel, 0x18 soft reset (ALARM:3 when in
// motion, ALARM:6 when homing); homing $H of the axes in homing_axes_mask, all at once: seek the
// switch at $25, pull off $27, locate at $24, pull off again, then MPos 0 (HOMING_FORCE_SET_ORIGIN)
// or Grbl's default origin; ALARM:9 when no switch lies within 1.5 x max travel; hard limits
// ($21=1): entering a switch zone during a move halts at once with ALARM:1 and
// [MSG:Reset to continue], after which Grbl ignores everything but a soft reset; soft limits
// ($20=1): jogs beyond travel -> error:15, G-code beyond travel -> ALARM:2.
//
// Simplifications (documented): the limit input is edge-triggered only when a switch zone is
// entered (leaving it never alarms); status reports are ignored during homing (doc); unsupported
// $ commands ($#, $N, $C, $SLP, $RST) answer error:3; arcs, M and other G codes answer error:20.
//
// Positions: GRBL counts steps from power-up (MPos 0 wherever the stage stands). The "stage" has
// a true position; switch positions and the initial position are given in the frame of a correctly
// homed machine. When Grbl halts abruptly (hard limit, reset in motion, e-stop) the stage overruns
// by abort_slip_steps, so the step count no longer matches the stage — exactly why the driver
// clears "homed". The true stage positions (steps) are published to `positions` on every
// Receive/Poll, for simulated scanners that depend on the probe's real angle.
//
// Not internally locked: DeviceServer calls Receive/Poll and WithDevice under one mutex; use
// WithDevice for InjectFault/Snapshot while served.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "probecal/traverse/grbl_codec.hpp"
#include "probecal/traverse/simulated_device.hpp"
#include "probecal/traverse/simulated_signals.hpp"

namespace probecal::traverse {

struct GrblSimulatedAxis {
  std::optional<double> switch_negative_mm = -1.0;  // true stage position of the switch
  std::optional<double> switch_positive_mm = 201.0;
  double initial_position_mm = 50.0;  // where the stage stands at power-up
};

struct GrblDeviceOptions {
  std::string version = "1.1h";
  std::map<int, double> settings;  // overrides of GrblDevice::DefaultSettings()
  std::array<GrblSimulatedAxis, grbl::kAxisCount> axes{};
  unsigned homing_axes_mask = 0b111;    // bit 0 = X
  bool homing_force_set_origin = true;  // Grbl compile option HOMING_FORCE_SET_ORIGIN
  // The first bytes after construction or a disconnect boot the board (Arduino auto-reset on
  // DTR): they are lost and the welcome follows. false: welcome at construction, bytes processed.
  bool reset_on_connect = true;
  double abort_slip_steps = 5.0;                          // stage overrun when Grbl halts abruptly
  std::array<double, grbl::kAxisCount> work_offset_mm{};  // WCO (G54/G92), reported in WCO:
  std::shared_ptr<MotorPositions> positions;              // optional; motors 1..3
};

enum class GrblFault {
  kNoReply,     // firmware hangs: input ignored, nothing sent (motion continues)
  kGarbage,     // every line Grbl sends arrives garbled (as with a wrong baud rate)
  kDisconnect,  // WantsDisconnect(): the server drops the connection
  kLimitTrip,   // a limit switch trips now: ALARM:1 + [MSG:Reset to continue], motion halts
  kStall,       // motion freezes while the state stays Run/Jog (step pulses lost)
  kEStop,       // the controller resets as after 0x18 in motion: ALARM:3, welcome, position lost
};

struct GrblDeviceSnapshot {
  grbl::MachineState state = grbl::MachineState::kIdle;
  int substate = -1;
  bool waiting_for_reset = false;                        // after ALARM:1/2
  std::array<double, grbl::kAxisCount> machine_steps{};  // Grbl's step count (MPos x steps/mm)
  std::array<double, grbl::kAxisCount> stage_steps{};    // true stage position
  int last_alarm = 0;
  int resets = 0;  // soft resets and e-stops so far
};

class GrblDevice final : public SimulatedDevice {
 public:
  // $0..$132 as documented in interface.md, except: $21=1 hard limits, $22=1 homing, $23=7
  // (all axes home towards negative), $100..$102=100 steps/mm, $110..$112=1200 mm/min,
  // $120..$122=50 mm/s^2, $130..$132=200 mm.
  static std::map<int, double> DefaultSettings();

  explicit GrblDevice(GrblDeviceOptions options = {});
  ~GrblDevice() override;
  GrblDevice(const GrblDevice&) = delete;
  GrblDevice& operator=(const GrblDevice&) = delete;

  void Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) override;
  void Poll(Nanoseconds now, std::vector<std::uint8_t>& out) override;
  [[nodiscard]] std::optional<Nanoseconds> NextEventTime() const override;
  [[nodiscard]] bool WantsDisconnect() const override;
  void Disconnected(Nanoseconds now) override;

  void InjectFault(GrblFault fault, Nanoseconds now);
  void ClearFaults();  // no reply, garbage, disconnect, stall (alarms stay until reset)
  GrblDeviceSnapshot Snapshot(Nanoseconds now);
  [[nodiscard]] double Setting(int number) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace probecal::traverse
