// Anti-aliased resampling of 1 kHz probe data to 200 Hz: the Kaiser design against the textbook
// formulas, stopband attenuation and passband flatness measured on tones, a 1 Hz sine, the
// zero-phase property on a step, gaps, NaN and errors.
#include "probecal/core/signal/decimation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "test_signals.hpp"

namespace probecal::signal {
namespace {

using testing::SineAmplitude;
using testing::Times;

constexpr double kDaqOffset = 0.37e-3;  // the DAQ clock is 0.37 ms off the output grid

std::vector<double> Tone(const std::vector<double>& t, double f, double amplitude = 1.0) {
  std::vector<double> x;
  for (double ti : t) x.push_back(amplitude * std::sin(2.0 * std::numbers::pi * f * ti + 0.3));
  return x;
}

TEST(KaiserLowPass, DefaultDesignMatchesTheKaiserFormulas) {
  const auto d = DesignKaiserLowPass(LowPassSpec{});
  ASSERT_TRUE(d) << d.error().message;
  // beta = 0.1102 (A - 8.7) = 5.65326 for A = 60 dB; order (A - 7.95) / (2.285 dw) with
  // dw = 2 pi 20 / 1000: 181.3 -> 182, 183 taps (lengthened only if the grid check fails).
  EXPECT_NEAR(d->beta, 5.65326, 1e-5);
  EXPECT_GE(d->taps.size(), 183U);
  EXPECT_LE(d->taps.size(), 191U);
  EXPECT_EQ(d->taps.size() % 2, 1U);
  EXPECT_EQ(d->group_delay_samples(), static_cast<int>(d->taps.size() / 2));
  double sum = 0.0;
  for (std::size_t i = 0; i < d->taps.size(); ++i) {
    EXPECT_DOUBLE_EQ(d->taps[i], d->taps[d->taps.size() - 1 - i]);
    sum += d->taps[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_DOUBLE_EQ(d->cutoff_hz, 90.0);
  EXPECT_GE(d->achieved_attenuation_db, 60.0);
  // Kaiser: passband ripple delta equals the stopband's (1e-3): 20 log10(1 + 1e-3) = 0.0087 dB.
  EXPECT_LT(d->passband_ripple_db, 0.0087 * 1.2);
  EXPECT_NEAR(FirAmplitude(d->taps, 90.0, 1000.0), 0.5, 0.01);  // -6 dB at the cutoff
}

TEST(KaiserLowPass, RejectsImpossibleSpecs) {
  LowPassSpec s;
  s.stopband_edge_hz = 600.0;  // beyond Nyquist
  EXPECT_FALSE(DesignKaiserLowPass(s));
  s = {};
  s.passband_edge_hz = 100.0;  // not below the stopband edge
  EXPECT_FALSE(DesignKaiserLowPass(s));
  s = {};
  s.attenuation_db = 120.0;
  s.passband_edge_hz = 99.9;
  s.max_taps = 1001;
  const auto d = DesignKaiserLowPass(s);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("max_taps"), std::string::npos);
}

class AntiAlias : public ::testing::Test {
 protected:
  // 20 s at 1 kHz on the DAQ clock; outputs at 200 Hz from 1 s to 19 s (away from the ends).
  std::vector<double> t_in = Times(20000, kDaqOffset, 1e-3);
  std::vector<double> t_out = Times(3600, 1.0, 5e-3);
};

TEST_F(AntiAlias, AttenuatesTonesAboveTheNewNyquistByTheDesign) {
  DecimationOptions options;
  options.input_rate_hz = 1000.0;
  for (double f : {100.0, 105.0, 130.0, 199.0, 250.0, 333.0, 480.0}) {
    FirDesign design;
    const auto y = AntiAliasResample(t_in, Tone(t_in, f), t_out, options, &design);
    ASSERT_TRUE(y) << y.error().message;
    double ss = 0.0;
    for (double v : *y) ss += v * v;
    const double rms = std::sqrt(ss / static_cast<double>(y->size()));
    const double attenuation_db = -20.0 * std::log10(rms / std::sqrt(0.5));
    EXPECT_GE(attenuation_db, 60.0) << f << " Hz";
    EXPECT_GE(attenuation_db, design.achieved_attenuation_db - 0.5) << f << " Hz";
  }
}

TEST_F(AntiAlias, PassbandIsFlat) {
  // Filter ripple (<= 0.0087 dB) plus the cubic interpolation's droop (-0.013 dB at 80 Hz,
  // 10 samples per cycle, halfway between samples).
  for (double f : {2.0, 10.0, 25.0, 50.0, 70.0, 80.0}) {
    const auto y = AntiAliasResample(t_in, Tone(t_in, f), t_out);
    ASSERT_TRUE(y);
    const double gain_db = 20.0 * std::log10(SineAmplitude(t_out, *y, f));
    EXPECT_LT(std::abs(gain_db), 0.025) << f << " Hz";
  }
}

TEST_F(AntiAlias, ReproducesAOneHertzSineToOnePartIn1e4) {
  const auto x = Tone(t_in, 1.0, 250.0);  // 250 Pa
  const auto y = AntiAliasResample(t_in, x, t_out);
  ASSERT_TRUE(y);
  double worst = 0.0;
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    const double expected = 250.0 * std::sin(2.0 * std::numbers::pi * t_out[i] + 0.3);
    worst = std::max(worst, std::abs((*y)[i] - expected));
  }
  EXPECT_LT(worst / 250.0, 1e-4);
}

TEST_F(AntiAlias, AStepKeepsItsHalfwayCrossingInPlace) {
  // Step from 0 to 100 between samples 9999 and 10000: halfway at their midpoint.
  std::vector<double> x(t_in.size(), 0.0);
  for (std::size_t i = 10000; i < x.size(); ++i) x[i] = 100.0;
  const double step_time = 0.5 * (t_in[9999] + t_in[10000]);
  std::vector<double> t_fine;  // 10 us steps around the step
  for (double s = step_time - 0.01; s < step_time + 0.01; s += 1e-5) t_fine.push_back(s);
  const auto y = AntiAliasResample(t_in, x, t_fine);
  ASSERT_TRUE(y);
  double crossing = NAN;
  for (std::size_t i = 1; i < y->size(); ++i) {
    if ((*y)[i - 1] < 50.0 && (*y)[i] >= 50.0) {
      const double u = (50.0 - (*y)[i - 1]) / ((*y)[i] - (*y)[i - 1]);
      crossing = t_fine[i - 1] + u * (t_fine[i] - t_fine[i - 1]);
    }
  }
  ASSERT_TRUE(std::isfinite(crossing));
  EXPECT_LT(std::abs(crossing - step_time), 1e-4);
  EXPECT_LT(std::abs(crossing - step_time), 1e-6);  // exactly symmetric: far better than 0.1 ms
  // And the plateaus are restored away from the step.
  const auto far =
      AntiAliasResample(t_in, x, std::vector<double>{step_time - 0.2, step_time + 0.2});
  ASSERT_TRUE(far);
  EXPECT_NEAR((*far)[0], 0.0, 1e-9);
  EXPECT_NEAR((*far)[1], 100.0, 1e-9);
}

TEST_F(AntiAlias, EndsAreExtendedByOddReflection) {
  // A ramp continues through the reflection: exact up to the ends of the input.
  std::vector<double> x;
  for (double ti : t_in) x.push_back(5.0 + 2.0 * ti);
  const std::vector<double> t_edges{t_in.front(), t_in.front() + 0.0025, t_in.back() - 0.0025,
                                    t_in.back()};
  const auto y = AntiAliasResample(t_in, x, t_edges);
  ASSERT_TRUE(y);
  for (std::size_t i = 0; i < t_edges.size(); ++i) {
    EXPECT_NEAR((*y)[i], 5.0 + 2.0 * t_edges[i], 1e-9);
  }
  const auto outside = AntiAliasResample(t_in, x, std::vector<double>{-0.1, 30.0});
  ASSERT_TRUE(outside);
  EXPECT_TRUE(std::isnan((*outside)[0]));
  EXPECT_TRUE(std::isnan((*outside)[1]));
}

TEST_F(AntiAlias, GapsAndNaNSamplesBlankOnlyTheirNeighbourhood) {
  // Drop 50 samples (a gap) around t = 5 s and put one NaN at t = 12 s.
  std::vector<double> t, x;
  for (std::size_t i = 0; i < t_in.size(); ++i) {
    if (i >= 5000 && i < 5050) continue;
    t.push_back(t_in[i]);
    x.push_back(i == 12000 ? NAN : 7.0);
  }
  DecimationOptions options;
  options.input_rate_hz = 1000.0;
  auto resampler = AntiAliasResampler::Create(options);
  ASSERT_TRUE(resampler);
  const double half = 1e-3 * resampler->design().group_delay_samples();
  std::vector<double> y(t_out.size());
  ASSERT_TRUE(resampler->Apply(t, x, t_out, y));
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    const double s = t_out[i];
    const bool in_gap = s > t_in[4999] && s < t_in[5050];
    const bool near_nan = std::abs(s - t_in[12000]) < half + 2.5e-3;
    if (in_gap) {
      EXPECT_TRUE(std::isnan(y[i])) << s;
    } else if (!near_nan) {
      EXPECT_NEAR(y[i], 7.0, 1e-9) << s;
    }
    if (std::abs(s - t_in[12000]) < half - 2.5e-3) {
      EXPECT_TRUE(std::isnan(y[i])) << s;
    }
  }
}

TEST_F(AntiAlias, OneResamplerServesSeveralChannels) {
  DecimationOptions options;
  options.input_rate_hz = 1000.0;
  auto resampler = AntiAliasResampler::Create(options);
  ASSERT_TRUE(resampler);
  const auto x = Tone(t_in, 13.0, 40.0);
  std::vector<double> a(t_out.size()), b(t_out.size());
  ASSERT_TRUE(resampler->Apply(t_in, x, t_out, a));
  ASSERT_TRUE(resampler->Apply(t_in, x, t_out, b));
  const auto c = AntiAliasResample(t_in, x, t_out);  // rate from the median interval
  ASSERT_TRUE(c);
  for (std::size_t i = 0; i < a.size(); i += 97) {
    EXPECT_EQ(a[i], b[i]);
    EXPECT_NEAR(a[i], (*c)[i], 1e-9);
  }
}

TEST_F(AntiAlias, ChannelsTogetherEqualChannelsOneByOne) {
  // Six channels on times with a gap and a run too short to filter, NaN in some channels only:
  // the work arrays shared by the channels must carry nothing from one to the next.
  std::vector<double> t;
  for (std::size_t i = 0; i < t_in.size(); ++i) {
    if ((i >= 5000 && i < 5050) || (i >= 5080 && i < 5100)) continue;  // 30-sample run between
    t.push_back(t_in[i]);
  }
  std::vector<std::vector<double>> x(6);
  for (std::size_t c = 0; c < x.size(); ++c) {
    x[c] = Tone(t, 3.0 + 7.0 * static_cast<double>(c), 10.0 + static_cast<double>(c));
    if (c % 2 == 0) x[c][2000 + 1000 * c] = NAN;
  }
  DecimationOptions options;
  options.input_rate_hz = 1000.0;
  auto resampler = AntiAliasResampler::Create(options);
  ASSERT_TRUE(resampler);
  std::vector<std::vector<double>> together(6, std::vector<double>(t_out.size()));
  std::vector<std::span<const double>> in(x.begin(), x.end());
  std::vector<std::span<double>> out(together.begin(), together.end());
  ASSERT_TRUE(resampler->ApplyChannels(t, in, t_out, out));
  for (std::size_t c = 0; c < x.size(); ++c) {
    std::vector<double> alone(t_out.size());
    ASSERT_TRUE(resampler->Apply(t, x[c], t_out, alone));
    std::size_t nan = 0;
    for (std::size_t i = 0; i < t_out.size(); ++i) {
      if (std::isnan(alone[i])) {
        ++nan;
        EXPECT_TRUE(std::isnan(together[c][i])) << c << " " << i;
      } else {
        EXPECT_EQ(together[c][i], alone[i]) << c << " " << i;
      }
    }
    EXPECT_GT(nan, c % 2 == 0 ? 30U : 10U) << c;  // the gap, the short run, the NaN
  }
  // Channels and outputs must pair up.
  out.pop_back();
  EXPECT_FALSE(resampler->ApplyChannels(t, in, t_out, out));
}

TEST_F(AntiAlias, ErrorsNameTheProblem) {
  auto t = t_in;
  t[300] = t[299];
  const auto x = Tone(t_in, 1.0);
  const auto y = AntiAliasResample(t, x, t_out);
  ASSERT_FALSE(y);
  EXPECT_NE(y.error().message.find("t_in[300]"), std::string::npos) << y.error().message;

  DecimationOptions options;
  options.input_rate_hz = 500.0;  // does not match the 1 kHz times
  const auto mismatch = AntiAliasResample(t_in, x, t_out, options);
  ASSERT_FALSE(mismatch);
  EXPECT_NE(mismatch.error().message.find("500"), std::string::npos);

  options = {};
  options.output_rate_hz = 4000.0;  // new Nyquist above the input's
  EXPECT_FALSE(AntiAliasResample(t_in, x, t_out, options));
  EXPECT_FALSE(AntiAliasResampler::Create(DecimationOptions{}));  // needs the input rate
}

}  // namespace
}  // namespace probecal::signal
