// Loiter levels and profile slabs (levels.hpp).
#include "probecal/core/profile/levels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace probecal::profile {
namespace {

std::string Format(const char* format, double a, double b = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

// Centred running mean over `width` samples of the finite values.
std::vector<double> RunningMean(std::span<const double> x, std::size_t width) {
  std::vector<double> sum(x.size() + 1, 0.0), count(x.size() + 1, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool ok = std::isfinite(x[i]);
    sum[i + 1] = sum[i] + (ok ? x[i] : 0.0);
    count[i + 1] = count[i] + (ok ? 1.0 : 0.0);
  }
  std::vector<double> out(x.size(), std::nan(""));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t lo = i > width / 2 ? i - width / 2 : 0;
    const std::size_t hi = std::min(x.size(), i + width / 2 + 1);
    if (count[hi] > count[lo]) out[i] = (sum[hi] - sum[lo]) / (count[hi] - count[lo]);
  }
  return out;
}

void Describe(std::span<const double> t, std::span<const double> z, Level& level) {
  double s = 0.0, s2 = 0.0, n = 0.0;
  level.altitude_min_m = INFINITY;
  level.altitude_max_m = -INFINITY;
  for (std::size_t i = level.begin; i < level.end; ++i) {
    if (!std::isfinite(z[i])) continue;
    s += z[i];
    s2 += z[i] * z[i];
    n += 1.0;
    level.altitude_min_m = std::min(level.altitude_min_m, z[i]);
    level.altitude_max_m = std::max(level.altitude_max_m, z[i]);
  }
  level.t0_s = t[level.begin];
  level.t1_s = t[level.end - 1];
  level.altitude_mean_m = n > 0.0 ? s / n : std::nan("");
  level.altitude_sd_m = n > 1.0 ? std::sqrt(std::max(0.0, (s2 - s * s / n) / (n - 1.0))) : 0.0;
}

// Numbers the visits of each altitude in time order.
void NumberVisits(std::vector<Level>& levels, double same_altitude_m) {
  for (std::size_t i = 0; i < levels.size(); ++i) {
    levels[i].visit = 1;
    for (std::size_t j = 0; j < i; ++j) {
      if (levels[j].kind == levels[i].kind &&
          std::abs(levels[j].altitude_mean_m - levels[i].altitude_mean_m) <= same_altitude_m) {
        levels[i].visit = std::max(levels[i].visit, levels[j].visit + 1);
      }
    }
  }
}

Status CheckSeries(std::span<const double> t, std::span<const double> z) {
  if (t.size() != z.size() || t.size() < 10) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "levels: time and altitude must have the same length (>= 10 samples)");
  }
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "levels: time is not increasing at sample " + std::to_string(i));
    }
  }
  return {};
}

}  // namespace

std::string_view ToString(LevelKind kind) {
  switch (kind) {
    case LevelKind::kLoiter:
      return "loiter";
    case LevelKind::kAscent:
      return "ascent";
    case LevelKind::kDescent:
      return "descent";
  }
  return "";
}

Status LevelOptions::Validate() const {
  const auto bad = [](const char* what) {
    return MakeError(ErrorCode::kInvalidArgument, std::string("levels: ") + what);
  };
  if (!(smooth_s > 0.0) || !(max_level_rate_mps > 0.0) || !(min_dwell_s > 0.0)) {
    return bad("smooth_s, max_level_rate_mps and min_dwell_s must be > 0");
  }
  if (!(trim_s >= 0.0 && 2.0 * trim_s < min_dwell_s)) return bad("trim_s in [0, min_dwell_s / 2)");
  if (!(same_altitude_m > 0.0) || !(profile_bin_m > 0.0)) {
    return bad("same_altitude_m and profile_bin_m must be > 0");
  }
  if (!(min_profile_rate_mps > max_level_rate_mps) || !(min_profile_s > 0.0)) {
    return bad("min_profile_rate_mps > max_level_rate_mps and min_profile_s > 0");
  }
  return {};
}

