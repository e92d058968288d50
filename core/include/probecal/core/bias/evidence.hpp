// Evidence that a bias correction worked, as paper 000 shows it (Figs. 2-5): the orbit frequency
// detected from the heading, and the drop of the horizontal wind speed's spectral peak there (and
// at its first harmonic) from before to after the correction. An uncorrected probe sees the
// aircraft's circling as a wind that varies once per lap; a corrected one does not.
#pragma once

#include <span>

#include "probecal/core/error.hpp"

namespace probecal::bias {

// Laps per second from the unwrapped heading (deg, any wrap) sampled at rate_hz: the total turn
// over the duration. Errors when the heading turns less than two full laps or is mostly NaN.
Result<double> OrbitFrequencyFromHeading(std::span<const double> heading_deg, double rate_hz);

struct OrbitPeakDrop {
  double orbit_frequency_hz = 0.0;
  double resolution_hz = 0.0;  // Welch bin spacing (segments of eight laps)
  double before_db = 0.0;      // 10 log10 of the band power (m^2/s^2) around the orbit peak
  double after_db = 0.0;
  double drop_db = 0.0;           // before - after
  double harmonic_drop_db = 0.0;  // the same at twice the orbit frequency
};

// Welch spectra (Hann, segments of eight laps, 50 % overlap, linear detrend) of the horizontal
// wind speed before and after; the band power within two bins of f and 2f. Isolated NaNs are
// bridged linearly; a series less than four laps long is an error.
Result<OrbitPeakDrop> MeasureOrbitPeakDrop(std::span<const double> speed_before,
                                           std::span<const double> speed_after,
                                           double orbit_frequency_hz, double rate_hz);

}  // namespace probecal::bias
