// Validation of a calibration on points the fit never saw: error statistics per output, the same
// per (alpha, beta) bin for maps, and an acceptance gate with configurable limits.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/error.hpp"

namespace probecal {

struct ErrorStats {
  std::size_t n = 0;        // finite errors
  std::size_t invalid = 0;  // points the calibration could not resolve (NaN estimate)
  double rmse = kNotAvailable;
  double max_abs = kNotAvailable;
  double p95_abs = kNotAvailable;  // 95th percentile of |error|
  double bias = kNotAvailable;     // mean error

  static ErrorStats FromErrors(std::span<const double> errors);
};

// Truth at the validation points: flow angles and the reference dynamic pressure.
struct ValidationTruth {
  std::span<const double> alpha_deg;
  std::span<const double> beta_deg;
  std::span<const double> dynamic_pressure;  // Pa
};

struct AngleBinStats {
  double alpha_lo_deg = 0.0, alpha_hi_deg = 0.0;
  double beta_lo_deg = 0.0, beta_hi_deg = 0.0;
  ErrorStats alpha_deg, beta_deg, q_rel;
};

struct ValidationReport {
  std::size_t n_points = 0;
  ErrorStats alpha_deg;  // estimate - truth, degrees
  ErrorStats beta_deg;
  ErrorStats q_rel;  // q_estimate / q_reference - 1 (a fraction, not percent)
  double bin_width_deg = 5.0;
  std::vector<AngleBinStats> bins;  // non-empty bins only, ascending alpha then beta
};

ValidationReport BuildValidationReport(const ValidationTruth& truth, const FlowSolution& estimate,
                                       double bin_width_deg = 5.0);

struct AcceptanceGate {
  std::optional<double> alpha_rmse_deg, beta_rmse_deg;
  std::optional<double> alpha_max_deg, beta_max_deg;
  std::optional<double> q_rel_rmse, q_rel_max;
  std::optional<std::size_t> max_invalid;

  // "alpha_rmse=0.1,beta_rmse=0.1,q_rel_rmse=0.005" (keys as the members without units).
  static Result<AcceptanceGate> Parse(std::string_view spec);
  [[nodiscard]] bool empty() const;
};

struct GateVerdict {
  bool passed = true;
  std::vector<std::string> failures;  // one line per limit exceeded
};

GateVerdict EvaluateGate(const AcceptanceGate& gate, const ValidationReport& report);

}  // namespace probecal
