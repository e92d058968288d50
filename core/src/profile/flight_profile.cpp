// The boundary-layer product of a flight (flight_profile.hpp).
#include "probecal/core/profile/flight_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "probecal/core/thermodynamics.hpp"

namespace probecal::profile {
namespace {

double FromDirection(double east, double north) {
  const double d = std::atan2(-east, -north) * 180.0 / std::numbers::pi;
  return d < 0.0 ? d + 360.0 : d;
}

}  // namespace

Result<FlightProfile> ComputeFlightProfile(const flight::WindSeries& wind, double rate_hz,
                                           const std::vector<Level>& levels,
                                           const LevelStatisticsOptions& options,
                                           double same_altitude_m) {
  FlightProfile out;
  thermodynamics::ThermodynamicSeries thermo;
  const bool ptu = wind.air_temperature_k.size() == wind.size() &&
                   wind.air_pressure_pa.size() == wind.size() &&
                   wind.relative_humidity_pct.size() == wind.size() &&
                   std::any_of(wind.air_temperature_k.begin(), wind.air_temperature_k.end(),
                               [](double v) { return std::isfinite(v); });
  if (ptu) {
    auto t = thermodynamics::ComputeThermodynamics(wind.air_temperature_k, wind.air_pressure_pa,
                                                   wind.relative_humidity_pct);
    if (!t) return std::unexpected(t.error());
    thermo = std::move(*t);
    out.notes.emplace_back(
        "humidity from the PTU sonde (iMet-XQ: capacitive sensor, response time of seconds, "
        "longer in the cold): level means are sound, humidity and theta_v variances are "
        "underestimated");
  } else {
    out.notes.emplace_back("no PTU samples: theta_v and mixing ratio are not available");
  }
  ThermoOnWind on;
  if (ptu) {
    on.theta_v_k = thermo.virtual_potential_temperature_k;
    on.mixing_ratio = thermo.mixing_ratio;
  }
  for (const Level& level : levels) {
    auto s = ComputeLevelStatistics(wind, level, rate_hz, on, options);
    if (!s) return std::unexpected(s.error());
    out.levels.push_back(std::move(*s));
  }
  out.trend = TrendOverVisits(out.levels, same_altitude_m);
  return out;
}

WindSpread SpreadOf(const ReynoldsStress& stress, double speed_mps) {
  WindSpread s;
  s.speed_sd_mps = std::sqrt(std::max(0.0, stress.u1u1));
  s.direction_sd_deg =
      std::atan2(std::sqrt(std::max(0.0, stress.u2u2)), speed_mps) * 180.0 / std::numbers::pi;
  return s;
}

LevelWind SummariseLevelWind(const flight::WindSeries& wind, const LevelStatistics& s) {
  LevelWind w;
  w.altitude_m = s.level.altitude_mean_m;
  w.altitude_sd_m = s.level.altitude_sd_m;
  w.speed_mps = s.speed_mps;
  w.from_direction_deg = s.from_direction_deg;
  const WindSpread spread = SpreadOf(s.stress, s.speed_mps);
  w.speed_sd_mps = spread.speed_sd_mps;
  w.direction_sd_deg = spread.direction_sd_deg;
  double airspeed = 0.0, count = 0.0;
  const std::size_t end = std::min(s.level.end, wind.airspeed_mps.size());
  for (std::size_t i = s.level.begin; i < end; ++i) {
    if (std::isfinite(wind.airspeed_mps[i])) airspeed += wind.airspeed_mps[i], count += 1.0;
  }
  const double n = static_cast<double>(s.samples);
  double independent = n;
  if (count > 0.0 && airspeed > 0.0 && std::isfinite(s.integral_length_m) &&
      s.integral_length_m > 0.0) {
    const double integral_time_s = s.integral_length_m / (airspeed / count);
    independent = s.level.duration_s() / (2.0 * integral_time_s);
  }
  w.independent_samples = std::clamp(independent, 1.0, std::max(1.0, n));
  const double root = std::sqrt(w.independent_samples);
  w.speed_sem_mps = w.speed_sd_mps / root;
  w.direction_sem_deg = w.direction_sd_deg / root;
  return w;
}

Result<std::vector<ReferenceInterval>> ReferenceIntervals(const flight::SonicSeries& sonic,
                                                          double interval_s) {
  if (!(interval_s > 0.0) || sonic.size() < 10) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "reference intervals: interval_s > 0 and at least 10 sonic samples");
  }
  const auto& t = sonic.time_unix_s;
  const double rate = static_cast<double>(t.size() - 1) / (t.back() - t.front());
  std::vector<ReferenceInterval> out;
  std::size_t begin = 0;
  for (double start = t.front(); start < t.back(); start += interval_s) {
    while (begin < t.size() && t[begin] < start) ++begin;
    std::size_t end = begin;
    while (end < t.size() && t[end] < start + interval_s) ++end;
    const std::size_t n = end - begin;
    if (static_cast<double>(n) < 0.5 * interval_s * rate) continue;
    const auto part = [&](const std::vector<double>& v) { return std::span(v).subspan(begin, n); };
    auto stress = ComputeReynoldsStress(part(sonic.u), part(sonic.v), part(sonic.w));
    if (!stress) continue;
    ReferenceInterval r;
    r.t0_unix_s = start;
    r.t1_unix_s = start + interval_s;
    r.samples = n;
    r.stress = *stress;
    double me = 0.0, mn = 0.0, c = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      if (!std::isfinite(sonic.u[i] + sonic.v[i])) continue;
      me += sonic.u[i];
      mn += sonic.v[i];
      c += 1.0;
    }
    r.speed_mps = std::hypot(me / c, mn / c);
    r.from_direction_deg = FromDirection(me / c, mn / c);
    out.push_back(r);
  }
  if (out.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "reference intervals: no interval holds half its samples");
  }
  return out;
}

std::vector<LevelAgreement> CompareAircraft(const FlightProfile& a, const FlightProfile& b,
                                            double max_dz) {
  std::vector<LevelAgreement> out;
  for (const auto& x : a.levels) {
    if (x.level.kind != LevelKind::kLoiter) continue;
    for (const auto& y : b.levels) {
      if (y.level.kind != LevelKind::kLoiter) continue;
      if (std::abs(x.level.altitude_mean_m - y.level.altitude_mean_m) > max_dz) continue;
      LevelAgreement g;
      g.altitude_a_m = x.level.altitude_mean_m;
      g.altitude_b_m = y.level.altitude_mean_m;
      g.speed_difference_mps = y.speed_mps - x.speed_mps;
      double d = std::fmod(y.from_direction_deg - x.from_direction_deg + 540.0, 360.0) - 180.0;
      g.direction_difference_deg = d;
      g.tke_difference_m2_s2 = y.tke_m2_s2 - x.tke_m2_s2;
      g.time_offset_s = 0.5 * (y.level.t0_s + y.level.t1_s - x.level.t0_s - x.level.t1_s);
      out.push_back(g);
    }
  }
  return out;
}

}  // namespace probecal::profile
