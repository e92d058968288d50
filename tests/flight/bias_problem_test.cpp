// BiasProblem: its fast wind agrees with ComputeFlightWind (the reference, which re-interpolates
// the pressures) for a non-trivial bias, and its derivatives match finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "bias_test_flight.hpp"
#include "probecal/core/bias/bias_problem.hpp"
#include "probecal/core/bias/objectives.hpp"

namespace probecal::bias {
namespace {

const bias_test::BiasedFlight& Flight() {
  static const bias_test::BiasedFlight f = [] {
    auto o = bias_test::LaminarOrbit(120.0, 11);
    o.trajectory.airspeed_changes = {{40.0, 20.0}, {80.0, 17.0}};
    return bias_test::SimulateAligned(o, "problem");
  }();
  return f;
}

TEST(BiasProblem, AgreesWithTheReferenceWindComputation) {
  const auto& f = Flight();
  ASSERT_TRUE(f.ok);
  const std::size_t n = f.aligned.size();
  auto p = BiasProblem::Build(f.config, f.aligned, f.calibration, n / 4, 3 * n / 4, 5.0);
  ASSERT_TRUE(p) << p.error().ToString();
  const BiasParameters b{1.5, -0.7, 2.2, 1.05, 0.137};
  SegmentWind w;
  ASSERT_TRUE(p->Evaluate(b, w));
  auto ref = flight::ComputeFlightWind(f.config, f.aligned, f.calibration, b);
  ASSERT_TRUE(ref) << ref.error().ToString();
  double se = 0.0;
  std::size_t count = 0;
  for (std::size_t j = 0; j < p->size(); ++j) {
    const std::size_t i = p->begin() + j;
    const double d[3] = {w.east[j] - ref->wind.eastward[i], w.north[j] - ref->wind.northward[i],
                         w.up[j] - ref->wind.upward[i]};
    if (!std::isfinite(d[0] + d[1] + d[2])) continue;
    se += d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    ++count;
  }
  ASSERT_GT(count, p->size() * 9 / 10);
  // The problem smooths the probe's noise near Nyquist (bias_problem.cpp): the difference is
  // that noise, about 0.02 m/s here, not a bias.
  EXPECT_LT(std::sqrt(se / static_cast<double>(count)), 0.03);  // m/s
}

TEST(BiasProblem, DerivativesMatchFiniteDifferences) {
  const auto& f = Flight();
  ASSERT_TRUE(f.ok);
  const std::size_t n = f.aligned.size();
  auto p = BiasProblem::Build(f.config, f.aligned, f.calibration, n / 3, n / 3 + 2000, 1.0);
  ASSERT_TRUE(p);
  // dt between samples: at a knot the cubic is only C1 and a central difference of noisy data
  // straddles the jump of its second derivative.
  const std::array<double, kParameters> x = {-3.0, 0.5, 1.0, 1.07, -0.2013};
  SegmentWind w, plus, minus;
  ASSERT_TRUE(p->Evaluate(FromArray(x), w, true));
  const double h[kParameters] = {1e-4, 1e-4, 1e-4, 1e-6, 1e-5};
  for (int k = 0; k < kParameters; ++k) {
    auto a = x, b = x;
    a[static_cast<std::size_t>(k)] += h[k];
    b[static_cast<std::size_t>(k)] -= h[k];
    ASSERT_TRUE(p->Evaluate(FromArray(a), plus));
    ASSERT_TRUE(p->Evaluate(FromArray(b), minus));
    double worst = 0.0, scale = 0.0;
    for (std::size_t j = 0; j < w.size(); j += 7) {
      const double fd[3] = {(plus.east[j] - minus.east[j]) / (2 * h[k]),
                            (plus.north[j] - minus.north[j]) / (2 * h[k]),
                            (plus.up[j] - minus.up[j]) / (2 * h[k])};
      const double an[3] = {w.d_east[k][j], w.d_north[k][j], w.d_up[k][j]};
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(fd[c])) continue;
        worst = std::max(worst, std::abs(fd[c] - an[c]));
        scale = std::max(scale, std::abs(an[c]));
      }
    }
    EXPECT_LT(worst, 1e-4 * std::max(1.0, scale)) << "parameter " << k;
  }
}

TEST(BiasProblem, ASegmentTooCloseToTheEdgesIsShrunkWithANote) {
  const auto& f = Flight();
  ASSERT_TRUE(f.ok);
  auto p = BiasProblem::Build(f.config, f.aligned, f.calibration, 0, f.aligned.size(), 5.0);
  ASSERT_TRUE(p);
  EXPECT_GT(p->begin(), 1000u);
  ASSERT_EQ(p->notes().size(), 1u);
  auto none = BiasProblem::Build(f.config, f.aligned, f.calibration, 0, 500, 5.0);
  EXPECT_FALSE(none);
}

