// Least-squares fits of PolynomialSurface, and the choice of order per output by k-fold
// cross-validation. Solved by Householder QR of the (scaled, Legendre) design matrix, never by
// normal equations. Because terms are ordered by degree, the QR of the order-8 design matrix
// contains the QR of every lower order in its leading columns: one factorisation per fold serves
// all eight candidate orders and all outputs at once.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "probecal/core/error.hpp"
#include "probecal/core/polynomial_surface.hpp"

namespace probecal {

// Points of one fit: inputs x, y (n each) and m outputs as the columns of an n x m matrix.
struct SurfaceSamples {
  std::span<const double> x;
  std::span<const double> y;
  const Eigen::MatrixXd* outputs = nullptr;
};

struct OrderSelectionOptions {
  int min_order = 1;
  int max_order = kMaxSurfaceOrder;
  int folds = 10;
  std::uint64_t seed = 0x5eed'cafe'f00dULL;  // fold assignment is reproducible
  // Choose the lowest order whose CV RMSE is within (1 + tolerance) of the best one.
  double tolerance = 0.02;
  // An order is a candidate only if every training fold has at least this many points per term.
  double min_points_per_term = 2.0;

  [[nodiscard]] Status Validate() const;
};

struct OrderSelection {
  std::vector<int> orders;  // chosen order per output
  int min_order = 1;
  Eigen::MatrixXd cv_rmse;  // (max_order - min_order + 1) x m; +inf where an order was not tried
};

// Fold index (0..folds-1) of each of n points: a seeded Fisher-Yates permutation dealt
// round-robin. folds < 1 is taken as 1.
std::vector<int> AssignFolds(std::size_t n, int folds, std::uint64_t seed);

Result<OrderSelection> SelectOrdersByCrossValidation(const SurfaceSamples& samples,
                                                     const InputScaling& scaling,
                                                     const OrderSelectionOptions& options);

// One surface per output, of the given orders (orders.size() == outputs.cols()).
Result<std::vector<PolynomialSurface>> FitPolynomialSurfaces(const SurfaceSamples& samples,
                                                             const InputScaling& scaling,
                                                             std::span<const int> orders);

// Leave-one-out residuals of the surfaces of the given orders (n x m: the value at point i of the
// fit without point i, minus point i's value), exactly and without refitting: e_i / (1 - h_ii)
// from the hat matrix of one QR. The same criterion as LocalSurface::LeaveOneOutResiduals, so
// the two methods can be compared point by point (fit --method auto, the outlier pass).
Result<Eigen::MatrixXd> PolynomialLeaveOneOutResiduals(const SurfaceSamples& samples,
                                                       const InputScaling& scaling,
                                                       std::span<const int> orders);

}  // namespace probecal
