// Welch spectra: a sine's peak frequency and power, the white-noise level 2 sigma^2 / fs,
// Parseval (integral = variance), a synthetic -5/3 slope, log binning, NaN segments, errors.
#include "probecal/core/signal/spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "test_signals.hpp"

namespace probecal::signal {
namespace {

using testing::SpectralNoise;
using testing::WhiteNoise;

double Variance(const std::vector<double>& x) {
  double mean = 0.0, ss = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (double v : x) ss += (v - mean) * (v - mean);
  return ss / static_cast<double>(x.size());
}

TEST(WelchPsd, SinePeakLocationAndPower) {
  const double fs = 200.0, f0 = 12.34, amplitude = 2.0;
  auto x = WhiteNoise(65536, 0.05, 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] += amplitude * std::sin(2.0 * std::numbers::pi * f0 * static_cast<double>(i) / fs);
  }
  const auto s = WelchPsd(x, fs);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_DOUBLE_EQ(s->resolution_hz, fs / 1024.0);
  EXPECT_EQ(s->segments, (65536 - 1024) / 512 + 1);  // 50 % overlap
  const auto peak = DominantFrequency(*s, 1.0, 90.0);
  ASSERT_TRUE(peak);
  EXPECT_NEAR(peak->frequency_hz, f0, 0.1 * s->resolution_hz);
  // The Hann main lobe holds the sine's power A^2 / 2 within +-3 bins.
  const auto power = BandPower(*s, f0 - 3 * s->resolution_hz, f0 + 3 * s->resolution_hz);
  ASSERT_TRUE(power);
  EXPECT_NEAR(*power, amplitude * amplitude / 2.0, 0.01 * amplitude * amplitude / 2.0);
}

TEST(WelchPsd, WhiteNoiseLevelAndParseval) {
  const double fs = 100.0, sigma = 1.5;
  const auto x = WhiteNoise(200000, sigma, 2);
  const auto s = WelchPsd(x, fs);
  ASSERT_TRUE(s);
  // One-sided white density 2 sigma^2 / fs, averaged over the bins away from DC.
  double mean = 0.0;
  std::size_t m = 0;
  for (std::size_t k = 5; k + 1 < s->size(); ++k, ++m) mean += s->density[k];
  mean /= static_cast<double>(m);
  EXPECT_NEAR(mean, 2.0 * sigma * sigma / fs, 0.01 * 2.0 * sigma * sigma / fs);
  const auto total = BandPower(*s, 0.0, fs / 2.0);
  ASSERT_TRUE(total);
  EXPECT_NEAR(*total, Variance(x), 0.01 * Variance(x));
}

TEST(WelchPsd, ParsevalOnAColouredSignal) {
  const double fs = 50.0;
  auto x = SpectralNoise(
      100000, fs, [](double f) { return f < 0.2 ? 0.0 : 1.0 / (1.0 + f); }, 5);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = 3.0 * x[i] + std::sin(0.7 * static_cast<double>(i));  // variance 9 + 0.5
  }
  WelchOptions options;
  options.segment_length = 2048;
  const auto s = WelchPsd(x, fs, options);
  ASSERT_TRUE(s);
  const auto total = BandPower(*s, 0.0, fs / 2.0);
  ASSERT_TRUE(total);
  // Nothing below 0.2 Hz (8 bins), so per-segment detrending removes next to nothing.
  EXPECT_NEAR(*total, Variance(x), 0.03 * Variance(x));
}

TEST(WelchPsd, FiveThirdsSlopeOfSyntheticTurbulence) {
  const double fs = 200.0;
  // Amplitude f^(-5/6) gives a power spectrum f^(-5/3) (from 0.1 Hz up).
  const auto x = SpectralNoise(
      1 << 18, fs, [](double f) { return f >= 0.1 ? std::pow(f, -5.0 / 6.0) : 0.0; }, 11);
  WelchOptions options;
  options.segment_length = 4096;
  const auto s = WelchPsd(x, fs, options);
  ASSERT_TRUE(s);
  const auto fit = FitSpectralSlope(*s, 1.0, 50.0);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_NEAR(fit->slope, -5.0 / 3.0, 0.03);
  EXPECT_GT(fit->r_squared, 0.99);
  const auto binned = LogBinSpectrum(*s, 10);
  ASSERT_TRUE(binned);
  const auto fit_binned = FitSpectralSlope(*binned, 1.0, 50.0);
  ASSERT_TRUE(fit_binned);
  EXPECT_NEAR(fit_binned->slope, -5.0 / 3.0, 0.03);
  EXPECT_EQ(fit_binned->points, 17U);  // bins 0.0 .. 1.6 of log10 f: [1, 50] Hz
}

TEST(LogBinSpectrum, AveragesEachLogBin) {
  Spectrum s;
  s.sample_rate_hz = 100.0;
  for (int k = 0; k <= 100; ++k) {
    s.frequency_hz.push_back(k * 0.5);
    s.density.push_back(k * 0.5);  // density = f
  }
  const auto b = LogBinSpectrum(s, 1);  // decades [0.1, 1), [1, 10), [10, 100)
  ASSERT_TRUE(b);
  ASSERT_EQ(b->size(), 3U);
  EXPECT_DOUBLE_EQ(b->density[0], 0.5);                  // only 0.5 Hz
  EXPECT_NEAR(b->density[1], (1.0 + 9.5) / 2.0, 1e-12);  // 1, 1.5, ..., 9.5: mean 5.25
  EXPECT_NEAR(b->frequency_hz[0], 0.5, 1e-12);
  EXPECT_FALSE(LogBinSpectrum(s, 0));
}

TEST(WelchPsd, SegmentsWithNaNAreSkipped) {
  auto x = WhiteNoise(1024 * 10, 1.0, 3);
  const auto full = WelchPsd(x, 10.0);
  ASSERT_TRUE(full);
  x[5000] = NAN;
  const auto s = WelchPsd(x, 10.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(full->segments - s->segments, 2U);  // sample 5000 lies in two overlapping segments
  for (double d : s->density) EXPECT_TRUE(std::isfinite(d));
}

TEST(WelchPsd, RejectsBadArguments) {
  const auto x = WhiteNoise(100, 1.0, 4);
  EXPECT_FALSE(WelchPsd(x, 10.0));  // shorter than one segment
  EXPECT_FALSE(WelchPsd(x, 0.0, WelchOptions{.segment_length = 64}));
  EXPECT_FALSE(WelchPsd(x, 10.0, WelchOptions{.segment_length = 4}));
  EXPECT_FALSE(WelchPsd(x, 10.0, WelchOptions{.segment_length = 64, .overlap_fraction = 0.99}));
  const std::vector<double> nan(256, NAN);
  EXPECT_FALSE(WelchPsd(nan, 10.0, WelchOptions{.segment_length = 64}));
  const auto s = WelchPsd(x, 10.0, WelchOptions{.segment_length = 64});
  ASSERT_TRUE(s);
  EXPECT_FALSE(DominantFrequency(*s, 20.0, 30.0));  // no bins there
  EXPECT_FALSE(FitSpectralSlope(*s, 1.0, 1.1));
}

}  // namespace
}  // namespace probecal::signal
