// The objectives of the bias correction (objectives.hpp).
#include "probecal/core/bias/objectives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace probecal::bias {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinComponent = 1.0;  // m/s: slower components say nothing about the side

// Centred boxcar mean over the valid samples of `window` samples; NaN where none is valid.
void Boxcar(std::span<const double> x, std::size_t window, std::vector<double>& out) {
  const std::size_t n = x.size();
  out.assign(n, kNaN);
  const std::size_t half = window / 2;
  double sum = 0.0;
  std::size_t count = 0;
  std::size_t lo = 0, hi = 0;  // the window [lo, hi)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t want_hi = std::min(n, i + half + 1);
    const std::size_t want_lo = i > half ? i - half : 0;
    for (; hi < want_hi; ++hi) {
      if (std::isfinite(x[hi])) {
        sum += x[hi];
        ++count;
      }
    }
    for (; lo < want_lo; ++lo) {
      if (std::isfinite(x[lo])) {
        sum -= x[lo];
        --count;
      }
    }
    if (count > 0) out[i] = sum / static_cast<double>(count);
  }
}

}  // namespace

Conditioning ChooseConditioning(std::span<const double> aircraft_east,
                                std::span<const double> aircraft_north) {
  Conditioning best;
  for (int axis = 0; axis < 2; ++axis) {
    const std::span<const double> v = axis == 0 ? aircraft_east : aircraft_north;
    Conditioning c;
    c.axis = axis == 0 ? "east" : "north";
    c.side.resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(std::abs(v[i]) >= kMinComponent)) {
        c.side[i] = 2;
      } else if (v[i] > 0.0) {
        c.side[i] = 1;
        ++c.positive;
      } else {
        c.side[i] = 0;
        ++c.negative;
      }
    }
    if (axis == 0 || std::min(c.positive, c.negative) > std::min(best.positive, best.negative)) {
      best = std::move(c);
    }
  }
  return best;
}

ConditionedMeans ConditionedObjective(const SegmentWind& wind, const Conditioning& c) {
  double su[2] = {0.0, 0.0}, sv[2] = {0.0, 0.0};
  std::size_t n[2] = {0, 0};
  const std::size_t m = std::min(wind.size(), c.side.size());
  for (std::size_t i = 0; i < m; ++i) {
    const std::uint8_t s = c.side[i];
    if (s > 1 || !std::isfinite(wind.east[i]) || !std::isfinite(wind.north[i])) continue;
    su[s] += wind.east[i];
    sv[s] += wind.north[i];
    ++n[s];
  }
  ConditionedMeans out;
  if (n[0] == 0 || n[1] == 0) return {kNaN, kNaN};
  out.delta_u = su[1] / static_cast<double>(n[1]) - su[0] / static_cast<double>(n[0]);
  out.delta_v = sv[1] / static_cast<double>(n[1]) - sv[0] / static_cast<double>(n[0]);
  return out;
}

double ConditionedDifferenceStandardError(std::span<const double> x, const Conditioning& c,
                                          std::size_t min_batch) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = std::min(x.size(), c.side.size());
  // The sides' cycle: twice the mean run of one side.
  std::size_t runs = 0, counted = 0;
  std::uint8_t last = 2;
  for (std::size_t i = 0; i < n; ++i) {
    if (c.side[i] == 2) continue;
    ++counted;
    if (c.side[i] != last) ++runs, last = c.side[i];
  }
  if (runs < 2) return nan;
  const std::size_t cycle = 2 * counted / runs;
  const std::size_t batch = std::max(min_batch, 2 * cycle);
  std::vector<double> d;
  for (std::size_t start = 0; start + batch <= n; start += batch) {
    double sum[2] = {0.0, 0.0}, count[2] = {0.0, 0.0};
    for (std::size_t i = start; i < start + batch; ++i) {
      if (c.side[i] > 1 || !std::isfinite(x[i])) continue;
      sum[c.side[i]] += x[i];
      count[c.side[i]] += 1.0;
    }
    // Both sides well sampled (a tenth of the batch each).
    const double least = 0.1 * static_cast<double>(batch);
    if (count[0] < least || count[1] < least) continue;
    d.push_back(sum[1] / count[1] - sum[0] / count[0]);
  }
  if (d.size() < 4) return nan;
  double mean = 0.0;
  for (double v : d) mean += v;
  mean /= static_cast<double>(d.size());
  double ss = 0.0;
  for (double v : d) ss += (v - mean) * (v - mean);
  const double k = static_cast<double>(d.size());
  return std::sqrt(ss / (k - 1.0) / k);
}

