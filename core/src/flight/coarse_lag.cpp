// The coarse clock offset by cross-correlation (flight_internal.hpp, CoarseLag): the signals of a
// stream resampled onto the reference's uniform grid shifted by a guess, the lag of the
// correlation peak refined by Brent's method on the Pearson coefficient. Several
// signals (the three velocity axes) are laid end to end with gaps longer than the search so
// each correlates only with its own counterpart.
#include <algorithm>
#include <cmath>
#include <limits>

#include "flight_internal.hpp"
#include "probecal/core/minimize_scalar.hpp"
#include "probecal/core/signal/lag.hpp"
#include "probecal/core/signal/resample.hpp"

namespace probecal::flight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> UniformGrid(double start, double end, double dt) {
  std::vector<double> t;
  if (!(end > start)) return t;
  const auto n = static_cast<std::size_t>(std::floor((end - start) / dt + 1e-9)) + 1;
  t.resize(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = start + static_cast<double>(i) * dt;
  return t;
}

Result<std::vector<double>> Cubic(std::span<const double> t, std::span<const double> x,
                                  std::span<const double> at, double max_gap_s) {
  signal::ResampleOptions o;
  o.max_gap_s = max_gap_s;
  return signal::ResampleCubic(t, x, at, o);
}

}  // namespace

Result<ClockOffset> CoarseLag(std::string stream, std::string what, const CoarseSignals& in,
                              std::optional<double> guess, const AlignmentOptions& a, double dt) {
  if (in.ref_t.size() < 4 || in.sig_t.size() < 4 || in.ref_x.empty() ||
      in.ref_x.size() != in.sig_x.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     stream + ": too few samples to correlate " + what);
  }
  const double ref_start = in.ref_t.front(), ref_end = in.ref_t.back();
  double max_lag = a.max_lag_s;
  if (!guess) {  // no idea: assume both started together and search the whole record
    guess = ref_start - in.sig_t.front();
    max_lag = std::max(ref_end - ref_start, in.sig_t.back() - in.sig_t.front());
  }
  const std::vector<double> grid = UniformGrid(ref_start, ref_end, dt);
  std::vector<double> shifted(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) shifted[i] = grid[i] - *guess;
  // Per signal: reference and stream on the grid, trimmed to where both are defined.
  std::vector<double> r_all, s_all;
  std::vector<std::vector<double>> kept_t;  // per block: the grid times kept
  std::vector<std::size_t> block_start;
  const std::size_t blocks = in.ref_x.size();
  max_lag = std::min(max_lag, 0.45 * (ref_end - ref_start));
  const auto gap = static_cast<std::size_t>(std::ceil(max_lag / dt)) + 2;
  for (std::size_t b = 0; b < blocks; ++b) {
    auto r = Cubic(in.ref_t, in.ref_x[b], grid, in.ref_gap_s);
    if (!r) return std::unexpected(r.error());
    auto s = Cubic(in.sig_t, in.sig_x[b], shifted, in.sig_gap_s);
    if (!s) return std::unexpected(s.error());
    std::size_t first = 0, last = grid.size();
    while (first < last && !(std::isfinite((*r)[first]) && std::isfinite((*s)[first]))) ++first;
    while (last > first && !(std::isfinite((*r)[last - 1]) && std::isfinite((*s)[last - 1]))) {
      --last;
    }
    if (last - first < 16) {
      return MakeError(ErrorCode::kInvalidArgument,
                       stream + ": the records do not overlap under the guessed offset (" + what +
                           "); give alignment." + stream + ".guess_s");
    }
    if (b > 0) {
      r_all.insert(r_all.end(), gap, kNaN);
      s_all.insert(s_all.end(), gap, kNaN);
    }
    block_start.push_back(r_all.size());
    r_all.insert(r_all.end(), r->begin() + static_cast<std::ptrdiff_t>(first),
                 r->begin() + static_cast<std::ptrdiff_t>(last));
    s_all.insert(s_all.end(), s->begin() + static_cast<std::ptrdiff_t>(first),
                 s->begin() + static_cast<std::ptrdiff_t>(last));
    kept_t.emplace_back(grid.begin() + static_cast<std::ptrdiff_t>(first),
                        grid.begin() + static_cast<std::ptrdiff_t>(last));
  }
  std::size_t shortest = kept_t.front().size();
  for (const auto& k : kept_t) shortest = std::min(shortest, k.size());
  signal::LagOptions lo;
  lo.max_lag_s = std::min(max_lag, 0.45 * static_cast<double>(shortest) * dt);
  lo.min_correlation = a.min_correlation;
  lo.max_ambiguity = a.max_ambiguity;
  lo.min_overlap_fraction = 0.3 / static_cast<double>(blocks);
  // No pre-filter: the Pearson coefficient already removes the means, and both the running-mean
  // band-pass and the first difference moved the peak of smooth airspeed ramps by about one
  // output sample (5 ms) in the synthetic flights.
  lo.pre_filter = signal::LagPreFilter::kNone;
  auto lag = signal::EstimateLag(r_all, s_all, dt, lo);
  if (!lag) {
    Error e = lag.error();
    e.message = stream + ": clock offset from " + what + ": " + e.message;
    return std::unexpected(e);
  }
  // Refine on the signals themselves: the pooled Pearson coefficient of the reference against
  // the stream resampled at grid - guess + lag, maximised within one sample of the peak.
  const auto pearson = [&](double l) {
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, n = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
      std::vector<double> t(kept_t[b].size());
      for (std::size_t i = 0; i < t.size(); ++i) t[i] = kept_t[b][i] - *guess + l;
      auto y = Cubic(in.sig_t, in.sig_x[b], t, in.sig_gap_s);
      if (!y) return -2.0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        const double ra = r_all[block_start[b] + i], rb = (*y)[i];
        if (!std::isfinite(ra) || !std::isfinite(rb)) continue;
        sa += ra, sb += rb, saa += ra * ra, sbb += rb * rb, sab += ra * rb, n += 1;
      }
    }
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
    return n > 4 && va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : -2.0;
  };
  const double refined = numeric::BrentMinimum([&](double l) { return -pearson(l); },
                                               lag->lag_s - dt, lag->lag_s + dt, 1e-7);
  ClockOffset c;
  c.stream = std::move(stream);
  c.method = "correlate";
  c.signals = std::move(what);
  c.lag_s = refined;
  c.offset_s = *guess - c.lag_s;
  c.centre_s = 0.5 * (in.sig_t.front() + in.sig_t.back());
  c.peak_correlation = pearson(refined);
  c.second_peak_correlation = lag->second_peak_correlation;
  c.second_peak_lag_s = lag->second_peak_lag_s;
  return c;
}

}  // namespace probecal::flight
