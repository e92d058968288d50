#include "probecal/core/dataflash/gps_time.hpp"

#include <array>
#include <cmath>
#include <string>

namespace probecal::dataflash {
namespace {

struct LeapEntry {
  double utc_unix_s;  // the UTC instant from which `gps_minus_utc` holds
  int gps_minus_utc;
};

// IERS Bulletin C leap seconds since the GPS epoch.
constexpr std::array<LeapEntry, 18> kLeaps{{
    {362793600.0, 1},    // 1981-07-01
    {394329600.0, 2},    // 1982-07-01
    {425865600.0, 3},    // 1983-07-01
    {489024000.0, 4},    // 1985-07-01
    {567993600.0, 5},    // 1988-01-01
    {631152000.0, 6},    // 1990-01-01
    {662688000.0, 7},    // 1991-01-01
    {709948800.0, 8},    // 1992-07-01
    {741484800.0, 9},    // 1993-07-01
    {773020800.0, 10},   // 1994-07-01
    {820454400.0, 11},   // 1996-01-01
    {867715200.0, 12},   // 1997-07-01
    {915148800.0, 13},   // 1999-01-01
    {1136073600.0, 14},  // 2006-01-01
    {1230768000.0, 15},  // 2009-01-01
    {1341100800.0, 16},  // 2012-07-01
    {1435708800.0, 17},  // 2015-07-01
    {1483228800.0, 18},  // 2017-01-01
}};

}  // namespace

int GpsLeapSecondsAtUtc(double unix_s) {
  int leap = 0;
  for (const LeapEntry& entry : kLeaps) {
    if (unix_s >= entry.utc_unix_s) leap = entry.gps_minus_utc;
  }
  return leap;
}

int GpsLeapSecondsAtGps(double gps_s) {
  // On the GPS scale the step happens at utc_instant + new offset (in Unix-like seconds).
  const double gps_unix_like = kGpsEpochUnixS + gps_s;
  int leap = 0;
  for (const LeapEntry& entry : kLeaps) {
    if (gps_unix_like >= entry.utc_unix_s + entry.gps_minus_utc) leap = entry.gps_minus_utc;
  }
  return leap;
}

Result<double> GpsToUnixSeconds(int week, double time_of_week_s) {
  if (week <= 0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "GPS week " + std::to_string(week) + ": no GPS time (no fix)");
  }
  if (!(time_of_week_s >= 0.0 && time_of_week_s < kSecondsPerWeek)) {
    return MakeError(ErrorCode::kInvalidArgument, "GPS time of week outside [0, 604800) s");
  }
  const double gps_s = week * kSecondsPerWeek + time_of_week_s;
  return kGpsEpochUnixS + gps_s - GpsLeapSecondsAtGps(gps_s);
}

Result<GpsWeekTime> UnixToGps(double unix_s) {
  if (!std::isfinite(unix_s) || unix_s < kGpsEpochUnixS) {
    return MakeError(ErrorCode::kInvalidArgument, "UTC time before the GPS epoch (1980-01-06)");
  }
  const double gps_s = unix_s - kGpsEpochUnixS + GpsLeapSecondsAtUtc(unix_s);
  const double week = std::floor(gps_s / kSecondsPerWeek);
  if (week > 65535.0) return MakeError(ErrorCode::kInvalidArgument, "GPS week beyond 65535");
  return GpsWeekTime{static_cast<int>(week), gps_s - week * kSecondsPerWeek};
}

}  // namespace probecal::dataflash
