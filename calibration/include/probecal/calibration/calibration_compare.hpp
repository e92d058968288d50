// Comparison of two calibration versions (of one probe, or of two probes) at equal measured
// coefficients: both are evaluated over one grid of coefficient space (Cp_yaw, Cp_pitch) inside
// the data range both were fitted on, and the differences B - A of alpha, beta, Cp_total and
// Cp_static, and the relative difference of q, are reported per point and summarised (RMSE, max
// and where it is, bias). This is what the two versions would report from the same hole
// pressures; it needs no inversion and is exactly zero for identical calibrations. Each point
// also carries A's angles, to plot the differences over the alpha/beta plane.
// Method and its limits: docs/export-formats.md, "Comparing two calibrations".
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/probe_calibration.hpp"

namespace probecal::calibration {

struct CompareOptions {
  // Speed (in the calibrations' speed variable) at which both are evaluated; empty = the middle
  // of the speed range both cover, or of the gap between their ranges. Like apply, a calibration
  // interpolates linearly between its bracketing speeds and holds its end speeds beyond them.
  std::optional<double> speed;
  int grid = 61;  // points per axis of the coefficient grid, 3..1001
  // A point is compared where both calibrations give a cone angle up to this; empty = the
  // smaller widest-fit-point cone angle of the speeds used.
  std::optional<double> max_cone_deg;
};

struct ComparePoint {
  double cp_yaw = 0.0, cp_pitch = 0.0;
  double alpha_deg = 0.0, beta_deg = 0.0;      // calibration A at this point (plot coordinates)
  double d_alpha_deg = 0.0, d_beta_deg = 0.0;  // B - A
  double d_cp_total = 0.0, d_cp_static = 0.0;  // B - A
  double q_rel = 0.0;                          // q_B / q_A - 1 from the same hole pressures
};

struct DifferenceStats {
  double rmse = kNotAvailable;
  double max_abs = kNotAvailable;
  double bias = kNotAvailable;  // mean of the difference
  std::size_t max_index = 0;    // index into CompareReport::points of the largest |difference|
};

struct CompareReport {
  double speed_a = kNotAvailable, speed_b = kNotAvailable;  // the speed each was evaluated at
  double max_cone_deg = 0.0;
  std::array<double, 2> cp_yaw_range{}, cp_pitch_range{};  // the grid box
  int grid = 0;
  std::vector<ComparePoint> points;  // compared points, in grid order (Cp_yaw fastest)
  DifferenceStats alpha_deg, beta_deg, cp_total, cp_static, q_rel;
};

// Errors: different coefficient definitions (their coefficient spaces differ), multi-speed
// calibrations in different speed variables, no common coefficient range, bad options.
Result<CompareReport> CompareCalibrations(const ProbeCalibration& a, const ProbeCalibration& b,
                                          const CompareOptions& options = {});

// The points as CSV (header cp_yaw,cp_pitch,alpha_deg,beta_deg,d_alpha_deg,d_beta_deg,
// d_cp_total,d_cp_static,q_rel), numbers in shortest round-trip form, for plotting.
std::string ComparePointsCsv(const CompareReport& report);

}  // namespace probecal::calibration
