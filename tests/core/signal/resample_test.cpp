// Cubic resampling: exactness on quadratics (the finite-difference slopes are exact there), gaps,
// NaN, the span limits, the angle variant across 0/360 and the error for non-increasing times.
#include "probecal/core/signal/resample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace probecal::signal {
namespace {

// Non-uniform knot times (jittered 50 Hz).
std::vector<double> JitteredTimes(std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = static_cast<double>(i);
    t[i] = 0.02 * k + 0.006 * std::sin(1.7 * k) * (i > 0 ? 1.0 : 0.0);
  }
  return t;
}

double Quadratic(double t) { return 3.0 + 2.0 * t - 0.5 * t * t; }

TEST(ResampleCubic, ReproducesAQuadraticExactlyOnNonUniformTimes) {
  const auto t = JitteredTimes(60);
  std::vector<double> x;
  for (double ti : t) x.push_back(Quadratic(ti));
  std::vector<double> t_out;
  for (double s = t.front(); s <= t.back(); s += 0.0031) t_out.push_back(s);
  t_out.push_back(t.back());
  const auto y = ResampleCubic(t, x, t_out);
  ASSERT_TRUE(y) << y.error().message;
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    EXPECT_NEAR((*y)[i], Quadratic(t_out[i]), 1e-12) << "t = " << t_out[i];
  }
}

TEST(ResampleCubic, SmoothSineTo200HzIsAccurate) {
  const auto t = JitteredTimes(500);  // 10 s at ~50 Hz
  std::vector<double> x;
  const double w = 2.0 * std::numbers::pi * 0.3;
  for (double ti : t) x.push_back(std::sin(w * ti));
  std::vector<double> t_out;
  for (double s = 0.0021; s < 9.9; s += 0.005) t_out.push_back(s);
  const auto y = ResampleCubic(t, x, t_out);
  ASSERT_TRUE(y);
  double worst = 0.0;
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    worst = std::max(worst, std::abs((*y)[i] - std::sin(w * t_out[i])));
  }
  // Hermite with second-order slopes: error ~ h^3 |x'''| / 24-ish; h = 0.026, |x'''| = w^3.
  EXPECT_LT(worst, 2e-5);
}

TEST(ResampleCubic, NaNOutsideTheSpanAndValuesAtItsEnds) {
  const std::vector<double> t{1.0, 2.0, 3.0, 4.0};
  const std::vector<double> x{1.0, 4.0, 9.0, 16.0};
  const auto y = ResampleCubic(t, x, std::vector<double>{0.999, 1.0, 4.0, 4.001, NAN});
  ASSERT_TRUE(y);
  EXPECT_TRUE(std::isnan((*y)[0]));
  EXPECT_DOUBLE_EQ((*y)[1], 1.0);
  EXPECT_DOUBLE_EQ((*y)[2], 16.0);
  EXPECT_TRUE(std::isnan((*y)[3]));
  EXPECT_TRUE(std::isnan((*y)[4]));
}

TEST(ResampleCubic, GapsLongerThanMaxGapAreNaNAndDoNotBendTheNeighbours) {
  // Quadratic samples at 0..1 s and 3..4 s (a 2 s hole): inside the hole NaN; on each side the
  // one-sided slopes keep the quadratic exact.
  std::vector<double> t, x;
  for (int i = 0; i <= 10; ++i) t.push_back(0.1 * i);
  for (int i = 0; i <= 10; ++i) t.push_back(3.0 + 0.1 * i);
  for (double ti : t) x.push_back(Quadratic(ti));
  ResampleOptions options;
  options.max_gap_s = 0.5;
  const std::vector<double> t_out{0.05, 0.95, 1.0, 1.5, 2.99, 3.0, 3.05, 3.97};
  const auto y = ResampleCubic(t, x, t_out, options);
  ASSERT_TRUE(y);
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    const bool in_gap = t_out[i] > 1.0 && t_out[i] < 3.0;
    if (in_gap) {
      EXPECT_TRUE(std::isnan((*y)[i])) << t_out[i];
    } else {
      EXPECT_NEAR((*y)[i], Quadratic(t_out[i]), 1e-12) << t_out[i];
    }
  }
  // With the default max gap (1 s) the 2 s hole is a gap as well; with +inf it is bridged.
  options.max_gap_s = std::numeric_limits<double>::infinity();
  const auto bridged = ResampleCubic(t, x, t_out, options);
  ASSERT_TRUE(bridged);
  EXPECT_TRUE(std::isfinite((*bridged)[3]));
}

TEST(ResampleCubic, ANaNSampleOnlyBlanksTheTwoIntervalsNextToIt) {
  std::vector<double> t, x;
  for (int i = 0; i <= 20; ++i) {
    t.push_back(i);
    x.push_back(Quadratic(i));
  }
  x[10] = NAN;
  const std::vector<double> t_out{8.5, 9.5, 10.5, 11.5, 10.0};
  const auto y = ResampleCubic(t, x, t_out);
  ASSERT_TRUE(y);
  EXPECT_NEAR((*y)[0], Quadratic(8.5), 1e-12);
  EXPECT_TRUE(std::isnan((*y)[1]));
  EXPECT_TRUE(std::isnan((*y)[2]));
  EXPECT_NEAR((*y)[3], Quadratic(11.5), 1e-12);
  EXPECT_TRUE(std::isnan((*y)[4]));
}

