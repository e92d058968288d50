#include "probecal/core/signal/decimation.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>

#include "fftw_plan.hpp"
#include "interval_locator.hpp"
#include "probecal/core/signal/resample.hpp"
#include "text.hpp"

namespace probecal::signal {
namespace {

using detail::FftwArray;
using detail::RealFft;
using detail::Str;
using Complex = std::complex<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGapFactor = 1.5;  // a step longer than 1.5 nominal intervals starts a new run
constexpr std::ptrdiff_t kStencilMargin = 2;  // filtered samples kept beyond each run end

// A gap-free stretch of input samples [begin, end) and where its filtered samples start in the
// filtered array (run index -2 .. len+1).
struct Run {
  std::size_t begin = 0, end = 0, offset = 0;
  bool filtered = false;
};

double CatmullRom(double p0, double p1, double p2, double p3, double u) {
  return 0.5 * (2.0 * p1 + u * ((p2 - p0) + u * ((2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) +
                                                 u * (3.0 * (p1 - p2) + p3 - p0))));
}

}  // namespace

Status DecimationOptions::Validate() const {
  const auto fail = [](std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, "decimation: " + what);
  };
  if (!(input_rate_hz >= 0.0) || !std::isfinite(input_rate_hz)) {
    return fail(Str("input_rate_hz must be >= 0 (got ", input_rate_hz, ")"));
  }
  if (!(output_rate_hz > 0.0) || !std::isfinite(output_rate_hz)) {
    return fail(Str("output_rate_hz must be > 0 (got ", output_rate_hz, ")"));
  }
  if (!(passband_edge_hz >= 0.0) || !(stopband_edge_hz >= 0.0)) {
    return fail("band edges must be >= 0 (0 selects the default)");
  }
  return {};
}

Result<LowPassSpec> DecimationOptions::Spec(double rate_hz) const {
  if (auto s = Validate(); !s) return std::unexpected(s.error());
  LowPassSpec spec;
  spec.sample_rate_hz = rate_hz;
  const double nyquist_out = 0.5 * output_rate_hz;
  spec.passband_edge_hz = passband_edge_hz > 0.0 ? passband_edge_hz : 0.8 * nyquist_out;
  spec.stopband_edge_hz = stopband_edge_hz > 0.0 ? stopband_edge_hz : nyquist_out;
  spec.attenuation_db = attenuation_db;
  spec.max_taps = max_taps;
  if (auto s = spec.Validate(); !s) return std::unexpected(s.error());
  return spec;
}

Result<double> MedianSampleInterval(std::span<const double> t) {
  if (t.size() < 2) {
    return MakeError(ErrorCode::kInvalidArgument, "need at least two samples for a sample rate");
  }
  std::vector<double> steps(t.size() - 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) steps[i] = t[i + 1] - t[i];
  auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  return *mid;
}

struct AntiAliasResampler::Impl {
  FirDesign design;
  double dt = 0.0;
  std::size_t half = 0;  // M = (taps - 1) / 2
  RealFft fft;
  FftwArray<Complex> response;  // FFT of the taps / L

  explicit Impl(RealFft f) : fft(std::move(f)) {}

  // Filters z (padded run, length nz) into y[q] for q in [M, nz - M): y[q] = sum h[k] z[q+M-k].
  void Filter(const std::vector<double>& z, std::vector<double>& y, FftwArray<double>& in,
              FftwArray<Complex>& spec, FftwArray<double>& out) const {
    const std::size_t L = fft.size(), taps = design.taps.size(), nz = z.size();
    const std::size_t step = L - (taps - 1);
    const double* hr = reinterpret_cast<const double*>(response.data());
    for (std::size_t s = 0; s + 2 * half < nz; s += step) {
      const std::size_t take = std::min(L, nz - s);
      std::copy_n(z.begin() + static_cast<std::ptrdiff_t>(s), take, in.data());
      std::fill(in.data() + take, in.data() + L, 0.0);
      fft.Forward(in.data(), spec.data());
      double* sr = reinterpret_cast<double*>(spec.data());
      for (std::size_t b = 0; b < fft.bins(); ++b) {  // complex product, written out to vectorise
        const double a = sr[2 * b], c = sr[2 * b + 1], d = hr[2 * b], e = hr[2 * b + 1];
        sr[2 * b] = a * d - c * e;
        sr[2 * b + 1] = a * e + c * d;
      }
      fft.Inverse(spec.data(), out.data());
      // Valid linear-convolution outputs n in [taps-1, L) are y[s + n - M].
      const std::size_t q_end = std::min(s + L - half, nz - half);
      for (std::size_t q = s + half; q < q_end; ++q) y[q] = out[q - s + half];
    }
  }
};

