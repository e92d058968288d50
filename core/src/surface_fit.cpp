#include "probecal/core/surface_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/QR>

namespace probecal {
namespace {

// splitmix64: tiny, portable, and the same sequence on every platform.
std::uint64_t NextRandom(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Eigen::MatrixXd DesignMatrix(int order, const SurfaceSamples& s, const InputScaling& scaling,
                             std::span<const std::size_t> rows) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), TermCount(order));
  double basis[TermCount(kMaxSurfaceOrder)];
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t i = rows[r];
    SurfaceBasis(order, scaling.ScaleX(s.x[i]), scaling.ScaleY(s.y[i]), basis);
    for (int k = 0; k < TermCount(order); ++k) a(static_cast<Eigen::Index>(r), k) = basis[k];
  }
  return a;
}

Eigen::MatrixXd Rows(const Eigen::MatrixXd& m, std::span<const std::size_t> rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    out.row(static_cast<Eigen::Index>(r)) = m.row(static_cast<Eigen::Index>(rows[r]));
  }
  return out;
}

// Leading columns of R that are numerically independent (rank of the nested bases).
int UsableTerms(const Eigen::MatrixXd& qr_matrix, int terms) {
  double largest = 0.0;
  for (int k = 0; k < terms; ++k) largest = std::max(largest, std::abs(qr_matrix(k, k)));
  const double floor = largest * 1e-10;
  for (int k = 0; k < terms; ++k) {
    if (!(std::abs(qr_matrix(k, k)) > floor)) return k;
  }
  return terms;
}

Status CheckSamples(const SurfaceSamples& s) {
  if (s.outputs == nullptr || s.x.size() != s.y.size() ||
      static_cast<std::size_t>(s.outputs->rows()) != s.x.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "surface fit: inputs and outputs differ in length");
  }
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) ||
        !s.outputs->row(static_cast<Eigen::Index>(i)).allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "surface fit: point " + std::to_string(i) + " is not finite");
    }
  }
  return {};
}

}  // namespace

Status OrderSelectionOptions::Validate() const {
  if (min_order < 1 || max_order > kMaxSurfaceOrder || min_order > max_order) {
    return MakeError(ErrorCode::kInvalidArgument, "order range must satisfy 1 <= min <= max <= " +
                                                      std::to_string(kMaxSurfaceOrder));
  }
  if (folds < 2) return MakeError(ErrorCode::kInvalidArgument, "cross-validation needs >= 2 folds");
  if (!(tolerance >= 0.0 && tolerance < 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "order tolerance must lie in [0, 1)");
  }
  if (!(min_points_per_term >= 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "min_points_per_term must be >= 1");
  }
  return {};
}

std::vector<int> AssignFolds(std::size_t n, int folds, std::uint64_t seed) {
  folds = std::max(folds, 1);  // a single fold holds everything
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  std::uint64_t state = seed;
  for (std::size_t i = n; i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(NextRandom(state) % i);
    std::swap(perm[i - 1], perm[j]);
  }
  std::vector<int> fold(n);
  for (std::size_t r = 0; r < n; ++r) fold[perm[r]] = static_cast<int>(r % folds);
  return fold;
}

Result<OrderSelection> SelectOrdersByCrossValidation(const SurfaceSamples& s,
                                                     const InputScaling& scaling,
                                                     const OrderSelectionOptions& options) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = CheckSamples(s); !ok) return std::unexpected(ok.error());
  const std::size_t n = s.x.size();
  if (static_cast<std::size_t>(options.folds) > n) {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::to_string(options.folds) + "-fold cross-validation of " +
                         std::to_string(n) + " points: give at most one fold per point (folds)");
  }
  const Eigen::Index m = s.outputs->cols();
  const int n_orders = options.max_order - options.min_order + 1;
  const std::vector<int> fold = AssignFolds(n, options.folds, options.seed);

  std::size_t smallest_train = n;
  for (int f = 0; f < options.folds; ++f) {
    smallest_train = std::min<std::size_t>(
        smallest_train, n - static_cast<std::size_t>(std::ranges::count(fold, f)));
  }
  int top = options.min_order - 1;  // highest order with enough points in every fold
  for (int k = options.min_order; k <= options.max_order; ++k) {
    if (static_cast<double>(smallest_train) >= options.min_points_per_term * TermCount(k)) top = k;
  }
  if (top < options.min_order) {
    return MakeError(ErrorCode::kNumerical,
                     "surface fit: " + std::to_string(n) + " points are too few for order " +
                         std::to_string(options.min_order) + " with " +
                         std::to_string(options.folds) + "-fold cross-validation");
  }

  Eigen::MatrixXd sse = Eigen::MatrixXd::Zero(n_orders, m);
  std::vector<bool> usable(n_orders, true);
  for (int k = top + 1; k <= options.max_order; ++k) usable[k - options.min_order] = false;
  const int terms_top = TermCount(top);
  for (int f = 0; f < options.folds; ++f) {
    std::vector<std::size_t> train, test;
    for (std::size_t i = 0; i < n; ++i) (fold[i] == f ? test : train).push_back(i);
    if (test.empty()) continue;
    const Eigen::MatrixXd a_train = DesignMatrix(top, s, scaling, train);
    const Eigen::MatrixXd a_test = DesignMatrix(top, s, scaling, test);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a_train);
    const Eigen::MatrixXd qty = qr.householderQ().adjoint() * Rows(*s.outputs, train);
    const int rank = UsableTerms(qr.matrixQR(), terms_top);
    for (int k = options.min_order; k <= top; ++k) {
      const int t = TermCount(k);
      if (t > rank) {
        usable[k - options.min_order] = false;
        continue;
      }
      const Eigen::MatrixXd c =
          qr.matrixQR().topLeftCorner(t, t).triangularView<Eigen::Upper>().solve(qty.topRows(t));
      const Eigen::MatrixXd residual = a_test.leftCols(t) * c - Rows(*s.outputs, test);
      sse.row(k - options.min_order) += residual.colwise().squaredNorm();
    }
  }

  OrderSelection out;
  out.min_order = options.min_order;
  out.cv_rmse = Eigen::MatrixXd::Constant(n_orders, m, std::numeric_limits<double>::infinity());
  for (int r = 0; r < n_orders; ++r) {
    if (usable[r]) out.cv_rmse.row(r) = (sse.row(r) / static_cast<double>(n)).cwiseSqrt();
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    const double best = out.cv_rmse.col(j).minCoeff();
    if (!std::isfinite(best)) {
      return MakeError(ErrorCode::kNumerical,
                       "surface fit: no order could be fitted (rank deficient)");
    }
    int chosen = options.min_order;
    for (int r = 0; r < n_orders; ++r) {
      if (out.cv_rmse(r, j) <= best * (1.0 + options.tolerance)) {
        chosen = options.min_order + r;
        break;
      }
    }
    out.orders.push_back(chosen);
  }
  return out;
}

