#include "probecal/core/signal/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>

#include "fftw_plan.hpp"
#include "text.hpp"

namespace probecal::signal {
namespace {

using detail::FftwArray;
using detail::RealFft;
using detail::Str;
using Complex = std::complex<double>;
constexpr std::size_t kMaxSegment = std::size_t{1} << 24;

// Removes the least-squares line (or mean) from x[0..n).
void RemoveTrend(double* x, std::size_t n, Detrend detrend) {
  if (detrend == Detrend::kNone) return;
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += x[i];
  mean /= static_cast<double>(n);
  double slope = 0.0;
  const double centre = 0.5 * static_cast<double>(n - 1);
  if (detrend == Detrend::kLinear) {
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double u = static_cast<double>(i) - centre;
      sxy += u * (x[i] - mean);
      sxx += u * u;
    }
    slope = sxx > 0.0 ? sxy / sxx : 0.0;
  }
  for (std::size_t i = 0; i < n; ++i) x[i] -= mean + slope * (static_cast<double>(i) - centre);
}

Status CheckBand(const Spectrum& s, double f_lo, double f_hi, const char* what) {
  if (!(f_lo <= f_hi) || !std::isfinite(f_lo) || !std::isfinite(f_hi)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str(what, ": need f_lo <= f_hi (got ", f_lo, ", ", f_hi, ")"));
  }
  if (s.frequency_hz.size() != s.density.size()) {
    return MakeError(ErrorCode::kInvalidArgument, Str(what, ": frequency and density differ"));
  }
  return {};
}

}  // namespace

Status WelchOptions::Validate() const {
  if (segment_length < 8 || segment_length > kMaxSegment) {
    return MakeError(ErrorCode::kInvalidArgument, Str("welch: segment_length must be in [8, ",
                                                      kMaxSegment, "] (got ", segment_length, ")"));
  }
  if (!(overlap_fraction >= 0.0 && overlap_fraction <= 0.95)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        Str("welch: overlap_fraction must be in [0, 0.95] (got ", overlap_fraction, ")"));
  }
  return {};
}

Result<Spectrum> WelchPsd(std::span<const double> x, double sample_rate_hz,
                          const WelchOptions& options) {
  if (auto s = options.Validate(); !s) return std::unexpected(s.error());
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str("welch: sample rate must be > 0 (got ", sample_rate_hz, ")"));
  }
  const std::size_t n = options.segment_length;
  if (x.size() < n) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str("welch: ", x.size(), " samples are fewer than one segment (", n, ")"));
  }
  const auto overlap = static_cast<std::size_t>(std::round(options.overlap_fraction * n));
  const std::size_t step = std::max<std::size_t>(1, n - std::min(overlap, n - 1));
  auto fft = RealFft::Create(n);
  if (!fft) return std::unexpected(fft.error());

  std::vector<double> window(n);
  double window_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {  // periodic Hann: the 50 % overlap sums to a constant
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                     static_cast<double>(n));
    window_power += window[i] * window[i];
  }
  // Running count of non-finite samples, to skip segments holding one.
  std::vector<std::size_t> bad_before(x.size() + 1, 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    bad_before[i + 1] = bad_before[i] + (std::isfinite(x[i]) ? 0 : 1);
  }

  const std::size_t bins = fft->bins();
  FftwArray<double> segment(n);
  FftwArray<Complex> spectrum(bins);
  std::vector<double> sum(bins, 0.0);
  std::size_t used = 0;
  for (std::size_t start = 0; start + n <= x.size(); start += step) {
    if (bad_before[start + n] != bad_before[start]) continue;
    std::copy_n(x.begin() + static_cast<std::ptrdiff_t>(start), n, segment.data());
    RemoveTrend(segment.data(), n, options.detrend);
    for (std::size_t i = 0; i < n; ++i) segment[i] *= window[i];
    fft->Forward(segment.data(), spectrum.data());
    for (std::size_t k = 0; k < bins; ++k) sum[k] += std::norm(spectrum[k]);
    ++used;
  }
  if (used == 0) {
    return MakeError(ErrorCode::kInvalidArgument, "welch: every segment holds a non-finite sample");
  }
  Spectrum out;
  out.sample_rate_hz = sample_rate_hz;
  out.resolution_hz = sample_rate_hz / static_cast<double>(n);
  out.segments = used;
  out.frequency_hz.resize(bins);
  out.density.resize(bins);
  const double scale = 1.0 / (sample_rate_hz * window_power * static_cast<double>(used));
  for (std::size_t k = 0; k < bins; ++k) {
    const bool edge = k == 0 || (n % 2 == 0 && k == n / 2);  // DC and Nyquist appear once
    out.frequency_hz[k] = static_cast<double>(k) * out.resolution_hz;
    out.density[k] = (edge ? 1.0 : 2.0) * scale * sum[k];
  }
  return out;
}

