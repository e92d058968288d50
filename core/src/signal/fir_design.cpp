#include "probecal/core/signal/fir_design.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "text.hpp"

namespace probecal::signal {
namespace {

using detail::Str;

// Modified Bessel function of the first kind, order 0 (power series; converges for all x).
double BesselI0(double x) {
  const double q = 0.25 * x * x;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 500; ++k) {
    term *= q / (static_cast<double>(k) * static_cast<double>(k));
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return sum;
}

double KaiserBeta(double attenuation_db) {
  const double a = attenuation_db;
  if (a > 50.0) return 0.1102 * (a - 8.7);
  if (a >= 21.0) return 0.5842 * std::pow(a - 21.0, 0.4) + 0.07886 * (a - 21.0);
  return 0.0;
}

std::vector<double> KaiserLowPassTaps(int taps, double beta, double cutoff_hz, double fs) {
  std::vector<double> h(static_cast<std::size_t>(taps));
  const int m = taps / 2;
  const double fc = cutoff_hz / fs;  // cycles per sample
  const double i0_beta = BesselI0(beta);
  double sum = 0.0;
  for (int n = 0; n < taps; ++n) {
    const double k = n - m;
    const double sinc =
        k == 0 ? 2.0 * fc : std::sin(2.0 * std::numbers::pi * fc * k) / (std::numbers::pi * k);
    const double r = m == 0 ? 0.0 : k / m;
    const double window = BesselI0(beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / i0_beta;
    h[static_cast<std::size_t>(n)] = sinc * window;
    sum += h[static_cast<std::size_t>(n)];
  }
  for (double& v : h) v /= sum;
  return h;
}

// Worst stopband gain and passband deviation on a grid of 16 points per 1/taps of the rate.
void Measure(FirDesign& d, const LowPassSpec& spec) {
  const double fs = spec.sample_rate_hz;
  const double step = fs / (16.0 * static_cast<double>(d.taps.size()));
  double worst_stop = 0.0, worst_pass = 0.0;
  for (double f = spec.stopband_edge_hz;; f += step) {
    f = std::min(f, 0.5 * fs);
    worst_stop = std::max(worst_stop, std::abs(FirAmplitude(d.taps, f, fs)));
    if (f >= 0.5 * fs) break;
  }
  for (double f = 0.0;; f += step) {
    f = std::min(f, spec.passband_edge_hz);
    const double a = std::abs(FirAmplitude(d.taps, f, fs));
    worst_pass = std::max(worst_pass, std::abs(20.0 * std::log10(a)));
    if (f >= spec.passband_edge_hz) break;
  }
  d.achieved_attenuation_db = worst_stop > 0.0 ? -20.0 * std::log10(worst_stop) : 400.0;
  d.passband_ripple_db = worst_pass;
}

}  // namespace

Status LowPassSpec::Validate() const {
  const auto fail = [](std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, "low-pass design: " + what);
  };
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz)) {
    return fail(Str("sample rate must be > 0 (got ", sample_rate_hz, ")"));
  }
  if (!(passband_edge_hz > 0.0) || !(stopband_edge_hz > passband_edge_hz) ||
      !(stopband_edge_hz <= 0.5 * sample_rate_hz)) {
    return fail(Str("need 0 < passband edge (", passband_edge_hz, " Hz) < stopband edge (",
                    stopband_edge_hz, " Hz) <= Nyquist (", 0.5 * sample_rate_hz, " Hz)"));
  }
  if (!(attenuation_db >= 10.0 && attenuation_db <= 200.0)) {
    return fail(Str("attenuation must be in [10, 200] dB (got ", attenuation_db, ")"));
  }
  if (max_taps < 3 || max_taps > 1 << 20) {
    return fail(Str("max_taps must be in [3, 1048576] (got ", max_taps, ")"));
  }
  return {};
}

double FirAmplitude(const std::vector<double>& taps, double frequency_hz, double sample_rate_hz) {
  const std::size_t m = taps.size() / 2;
  const double w = 2.0 * std::numbers::pi * frequency_hz / sample_rate_hz;
  // cos(k w) by the Chebyshev recurrence.
  const double c1 = std::cos(w);
  double c_prev = 1.0, c_k = c1;
  double a = taps[m];
  for (std::size_t k = 1; k <= m; ++k) {
    a += 2.0 * taps[m + k] * c_k;
    const double c_next = 2.0 * c1 * c_k - c_prev;
    c_prev = c_k;
    c_k = c_next;
  }
  return a;
}

Result<FirDesign> DesignKaiserLowPass(const LowPassSpec& spec) {
  if (auto s = spec.Validate(); !s) return std::unexpected(s.error());
  const double fs = spec.sample_rate_hz;
  const double transition =
      2.0 * std::numbers::pi * (spec.stopband_edge_hz - spec.passband_edge_hz) / fs;
  const double order = std::ceil((spec.attenuation_db - 7.95) / (2.285 * transition));
  int taps = static_cast<int>(std::max(2.0, order)) + 1;
  if (taps % 2 == 0) ++taps;
  FirDesign d;
  d.beta = KaiserBeta(spec.attenuation_db);
  d.cutoff_hz = 0.5 * (spec.passband_edge_hz + spec.stopband_edge_hz);
  for (;;) {
    if (taps > spec.max_taps) {
      return MakeError(ErrorCode::kInvalidArgument,
                       Str("low-pass design: ", spec.attenuation_db, " dB with a ",
                           spec.stopband_edge_hz - spec.passband_edge_hz, " Hz transition at ", fs,
                           " Hz needs more than max_taps = ", spec.max_taps, " taps"));
    }
    d.taps = KaiserLowPassTaps(taps, d.beta, d.cutoff_hz, fs);
    Measure(d, spec);
    if (d.achieved_attenuation_db >= spec.attenuation_db) return d;
    taps += std::max(2, (taps / 100) * 2);  // keeps odd; ~2 % per step on long filters
  }
}

}  // namespace probecal::signal
