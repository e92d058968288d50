// Flow-angle conventions, written once for the whole code base.
//
// Body axes of the probe: x along the probe axis, pointing forward (into the oncoming air), y to
// starboard (right), z down. The relative velocity U_r is the velocity of the probe relative to the
// air (paper 001, Eq. 5: U_r = U_S - U); its body components are
//     [u, v, w] = |U_r| / D * [1, tan(beta), tan(alpha)],   D = sqrt(1 + tan^2 alpha + tan^2 beta)
// (paper 001, Eqs. 10-11, with the 3-vector slip corrected). So alpha > 0 means the air arrives
// from below (it presses on the lower hole) and beta > 0 means it arrives from starboard.
//
// Wind-tunnel files (Aeroprobe PCF) give the cone angle theta (between probe axis and flow) and the
// roll angle phi of the flow around the axis, with v = |U| sin(theta) cos(phi) and
// w = |U| sin(theta) sin(phi). Hence tan(alpha) = tan(theta) sin(phi) and
// tan(beta) = tan(theta) cos(phi); both directions below are exact (no small-angle step).
#pragma once

#include <Eigen/Core>

namespace probecal {

struct ConeRoll {
  double cone_rad = 0.0;  // theta in [0, pi/2)
  double roll_rad = 0.0;  // phi in (-pi, pi]; 0 when cone is 0
};

struct FlowAngles {
  double alpha_rad = 0.0;  // angle of attack (pitch plane), (-pi/2, pi/2)
  double beta_rad = 0.0;   // sideslip (yaw plane), (-pi/2, pi/2)
};

FlowAngles FlowAnglesFromConeRoll(const ConeRoll& cone_roll);
ConeRoll ConeRollFromFlowAngles(const FlowAngles& angles);

// Unit vector along [1, tan(beta), tan(alpha)] (direction of U_r in body axes).
Eigen::Vector3d BodyDirection(const FlowAngles& angles);

// Inverse of BodyDirection for any vector with u > 0 (its length is ignored).
FlowAngles FlowAnglesFromBodyVelocity(const Eigen::Vector3d& velocity);

}  // namespace probecal
