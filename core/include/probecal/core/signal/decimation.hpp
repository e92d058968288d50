// Anti-aliased resampling of the 1 kHz probe DAQ to the output rate (default 200 Hz; paper 001
// section 2.5 resamples 1 kHz to 200 Hz). The DAQ clock is offset from the output time base, so
// output times are not input samples: the stream is low-pass filtered at the input rate with a
// Kaiser-window FIR (fir_design.hpp) applied centred on each sample (zero-phase: the group delay
// is compensated exactly), and the filtered stream is evaluated at each output time by a cubic
// (Catmull-Rom) interpolation of the four surrounding filtered samples.
//
// The filter runs by FFT overlap-save (FFTW), so the cost per sample barely depends on the
// filter length. The input is split into runs at gaps (a step longer than 1.5 nominal sample
// intervals); each run is filtered on its own, extended at both ends by odd reflection
// (2 x[0] - x[k], as filtfilt's default, so a level or a slope continues without a jump). Output
// is NaN outside the runs, across gaps, in runs shorter than the filter, and wherever the filter
// window of the four samples touches a non-finite input value.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/signal/fir_design.hpp"

namespace probecal::signal {

struct DecimationOptions {
  double input_rate_hz = 0.0;     // 0: the median sample interval of t_in
  double output_rate_hz = 200.0;  // sets the default band edges
  double passband_edge_hz = 0.0;  // 0: 0.8 x the output Nyquist (80 Hz at 200 Hz)
  double stopband_edge_hz = 0.0;  // 0: the output Nyquist (100 Hz at 200 Hz)
  double attenuation_db = 60.0;
  int max_taps = 8191;

  [[nodiscard]] Status Validate() const;
  // The low-pass specification at `input_rate_hz` with the defaults filled in.
  [[nodiscard]] Result<LowPassSpec> Spec(double input_rate_hz) const;
};

// A designed filter with its FFT plans, reusable for several channels that share a rate
// (the five hole pressures). Apply is const and may run on several threads at once.
class AntiAliasResampler {
 public:
  // options.input_rate_hz must be set (> 0).
  static Result<AntiAliasResampler> Create(const DecimationOptions& options);
  AntiAliasResampler(AntiAliasResampler&&) noexcept;
  AntiAliasResampler& operator=(AntiAliasResampler&&) noexcept;
  ~AntiAliasResampler();

  [[nodiscard]] const FirDesign& design() const;

  // out.size() == t_out.size(). t_in strictly increasing, its median interval within 1 % of
  // 1 / input_rate_hz. t_out in any order (increasing is the fast path).
  Status Apply(std::span<const double> t_in, std::span<const double> x_in,
               std::span<const double> t_out, std::span<double> out) const;
  // Several channels on the same input and output times (the five holes and the reference of a
  // probe DAQ): the times are checked and located once and the work arrays reused, the same
  // values as one Apply per channel.
  Status ApplyChannels(std::span<const double> t_in, std::span<const std::span<const double>> x_in,
                       std::span<const double> t_out, std::span<const std::span<double>> out) const;

 private:
  AntiAliasResampler();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One channel: design (at options.input_rate_hz, or the rate of t_in), filter, evaluate at t_out.
// When `design` is given it receives the filter that was used.
Result<std::vector<double>> AntiAliasResample(std::span<const double> t_in,
                                              std::span<const double> x_in,
                                              std::span<const double> t_out,
                                              const DecimationOptions& options = {},
                                              FirDesign* design = nullptr);

// Median of the steps of t (needs at least two samples; allocates one copy of the steps).
Result<double> MedianSampleInterval(std::span<const double> t);

}  // namespace probecal::signal
