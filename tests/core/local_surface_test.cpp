#include "probecal/core/local_surface.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/QR>

namespace probecal {
namespace {

struct Cloud {
  std::vector<double> x, y;
  Eigen::MatrixXd z;  // n x outputs
};

double Quadratic(double x, double y) {
  return 1.0 + 2.0 * x - 3.0 * y + 0.5 * x * x + x * y - 2.0 * y * y;
}
double Smooth(double x, double y) { return std::sin(3.0 * x) * std::cos(2.0 * y); }

// Scattered points in [0, 2] x [-1, 1] with columns Quadratic, Smooth and a linear function.
Cloud RandomCloud(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, 2.0), uy(-1.0, 1.0);
  Cloud c;
  c.z.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    c.x.push_back(ux(rng));
    c.y.push_back(uy(rng));
    c.z(i, 0) = Quadratic(c.x[i], c.y[i]);
    c.z(i, 1) = Smooth(c.x[i], c.y[i]);
    c.z(i, 2) = 0.3 * c.x[i] - 0.7 * c.y[i];
  }
  return c;
}

// Independent reference for one output: brute-force k nearest in scaled space, tricube weights
// w = (1 - (d/h)^3)^3 with h = 1.1 * (distance of the k-th) (+1e-12, as local_surface.cpp), and a
// weighted fit of the given degree centred at the query; the value is the constant term.
double BruteForce(const Cloud& c, int col, const InputScaling& sc, double x, double y, int k,
                  int degree, int skip = -1) {
  const double qx = sc.ScaleX(x), qy = sc.ScaleY(y);
  const int n = static_cast<int>(c.x.size());
  std::vector<double> dist(n);
  std::vector<int> idx;
  for (int i = 0; i < n; ++i) {
    dist[i] = std::hypot(sc.ScaleX(c.x[i]) - qx, sc.ScaleY(c.y[i]) - qy);
    if (i != skip) idx.push_back(i);
  }
  std::ranges::sort(idx, [&](int a, int b) { return dist[a] < dist[b]; });
  idx.resize(k);
  const double h = 1.1 * dist[idx.back()] + 1e-12;
  const int terms = (degree + 1) * (degree + 2) / 2;
  Eigen::MatrixXd a(k, terms);
  Eigen::VectorXd b(k);
  for (int r = 0; r < k; ++r) {
    const int i = idx[r];
    const double dx = sc.ScaleX(c.x[i]) - qx, dy = sc.ScaleY(c.y[i]) - qy;
    const double q = dist[i] / h;
    const double sw = std::sqrt(std::pow(1.0 - q * q * q, 3));
    int t = 0;
    for (int d = 0; d <= degree; ++d) {
      for (int j = 0; j <= d; ++j) a(r, t++) = sw * std::pow(dx, d - j) * std::pow(dy, j);
    }
    b(r) = sw * c.z(i, col);
  }
  return a.colPivHouseholderQr().solve(b)(0);
}

Result<LocalSurface> Fixed(const Cloud& c, const InputScaling& sc,
                           std::vector<LocalFitSetting> settings) {
  return LocalSurface::FromPoints(c.x, c.y, c.z, sc, std::move(settings));
}

TEST(LocalSurface, ReproducesQuadraticExactly) {
  const Cloud c = RandomCloud(200, 1);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  for (int degree : {2, 3}) {
    auto s = Fixed(c, sc, {{18, degree}, {18, degree}, {18, degree}});
    ASSERT_TRUE(s.has_value()) << s.error().message;
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> ux(0.2, 1.8), uy(-0.8, 0.8);
    for (int i = 0; i < 100; ++i) {
      const double x = ux(rng), y = uy(rng);
      double out[3];
      s->Evaluate(x, y, out);
      EXPECT_NEAR(out[0], Quadratic(x, y), 1e-10);
      EXPECT_NEAR(out[2], 0.3 * x - 0.7 * y, 1e-12);
    }
  }
}

TEST(LocalSurface, ApproximatesSmoothFunction) {
  const Cloud c = RandomCloud(400, 3);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  LocalSurfaceOptions options;
  options.fixed = {{27, 3}};
  auto s = LocalSurface::Build({c.x, c.y, &c.z}, sc, options);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(0.1, 1.9), uy(-0.9, 0.9);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double x = ux(rng), y = uy(rng);
    double out[3];
    s->Evaluate(x, y, out);
    worst = std::max(worst, std::abs(out[1] - Smooth(x, y)));
  }
  EXPECT_LT(worst, 1e-2);  // 1 % of the amplitude, with points ~0.1 apart
  EXPECT_LT(s->loo_rmse()[1], 3e-3);
  EXPECT_GT(worst, 1e-7);  // not a polynomial: no exact reproduction
}

