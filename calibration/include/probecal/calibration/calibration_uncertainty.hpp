// Monte Carlo propagation of the measurement uncertainty of the calibration points through the
// fit: every draw perturbs each fit point's hole and reference pressures by its measured scatter
// (the standard error of the point's mean) and the transducer accuracy, refits with the same
// options (orders chosen again, as the procedure would), and applies the refitted calibration to
// the nominal pressures of the judging points. The spread over the draws is the uncertainty of
// alpha, beta and |U| over the angle plane that the calibration itself contributes. Stored with
// the calibration document ("uncertainty", docs/calibration-file.md) and exported with it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/progress.hpp"

namespace probecal::calibration {

// Standard errors (Pa) of one fit point's centre, right, left, down, up and reference (P0)
// pressures; zero when unknown (a PCF file has no scatter).
using PointScatter = std::array<double, 6>;

struct UncertaintyOptions {
  int draws = 40;
  std::uint64_t seed = 1;
  double transducer_sigma_pa = 0.5;  // accuracy of each transducer, 1 sigma, independent per draw
  [[nodiscard]] Status Validate() const;
};

struct UncertaintyPoint {
  double alpha_deg = 0.0, beta_deg = 0.0;  // where (the judging point's true angles)
  double sigma_alpha_deg = 0.0, sigma_beta_deg = 0.0;
  double sigma_speed_rel = 0.0;  // of |U|, relative
};

struct UncertaintyMap {
  int draws = 0;
  std::uint64_t seed = 0;
  double transducer_sigma_pa = 0.0;
  std::vector<UncertaintyPoint> points;
  double median_sigma_alpha_deg = 0.0, max_sigma_alpha_deg = 0.0;
  double median_sigma_beta_deg = 0.0, max_sigma_beta_deg = 0.0;
  double median_sigma_speed_rel = 0.0, max_sigma_speed_rel = 0.0;
};

// Fills the medians and maxima of `map` from its points.
void SummariseUncertainty(UncertaintyMap& map);

// `scatter[k]` holds one PointScatter per fit point of speeds[k] (or is empty: zeros). The
// judging points are each speed's validation points, or its fit points when it has none.
Result<UncertaintyMap> PropagateCalibrationUncertainty(
    const ProbeDescription& probe, const std::vector<SpeedData>& speeds,
    const std::vector<std::vector<PointScatter>>& scatter, const FitOptions& fit_options,
    const UncertaintyOptions& options, const ProgressCallback& progress = {});

}  // namespace probecal::calibration
