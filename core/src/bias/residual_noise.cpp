// The noise of the joint method's residual groups (joint.cpp): the high-passed horizontal wind
// (its rms inflated by its lag-one correlation), the mean vertical wind (overlapping batch means
// several integral times long, never below the short-lag floor), the conditioned differences of
// Eq. 14 (the smaller of the sides' batch errors in quadrature and the difference's own batches)
// or, for Eq. 15, the horizontal variance. Their inverses weight the residuals, so that the
// covariance (J^T J)^-1 means something.
#include <algorithm>
#include <cmath>
#include <limits>

#include "bias_internal.hpp"
#include "probecal/core/signal/correlation.hpp"

namespace probecal::bias::detail {
namespace {

constexpr double kBatchSeconds = 10.0;  // at least; longer where the wind stays correlated

// The integral time scale of x (s) over lags of about 0.25 s (the slow part matters here) up to a
// quarter of the record; 0 where it has none.
double IntegralTime(std::span<const double> x, double rate) {
  signal::IntegralTimeOptions o;
  o.lag_step = std::max<std::size_t>(1, static_cast<std::size_t>(rate / 4.0));
  o.max_lag = x.size() / 4;
  const double t = signal::IntegralTimeScale(x, rate, o);
  return std::isfinite(t) ? t : 0.0;
}

// Standard error of the mean of the time-ordered samples of x (where side == which) by
// overlapping batch means (Meketon & Schmeiser 1984): every window of `batch` consecutive samples
// counts, which has about 1.5 times the degrees of freedom of disjoint batches of the same length
// (in turbulence there are only a handful of those, and their scatter made the uncertainty of
// dtheta from <W> swing by a factor of two between flights).
double BatchStandardError(std::span<const double> x, const std::vector<std::uint8_t>* side,
                          int which, std::size_t batch) {
  std::vector<double> y;
  y.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if ((side != nullptr && (*side)[i] != which) || !std::isfinite(x[i])) continue;
    y.push_back(x[i]);
  }
  const std::size_t n = y.size();
  if (batch == 0 || n < 3 * batch) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(n);
  double window = 0.0;
  for (std::size_t i = 0; i < batch; ++i) window += y[i] - mean;
  double sum2 = 0.0;
  const double b = static_cast<double>(batch);
  for (std::size_t j = 0;; ++j) {
    sum2 += (window / b) * (window / b);
    if (j + batch >= n) break;
    window += y[j + batch] - y[j];
  }
  const double m = static_cast<double>(n - batch);
  return std::sqrt(b * sum2 / (m * (m + 1.0)));
}

// The standard error of the mean of x (where side == which) from its variance and integral time
// alone: sqrt(var * 2 T_int / T), T the time those samples span at `rate`.
double ShortLagStandardError(std::span<const double> x, const std::vector<std::uint8_t>* side,
                             int which, double integral_s, double rate) {
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if ((side != nullptr && (*side)[i] != which) || !std::isfinite(x[i])) continue;
    sum += x[i];
    sum2 += x[i] * x[i];
    ++n;
  }
  if (n < 2 || !(rate > 0.0)) return 0.0;
  const double mean = sum / static_cast<double>(n);
  const double var = std::max(0.0, sum2 / static_cast<double>(n) - mean * mean);
  const double span = static_cast<double>(n) / rate;
  return std::sqrt(var * std::min(1.0, 2.0 * std::max(integral_s, 1.0 / rate) / span));
}

}  // namespace

