// Statistics of a level (level_statistics.hpp).
#include "probecal/core/profile/level_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/signal/correlation.hpp"

namespace probecal::profile {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;

double FromDirection(double east, double north) {
  const double d = std::atan2(-east, -north) / kDeg;
  return d < 0.0 ? d + 360.0 : d;
}

// Mean and variance of the finite values of x[begin, end).
std::pair<double, double> MeanVariance(std::span<const double> x) {
  double s = 0.0, s2 = 0.0, n = 0.0;
  for (double v : x) {
    if (!std::isfinite(v)) continue;
    s += v;
    s2 += v * v;
    n += 1.0;
  }
  if (n < 2.0) return {kNaN, kNaN};
  const double m = s / n;
  return {m, std::max(0.0, s2 / n - m * m)};
}

}  // namespace

double ReynoldsStress::Largest() const {
  double m = 0.0;
  for (double v : {u1u1, u2u2, u3u3, u1u2, u1u3, u2u3}) m = std::max(m, std::abs(v));
  return m;
}

Status LevelStatisticsOptions::Validate() const {
  if (!(inertial_lo_hz > 0.0 && inertial_hi_hz > inertial_lo_hz) || !(segment_s > 0.0) ||
      bins_per_decade < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "level statistics: 0 < inertial_lo_hz < inertial_hi_hz, segment_s > 0, "
                     "bins_per_decade >= 1");
  }
  return {};
}

Result<ReynoldsStress> ComputeReynoldsStress(std::span<const double> east,
                                             std::span<const double> north,
                                             std::span<const double> up) {
  if (east.size() != north.size() || east.size() != up.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "Reynolds stress: series differ in length");
  }
  double me = 0.0, mn = 0.0, mu = 0.0, n = 0.0;
  for (std::size_t i = 0; i < east.size(); ++i) {
    if (!std::isfinite(east[i] + north[i] + up[i])) continue;
    me += east[i];
    mn += north[i];
    mu += up[i];
    n += 1.0;
  }
  if (n < 10.0) {
    return MakeError(ErrorCode::kInvalidArgument, "Reynolds stress: fewer than 10 valid samples");
  }
  me /= n;
  mn /= n;
  mu /= n;
  const double a = std::atan2(mn, me), c = std::cos(a), s = std::sin(a);
  ReynoldsStress r;
  for (std::size_t i = 0; i < east.size(); ++i) {
    if (!std::isfinite(east[i] + north[i] + up[i])) continue;
    const double e = east[i] - me, no = north[i] - mn;
    const double u1 = e * c + no * s, u2 = -e * s + no * c, u3 = up[i] - mu;
    r.u1u1 += u1 * u1;
    r.u2u2 += u2 * u2;
    r.u3u3 += u3 * u3;
    r.u1u2 += u1 * u2;
    r.u1u3 += u1 * u3;
    r.u2u3 += u2 * u3;
  }
  for (double* v : {&r.u1u1, &r.u2u2, &r.u3u3, &r.u1u2, &r.u1u3, &r.u2u3}) *v /= n;
  return r;
}

