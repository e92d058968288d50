// Time lag between two streams by cross-correlation, as paper 001 section 2.5 aligns the INS and
// the probe DAQ to the autopilot (GPS velocity, airspeed). Both series are on one uniform grid
// (resample them first) and start at the same time.
//
// Convention: the signal is late by lag_s, signal(t) ~ reference(t - lag_s); shift the signal's
// time stamps by -lag_s to align it.
//
// At each lag k the Pearson correlation coefficient over the samples where both series are valid
// (NaN samples are excluded by a valid mask: six masked correlations, all by FFTW r2c/c2r on a
// zero-padded length; without NaN, one correlation and running sums). The peak is refined below
// one sample by a golden-section search of the coefficient at fractional lags, whose cross term
// is evaluated exactly from the kept cross spectrum (band-limited interpolation over the whole
// padded length; short kernels such as a parabola through three points, or even an 8-lobe
// Lanczos sinc, pull the estimate towards whole samples by about 1 % of a sample).
//
// The answer is refused, not guessed (ErrorCode::kNumerical, both numbers in the message), when
// the peak coefficient is below min_correlation, when the best local maximum outside the main
// lobe reaches max_ambiguity times the peak (a periodic orbit: one lap looks like the next), or
// when the peak sits on the max-lag bound.
#pragma once

#include <span>

#include "probecal/core/error.hpp"

namespace probecal::signal {

enum class LagPreFilter {
  kNone,
  kFirstDifference,  // x[i+1] - x[i]: removes trends, sharpens the peak
  kBandPass,         // minus a centred running mean over 1/band_low_hz, then a running mean over
                     // 1/band_high_hz (either stage off when its frequency is 0)
};

struct LagOptions {
  double max_lag_s = 10.0;
  double min_correlation = 0.5;
  double max_ambiguity = 0.9;
  LagPreFilter pre_filter = LagPreFilter::kNone;
  double band_low_hz = 0.0;
  double band_high_hz = 0.0;
  // Lags whose overlap has fewer valid pairs than this fraction of the shorter series are not
  // considered.
  double min_overlap_fraction = 0.5;

  [[nodiscard]] Status Validate() const;
};

struct LagEstimate {
  double lag_s = 0.0;  // signal(t) ~ reference(t - lag_s)
  double peak_correlation = 0.0;
  double second_peak_correlation = 0.0;  // NaN when there is no local maximum outside the lobe
  double second_peak_lag_s = 0.0;        // NaN likewise
  std::size_t samples_used = 0;          // valid pairs at the peak lag
};

Result<LagEstimate> EstimateLag(std::span<const double> reference, std::span<const double> signal,
                                double sample_interval_s, const LagOptions& options = {});

}  // namespace probecal::signal