// The noise of each residual group at x.
ResidualWeights NoiseWeights(Evaluator& eval, const Vector5& x, bool conditioned) {
  const BiasProblem& hp = eval.ProblemFor(eval.dt_cutoff());
  SegmentWind w;
  ResidualWeights out;
  if (!hp.Evaluate(FromArray(x), w)) return out;
  const std::size_t window = FilterEdge(hp.rate_hz(), eval.dt_cutoff());
  const std::size_t stride = hp.stride() > 1 ? 1 : kHighPassStride;
  std::vector<double> he, hn;
  FilterForDeltaT(w.east, hp.rate_hz(), eval.dt_cutoff(), he);
  FilterForDeltaT(w.north, hp.rate_hz(), eval.dt_cutoff(), hn);
  double s2 = 0.0, lag = 0.0;
  std::size_t n = 0;
  for (std::size_t j = window + stride; j + window < w.size(); j += stride) {
    const double a = he[j], b = hn[j], pa = he[j - stride], pb = hn[j - stride];
    if (!std::isfinite(a + b + pa + pb)) continue;
    s2 += a * a + b * b;
    lag += a * pa + b * pb;
    ++n;
  }
  if (n > 10 && s2 > 0.0) {
    const double rho = std::clamp(lag / s2, 0.0, 0.99);
    const double inflation = (1.0 + rho) / (1.0 - rho);
    out.highpass = 1.0 / std::sqrt(s2 / (2.0 * static_cast<double>(n)) * inflation);
  }
  const BiasProblem& p = eval.coarse();
  if (!p.Evaluate(FromArray(x), w)) return out;
  // Batches several integral times long: in turbulence the air an orbit samples stays correlated
  // for tens of seconds (large eddies drift through the circle at the wind's speed), and 10 s
  // batches understated the uncertainty of the means (dtheta from <W> 2-3 sigma off).
  const double t_up = IntegralTime(w.up, p.rate_hz());
  const double t_east = IntegralTime(w.east, p.rate_hz());
  const double t_north = IntegralTime(w.north, p.rate_hz());
  const double integral = std::max(t_up, std::max(t_east, t_north));
  const double seconds = std::clamp(5.0 * integral, kBatchSeconds,
                                    std::max(kBatchSeconds, p.size() / p.rate_hz() / 8.0));
  const auto batch = static_cast<std::size_t>(seconds * p.rate_hz());
  // The batch estimate, never below what the series' own short-lag correlation implies
  // (variance x 2 T_int / T): with a handful of batches its scatter alone put dtheta's
  // uncertainty at 0.08 deg on one stepped flight where 0.2 was right, and a bias-free flight
  // got a dtheta of -0.24 deg "at 3 sigma".
  const auto standard_error = [&](const std::vector<double>& v,
                                  const std::vector<std::uint8_t>* side, int which,
                                  double integral_s) {
    const double se = BatchStandardError(v, side, which, batch);
    const double floor = ShortLagStandardError(v, side, which, integral_s, p.rate_hz());
    return std::isfinite(se) && side == nullptr ? std::max(se, floor) : se;
  };
  const auto inverse = [](double se) { return std::isfinite(se) && se > 1e-6 ? 1.0 / se : 1e6; };
  out.vertical = inverse(standard_error(w.up, nullptr, 0, t_up));
  if (conditioned) {
    const auto& side = eval.conditioning().side;
    // The smaller of two estimates of a conditioned difference's noise (issue 24): the two sides'
    // batch errors in quadrature, and the difference's own batches (each of two orbits: its "+"
    // mean minus its "-" mean). Air slower than an orbit, and a stepped flight's levels, move both
    // sides together and cancel in the second; the first counted them twice (a 2.1 deg dgamma
    // held "at 2.4 sigma" on a stepped flight, 0.3-0.5 m/s left in the wind). Where the air is
    // steady the two agree within their scatter (ten-odd batches: ~25 %).
    const auto pooled = [&](const std::vector<double>& v, double integral_s) {
      const double a = standard_error(v, &side, 1, integral_s);
      const double b = standard_error(v, &side, 0, integral_s);
      const double sides = std::sqrt(a * a + b * b);
      const double d = ConditionedDifferenceStandardError(v, eval.conditioning(), batch);
      return std::isfinite(d) && !(sides <= d) ? d : sides;
    };
    out.delta_u = inverse(pooled(w.east, t_east));
    out.delta_v = inverse(pooled(w.north, t_north));
  } else {
    const double v = VarianceObjective(w);
    out.variance = std::isfinite(v) && v > 0.0 ? 1.0 / std::sqrt(v) : 1.0;
  }
  return out;
}

}  // namespace probecal::bias::detail
