// Local weighted least squares over calibration points (moving least squares, in the spirit of
// Zilliac 1993 and Johansen et al. 2001): at each query, the k nearest calibration points in scaled
// coefficient space are fitted by a low-degree polynomial centred on the query, with tricube
// weights that fall smoothly to zero beyond the k-th neighbour. It follows local curvature that a
// single global polynomial cannot, which is what wide-angle probes need.
//
// Neighbour count and degree are chosen per output by leave-one-out cross-validation (or fixed).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "probecal/core/error.hpp"
#include "probecal/core/polynomial_surface.hpp"
#include "probecal/core/surface_fit.hpp"

namespace probecal {

struct LocalFitSetting {
  int neighbours = 24;
  int degree = 2;  // 1..3
};

struct LocalSurfaceOptions {
  // Candidates tried by leave-one-out when `fixed` is empty.
  std::vector<int> neighbour_candidates = {12, 18, 27, 40};
  std::vector<int> degree_candidates = {1, 2, 3};
  std::vector<LocalFitSetting> fixed;  // one per output, or a single one for all; skips selection
  double min_points_per_term = 1.5;    // neighbours >= this * terms(degree)

  [[nodiscard]] Status Validate() const;
};

class LocalSurface {
 public:
  // Stores the points (scaled) and chooses a setting per output.
  static Result<LocalSurface> Build(const SurfaceSamples& samples, const InputScaling& scaling,
                                    const LocalSurfaceOptions& options);
  // Rebuild from stored points and settings (calibration file); no selection is run.
  // `loo_rmse` (optional, one per output) is kept for reports only.
  static Result<LocalSurface> FromPoints(std::vector<double> x, std::vector<double> y,
                                         Eigen::MatrixXd values, const InputScaling& scaling,
                                         std::vector<LocalFitSetting> settings,
                                         std::vector<double> loo_rmse = {});

  // All outputs at (x, y) in unscaled coefficient space; out has outputs() entries.
  void Evaluate(double x, double y, std::span<double> out) const;

  // Leave-one-out residuals of the chosen settings at every stored point (n x outputs: the value
  // without point i minus point i's value; +inf where the neighbourhood is degenerate).
  [[nodiscard]] Eigen::MatrixXd LeaveOneOutResiduals() const;

  [[nodiscard]] int outputs() const { return static_cast<int>(values_.cols()); }
  [[nodiscard]] const std::vector<LocalFitSetting>& settings() const { return settings_; }
  [[nodiscard]] const std::vector<double>& x() const { return x_; }
  [[nodiscard]] const std::vector<double>& y() const { return y_; }
  [[nodiscard]] const Eigen::MatrixXd& values() const { return values_; }
  [[nodiscard]] const InputScaling& scaling() const { return scaling_; }
  // Leave-one-out RMSE per output of the chosen settings (empty when built FromPoints).
  [[nodiscard]] const std::vector<double>& loo_rmse() const { return loo_rmse_; }

 private:
  struct Node {
    int point = -1;
    int left = -1;
    int right = -1;
    int axis = 0;
  };
  void BuildTree();
  // Indices of the k nearest points to scaled (xs, ys), nearest first; `skip` is excluded.
  void Nearest(double xs, double ys, int k, int skip, std::vector<int>& out) const;

  InputScaling scaling_;
  std::vector<double> x_, y_;    // unscaled, as stored in a calibration file
  std::vector<double> xs_, ys_;  // scaled
  Eigen::MatrixXd values_;       // n x outputs
  std::vector<LocalFitSetting> settings_;
  std::vector<double> loo_rmse_;
  Eigen::MatrixXd loo_residuals_;  // of the chosen settings, kept by Build
  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace probecal