TEST(LocalSurface, BuildSelectsByLeaveOneOut) {
  const Cloud c = RandomCloud(150, 5);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  LocalSurfaceOptions options;
  options.neighbour_candidates = {12, 20};
  options.degree_candidates = {1, 2};
  auto s = LocalSurface::Build({c.x, c.y, &c.z}, sc, options);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  ASSERT_EQ(s->outputs(), 3);
  ASSERT_EQ(s->settings().size(), 3u);
  ASSERT_EQ(s->loo_rmse().size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(std::isfinite(s->loo_rmse()[j]));
    const LocalFitSetting st = s->settings()[j];
    EXPECT_TRUE(st.neighbours == 12 || st.neighbours == 20);
    EXPECT_TRUE(st.degree == 1 || st.degree == 2);
  }
  EXPECT_EQ(s->settings()[0].degree, 2);  // a plane cannot follow the quadratic
  EXPECT_LT(s->loo_rmse()[0], 1e-10);
  EXPECT_GT(s->loo_rmse()[1], 1e-6);  // not a polynomial: a real residual
}

TEST(LocalSurface, LeaveOneOutRmseMatchesBruteForce) {
  const Cloud c = RandomCloud(80, 6);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  LocalSurfaceOptions options;
  options.fixed = {{10, 1}, {15, 2}, {6, 1}};
  auto s = LocalSurface::Build({c.x, c.y, &c.z}, sc, options);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(s->settings()[j].neighbours, options.fixed[j].neighbours);
    EXPECT_EQ(s->settings()[j].degree, options.fixed[j].degree);
    double sse = 0.0;
    for (int i = 0; i < 80; ++i) {
      const double e = BruteForce(c, j, sc, c.x[i], c.y[i], options.fixed[j].neighbours,
                                  options.fixed[j].degree, i) -
                       c.z(i, j);
      sse += e * e;
    }
    EXPECT_NEAR(s->loo_rmse()[j], std::sqrt(sse / 80), 1e-9) << j;
  }
}

TEST(LocalSurface, FromPointsReproducesBuiltSurface) {
  const Cloud c = RandomCloud(150, 7);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  LocalSurfaceOptions options;
  options.neighbour_candidates = {12, 27};
  options.degree_candidates = {1, 3};
  auto built = LocalSurface::Build({c.x, c.y, &c.z}, sc, options);
  ASSERT_TRUE(built.has_value()) << built.error().message;
  auto rebuilt = LocalSurface::FromPoints(built->x(), built->y(), built->values(), built->scaling(),
                                          built->settings());
  ASSERT_TRUE(rebuilt.has_value()) << rebuilt.error().message;
  EXPECT_TRUE(rebuilt->loo_rmse().empty());
  EXPECT_EQ(rebuilt->x(), c.x);
  // The stored leave-one-out RMSE travels along when given, one per output.
  auto with_loo = LocalSurface::FromPoints(built->x(), built->y(), built->values(),
                                           built->scaling(), built->settings(), built->loo_rmse());
  ASSERT_TRUE(with_loo.has_value());
  EXPECT_EQ(with_loo->loo_rmse(), built->loo_rmse());
  EXPECT_FALSE(LocalSurface::FromPoints(built->x(), built->y(), built->values(), built->scaling(),
                                        built->settings(), {0.1})
                   .has_value());
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ux(-0.1, 2.1), uy(-1.1, 1.1);
  for (int i = 0; i < 50; ++i) {
    const double x = ux(rng), y = uy(rng);
    double a[3], b[3];
    built->Evaluate(x, y, a);
    rebuilt->Evaluate(x, y, b);
    for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(a[j], b[j]);
  }
}

// The kd-tree must find exactly the k nearest points: compare with brute force everywhere,
// including queries outside the data and anisotropic scaling.
TEST(LocalSurface, NeighboursMatchBruteForce) {
  Cloud c = RandomCloud(400, 9);
  for (double& y : c.y) y *= 30.0;  // very different input ranges: scaling matters
  for (int i = 0; i < 400; ++i) c.z.row(i).setConstant(Smooth(c.x[i], c.y[i] / 30.0));
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  // One neighbour count per output: each takes the leading part of the k = 40 search.
  const std::vector<LocalFitSetting> settings = {{4, 1}, {13, 1}, {40, 1}};
  auto s = Fixed(c, sc, settings);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> ux(-0.5, 2.5), uy(-40.0, 40.0);
  for (int i = 0; i < 150; ++i) {
    const double x = ux(rng), y = uy(rng);
    double out[3];
    s->Evaluate(x, y, out);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(out[j], BruteForce(c, j, sc, x, y, settings[j].neighbours, 1), 1e-9)
          << "k=" << settings[j].neighbours << " at " << x << ", " << y;
    }
  }
}