Result<std::vector<PolynomialSurface>> FitPolynomialSurfaces(const SurfaceSamples& s,
                                                             const InputScaling& scaling,
                                                             std::span<const int> orders) {
  if (auto ok = CheckSamples(s); !ok) return std::unexpected(ok.error());
  if (static_cast<Eigen::Index>(orders.size()) != s.outputs->cols() || orders.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "surface fit: one order per output is required");
  }
  for (int k : orders) {
    if (k < 0 || k > kMaxSurfaceOrder) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          "surface order " + std::to_string(k) + " outside 0.." + std::to_string(kMaxSurfaceOrder));
    }
  }
  const int top = *std::ranges::max_element(orders);
  const int terms_top = TermCount(top);
  const std::size_t n = s.x.size();
  if (n < static_cast<std::size_t>(terms_top) + 1) {
    return MakeError(ErrorCode::kNumerical, "surface fit: order " + std::to_string(top) +
                                                " needs more than " + std::to_string(terms_top) +
                                                " points, have " + std::to_string(n));
  }
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  const Eigen::MatrixXd a = DesignMatrix(top, s, scaling, all);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd qty = qr.householderQ().adjoint() * (*s.outputs);
  const int rank = UsableTerms(qr.matrixQR(), terms_top);

  std::vector<PolynomialSurface> surfaces;
  for (std::size_t j = 0; j < orders.size(); ++j) {
    const int t = TermCount(orders[j]);
    if (t > rank) {
      return MakeError(ErrorCode::kNumerical, "surface fit: order " + std::to_string(orders[j]) +
                                                  " is rank deficient on these points");
    }
    const Eigen::VectorXd c =
        qr.matrixQR().topLeftCorner(t, t).triangularView<Eigen::Upper>().solve(
            qty.col(static_cast<Eigen::Index>(j)).head(t));
    PolynomialSurface surface;
    surface.order = orders[j];
    surface.scaling = scaling;
    surface.coefficients.assign(c.data(), c.data() + t);
    surfaces.push_back(std::move(surface));
  }
  return surfaces;
}

Result<Eigen::MatrixXd> PolynomialLeaveOneOutResiduals(const SurfaceSamples& s,
                                                       const InputScaling& scaling,
                                                       std::span<const int> orders) {
  auto surfaces = FitPolynomialSurfaces(s, scaling, orders);  // checks samples, orders, rank
  if (!surfaces) return std::unexpected(surfaces.error());
  const int top = *std::ranges::max_element(orders);
  const std::size_t n = s.x.size();
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  const Eigen::MatrixXd a = DesignMatrix(top, s, scaling, all);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  // Thin Q: its leading t columns span the order whose basis has t terms (nested bases).
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), TermCount(top));
  Eigen::MatrixXd out(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(orders.size()));
  for (std::size_t j = 0; j < orders.size(); ++j) {
    const PolynomialSurface& surface = (*surfaces)[j];
    const int t = TermCount(orders[j]);
    for (std::size_t i = 0; i < n; ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      const double h = q.row(r).head(t).squaredNorm();
      const double fitted = surface.Evaluate(s.x[i], s.y[i]);
      const double e = fitted - (*s.outputs)(r, static_cast<Eigen::Index>(j));
      out(r, static_cast<Eigen::Index>(j)) =
          h < 1.0 - 1e-12 ? e / (1.0 - h) : std::numeric_limits<double>::infinity();
    }
  }
  return out;
}

}  // namespace probecal
