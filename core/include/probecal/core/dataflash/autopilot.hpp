// The autopilot streams the flight pipeline needs, taken from a decoded DataFlash log
// (ReadDataFlash): ATT, GPS, ARSP, BARO into flight::AutopilotSeries.
//   - ATT Roll/Pitch/Yaw in degrees: both the int16 centidegree layouts (3.x to 4.5) and the float
//     degree layout (4.7) come out of the reader in degrees.
//   - GPS: the primary receiver is the lowest instance with a row U == 1 (else the lowest
//     instance); GPS2 is not used. vn = Spd cos(GCrs), ve = Spd sin(GCrs), vd = VZ (NED, down
//     positive). utc_s from GWk and GMS (NaN where GWk == 0, i.e. no fix yet); the 3.x layout
//     (TimeMS = time of week, Week, T = boot ms) is handled. GMS in seconds when its unit is "s"
//     (FMTU-scaled by the reader), else in ms.
//   - ARSP (Airspeed, DiffPress) and BARO (Press, Alt, Temp degC -> K): lowest instance.
//   - utc_minus_boot_s from the first primary GPS row with GWk > 0.
// A missing message type gives empty vectors; a log with neither ATT nor GPS is an error, as is a
// present message that lacks a needed column.
#pragma once

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::dataflash {

Result<flight::AutopilotSeries> ExtractAutopilot(const logs::FlightLog& log);

}  // namespace probecal::dataflash
