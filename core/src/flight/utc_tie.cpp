// The autopilot's boot clock against UTC along the upper envelope of UTC - TimeUS
// (clock_estimation.hpp, EstimateUtcTie).
#include <algorithm>
#include <cmath>
#include <vector>

#include "probecal/core/flight/clock_estimation.hpp"

namespace probecal::flight {
namespace {

double MedianOf(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

void ApplyDriftPrior(LinearClockFit& fit, double prior_ppm) {
  const double s = fit.drift_sigma_ppm;
  if (!(prior_ppm > 0.0) || s == 0.0) return;
  if (!std::isfinite(s)) {
    fit.drift_ppm = 0.0;
    fit.drift_sigma_ppm = prior_ppm;
    return;
  }
  const double p2 = prior_ppm * prior_ppm, s2 = s * s;
  fit.drift_ppm *= p2 / (p2 + s2);
  fit.drift_sigma_ppm = std::sqrt(p2 * s2 / (p2 + s2));
}

Result<UtcTie> EstimateUtcTie(std::span<const double> boot_s, std::span<const double> utc_s,
                              std::span<const int> status, bool estimate_drift) {
  std::vector<double> b, d;
  const std::size_t n = std::min(boot_s.size(), utc_s.size());
  b.reserve(n);
  d.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool fix = i >= status.size() || status[i] >= 3;
    if (!fix || !std::isfinite(boot_s[i]) || !std::isfinite(utc_s[i])) continue;
    b.push_back(boot_s[i]);
    d.push_back(utc_s[i] - boot_s[i]);
  }
  if (b.size() < 3) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "UTC tie: fewer than 3 GPS records with a 3-D fix and a GPS time");
  }
  const auto count = static_cast<double>(b.size());
  // UTC - boot is about 1.5e9 s: sums of such numbers lose the microseconds, so everything is
  // relative to the first record.
  const double base = d.front();
  for (double& v : d) v -= base;
  double centre = 0.0, mean_d = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    centre += b[i];
    mean_d += d[i];
  }
  centre /= count;
  mean_d /= count;
  // A first line by least squares, to find the records stamped early by a glitch (far above it).
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    sxx += (b[i] - centre) * (b[i] - centre);
    sxy += (b[i] - centre) * (d[i] - mean_d);
  }
  const bool drift = estimate_drift && b.size() >= 30 && sxx > 0.0 && (b.back() - b.front()) > 10.0;
  double slope = drift ? sxy / sxx : 0.0;
  std::vector<double> e(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) e[i] = d[i] - mean_d - slope * (b[i] - centre);
  const double median = MedianOf(e);
  std::vector<double> dev(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) dev[i] = std::abs(e[i] - median);
  const double mad = std::max(MedianOf(dev), 1e-5);
  const double limit = median + 6.0 * mad;
  // The envelope: the top of each of a few consecutive chunks (the latency's lower edge), a line
  // through them, and its height raised by the expected shortfall of a chunk's top, range / n.
  const std::size_t chunks = drift ? std::clamp<std::size_t>(b.size() / 50, 3, 20) : 1;
  std::vector<double> top_b, top_d, shortfall;
  double bottom = 1e300;
  std::size_t kept = 0;
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t lo = c * b.size() / chunks, hi = (c + 1) * b.size() / chunks;
    double best = -1e300, at = 0.0, low = 1e300;
    std::size_t n_chunk = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      if (e[i] > limit) continue;
      ++n_chunk;
      low = std::min(low, e[i]);
      if (e[i] > best) {
        best = e[i];
        at = b[i];
      }
    }
    if (n_chunk < 2) continue;
    kept += n_chunk;
    bottom = std::min(bottom, low);
    top_b.push_back(at);
    top_d.push_back(best + slope * (at - centre));  // back to d - mean_d
    shortfall.push_back((best - low) / static_cast<double>(n_chunk));
  }
  if (top_b.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "UTC tie: no usable GPS records");
  }
  double height = 0.0, gap = 0.0;
  {
    const auto m = static_cast<double>(top_b.size());
    double cb = 0.0, cd = 0.0;
    for (std::size_t k = 0; k < top_b.size(); ++k) {
      cb += top_b[k];
      cd += top_d[k];
      gap += shortfall[k];
    }
    cb /= m;
    cd /= m;
    gap /= m;
    if (drift && top_b.size() >= 3) {
      double txx = 0.0, txy = 0.0;
      for (std::size_t k = 0; k < top_b.size(); ++k) {
        txx += (top_b[k] - cb) * (top_b[k] - cb);
        txy += (top_b[k] - cb) * (top_d[k] - cd);
      }
      if (txx > 0.0) slope = txy / txx;
    }
    height = cd + slope * (centre - cb) + gap;
  }
  // The scatter of the chunk tops about their line gives the uncertainty of its height.
  double scatter = 0.0;
  for (std::size_t k = 0; k < top_b.size(); ++k) {
    const double r = top_d[k] - (height - gap) - slope * (top_b[k] - centre);
    scatter += r * r;
  }
  const double dof = std::max(1.0, static_cast<double>(top_b.size()) - (drift ? 2.0 : 1.0));
  const double top_sigma = top_b.size() > 2 ? std::sqrt(scatter / dof) : gap;
  double median_latency = 0.0;
  {
    std::vector<double> late(e.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      late[i] = height - (d[i] - mean_d - slope * (b[i] - centre));
    }
    median_latency = MedianOf(late);
  }
  UtcTie out;
  out.line.offset_s = base + mean_d + height;
  out.line.drift_ppm = 1e6 * slope;
  out.line.centre_s = centre;
  out.line.samples = kept;
  out.line.offset_sigma_s =
      std::max(top_sigma / std::sqrt(static_cast<double>(top_b.size())), 0.5 * gap);
  double txx = 0.0;
  for (double v : top_b) txx += (v - centre) * (v - centre);
  out.line.drift_sigma_ppm = drift && txx > 0.0 ? 1e6 * top_sigma / std::sqrt(txx) : 0.0;
  out.median_latency_s = median_latency;
  out.max_latency_s = height - bottom;
  return out;
}

}  // namespace probecal::flight
