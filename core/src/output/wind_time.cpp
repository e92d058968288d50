#include "wind_time.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "probecal/core/output/wind_netcdf.hpp"

namespace probecal::output {

namespace detail {

namespace {

constexpr double kLastRepresentable = 253402300799.0;  // 9999-12-31T23:59:59Z

struct Civil {
  int year;
  unsigned month, day;
  std::int64_t hour, minute, second;
};

Civil ToCivil(std::int64_t whole_seconds) {
  using namespace std::chrono;
  const sys_seconds s{seconds{whole_seconds}};
  const sys_days day = floor<days>(s);
  const year_month_day ymd{day};
  const std::int64_t in_day = (s - day).count();
  return {static_cast<int>(ymd.year()),
          static_cast<unsigned>(ymd.month()),
          static_cast<unsigned>(ymd.day()),
          in_day / 3600,
          (in_day / 60) % 60,
          in_day % 60};
}

}  // namespace

bool IsRepresentableUnixTime(double unix_s) {
  return std::isfinite(unix_s) && unix_s >= 0.0 && unix_s <= kLastRepresentable;
}

std::string FormatIso8601Utc(double unix_s) {
  if (!IsRepresentableUnixTime(unix_s)) return {};
  auto micros = static_cast<std::int64_t>(std::llround(unix_s * 1e6));
  std::int64_t whole = micros / 1'000'000;
  std::int64_t fraction = micros % 1'000'000;
  if (whole > static_cast<std::int64_t>(kLastRepresentable)) {
    whole = static_cast<std::int64_t>(kLastRepresentable);
    fraction = 999'999;
  }
  const Civil c = ToCivil(whole);
  char buffer[48];
  int n = std::snprintf(buffer, sizeof buffer, "%04d-%02u-%02uT%02lld:%02lld:%02lld", c.year,
                        c.month, c.day, static_cast<long long>(c.hour),
                        static_cast<long long>(c.minute), static_cast<long long>(c.second));
  std::string text(buffer, static_cast<std::size_t>(n));
  if (fraction != 0) {
    n = std::snprintf(buffer, sizeof buffer, ".%06lld", static_cast<long long>(fraction));
    std::string digits(buffer, static_cast<std::size_t>(n));
    while (digits.back() == '0') digits.pop_back();
    text += digits;
  }
  return text + "Z";
}

std::string FormatCompactUtc(double unix_s) {
  if (!IsRepresentableUnixTime(unix_s)) return {};
  const Civil c = ToCivil(static_cast<std::int64_t>(std::floor(unix_s)));
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%04d%02u%02u%02lld%02lld%02lld", c.year,
                              c.month, c.day, static_cast<long long>(c.hour),
                              static_cast<long long>(c.minute), static_cast<long long>(c.second));
  return std::string(buffer, static_cast<std::size_t>(n));
}

std::string NowIso8601Utc() {
  using namespace std::chrono;
  const auto now = floor<seconds>(system_clock::now());
  return FormatIso8601Utc(static_cast<double>(now.time_since_epoch().count()));
}

}  // namespace detail

Result<std::string> UasdcFileName(std::string_view operator_id, std::string_view airframe_id,
                                  double first_time_unix) {
  auto all_of = [](std::string_view s, auto pred) {
    for (const char ch : s) {
      if (!pred(static_cast<unsigned char>(ch))) return false;
    }
    return true;
  };
  auto is_digit = [](unsigned char ch) { return ch >= '0' && ch <= '9'; };
  auto is_alnum = [&](unsigned char ch) {
    return is_digit(ch) || (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z');
  };
  if (operator_id.empty() || operator_id.size() > 3 || !all_of(operator_id, is_digit)) {
    return MakeError(ErrorCode::kInvalidArgument, "UASDC operator id must be 1 to 3 digits, got '" +
                                                      std::string(operator_id) + "'");
  }
  if (airframe_id.empty() || airframe_id.size() > 5 || !all_of(airframe_id, is_alnum)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "UASDC airframe id must be 1 to 5 letters or digits, got '" +
                         std::string(airframe_id) + "'");
  }
  const std::string stamp = detail::FormatCompactUtc(first_time_unix);
  if (stamp.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "UASDC file name: first observation time is not a Unix time in 1970..9999");
  }
  return "UASDC_" + std::string(3 - operator_id.size(), '0') + std::string(operator_id) + "_" +
         std::string(airframe_id) + "_" + stamp + "Z.nc";
}

}  // namespace probecal::output
