// Autopilot records whose time does not advance (issue 17: a repeated ARSP record surfaced as
// the resampler's "t_in[1001] = 46 does not increase", naming neither the file nor the message).
// An exact repeat (a logger writing one record twice) is dropped and counted; any other record
// that does not follow its predecessor in time is an error naming the message and the record.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::flight::detail {

template <class T>
bool SameValue(const T& a, const T& b) {
  if constexpr (std::is_floating_point_v<T>) return a == b || (std::isnan(a) && std::isnan(b));
  return a == b;
}

// `time` and every column of the same length are compacted together; shorter (optional, empty)
// columns are left alone. Returns how many repeats were dropped.
template <class... Columns>
Result<std::size_t> DropRepeatedRecords(std::string_view message, std::vector<double>& time,
                                        Columns&... columns) {
  const std::size_t n = time.size();
  std::size_t kept = 0, dropped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (kept > 0 && !(time[i] > time[kept - 1])) {
      const bool repeat =
          time[i] == time[kept - 1] &&
          ((columns.size() != n || SameValue(columns[i], columns[kept - 1])) && ...);
      if (repeat) {
        ++dropped;
        continue;
      }
      char text[200];
      std::snprintf(text, sizeof text,
                    "%.*s record %zu: time %.6f s does not follow the previous record's %.6f s",
                    static_cast<int>(message.size()), message.data(), i + 1, time[i],
                    time[kept - 1]);
      return MakeError(ErrorCode::kParse, text);
    }
    if (kept != i) {
      time[kept] = time[i];
      ((columns.size() == n ? (void)(columns[kept] = columns[i]) : (void)0), ...);
    }
    ++kept;
  }
  time.resize(kept);
  ((columns.size() == n ? columns.resize(kept) : (void)0), ...);
  return dropped;
}

}  // namespace probecal::flight::detail
