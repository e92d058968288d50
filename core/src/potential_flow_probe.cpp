#include "probecal/core/potential_flow_probe.hpp"

#include <cmath>

#include "probecal/core/units.hpp"

namespace probecal {

HemisphereProbeModel::HemisphereProbeModel(double hole_angle_deg)
    : hole_angle_deg_(hole_angle_deg) {
  const double d = units::DegToRad(hole_angle_deg);
  const double c = std::cos(d);
  const double s = std::sin(d);
  normals_ = {Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(c, s, 0.0),
              Eigen::Vector3d(c, -s, 0.0), Eigen::Vector3d(c, 0.0, s), Eigen::Vector3d(c, 0.0, -s)};
}

HolePressures HemisphereProbeModel::Pressures(const FlowAngles& angles, double q, double ps) const {
  const Eigen::Vector3d from = BodyDirection(angles);
  std::array<double, 5> p{};
  for (std::size_t h = 0; h < normals_.size(); ++h) {
    const double cos_psi = normals_[h].dot(from);
    p[h] = ps + q * (1.0 - 2.25 * (1.0 - cos_psi * cos_psi));
  }
  return HolePressures{p[0], p[1], p[2], p[3], p[4]};
}

HolePressures HemisphereProbeModel::PressuresDeg(double alpha_deg, double beta_deg, double q,
                                                 double ps) const {
  return Pressures(FlowAngles{units::DegToRad(alpha_deg), units::DegToRad(beta_deg)}, q, ps);
}

}  // namespace probecal
