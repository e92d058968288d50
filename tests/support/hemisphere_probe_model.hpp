// A five-hole probe with a hemispherical tip in potential flow, for tests: known analytic hole
// pressures, so a calibration fitted to it and inverted can be judged against the exact truth.
//
// Potential flow around a sphere gives the surface pressure
//     P = Ps + q (1 - 9/4 sin^2 psi),
// with psi the angle between the hole's outward surface normal and the direction the air comes
// from. In body axes (x forward, y starboard, z down) the centre hole's normal is [1, 0, 0] and the
// side holes sit at the hole angle d from the axis: right [cos d, sin d, 0], left [cos d, -sin d,
// 0], down [cos d, 0, sin d], up [cos d, 0, -sin d]. The air arrives from BodyDirection(angles), so
// cos psi = n . BodyDirection(angles) (flow_angles.hpp conventions).
#pragma once

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/coefficients.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/local_surface.hpp"
#include "probecal/core/probe_calibration.hpp"

namespace probecal::testmodel {

class HemisphereProbe {
 public:
  explicit HemisphereProbe(double hole_angle_deg = 45.0);

  // Hole pressures for dynamic pressure q and static pressure ps (same reference as the result).
  [[nodiscard]] HolePressures Pressures(const FlowAngles& angles, double q, double ps) const;
  [[nodiscard]] HolePressures PressuresDeg(double alpha_deg, double beta_deg, double q,
                                           double ps) const;

 private:
  std::array<Eigen::Vector3d, 5> normals_;  // centre, right, left, down, up
};

// Calibration points: flow angles, the coefficient inputs and the four outputs (n x 4, in
// SurfaceOutput order). Coefficients do not depend on q or Ps, so none are needed here.
struct CalibrationPoints {
  std::vector<double> alpha_deg, beta_deg;
  std::vector<double> cp_yaw, cp_pitch;
  Eigen::MatrixXd outputs;
  double max_cone_deg = 0.0;

  [[nodiscard]] SurfaceSamples Samples() const { return {cp_yaw, cp_pitch, &outputs}; }
};

CalibrationPoints MakePoints(const HemisphereProbe& probe, CoefficientDefinition definition,
                             std::span<const double> alpha_deg, std::span<const double> beta_deg);

// The square grid |alpha|, |beta| <= limit_deg with spacing step_deg.
CalibrationPoints MakeGridPoints(const HemisphereProbe& probe, CoefficientDefinition definition,
                                 double limit_deg, double step_deg);

// Sea-level static pressure and temperature, dry air, q from the Mach number.
FlowConditions StandardConditions(double mach);

Result<SpeedCalibration> FitPolynomialSpeed(const CalibrationPoints& points,
                                            std::span<const int> orders,
                                            const FlowConditions& conditions);
Result<SpeedCalibration> FitLocalSpeed(const CalibrationPoints& points,
                                       const LocalSurfaceOptions& options,
                                       const FlowConditions& conditions);
// Local method with the given setting for every output, without leave-one-out (FromPoints).
Result<SpeedCalibration> LocalSpeed(const CalibrationPoints& points, LocalFitSetting setting,
                                    const FlowConditions& conditions);

// A calibration with the default probe description and the given coefficient definition.
ProbeCalibration MakeCalibration(std::vector<SpeedCalibration> speeds,
                                 CoefficientDefinition definition);

// Owns hole pressure columns and lends them out as a PressureSeries.
struct PressureColumns {
  std::vector<double> centre, right, left, down, up;

  void Add(const HolePressures& p);
  [[nodiscard]] PressureSeries Series() const;
};

}  // namespace probecal::testmodel
