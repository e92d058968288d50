// More evidence of a bias correction, as paper 000 shows it: the aircraft's wind against a ground
// reference (a sonic anemometer) at the reference's sample times, altitude-binned profiles, and
// the per-sample wind uncertainty by Monte Carlo propagation of what the wind depends on.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "probecal/core/bias/bias_problem.hpp"
#include "probecal/core/flight/streams.hpp"
#include "probecal/core/progress.hpp"

namespace probecal::bias {

// Statistics of paired values a (aircraft) and r (reference): the mean difference a - r, the
// standard deviations of a, r and a - r, the correlation coefficient, and the +-2 sigma band of
// the difference (mean +- 2 sd).
struct PairedStatistics {
  std::size_t pairs = 0;
  double mean_difference = 0.0;
  double sd_aircraft = 0.0, sd_reference = 0.0, sd_difference = 0.0;
  double correlation = 0.0;
  double band_low = 0.0, band_high = 0.0;
};

struct ReferenceComparison {
  double average_s = 0.0;  // block length of the means compared (0: the raw samples)
  PairedStatistics speed;  // horizontal wind speed, m/s
  // Meteorological direction (deg), the differences wrapped to +-180 and both series unwrapped
  // around the reference's vector-mean direction.
  PairedStatistics direction;
};

// The aircraft wind interpolated (linearly, no wider than max_gap_s between its samples) to each
// reference sample time inside it; with average_s > 0 both are averaged as vectors over blocks
// of that length first (turbulence a few hundred metres apart does not correlate sample by
// sample). Errors when fewer than 3 pairs remain.
Result<ReferenceComparison> CompareWithReference(const flight::WindSeries& wind,
                                                 const flight::SonicSeries& reference,
                                                 double average_s, double max_gap_s = 0.5);

// Altitude bins of bin_m: the mean horizontal speed (of the samples' speeds, and its standard
// deviation) and the direction of the vector-mean wind, over the valid samples in each bin; bins
// with fewer than min_samples are left out. Errors when no bin remains or bin_m <= 0.
struct ProfileBin {
  double altitude_m = 0.0;  // bin centre
  std::size_t samples = 0;
  double speed_mps = 0.0, speed_sd_mps = 0.0;
  double from_direction_deg = 0.0;
};
Result<std::vector<ProfileBin>> AltitudeProfile(const flight::WindSeries& wind, double bin_m,
                                                std::size_t min_samples = 200);

// Monte Carlo propagation into the wind of: the INS accuracy (paper 001: heading 0.3 deg, pitch
// and roll 0.1 deg, velocity 0.05 m/s), the calibration's accuracy (flow angles, as equivalent
// attitude errors: alpha adds to pitch, beta to heading; q as a scale), and the uncertainty of
// the biases found (the correction's Uncertainty). Each draw holds its errors for the whole
// flight (INS and calibration errors are slow) and recomputes the wind; the result is the
// standard deviation of each component per sample.
struct WindUncertaintyOptions {
  int draws = 100;
  double heading_deg = 0.3, pitch_roll_deg = 0.1, velocity_mps = 0.05;
  double flow_angle_deg = 0.2;  // the calibration's alpha and beta RMSE (validation)
  double q_fraction = 0.005;    // the calibration's relative q error
  std::uint64_t seed = 1;
  [[nodiscard]] Status Validate() const;
};

struct WindUncertainty {
  int draws = 0;
  std::vector<double> east, north, up;  // standard deviation per sample, m/s (NaN: no wind)
  double median_east = 0.0, median_north = 0.0, median_up = 0.0;
};

Result<WindUncertainty> MonteCarloWindUncertainty(
    const flight::FlightConfig& config, const flight::AlignedFlight& aligned,
    const ProbeCalibration& calibration, const BiasParameters& estimate,
    const std::array<double, kParameters>& bias_uncertainty, const WindUncertaintyOptions& options,
    const ProgressCallback& progress = {});

}  // namespace probecal::bias
