#include "probecal/core/flow_angles.hpp"

#include <cmath>

namespace probecal {

FlowAngles FlowAnglesFromConeRoll(const ConeRoll& cone_roll) {
  const double t = std::tan(cone_roll.cone_rad);
  return FlowAngles{std::atan(t * std::sin(cone_roll.roll_rad)),
                    std::atan(t * std::cos(cone_roll.roll_rad))};
}

ConeRoll ConeRollFromFlowAngles(const FlowAngles& angles) {
  const double ta = std::tan(angles.alpha_rad);
  const double tb = std::tan(angles.beta_rad);
  const double radial = std::hypot(ta, tb);
  if (radial == 0.0) return ConeRoll{0.0, 0.0};
  return ConeRoll{std::atan(radial), std::atan2(ta, tb)};
}

Eigen::Vector3d BodyDirection(const FlowAngles& angles) {
  const Eigen::Vector3d d(1.0, std::tan(angles.beta_rad), std::tan(angles.alpha_rad));
  return d / d.norm();
}

FlowAngles FlowAnglesFromBodyVelocity(const Eigen::Vector3d& velocity) {
  return FlowAngles{std::atan2(velocity.z(), velocity.x()), std::atan2(velocity.y(), velocity.x())};
}

}  // namespace probecal
