// A flight cut into the pieces boundary-layer statistics are taken over (paper 001 section 3):
// loiter levels of stepped-altitude orbits (steady altitude for at least min_dwell_s), and the
// altitude slabs of spiral ascents and descents. Automatic from the altitude series, or given as
// time spans (the manual override). Repeated visits of the same altitude are numbered.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::profile {

struct LevelOptions {
  double smooth_s = 10.0;             // running mean of the altitude before its rate is taken
  double max_level_rate_mps = 0.5;    // |climb rate| below this: loitering
  double min_dwell_s = 60.0;          // a loiter level lasts at least this long
  double trim_s = 5.0;                // left out at each end of a level (entry and exit)
  double same_altitude_m = 5.0;       // levels this close in mean altitude are visits of one
  double min_profile_rate_mps = 0.8;  // |climb rate| above this for min_profile_s: a profile
  double min_profile_s = 60.0;        // (the short climbs between loiter levels are not profiles)
  double profile_bin_m = 10.0;        // altitude slab of a profile
  [[nodiscard]] Status Validate() const;
};

enum class LevelKind { kLoiter, kAscent, kDescent };
std::string_view ToString(LevelKind kind);

struct Level {
  LevelKind kind = LevelKind::kLoiter;
  std::size_t begin = 0, end = 0;  // samples [begin, end)
  double t0_s = 0.0, t1_s = 0.0;   // times of the first and last sample
  double altitude_mean_m = 0.0, altitude_sd_m = 0.0, altitude_min_m = 0.0, altitude_max_m = 0.0;
  int visit = 1;  // 1 for the first level at this altitude, 2 for the second, ...
  [[nodiscard]] double duration_s() const { return t1_s - t0_s; }
};

// Levels in time order. Errors when the series differ in length, are not increasing in time, or
// hold no level at all.
Result<std::vector<Level>> FindLevels(std::span<const double> time_s,
                                      std::span<const double> altitude_m,
                                      const LevelOptions& options = {});

// The manual override: one loiter level per span [t0, t1] (seconds on the same clock as
// time_s); a span outside the series or with too few samples is an error naming it.
Result<std::vector<Level>> LevelsFromSpans(std::span<const double> time_s,
                                           std::span<const double> altitude_m,
                                           std::span<const std::array<double, 2>> spans,
                                           const LevelOptions& options = {});

}  // namespace probecal::profile
