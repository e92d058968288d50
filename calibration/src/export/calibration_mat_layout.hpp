// Private to the export area: field names of the struct arrays in the MATLAB export (version 1,
// docs/export-formats.md), shared by writer and reader.
#pragma once

#include <array>

namespace probecal::calibration::mat_layout {

inline constexpr std::array<const char*, 8> kSpeedFields = {
    "conditions", "method",       "max_cone_deg", "n_fit",
    "surfaces",   "cv_min_order", "cv_rmse",      "local"};
inline constexpr std::array<const char*, 5> kBinFields = {"alpha_deg_range", "beta_deg_range",
                                                          "alpha_deg", "beta_deg", "q_rel"};
inline constexpr std::array<const char*, 13> kReportFields = {"source",
                                                              "mach_nominal",
                                                              "orders",
                                                              "n_fit",
                                                              "n_validation",
                                                              "low_denominator_fit_points",
                                                              "validation",
                                                              "methods",
                                                              "loo_rmse_poly",
                                                              "loo_rmse_local",
                                                              "flagged_fit_points",
                                                              "flagged_validation_points",
                                                              "validation_without_flagged"};
// Points the outlier pass flagged (issue 21), a struct array per speed report.
inline constexpr std::array<const char*, 7> kFlaggedFields = {
    "line", "alpha_deg", "beta_deg", "quantity", "residual", "robust_sigma", "reason"};
inline constexpr std::array<const char*, 3> kSourceFields = {"path", "sha256", "bytes"};

}  // namespace probecal::calibration::mat_layout