TEST(LocalSurface, HigherDegreesMatchBruteForce) {
  const Cloud c = RandomCloud(250, 11);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  auto s = Fixed(c, sc, {{12, 2}, {20, 3}, {8, 1}});
  ASSERT_TRUE(s.has_value());
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> ux(0.0, 2.0), uy(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const double x = ux(rng), y = uy(rng);
    double out[3];
    s->Evaluate(x, y, out);
    EXPECT_NEAR(out[0], BruteForce(c, 0, sc, x, y, 12, 2), 1e-9);
    EXPECT_NEAR(out[1], BruteForce(c, 1, sc, x, y, 20, 3), 1e-9);
    EXPECT_NEAR(out[2], BruteForce(c, 2, sc, x, y, 8, 1), 1e-9);
  }
}

TEST(LocalSurfaceErrors, FromPointsRejectsBadInput) {
  const Cloud c = RandomCloud(30, 13);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  const std::vector<LocalFitSetting> ok = {{6, 1}, {6, 1}, {6, 1}};
  EXPECT_TRUE(Fixed(c, sc, ok).has_value());
  std::vector<double> y_short(c.y.begin(), c.y.end() - 1);
  EXPECT_FALSE(LocalSurface::FromPoints(c.x, y_short, c.z, sc, ok).has_value());
  EXPECT_FALSE(Fixed(c, sc, {{6, 1}, {6, 1}}).has_value());           // one per output
  EXPECT_FALSE(Fixed(c, sc, {{6, 0}, {6, 1}, {6, 1}}).has_value());   // degree 0
  EXPECT_FALSE(Fixed(c, sc, {{30, 4}, {6, 1}, {6, 1}}).has_value());  // degree 4
  EXPECT_FALSE(Fixed(c, sc, {{5, 2}, {6, 1}, {6, 1}}).has_value());   // 5 < 6 terms
  EXPECT_FALSE(Fixed(c, sc, {{31, 1}, {6, 1}, {6, 1}}).has_value());  // more than n
  Cloud bad = c;
  bad.z(3, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Fixed(bad, sc, ok).has_value());
  bad = c;
  bad.x[4] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Fixed(bad, sc, ok).has_value());
}

TEST(LocalSurfaceErrors, BuildRejectsBadOptions) {
  const Cloud c = RandomCloud(30, 14);
  const InputScaling sc = InputScaling::FromData(c.x, c.y);
  const SurfaceSamples samples{c.x, c.y, &c.z};
  // The error code, or kCancelled (never produced by Build) when it unexpectedly succeeded.
  auto expect_error = [&](const LocalSurfaceOptions& o) -> ErrorCode {
    auto s = LocalSurface::Build(samples, sc, o);
    return s.has_value() ? ErrorCode::kCancelled : s.error().code;
  };
  LocalSurfaceOptions o;
  o.degree_candidates = {4};
  EXPECT_EQ(expect_error(o), ErrorCode::kInvalidArgument);
  o = {};
  o.neighbour_candidates = {2};
  EXPECT_EQ(expect_error(o), ErrorCode::kInvalidArgument);
  o = {};
  o.neighbour_candidates.clear();
  EXPECT_EQ(expect_error(o), ErrorCode::kInvalidArgument);
  o = {};
  o.min_points_per_term = 0.5;
  EXPECT_EQ(expect_error(o), ErrorCode::kInvalidArgument);
  o = {};
  o.fixed = {{4, 2}};  // 4 neighbours cannot carry 6 terms
  EXPECT_EQ(expect_error(o), ErrorCode::kInvalidArgument);
  o = {};
  o.neighbour_candidates = {40, 60};  // all >= n
  EXPECT_EQ(expect_error(o), ErrorCode::kNumerical);
  o = {};
  o.fixed = {{30, 1}};  // leave-one-out leaves only 29
  EXPECT_EQ(expect_error(o), ErrorCode::kNumerical);
  EXPECT_FALSE(LocalSurface::Build({c.x, c.y, nullptr}, sc, {}).has_value());
  const std::vector<double> three = {0.0, 1.0, 2.0};
  Eigen::MatrixXd z3 = Eigen::MatrixXd::Zero(3, 1);
  EXPECT_FALSE(LocalSurface::Build({three, three, &z3}, sc, {}).has_value());
}

}  // namespace
}  // namespace probecal