TEST(ResampleCubic, UnsortedOutputTimesGiveTheSameValues) {
  const auto t = JitteredTimes(100);
  std::vector<double> x;
  for (double ti : t) x.push_back(std::cos(3.0 * ti));
  const std::vector<double> sorted{0.1, 0.5, 0.77, 1.2, 1.9};
  const std::vector<double> shuffled{1.2, 0.1, 1.9, 0.77, 0.5};
  const auto a = ResampleCubic(t, x, sorted);
  const auto b = ResampleCubic(t, x, shuffled);
  ASSERT_TRUE(a && b);
  EXPECT_DOUBLE_EQ((*a)[0], (*b)[1]);
  EXPECT_DOUBLE_EQ((*a)[1], (*b)[4]);
  EXPECT_DOUBLE_EQ((*a)[2], (*b)[3]);
  EXPECT_DOUBLE_EQ((*a)[3], (*b)[0]);
  EXPECT_DOUBLE_EQ((*a)[4], (*b)[2]);
}

TEST(ResampleCubic, NonIncreasingTimesAreAnErrorNamingTheIndex) {
  const std::vector<double> t{0.0, 0.1, 0.2, 0.2, 0.4};
  const std::vector<double> x(5, 1.0);
  const auto y = ResampleCubic(t, x, std::vector<double>{0.05});
  ASSERT_FALSE(y);
  EXPECT_EQ(y.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(y.error().message.find("t_in[3]"), std::string::npos) << y.error().message;
}

TEST(ResampleCubic, RejectsBadOptionsAndLengths) {
  const std::vector<double> t{0.0, 1.0}, x{0.0, 1.0, 2.0};
  EXPECT_FALSE(ResampleCubic(t, x, t));
  ResampleOptions options;
  options.max_gap_s = 0.0;
  EXPECT_FALSE(options.Validate());
  EXPECT_FALSE(ResampleCubic(t, std::vector<double>{0.0, 1.0}, t, options));
  EXPECT_FALSE(ResampleCubic(std::vector<double>{0.0}, std::vector<double>{1.0}, t));
}

TEST(ResampleCubicAngle, YawThrough360TakesTheShortWay) {
  // Yaw turning right at 2 deg/s through north: 350 ... 358, 0, 2, ... 10 (wrapped as logged).
  std::vector<double> t, yaw;
  for (int i = 0; i <= 10; ++i) {
    t.push_back(i);
    yaw.push_back(std::fmod(350.0 + 2.0 * i, 360.0));
  }
  std::vector<double> t_out;
  for (double s = 0.0; s <= 10.0; s += 0.25) t_out.push_back(s);
  ResampleOptions options;
  options.angle_range = AngleRange::kZeroTo360;
  const auto y = ResampleCubicAngleDeg(t, yaw, t_out, options);
  ASSERT_TRUE(y);
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    const double expected = std::fmod(350.0 + 2.0 * t_out[i], 360.0);  // linear: exact
    EXPECT_NEAR((*y)[i], expected, 1e-9) << t_out[i];
    EXPECT_GE((*y)[i], 0.0);
    EXPECT_LT((*y)[i], 360.0);
  }
  options.angle_range = AngleRange::kSigned180;
  const auto s = ResampleCubicAngleDeg(t, yaw, std::vector<double>{5.5}, options);
  ASSERT_TRUE(s);
  EXPECT_NEAR((*s)[0], 1.0, 1e-9);  // 359 -> 1 passes through 0, not 180
}

TEST(ResampleCubicAngle, WrapAndUnwrapHelpers) {
  EXPECT_DOUBLE_EQ(WrapDegrees(370.0, AngleRange::kZeroTo360), 10.0);
  EXPECT_DOUBLE_EQ(WrapDegrees(-10.0, AngleRange::kZeroTo360), 350.0);
  EXPECT_DOUBLE_EQ(WrapDegrees(180.0, AngleRange::kSigned180), -180.0);
  EXPECT_DOUBLE_EQ(WrapDegrees(-540.0, AngleRange::kSigned180), -180.0);
  EXPECT_DOUBLE_EQ(WrapDegrees(190.0, AngleRange::kSigned180), -170.0);
  std::vector<double> a{170.0, -170.0, NAN, 175.0, -179.0};
  UnwrapDegrees(a);
  EXPECT_DOUBLE_EQ(a[0], 170.0);
  EXPECT_DOUBLE_EQ(a[1], 190.0);
  EXPECT_TRUE(std::isnan(a[2]));
  EXPECT_DOUBLE_EQ(a[3], 175.0);  // -170 -> 175 is -15 the short way: 190 - 15
  EXPECT_DOUBLE_EQ(a[4], 181.0);
}

}  // namespace
}  // namespace probecal::signal