AntiAliasResampler::AntiAliasResampler() = default;
AntiAliasResampler::AntiAliasResampler(AntiAliasResampler&&) noexcept = default;
AntiAliasResampler& AntiAliasResampler::operator=(AntiAliasResampler&&) noexcept = default;
AntiAliasResampler::~AntiAliasResampler() = default;

const FirDesign& AntiAliasResampler::design() const { return impl_->design; }

Result<AntiAliasResampler> AntiAliasResampler::Create(const DecimationOptions& options) {
  if (!(options.input_rate_hz > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "decimation: input_rate_hz must be set (> 0)");
  }
  auto spec = options.Spec(options.input_rate_hz);
  if (!spec) return std::unexpected(spec.error());
  auto design = DesignKaiserLowPass(*spec);
  if (!design) return std::unexpected(design.error());
  const std::size_t taps = design->taps.size();
  std::size_t L = 1024;
  while (L < 16 * taps) L *= 2;
  auto fft = RealFft::Create(L);
  if (!fft) return std::unexpected(fft.error());

  AntiAliasResampler r;
  r.impl_ = std::make_unique<Impl>(std::move(*fft));
  Impl& m = *r.impl_;
  m.design = std::move(*design);
  m.dt = 1.0 / options.input_rate_hz;
  m.half = taps / 2;
  FftwArray<double> h(L);
  for (std::size_t k = 0; k < taps; ++k) h[k] = m.design.taps[k] / static_cast<double>(L);
  m.response = FftwArray<Complex>(m.fft.bins());
  m.fft.Forward(h.data(), m.response.data());
  return r;
}

Status AntiAliasResampler::Apply(std::span<const double> t_in, std::span<const double> x_in,
                                 std::span<const double> t_out, std::span<double> out) const {
  const std::span<const double> x[] = {x_in};
  const std::span<double> y[] = {out};
  return ApplyChannels(t_in, x, t_out, y);
}

