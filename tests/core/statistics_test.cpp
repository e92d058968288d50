#include "probecal/core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace probecal::stats {
namespace {

TEST(Percentile, TypeSevenHandValues) {
  const std::vector<double> v = {1.0, 2.0, 3.0, 4.0};
  // position p * (n - 1): 0.95 * 3 = 2.85 -> 3 + 0.85 * (4 - 3).
  EXPECT_NEAR(Percentile(v, 0.95), 3.85, 1e-12);
  EXPECT_NEAR(Percentile(v, 0.25), 1.75, 1e-12);
  EXPECT_NEAR(Percentile(v, 0.5), 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 4.0);
  // numpy.percentile([10, 20, 30, 40, 50], 90) == 46.
  EXPECT_NEAR(Percentile(std::vector<double>{50, 10, 40, 30, 20}, 0.9), 46.0, 1e-12);
  const std::vector<double> shuffled = {4.0, 1.0, 3.0, 2.0};
  EXPECT_NEAR(Percentile(shuffled, 0.95), 3.85, 1e-12);
  EXPECT_NEAR(Percentile(shuffled, 0.1), 1.3, 1e-12);
}

TEST(Percentile, EdgeCases) {
  EXPECT_TRUE(std::isnan(Percentile(std::vector<double>{}, 0.5)));
  EXPECT_DOUBLE_EQ(Percentile(std::vector<double>{7.0}, 0.95), 7.0);
  // p outside [0, 1] is clamped.
  const std::vector<double> v = {1.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(Percentile(v, -0.5), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 1.5), 3.0);
}

TEST(Statistics, MedianAndRootMeanSquare) {
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{-5.0}), -5.0);
  EXPECT_TRUE(std::isnan(Median(std::vector<double>{})));
  EXPECT_DOUBLE_EQ(RootMeanSquare(std::vector<double>{3.0, 4.0}), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(RootMeanSquare(std::vector<double>{-2.0, 2.0, -2.0}), 2.0);
  EXPECT_DOUBLE_EQ(RootMeanSquare(std::vector<double>{0.0}), 0.0);
  EXPECT_TRUE(std::isnan(RootMeanSquare(std::vector<double>{})));
}

}  // namespace
}  // namespace probecal::stats
