// UTC time stamps of the wind files: ISO 8601 for the NetCDF global attributes and the compact
// YYYYMMDDhhmmss of the WMO file name.
#pragma once

#include <optional>
#include <string>

namespace probecal::output::detail {

// Unix seconds in years 1970 ... 9999 (what the formats below can spell).
bool IsRepresentableUnixTime(double unix_s);

// "2023-03-27T02:58:04Z", with a fraction of up to 6 digits when the time has one
// ("2023-03-27T02:58:04.25Z"). Rounded to the microsecond. Empty if not representable.
std::string FormatIso8601Utc(double unix_s);

// "20230327025804" (truncated to the second). Empty if not representable.
std::string FormatCompactUtc(double unix_s);

// The current UTC time, to the second, as FormatIso8601Utc spells it.
std::string NowIso8601Utc();

}  // namespace probecal::output::detail
