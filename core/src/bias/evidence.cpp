// Orbit frequency and spectral peak drop (evidence.hpp).
#include "probecal/core/bias/evidence.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "probecal/core/signal/spectrum.hpp"

namespace probecal::bias {
namespace {

constexpr double kLapsPerSegment = 8.0;
constexpr double kMinLaps = 4.0;
constexpr double kHalfBand = 2.0;  // bins either side of the peak

std::string Format(const char* format, double a, double b = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

// x with NaN runs replaced by straight lines between their finite neighbours (ends held).
Result<std::vector<double>> Bridged(std::span<const double> x, const char* what) {
  std::vector<double> out(x.begin(), x.end());
  std::size_t finite = 0, last = out.size();
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(out[i])) continue;
    ++finite;
    if (last == out.size()) {
      for (std::size_t j = 0; j < i; ++j) out[j] = out[i];
    } else {
      for (std::size_t j = last + 1; j < i; ++j) {
        const double f = static_cast<double>(j - last) / static_cast<double>(i - last);
        out[j] = out[last] + f * (out[i] - out[last]);
      }
    }
    last = i;
  }
  if (finite < out.size() * 9 / 10) {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::string("orbit peak: the wind speed ") + what + " the correction is " +
                         Format("%.0f %% NaN", 100.0 - 100.0 * static_cast<double>(finite) /
                                                           static_cast<double>(out.size())));
  }
  if (last != out.size()) {
    for (std::size_t j = last + 1; j < out.size(); ++j) out[j] = out[last];
  }
  return out;
}

}  // namespace

Result<double> OrbitFrequencyFromHeading(std::span<const double> heading_deg, double rate_hz) {
  if (!(rate_hz > 0.0) || heading_deg.size() < 2) {
    return MakeError(ErrorCode::kInvalidArgument, "orbit frequency: empty heading series");
  }
  double turn = 0.0, previous = std::numeric_limits<double>::quiet_NaN();
  std::size_t finite = 0;
  for (double h : heading_deg) {
    if (!std::isfinite(h)) continue;
    ++finite;
    if (std::isfinite(previous)) turn += std::remainder(h - previous, 360.0);
    previous = h;
  }
  const double duration = static_cast<double>(heading_deg.size() - 1) / rate_hz;
  if (finite < heading_deg.size() / 2) {
    return MakeError(ErrorCode::kInvalidArgument, "orbit frequency: the heading is mostly NaN");
  }
  const double laps = std::abs(turn) / 360.0;
  if (laps < 2.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Format("orbit frequency: the heading turns %.1f laps in %.0f s (want >= 2): "
                            "not an orbit",
                            laps, duration));
  }
  return laps / duration;
}

Result<OrbitPeakDrop> MeasureOrbitPeakDrop(std::span<const double> speed_before,
                                           std::span<const double> speed_after,
                                           double orbit_frequency_hz, double rate_hz) {
  if (speed_before.size() != speed_after.size() || !(orbit_frequency_hz > 0.0) ||
      !(rate_hz > 2.0 * orbit_frequency_hz)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "orbit peak: series of different lengths or a bad frequency");
  }
  const double laps = static_cast<double>(speed_before.size()) / rate_hz * orbit_frequency_hz;
  if (laps < kMinLaps) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        Format("orbit peak: the series holds %.1f laps (want >= %.0f)", laps, kMinLaps));
  }
  signal::WelchOptions wo;
  wo.segment_length = std::min(
      speed_before.size(),
      static_cast<std::size_t>(std::lround(kLapsPerSegment / orbit_frequency_hz * rate_hz)));
  OrbitPeakDrop out;
  out.orbit_frequency_hz = orbit_frequency_hz;
  double power[2][2] = {};
  for (int which = 0; which < 2; ++which) {
    auto x = Bridged(which == 0 ? speed_before : speed_after, which == 0 ? "before" : "after");
    if (!x) return std::unexpected(x.error());
    auto s = signal::WelchPsd(*x, rate_hz, wo);
    if (!s) return std::unexpected(s.error());
    out.resolution_hz = s->resolution_hz;
    for (int h = 0; h < 2; ++h) {
      const double f = orbit_frequency_hz * (h + 1);
      const double half = kHalfBand * s->resolution_hz;
      auto p = signal::BandPower(*s, f - half, f + half);
      if (!p) return std::unexpected(p.error());
      power[which][h] = std::max(*p, 1e-30);
    }
  }
  out.before_db = 10.0 * std::log10(power[0][0]);
  out.after_db = 10.0 * std::log10(power[1][0]);
  out.drop_db = out.before_db - out.after_db;
  out.harmonic_drop_db = 10.0 * std::log10(power[0][1] / power[1][1]);
  return out;
}

}  // namespace probecal::bias
