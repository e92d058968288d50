// Linear-phase FIR low-pass filters by the Kaiser window method (Kaiser 1974; the order and beta
// formulas of Oppenheim & Schafer, Discrete-Time Signal Processing, section 7.6). Used for the
// anti-aliasing filter of the 1 kHz probe DAQ before it is resampled to the output rate.
//
// The filter has an odd number of symmetric taps (type I), so its group delay is an integer
// number of samples, (taps - 1) / 2, and applying it centred on each sample is exactly
// zero-phase. The design is checked on a dense frequency grid: if the Kaiser formula's length
// misses the requested stopband attenuation the filter is lengthened until it meets it.
#pragma once

#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::signal {

struct LowPassSpec {
  double sample_rate_hz = 1000.0;
  double passband_edge_hz = 80.0;
  double stopband_edge_hz = 100.0;
  double attenuation_db = 60.0;  // minimum stopband attenuation (also sets passband ripple)
  int max_taps = 8191;           // refuse designs longer than this

  [[nodiscard]] Status Validate() const;
};

struct FirDesign {
  std::vector<double> taps;              // h[0..N-1], symmetric, sum 1 (unit gain at 0 Hz)
  double beta = 0.0;                     // Kaiser window shape parameter
  double cutoff_hz = 0.0;                // -6 dB point: middle of the transition band
  double achieved_attenuation_db = 0.0;  // min over [stopband edge, Nyquist] of -20 log10 |H|
  double passband_ripple_db = 0.0;       // max over [0, passband edge] of |20 log10 |H||
  [[nodiscard]] int group_delay_samples() const { return static_cast<int>(taps.size() / 2); }
};

Result<FirDesign> DesignKaiserLowPass(const LowPassSpec& spec);

// Zero-phase amplitude response of a symmetric FIR at frequency f (may be negative in the
// stopband).
double FirAmplitude(const std::vector<double>& taps, double frequency_hz, double sample_rate_hz);

}  // namespace probecal::signal
