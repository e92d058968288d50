// Sweep points (from the rig or an imported PCF file, as stored) to the fit's input: grid points
// are fitted, validation points only judge the fit, drift re-visits of (0, 0) are neither. Also
// the drift of the reference re-visits over a sweep (Cp_yaw, Cp_pitch and q against the first).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/sweep_point.hpp"
#include "probecal/core/coefficients.hpp"

namespace probecal::calibration {

// Hole pressures by the probe's port map (hole n is channel role Pn). Points whose holes or q
// were not measured are skipped and counted in `skipped`.
// `fit_scatter`, when given, receives the standard errors of each fit point's pressures (for
// PropagateCalibrationUncertainty), in the order of the fit points.
SpeedData SpeedDataFromSweep(const std::vector<SweepPoint>& points, const PortMap& ports,
                             std::string source, int* skipped = nullptr,
                             std::vector<std::array<double, 6>>* fit_scatter = nullptr);

struct ReferenceDrift {
  int visits = 0;
  double max_cp_yaw_change = 0.0;  // largest |Cp - Cp(first visit)|
  double max_cp_pitch_change = 0.0;
  double max_q_change_fraction = 0.0;
};
ReferenceDrift DriftOfReferences(const std::vector<SweepPoint>& points, const PortMap& ports,
                                 CoefficientDefinition definition);

}  // namespace probecal::calibration
