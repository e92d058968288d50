#include "probecal/core/signal/correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace probecal::signal {

double IntegralTimeScale(std::span<const double> x, double rate_hz,
                         const IntegralTimeOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  std::size_t valid = 0;
  for (double v : x) {
    if (std::isfinite(v)) mean += v, ++valid;
  }
  if (valid < 16 || !(rate_hz > 0.0)) return kNaN;
  mean = options.remove_mean ? mean / static_cast<double>(valid) : 0.0;
  // The autocovariance at a lag over the pairs where both samples are valid.
  const auto covariance = [&](std::size_t lag) {
    double s = 0.0;
    std::size_t pairs = 0;
    for (std::size_t i = lag; i < x.size(); ++i) {
      if (!std::isfinite(x[i]) || !std::isfinite(x[i - lag])) continue;
      s += (x[i] - mean) * (x[i - lag] - mean);
      ++pairs;
    }
    return pairs > 0 ? s / static_cast<double>(pairs) : 0.0;
  };
  const double c0 = covariance(0);
  if (!(c0 > 0.0)) return kNaN;
  const std::size_t step = std::max<std::size_t>(1, options.lag_step);
  const std::size_t half = x.size() / 2;
  const std::size_t limit = options.max_lag > 0 ? std::min(options.max_lag, half) : half;
  double sum = 0.5;  // half of rho(0)
  for (std::size_t lag = step; lag < limit; lag += step) {
    const double rho = covariance(lag) / c0;
    if (rho <= 0.0) break;
    sum += rho;
  }
  return sum * static_cast<double>(step) / rate_hz;
}

}  // namespace probecal::signal
