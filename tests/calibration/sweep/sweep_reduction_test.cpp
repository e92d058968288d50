// Reduction of point samples (issue #4): effective sample size under autocorrelation, the
// standard error it gives against the true scatter of means, outlier rejection, zero correction
// and the tunnel state.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "probecal/calibration/sweep_reduction.hpp"

namespace probecal::calibration {
namespace {

std::vector<double> Ar1(double phi, std::size_t n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double v = g(rng) / std::sqrt(1.0 - phi * phi);
  for (auto& xi : x) {
    v = phi * v + g(rng);
    xi = v;
  }
  return x;
}

TEST(SweepReduction, EffectiveSampleSizeOfWhiteAndCorrelatedNoise) {
  std::mt19937_64 rng(7);
  const auto white = Ar1(0.0, 4000, rng);
  EXPECT_NEAR(EffectiveSampleSize(white) / 4000.0, 1.0, 0.15);
  const auto red = Ar1(0.9, 20000, rng);
  const double expected = 20000.0 * (1.0 - 0.9) / (1.0 + 0.9);
  EXPECT_NEAR(EffectiveSampleSize(red) / expected, 1.0, 0.25);
}

// The standard error from the effective sample size matches the scatter of the means of many
// independent records, where the naive std/sqrt(n) is 4x too small.
TEST(SweepReduction, StandardErrorCoversCorrelatedSamples) {
  std::mt19937_64 rng(11);
  std::vector<double> means;
  double sem_sum = 0.0, naive_sum = 0.0;
  for (int r = 0; r < 300; ++r) {
    const auto x = Ar1(0.9, 500, rng);
    const ChannelStatistics s = SeriesStatistics(x, 1e9);
    means.push_back(s.mean);
    sem_sum += s.sem;
    naive_sum += s.std / std::sqrt(500.0);
  }
  double m = 0.0, v = 0.0;
  for (double x : means) m += x;
  m /= means.size();
  for (double x : means) v += (x - m) * (x - m);
  const double scatter = std::sqrt(v / (means.size() - 1));
  EXPECT_NEAR(sem_sum / 300.0 / scatter, 1.0, 0.2);
  EXPECT_LT(naive_sum / 300.0 / scatter, 0.4);
}

TEST(SweepReduction, MadRejectsSpikesOnly) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(100.0, 1.0);
  std::vector<double> x(1000);
  for (auto& v : x) v = g(rng);
  const ChannelStatistics clean = SeriesStatistics(x, 5.0);
  EXPECT_EQ(clean.rejected, 0);
  x[10] = 500.0;
  x[500] = -300.0;
  const ChannelStatistics spiky = SeriesStatistics(x, 5.0);
  EXPECT_EQ(spiky.rejected, 2);
  EXPECT_EQ(spiky.n, 998);
  EXPECT_NEAR(spiky.mean, 100.0, 0.1);
  EXPECT_TRUE(std::isnan(SeriesStatistics({}, 5.0).mean));
}

TEST(SweepReduction, ZeroCorrectionAndTunnelState) {
  traverse::RigSamples zero_samples, s;
  for (int i = 0; i < 100; ++i) {
    for (int h = 0; h < 5; ++h) {
      zero_samples.hole_pa[h].push_back(1.0 + h);
      s.hole_pa[h].push_back(1.0 + h + (h == 0 ? 600.0 : -100.0));
    }
    zero_samples.dynamic_pa.push_back(0.5);
    s.dynamic_pa.push_back(600.5);
    zero_samples.frame_index.push_back(i);
    s.frame_index.push_back(1000 + i);
  }
  const ZeroReading z = ZeroFromSamples(zero_samples, 100.0, ZeroReading::When::kBefore, 5.0);
  EXPECT_DOUBLE_EQ(z.offsets[2].mean, 3.0);
  const RawSamples raw = SeriesByRole(s, 100.0, &z);
  EXPECT_EQ(raw.first_frame, 1000U);
  EXPECT_EQ(raw.frames(), 100U);
  SweepPoint p;
  traverse::AmbientSection air;  // 101325 Pa, 293.15 K, 40 %
  ReductionOptions o;
  o.probe_diameter_m = 0.003;
  ReduceInto(raw, air, o, p);
  EXPECT_DOUBLE_EQ(p.channels[0].mean, 600.0);
  EXPECT_DOUBLE_EQ(p.channels[4].mean, -100.0);
  EXPECT_DOUBLE_EQ(p.tunnel.dynamic_pa, 600.0);
  EXPECT_NEAR(p.tunnel.density_kg_m3, 1.2, 0.01);
  EXPECT_NEAR(p.tunnel.speed_m_s, std::sqrt(2.0 * 600.0 / p.tunnel.density_kg_m3), 0.05);
  EXPECT_NEAR(p.tunnel.mach, 0.092, 0.002);
  EXPECT_NEAR(p.tunnel.reynolds, 1.2 * 31.6 * 0.003 / 1.81e-5, 200.0);
  const CoefficientErrors e = CoefficientStandardErrors(raw, o);
  EXPECT_DOUBLE_EQ(e.cp_yaw, 0.0);  // right == left, down == up
  EXPECT_DOUBLE_EQ(e.cp_pitch, 0.0);
}

}  // namespace
}  // namespace probecal::calibration
