// The airframe's kinematics (internal to core/src/sim).
//
// The aircraft flies its commanded airspeed V through the air along the commanded ground track.
// Its response to the wind is a first-order lag: W_f, the lagged wind at the probe tip, sets the
// wind triangle, so the ground velocity is V_g = W_f + V_a with V_a (|V_a| = V) chosen such that
// V_g lies along the track t(sigma) and its vertical part is the scheduled climb rate. Slow gusts
// therefore move the heading (crab) and the pitch; fast gusts (W - W_f) reach the probe as changes
// of alpha, beta and airspeed. The roll is the coordinated bank of the commanded turn,
// phi = atan(V dchi/dt / g), chi the air-relative heading of the triangle with the mean wind. Yaw
// and pitch put V_a at the trim angle of attack with zero sideslip in the banked body axes.
// Body rates are the angular velocity of this attitude history: the rotation between attitudes a
// small time step before and after, from the known time derivatives of sigma and W_f.
#pragma once

#include <Eigen/Core>

#include "probecal/core/sim/options.hpp"
#include "probecal/core/sim/wind_field.hpp"
#include "trajectory.hpp"

namespace probecal::sim::detail {

inline constexpr double kGravity = 9.80665;

struct WindTriangle {
  Eigen::Vector3d air_velocity;     // V_a, NED
  Eigen::Vector3d ground_velocity;  // V_g = W_f + V_a, NED
  double ground_speed = 0.0;        // horizontal |V_g| = d sigma / dt
};

struct Attitude {
  double yaw = 0.0, pitch = 0.0, roll = 0.0;  // rad
  Eigen::Matrix3d body_to_ned = Eigen::Matrix3d::Identity();
};

// 3-2-1: body_to_ned = Rz(yaw) Ry(pitch) Rx(roll) (the transpose is L_BI of paper 001 Eq. 7).
Eigen::Matrix3d BodyToNed(double yaw, double pitch, double roll);

class Airframe {
 public:
  Airframe(const FlightSimulationOptions& options, const WindField& field);

  [[nodiscard]] WindTriangle Solve(double sigma, double t, const Eigen::Vector3d& wind) const;
  [[nodiscard]] Attitude AttitudeAt(double sigma, double t, const Eigen::Vector3d& wind_f) const;
  // Body rates (rad/s) at the state, given d(wind_f)/dt.
  [[nodiscard]] Eigen::Vector3d BodyRates(double sigma, double t, const Eigen::Vector3d& wind_f,
                                          const Eigen::Vector3d& wind_f_rate) const;

  [[nodiscard]] const GroundTrack& track() const { return track_; }
  [[nodiscard]] const HeightSchedule& schedule() const { return schedule_; }

 private:
  [[nodiscard]] double PlannedHeading(double sigma, double t) const;
  const WindField& field_;
  GroundTrack track_;
  HeightSchedule schedule_;
  TrajectoryOptions trajectory_;  // the commanded airspeed schedule
  double alpha_trim_;
};

}  // namespace probecal::sim::detail
