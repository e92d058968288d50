// The boundary-layer product of one flight (issue 7): the statistics of every level with the
// thermodynamics of the PTU samples, the trend over repeated visits, the ground reference's
// interval statistics, and the agreement of two aircraft flown together where their levels
// overlap in altitude.
#pragma once

#include <string>
#include <vector>

#include "probecal/core/profile/level_statistics.hpp"

namespace probecal::profile {

struct FlightProfile {
  std::vector<LevelStatistics> levels;
  std::vector<AltitudeTrend> trend;
  std::vector<std::string> notes;
};

// Thermodynamics from the wind series' PTU columns (a unit error is an error naming the sample;
// no PTU: NaN with a note), then the statistics of each level.
Result<FlightProfile> ComputeFlightProfile(const flight::WindSeries& wind, double rate_hz,
                                           const std::vector<Level>& levels,
                                           const LevelStatisticsOptions& options = {},
                                           double same_altitude_m = 5.0);

// A level's wind as a profile plot shows it (issue 20): the mean with the spread of the samples
// (1 sigma) and the uncertainty of the mean. The spread of the speed is that of u1 (along the mean
// wind), of the direction atan(sigma_u2 / U); the mean's uncertainty is the spread over the
// square root of the level's independent samples, T / (2 T_int), with T_int the integral length
// over the mean airspeed (all samples when the length scale is not known).
struct LevelWind {
  double altitude_m = 0.0, altitude_sd_m = 0.0;
  double speed_mps = 0.0, speed_sd_mps = 0.0, speed_sem_mps = 0.0;
  double from_direction_deg = 0.0, direction_sd_deg = 0.0, direction_sem_deg = 0.0;
  double independent_samples = 0.0;
};
LevelWind SummariseLevelWind(const flight::WindSeries& wind, const LevelStatistics& level);

// The spread of the wind about its mean as LevelWind gives it, from the stresses in the
// mean-wind frame: of the speed sqrt(<u1'u1'>), of the direction atan(sqrt(<u2'u2'>) / U).
struct WindSpread {
  double speed_sd_mps = 0.0, direction_sd_deg = 0.0;
};
WindSpread SpreadOf(const ReynoldsStress& stress, double speed_mps);

// The sonic anemometer in consecutive intervals (paper 001 compares 5-minute statistics): mean
// wind, k and the Reynolds stresses in the interval's mean-wind frame. Intervals with fewer than
// half their samples are left out; none at all is an error.
struct ReferenceInterval {
  double t0_unix_s = 0.0, t1_unix_s = 0.0;
  std::size_t samples = 0;
  double speed_mps = 0.0, from_direction_deg = 0.0;
  ReynoldsStress stress;
};
Result<std::vector<ReferenceInterval>> ReferenceIntervals(const flight::SonicSeries& sonic,
                                                          double interval_s = 300.0);

// Two aircraft: each pair of loiter levels (one per aircraft) whose mean altitudes are within
// max_altitude_difference_m; differences b - a of speed, direction (wrapped) and k.
struct LevelAgreement {
  double altitude_a_m = 0.0, altitude_b_m = 0.0;
  double speed_difference_mps = 0.0, direction_difference_deg = 0.0, tke_difference_m2_s2 = 0.0;
  double time_offset_s = 0.0;  // centre of b's level minus centre of a's
};
std::vector<LevelAgreement> CompareAircraft(const FlightProfile& a, const FlightProfile& b,
                                            double max_altitude_difference_m = 5.0);

}  // namespace probecal::profile
