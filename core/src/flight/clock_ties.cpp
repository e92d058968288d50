// The clock of each stream against the reference (flight_internal.hpp): the autopilot's boot
// clock against UTC, the INS and the probe DAQ against the boot clock.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "flight_internal.hpp"
#include "probecal/core/text_format.hpp"

namespace probecal::flight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ClockOffset FromFit(std::string stream, std::string method, std::string signals,
                    const LinearClockFit& f) {
  ClockOffset c;
  c.stream = std::move(stream);
  c.method = std::move(method);
  c.signals = std::move(signals);
  c.offset_s = f.offset_s;
  c.drift_ppm = f.drift_ppm;
  c.centre_s = f.centre_s;
  c.uncertainty_s = f.offset_sigma_s;
  c.drift_uncertainty_ppm = f.drift_sigma_ppm;
  return c;
}

// INS time -> reference time through the INS's GPS time and the UTC tie: a line fitted to the
// packets (every k-th of them; the GPS time and the startup time come from one clock).
std::optional<ClockOffset> InsThroughUtc(const InsSeries& ins, const UtcTie& tie) {
  if (ins.gps_time_s.size() != ins.size() || ins.size() < 2) return std::nullopt;
  const std::size_t stride = std::max<std::size_t>(1, ins.size() / 20000);
  double st = 0.0, sb = 0.0;
  std::vector<double> t, b;
  const LinearClock line{tie.line.offset_s, tie.line.drift_ppm, tie.line.centre_s};
  for (std::size_t i = 0; i < ins.size(); i += stride) {
    if (!std::isfinite(ins.gps_time_s[i]) || !std::isfinite(ins.time_s[i])) continue;
    t.push_back(ins.time_s[i]);
    b.push_back(line.Inverse(GpsToUnix(ins.gps_time_s[i])));
    st += t.back();
    sb += b.back();
  }
  if (t.size() < 2) return std::nullopt;
  const auto n = static_cast<double>(t.size());
  const double ct = st / n, cb = sb / n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    sxx += (t[i] - ct) * (t[i] - ct);
    sxy += (t[i] - ct) * (b[i] - cb);
  }
  const double slope = sxx > 0.0 && t.back() - t.front() > 10.0 ? sxy / sxx : 1.0;
  double r2 = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double r = b[i] - cb - slope * (t[i] - ct);
    r2 += r * r;
  }
  LinearClockFit f;
  f.offset_s = cb - ct;
  f.drift_ppm = 1e6 * (slope - 1.0);
  f.centre_s = ct;
  f.samples = t.size();
  // The tie's own uncertainty dominates; the packets' scatter about the line adds its part.
  f.offset_sigma_s = std::hypot(tie.line.offset_sigma_s, std::sqrt(r2 / n / n));
  f.drift_sigma_ppm = std::hypot(
      tie.line.drift_sigma_ppm, sxx > 0.0 ? 1e6 * std::sqrt(r2 / std::max(1.0, n - 2) / sxx) : 0.0);
  return FromFit("ins", "utc", "INS GPS time", f);
}

}  // namespace

double ClockOffset::UncertaintyAt(double stream_s) const {
  const double drift = std::isfinite(drift_uncertainty_ppm) ? drift_uncertainty_ppm : 0.0;
  return std::hypot(uncertainty_s, 1e-6 * drift * (stream_s - centre_s));
}

ClockOffset ClockOffset::Fixed(std::string stream, double offset_s, double drift_ppm) {
  ClockOffset c;
  c.stream = std::move(stream);
  c.method = "fixed";
  c.offset_s = offset_s;
  c.drift_ppm = drift_ppm;
  c.uncertainty_s = 0.0;
  c.drift_uncertainty_ppm = 0.0;
  return c;
}

const ClockOffset* FindOffset(const AlignedFlight& a, std::string_view stream) {
  for (const ClockOffset& c : a.offsets) {
    if (c.stream == stream) return &c;
  }
  return nullptr;
}

