#include "probecal/core/surface_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/QR>

#include "probecal/core/polynomial_surface.hpp"

namespace probecal {
namespace {

// A random polynomial of exact total degree `degree` in monomials x^i y^j.
struct Monomials {
  int degree = 0;
  std::vector<double> coefficients;  // by total degree, then by power of y

  Monomials(int deg, std::mt19937_64& rng) : degree(deg) {
    std::uniform_real_distribution<double> mag(0.5, 1.0);
    std::bernoulli_distribution sign(0.5);
    for (int k = 0; k < TermCount(deg); ++k)
      coefficients.push_back(sign(rng) ? mag(rng) : -mag(rng));
  }
  [[nodiscard]] double operator()(double x, double y) const {
    double sum = 0.0;
    int k = 0;
    for (int d = 0; d <= degree; ++d) {
      for (int j = 0; j <= d; ++j) sum += coefficients[k++] * std::pow(x, d - j) * std::pow(y, j);
    }
    return sum;
  }
};

struct Scatter {
  std::vector<double> x, y;
};

Scatter RandomPoints(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(-1.3, 0.9);
  std::uniform_real_distribution<double> uy(-0.4, 1.6);
  Scatter s;
  for (int i = 0; i < n; ++i) {
    s.x.push_back(ux(rng));
    s.y.push_back(uy(rng));
  }
  return s;
}

TEST(InputScaling, FromDataMapsBoundingBoxToUnitSquare) {
  const std::vector<double> x = {3.0, -1.0, 2.0, 0.5};
  const std::vector<double> y = {10.0, 12.0, 11.0, 14.0};
  const InputScaling s = InputScaling::FromData(x, y);
  EXPECT_DOUBLE_EQ(s.ScaleX(-1.0), -1.0);
  EXPECT_DOUBLE_EQ(s.ScaleX(3.0), 1.0);
  EXPECT_DOUBLE_EQ(s.ScaleX(1.0), 0.0);
  EXPECT_DOUBLE_EQ(s.ScaleY(10.0), -1.0);
  EXPECT_DOUBLE_EQ(s.ScaleY(14.0), 1.0);
  EXPECT_DOUBLE_EQ(s.centre[1], 12.0);
  EXPECT_DOUBLE_EQ(s.half_range[1], 2.0);
  // A constant input still gives a usable (positive) half range.
  const InputScaling flat = InputScaling::FromData(std::vector<double>{2.0, 2.0}, y);
  EXPECT_GT(flat.half_range[0], 0.0);
  EXPECT_DOUBLE_EQ(flat.ScaleX(2.0), 0.0);
}

TEST(SurfaceFit, ReproducesExactPolynomialsOfEveryOrder) {
  std::mt19937_64 rng(11);
  const Scatter pts = RandomPoints(150, rng);
  const InputScaling scaling = InputScaling::FromData(pts.x, pts.y);
  for (int degree = 1; degree <= kMaxSurfaceOrder; ++degree) {
    const Monomials poly(degree, rng);
    Eigen::MatrixXd z(static_cast<Eigen::Index>(pts.x.size()), 1);
    for (std::size_t i = 0; i < pts.x.size(); ++i)
      z(static_cast<Eigen::Index>(i), 0) = poly(pts.x[i], pts.y[i]);
    const int order[] = {degree};
    auto fit = FitPolynomialSurfaces({pts.x, pts.y, &z}, scaling, order);
    ASSERT_TRUE(fit.has_value()) << fit.error().message;
    ASSERT_EQ(fit->size(), 1u);
    const PolynomialSurface& s = fit->front();
    EXPECT_EQ(s.order, degree);
    EXPECT_EQ(static_cast<int>(s.coefficients.size()), TermCount(degree));
    EXPECT_TRUE(s.Validate().has_value());
    const Scatter probe = RandomPoints(50, rng);
    for (std::size_t i = 0; i < probe.x.size(); ++i) {
      const double truth = poly(probe.x[i], probe.y[i]);
      EXPECT_NEAR(s.Evaluate(probe.x[i], probe.y[i]), truth, 1e-9 * std::max(1.0, std::abs(truth)))
          << "degree " << degree;
    }
  }
}

TEST(SurfaceFit, UnderfittingAnExactPolynomialLeavesAResidual) {
  std::mt19937_64 rng(12);
  const Scatter pts = RandomPoints(120, rng);
  const Monomials poly(4, rng);
  Eigen::MatrixXd z(static_cast<Eigen::Index>(pts.x.size()), 1);
  for (std::size_t i = 0; i < pts.x.size(); ++i)
    z(static_cast<Eigen::Index>(i), 0) = poly(pts.x[i], pts.y[i]);
  const int order[] = {3};
  auto fit = FitPolynomialSurfaces({pts.x, pts.y, &z}, InputScaling::FromData(pts.x, pts.y), order);
  ASSERT_TRUE(fit.has_value());
  double worst = 0.0;
  for (std::size_t i = 0; i < pts.x.size(); ++i) {
    worst = std::max(worst, std::abs(fit->front().Evaluate(pts.x[i], pts.y[i]) -
                                     z(static_cast<Eigen::Index>(i), 0)));
  }
  EXPECT_GT(worst, 1e-3);
}

// Nested QR (one factorisation of the order-8 basis) must give the plain least-squares answer of
// each lower order. Reference: monomials of the scaled inputs, column-pivoted QR.
TEST(SurfaceFit, NestedOrdersMatchDirectLeastSquares) {
  std::mt19937_64 rng(13);
  const Scatter pts = RandomPoints(200, rng);
  const InputScaling scaling = InputScaling::FromData(pts.x, pts.y);
  std::normal_distribution<double> noise(0.0, 0.05);
  const auto n = static_cast<Eigen::Index>(pts.x.size());
  Eigen::MatrixXd z(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = pts.x[i], y = pts.y[i];
    z(i, 0) = std::sin(2.0 * x) * std::cos(y) + noise(rng);
    z(i, 1) = std::exp(0.5 * x * y) + noise(rng);
  }
  for (int k = 1; k <= kMaxSurfaceOrder; ++k) {
    const int orders[] = {k, kMaxSurfaceOrder};  // the top order forces the nested path for k
    auto fit = FitPolynomialSurfaces({pts.x, pts.y, &z}, scaling, orders);
    ASSERT_TRUE(fit.has_value()) << fit.error().message;
    auto monomial_row = [&](double x, double y, int order) {
      const double xs = scaling.ScaleX(x), ys = scaling.ScaleY(y);
      Eigen::RowVectorXd row(TermCount(order));
      int c = 0;
      for (int d = 0; d <= order; ++d) {
        for (int j = 0; j <= d; ++j) row(c++) = std::pow(xs, d - j) * std::pow(ys, j);
      }
      return row;
    };
    for (int out = 0; out < 2; ++out) {
      const int order = orders[out];
      Eigen::MatrixXd a(n, TermCount(order));
      for (Eigen::Index i = 0; i < n; ++i) a.row(i) = monomial_row(pts.x[i], pts.y[i], order);
      const Eigen::VectorXd c = a.colPivHouseholderQr().solve(z.col(out));
      const Scatter probe = RandomPoints(40, rng);
      for (std::size_t i = 0; i < probe.x.size(); ++i) {
        const double direct = monomial_row(probe.x[i], probe.y[i], order).dot(c);
        EXPECT_NEAR((*fit)[out].Evaluate(probe.x[i], probe.y[i]), direct, 1e-9)
            << "order " << order;
      }
    }
  }
}

TEST(AssignFolds, DeterministicBalancedAndCovering) {
  for (std::size_t n : {10u, 97u, 1000u}) {
    for (int folds : {2, 5, 10}) {
      const std::vector<int> a = AssignFolds(n, folds, 42);
      EXPECT_EQ(a, AssignFolds(n, folds, 42));
      ASSERT_EQ(a.size(), n);
      std::vector<int> counts(folds, 0);
      for (int f : a) {
        ASSERT_GE(f, 0);
        ASSERT_LT(f, folds);
        ++counts[f];
      }
      const auto [lo, hi] = std::ranges::minmax(counts);
      EXPECT_LE(hi - lo, 1);
      EXPECT_GT(lo, 0);
    }
  }
  // A different seed deals differently; the assignment is not simply i % folds.
  const std::vector<int> a = AssignFolds(200, 10, 1);
  EXPECT_NE(a, AssignFolds(200, 10, 2));
  std::vector<int> round_robin(200);
  for (int i = 0; i < 200; ++i) round_robin[i] = i % 10;
  EXPECT_NE(a, round_robin);
  // Regression (found by the core tests): folds <= 0 divided by zero; now one fold.
  EXPECT_EQ(AssignFolds(5, 0, 1), std::vector<int>(5, 0));
  EXPECT_EQ(AssignFolds(5, -3, 1), std::vector<int>(5, 0));
}

Eigen::MatrixXd SampleOutputs(const std::vector<Monomials>& polys, const Scatter& pts, double sigma,
                              std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  Eigen::MatrixXd z(static_cast<Eigen::Index>(pts.x.size()),
                    static_cast<Eigen::Index>(polys.size()));
  for (std::size_t i = 0; i < pts.x.size(); ++i) {
    for (std::size_t j = 0; j < polys.size(); ++j) {
      z(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          polys[j](pts.x[i], pts.y[i]) + noise(rng);
    }
  }
  return z;
}

TEST(SelectOrders, PicksTheTrueOrderOfACubic) {
  std::mt19937_64 rng(21);
  const Scatter pts = RandomPoints(400, rng);
  const Eigen::MatrixXd z = SampleOutputs({Monomials(3, rng)}, pts, 1e-3, rng);
  auto sel =
      SelectOrdersByCrossValidation({pts.x, pts.y, &z}, InputScaling::FromData(pts.x, pts.y), {});
  ASSERT_TRUE(sel.has_value()) << sel.error().message;
  ASSERT_EQ(sel->orders.size(), 1u);
  EXPECT_EQ(sel->orders[0], 3);
  EXPECT_EQ(sel->min_order, 1);
  ASSERT_EQ(sel->cv_rmse.rows(), kMaxSurfaceOrder);
  ASSERT_EQ(sel->cv_rmse.cols(), 1);
  // Order 2 misses the cubic terms by far; order 3 is at the noise level.
  EXPECT_GT(sel->cv_rmse(1, 0), 10 * sel->cv_rmse(2, 0));
  EXPECT_NEAR(sel->cv_rmse(2, 0), 1e-3, 0.3e-3);
}

TEST(SelectOrders, PicksEachOutputsOwnOrder) {
  std::mt19937_64 rng(22);
  const Scatter pts = RandomPoints(500, rng);
  const std::vector<int> truth = {1, 2, 4, 6};
  std::vector<Monomials> polys;
  for (int d : truth) polys.emplace_back(d, rng);
  const Eigen::MatrixXd z = SampleOutputs(polys, pts, 1e-4, rng);
  auto sel =
      SelectOrdersByCrossValidation({pts.x, pts.y, &z}, InputScaling::FromData(pts.x, pts.y), {});
  ASSERT_TRUE(sel.has_value()) << sel.error().message;
  EXPECT_EQ(sel->orders, truth);
}

TEST(SelectOrders, TooFewPointsCapTheOrders) {
  std::mt19937_64 rng(23);
  const Scatter pts = RandomPoints(40, rng);  // 36 per training fold: order 8 (45 terms) is out
  const Eigen::MatrixXd z = SampleOutputs({Monomials(2, rng)}, pts, 1e-3, rng);
  auto sel =
      SelectOrdersByCrossValidation({pts.x, pts.y, &z}, InputScaling::FromData(pts.x, pts.y), {});
  ASSERT_TRUE(sel.has_value()) << sel.error().message;
  EXPECT_EQ(sel->orders[0], 2);
  EXPECT_TRUE(std::isinf(sel->cv_rmse(kMaxSurfaceOrder - 1, 0)));
  EXPECT_TRUE(std::isfinite(sel->cv_rmse(1, 0)));
}

TEST(SurfaceFitErrors, BadInputsReturnErrors) {
  const std::vector<double> x = {0.0, 1.0, 2.0, 3.0, 4.0};
  const std::vector<double> y = {0.0, 1.0, 0.0, 1.0, 2.0};
  const std::vector<double> y_short = {0.0, 1.0};
  Eigen::MatrixXd z = Eigen::MatrixXd::Ones(5, 1);
  const InputScaling scaling = InputScaling::FromData(x, y);
  const int order1[] = {1};

  EXPECT_FALSE(FitPolynomialSurfaces({x, y_short, &z}, scaling, order1).has_value());
  EXPECT_FALSE(FitPolynomialSurfaces({x, y, nullptr}, scaling, order1).has_value());
  const int two_orders[] = {1, 1};
  EXPECT_FALSE(FitPolynomialSurfaces({x, y, &z}, scaling, two_orders).has_value());
  const int order9[] = {9};
  EXPECT_FALSE(FitPolynomialSurfaces({x, y, &z}, scaling, order9).has_value());
  const int order2[] = {2};  // 6 terms, 5 points
  auto few = FitPolynomialSurfaces({x, y, &z}, scaling, order2);
  ASSERT_FALSE(few.has_value());
  EXPECT_EQ(few.error().code, ErrorCode::kNumerical);

  Eigen::MatrixXd z_nan = z;
  z_nan(2, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FitPolynomialSurfaces({x, y, &z_nan}, scaling, order1).has_value());
  std::vector<double> x_inf = x;
  x_inf[3] = std::numeric_limits<double>::infinity();
  auto inf = FitPolynomialSurfaces({x_inf, y, &z}, scaling, order1);
  ASSERT_FALSE(inf.has_value());
  EXPECT_EQ(inf.error().code, ErrorCode::kInvalidArgument);

  EXPECT_FALSE(SelectOrdersByCrossValidation({x, y_short, &z}, scaling, {}).has_value());
  EXPECT_FALSE(SelectOrdersByCrossValidation({x, y, &z_nan}, scaling, {}).has_value());
  // More folds than points (issue 17: --folds 1000000000 ran on for minutes).
  auto many_folds = SelectOrdersByCrossValidation({x, y, &z}, scaling, {});
  ASSERT_FALSE(many_folds.has_value());
  EXPECT_EQ(many_folds.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(many_folds.error().message.find("10-fold cross-validation of 5 points"),
            std::string::npos);
  OrderSelectionOptions five_folds;
  five_folds.folds = 5;
  auto too_few = SelectOrdersByCrossValidation({x, y, &z}, scaling, five_folds);
  ASSERT_FALSE(too_few.has_value());
  EXPECT_EQ(too_few.error().code, ErrorCode::kNumerical);
}

TEST(SurfaceFitErrors, InvalidOptions) {
  EXPECT_TRUE(OrderSelectionOptions{}.Validate().has_value());
  const OrderSelectionOptions bad[] = {
      {.min_order = 0}, {.max_order = 9},    {.min_order = 5, .max_order = 3},
      {.folds = 1},     {.tolerance = -0.1}, {.min_points_per_term = 0.5},
  };
  std::mt19937_64 rng(24);
  const Scatter pts = RandomPoints(200, rng);
  const Eigen::MatrixXd z = SampleOutputs({Monomials(2, rng)}, pts, 1e-3, rng);
  for (const auto& o : bad) {
    EXPECT_FALSE(o.Validate().has_value());
    auto r =
        SelectOrdersByCrossValidation({pts.x, pts.y, &z}, InputScaling::FromData(pts.x, pts.y), o);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  }
}

TEST(SurfaceFitErrors, CollinearPointsAreRankDeficient) {
  std::vector<double> x, y;
  for (int i = 0; i < 30; ++i) {
    x.push_back(0.1 * i);
    y.push_back(0.2 * i);  // on one line: x and y terms are dependent
  }
  Eigen::MatrixXd z(30, 1);
  for (int i = 0; i < 30; ++i) z(i, 0) = x[i];
  const int order[] = {2};
  auto fit = FitPolynomialSurfaces({x, y, &z}, InputScaling::FromData(x, y), order);
  ASSERT_FALSE(fit.has_value());
  EXPECT_EQ(fit.error().code, ErrorCode::kNumerical);
}

}  // namespace
}  // namespace probecal
