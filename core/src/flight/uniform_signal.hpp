// A signal on a uniform grid with its invalid samples bridged and counted, read at any time by
// Catmull-Rom interpolation (internal to core/src/flight: the clock fits read the probe's
// airspeed this way at trial offsets).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace probecal::flight::detail {

// Catmull-Rom interpolation of v at fractional index u (clamped to [1, n - 3]).
inline double CatmullRom(const std::vector<double>& v, double u) {
  const double last = static_cast<double>(v.size()) - 3.0;
  const double uc = std::clamp(u, 1.0, last);
  const auto i = static_cast<std::size_t>(uc);
  const double f = uc - static_cast<double>(i);
  const double p0 = v[i - 1], p1 = v[i], p2 = v[i + 1], p3 = v[i + 2];
  return p1 + 0.5 * f *
                  (p2 - p0 +
                   f * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + f * (3.0 * (p1 - p2) + p3 - p0)));
}

class UniformSignal {
 public:
  UniformSignal(double t0, double dt, std::span<const double> x) : t0_(t0), dt_(dt) {
    const std::size_t n = x.size();
    x_.assign(x.begin(), x.end());
    bad_.assign(n + 1, 0);
    std::size_t last_good = n;  // n: none yet
    for (std::size_t i = 0; i < n; ++i) {
      bad_[i + 1] = bad_[i] + (std::isfinite(x[i]) ? 0U : 1U);
      if (!std::isfinite(x[i])) continue;
      if (last_good == n) {
        for (std::size_t k = 0; k < i; ++k) x_[k] = x[i];
      } else {
        for (std::size_t k = last_good + 1; k < i; ++k) {
          const double f = static_cast<double>(k - last_good) / static_cast<double>(i - last_good);
          x_[k] = x[last_good] + f * (x[i] - x[last_good]);
        }
      }
      last_good = i;
    }
    if (last_good != n) {
      for (std::size_t k = last_good + 1; k < n; ++k) x_[k] = x[last_good];
    }
  }

  [[nodiscard]] bool Usable() const { return x_.size() >= 8 && bad_.back() < x_.size() / 2; }
  [[nodiscard]] double Start() const { return t0_ + 2.0 * dt_; }
  [[nodiscard]] double End() const { return t0_ + static_cast<double>(x_.size() - 3) * dt_; }
  [[nodiscard]] double t0() const { return t0_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const std::vector<double>& values() const { return x_; }
  // No invalid sample within [a, b].
  [[nodiscard]] bool Clean(double a, double b) const {
    const auto index = [&](double t) {
      return static_cast<std::size_t>(
          std::clamp((t - t0_) / dt_, 0.0, static_cast<double>(x_.size())));
    };
    const std::size_t i = index(a), j = std::min(std::max(index(b) + 1, i), x_.size());
    return bad_[j] == bad_[i];
  }
  [[nodiscard]] double At(double s) const { return CatmullRom(x_, (s - t0_) / dt_); }

 private:
  double t0_, dt_;
  std::vector<double> x_;
  std::vector<std::uint32_t> bad_;
};

}  // namespace probecal::flight::detail
