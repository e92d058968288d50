// Internal: calendar dates and clock times as the instrument files write them, to and from Unix
// seconds (UTC, proleptic Gregorian, no leap seconds). Strict: every character is checked.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace probecal::instruments::civil {

struct Date {
  int year = 1970;
  int month = 1;
  int day = 1;
};

std::int64_t DaysFromCivil(int year, int month, int day);
Date CivilFromDays(std::int64_t days);

// yyyy/MM/dd, yyyy.MM.dd, yyyy-MM-dd, dd.MM.yyyy, dd-MM-yyyy, dd/MM/yyyy (the four of
// REFERENCE 3.2 and their obvious neighbours); the day must exist.
std::optional<Date> ParseDate(std::string_view text);

// hh:mm:ss or hh:mm:ss.f... (up to 9 fraction digits) -> seconds since midnight.
std::optional<double> ParseClock(std::string_view text);

// 2026-06-01T12:00:00.050Z (fraction optional, 'Z' required) -> Unix seconds.
std::optional<double> ParseIsoUtc(std::string_view text);

// Unix milliseconds -> 2026-06-01T12:00:00.050Z.
std::string FormatIsoUtcMillis(std::int64_t unix_ms);

}  // namespace probecal::instruments::civil
