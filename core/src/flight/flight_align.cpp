// Clock offsets and resampling onto the output time base (flight_process.hpp, AlignFlight).
//
// Clocks: reference = stream + offset + drift (stream - centre) (ClockOffset). The autopilot's
// boot clock is tied to UTC along the upper envelope of its GPS records (EstimateUtcTie); the INS
// through its own GPS time and that tie, checked against the GPS velocities (or, without GPS
// time, by the velocities: FitVelocityTie); the probe DAQ by its airspeed against the
// autopilot's, modelling the reference's read-period mean and first-order lag
// (FitReferenceResponse); the PTU through UTC (clock_ties.cpp).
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

}  // namespace

Result<AlignedFlight> AlignFlight(const FlightConfig& config, const FlightStreams& s,
                                  const ProbeCalibration& calibration,
                                  const ProgressCallback& progress) {
  AlignedFlight out;
  out.output_rate_hz = config.output_rate_hz;
  const double dt = 1.0 / config.output_rate_hz;
  const AutopilotSeries& ap = s.autopilot;
  const std::optional<UtcTie> tie = TieAutopilotToUtc(ap, config.alignment);
  if (tie) {
    out.utc = {tie->line.offset_s, tie->line.drift_ppm, tie->line.centre_s};
    out.utc_minus_reference_s = tie->line.offset_s;
    out.utc_uncertainty_s = tie->line.offset_sigma_s;
  }

  // 1. INS.
  auto ins = AlignIns(config, s, tie, dt, out.warnings);
  if (!ins) return std::unexpected(ins.error());
  out.offsets.push_back(*ins);
  if (!ReportProgress(progress, 0.2, "aligning the probe")) {
    return MakeError(ErrorCode::kCancelled, "cancelled");
  }

  // 2. Probe pressures: anti-aliased onto a uniform grid of the DAQ clock at twice the output
  // rate (kept for later time shifts), then the probe airspeed for the correlation.
  const ProbeDaqSeries& daq = s.probe;
  const std::string daq_file = config.probe_daq.file.string();
  if (daq.size() < 16) {
    return std::unexpected(Error{
        ErrorCode::kInvalidArgument,
        "probe_daq: " + std::to_string(daq.size()) + " samples are too few to align (16 at least)",
        daq_file, 0, -1});
  }
  // Five flat channels (all zero, a disconnected scanner) carry no signal to tie a clock to;
  // say so rather than "the records do not overlap" (issue 17).
  const auto varies = [](const std::vector<double>& v) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double x : v) {
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    }
    return hi > lo;
  };
  if (!varies(daq.centre) && !varies(daq.right) && !varies(daq.left) && !varies(daq.down) &&
      !varies(daq.up)) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                 "probe_daq: the five hole pressures are flat (constant or missing "
                                 "over the whole file): no signal to align or to fly on",
                                 daq_file, 0, -1});
  }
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
  std::vector<std::span<const double>> channels_in;
  std::vector<std::span<double>> channels_out;
  for (int h = 0; h < 6; ++h) {
    if (holes_in[h]->size() != daq.size()) continue;  // the optional reference
    if (resampler) {
      holes_out[h]->resize(probe_grid.size());
      channels_in.emplace_back(*holes_in[h]);
      channels_out.emplace_back(*holes_out[h]);
    } else {
      auto r = Cubic(daq.time_s, *holes_in[h], probe_grid, 0.1);
      if (!r) return std::unexpected(r.error());
      *holes_out[h] = std::move(*r);
    }
  }
  if (resampler) {
    if (auto ok = resampler->ApplyChannels(daq.time_s, channels_in, probe_grid, channels_out);
        !ok) {
      return std::unexpected(ok.error());
    }
  }
  const StreamAlignment& how = config.alignment.probe_daq;
  ClockOffset probe = ClockOffset::Fixed("probe_daq", how.offset_s, how.drift_ppm.value_or(0.0));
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
    auto c = AlignProbe(config, s, *ins, {out.probe_t0_s, probe_dt, *speed}, dt, out.warnings);
    if (!c) return std::unexpected(c.error());
    probe = *c;
  }
  out.offsets.push_back(probe);
  if (!ReportProgress(progress, 0.6, "resampling")) {
    return MakeError(ErrorCode::kCancelled, "cancelled");
  }

  // 3. The output grid: where INS, probe and autopilot overlap.
  double start =
      std::max(ins->ToReference(s.ins.time_s.front()), probe.ToReference(probe_grid.front()));
  double end =
      std::min(ins->ToReference(s.ins.time_s.back()), probe.ToReference(probe_grid.back()));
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
  if (auto ok = ResampleIns(s.ins, *ins, out); !ok) return std::unexpected(ok.error());

  // 4. PTU through UTC: its clock is UTC, the reference = the tie's inverse.
  const std::size_t n = out.size();
  out.pressure_pa.assign(n, kNaN);
  out.temperature_k.assign(n, kNaN);
  out.relative_humidity_pct.assign(n, kNaN);
  if (s.ptu && s.ptu->size() >= 2) {
    if (!tie) {
      ClockOffset none = ClockOffset::Fixed("ptu", kNaN);
      none.method = "none";
      none.signals = "no autopilot GPS fix: PTU not used";
      out.offsets.push_back(none);
    } else {
      ClockOffset ptu = ClockOffset::Fixed("ptu", 0.0);
      if (config.alignment.ptu.method == StreamAlignment::Method::kFixed) {
        ptu.offset_s = config.alignment.ptu.offset_s;
        ptu.drift_ppm = config.alignment.ptu.drift_ppm.value_or(0.0);
      } else {
        // UTC u -> boot: u = b + o + k (b - c)  =>  b = (u - o + k c) / (1 + k).
        const double k = 1e-6 * out.utc.drift_ppm;
        ptu.method = "utc";
        ptu.centre_s = out.utc.Forward(out.utc.centre_s);
        ptu.offset_s = out.utc.centre_s - ptu.centre_s;
        ptu.drift_ppm = 1e6 * (1.0 / (1.0 + k) - 1.0);
        ptu.uncertainty_s = out.utc_uncertainty_s;
        ptu.drift_uncertainty_ppm = tie->line.drift_sigma_ppm;
      }
      ptu.signals = "PTU GPS time";
      out.offsets.push_back(ptu);
      if (auto ok = ResamplePtu(*s.ptu, ptu, out); !ok) return std::unexpected(ok.error());
    }
  }
  ReportProgress(progress, 1.0, "aligned");
  return out;
}

}  // namespace probecal::flight