std::optional<UtcTie> TieAutopilotToUtc(const AutopilotSeries& ap, const AlignmentOptions& a) {
  auto tie = EstimateUtcTie(ap.gps.time_s, ap.gps.utc_s, ap.gps.status);
  if (!tie) {
    if (!ap.utc_minus_boot_s) return std::nullopt;
    UtcTie fallback;
    fallback.line.offset_s = *ap.utc_minus_boot_s;
    fallback.median_latency_s = fallback.max_latency_s = kNaN;
    return fallback;
  }
  tie->line.offset_s += a.gps_record_latency_s;
  return *tie;
}

std::vector<double> GpsFixTimes(const AutopilotGps& gps, const std::optional<UtcTie>& tie,
                                double record_latency_s) {
  std::vector<double> t(gps.time_s.size());
  const LinearClock line =
      tie ? LinearClock{tie->line.offset_s, tie->line.drift_ppm, tie->line.centre_s}
          : LinearClock{};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool utc = tie && i < gps.utc_s.size() && std::isfinite(gps.utc_s[i]) &&
                     (i >= gps.status.size() || gps.status[i] >= 3);
    t[i] = utc ? line.Inverse(gps.utc_s[i]) : gps.time_s[i] - record_latency_s;
  }
  // Keep the times increasing (a record without a fix between fixes may fall out of order).
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) t[i] = kNaN;
  }
  return t;
}