double VarianceObjective(const SegmentWind& wind) {
  double s[2] = {0.0, 0.0}, s2[2] = {0.0, 0.0};
  std::size_t n = 0;
  for (std::size_t i = 0; i < wind.size(); ++i) {
    if (!std::isfinite(wind.east[i]) || !std::isfinite(wind.north[i])) continue;
    s[0] += wind.east[i];
    s[1] += wind.north[i];
    s2[0] += wind.east[i] * wind.east[i];
    s2[1] += wind.north[i] * wind.north[i];
    ++n;
  }
  if (n < 2) return kNaN;
  const double k = static_cast<double>(n);
  return (s2[0] - s[0] * s[0] / k + s2[1] - s[1] * s[1] / k) / k;
}

double MeanVertical(const SegmentWind& wind) {
  double s = 0.0;
  std::size_t n = 0;
  for (double w : wind.up) {
    if (!std::isfinite(w)) continue;
    s += w;
    ++n;
  }
  return n > 0 ? s / static_cast<double>(n) : kNaN;
}

std::size_t HighPassWindow(double rate_hz, double cutoff_hz) {
  // A triangular mean of two boxcars of L samples halves the power at about 0.32 fs / L.
  const double l = 0.32 * rate_hz / cutoff_hz;
  return std::max<std::size_t>(3, static_cast<std::size_t>(std::lround(l)) | 1U);
}

void HighPass(std::span<const double> x, std::size_t window, std::vector<double>& out) {
  // The optimisers call this thousands of times: keep the buffers (one set per thread).
  thread_local std::vector<double> once, twice;
  Boxcar(x, window, once);
  Boxcar(once, window, twice);
  out.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] - twice[i];
}

void FilterForDeltaT(std::span<const double> x, double rate_hz, double cutoff_hz,
                     std::vector<double>& out) {
  if (cutoff_hz > 0.0) {
    HighPass(x, HighPassWindow(rate_hz, cutoff_hz), out);
    return;
  }
  double s = 0.0;
  std::size_t n = 0;
  for (double v : x) {
    if (std::isfinite(v)) {
      s += v;
      ++n;
    }
  }
  const double mean = n > 0 ? s / static_cast<double>(n) : kNaN;
  out.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] - mean;
}

std::size_t FilterEdge(double rate_hz, double cutoff_hz) {
  return cutoff_hz > 0.0 ? HighPassWindow(rate_hz, cutoff_hz) : 0;
}

double HighPassVariance(const SegmentWind& wind, double rate_hz, double cutoff_hz,
                        HighPassScratch& scratch) {
  const std::size_t window = FilterEdge(rate_hz, cutoff_hz);
  FilterForDeltaT(wind.east, rate_hz, cutoff_hz, scratch.east);
  FilterForDeltaT(wind.north, rate_hz, cutoff_hz, scratch.north);
  double s[2] = {0.0, 0.0}, s2[2] = {0.0, 0.0};
  std::size_t n = 0;
  for (std::size_t i = window; i + window < wind.size(); ++i) {
    const double e = scratch.east[i], nn = scratch.north[i];
    if (!std::isfinite(e) || !std::isfinite(nn)) continue;
    s[0] += e;
    s[1] += nn;
    s2[0] += e * e;
    s2[1] += nn * nn;
    ++n;
  }
  if (n < 2) return kNaN;
  const double k = static_cast<double>(n);
  return (s2[0] - s[0] * s[0] / k + s2[1] - s[1] * s[1] / k) / k;
}

}  // namespace probecal::bias
