// Trapezoidal motion profile of one stepper move, as the simulated VXM runs it: start at speed
// u0, accelerate at `a` to the slew speed (or less, for short moves), cruise, decelerate to rest
// after `distance` steps. An infinite distance (homing towards a switch) never decelerates.
// Pure arithmetic on seconds and steps, used by the simulator (vxm_device.hpp).
#pragma once

#include <limits>

#include "probecal/core/clock.hpp"

namespace probecal::traverse::vxm {

class MotionProfile {
 public:
  static constexpr double kInfinite = std::numeric_limits<double>::infinity();

  MotionProfile() = default;
  // u0 >= 0, speed > 0, accel > 0, distance >= 0 (or kInfinite).
  MotionProfile(double u0, double speed, double accel, double distance);

  [[nodiscard]] double distance() const { return distance_; }
  // Seconds from start to rest (kInfinite when the distance is).
  [[nodiscard]] double Duration() const;
  // Steps travelled after t seconds (0 <= result <= distance).
  [[nodiscard]] double DistanceAt(double t) const;
  // Speed (steps/s) after t seconds.
  [[nodiscard]] double SpeedAt(double t) const;
  // Seconds until `s` steps have been travelled (s <= distance).
  [[nodiscard]] double TimeAt(double s) const;

 private:
  double u0_ = 0.0;
  double peak_ = 0.0;  // speed after the acceleration phase
  double accel_ = 1.0;
  double decel_ = 1.0;  // equals accel_ unless the move is too short to stop at accel_
  double distance_ = 0.0;
  double t1_ = 0.0, d1_ = 0.0;  // acceleration phase
  double tc_ = 0.0, dc_ = 0.0;  // cruise phase (kInfinite for homing)
  double t3_ = 0.0;             // deceleration phase
};

// One move of one motor in progress: physical start, direction (+1/-1), its profile, and where
// it ends (the target, or earlier at a limit switch).
struct MotionSegment {
  bool active = false;
  int motor = 0;
  double start = 0.0;
  double direction = 1.0;
  MotionProfile profile;
  double end_distance = 0.0;
  Nanoseconds t0{0};
  Nanoseconds t_end{0};  // Nanoseconds::max() when it never ends (stalled motor)
  bool hits_limit = false;
  bool homing = false;
  bool stalled = false;
  double frozen_at = 0.0;  // physical position while stalled

  // Physical position at t (t0 <= t <= t_end).
  [[nodiscard]] double PositionAt(Nanoseconds t) const;
};

}  // namespace probecal::traverse::vxm
