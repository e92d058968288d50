// A five-hole probe with a hemispherical tip in potential flow: known analytic hole pressures,
// used as the simulated probe of the rig simulator and as a reference model in tests.
//
// Potential flow around a sphere gives the surface pressure
//     P = Ps + q (1 - 9/4 sin^2 psi),
// psi the angle between the hole's outward normal and the direction the air comes from. In body
// axes (x forward, y starboard, z down) the centre hole's normal is [1, 0, 0] and the side holes
// sit at the hole angle d from the axis: right [cos d, sin d, 0], left [cos d, -sin d, 0],
// down [cos d, 0, sin d], up [cos d, 0, -sin d]. The air arrives from BodyDirection(angles)
// (flow_angles.hpp), so cos psi = n . BodyDirection. Without separation the leeward side recovers
// pressure, which real probes do not: trust the model up to ~50 deg cone.
#pragma once

#include <array>

#include <Eigen/Core>

#include "probecal/core/coefficients.hpp"
#include "probecal/core/flow_angles.hpp"

namespace probecal {

class HemisphereProbeModel {
 public:
  explicit HemisphereProbeModel(double hole_angle_deg = 45.0);

  // Hole pressures for dynamic pressure q and static pressure ps (same reference as the result).
  [[nodiscard]] HolePressures Pressures(const FlowAngles& angles, double q, double ps) const;
  [[nodiscard]] HolePressures PressuresDeg(double alpha_deg, double beta_deg, double q,
                                           double ps) const;
  [[nodiscard]] double hole_angle_deg() const { return hole_angle_deg_; }

 private:
  double hole_angle_deg_;
  std::array<Eigen::Vector3d, 5> normals_;  // centre, right, left, down, up
};

}  // namespace probecal
