// Rotations of the wind equation (paper 001 Eqs. 7 and 12), in the one convention of the flight
// pipeline (flight/streams.hpp): NED navigation frame, body x forward, y starboard, z down, 3-2-1
// Euler angles yaw psi, pitch theta, roll phi.
//
// L_IB (body -> NED) = R_z(psi) R_y(theta) R_x(phi) as active rotations; its transpose L_BI is
// paper 001 Eq. 7, whose printed C12 = cos(phi) sin(psi) is a slip for cos(theta) sin(psi)
// (REFERENCE 0.1). The probe's mounting uses the same 3-2-1 construction: probe axes -> body
// axes from the mounting yaw, pitch and roll of the probe relative to the body.
//
// Euler-angle rates are not body rates (paper 001 writes Omega = [theta', phi', psi']): for INS
// outputs without body rates, BodyRatesFromEuler gives p, q, r from the rates of the angles.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::wind {

// L_IB: body -> NED for yaw, pitch, roll in radians.
Eigen::Matrix3d BodyToNed(double yaw_rad, double pitch_rad, double roll_rad);

// How the probe sits on the airframe: the rotation of the probe axes (x along the probe, into
// the air) relative to the body axes, as 3-2-1 angles in degrees. All zero: aligned with x_B.
struct ProbeMounting {
  double roll_deg = 0.0;
  double pitch_deg = 0.0;  // > 0: probe tip points above the body x axis
  double yaw_deg = 0.0;    // > 0: probe tip points to starboard
};

// L_BA: probe axes -> body axes.
Eigen::Matrix3d ProbeToBody(const ProbeMounting& mounting);

// Body rates (p, q, r) from Euler angles (rad) and their rates (rad/s):
//   p = phi' - psi' sin(theta)
//   q = theta' cos(phi) + psi' cos(theta) sin(phi)
//   r = -theta' sin(phi) + psi' cos(theta) cos(phi)
Eigen::Vector3d BodyRatesFromEuler(double pitch_rad, double roll_rad, double yaw_rate,
                                   double pitch_rate, double roll_rate);

// The same over a series: the Euler rates are the derivatives of the angle series (degrees;
// yaw and roll unwrapped first) by the three-point formula on the (non-uniform) times, one-sided
// at the ends. Outputs in rad/s, each the size of time_s (resized; capacity kept). Times must
// increase strictly; NaN angles give NaN rates at and next to them.
Status BodyRatesFromEulerSeries(std::span<const double> time_s, std::span<const double> yaw_deg,
                                std::span<const double> pitch_deg, std::span<const double> roll_deg,
                                std::vector<double>& p_rad_s, std::vector<double>& q_rad_s,
                                std::vector<double>& r_rad_s);

}  // namespace probecal::wind
