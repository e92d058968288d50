// Test helpers around the potential-flow hemisphere probe (core/potential_flow_probe.hpp):
// calibration points on grids, single-speed polynomial and local calibrations fitted to them,
// and hole-pressure columns, so a calibration fitted to the model and inverted can be judged
// against the exact truth.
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
#include "probecal/core/potential_flow_probe.hpp"
#include "probecal/core/probe_calibration.hpp"

namespace probecal::testmodel {

// The analytic probe now lives in core (the rig simulator uses it too).
using HemisphereProbe = HemisphereProbeModel;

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
