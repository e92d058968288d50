// Finds the input interval [t[j], t[j+1]] that holds a query time. Queries that increase (the
// usual case: an output time base) walk forward from the last answer, so m queries over n knots
// cost O(n + m); a query that goes backwards falls back to a binary search.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

namespace probecal::signal::detail {

class IntervalLocator {
 public:
  explicit IntervalLocator(std::span<const double> t) : t_(t) {}

  // j with t[j] <= x <= t[j+1] (j <= size-2), or -1 when x is outside [t.front(), t.back()] or
  // not a number. t must be strictly increasing with at least two knots.
  std::ptrdiff_t Find(double x) {
    const std::size_t n = t_.size();
    if (n < 2 || !(x >= t_[0] && x <= t_[n - 1])) return -1;
    if (x < t_[j_]) {
      const auto it = std::upper_bound(t_.begin(), t_.end(), x);
      j_ = std::min(static_cast<std::size_t>(it - t_.begin()) - 1, n - 2);
    }
    // Forward: a few steps, else a binary search from here (sparse queries of a dense record).
    for (int step = 0; step < 8 && j_ + 2 < n && t_[j_ + 1] <= x; ++step) ++j_;
    if (j_ + 2 < n && t_[j_ + 1] <= x) {
      const auto it = std::upper_bound(t_.begin() + static_cast<std::ptrdiff_t>(j_), t_.end(), x);
      j_ = std::min(static_cast<std::size_t>(it - t_.begin()) - 1, n - 2);
    }
    return static_cast<std::ptrdiff_t>(j_);
  }

 private:
  std::span<const double> t_;
  std::size_t j_ = 0;
};

}  // namespace probecal::signal::detail
