// Private to probecal::calibration: the surfaces of one speed as candidates (polynomials with
// their orders by cross-validation, local surfaces with their settings by leave-one-out, each
// with its leave-one-out residuals at every fit point), the calibration points that are outliers
// under them, and the speed's calibration once a method per output is chosen.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "probecal/calibration/fit.hpp"

namespace probecal::calibration::detail {

// Coefficient inputs (x = Cp_yaw, y = Cp_pitch) and the four fit targets of each point.
struct FitTable {
  std::vector<double> x, y;
  Eigen::MatrixXd targets;
  std::size_t low_denominator = 0;
  // Points whose coefficient denominator is not positive (beyond the definition): with the
  // outlier pass on they are flagged, else the fit fails naming the first.
  std::vector<std::size_t> beyond_definition;
};

FitTable BuildFitTable(const CalibrationPoints& points, CoefficientDefinition definition,
                       double min_denominator_fraction);

struct SpeedCandidates {
  FitTable table;
  std::vector<double> cone_deg;  // of each fit point
  InputScaling scaling;
  bool has_poly = false, has_local = false;
  std::array<PolynomialSurface, kSurfaceOutputCount> surfaces;
  Eigen::MatrixXd cv_rmse;
  int cv_min_order = 1;
  Eigen::MatrixXd loo_poly;  // n x 4
  std::shared_ptr<const LocalSurface> local;
  Eigen::MatrixXd loo_local;  // n x 4
};

// The candidates `options.method` asks for (both for auto); every point of `points` must be
// within the coefficient definition.
Result<SpeedCandidates> FitCandidates(const CalibrationPoints& points, const FitOptions& options,
                                      const std::string& source);

// Indices of the fit points that are outliers under every candidate, with what flagged them.
struct FlaggedIndex {
  std::size_t index = 0;
  PointScore score;
  std::string reason;
};
std::vector<FlaggedIndex> FlagCalibrationPoints(const SpeedCandidates& candidates,
                                                const OutlierOptions& options);

// Sum of squared leave-one-out residuals per output over the points up to `max_cone_deg` (+inf
// where any of them is not finite).
Eigen::RowVectorXd LeaveOneOutSse(const Eigen::MatrixXd& residuals,
                                  const std::vector<double>& cone_deg, double max_cone_deg);

// The speed's calibration from its candidates with the given method per output.
SpeedCalibration MakeSpeedCalibration(SpeedCandidates candidates, const OutputMethods& methods);

// "alpha_deg residual +1.02 deg (51 robust sigma)".
std::string DescribeResidual(std::string_view name, std::string_view unit, double residual,
                             double score);

}  // namespace probecal::calibration::detail
