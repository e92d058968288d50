// Power spectra of wind and pressure series (paper 001 Fig. 14: frequency spectra with their
// -5/3 inertial-subrange slope): Welch's averaged periodogram, logarithmic binning for plots,
// the dominant frequency in a band, band power and the log-log spectral slope.
//
// Welch: Hann-windowed segments of segment_length samples with overlap_fraction overlap (50 %
// by default), each detrended (linear by default), transformed by FFTW, averaged. The density is
// one-sided in units^2/Hz, scaled so that its integral over [0, fs/2] equals the mean square of
// the detrended series (Parseval: the variance, for a stationary series). Segments holding a
// non-finite value are skipped.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::signal {

enum class Detrend { kNone, kMean, kLinear };

struct WelchOptions {
  std::size_t segment_length = 1024;  // samples (any length >= 8; 2^k is fastest)
  double overlap_fraction = 0.5;      // [0, 0.95]
  Detrend detrend = Detrend::kLinear;

  [[nodiscard]] Status Validate() const;
};

struct Spectrum {
  std::vector<double> frequency_hz;
  std::vector<double> density;  // units^2 / Hz, one-sided
  double sample_rate_hz = 0.0;
  double resolution_hz = 0.0;  // bin spacing of the periodogram (0 after LogBinSpectrum)
  std::size_t segments = 0;    // segments averaged
  [[nodiscard]] std::size_t size() const { return frequency_hz.size(); }
};

Result<Spectrum> WelchPsd(std::span<const double> x, double sample_rate_hz,
                          const WelchOptions& options = {});

// Averages the density over bins of equal width in log10(f) (bins_per_decade per decade, edges
// at 10^(k / bins_per_decade)); each bin's frequency is the geometric mean of its members.
// Empty bins and f <= 0 are dropped.
Result<Spectrum> LogBinSpectrum(const Spectrum& spectrum, int bins_per_decade);

struct SpectralPeak {
  double frequency_hz = 0.0;  // refined by a parabola through the log densities of 3 bins
  double density = 0.0;       // at the highest bin
};
// The highest density with f_lo <= f <= f_hi.
Result<SpectralPeak> DominantFrequency(const Spectrum& spectrum, double f_lo, double f_hi);

// Integral of the density over the bins with f_lo <= f <= f_hi (units^2), for a periodogram.
Result<double> BandPower(const Spectrum& spectrum, double f_lo, double f_hi);

struct SpectralSlope {
  double slope = 0.0;            // d log10(S) / d log10(f); -5/3 in the inertial subrange
  double intercept_log10 = 0.0;  // log10(S) at f = 1 Hz
  double r_squared = 0.0;
  std::size_t points = 0;
};
// Least squares of log10(S) on log10(f) over the bins in [f_lo, f_hi] with S > 0.
Result<SpectralSlope> FitSpectralSlope(const Spectrum& spectrum, double f_lo, double f_hi);

}  // namespace probecal::signal
