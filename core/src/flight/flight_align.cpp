// Clock offsets and resampling onto the output time base (flight_process.hpp, AlignFlight).
//
// Offsets: stream time + offset = reference (autopilot) time. A correlated stream is resampled
// onto the reference grid shifted by a guess (UTC when both sides know it, a given guess_s, or
// "the two started together"), and the cross-correlation lag l (signal late by l) gives
// offset = guess - l. The signals are ones that do not repeat on an orbit: probe airspeed
// against the autopilot's airspeed, INS vertical velocity against the GPS vertical velocity.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "flight_internal.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/signal/decimation.hpp"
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

// Correlates `signal` (on its own clock) against `reference` (reference clock).
Result<ClockOffset> Correlate(std::string stream, std::string what, std::span<const double> ref_t,
                              std::span<const double> ref_x, double ref_gap_s,
                              std::span<const double> sig_t, std::span<const double> sig_x,
                              double sig_gap_s, std::optional<double> guess,
                              const AlignmentOptions& a, double dt) {
  if (ref_t.size() < 4 || sig_t.size() < 4) {
    return MakeError(ErrorCode::kInvalidArgument,
                     stream + ": too few samples to correlate " + what);
  }
  const double ref_start = ref_t.front(), ref_end = ref_t.back();
  double max_lag = a.max_lag_s;
  if (!guess) {  // no idea: assume both started together and search the whole record
    guess = ref_start - sig_t.front();
    max_lag = std::max(ref_end - ref_start, sig_t.back() - sig_t.front());
  }
  const std::vector<double> grid = UniformGrid(ref_start, ref_end, dt);
  auto r = Cubic(ref_t, ref_x, grid, ref_gap_s);
  if (!r) return std::unexpected(r.error());
  std::vector<double> shifted(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) shifted[i] = grid[i] - *guess;
  auto s = Cubic(sig_t, sig_x, shifted, sig_gap_s);
  if (!s) return std::unexpected(s.error());
  signal::LagOptions lo;
  lo.max_lag_s = std::min(max_lag, 0.45 * (ref_end - ref_start));
  lo.min_correlation = a.min_correlation;
  lo.max_ambiguity = a.max_ambiguity;
  lo.min_overlap_fraction = 0.3;
  // No pre-filter: the Pearson coefficient already removes the means, and both the running-mean
  // band-pass and the first difference moved the peak of smooth airspeed ramps by about one
  // output sample (5 ms) in the synthetic flights.
  lo.pre_filter = signal::LagPreFilter::kNone;
  // Keep the span where both are defined (the masked correlation is only needed for gaps).
  std::size_t first = 0, last = grid.size();
  while (first < last && !(std::isfinite((*r)[first]) && std::isfinite((*s)[first]))) ++first;
  while (last > first && !(std::isfinite((*r)[last - 1]) && std::isfinite((*s)[last - 1]))) --last;
  if (last - first < 16) {
    return MakeError(ErrorCode::kInvalidArgument,
                     stream + ": the records do not overlap under the guessed offset (" + what +
                         "); give alignment." + stream + ".guess_s");
  }
  const std::span<const double> rs(r->data() + first, last - first);
  const std::span<const double> ss(s->data() + first, last - first);
  lo.max_lag_s = std::min(lo.max_lag_s, 0.45 * static_cast<double>(last - first) * dt);
  auto lag = signal::EstimateLag(rs, ss, dt, lo);
  if (!lag) {
    Error e = lag.error();
    e.message = stream + ": clock offset from " + what + ": " + e.message;
    return std::unexpected(e);
  }
  // Refine on the signal itself: the Pearson coefficient of the reference against the signal
  // resampled at grid - guess + lag, maximised by golden section within one sample of the peak.
  const auto pearson = [&](double l) {
    std::vector<double> t(last - first);
    for (std::size_t i = first; i < last; ++i) t[i - first] = grid[i] - *guess + l;
    auto y = Cubic(sig_t, sig_x, t, sig_gap_s);
    if (!y) return -2.0;
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double ra = rs[i], rb = (*y)[i];
      if (!std::isfinite(ra) || !std::isfinite(rb)) continue;
      sa += ra, sb += rb, saa += ra * ra, sbb += rb * rb, sab += ra * rb, n += 1;
    }
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
    return n > 4 && va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : -2.0;
  };
  double lo_l = lag->lag_s - dt, hi_l = lag->lag_s + dt;
  constexpr double kGolden = 0.6180339887498949;
  double x1 = hi_l - kGolden * (hi_l - lo_l), x2 = lo_l + kGolden * (hi_l - lo_l);
  double f1 = pearson(x1), f2 = pearson(x2);
  for (int it = 0; it < 40 && hi_l - lo_l > 1e-7; ++it) {
    if (f1 > f2) {
      hi_l = x2, x2 = x1, f2 = f1;
      x1 = hi_l - kGolden * (hi_l - lo_l), f1 = pearson(x1);
    } else {
      lo_l = x1, x1 = x2, f1 = f2;
      x2 = lo_l + kGolden * (hi_l - lo_l), f2 = pearson(x2);
    }
  }
  lag->lag_s = 0.5 * (lo_l + hi_l);
  lag->peak_correlation = std::max(f1, f2);
  ClockOffset c;
  c.stream = std::move(stream);
  c.method = "correlate";
  c.signals = std::move(what);
  c.lag_s = lag->lag_s;
  c.offset_s = *guess - lag->lag_s;
  c.peak_correlation = lag->peak_correlation;
  c.second_peak_correlation = lag->second_peak_correlation;
  c.second_peak_lag_s = lag->second_peak_lag_s;
  return c;
}

