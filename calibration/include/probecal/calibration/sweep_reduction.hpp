// Reduction of the samples of one sweep point: zero offsets subtracted, outliers rejected by the
// median absolute deviation, mean / standard deviation / standard error per channel (the standard
// error uses the effective sample size from the samples' autocorrelation, because tube lag and
// tunnel turbulence make neighbouring samples far from independent), the tunnel state (q, p, T,
// RH -> density, speed, Mach, Reynolds number), and the standard errors of the coefficients that
// drive the adaptive dwell.
#pragma once

#include <span>

#include "probecal/calibration/sweep_point.hpp"
#include "probecal/core/coefficients.hpp"
#include "probecal/core/probe.hpp"
#include "probecal/traverse/channel_map.hpp"
#include "probecal/traverse/rig_config.hpp"

namespace probecal::calibration {

struct ReductionOptions {
  double mad_threshold = 5.0;                    // reject |x - median| > threshold * 1.4826 * MAD
  PortMap ports = PortMap::AeroprobeStandard();  // hole numbers (P1..P5) -> roles
  CoefficientDefinition coefficients = CoefficientDefinition::kTreasterYocum;
  double probe_diameter_m = kNaN;  // for the Reynolds number
};

// n / tau, tau = 1 + 2 sum of autocorrelations (Geyer's initial positive sequence), tau >= 1.
double EffectiveSampleSize(std::span<const double> x);

// Statistics of one series after outlier rejection.
ChannelStatistics SeriesStatistics(std::span<const double> x, double mad_threshold);

// The series of each role, zero-corrected (`zero` may be null).
RawSamples SeriesByRole(const traverse::RigSamples& samples, double rate_hz,
                        const ZeroReading* zero);

// Channel statistics and tunnel state of `point` from `raw` (SeriesByRole).
void ReduceInto(const RawSamples& raw, const traverse::AmbientSection& ambient,
                const ReductionOptions& options, SweepPoint& point);

struct CoefficientErrors {
  double cp_yaw_sem = kNaN;
  double cp_pitch_sem = kNaN;
  double cp_yaw = kNaN;
  double cp_pitch = kNaN;
};
// Per-sample coefficients of the zero-corrected hole pressures; their means and standard errors.
CoefficientErrors CoefficientStandardErrors(const RawSamples& raw, const ReductionOptions& options);

// Zero reading from samples taken with the probe covered (tunnel off).
ZeroReading ZeroFromSamples(const traverse::RigSamples& samples, double rate_hz,
                            ZeroReading::When when, double mad_threshold);

}  // namespace probecal::calibration
