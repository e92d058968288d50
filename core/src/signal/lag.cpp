#include "probecal/core/signal/lag.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "fftw_plan.hpp"
#include "probecal/core/minimize_scalar.hpp"
#include "text.hpp"

namespace probecal::signal {
namespace {

using detail::FftwArray;
using detail::RealFft;
using detail::Str;
using Complex = std::complex<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Centred running mean over `window` samples of the finite values; NaN where x is NaN and within
// half a window of the ends (a truncated window would treat the two series differently).
std::vector<double> RunningMean(const std::vector<double>& x, std::size_t window) {
  const std::size_t n = x.size(), h = window / 2;
  std::vector<double> sum(n + 1, 0.0), count(n + 1, 0.0), out(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = std::isfinite(x[i]);
    sum[i + 1] = sum[i] + (ok ? x[i] : 0.0);
    count[i + 1] = count[i] + (ok ? 1.0 : 0.0);
  }
  for (std::size_t i = h; i + h < n; ++i) {  // truncated windows at the ends stay NaN
    if (!std::isfinite(x[i])) continue;
    out[i] = (sum[i + h + 1] - sum[i - h]) / (count[i + h + 1] - count[i - h]);
  }
  return out;
}

std::vector<double> PreFilter(std::span<const double> x, const LagOptions& o, double dt) {
  std::vector<double> y(x.begin(), x.end());
  if (o.pre_filter == LagPreFilter::kFirstDifference) {
    for (std::size_t i = 0; i + 1 < y.size(); ++i) y[i] = y[i + 1] - y[i];  // NaN propagates
    if (!y.empty()) y.pop_back();
  } else if (o.pre_filter == LagPreFilter::kBandPass) {
    const auto samples = [dt](double hz) {
      return static_cast<std::size_t>(std::max(1.0, std::round(1.0 / (hz * dt))));
    };
    if (o.band_low_hz > 0.0) {
      const auto trend = RunningMean(y, samples(o.band_low_hz));
      for (std::size_t i = 0; i < y.size(); ++i) y[i] -= trend[i];
    }
    if (o.band_high_hz > 0.0) y = RunningMean(y, samples(o.band_high_hz));
  }
  // Mean removal over the valid samples (conditioning of the sums below).
  double sum = 0.0;
  std::size_t count = 0;
  for (double v : y) {
    if (std::isfinite(v)) {
      sum += v;
      ++count;
    }
  }
  const double mean = count > 0 ? sum / static_cast<double>(count) : 0.0;
  for (double& v : y) v = std::isfinite(v) ? v - mean : kNaN;
  return y;
}

// The six sums of the masked Pearson coefficient at lags -K..K (index k + K).
// The cross spectrum conj(A) B of the (zero-filled) series is kept: it evaluates sum_i a[i] b[i+x]
// at fractional lags x exactly (band-limited interpolation over the whole padded length).
struct LagSums {
  std::vector<double> n, ab, a, aa, b, bb;
  std::vector<Complex> cross;
  std::size_t fft_length = 0;
  explicit LagSums(std::size_t lags) : n(lags), ab(lags), a(lags), aa(lags), b(lags), bb(lags) {}

