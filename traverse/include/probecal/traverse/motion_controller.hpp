// A stepper-motor controller that drives the motors of the traverse (Velmex VXM, GRBL 1.1).
// Motors are numbered from 1 as the controller numbers them. Moves are started, not awaited:
// the axis layer (axis.hpp) polls QueryStatus() on its Clock and applies timeouts and safety rules.
//
// A driver is transport + pure codec (bytes in/out, unit-tested without I/O) + this state
// machine. Drivers keep the "homed" state per motor: Home() sets it when the reference switch
// was found; a limit hit, Kill(), a controller reset or a lost reply clears it, because after
// those the step count no longer matches the stage.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal::traverse {

enum class HomeDirection { kNegative, kPositive };

struct MotorSettings {
  int motor = 1;                  // 1-based, as the controller numbers its motors
  double speed_steps_s = 2000.0;  // slew speed
  double accel_steps_s2 = 8000.0;
  HomeDirection home = HomeDirection::kNegative;  // direction of the reference (limit) switch

  [[nodiscard]] Status Validate() const;
};

struct MotorStatus {
  std::int64_t position_steps = 0;
  bool moving = false;
  bool homed = false;
  bool limit_positive = false;  // switch active now
  bool limit_negative = false;
  int fault_code = 0;  // 0 = none; otherwise the controller's code (GRBL alarm N, ...)
  std::string fault_text;
};

class MotionController {
 public:
  virtual ~MotionController() = default;
  // Opens the session: mode handshake, version check; fails with the port named.
  virtual Status Connect() = 0;
  virtual Status Configure(const MotorSettings& settings) = 0;
  // Starts the reference run towards the configured switch; on arrival the position is zero.
  virtual Status Home(int motor) = 0;
  // Start a move. Absolute moves are refused (ErrorCode::kInvalidArgument) on an unhomed motor.
  virtual Status MoveAbsolute(int motor, std::int64_t steps) = 0;
  virtual Status MoveRelative(int motor, std::int64_t steps) = 0;
  // Decelerating stop of every motor; works while a move is in progress.
  virtual Status Stop() = 0;
  // Immediate stop of every motor (position may be lost: all motors become unhomed).
  virtual Status Kill() = 0;
  // Polls the controller.
  virtual Result<MotorStatus> QueryStatus(int motor) = 0;
  [[nodiscard]] virtual std::string_view port() const = 0;
  [[nodiscard]] virtual std::string_view model() const = 0;  // "Velmex VXM", "GRBL 1.1"
};

}  // namespace probecal::traverse
