// BiasProblem: its fast wind agrees with ComputeFlightWind (the reference, which re-interpolates
// the pressures) for a non-trivial bias, and its derivatives match finite differences.
#include <gtest/gtest.h>

#include <cmath>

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