  // sum_i a[i] b[i + x] for a real lag x (samples).
  [[nodiscard]] double CrossAt(double x) const {
    const double theta = 2.0 * std::numbers::pi * x / static_cast<double>(fft_length);
    const std::size_t last = cross.size() - 1;
    double sum = cross[0].real();
    Complex z = 1.0;
    const Complex w = std::polar(1.0, theta);
    for (std::size_t k = 1; k <= last; ++k) {
      // Exact phase every 1024 bins keeps the recurrence's rounding negligible.
      z = (k % 1024 == 0) ? std::polar(1.0, theta * static_cast<double>(k)) : z * w;
      const double weight = (k == last && fft_length % 2 == 0) ? 1.0 : 2.0;
      sum += weight * (cross[k] * z).real();
    }
    return sum / static_cast<double>(fft_length);
  }
};

// c[k] = sum_i x[i] y[i + k] for k in [-K, K], from spectra X and Y of length L.
void CorrelateInto(const RealFft& fft, const FftwArray<Complex>& x, const FftwArray<Complex>& y,
                   FftwArray<Complex>& scratch, FftwArray<double>& out, std::size_t K,
                   std::vector<double>& c, std::vector<Complex>* keep = nullptr) {
  for (std::size_t i = 0; i < fft.bins(); ++i) scratch[i] = std::conj(x[i]) * y[i];
  if (keep != nullptr) keep->assign(scratch.data(), scratch.data() + fft.bins());
  const double scale = 1.0 / static_cast<double>(fft.size());
  for (std::size_t i = 0; i < fft.bins(); ++i) scratch[i] *= scale;
  fft.Inverse(scratch.data(), out.data());
  const std::size_t L = fft.size();
  for (std::size_t j = 0; j <= 2 * K; ++j) {
    c[j] = j >= K ? out[j - K] : out[L - (K - j)];
  }
}

Status MaskedSums(const std::vector<double>& a, const std::vector<double>& b, std::size_t K,
                  LagSums& s) {
  auto fft = RealFft::Create(detail::FastFftSize(std::max(a.size(), b.size()) + K));
  if (!fft) return std::unexpected(fft.error());
  const std::size_t L = fft->size(), bins = fft->bins();
  FftwArray<double> buf(L);
  const auto transform = [&](const std::vector<double>& v, int power) {
    FftwArray<Complex> spectrum(bins);
    std::fill(buf.data(), buf.data() + L, 0.0);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const bool ok = std::isfinite(v[i]);
      buf[i] = !ok ? 0.0 : power == 0 ? 1.0 : power == 1 ? v[i] : v[i] * v[i];
    }
    fft->Forward(buf.data(), spectrum.data());
    return spectrum;
  };
  FftwArray<Complex> scratch(bins);
  const auto fa = transform(a, 1), fa2 = transform(a, 2), fma = transform(a, 0);
  {
    const auto fb = transform(b, 1);
    CorrelateInto(*fft, fa, fb, scratch, buf, K, s.ab, &s.cross);
    CorrelateInto(*fft, fma, fb, scratch, buf, K, s.b);
  }
  {
    const auto fb2 = transform(b, 2);
    CorrelateInto(*fft, fma, fb2, scratch, buf, K, s.bb);
  }
  const auto fmb = transform(b, 0);
  CorrelateInto(*fft, fma, fmb, scratch, buf, K, s.n);
  CorrelateInto(*fft, fa, fmb, scratch, buf, K, s.a);
  CorrelateInto(*fft, fa2, fmb, scratch, buf, K, s.aa);
  for (double& v : s.n) v = std::round(v);
  s.fft_length = L;
  return {};
}

// Without NaN: one FFT correlation; the other sums from running sums over the overlap.
Status FullSums(const std::vector<double>& a, const std::vector<double>& b, std::size_t K,
                LagSums& s) {
  auto fft = RealFft::Create(detail::FastFftSize(std::max(a.size(), b.size()) + K));
  if (!fft) return std::unexpected(fft.error());
  const std::size_t L = fft->size(), bins = fft->bins();
  FftwArray<double> buf(L);
  FftwArray<Complex> fa(bins), fb(bins), scratch(bins);
  std::copy(a.begin(), a.end(), buf.data());
  fft->Forward(buf.data(), fa.data());
  std::fill(buf.data(), buf.data() + L, 0.0);
  std::copy(b.begin(), b.end(), buf.data());
  fft->Forward(buf.data(), fb.data());
  CorrelateInto(*fft, fa, fb, scratch, buf, K, s.ab, &s.cross);

  const auto prefix = [](const std::vector<double>& v, int power) {
    std::vector<double> p(v.size() + 1, 0.0);
    for (std::size_t i = 0; i < v.size(); ++i) p[i + 1] = p[i] + (power == 1 ? v[i] : v[i] * v[i]);
    return p;
  };
  const auto pa = prefix(a, 1), paa = prefix(a, 2), pb = prefix(b, 1), pbb = prefix(b, 2);
  const auto na = static_cast<std::ptrdiff_t>(a.size()), nb = static_cast<std::ptrdiff_t>(b.size());
  for (std::size_t j = 0; j <= 2 * K; ++j) {
    const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(j) - static_cast<std::ptrdiff_t>(K);
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, -k), hi = std::min(na, nb - k);
    if (hi <= lo) {
      s.n[j] = 0.0;
      continue;
    }
    s.n[j] = static_cast<double>(hi - lo);
    s.a[j] = pa[hi] - pa[lo];
    s.aa[j] = paa[hi] - paa[lo];
    s.b[j] = pb[hi + k] - pb[lo + k];
    s.bb[j] = pbb[hi + k] - pbb[lo + k];
  }
  s.fft_length = L;
  return {};
}

