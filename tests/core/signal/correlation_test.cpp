// IntegralTimeScale: an AR(1) series has the integral time (1 + phi) / (2 (1 - phi)) samples (the
// trapezoid from lag 0), with and without gaps, with a coarser lag step, and refuses what has none.
#include "probecal/core/signal/correlation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace probecal::signal {
namespace {

std::vector<double> Ar1(double phi, std::size_t n, unsigned seed, double mean = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double y = 0.0;
  for (double& v : x) v = mean + (y = phi * y + g(rng));
  return x;
}

TEST(IntegralTimeScale, Ar1SeriesOverSeeds) {
  const double phi = 0.9, rate = 10.0;
  const double expected = (1.0 + phi) / (2.0 * (1.0 - phi)) / rate;  // 0.95 s
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const std::vector<double> x = Ar1(phi, 200000, seed, 3.0);
    const double t = IntegralTimeScale(x, rate);
    EXPECT_NEAR(t, expected, 0.1 * expected) << "seed " << seed;
    // A coarser lag step sums the same curve in fewer points.
    IntegralTimeOptions o;
    o.lag_step = 2;
    EXPECT_NEAR(IntegralTimeScale(x, rate, o), expected, 0.15 * expected) << "seed " << seed;
  }
}

TEST(IntegralTimeScale, GapsAreLeftOutOfThePairs) {
  const double phi = 0.8, rate = 1.0;
  std::vector<double> x = Ar1(phi, 100000, 7);
  const double whole = IntegralTimeScale(x, rate);
  for (std::size_t i = 0; i < x.size(); i += 97) x[i] = std::nan("");
  EXPECT_NEAR(IntegralTimeScale(x, rate), whole, 0.05 * whole);
}

TEST(IntegralTimeScale, MaxLagAndMeanOption) {
  const std::vector<double> x = Ar1(0.95, 50000, 3);
  IntegralTimeOptions o;
  o.max_lag = 1;  // only rho(0): half a sample
  EXPECT_DOUBLE_EQ(IntegralTimeScale(x, 2.0, o), 0.25);
  // An offset series read as a fluctuation correlates at every lag up to half the record.
  std::vector<double> offset = x;
  for (double& v : offset) v += 100.0;
  IntegralTimeOptions raw;
  raw.remove_mean = false;
  EXPECT_GT(IntegralTimeScale(offset, 1.0, raw), 0.4 * static_cast<double>(x.size()) / 2.0);
  EXPECT_NEAR(IntegralTimeScale(offset, 1.0), IntegralTimeScale(x, 1.0), 1e-6);
}

TEST(IntegralTimeScale, NothingToMeasureIsNaN) {
  EXPECT_TRUE(std::isnan(IntegralTimeScale(std::vector<double>(100, 2.0), 1.0)));  // no variance
  EXPECT_TRUE(std::isnan(IntegralTimeScale(std::vector<double>(10, 1.0), 1.0)));   // too short
  EXPECT_TRUE(std::isnan(IntegralTimeScale(Ar1(0.5, 1000, 1), 0.0)));              // no rate
  std::vector<double> gaps(1000, std::nan(""));
  EXPECT_TRUE(std::isnan(IntegralTimeScale(gaps, 1.0)));
}

}  // namespace
}  // namespace probecal::signal
