// One stage of the traverse in degrees, above a MotionController motor in steps: degrees <->
// steps (motor step angle and gearing), soft limits, backlash handling (every target approached
// from the same side), homing, and a motion timeout of distance/speed plus margin. Waiting polls
// the controller on the Clock, so it runs in virtual time under test.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>

#include "probecal/core/clock.hpp"
#include "probecal/core/error.hpp"
#include "probecal/traverse/emergency_stop.hpp"
#include "probecal/traverse/motion_controller.hpp"

namespace probecal::traverse {

enum class ApproachSide { kFromBelow, kFromAbove };

struct AxisConfig {
  std::string name = "pitch";
  int motor = 1;
  // Motor steps per stage degree: (1 / step angle in deg) * gear ratio * microstepping. The lab's
  // Vexta motors step 0.36 deg: 2.7778 steps/deg direct, times the gearing.
  double steps_per_degree = 1.0 / 0.36;
  double min_deg = -20.0;  // soft limits on the stage reading
  double max_deg = 20.0;
  double home_deg = -25.0;  // stage reading at the reference (home) switch
  HomeDirection home_direction = HomeDirection::kNegative;
  double speed_deg_s = 5.0;
  double accel_deg_s2 = 20.0;
  double backlash_deg = 0.0;  // overshoot beyond the target before approaching it
  ApproachSide approach = ApproachSide::kFromBelow;
  double timeout_factor = 1.5;  // motion timeout = factor * planned time + margin
  double timeout_margin_s = 2.0;
  double poll_interval_s = 0.05;
  double home_travel_deg = 60.0;  // farthest the reference run may have to travel

  [[nodiscard]] Status Validate() const;
  [[nodiscard]] MotorSettings Motor() const;
};

struct AxisStatus {
  // The stage reading from the controller's step count. Before the axis is homed (and after an
  // emergency stop or a fault) the count is relative to wherever the controller started, so the
  // reading is not a position: show it as unknown (known_position_deg()).
  double position_deg = 0.0;
  std::int64_t position_steps = 0;
  bool moving = false;
  bool homed = false;
  bool limit_positive = false;
  bool limit_negative = false;

  [[nodiscard]] std::optional<double> known_position_deg() const {
    return homed ? std::optional<double>(position_deg) : std::nullopt;
  }
};

class Axis {
 public:
  Axis(AxisConfig config, MotionController& controller, std::shared_ptr<Clock> clock);

  [[nodiscard]] const AxisConfig& config() const { return config_; }
  [[nodiscard]] std::int64_t StepsFor(double deg) const;
  [[nodiscard]] double DegreesFor(std::int64_t steps) const;
  // Planned time of a move over `steps` (trapezoidal profile), seconds.
  [[nodiscard]] double PlannedSeconds(double steps) const;

  Status Configure();
  // Reference run; afterwards the axis reads home_deg at the switch.
  Status Home(std::stop_token stop = {});
  // Moves to a stage angle within the soft limits, approaching from the configured side; where
  // the axis stands already, nothing moves and nothing is refused. Every target (moves, flow
  // angles, sweep points) must lie inside the limits, also from beyond them (after homing the
  // stage stands on a switch outside). Only a jog (Reach::kRetreat) may step from beyond the
  // limits towards them and stop short of them: the documented retreat from a switch.
  enum class Reach { kInside, kRetreat };
  Status MoveTo(double deg, std::stop_token stop = {}, Reach reach = Reach::kInside);
  // Whether MoveTo(deg) from `from_steps` would be allowed by the soft limits (the same rule),
  // without moving: the traverse checks both axes before either moves.
  [[nodiscard]] Status CheckTarget(double deg, std::int64_t from_steps,
                                   Reach reach = Reach::kInside) const;
  Result<AxisStatus> QueryStatus();
  // Homed, and no emergency stop pressed since.
  [[nodiscard]] bool homed() const {
    return homed_ && (!estop_ || estop_->presses() == homed_at_press_);
  }
  void MarkUnhomed() { homed_ = false; }
  // The emergency stop this axis obeys (emergency_stop.hpp); none by default.
  void SetEmergencyStop(std::shared_ptr<EmergencyStop> estop) { estop_ = std::move(estop); }
  // Called with the axis' status at every poll of a move or a reference run (during which it is
  // not homed, so its reading is no position yet), on the thread that moves it; none by default.
  void SetMotionObserver(std::function<void(const AxisStatus&)> observer) {
    observer_ = std::move(observer);
  }

 private:
  // Moves to `steps` and waits until the motor stands there; `what` names the move in errors.
  Status MoveToSteps(std::int64_t steps, std::stop_token stop);
  // direction: +1 / -1 the sense of the move, 0 a reference run.
  Status WaitForStandstill(std::int64_t target, double planned_s, int direction,
                           std::stop_token stop);
  // Decelerating stop on request, then waits (bounded) for standstill; returns kCancelled.
  Status StopAndSettle();
  // Kills the motors at once (emergency stop); returns kCancelled naming the emergency stop.
  Status KillForEmergencyStop();
  [[nodiscard]] bool EmergencyStopLatched() const { return estop_ && estop_->latched(); }
  Status RefuseIfEmergencyStopped() const;
  [[nodiscard]] AxisStatus StatusFrom(const MotorStatus& st) const;
  Error Fault(const std::string& message) const;

  AxisConfig config_;
  MotionController* controller_;
  std::shared_ptr<Clock> clock_;
  bool homed_ = false;
  std::uint64_t homed_at_press_ = 0;  // the emergency stop's presses() when homed
  std::shared_ptr<EmergencyStop> estop_;
  std::function<void(const AxisStatus&)> observer_;
};

}  // namespace probecal::traverse
