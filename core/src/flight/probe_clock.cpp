// The probe DAQ's clock (flight_internal.hpp, AlignProbe). Two independent ties:
//   - the autopilot airspeed (ARSP): a coarse correlation, then FitReferenceResponse with the
//     record's averaging and a first-order lag estimated; it sees the probe's clock wherever the
//     airspeed varies, but not a pure delay of the reference (a pitot behind the probe tip);
//   - the wind triangle (FitAirspeedTie): the probe's airspeed against the INS's tip ground
//     velocity minus a wind constant over windows; it needs no reference at all and ties the
//     probe to the INS (which is what the wind needs), but gusts are noise to it.
// Where both exist and agree within three combined standard deviations they are averaged with
// their inverse variances; where they disagree the more certain one is used and the other named.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "flight_internal.hpp"
#include "probecal/core/text_format.hpp"
#include "probecal/core/wind/wind.hpp"

namespace probecal::flight {
namespace {

ReferenceResponseOptions ResponseOptions(const FlightConfig& config) {
  const StreamAlignment& how = config.alignment.probe_daq;
  const ReferenceModel& m = how.reference;
  ReferenceResponseOptions ro;
  ReferenceModel::Average average = m.average;
  if (average == ReferenceModel::Average::kAuto) {
    average = config.autopilot.format == "dataflash" ? ReferenceModel::Average::kSincePreviousRecord
                                                     : ReferenceModel::Average::kNone;
  }
  ro.average = average == ReferenceModel::Average::kNone ? ReferenceAverage::kNone
               : average == ReferenceModel::Average::kFixed
                   ? ReferenceAverage::kFixed
                   : ReferenceAverage::kSincePreviousRecord;
  ro.average_s = m.average_s;
  ro.time_constant_s = m.time_constant_s;
  ro.max_time_constant_s = m.max_time_constant_s;
  ro.pitot_behind_probe_m = m.pitot_behind_probe_m;
  ro.drift_ppm = how.drift_ppm;
  ro.search_half_width_s = std::max(1.0, m.time_constant_s.value_or(m.max_time_constant_s) + 0.5);
  return ro;
}

// The probe tip's ground velocity from the INS (V + L_IB (omega x r)) on a uniform reference
// grid over the INS record.
struct TipVelocity {
  std::vector<double> t, n, e, d;
};
Result<TipVelocity> TipGroundVelocity(const FlightConfig& config, const InsSeries& ins,
                                      const ClockOffset& clock, double dt) {
  AlignedFlight grid;
  const double start = std::ceil(clock.ToReference(ins.time_s.front()) / dt) * dt;
  const double end = clock.ToReference(ins.time_s.back());
  if (!(end > start + 100.0 * dt)) {
    return MakeError(ErrorCode::kInvalidArgument, "ins: too short for the wind triangle");
  }
  const auto n = static_cast<std::size_t>((end - start) / dt) + 1;
  grid.time_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) grid.time_s[i] = start + static_cast<double>(i) * dt;
  if (auto ok = ResampleIns(ins, clock, grid); !ok) return std::unexpected(ok.error());
  const std::vector<double> zero(n, 0.0);
  wind::WindInputs in;
  in.vn = grid.vn;
  in.ve = grid.ve;
  in.vd = grid.vd;
  in.yaw_deg = grid.yaw_deg;
  in.pitch_deg = grid.pitch_deg;
  in.roll_deg = grid.roll_deg;
  in.p_rad_s = grid.p_rad_s;
  in.q_rad_s = grid.q_rad_s;
  in.r_rad_s = grid.r_rad_s;
  in.u = zero;
  in.v = zero;
  in.w = zero;
  in.lever_arm_m =
      Eigen::Vector3d(config.lever_arm_m[0], config.lever_arm_m[1], config.lever_arm_m[2]);
  wind::WindOutputs out;
  if (auto ok = wind::ComputeWind(in, out); !ok) return std::unexpected(ok.error());
  return TipVelocity{std::move(grid.time_s), std::move(out.north), std::move(out.east),
                     std::move(out.down)};
}

// An estimate moved to another centre (the drift's uncertainty grows with the distance).
OffsetEstimate AtCentre(const OffsetEstimate& e, double from, double to) {
  OffsetEstimate o = e;
  o.offset_s = e.offset_s + 1e-6 * e.drift_ppm * (to - from);
  const double ds = std::isfinite(e.drift_uncertainty_ppm) ? e.drift_uncertainty_ppm : 0.0;
  o.uncertainty_s = std::hypot(e.uncertainty_s, 1e-6 * ds * (to - from));
  return o;
}

}  // namespace

