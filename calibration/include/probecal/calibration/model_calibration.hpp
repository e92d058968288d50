// A calibration of a model probe (a function from flow angles and dynamic pressure to hole
// pressures, such as HemisphereProbeModel or a replayed real probe): calibration points on a
// pitch/yaw grid at a few speeds, a held-out validation grid between them, and the ordinary fit.
// The synthetic flight writes its probe pressures with the same model, so its flights are
// processed with a calibration made the way a wind tunnel would make it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "probecal/calibration/fit.hpp"
#include "probecal/core/coefficients.hpp"

namespace probecal::calibration {

// Hole pressures against the static pressure for alpha, beta (deg) and q (Pa).
using HolePressureModel =
    std::function<HolePressures(double alpha_deg, double beta_deg, double q_pa)>;

struct ModelCalibrationOptions {
  double max_angle_deg = 30.0;  // pitch/yaw grid half-width
  double step_deg = 2.0;        // fit grid step; validation points sit half a step off
  std::vector<double> speeds_m_s{14.0, 19.0, 25.0};
  double static_pressure_pa = 95000.0;
  double temperature_k = 288.15;
  double relative_humidity_pct = 50.0;
  std::string serial = "model";
  FitOptions fit;

  [[nodiscard]] Status Validate() const;
};

Result<FitResult> CalibrateProbeModel(const HolePressureModel& model,
                                      const ModelCalibrationOptions& options,
                                      ProbeDescription* probe_out = nullptr);

}  // namespace probecal::calibration