double Median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNaN;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// UTC of the INS time stamps through its GPS time, as an offset to the reference clock.
std::optional<double> InsUtcOffset(const InsSeries& ins, double utc_minus_ref) {
  if (ins.gps_time_s.size() != ins.size() || ins.size() == 0) return std::nullopt;
  std::vector<double> d(ins.size());
  for (std::size_t i = 0; i < ins.size(); ++i) {
    d[i] = GpsToUnix(ins.gps_time_s[i]) - utc_minus_ref - ins.time_s[i];
  }
  const double m = Median(std::move(d));
  if (!std::isfinite(m)) return std::nullopt;
  return m;
}

Result<ClockOffset> AlignIns(const FlightConfig& config, const FlightStreams& s,
                             std::optional<double> utc_minus_ref, double dt) {
  const StreamAlignment& how = config.alignment.ins;
  std::optional<double> utc_offset;
  if (utc_minus_ref) utc_offset = InsUtcOffset(s.ins, *utc_minus_ref);
  if (how.method == StreamAlignment::Method::kFixed) {
    return ClockOffset{"ins", "fixed", "", how.offset_s, 0, 0, 0, 0};
  }
  if (how.method == StreamAlignment::Method::kUtc) {
    if (!utc_offset) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "ins: method utc needs INS GPS time and an autopilot GPS fix");
    }
    return ClockOffset{"ins", "utc", "INS GPS time", *utc_offset, 0, 0, 0, 0};
  }
  const AutopilotGps& gps = s.autopilot.gps;
  const std::optional<double> guess = how.guess_s ? how.guess_s : utc_offset;
  auto c = Correlate("ins", "INS vertical velocity vs autopilot GPS vertical velocity", gps.time_s,
                     gps.vd, 2.0, s.ins.time_s, s.ins.vd, 0.5, guess, config.alignment, dt);
  if (how.method == StreamAlignment::Method::kCorrelate || !utc_offset) return c;
  // auto with GPS time on both sides: the INS's own GPS time stamps tie it to UTC to well under
  // a millisecond, better than a correlation against 5 Hz GPS velocities can; the correlation
  // stays in the report as a check (a flight without vertical motion has nothing to correlate,
  // and that is no error then).
  ClockOffset u{"ins", "utc", "INS GPS time", *utc_offset, 0, 0, 0, 0};
  if (c) {
    u.signals += "; check: " + c->signals + " gives " + std::to_string(c->offset_s - *utc_offset) +
                 " s from it";
    u.peak_correlation = c->peak_correlation;
    u.second_peak_correlation = c->second_peak_correlation;
    u.second_peak_lag_s = c->second_peak_lag_s;
    u.lag_s = c->offset_s - *utc_offset;
  } else {
    u.signals += "; no correlation check (" + c.error().message + ")";
  }
  return u;
}

}  // namespace

