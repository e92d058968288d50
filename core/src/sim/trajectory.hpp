// The commanded trajectory: a horizontal ground track parameterised by its arc length sigma
// (orbit circle or racetrack with smooth curvature ramps) and a height schedule in time (constant,
// spiral up and down, or stepped levels with dwell and smooth climbs). Internal to core/src/sim.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "probecal/core/sim/options.hpp"

namespace probecal::sim::detail {

class GroundTrack {
 public:
  explicit GroundTrack(const TrajectoryOptions& options);
  // Track direction (rad, from north towards east) at arc length sigma (any real sigma).
  [[nodiscard]] double Track(double sigma) const;
  // Start point (north, east) of sigma = 0, metres from the centre.
  [[nodiscard]] Eigen::Vector2d Start() const { return start_; }

 private:
  [[nodiscard]] double TurnAngle(double u) const;  // heading change after u metres of a turn
  bool racetrack_ = false;
  double sign_ = 1.0;  // +1 clockwise (track increases), -1 counterclockwise
  double radius_ = 80.0;
  double track0_ = 0.0;
  double leg_ = 0.0, ramp_ = 0.0, turn_length_ = 0.0, lap_ = 0.0;
  Eigen::Vector2d start_ = Eigen::Vector2d::Zero();
};

class HeightSchedule {
 public:
  HeightSchedule(const TrajectoryOptions& options, double duration_s);
  [[nodiscard]] double Height(double t_s) const;     // above ground, m
  [[nodiscard]] double ClimbRate(double t_s) const;  // dHeight/dt, m/s

 private:
  struct Segment {
    double t0 = 0.0, duration = 0.0, z0 = 0.0, dz = 0.0;
    double ramp = 0.0, rate = 0.0;  // signed peak climb rate; 0 for a dwell
  };
  [[nodiscard]] const Segment& Find(double t_s) const;
  std::vector<Segment> segments_;
};

}  // namespace probecal::sim::detail
