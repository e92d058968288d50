// Bad calibration and validation points found instead of fitted (issue 21). A calibration point
// is flagged when its leave-one-out residual is an outlier under both surface methods (poly and
// local), in any output (alpha, beta in degrees; Cp_total, Cp_static), measured in robust sigmas
// (1.4826 x the median absolute deviation of that output's residuals): a point one method merely
// fits badly (an edge a polynomial cannot follow) is not flagged; a mislabelled angle or a
// wrong hole pressure is an outlier under every surface. Validation points are flagged the same
// way from their errors against the finished calibration.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "probecal/core/error.hpp"

namespace probecal::calibration {

struct OutlierOptions {
  bool enabled = true;  // fit --keep-outliers turns it off
  // A residual beyond this many robust sigmas of its output flags the point.
  double threshold_sigma = 15.0;
  // More calibration points flagged than this fraction of a speed's points fails the gate (they
  // are still left out of the fit and listed).
  double max_fraction = 0.05;
  // Floors of the robust sigmas: a residual is an outlier only when it is also large in the
  // field's terms (noise-free or model data have tiny, heavy-tailed residuals at the edges).
  double min_sigma_angle_deg = 0.005;
  double min_sigma_coefficient = 5e-4;  // Cp_total, Cp_static, and q as a fraction
  // The gate judges the validation points without the flagged ones (default: all points, so
  // nothing is hidden).
  bool gate_without_flagged_validation = false;

  [[nodiscard]] Status Validate() const;
};

struct FlaggedPoint {
  std::int64_t line = 0;  // line in the source file (0 when not from a file)
  std::string source;
  double alpha_deg = 0.0, beta_deg = 0.0;  // the point's labelled angles
  // What flagged it: alpha_deg, beta_deg, cp_total, cp_static (fit points), alpha_deg,
  // beta_deg, q_rel (validation points) or denominator (beyond the coefficient definition).
  std::string quantity;
  double residual = 0.0;  // in that quantity's units (deg, Cp, or a fraction of q)
  double score = 0.0;     // residual in robust sigmas
  std::string reason;     // one line, e.g. "alpha_deg residual +1.02 deg (51 sigma)"
};

// Robust sigma per column: 1.4826 x the median absolute deviation from the column's median,
// over its finite entries, and at least floor[column].
Eigen::RowVectorXd RobustSigma(const Eigen::MatrixXd& residuals, const Eigen::RowVectorXd& floor);

// Score per point: the largest |residual - median| / sigma over the columns, and that column.
struct PointScore {
  double score = 0.0;
  int column = 0;
  double residual = 0.0;
};
std::vector<PointScore> ScorePoints(const Eigen::MatrixXd& residuals,
                                    const Eigen::RowVectorXd& floor);

}  // namespace probecal::calibration
