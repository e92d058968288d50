// State of the simulated Grbl (private to traverse/src/grbl). grbl_device.cpp holds time, motion
// and real-time bytes; grbl_device_lines.cpp executes lines ($ commands, G-code, jogs, homing).
#pragma once

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "grbl_gcode.hpp"
#include "grbl_motion.hpp"
#include "probecal/traverse/grbl_device.hpp"

namespace probecal::traverse {

using Axes = std::array<double, grbl::kAxisCount>;

// One straight-line block, executed in legs (a new leg after each resume from a feed hold).
struct GrblMotion {
  bool jog = false;
  Axes from{};  // machine steps
  Axes to{};
  double length_mm = 0.0;
  double v_max = 0.0;  // mm/s
  double accel = 1.0;  // mm/s^2
  double feed_mm_min = 0.0;
  Nanoseconds leg_start{0};
  double leg_s0 = 0.0;  // path position where the leg starts
  grbl::Trapezoid leg;
  bool holding = false;  // feed hold (or jog cancel) decelerating / complete
  Nanoseconds hold_start{0};
  double hold_s0 = 0.0;
  grbl::Deceleration hold;
  std::optional<double> switch_s;  // path position where a limit switch zone is entered
};

struct GrblHomingSegment {
  Nanoseconds start{0}, end{0};
  double from = 0.0, to = 0.0;  // stage steps
};

struct GrblHoming {
  std::array<std::vector<GrblHomingSegment>, grbl::kAxisCount> segments;
  Nanoseconds end{0};
  int fail_alarm = 0;  // 9 when a switch is not found (at `end`)
};

enum class GrblEvent { kNone, kLegEnd, kHoldEnd, kSwitch, kHomingEnd };

struct GrblDevice::Impl {
  explicit Impl(GrblDeviceOptions o);

  GrblDeviceOptions options;
  std::map<int, double> settings;
  Nanoseconds time{0};
  bool boot_pending = false;

  grbl::MachineState state = grbl::MachineState::kIdle;
  int substate = -1;
  bool critical = false;  // ALARM:1/2: only a soft reset is served
  int last_alarm = 0;
  int resets = 0;
  Axes steps{};   // machine steps (Grbl's count) when at rest
  Axes offset{};  // stage = machine + offset
  Axes gc_mm{};   // parser position (machine mm)
  bool incremental = false;
  bool inches = false;
  int motion_mode = 0;
  std::optional<double> feed;
  std::optional<GrblMotion> motion;
  std::optional<GrblHoming> homing;
  std::array<bool, grbl::kAxisCount> forced_pin{};
  int wco_countdown = 0;
  int ov_countdown = 1;

  std::deque<std::string> lines;  // raw lines received, not yet executed
  std::string partial;
  std::vector<std::uint8_t> out;

  bool no_reply = false;
  bool garbage = false;
  bool disconnect = false;
  bool stall_armed = false;  // injected stall: every motion freezes
  bool stalled = false;      // the current motion is frozen
  Axes stall_steps{};

  // grbl_device.cpp
  double Set(int n) const;
  double Spm(std::size_t axis) const { return Set(100 + static_cast<int>(axis)); }
  void Emit(const std::string& line);
  void Boot();          // power-up: step count 0 where the stage stands, welcome
  void Reinitialize();  // after a reset: flush lines, welcome (+ alarm lock message)
  void BeginHold();
  void AdvanceTo(Nanoseconds now);
  std::pair<Nanoseconds, GrblEvent> NextEvent() const;
  void Fire(GrblEvent event);
  double PathS(Nanoseconds t) const;
  double PathV(Nanoseconds t) const;
  Axes MachineSteps(Nanoseconds t) const;
  Axes StageSteps(Nanoseconds t) const;
  void StopMotionAt(double s, bool abrupt);
  void StartMotion(const Axes& target_mm, double feed_mm_min, bool rapid, bool jog);
  void RealTime(std::uint8_t byte);
  void SoftReset(bool estop);
  void HardLimit(int alarm);
  void StatusReport();
  void SyncParser();
  bool InSwitchZone(std::size_t axis, double stage_steps) const;
  void Publish();
  // grbl_device_lines.cpp
  void ProcessLines();
  int ExecuteLine(const std::string& line);  // 0 ok, >0 error:N, kBlocked, kNoResponse
  int SystemCommand(const std::string& line);
  int GcodeLine(const std::string& line);
  int Jog(const std::string& line);
  int WriteSetting(const std::string& line);
  bool WithinTravel(const Axes& target_mm) const;  // soft limits ($20)
  void StartHoming();
  void FinishHoming();
  static constexpr int kBlocked = -1;
  static constexpr int kNoResponse = -2;
};

}  // namespace probecal::traverse
