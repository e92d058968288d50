// Lag estimation: sub-sample delays of band-limited noise, the sign convention, an orbit's
// periodic signal refused as ambiguous and resolved by a non-repeating climb, noise, NaN gaps,
// pre-filters and the refusals.
#include "probecal/core/signal/lag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "test_signals.hpp"

namespace probecal::signal {
namespace {

using testing::SpectralNoise;
using testing::WhiteNoise;

constexpr double kDt = 0.005;      // 200 Hz
constexpr std::size_t kN = 24000;  // 2 min

// Band-limited (0.2-20 Hz at 200 Hz: up to a fifth of the rate) noise, delayed by `delay_s`.
std::vector<double> Band(double delay_s, unsigned seed = 7) {
  return SpectralNoise(
      kN, 1.0 / kDt, [](double f) { return f >= 0.2 && f <= 20.0 ? 1.0 : 0.0; }, seed, delay_s);
}

TEST(EstimateLag, RecoversSubSampleDelaysWithinOnePercentOfASample) {
  const auto reference = Band(0.0);
  for (double delay_samples : {0.0, 0.3, 0.5, 2.75, -7.25, 41.6, -150.1}) {
    const auto signal = Band(delay_samples * kDt);
    LagOptions options;
    options.max_lag_s = 1.0;
    const auto e = EstimateLag(reference, signal, kDt, options);
    ASSERT_TRUE(e) << e.error().message;
    // Required: 1 % of a sample; the exact fractional-lag evaluation gives ~1e-4.
    EXPECT_NEAR(e->lag_s / kDt, delay_samples, 0.002) << delay_samples;
    EXPECT_GT(e->peak_correlation, 0.999);
    EXPECT_LT(e->second_peak_correlation, 0.2);
  }
}

TEST(EstimateLag, SignalLateIsAPositiveLag) {
  // signal(t) = reference(t - 0.5 s): the signal sees every feature half a second later.
  std::vector<double> reference(4000, 0.0), signal(4000, 0.0);
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double t = static_cast<double>(i) * kDt;
    reference[i] = std::exp(-std::pow((t - 5.0) / 0.2, 2));
    signal[i] = std::exp(-std::pow((t - 5.5) / 0.2, 2));
  }
  const auto e = EstimateLag(reference, signal, kDt);
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_NEAR(e->lag_s, 0.5, 1e-4);
}

// Airspeed on a circular orbit in a steady wind: a sinusoid of one lap period (25 s).
std::vector<double> Orbit(double delay_s, double climb_amplitude) {
  std::vector<double> x(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = static_cast<double>(i) * kDt - delay_s;
    x[i] = 18.0 + 3.0 * std::sin(2.0 * std::numbers::pi * t / 25.0);
    // A non-repeating event: a climb at t = 60 s slows the aircraft for ~4 s.
    x[i] -= climb_amplitude * std::exp(-std::pow((t - 60.0) / 2.0, 2));
  }
  return x;
}

TEST(EstimateLag, PeriodicOrbitSignalIsRefusedAsAmbiguous) {
  LagOptions options;
  options.max_lag_s = 30.0;  // more than one lap
  const auto e = EstimateLag(Orbit(0.0, 0.0), Orbit(1.3, 0.0), kDt, options);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ErrorCode::kNumerical);
  EXPECT_NE(e.error().message.find("ambiguous"), std::string::npos) << e.error().message;
  // Both laps correlate alike (~1): the message gives both numbers and lags.
  EXPECT_NE(e.error().message.find("second peak "), std::string::npos) << e.error().message;
  EXPECT_NE(e.error().message.find(" against the peak "), std::string::npos);
  EXPECT_NE(e.error().message.find("max_ambiguity 0.9"), std::string::npos);
}

TEST(EstimateLag, ANonRepeatingClimbResolvesTheOrbit) {
  LagOptions options;
  options.max_lag_s = 30.0;
  options.pre_filter = LagPreFilter::kBandPass;  // remove the lap-scale swing, keep the event
  options.band_low_hz = 0.1;
  options.band_high_hz = 5.0;
  const auto e = EstimateLag(Orbit(0.0, 4.0), Orbit(1.3, 4.0), kDt, options);
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_NEAR(e->lag_s, 1.3, 0.01 * kDt);
  EXPECT_LT(e->second_peak_correlation, 0.9 * e->peak_correlation);
  EXPECT_NEAR(std::abs(e->second_peak_lag_s - 1.3), 25.0, 0.5);  // one lap away
  // Without the pre-filter the lap's swing (variance 4.5 m^2/s^2 against the event's 0.33)
  // still makes the next lap look alike: refused, not guessed.
  options.pre_filter = LagPreFilter::kNone;
  const auto plain = EstimateLag(Orbit(0.0, 4.0), Orbit(1.3, 4.0), kDt, options);
  ASSERT_FALSE(plain);
  EXPECT_NE(plain.error().message.find("ambiguous"), std::string::npos);
}