// Pearson coefficient at fractional lag index tau (index into the lag arrays): the cross term
// exactly, the overlap sums (smooth in the lag) linearly interpolated.
double RhoAt(const LagSums& s, std::size_t K, double tau) {
  const auto j = static_cast<std::size_t>(std::floor(tau));
  const std::size_t j1 = std::min(j + 1, s.n.size() - 1);
  const double f = tau - static_cast<double>(j);
  const auto lerp = [&](const std::vector<double>& v) { return v[j] + f * (v[j1] - v[j]); };
  const double n = lerp(s.n), a = lerp(s.a), aa = lerp(s.aa), b = lerp(s.b), bb = lerp(s.bb);
  const double ab = s.CrossAt(tau - static_cast<double>(K));
  return (ab - a * b / n) / std::sqrt((aa - a * a / n) * (bb - b * b / n));
}

double ParabolicOffset(double ym, double y0, double yp) {
  const double d = ym - 2.0 * y0 + yp;
  if (!(d < 0.0)) return 0.0;
  return std::clamp(0.5 * (ym - yp) / d, -0.5, 0.5);
}

}  // namespace

Status LagOptions::Validate() const {
  const auto fail = [](std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, "lag estimation: " + what);
  };
  if (!(max_lag_s > 0.0) || !std::isfinite(max_lag_s)) {
    return fail(Str("max_lag_s must be > 0 (got ", max_lag_s, ")"));
  }
  if (!(min_correlation >= -1.0 && min_correlation <= 1.0)) {
    return fail(Str("min_correlation must be in [-1, 1] (got ", min_correlation, ")"));
  }
  if (!(max_ambiguity > 0.0 && max_ambiguity <= 1.0)) {
    return fail(Str("max_ambiguity must be in (0, 1] (got ", max_ambiguity, ")"));
  }
  if (!(band_low_hz >= 0.0) || !(band_high_hz >= 0.0) ||
      (band_low_hz > 0.0 && band_high_hz > 0.0 && !(band_low_hz < band_high_hz))) {
    return fail(Str("need 0 <= band_low_hz < band_high_hz (got ", band_low_hz, ", ", band_high_hz,
                    "; 0 = stage off)"));
  }
  if (!(min_overlap_fraction > 0.0 && min_overlap_fraction <= 1.0)) {
    return fail(Str("min_overlap_fraction must be in (0, 1] (got ", min_overlap_fraction, ")"));
  }
  return {};
}

