// Surveys over many calibration files: fit each file on its calibration points, judge it on its
// validation points, and summarise the distribution of errors against fleet-wide limits (median,
// a quantile and the worst file). Also the multi-speed survey: per probe, build one calibration
// from some speeds and judge it on the validation points of another speed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "probecal/calibration/fit.hpp"
#include "probecal/core/progress.hpp"

namespace probecal::calibration {

struct SurveyRow {
  std::string source;
  std::string serial;
  double mach_nominal = 0.0;
  std::size_t n_fit = 0;
  std::size_t n_validation = 0;
  std::array<int, kSurfaceOutputCount> orders{};
  OutputMethods methods{};
  std::size_t flagged_fit = 0, flagged_validation = 0;      // the outlier pass (issue 21)
  ErrorStats alpha_deg, beta_deg, q_rel;                    // all validation points
  ErrorStats alpha_deg_clean, beta_deg_clean, q_rel_clean;  // without the flagged ones
};

// Fleet limits on per-file RMSE values; defaults are issue #2's acceptance for Aeroprobe 16328.
struct SurveyLimits {
  double median_angle_rmse_deg = 0.035;
  double quantile = 0.95;  // this fraction of files must meet quantile_angle_rmse_deg
  double quantile_angle_rmse_deg = 0.12;
  double max_angle_rmse_deg = 0.25;
  double median_q_rel_rmse = 0.0035;
  double max_q_rel_rmse = 0.007;
};

struct SurveySummary {
  double median_alpha_rmse = 0.0, median_beta_rmse = 0.0, median_q_rel_rmse = 0.0;
  double max_alpha_rmse = 0.0, max_beta_rmse = 0.0, max_q_rel_rmse = 0.0;
  std::size_t files = 0;
  std::size_t alpha_within_quantile_limit = 0, beta_within_quantile_limit = 0;
  bool passed = true;
  std::vector<std::string> failures;
};

struct Survey {
  std::vector<SurveyRow> rows;
  SurveySummary summary;
};

// All *.csv and *.pcf files below `dir` (recursively), sorted by path.
Result<std::vector<std::filesystem::path>> FindPcfFiles(const std::filesystem::path& dir);

// One fit per file.
Result<Survey> SurveyFiles(const std::vector<std::filesystem::path>& files,
                           const FitOptions& options, const SurveyLimits& limits,
                           const ProgressCallback& progress = {});

// Per probe serial: fit on the files whose nominal Mach is in `train_mach`, judge on the
// validation points of the file at `test_mach`. Probes lacking any of them are skipped.
// Only the median limits apply (median_angle_rmse_deg, median_q_rel_rmse).
Result<Survey> SurveyMultiSpeed(const std::vector<std::filesystem::path>& files,
                                const std::vector<double>& train_mach, double test_mach,
                                const FitOptions& options, const SurveyLimits& limits,
                                const ProgressCallback& progress = {});

SurveySummary Summarise(const std::vector<SurveyRow>& rows, const SurveyLimits& limits,
                        bool median_only);

}  // namespace probecal::calibration
