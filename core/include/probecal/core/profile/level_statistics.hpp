// Boundary-layer statistics of one level of a flight (paper 001 section 3): the mean wind, the
// full Reynolds stress tensor in the mean-wind-aligned frame (u1 along the mean horizontal wind,
// u2 to its left, u3 up; fluctuations about the level's means), the turbulent kinetic energy
// k = (<u1'u1'> + <u2'u2'> + <u3'u3'>) / 2, the mean and variance of the virtual potential
// temperature and the mean mixing ratio, the spectra of the three components with their slopes
// over the inertial range, an integral length scale (the integral time scale of u1' up to its
// first zero crossing, times the mean airspeed: the aircraft samples the field at its airspeed)
// and a Kolmogorov-scale estimate (paper 001 Eq. 17, dU1/dx1 by finite differences along the
// flight path; noise in the differences makes it a lower bound).
#pragma once

#include <optional>
#include <vector>

#include "probecal/core/flight/streams.hpp"
#include "probecal/core/profile/levels.hpp"
#include "probecal/core/signal/spectrum.hpp"

namespace probecal::profile {

struct LevelStatisticsOptions {
  double inertial_lo_hz = 1.0, inertial_hi_hz = 8.0;  // where the -5/3 slope is fitted
  double segment_s = 10.0;                            // Welch segments (0.1 Hz bins)
  int bins_per_decade = 10;
  [[nodiscard]] Status Validate() const;
};

struct ReynoldsStress {
  double u1u1 = 0.0, u2u2 = 0.0, u3u3 = 0.0, u1u2 = 0.0, u1u3 = 0.0, u2u3 = 0.0;  // m^2/s^2
  [[nodiscard]] double Tke() const { return 0.5 * (u1u1 + u2u2 + u3u3); }
  [[nodiscard]] double Largest() const;  // the largest magnitude of the six
};

struct LevelStatistics {
  Level level;
  std::size_t samples = 0;  // valid wind samples used
  double speed_mps = 0.0;   // of the mean horizontal wind vector
  double from_direction_deg = 0.0;
  double mean_up_mps = 0.0;
  ReynoldsStress stress;
  double tke_m2_s2 = 0.0;
  double theta_v_mean_k = 0.0, theta_v_variance_k2 = 0.0, mixing_ratio_mean = 0.0;  // NaN: no PTU
  double integral_length_m = 0.0, kolmogorov_m = 0.0;
  // Log-binned Welch spectra of u1, u2, u3 (m^2/s^2/Hz) and their fitted slopes (NaN if the
  // level is too short for the inertial band).
  std::array<signal::Spectrum, 3> spectra;
  std::array<double, 3> spectral_slope{};
};

// The fluctuations of the level's samples rotated into the mean-wind frame and their stresses
// (valid samples only); also used on a truth series for comparison.
Result<ReynoldsStress> ComputeReynoldsStress(std::span<const double> east,
                                             std::span<const double> north,
                                             std::span<const double> up);

// `thermo` (optional): virtual potential temperature (K) and mixing ratio on the wind's samples.
struct ThermoOnWind {
  std::span<const double> theta_v_k, mixing_ratio;
};
Result<LevelStatistics> ComputeLevelStatistics(const flight::WindSeries& wind, const Level& level,
                                               double rate_hz, const ThermoOnWind& thermo = {},
                                               const LevelStatisticsOptions& options = {});

// The mean over the visits of each altitude (the trend of paper 001 Figs. 7-10), per altitude in
// ascending order: loiter levels whose mean altitudes are within same_altitude_m.
struct AltitudeTrend {
  double altitude_m = 0.0;
  int visits = 0;
  double speed_mps = 0.0, from_direction_deg = 0.0, tke_m2_s2 = 0.0, theta_v_mean_k = 0.0;
};
std::vector<AltitudeTrend> TrendOverVisits(const std::vector<LevelStatistics>& levels,
                                           double same_altitude_m);

}  // namespace probecal::profile
