// Private to the export area: the sections and columns of the calibration CSV, version 1
// (docs/export-formats.md), shared by its writer and reader so both spell them the same way.
#pragma once

#include <array>
#include <string_view>

namespace probecal::calibration::csv_layout {

inline constexpr std::string_view kFormat = "probecal.calibration.csv";
inline constexpr std::string_view kFormatVersion = "1";

inline constexpr std::array<std::string_view, 2> kMetadata = {"key", "value"};
inline constexpr std::array<std::string_view, 13> kSpeeds = {"speed",
                                                             "method",
                                                             "max_cone_deg",
                                                             "n_fit",
                                                             "mach",
                                                             "mach_nominal",
                                                             "dynamic_pressure_pa",
                                                             "static_pressure_pa",
                                                             "temperature_k",
                                                             "relative_humidity_pct",
                                                             "density_kg_m3",
                                                             "speed_m_s",
                                                             "reynolds"};
inline constexpr std::array<std::string_view, 9> kPolySurfaces = {"speed",
                                                                  "output",
                                                                  "basis",
                                                                  "order",
                                                                  "terms",
                                                                  "centre_cp_yaw",
                                                                  "centre_cp_pitch",
                                                                  "half_range_cp_yaw",
                                                                  "half_range_cp_pitch"};
inline constexpr std::array<std::string_view, 6> kPolyCoefficients = {
    "speed", "output", "term", "i", "j", "coefficient"};
inline constexpr std::array<std::string_view, 6> kCrossValidation = {
    "speed", "order", "alpha_deg", "beta_deg", "cp_total", "cp_static"};
inline constexpr std::array<std::string_view, 6> kLocal = {"speed",
                                                           "points",
                                                           "centre_cp_yaw",
                                                           "centre_cp_pitch",
                                                           "half_range_cp_yaw",
                                                           "half_range_cp_pitch"};
inline constexpr std::array<std::string_view, 5> kLocalSettings = {"speed", "output", "neighbours",
                                                                   "degree", "loo_rmse"};
inline constexpr std::array<std::string_view, 8> kLocalPoints = {
    "speed", "point", "cp_yaw", "cp_pitch", "alpha_deg", "beta_deg", "cp_total", "cp_static"};
inline constexpr std::array<std::string_view, 10> kSpeedReports = {
    "report",          "source",
    "mach_nominal",    "order_alpha_deg",
    "order_beta_deg",  "order_cp_total",
    "order_cp_static", "n_fit",
    "n_validation",    "low_denominator_fit_points"};
inline constexpr std::array<std::string_view, 10> kValidation = {
    "scope", "quantity", "n_points", "bin_width_deg", "n", "invalid", "rmse", "max", "p95", "bias"};
inline constexpr std::array<std::string_view, 13> kValidationBins = {
    "scope", "bin",     "alpha_lo_deg", "alpha_hi_deg", "beta_lo_deg", "beta_hi_deg", "quantity",
    "n",     "invalid", "rmse",         "max",          "p95",         "bias"};
inline constexpr std::array<std::string_view, 2> kWarnings = {"warning", "text"};
// Optional, after [sources] (issue 21): per speed report and output the method used and both
// methods' leave-one-out RMSE; then the points the outlier pass flagged. The validation
// statistics without the flagged points are scopes "<report> clean" of [validation].
inline constexpr std::array<std::string_view, 5> kReportMethods = {
    "report", "output", "method", "loo_rmse_poly", "loo_rmse_local"};
inline constexpr std::array<std::string_view, 9> kFlaggedPoints = {
    "report",   "set",      "line",         "alpha_deg", "beta_deg",
    "quantity", "residual", "robust_sigma", "reason"};
inline constexpr std::array<std::string_view, 4> kSources = {"source", "path", "sha256", "bytes"};
// Optional, after [sources]: the Monte Carlo uncertainty map (calibration_uncertainty.hpp).
inline constexpr std::array<std::string_view, 2> kUncertaintySettings = {"key", "value"};
inline constexpr std::array<std::string_view, 6> kUncertainty = {
    "point", "alpha_deg", "beta_deg", "sigma_alpha_deg", "sigma_beta_deg", "sigma_speed_rel"};

// Metadata keys, in the order written; the reader wants each exactly once, in any order.
inline constexpr std::array<std::string_view, 26> kMetadataKeys = {"probe.serial",
                                                                   "probe.model",
                                                                   "probe.holes",
                                                                   "probe.port_numbering",
                                                                   "probe.ports.centre",
                                                                   "probe.ports.right",
                                                                   "probe.ports.left",
                                                                   "probe.ports.down",
                                                                   "probe.ports.up",
                                                                   "probe.ports.body_static",
                                                                   "probe.tip.shape",
                                                                   "probe.tip.diameter_m",
                                                                   "probe.tip.cone_half_angle_deg",
                                                                   "probe.tip.hole_angle_deg",
                                                                   "probe.notes",
                                                                   "coefficients",
                                                                   "angle_convention",
                                                                   "min_denominator_fraction",
                                                                   "cone_margin_deg",
                                                                   "speed_variable",
                                                                   "speeds",
                                                                   "speed_reports",
                                                                   "validation",
                                                                   "provenance.software",
                                                                   "provenance.created_utc",
                                                                   "provenance.command"};

}  // namespace probecal::calibration::csv_layout