Result<std::vector<Level>> FindLevels(std::span<const double> t, std::span<const double> z,
                                      const LevelOptions& o) {
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = CheckSeries(t, z); !ok) return std::unexpected(ok.error());
  const std::size_t n = t.size();
  const double rate = static_cast<double>(n - 1) / (t.back() - t.front());
  const auto width = std::max<std::size_t>(3, static_cast<std::size_t>(o.smooth_s * rate));
  const std::vector<double> smooth = RunningMean(z, width);
  // Climb rate of the smoothed altitude (central differences over one smoothing width).
  std::vector<double> climb(n, std::nan(""));
  const std::size_t h = width / 2;
  for (std::size_t i = h; i + h < n; ++i) {
    climb[i] = (smooth[i + h] - smooth[i - h]) / (t[i + h] - t[i - h]);
  }
  // Runs of one state: 0 loiter, 1 ascent, -1 descent, 2 anything else.
  const auto state = [&](std::size_t i) {
    const double c = climb[i];
    if (!std::isfinite(c)) return 2;
    if (std::abs(c) < o.max_level_rate_mps) return 0;
    if (c >= o.min_profile_rate_mps) return 1;
    if (c <= -o.min_profile_rate_mps) return -1;
    return 2;
  };
  std::vector<Level> levels;
  for (std::size_t i = 0; i < n;) {
    const int s = state(i);
    std::size_t j = i + 1;
    while (j < n && state(j) == s) ++j;
    const double length = t[j - 1] - t[i];
    if (s == 0 && length >= o.min_dwell_s) {
      Level level;
      const auto trim = static_cast<std::size_t>(o.trim_s * rate);
      level.begin = i + trim;
      level.end = j - trim;
      Describe(t, z, level);
      levels.push_back(level);
    } else if ((s == 1 || s == -1) && length >= o.min_profile_s) {
      // A profile: slabs of profile_bin_m in altitude, in the order flown.
      std::size_t start = i;
      long slab = std::lround(std::floor(smooth[i] / o.profile_bin_m));
      for (std::size_t k = i + 1; k <= j; ++k) {
        const long here = k < j ? std::lround(std::floor(smooth[k] / o.profile_bin_m)) : slab + 9;
        if (here == slab) continue;
        if (k - start >= 10) {
          Level level;
          level.kind = s == 1 ? LevelKind::kAscent : LevelKind::kDescent;
          level.begin = start;
          level.end = k;
          Describe(t, z, level);
          levels.push_back(level);
        }
        start = k;
        slab = here;
      }
    }
    i = j;
  }
  if (levels.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Format("levels: no loiter of %.0f s (climb rate under %.1f m/s) and no "
                            "profile in the flight; give the levels as time spans",
                            o.min_dwell_s, o.max_level_rate_mps));
  }
  NumberVisits(levels, o.same_altitude_m);
  return levels;
}

Result<std::vector<Level>> LevelsFromSpans(std::span<const double> t, std::span<const double> z,
                                           std::span<const std::array<double, 2>> spans,
                                           const LevelOptions& o) {
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = CheckSeries(t, z); !ok) return std::unexpected(ok.error());
  std::vector<Level> levels;
  for (const auto& span : spans) {
    const auto lo = std::lower_bound(t.begin(), t.end(), span[0]);
    const auto hi = std::upper_bound(t.begin(), t.end(), span[1]);
    if (!(span[1] > span[0]) || hi - lo < 10) {
      return MakeError(ErrorCode::kInvalidArgument,
                       Format("levels: the span %.1f:%.1f s holds fewer than 10 samples of the "
                              "flight",
                              span[0], span[1]));
    }
    Level level;
    level.begin = static_cast<std::size_t>(lo - t.begin());
    level.end = static_cast<std::size_t>(hi - t.begin());
    Describe(t, z, level);
    levels.push_back(level);
  }
  if (levels.empty()) return MakeError(ErrorCode::kInvalidArgument, "levels: no span given");
  NumberVisits(levels, o.same_altitude_m);
  return levels;
}

}  // namespace probecal::profile