TEST(BiasObjectives, HighPassRemovesSlowSignalsAndKeepsFastOnes) {
  std::vector<double> x(4000), out;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / 200.0;
    x[i] = 3.0 * std::sin(2 * M_PI * 0.04 * t) + 0.5 * std::sin(2 * M_PI * 5.0 * t);
  }
  const std::size_t win = HighPassWindow(200.0, 1.0);
  HighPass(x, win, out);
  double slow = 0.0, fast = 0.0;
  for (std::size_t i = 500; i < 3500; ++i) {
    const double t = static_cast<double>(i) / 200.0;
    const double f = 0.5 * std::sin(2 * M_PI * 5.0 * t);
    fast += f * out[i];
    slow += (out[i] - f) * (out[i] - f);
  }
  EXPECT_LT(std::sqrt(slow / 3000.0), 0.08);  // the 25 s orbit signal is gone
  EXPECT_GT(fast / 3000.0, 0.8 * 0.125);      // the 5 Hz motion stays (power 0.125)
}

}  // namespace
}  // namespace probecal::bias

namespace probecal::bias {
namespace {

// Issue 24: the standard error of a conditioned difference (Eq. 14) is that of the difference,
// not of the two sides' means added as if independent: air slower than an orbit (here the levels
// of a stepped flight and a slow common eddy) moves both sides together and cancels. Over 60
// seeds the reported error follows the scatter of the difference itself, conservative by up to
// ~2.2 here (an eddy of about a half orbit makes adjacent batches' differences correlate
// negatively, which disjoint batches of two orbits do not see).
TEST(ConditionedDifference, StandardErrorIsTheDifferencesNotTheSides) {
  constexpr std::size_t kHalfOrbit = 280, kN = 64 * kHalfOrbit;  // 896 s at 20 Hz, 28 s orbits
  std::vector<double> differences, errors;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    Conditioning c;
    c.side.resize(kN);
    std::vector<double> x(kN), flat(kN);  // flat: the same air without the levels
    double eddy = 0.0;
    const double keep = std::exp(-1.0 / (20.0 * 20.0));  // 20 s correlation
    double sum[2] = {0, 0}, count[2] = {0, 0};
    for (std::size_t i = 0; i < kN; ++i) {
      c.side[i] = static_cast<std::uint8_t>((i / kHalfOrbit) % 2);
      eddy = keep * eddy + std::sqrt(1.0 - keep * keep) * 0.5 * gauss(rng);
      // Levels changing between orbits (else their step shows in the sides' sampling).
      const double level = i < 22 * kHalfOrbit ? 0.0 : (i < 44 * kHalfOrbit ? 1.0 : -0.5);
      flat[i] = eddy + 0.3 * gauss(rng) + (c.side[i] == 1 ? 0.2 : 0.0);
      x[i] = level + flat[i];
      sum[c.side[i]] += x[i];
      count[c.side[i]] += 1.0;
    }
    differences.push_back(sum[1] / count[1] - sum[0] / count[0]);
    errors.push_back(ConditionedDifferenceStandardError(x, c, 400));
    ASSERT_TRUE(std::isfinite(errors.back()));
    // The levels, the same for both sides, leave the error as it is.
    EXPECT_NEAR(errors.back(), ConditionedDifferenceStandardError(flat, c, 400),
                0.05 * errors.back());
  }
  double mean = 0.0, ss = 0.0, reported = 0.0;
  for (double d : differences) mean += d / 60.0;
  for (double d : differences) ss += (d - mean) * (d - mean);
  for (double e : errors) reported += e / 60.0;
  const double scatter = std::sqrt(ss / 59.0);
  EXPECT_NEAR(mean, 0.2, 3.0 * scatter / std::sqrt(60.0));
  EXPECT_GT(reported, 0.7 * scatter) << "scatter " << scatter;
  EXPECT_LT(reported, 2.5 * scatter) << "scatter " << scatter;
  // A batch shorter than two orbits holds one side: the batches grow to two cycles.
  Conditioning one_side;
  one_side.side.assign(kN, 1);
  EXPECT_TRUE(
      std::isnan(ConditionedDifferenceStandardError(std::vector<double>(kN, 1.0), one_side, 400)));
}

}  // namespace
}  // namespace probecal::bias
