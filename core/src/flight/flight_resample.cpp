// Resampling of the streams onto the output time base (flight_internal.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "flight_internal.hpp"
#include "probecal/core/dataflash/gps_time.hpp"
#include "probecal/core/signal/resample.hpp"

namespace probecal::flight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The stream times of the reference times t.
std::vector<double> StreamTimes(std::span<const double> t, const ClockOffset& clock,
                                double plus = 0.0) {
  const LinearClock line = clock.Clock();
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = line.Inverse(t[i]) + plus;
  return out;
}

Status Into(std::span<const double> t, std::span<const double> x, std::span<const double> at,
            double max_gap_s, std::vector<double>& out) {
  out.assign(at.size(), kNaN);
  if (x.size() != t.size() || t.size() < 2) return {};
  signal::ResampleOptions o;
  o.max_gap_s = max_gap_s;
  return signal::ResampleCubicInto(t, x, at, o, out);
}

}  // namespace

double GpsToUnix(double gps_s) {
  return gps_s + dataflash::kGpsEpochUnixS - dataflash::GpsLeapSecondsAtGps(gps_s);
}

Result<std::vector<double>> ProbeAirspeed(const AlignedFlight& a, std::span<const double> grid,
                                          const ProbeCalibration& calibration) {
  PressureSeries p;
  p.centre = a.centre;
  p.right = a.right;
  p.left = a.left;
  p.down = a.down;
  p.up = a.up;
  if (a.reference_pa.size() == a.centre.size()) p.reference_pressure = a.reference_pa;
  if (p.size() != grid.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "probe_daq: pressure grid size mismatch");
  }
  auto flow = ApplyCalibration(calibration, p);
  if (!flow) return std::unexpected(flow.error());
  return std::move(flow->speed);
}

Status ResampleIns(const InsSeries& ins, const ClockOffset& clock, AlignedFlight& a) {
  const std::vector<double> t = StreamTimes(a.time_s, clock);
  constexpr double kGap = 0.5;
  const std::pair<const std::vector<double>*, std::vector<double>*> channels[] = {
      {&ins.pitch_deg, &a.pitch_deg},
      {&ins.roll_deg, &a.roll_deg},
      {&ins.p_rad_s, &a.p_rad_s},
      {&ins.q_rad_s, &a.q_rad_s},
      {&ins.r_rad_s, &a.r_rad_s},
      {&ins.lat_deg, &a.lat_deg},
      {&ins.lon_deg, &a.lon_deg},
      {&ins.alt_m, &a.alt_m},
      {&ins.vn, &a.vn},
      {&ins.ve, &a.ve},
      {&ins.vd, &a.vd}};
  for (const auto& [in, out] : channels) {
    if (auto ok = Into(ins.time_s, *in, t, kGap, *out); !ok) {
      Error e = ok.error();
      e.message = "ins: " + e.message;
      return std::unexpected(e);
    }
  }
  signal::ResampleOptions o;
  o.max_gap_s = kGap;
  o.angle_range = signal::AngleRange::kZeroTo360;
  auto yaw = signal::ResampleCubicAngleDeg(ins.time_s, ins.yaw_deg, t, o);
  if (!yaw) return std::unexpected(yaw.error());
  a.yaw_deg = std::move(*yaw);
  return {};
}

Status ResamplePtu(const PtuSeries& ptu, const ClockOffset& clock, AlignedFlight& a) {
  const std::vector<double> t = StreamTimes(a.time_s, clock);
  constexpr double kGap = 5.0;  // the sonde logs once a second
  if (auto ok = Into(ptu.time_unix_s, ptu.pressure_pa, t, kGap, a.pressure_pa); !ok) return ok;
  if (auto ok = Into(ptu.time_unix_s, ptu.temperature_k, t, kGap, a.temperature_k); !ok) return ok;
  return Into(ptu.time_unix_s, ptu.relative_humidity_pct, t, kGap, a.relative_humidity_pct);
}

Status ProbePressuresAt(const AlignedFlight& a, const ClockOffset& clock, double delta_t_s,
                        std::array<std::vector<double>, 6>& holes) {
  const std::size_t m = a.centre.size();
  std::vector<double> grid(m);
  const double dt = 0.5 / a.output_rate_hz;
  for (std::size_t i = 0; i < m; ++i) grid[i] = a.probe_t0_s + static_cast<double>(i) * dt;
  const std::vector<double> t = StreamTimes(a.time_s, clock, delta_t_s);
  const std::vector<double>* in[] = {&a.centre, &a.right, &a.left, &a.down, &a.up, &a.reference_pa};
  for (int h = 0; h < 6; ++h) {
    if (h == 5 && a.reference_pa.size() != m) {
      holes[h].clear();
      continue;
    }
    if (auto ok = Into(grid, *in[h], t, 4.0 * dt, holes[h]); !ok) return ok;
  }
  return {};
}

}  // namespace probecal::flight
