#include "civil_time.hpp"

#include <cstdio>

namespace probecal::instruments::civil {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// `count` digits at `text[pos]`.
std::optional<int> Digits(std::string_view text, std::size_t pos, std::size_t count) {
  if (pos + count > text.size()) return std::nullopt;
  int value = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const char c = text[pos + i];
    if (!IsDigit(c)) return std::nullopt;
    value = value * 10 + (c - '0');
  }
  return value;
}

int DaysInMonth(int year, int month) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return month == 2 && leap ? 29 : kDays[month - 1];
}

std::optional<Date> Checked(std::optional<int> y, std::optional<int> m, std::optional<int> d) {
  if (!y || !m || !d || *m < 1 || *m > 12 || *d < 1 || *d > DaysInMonth(*y, *m)) {
    return std::nullopt;
  }
  return Date{*y, *m, *d};
}

}  // namespace

std::int64_t DaysFromCivil(int year, int month, int day) {
  const std::int64_t y = static_cast<std::int64_t>(year) - (month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t mp = (month + 9) % 12;
  const std::int64_t doy = (153 * mp + 2) / 5 + day - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

Date CivilFromDays(std::int64_t z) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const int day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  const int month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  const int year = static_cast<int>(yoe + era * 400 + (month <= 2 ? 1 : 0));
  return Date{year, month, day};
}

std::optional<Date> ParseDate(std::string_view t) {
  if (t.size() != 10) return std::nullopt;
  const char s1 = t[4];
  if ((s1 == '/' || s1 == '.' || s1 == '-') && t[7] == s1) {  // yyyy?MM?dd
    return Checked(Digits(t, 0, 4), Digits(t, 5, 2), Digits(t, 8, 2));
  }
  const char s2 = t[2];
  if ((s2 == '.' || s2 == '-' || s2 == '/') && t[5] == s2) {  // dd?MM?yyyy
    return Checked(Digits(t, 6, 4), Digits(t, 3, 2), Digits(t, 0, 2));
  }
  return std::nullopt;
}

std::optional<double> ParseClock(std::string_view t) {
  if (t.size() < 8 || t[2] != ':' || t[5] != ':') return std::nullopt;
  const auto h = Digits(t, 0, 2), m = Digits(t, 3, 2), s = Digits(t, 6, 2);
  if (!h || !m || !s || *h > 23 || *m > 59 || *s > 59) return std::nullopt;
  double fraction = 0.0;
  if (t.size() > 8) {
    if (t[8] != '.' || t.size() == 9 || t.size() > 18) return std::nullopt;
    std::int64_t digits = 0;
    double scale = 1.0;
    for (std::size_t i = 9; i < t.size(); ++i) {
      if (!IsDigit(t[i])) return std::nullopt;
      digits = digits * 10 + (t[i] - '0');
      scale *= 10.0;
    }
    fraction = static_cast<double>(digits) / scale;
  }
  return *h * 3600.0 + *m * 60.0 + *s + fraction;
}

std::optional<double> ParseIsoUtc(std::string_view t) {
  if (t.size() < 20 || t.back() != 'Z' || t[10] != 'T' || t[4] != '-' || t[7] != '-') {
    return std::nullopt;
  }
  const auto date = ParseDate(t.substr(0, 10));
  const auto clock = ParseClock(t.substr(11, t.size() - 12));
  if (!date || !clock) return std::nullopt;
  return static_cast<double>(DaysFromCivil(date->year, date->month, date->day)) * 86400.0 + *clock;
}

std::string FormatIsoUtcMillis(std::int64_t unix_ms) {
  std::int64_t days = unix_ms / 86400000;
  std::int64_t ms = unix_ms % 86400000;
  if (ms < 0) {
    ms += 86400000;
    --days;
  }
  const Date d = CivilFromDays(days);
  char text[40];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", d.year, d.month, d.day,
                static_cast<int>(ms / 3600000), static_cast<int>(ms / 60000 % 60),
                static_cast<int>(ms / 1000 % 60), static_cast<int>(ms % 1000));
  return text;
}

}  // namespace probecal::instruments::civil
