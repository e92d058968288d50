// Adaptive dwell against the fixed 5 s dwell of paper 001 on the simulated rig in virtual time
// (issue #4 acceptance 2): the same grid, simulated probe and seed; total sweep time on the rig
// clock and the validated alpha/beta RMSE of the fitted calibration. Used by a test (small grid)
// and by the bench command probecal_sweep_dwell_bench (docs/PERFORMANCE.md).
#pragma once

#include <filesystem>
#include <string>

#include "probecal/calibration/sweep_plan.hpp"
#include "probecal/core/error.hpp"

namespace probecal::calibration {

struct DwellRun {
  double sweep_s = 0.0;   // rig clock, from connect to the last point
  double dwell_s = 0.0;   // summed dwell of all points
  double settle_s = 0.0;  // summed settling of all points
  double alpha_rmse_deg = 0.0;
  double beta_rmse_deg = 0.0;
  int points = 0;
};

struct DwellComparison {
  DwellRun fixed;
  DwellRun adaptive;
};

struct DwellSetup {
  AngleRange pitch{-15.0, 15.0, 3.0};
  AngleRange yaw{-18.0, 18.0, 3.0};
  double noise_pa = 1.0;               // transducer noise, rms
  double turbulence_fraction = 0.003;  // of q, rms
  double lag_s = 0.15;                 // tube + transducer time constant
  std::uint64_t seed = 5;
  std::string probe_pcf;  // simulate this real probe (Aeroprobe PCF); empty: hemisphere
  // The baseline is today's protocol: a fixed settle and a fixed 5 s dwell (paper 001). The
  // adaptive run settles until steady and dwells until the coefficients' standard errors are met.
  SettlePolicy fixed_settle{SettlePolicy::Mode::kFixed, 1.0};
  SettlePolicy adaptive_settle{SettlePolicy::Mode::kSteady, 0.25, 0.2, 0.001, 5.0};
  double rate_hz = 100.0;
  int block_frames = 10;
  DwellPolicy adaptive;  // mode is set to adaptive
};

// Runs both sweeps into databases in `folder`.
Result<DwellComparison> CompareDwellPolicies(const DwellSetup& setup,
                                             const std::filesystem::path& folder);

}  // namespace probecal::calibration