Result<Spectrum> LogBinSpectrum(const Spectrum& spectrum, int bins_per_decade) {
  if (bins_per_decade < 1 || bins_per_decade > 1000) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        Str("log bins: bins_per_decade must be in [1, 1000] (got ", bins_per_decade, ")"));
  }
  if (auto s = CheckBand(spectrum, 0.0, 0.0, "log bins"); !s) return std::unexpected(s.error());
  struct Acc {
    double log_f = 0.0, density = 0.0;
    std::size_t count = 0;
  };
  std::map<long long, Acc> bins;
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    const double f = spectrum.frequency_hz[k], d = spectrum.density[k];
    if (!(f > 0.0) || !std::isfinite(f) || !std::isfinite(d)) continue;
    const double lf = std::log10(f);
    // A tiny tolerance so that frequencies on a decade edge (1, 10, 100 Hz) open their bin.
    Acc& a = bins[static_cast<long long>(std::floor(lf * bins_per_decade + 1e-9))];
    a.log_f += lf;
    a.density += d;
    ++a.count;
  }
  Spectrum out;
  out.sample_rate_hz = spectrum.sample_rate_hz;
  out.segments = spectrum.segments;
  for (const auto& [index, a] : bins) {
    const double m = static_cast<double>(a.count);
    out.frequency_hz.push_back(std::pow(10.0, a.log_f / m));
    out.density.push_back(a.density / m);
  }
  return out;
}

Result<SpectralPeak> DominantFrequency(const Spectrum& s, double f_lo, double f_hi) {
  if (auto st = CheckBand(s, f_lo, f_hi, "dominant frequency"); !st) {
    return std::unexpected(st.error());
  }
  std::size_t best = s.size();
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double f = s.frequency_hz[k];
    if (f < f_lo || f > f_hi || !std::isfinite(s.density[k])) continue;
    if (best == s.size() || s.density[k] > s.density[best]) best = k;
  }
  if (best == s.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str("dominant frequency: no bins in [", f_lo, ", ", f_hi, "] Hz"));
  }
  SpectralPeak p{s.frequency_hz[best], s.density[best]};
  if (best > 0 && best + 1 < s.size() && s.density[best - 1] > 0.0 && s.density[best + 1] > 0.0 &&
      s.density[best] > 0.0) {
    const double ym = std::log(s.density[best - 1]), y0 = std::log(s.density[best]),
                 yp = std::log(s.density[best + 1]);
    const double d = ym - 2.0 * y0 + yp;
    if (d < 0.0) {
      const double offset = std::clamp(0.5 * (ym - yp) / d, -0.5, 0.5);
      const double df = offset >= 0.0 ? s.frequency_hz[best + 1] - s.frequency_hz[best]
                                      : s.frequency_hz[best] - s.frequency_hz[best - 1];
      p.frequency_hz += offset * df;
    }
  }
  return p;
}

Result<double> BandPower(const Spectrum& s, double f_lo, double f_hi) {
  if (auto st = CheckBand(s, f_lo, f_hi, "band power"); !st) return std::unexpected(st.error());
  if (!(s.resolution_hz > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "band power: needs a periodogram with uniform bins (resolution_hz > 0)");
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.frequency_hz[k] >= f_lo && s.frequency_hz[k] <= f_hi) sum += s.density[k];
  }
  return sum * s.resolution_hz;
}

Result<SpectralSlope> FitSpectralSlope(const Spectrum& s, double f_lo, double f_hi) {
  if (auto st = CheckBand(s, f_lo, f_hi, "spectral slope"); !st) {
    return std::unexpected(st.error());
  }
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
  std::size_t m = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double f = s.frequency_hz[k], d = s.density[k];
    if (!(f >= f_lo && f <= f_hi && f > 0.0 && d > 0.0) || !std::isfinite(d)) continue;
    const double x = std::log10(f), y = std::log10(d);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
    ++m;
  }
  const double nm = static_cast<double>(m);
  const double vxx = sxx - sx * sx / nm, vxy = sxy - sx * sy / nm, vyy = syy - sy * sy / nm;
  if (m < 3 || !(vxx > 0.0)) {
    return MakeError(ErrorCode::kNumerical,
                     Str("spectral slope: only ", m, " usable bins in [", f_lo, ", ", f_hi,
                         "] Hz (need 3 at distinct frequencies)"));
  }
  SpectralSlope r;
  r.slope = vxy / vxx;
  r.intercept_log10 = (sy - r.slope * sx) / nm;
  r.r_squared = vyy > 0.0 ? vxy * vxy / (vxx * vyy) : 1.0;
  r.points = m;
  return r;
}

}  // namespace probecal::signal