Result<AlignedFlight> AlignFlight(const FlightConfig& config, const FlightStreams& s,
                                  const ProbeCalibration& calibration,
                                  const ProgressCallback& progress) {
  AlignedFlight out;
  out.output_rate_hz = config.output_rate_hz;
  const double dt = 1.0 / config.output_rate_hz;
  const AutopilotSeries& ap = s.autopilot;
  const std::optional<double> utc = UtcMinusBoot(ap);
  out.utc_minus_reference_s = utc.value_or(0.0);

  // 1. INS.
  auto ins = AlignIns(config, s, utc, dt);
  if (!ins) return std::unexpected(ins.error());
  out.offsets.push_back(*ins);
  if (!ReportProgress(progress, 0.2, "aligning the probe")) {
    return MakeError(ErrorCode::kCancelled, "cancelled");
  }

  // 2. Probe pressures: anti-aliased onto a uniform grid of the DAQ clock at twice the output
  // rate (kept for later time shifts), then the probe airspeed for the correlation.
  const ProbeDaqSeries& daq = s.probe;
  if (daq.size() < 16) return MakeError(ErrorCode::kInvalidArgument, "probe_daq: too few samples");
  auto interval = signal::MedianSampleInterval(daq.time_s);
  if (!interval) return std::unexpected(interval.error());
  signal::DecimationOptions dec;
  dec.input_rate_hz = 1.0 / *interval;
  dec.output_rate_hz = config.output_rate_hz;
  const double probe_dt = 0.5 * dt;
  out.probe_t0_s = std::ceil(daq.time_s.front() / probe_dt) * probe_dt;
  const std::vector<double> probe_grid = UniformGrid(out.probe_t0_s, daq.time_s.back(), probe_dt);
  const std::vector<double>* holes_in[] = {&daq.centre, &daq.right, &daq.left,
                                           &daq.down,   &daq.up,    &daq.reference_pa};
  std::vector<double>* holes_out[] = {&out.centre, &out.right, &out.left,
                                      &out.down,   &out.up,    &out.reference_pa};
  // Above the grid rate: anti-aliased; at or below it: interpolated only.
  std::optional<signal::AntiAliasResampler> resampler;
  if (dec.input_rate_hz > 2.0 * config.output_rate_hz * 1.01) {
    auto r = signal::AntiAliasResampler::Create(dec);
    if (!r) return std::unexpected(r.error());
    resampler = std::move(*r);
  }
  for (int h = 0; h < 6; ++h) {
    if (holes_in[h]->size() != daq.size()) continue;  // the optional reference
    if (resampler) {
      holes_out[h]->resize(probe_grid.size());
      if (auto ok = resampler->Apply(daq.time_s, *holes_in[h], probe_grid, *holes_out[h]); !ok) {
        return std::unexpected(ok.error());
      }
    } else {
      auto r = Cubic(daq.time_s, *holes_in[h], probe_grid, 0.1);
      if (!r) return std::unexpected(r.error());
      *holes_out[h] = std::move(*r);
    }
  }
  const StreamAlignment& how = config.alignment.probe_daq;
  ClockOffset probe{"probe_daq", "fixed", "", how.offset_s, 0, 0, 0, 0};
  if (how.method == StreamAlignment::Method::kUtc) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "alignment.probe_daq: the probe DAQ has no UTC time; use auto or fixed");
  }
  if (how.method != StreamAlignment::Method::kFixed) {
    if (ap.airspeed.time_s.size() < 4) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "probe_daq: the autopilot log has no airspeed to align the probe with; "
                       "set alignment.probe_daq.method to fixed with offset_s");
    }
    auto speed = ProbeAirspeed(out, probe_grid, calibration);
    if (!speed) return std::unexpected(speed.error());
    auto c = Correlate("probe_daq", "probe airspeed vs autopilot airspeed (ARSP)",
                       ap.airspeed.time_s, ap.airspeed.airspeed_mps, 1.0, probe_grid, *speed, 0.1,
                       how.guess_s, config.alignment, dt);
    if (!c) return std::unexpected(c.error());
    probe = *c;
  }
  out.offsets.push_back(probe);
  if (!ReportProgress(progress, 0.6, "resampling")) {
    return MakeError(ErrorCode::kCancelled, "cancelled");
  }

  // 3. The output grid: where INS, probe and autopilot overlap.
  double start =
      std::max(s.ins.time_s.front() + ins->offset_s, probe_grid.front() + probe.offset_s);
  double end = std::min(s.ins.time_s.back() + ins->offset_s, probe_grid.back() + probe.offset_s);
  if (!ap.gps.time_s.empty()) {
    start = std::max(start, ap.gps.time_s.front());
    end = std::min(end, ap.gps.time_s.back());
  }
  if (config.time_window_s) {
    start = std::max(start, (*config.time_window_s)[0]);
    end = std::min(end, (*config.time_window_s)[1]);
  }
  start = std::ceil(start / dt) * dt;
  out.time_s = UniformGrid(start, end, dt);
  if (out.time_s.size() < 2) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "the probe, INS and autopilot records do not overlap in time");
  }
  if (auto ok = ResampleIns(s.ins, ins->offset_s, out); !ok) return std::unexpected(ok.error());

  // 4. PTU through UTC.
  const std::size_t n = out.size();
  out.pressure_pa.assign(n, kNaN);
  out.temperature_k.assign(n, kNaN);
  out.relative_humidity_pct.assign(n, kNaN);
  if (s.ptu && s.ptu->size() >= 2) {
    if (!utc) {
      out.offsets.push_back(
          {"ptu", "none", "no autopilot GPS fix: PTU not used", kNaN, 0, 0, 0, 0});
    } else {
      const double offset = config.alignment.ptu.method == StreamAlignment::Method::kFixed
                                ? config.alignment.ptu.offset_s
                                : -*utc;
      out.offsets.push_back(
          {"ptu", config.alignment.ptu.method == StreamAlignment::Method::kFixed ? "fixed" : "utc",
           "PTU GPS time", offset, 0, 0, 0, 0});
      if (auto ok = ResamplePtu(*s.ptu, offset, out); !ok) return std::unexpected(ok.error());
    }
  }
  ReportProgress(progress, 1.0, "aligned");
  return out;
}

}  // namespace probecal::flight