Status AntiAliasResampler::ApplyChannels(std::span<const double> t_in,
                                         std::span<const std::span<const double>> x_in,
                                         std::span<const double> t_out,
                                         std::span<const std::span<double>> out) const {
  const Impl& m = *impl_;
  const std::size_t n = t_in.size();
  if (out.size() != x_in.size()) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        Str("decimation: ", x_in.size(), " input channels but ", out.size(), " outputs"));
  }
  for (std::size_t c = 0; c < x_in.size(); ++c) {
    if (x_in[c].size() != n) {
      return MakeError(ErrorCode::kInvalidArgument,
                       Str("decimation: ", n, " input times but ", x_in[c].size(), " values"));
    }
    if (out[c].size() != t_out.size()) {
      return MakeError(ErrorCode::kInvalidArgument, "decimation: output span and t_out differ");
    }
  }
  if (n < 2) return MakeError(ErrorCode::kInvalidArgument, "decimation: need two input samples");
  if (auto s = CheckIncreasingTimes(t_in, "t_in"); !s) return s;

  // Runs split at gaps; the sample rate must match the design.
  std::vector<Run> runs;
  std::size_t nominal_steps = 0, filtered_size = 0;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    const double step = i < n ? t_in[i] - t_in[i - 1] : 0.0;
    if (i < n && step > 0.5 * m.dt && step < kGapFactor * m.dt) ++nominal_steps;
    if (i == n || step >= kGapFactor * m.dt) {
      runs.push_back({begin, i, filtered_size, false});
      filtered_size += (i - begin) + 2 * kStencilMargin;
      begin = i;
    }
  }
  if (2 * nominal_steps < n - 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str("decimation: the sample interval of t_in does not match the filter's "
                         "input rate of ",
                         1.0 / m.dt, " Hz (only ", nominal_steps, " of ", n - 1,
                         " steps are within 0.5-1.5 intervals)"));
  }
  const std::size_t taps = m.design.taps.size();
  const std::size_t pad = m.half + kStencilMargin;
  for (Run& run : runs) {
    const std::size_t len = run.end - run.begin;
    run.filtered = len >= taps && len > pad;  // too short to filter: stays NaN
  }

  // Where each output time falls: the filtered sample before it and the fraction of the step
  // (found once for all channels; no stencil: -1).
  std::vector<std::ptrdiff_t> at(t_out.size(), -1);
  std::vector<double> frac(t_out.size(), 0.0);
  {
    detail::IntervalLocator locate(t_in);
    std::size_t r = 0;
    for (std::size_t i = 0; i < t_out.size(); ++i) {
      const std::ptrdiff_t js = locate.Find(t_out[i]);
      if (js < 0) continue;
      auto j = static_cast<std::size_t>(js);
      if (t_in[j + 1] - t_in[j] >= kGapFactor * m.dt) {  // inside a gap, or on the knot before it
        if (t_out[i] != t_in[j] || j == 0 || t_in[j] - t_in[j - 1] >= kGapFactor * m.dt) continue;
        --j;
      }
      if (j < runs[r].begin || j >= runs[r].end) {
        auto it = std::upper_bound(runs.begin(), runs.end(), j,
                                   [](std::size_t v, const Run& run) { return v < run.begin; });
        r = static_cast<std::size_t>(it - runs.begin()) - 1;
      }
      const Run& run = runs[r];
      if (!run.filtered) continue;
      at[i] = static_cast<std::ptrdiff_t>(run.offset + kStencilMargin + (j - run.begin));
      frac[i] = (t_out[i] - t_in[j]) / (t_in[j + 1] - t_in[j]);
    }
  }

  // Each channel: filter each run (odd reflection at both ends, NaN marked and zeroed) into the
  // filtered array, then evaluate at the output times. The work arrays serve every channel.
  std::vector<double> filtered(filtered_size, kNaN);
  std::vector<double> z, y;
  std::vector<std::uint32_t> bad_before;  // bad samples in z[0 .. q)
  FftwArray<double> in(m.fft.size()), block_out(m.fft.size());
  FftwArray<Complex> spec(m.fft.bins());
  for (std::size_t c = 0; c < x_in.size(); ++c) {
    for (const Run& run : runs) {
      if (!run.filtered) continue;
      const std::size_t len = run.end - run.begin;
      const std::size_t nz = len + 2 * pad;
      z.resize(nz);
      y.resize(nz);
      bad_before.resize(nz + 1);
      const double* x = x_in[c].data() + run.begin;
      const double first = x[0], last = x[len - 1];
      for (std::size_t k = 0; k < len; ++k) z[pad + k] = x[k];
      for (std::size_t k = 0; k < pad; ++k) {
        z[pad - 1 - k] = 2.0 * first - x[k + 1];
        z[pad + len + k] = 2.0 * last - x[len - 2 - k];
      }
      bad_before[0] = 0;
      for (std::size_t q = 0; q < nz; ++q) {
        const bool bad = !std::isfinite(z[q]);
        bad_before[q + 1] = bad_before[q] + (bad ? 1U : 0U);
        if (bad) z[q] = 0.0;
      }
      m.Filter(z, y, in, spec, block_out);
      // Run index j (-2 .. len+1) is padded index q = pad + j, its window [q - M, q + M].
      for (std::size_t q = m.half; q < nz - m.half; ++q) {
        const bool bad = bad_before[q + m.half + 1] != bad_before[q - m.half];
        filtered[run.offset + (q - m.half)] = bad ? kNaN : y[q];
      }
    }
    const std::span<double> o = out[c];
    for (std::size_t i = 0; i < t_out.size(); ++i) {
      if (at[i] < 0) {
        o[i] = kNaN;
        continue;
      }
      const double* f = filtered.data() + at[i];
      o[i] = CatmullRom(f[-1], f[0], f[1], f[2], frac[i]);
    }
  }
  return {};
}

Result<std::vector<double>> AntiAliasResample(std::span<const double> t_in,
                                              std::span<const double> x_in,
                                              std::span<const double> t_out,
                                              const DecimationOptions& options, FirDesign* design) {
  if (auto s = options.Validate(); !s) return std::unexpected(s.error());
  DecimationOptions o = options;
  if (!(o.input_rate_hz > 0.0)) {
    if (auto s = CheckIncreasingTimes(t_in, "t_in"); !s) return std::unexpected(s.error());
    auto dt = MedianSampleInterval(t_in);
    if (!dt) return std::unexpected(dt.error());
    o.input_rate_hz = 1.0 / *dt;
  }
  auto resampler = AntiAliasResampler::Create(o);
  if (!resampler) return std::unexpected(resampler.error());
  std::vector<double> out(t_out.size());
  if (auto s = resampler->Apply(t_in, x_in, t_out, out); !s) return std::unexpected(s.error());
  if (design != nullptr) *design = resampler->design();
  return out;
}

}  // namespace probecal::signal
