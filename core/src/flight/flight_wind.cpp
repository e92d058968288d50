// Calibration -> relative velocity -> wind on the aligned time base, and the whole pipeline
// (flight_process.hpp: ComputeFlightWind, ProcessFlight).
#include <chrono>
#include <cmath>
#include <limits>

#include "flight_internal.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/wind/wind.hpp"

namespace probecal::flight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Status ComputeProbeFlow(const AlignedFlight& a, const ProbeCalibration& calibration,
                        double delta_t_s, FlowSolution& flow, ApplySummary* summary) {
  if (!std::isfinite(delta_t_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: dt must be finite");
  }
  const std::size_t n = a.size();
  std::array<std::vector<double>, 6> holes;
  const ClockOffset* probe = FindOffset(a, "probe_daq");
  const ClockOffset none = ClockOffset::Fixed("probe_daq", 0.0);
  if (auto ok = ProbePressuresAt(a, probe != nullptr ? *probe : none, delta_t_s, holes); !ok) {
    return ok;
  }
  PressureSeries p;
  p.centre = holes[0];
  p.right = holes[1];
  p.left = holes[2];
  p.down = holes[3];
  p.up = holes[4];
  // The transducers' reference: the DAQ's own absolute reference when logged, else the ambient
  // static pressure of the PTU.
  if (holes[5].size() == n) {
    p.reference_pressure = holes[5];
  } else if (a.pressure_pa.size() == n) {
    p.reference_pressure = a.pressure_pa;
  }
  if (a.temperature_k.size() == n) p.temperature_k = a.temperature_k;
  if (a.relative_humidity_pct.size() == n) p.relative_humidity = a.relative_humidity_pct;
  return ApplyCalibrationInto(calibration, p, {}, flow, summary);
}

Result<WindComputation> ComputeFlightWind(const FlightConfig& config, const AlignedFlight& a,
                                          const ProbeCalibration& calibration,
                                          const BiasParameters& bias) {
  if (!(bias.zeta > 0.0) || !std::isfinite(bias.delta_t_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: zeta must be > 0 and dt finite");
  }
  const std::size_t n = a.size();
  WindComputation out;
  FlowSolution flow;
  if (auto ok = ComputeProbeFlow(a, calibration, bias.delta_t_s, flow, &out.apply); !ok) {
    return std::unexpected(ok.error());
  }
  // Q = zeta Q_m scales the speed by sqrt(zeta); the angles stay.
  const double k = std::sqrt(bias.zeta);
  std::vector<double> pitch(n), roll(n), yaw(n);
  for (std::size_t i = 0; i < n; ++i) {
    flow.u[i] *= k;
    flow.v[i] *= k;
    flow.w[i] *= k;
    flow.speed[i] *= k;
    pitch[i] = a.pitch_deg[i] + bias.delta_theta_deg;
    roll[i] = a.roll_deg[i] + bias.delta_phi_deg;
    yaw[i] = a.yaw_deg[i] + bias.delta_gamma_deg;
  }
  wind::WindInputs in;
  in.vn = a.vn;
  in.ve = a.ve;
  in.vd = a.vd;
  in.yaw_deg = yaw;
  in.pitch_deg = pitch;
  in.roll_deg = roll;
  in.p_rad_s = a.p_rad_s;
  in.q_rad_s = a.q_rad_s;
  in.r_rad_s = a.r_rad_s;
  in.u = flow.u;
  in.v = flow.v;
  in.w = flow.w;
  in.lever_arm_m =
      Eigen::Vector3d(config.lever_arm_m[0], config.lever_arm_m[1], config.lever_arm_m[2]);
  in.mounting.roll_deg = config.probe_mounting_deg[0];
  in.mounting.pitch_deg = config.probe_mounting_deg[1];
  in.mounting.yaw_deg = config.probe_mounting_deg[2];
  wind::WindOutputs w;
  if (auto ok = wind::ComputeWind(in, w); !ok) return std::unexpected(ok.error());

  WindSeries& ws = out.wind;
  ws.time_unix_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) ws.time_unix_s[i] = a.utc.Forward(a.time_s[i]);
  ws.lat_deg = a.lat_deg;
  ws.lon_deg = a.lon_deg;
  ws.altitude_m = a.alt_m;
  ws.eastward = std::move(w.eastward);
  ws.northward = std::move(w.northward);
  ws.upward = std::move(w.upward);
  ws.speed = std::move(w.speed);
  ws.from_direction_deg = std::move(w.from_direction_deg);
  ws.air_temperature_k = a.temperature_k;
  ws.relative_humidity_pct = a.relative_humidity_pct;
  ws.air_pressure_pa = a.pressure_pa;
  if (ws.air_pressure_pa.size() != n) ws.air_pressure_pa.assign(n, kNaN);
  ws.roll_deg = std::move(roll);
  ws.pitch_deg = std::move(pitch);
  ws.yaw_deg = std::move(yaw);
  ws.airspeed_mps = std::move(flow.speed);
  ws.alpha_deg = std::move(flow.alpha_deg);
  ws.beta_deg = std::move(flow.beta_deg);
  ws.flags = std::move(flow.flags);
  return out;
}

Result<FlightProduct> ProcessFlight(const FlightConfig& config, const ProbeCalibration& calibration,
                                    const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto stage = [&progress](double from, double to) -> ProgressCallback {
    if (!progress) return {};
    return [&progress, from, to](double f, std::string_view what) {
      return progress(from + (to - from) * f, what);
    };
  };
  FlightProduct product;
  const auto t0 = Clock::now();
  auto streams = LoadFlightStreams(config, stage(0.0, 0.5));
  if (!streams) return std::unexpected(streams.error());
  product.notes = streams->notes;
  const auto t1 = Clock::now();
  auto aligned = AlignFlight(config, *streams, calibration, stage(0.5, 0.85));
  if (!aligned) return std::unexpected(aligned.error());
  const auto t2 = Clock::now();
  if (!ReportProgress(progress, 0.85, "wind")) return MakeError(ErrorCode::kCancelled, "cancelled");
  auto wind = ComputeFlightWind(config, *aligned, calibration);
  if (!wind) return std::unexpected(wind.error());
  const auto t3 = Clock::now();
  ReportProgress(progress, 1.0, "done");
  product.result = std::move(*wind);
  product.aligned = std::move(*aligned);
  product.read_s = seconds(t0, t1);
  product.align_s = seconds(t1, t2);
  product.wind_s = seconds(t2, t3);
  return product;
}

}  // namespace probecal::flight