Result<LevelStatistics> ComputeLevelStatistics(const flight::WindSeries& wind, const Level& level,
                                               double rate, const ThermoOnWind& thermo,
                                               const LevelStatisticsOptions& o) {
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  if (!(level.end > level.begin && level.end <= wind.size()) || !(rate > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "level statistics: the level is not in the wind");
  }
  const std::size_t b = level.begin, m = level.end - level.begin;
  // A column of the level (empty when the series lacks it).
  const auto part = [&](const std::vector<double>& v) {
    return v.size() == wind.size() ? std::span(v).subspan(b, m) : std::span<const double>();
  };
  auto stress = ComputeReynoldsStress(part(wind.eastward), part(wind.northward), part(wind.upward));
  if (!stress) return std::unexpected(stress.error());
  LevelStatistics out;
  out.level = level;
  out.stress = *stress;
  out.tke_m2_s2 = stress->Tke();
  double me = 0.0, mn = 0.0, mu = 0.0, n = 0.0, airspeed = 0.0, na = 0.0;
  for (std::size_t i = b; i < level.end; ++i) {
    if (!std::isfinite(wind.eastward[i] + wind.northward[i] + wind.upward[i])) continue;
    me += wind.eastward[i];
    mn += wind.northward[i];
    mu += wind.upward[i];
    n += 1.0;
    if (i < wind.airspeed_mps.size() && std::isfinite(wind.airspeed_mps[i])) {
      airspeed += wind.airspeed_mps[i];
      na += 1.0;
    }
  }
  out.samples = static_cast<std::size_t>(n);
  me /= n;
  mn /= n;
  out.mean_up_mps = mu / n;
  out.speed_mps = std::hypot(me, mn);
  out.from_direction_deg = FromDirection(me, mn);
  airspeed = na > 0.0 ? airspeed / na : kNaN;
  // The fluctuations in the mean-wind frame (NaN kept for the spectra, 0 for the correlation).
  const double a = std::atan2(mn, me), c = std::cos(a), s = std::sin(a);
  std::array<std::vector<double>, 3> u;
  for (auto& v : u) v.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double e = wind.eastward[b + j] - me, no = wind.northward[b + j] - mn;
    u[0][j] = e * c + no * s;
    u[1][j] = -e * s + no * c;
    u[2][j] = wind.upward[b + j] - out.mean_up_mps;
  }
  std::vector<double> u1 = u[0];
  for (double& v : u1) v = std::isfinite(v) ? v : 0.0;
  signal::IntegralTimeOptions integral;
  integral.max_lag = static_cast<std::size_t>(60.0 * rate);
  integral.remove_mean = false;  // u1 is the fluctuation about the level's mean
  out.integral_length_m = signal::IntegralTimeScale(u1, rate, integral) * airspeed;
  // Eq. 17: eta = (nu^2 / (15 <(dU1/dx1)^2>))^(1/4), x1 along the path at the airspeed.
  double t_k = 288.15, p_pa = 101325.0;
  if (const auto [mt, vt] = MeanVariance(part(wind.air_temperature_k)); std::isfinite(mt)) {
    t_k = mt;
  }
  if (const auto [mp, vp] = MeanVariance(part(wind.air_pressure_pa)); std::isfinite(mp)) p_pa = mp;
  const double nu = atmosphere::DynamicViscosity(t_k) / atmosphere::MoistAirDensity(p_pa, t_k, 0.0);
  double g2 = 0.0, ng = 0.0;
  for (std::size_t j = 1; j < m; ++j) {
    const double as = wind.airspeed_mps.size() == wind.size() ? wind.airspeed_mps[b + j] : kNaN;
    const double d = (u[0][j] - u[0][j - 1]) * rate / as;
    if (!std::isfinite(d)) continue;
    g2 += d * d;
    ng += 1.0;
  }
  out.kolmogorov_m = ng > 0.0 && g2 > 0.0 ? std::pow(nu * nu / (15.0 * g2 / ng), 0.25) : kNaN;
  // Thermodynamics.
  out.theta_v_mean_k = out.theta_v_variance_k2 = out.mixing_ratio_mean = kNaN;
  if (thermo.theta_v_k.size() == wind.size()) {
    const auto [mt, vt] = MeanVariance(thermo.theta_v_k.subspan(b, m));
    out.theta_v_mean_k = mt;
    out.theta_v_variance_k2 = vt;
  }
  if (thermo.mixing_ratio.size() == wind.size()) {
    out.mixing_ratio_mean = MeanVariance(thermo.mixing_ratio.subspan(b, m)).first;
  }
  // Spectra.
  signal::WelchOptions wo;
  wo.segment_length = std::min(m, static_cast<std::size_t>(o.segment_s * rate));
  for (int k = 0; k < 3; ++k) {
    out.spectral_slope[static_cast<std::size_t>(k)] = kNaN;
    auto psd = signal::WelchPsd(u[static_cast<std::size_t>(k)], rate, wo);
    if (!psd) continue;
    auto binned = signal::LogBinSpectrum(*psd, o.bins_per_decade);
    if (!binned) continue;
    if (auto fit = signal::FitSpectralSlope(*binned, o.inertial_lo_hz, o.inertial_hi_hz)) {
      out.spectral_slope[static_cast<std::size_t>(k)] = fit->slope;
    }
    out.spectra[static_cast<std::size_t>(k)] = std::move(*binned);
  }
  return out;
}

std::vector<AltitudeTrend> TrendOverVisits(const std::vector<LevelStatistics>& levels,
                                           double same_altitude_m) {
  std::vector<AltitudeTrend> out;
  std::vector<std::array<double, 2>> wind;  // summed mean-wind vectors per altitude
  for (const auto& l : levels) {
    if (l.level.kind != LevelKind::kLoiter) continue;
    std::size_t k = 0;
    while (k < out.size() && std::abs(out[k].altitude_m / out[k].visits - l.level.altitude_mean_m) >
                                 same_altitude_m) {
      ++k;
    }
    if (k == out.size()) {
      out.push_back({});
      wind.push_back({0.0, 0.0});
    }
    AltitudeTrend& t = out[k];
    const double a = (270.0 - l.from_direction_deg) * kDeg;  // towards, math angle
    wind[k][0] += l.speed_mps * std::cos(a);
    wind[k][1] += l.speed_mps * std::sin(a);
    t.altitude_m += l.level.altitude_mean_m;
    t.tke_m2_s2 += l.tke_m2_s2;
    t.theta_v_mean_k += l.theta_v_mean_k;
    ++t.visits;
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    AltitudeTrend& t = out[k];
    const double v = t.visits;
    t.altitude_m /= v;
    t.tke_m2_s2 /= v;
    t.theta_v_mean_k /= v;
    t.speed_mps = std::hypot(wind[k][0], wind[k][1]) / v;
    t.from_direction_deg = FromDirection(wind[k][0] / v, wind[k][1] / v);
  }
  std::sort(out.begin(), out.end(), [](const AltitudeTrend& x, const AltitudeTrend& y) {
    return x.altitude_m < y.altitude_m;
  });
  return out;
}

}  // namespace probecal::profile
