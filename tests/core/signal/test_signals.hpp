// Synthetic signals for the signal tests: noise with a prescribed spectrum (synthesised in the
// frequency domain, so a fractional delay is exact), white noise and a least-squares amplitude.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace probecal::signal::testing {

// n samples at sample_rate_hz of a real Gaussian process whose amplitude spectrum is
// `amplitude(f)` (random phases; the same seed gives the same process). `delay_s` delays the
// process exactly (a phase ramp; circular over the n samples). Normalised to unit variance.
std::vector<double> SpectralNoise(std::size_t n, double sample_rate_hz,
                                  const std::function<double(double)>& amplitude, unsigned seed,
                                  double delay_s = 0.0);

std::vector<double> WhiteNoise(std::size_t n, double sigma, unsigned seed);

// Amplitude sqrt(a^2 + b^2) of the least-squares fit y ~ a sin(2 pi f t) + b cos(2 pi f t) + c.
double SineAmplitude(std::span<const double> t, std::span<const double> y, double f);

std::vector<double> Times(std::size_t n, double t0, double dt);

}  // namespace probecal::signal::testing
