// Shared by the synthetic-flight tests: noise-free options and small geometry helpers.
#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "probecal/core/sim/options.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"

namespace probecal::sim::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

// A short, noise-free orbit in a steady 5 m/s wind (laminar).
inline FlightSimulationOptions QuietOrbit(double duration_s = 120.0) {
  FlightSimulationOptions o;
  o.duration_s = duration_s;
  o.sensors.noise = false;
  return o;
}

// body -> NED, 3-2-1 from degrees.
inline Eigen::Matrix3d BodyToNedDeg(double yaw_deg, double pitch_deg, double roll_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline Eigen::Matrix3d TruthAttitude(const FlightTruth& t, std::size_t i) {
  return BodyToNedDeg(t.yaw_deg[i], t.pitch_deg[i], t.roll_deg[i]);
}

}  // namespace probecal::sim::testing