Result<ClockOffset> AlignProbe(const FlightConfig& config, const FlightStreams& s,
                               const ClockOffset& ins_clock, const ProbeSpeed& probe, double dt,
                               std::vector<std::string>& warnings) {
  const StreamAlignment& how = config.alignment.probe_daq;
  const AutopilotSeries& ap = s.autopilot;
  std::vector<double> grid(probe.speed.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid[i] = probe.t0 + static_cast<double>(i) * probe.grid_dt;
  }
  CoarseSignals in;
  in.ref_t = ap.airspeed.time_s;
  in.ref_x = {ap.airspeed.airspeed_mps};
  in.ref_gap_s = 1.0;
  in.sig_t = grid;
  in.sig_x = {probe.speed};
  in.sig_gap_s = 0.1;
  auto coarse = CoarseLag("probe_daq", "probe airspeed vs autopilot airspeed (ARSP)", in,
                          how.guess_s, config.alignment, dt);
  if (!coarse) return std::unexpected(coarse.error());
  const ReferenceResponseOptions ro = ResponseOptions(config);
  auto fit = FitReferenceResponse(probe.t0, probe.grid_dt, probe.speed, ap.airspeed.time_s,
                                  ap.airspeed.airspeed_mps, coarse->offset_s, ro);
  if (!fit) {
    Error e = fit.error();
    e.message = "probe_daq: " + e.message;
    return std::unexpected(e);
  }
  ClockOffset c;
  c.stream = "probe_daq";
  c.method = "correlate";
  c.centre_s = fit->clock.centre_s;
  c.lag_s = coarse->lag_s;
  c.peak_correlation = fit->correlation;
  c.second_peak_correlation = coarse->second_peak_correlation;
  c.second_peak_lag_s = coarse->second_peak_lag_s;
  c.reference_time_constant_s = fit->time_constant_s;
  c.reference_time_constant_uncertainty_s = fit->time_constant_sigma_s;
  c.reference_average_s = fit->average_s;
  ApplyDriftPrior(fit->clock, config.alignment.clock_drift_prior_ppm);
  const OffsetEstimate arsp{"autopilot airspeed",       fit->clock.offset_s,
                            fit->clock.offset_sigma_s,  fit->clock.drift_ppm,
                            fit->clock.drift_sigma_ppm, true};
  c.estimates.push_back(arsp);
  const char* averaged = ro.average == ReferenceAverage::kNone ? "no averaging"
                         : ro.average == ReferenceAverage::kFixed
                             ? "a fixed average"
                             : "the mean since the previous record";
  c.signals = std::string("probe airspeed vs autopilot airspeed (ARSP), modelled as ") + averaged +
              FormatText(" (%.3f s) after a first-order lag of %.3f s", fit->average_s,
                         fit->time_constant_s) +
              (fit->time_constant_estimated ? " (estimated)" : " (given)");
  if (fit->time_constant_at_bound) {
    warnings.push_back(FormatText(
        "probe_daq: the autopilot airspeed's first-order lag ran to its bound (%.2f s): its "
        "response is not a first-order lag, and its tie of the probe's clock may be biased",
        fit->time_constant_s));
  } else if (fit->time_constant_estimated && fit->time_constant_s > 0.02 &&
             fit->time_constant_s > 3.0 * fit->time_constant_sigma_s) {
    warnings.push_back(FormatText(
        "probe_daq: the autopilot airspeed lags the probe's by a first-order %.3f +- %.3f s "
        "(modelled; a plain correlation would be off by %.0f ms)",
        fit->time_constant_s, fit->time_constant_sigma_s,
        1e3 * (arsp.offset_s - coarse->offset_s)));
  }
  // The wind triangle against the INS, near the ARSP answer.
  std::optional<OffsetEstimate> triangle;
  if (how.wind_triangle) {
    auto tip = TipGroundVelocity(config, s.ins, ins_clock, dt);
    if (tip) {
      // Wide enough to find it where the autopilot airspeed is wrong (its sigma may not say so).
      const double width = std::clamp(5.0 * arsp.uncertainty_s + 0.05, 0.3, 1.0);
      auto k = FitAirspeedTie(probe.t0, probe.grid_dt, probe.speed, tip->t, tip->n, tip->e, tip->d,
                              arsp.offset_s, width, how.drift_ppm);
      if (k) ApplyDriftPrior(k->clock, config.alignment.clock_drift_prior_ppm);
      if (k && std::isfinite(k->clock.offset_sigma_s)) {
        triangle = AtCentre({"wind triangle", k->clock.offset_s, k->clock.offset_sigma_s,
                             k->clock.drift_ppm, k->clock.drift_sigma_ppm, true},
                            k->clock.centre_s, c.centre_s);
        // The triangle ties the probe to the INS, whose own tie adds: its offset's uncertainty at
        // the probe's centre (drift included) and its drift's.
        const double ins_at = ins_clock.ToStream(c.centre_s + triangle->offset_s);
        const double ins_sigma = ins_clock.UncertaintyAt(ins_at);
        triangle->uncertainty_s =
            std::hypot(triangle->uncertainty_s, std::isfinite(ins_sigma) ? ins_sigma : 0.0);
        if (std::isfinite(ins_clock.drift_uncertainty_ppm) &&
            triangle->drift_uncertainty_ppm > 0.0) {
          triangle->drift_uncertainty_ppm =
              std::hypot(triangle->drift_uncertainty_ppm, ins_clock.drift_uncertainty_ppm);
        }
        if (std::abs(triangle->offset_s - arsp.offset_s) > width * 0.98) triangle.reset();
      }
    }
  }
  OffsetEstimate chosen = arsp;
  if (triangle) {
    const double combined = std::hypot(arsp.uncertainty_s, triangle->uncertainty_s);
    const double d = triangle->offset_s - arsp.offset_s;
    if (std::abs(d) <= 3.0 * combined) {
      const double wa = 1.0 / (arsp.uncertainty_s * arsp.uncertainty_s);
      const double wk = 1.0 / (triangle->uncertainty_s * triangle->uncertainty_s);
      chosen.source = "both";
      chosen.offset_s = (wa * arsp.offset_s + wk * triangle->offset_s) / (wa + wk);
      chosen.uncertainty_s = 1.0 / std::sqrt(wa + wk);
      // Drifts: inverse variances (a given drift has sigma 0 in both and stays as it is).
      const double va = arsp.drift_uncertainty_ppm, vk = triangle->drift_uncertainty_ppm;
      if (va > 0.0 && vk > 0.0) {
        const double ua = std::isfinite(va) ? 1.0 / (va * va) : 0.0;
        const double uk = std::isfinite(vk) ? 1.0 / (vk * vk) : 0.0;
        if (ua + uk > 0.0) {
          chosen.drift_ppm = (ua * arsp.drift_ppm + uk * triangle->drift_ppm) / (ua + uk);
          chosen.drift_uncertainty_ppm = 1.0 / std::sqrt(ua + uk);
        }
      }
      c.signals += "; and probe airspeed vs the INS's wind triangle";
    } else {
      // They disagree: the wind needs the probe tied to the INS, so the triangle is used, with an
      // uncertainty that covers the disagreement (one of the two models does not hold).
      warnings.push_back(FormatText(
          "probe_daq: the autopilot airspeed and the INS's wind triangle disagree on the probe's "
          "clock by %.1f ms (%.1f combined sigma: a pitot away from the probe tip, a reference "
          "response that is not a first-order lag, or INS velocity errors); the wind triangle "
          "is used, its uncertainty widened to half the disagreement",
          1e3 * d, d / combined));
      chosen = *triangle;
      chosen.uncertainty_s = std::max(triangle->uncertainty_s, 0.5 * std::abs(d));
      c.estimates.front().used = false;
      c.signals = "probe airspeed vs the INS's wind triangle; " + c.signals + " (not used)";
    }
    c.estimates.push_back(*triangle);
  }
  c.offset_s = chosen.offset_s;
  c.uncertainty_s = chosen.uncertainty_s;
  c.drift_ppm = chosen.drift_ppm;
  c.drift_uncertainty_ppm = chosen.drift_uncertainty_ppm;
  if (c.uncertainty_s > 0.005) {
    warnings.push_back(FormatText(
        "probe_daq: the clock offset is uncertain by %.1f ms (1 sigma): the airspeed changes too "
        "little to pin it (fly airspeed changes, or give alignment.probe_daq.reference."
        "time_constant_s)",
        1e3 * c.uncertainty_s));
  }
  return c;
}

}  // namespace probecal::flight