Result<LagEstimate> EstimateLag(std::span<const double> reference, std::span<const double> signal,
                                double sample_interval_s, const LagOptions& options) {
  if (auto s = options.Validate(); !s) return std::unexpected(s.error());
  const double dt = sample_interval_s;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str("lag estimation: sample interval must be > 0 (got ", dt, ")"));
  }
  if (reference.size() < 8 || signal.size() < 8) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "lag estimation: each series needs at least 8 samples");
  }
  const auto a = PreFilter(reference, options, dt);
  const auto b = PreFilter(signal, options, dt);
  const std::size_t longest = std::max(a.size(), b.size());
  const double max_lag_samples = std::floor(options.max_lag_s / dt);
  const std::size_t K =
      static_cast<std::size_t>(std::min(max_lag_samples, static_cast<double>(longest - 1)));
  if (K < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "lag estimation: max_lag_s is shorter than one sample");
  }
  const bool any_nan = std::ranges::any_of(a, [](double v) { return std::isnan(v); }) ||
                       std::ranges::any_of(b, [](double v) { return std::isnan(v); });
  LagSums s(2 * K + 1);
  if (auto st = any_nan ? MaskedSums(a, b, K, s) : FullSums(a, b, K, s); !st) {
    return std::unexpected(st.error());
  }

  const double min_pairs = std::max(
      4.0, options.min_overlap_fraction * static_cast<double>(std::min(a.size(), b.size())));
  std::vector<double> rho(2 * K + 1, kNaN);
  std::size_t best = 0;
  double best_rho = -2.0;
  for (std::size_t j = 0; j < rho.size(); ++j) {
    const double n = s.n[j];
    if (n < min_pairs) continue;
    const double va = s.aa[j] - s.a[j] * s.a[j] / n, vb = s.bb[j] - s.b[j] * s.b[j] / n;
    if (!(va > 1e-12 * s.aa[j]) || !(vb > 1e-12 * s.bb[j])) continue;
    rho[j] = (s.ab[j] - s.a[j] * s.b[j] / n) / std::sqrt(va * vb);
    if (rho[j] > best_rho) {
      best_rho = rho[j];
      best = j;
    }
  }
  if (best_rho < -1.5) {
    return MakeError(ErrorCode::kNumerical,
                     "lag estimation: no lag with enough valid, non-constant overlap");
  }
  if (best_rho < options.min_correlation) {  // before the edge test: noise peaks anywhere
    return MakeError(ErrorCode::kNumerical,
                     Str("lag estimation: peak correlation ", best_rho, " (at lag ",
                         (static_cast<double>(best) - static_cast<double>(K)) * dt,
                         " s) is below min_correlation ", options.min_correlation));
  }
  const std::size_t last = rho.size() - 1;
  const auto finite = [&](std::ptrdiff_t j) {
    return j >= 0 && j <= static_cast<std::ptrdiff_t>(last) &&
           std::isfinite(rho[static_cast<std::size_t>(j)]);
  };
  const auto ib = static_cast<std::ptrdiff_t>(best);
  if (!finite(ib - 1) || !finite(ib + 1)) {
    return MakeError(ErrorCode::kNumerical,
                     Str("lag estimation: the correlation peak (", best_rho, ") is at the ",
                         "edge of the searched lags (", (ib - static_cast<std::ptrdiff_t>(K)) * dt,
                         " s; max_lag_s ", options.max_lag_s, "): widen max_lag_s"));
  }

  // Sub-sample peak: golden-section search of the exactly interpolated coefficient on
  // [best - 1, best + 1].
  double tau = static_cast<double>(best) + ParabolicOffset(rho[best - 1], rho[best], rho[best + 1]);
  double peak = best_rho;
  {
    const double refined = numeric::GoldenSectionMinimum([&](double x) { return -RhoAt(s, K, x); },
                                                         static_cast<double>(best) - 1.0,
                                                         static_cast<double>(best) + 1.0, 1e-6);
    const double value = RhoAt(s, K, refined);
    if (std::isfinite(value) && value >= best_rho) {
      tau = refined;
      peak = value;
    }
  }

  // Main lobe: from the peak down below half its height, then on to the next local minimum.
  const double half = 0.5 * best_rho;
  std::ptrdiff_t left = ib, right = ib;
  while (finite(right + 1) && (rho[right + 1] <= rho[right] || rho[right + 1] > half)) ++right;
  while (finite(left - 1) && (rho[left - 1] <= rho[left] || rho[left - 1] > half)) --left;
  double second = kNaN, second_lag = kNaN;
  for (std::ptrdiff_t j = 0; j <= static_cast<std::ptrdiff_t>(last); ++j) {
    if ((j >= left && j <= right) || !finite(j)) continue;
    const double v = rho[static_cast<std::size_t>(j)];
    const bool up = !finite(j - 1) || v >= rho[static_cast<std::size_t>(j - 1)];
    const bool down = !finite(j + 1) || v > rho[static_cast<std::size_t>(j + 1)];
    if (up && down && !(v <= second)) {
      second = v;
      second_lag = static_cast<double>(j - static_cast<std::ptrdiff_t>(K)) * dt;
    }
  }

  LagEstimate e;
  e.lag_s = (tau - static_cast<double>(K)) * dt;
  e.peak_correlation = peak;
  e.second_peak_correlation = second;
  e.second_peak_lag_s = second_lag;
  e.samples_used = static_cast<std::size_t>(s.n[best]);
  if (peak < options.min_correlation) {
    return MakeError(ErrorCode::kNumerical,
                     Str("lag estimation: peak correlation ", peak, " (at lag ", e.lag_s,
                         " s) is below min_correlation ", options.min_correlation));
  }
  if (std::isfinite(second) && second > options.max_ambiguity * peak) {
    return MakeError(ErrorCode::kNumerical,
                     Str("lag estimation: ambiguous: second peak ", second, " at lag ", second_lag,
                         " s against the peak ", peak, " at lag ", e.lag_s, " s (ratio ",
                         second / peak, " > max_ambiguity ", options.max_ambiguity, ")"));
  }
  return e;
}

}  // namespace probecal::signal