TEST(EstimateLag, RobustToNoiseAndRefusesWhenNoiseWins) {
  const auto reference = Band(0.0);
  auto signal = Band(3.4 * kDt);
  const auto noise = WhiteNoise(kN, 1.0, 99);  // as strong as the signal (SNR 0 dB)
  for (std::size_t i = 0; i < kN; ++i) signal[i] += noise[i];
  const auto e = EstimateLag(reference, signal, kDt, LagOptions{});
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_NEAR(e->lag_s / kDt, 3.4, 0.05);
  EXPECT_NEAR(e->peak_correlation, 1.0 / std::sqrt(2.0), 0.03);

  for (std::size_t i = 0; i < kN; ++i) signal[i] += 2.0 * noise[i];  // SNR -10 dB
  const auto weak = EstimateLag(reference, signal, kDt, LagOptions{});
  ASSERT_FALSE(weak);
  EXPECT_EQ(weak.error().code, ErrorCode::kNumerical);
  EXPECT_NE(weak.error().message.find("below min_correlation 0.5"), std::string::npos)
      << weak.error().message;
  EXPECT_NE(weak.error().message.find("peak correlation 0.3"), std::string::npos)
      << weak.error().message;
}

TEST(EstimateLag, NaNSamplesAreExcludedByTheMask) {
  const auto reference0 = Band(0.0);
  const auto signal0 = Band(12.3 * kDt);
  auto reference = reference0, signal = signal0;
  for (std::size_t i = 3000; i < 3400; ++i) reference[i] = NAN;  // 2 s dropout
  for (std::size_t i = 9000; i < 9100; ++i) signal[i] = NAN;
  signal[15000] = NAN;
  const auto e = EstimateLag(reference, signal, kDt);
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_NEAR(e->lag_s / kDt, 12.3, 0.01);
  // Valid pairs at the integer peak lag k = 12: (reference[i], signal[i + 12]).
  std::size_t pairs = 0;
  for (std::size_t i = 0; i + 12 < kN; ++i) {
    pairs += std::isfinite(reference[i]) && std::isfinite(signal[i + 12]) ? 1 : 0;
  }
  EXPECT_EQ(e->samples_used, pairs);
  // Without NaN: every pair of the overlap.
  const auto full = EstimateLag(reference0, signal0, kDt);
  ASSERT_TRUE(full);
  EXPECT_EQ(full->samples_used, kN - 12);
  EXPECT_NEAR(full->lag_s, e->lag_s, 0.01 * kDt);
}

TEST(EstimateLag, FirstDifferenceRemovesADriftOnOneSide) {
  const auto reference = Band(0.0);
  auto signal = Band(-5.6 * kDt);
  for (std::size_t i = 0; i < kN; ++i) signal[i] += 0.05 * static_cast<double>(i);  // drift
  const auto plain = EstimateLag(reference, signal, kDt);
  ASSERT_FALSE(plain);  // the drift swamps the correlation
  LagOptions options;
  options.pre_filter = LagPreFilter::kFirstDifference;
  const auto e = EstimateLag(reference, signal, kDt, options);
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_NEAR(e->lag_s / kDt, -5.6, 0.02);
}

TEST(EstimateLag, PeakOnTheMaxLagBoundIsRefused) {
  // Slow (0.05-0.3 Hz) noise 1.2 s late: the correlation still rises at the 1 s bound.
  const auto slow = [](double f) { return f >= 0.05 && f <= 0.3 ? 1.0 : 0.0; };
  const auto reference = SpectralNoise(kN, 1.0 / kDt, slow, 3, 0.0);
  const auto signal = SpectralNoise(kN, 1.0 / kDt, slow, 3, 1.2);
  LagOptions options;
  options.max_lag_s = 1.0;
  const auto e = EstimateLag(reference, signal, kDt, options);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ErrorCode::kNumerical);
  EXPECT_NE(e.error().message.find("edge of the searched lags"), std::string::npos)
      << e.error().message;
  options.max_lag_s = 3.0;
  const auto wide = EstimateLag(reference, signal, kDt, options);
  ASSERT_TRUE(wide) << wide.error().message;
  EXPECT_NEAR(wide->lag_s, 1.2, 0.01 * kDt);
}

TEST(EstimateLag, RejectsBadArguments) {
  const auto x = Band(0.0);
  EXPECT_FALSE(EstimateLag(x, x, 0.0));
  EXPECT_FALSE(EstimateLag(std::vector<double>(4, 1.0), x, kDt));
  LagOptions options;
  options.max_ambiguity = 1.5;
  EXPECT_FALSE(EstimateLag(x, x, kDt, options));
  options = {};
  options.band_low_hz = 5.0;
  options.band_high_hz = 1.0;
  EXPECT_FALSE(options.Validate());
  const std::vector<double> constant(1000, 3.0);
  EXPECT_FALSE(EstimateLag(constant, constant, kDt));
}

}  // namespace
}  // namespace probecal::signal
