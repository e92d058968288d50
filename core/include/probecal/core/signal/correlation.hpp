// The integral time scale of a series: its autocorrelation summed (trapezoid) from lag 0 to its
// first zero crossing. Used for a boundary-layer level's integral length scale (paper 001) and
// for the effective number of independent samples behind a mean (the bias correction's noise
// weights). Samples where the series is NaN are left out of every lag's pairs.
#pragma once

#include <cstddef>
#include <span>

namespace probecal::signal {

struct IntegralTimeOptions {
  std::size_t lag_step = 1;  // samples between the lags summed (the sum is scaled by it)
  std::size_t max_lag = 0;   // the last lag considered (0: none); never past half the record
  bool remove_mean = true;   // false: x is already a fluctuation about its mean
};

// Seconds; NaN with fewer than 16 valid samples, a non-positive rate or no variance.
double IntegralTimeScale(std::span<const double> x, double rate_hz,
                         const IntegralTimeOptions& options = {});

}  // namespace probecal::signal
