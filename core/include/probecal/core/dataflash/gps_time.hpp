// GPS week / time of week <-> UTC (Unix seconds) with the GPS-UTC leap-second table
// (REFERENCE 1.5). pymavlink hard-codes 18 s; older logs need the value of their date
// (16 s from 2012-07-01, 17 s from 2015-07-01, 18 s from 2017-01-01; the full table from 1981).
#pragma once

#include "probecal/core/error.hpp"

namespace probecal::dataflash {

inline constexpr double kGpsEpochUnixS = 315964800.0;  // 1980-01-06T00:00:00Z
inline constexpr double kSecondsPerWeek = 604800.0;

// GPS minus UTC at the UTC instant `unix_s` (0 before 1981-07-01).
int GpsLeapSecondsAtUtc(double unix_s);
// GPS minus UTC at a GPS time given as GPS seconds since the GPS epoch.
int GpsLeapSecondsAtGps(double gps_s);

// Unix seconds of GPS week `week`, `time_of_week_s` into it. Errors: week <= 0 (the receiver had
// no fix: ArduPilot logs GWk 0 then), time of week outside [0, 604800).
Result<double> GpsToUnixSeconds(int week, double time_of_week_s);

struct GpsWeekTime {
  int week = 0;
  double time_of_week_s = 0.0;
};
// The inverse (for the writer). Error for times before the GPS epoch or not finite.
Result<GpsWeekTime> UnixToGps(double unix_s);

}  // namespace probecal::dataflash