Result<ClockOffset> AlignIns(const FlightConfig& config, const FlightStreams& s,
                             const std::optional<UtcTie>& tie, double dt,
                             std::vector<std::string>& warnings) {
  const StreamAlignment& how = config.alignment.ins;
  if (how.method == StreamAlignment::Method::kFixed) {
    return ClockOffset::Fixed("ins", how.offset_s, how.drift_ppm.value_or(0.0));
  }
  std::optional<ClockOffset> utc = tie ? InsThroughUtc(s.ins, *tie) : std::nullopt;
  if (how.method == StreamAlignment::Method::kUtc) {
    if (!utc) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "ins: method utc needs INS GPS time and an autopilot GPS fix");
    }
    return *utc;
  }
  // The velocities: GPS fixes on the reference clock against the INS velocity.
  const AutopilotGps& gps = s.autopilot.gps;
  std::vector<double> fix = GpsFixTimes(gps, tie, config.alignment.gps_record_latency_s);
  std::vector<double> ft, fn, fe, fd;
  for (std::size_t i = 0; i < fix.size(); ++i) {
    if (!std::isfinite(fix[i]) || i >= gps.vn.size()) continue;
    ft.push_back(fix[i]);
    fn.push_back(gps.vn[i]);
    fe.push_back(gps.ve[i]);
    fd.push_back(gps.vd[i]);
  }
  const std::string what = "INS velocity vs autopilot GPS velocity (N, E, D at the fix times)";
  const auto velocity_tie = [&](double initial, double width) -> Result<ClockOffset> {
    auto f = FitVelocityTie(s.ins.time_s, s.ins.vn, s.ins.ve, s.ins.vd, ft, fn, fe, fd, initial,
                            width, how.drift_ppm);
    if (!f) return std::unexpected(f.error());
    ApplyDriftPrior(f->clock, config.alignment.clock_drift_prior_ppm);
    return FromFit("ins", "correlate", what, f->clock);
  };
  std::optional<double> guess = how.guess_s;
  if (!guess && utc) guess = utc->offset_s;
  if (how.method == StreamAlignment::Method::kAuto && utc) {
    // The INS's GPS time ties it to UTC better than a correlation with 5 Hz GPS velocities; the
    // velocity tie stays in the report as a check.
    auto check = velocity_tie(utc->offset_s, 0.5);
    if (check) {
      const double at = utc->centre_s;
      const double d = check->ToReference(at) - utc->ToReference(at);
      utc->signals = "INS GPS time; check: " + what +
                     FormatText(" gives %+.1f +- %.1f ms", 1e3 * d, 1e3 * check->uncertainty_s);
      utc->lag_s = d;
      const double combined = std::hypot(check->uncertainty_s, utc->uncertainty_s);
      if (std::abs(d) > 4.0 * combined + 0.005) {
        warnings.push_back(FormatText(
            "ins: the INS GPS time and the INS velocity disagree on the INS clock by %.1f ms "
            "(%.1f ms 1-sigma): a GPS record latency (alignment.gps_record_latency_s) or an "
            "INS time stamp problem",
            1e3 * d, 1e3 * combined));
      }
    } else {
      utc->signals = "INS GPS time; no velocity check (" + check.error().message + ")";
    }
    return *utc;
  }
  // Coarse: the three velocity axes correlated on a grid, then the velocity tie. On an orbit
  // one lap looks like the next: the correlation's two best peaks are both fitted, and the one
  // whose velocities match clearly better (residual 1.5 times smaller) wins; else it is an error.
  CoarseSignals in;
  in.ref_t = ft;
  in.ref_x = {fn, fe, fd};
  in.ref_gap_s = 2.0;
  in.sig_t = s.ins.time_s;
  in.sig_x = {s.ins.vn, s.ins.ve, s.ins.vd};
  in.sig_gap_s = 0.5;
  AlignmentOptions loose = config.alignment;
  loose.max_ambiguity = 1.0;
  auto coarse = CoarseLag("ins", what, in, guess, loose, std::max(dt, 0.02));
  if (!coarse) return std::unexpected(coarse.error());
  const auto fit = [&](double initial) {
    auto f = FitVelocityTie(s.ins.time_s, s.ins.vn, s.ins.ve, s.ins.vd, ft, fn, fe, fd, initial,
                            0.25, how.drift_ppm);
    if (f) ApplyDriftPrior(f->clock, config.alignment.clock_drift_prior_ppm);
    return f;
  };
  auto best = fit(coarse->offset_s);
  if (!best) return std::unexpected(best.error());
  std::string resolved;
  const bool ambiguous =
      coarse->second_peak_correlation > config.alignment.max_ambiguity * coarse->peak_correlation;
  if (ambiguous && std::isfinite(coarse->second_peak_lag_s)) {
    auto other = fit(coarse->offset_s + coarse->lag_s - coarse->second_peak_lag_s);
    if (other && other->residual_rms_mps < best->residual_rms_mps) std::swap(*best, *other);
    if (other && !(other->residual_rms_mps >= 1.5 * best->residual_rms_mps)) {
      return MakeError(
          ErrorCode::kNumerical,
          FormatText(
              "ins: clock offset from the velocities: ambiguous: offsets %.3f s and %.3f s fit "
              "the GPS velocities nearly as well (residuals %.3f and %.3f m/s; a lap of the "
              "orbit looks like the next); give alignment.ins.guess_s",
              best->clock.offset_s, other->clock.offset_s, best->residual_rms_mps,
              other->residual_rms_mps));
    }
    if (other) {
      resolved = FormatText(
          "; of the correlation's two peaks, the one whose velocities fit "
          "(%.3f against %.3f m/s)",
          best->residual_rms_mps, other->residual_rms_mps);
    }
  }
  ClockOffset fine = FromFit("ins", "correlate", what + resolved, best->clock);
  fine.peak_correlation = coarse->peak_correlation;
  fine.second_peak_correlation = coarse->second_peak_correlation;
  fine.second_peak_lag_s = coarse->second_peak_lag_s;
  fine.lag_s = coarse->lag_s;
  if (fine.uncertainty_s > 0.005) {
    warnings.push_back(
        FormatText("ins: the clock offset from the velocities is uncertain by %.1f ms "
                   "(1 sigma); the INS packets carry no GPS time",
                   1e3 * fine.uncertainty_s));
  }
  return fine;
}

}  // namespace probecal::flight
