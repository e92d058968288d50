// Paper 001 Eqs. 13-16 with unit checks (thermodynamics.hpp).
#include "probecal/core/thermodynamics.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "probecal/core/atmosphere.hpp"

namespace probecal::thermodynamics {
namespace {

Status Bad(const char* format, double v) {
  char text[240];
  std::snprintf(text, sizeof text, format, v);
  return MakeError(ErrorCode::kInvalidArgument, text);
}

}  // namespace

Status CheckTemperatureK(double t) {
  if (!std::isfinite(t)) return Bad("temperature %g is not a number", t);
  if (t >= -60.0 && t < 60.0) {
    return Bad("temperature %g looks like degrees Celsius; the formulas want kelvin", t);
  }
  if (t < 180.0 || t > 340.0) return Bad("temperature %g K is outside 180-340 K", t);
  return {};
}

Status CheckPressurePa(double p) {
  if (!std::isfinite(p)) return Bad("pressure %g is not a number", p);
  if (p >= 100.0 && p <= 1100.0) return Bad("pressure %g looks like hPa; the formulas want Pa", p);
  if (p >= 10.0 && p <= 110.0) return Bad("pressure %g looks like kPa; the formulas want Pa", p);
  if (p < 10000.0 || p > 110000.0) return Bad("pressure %g Pa is outside 10-110 kPa", p);
  return {};
}

Status CheckRelativeHumidityPct(double rh) {
  if (!std::isfinite(rh)) return Bad("relative humidity %g is not a number", rh);
  if (rh < 0.0 || rh > 103.0) return Bad("relative humidity %g %% is outside 0-100 %%", rh);
  return {};
}

Result<double> PotentialTemperatureK(double t_k, double p_pa) {
  if (auto ok = CheckTemperatureK(t_k); !ok) return std::unexpected(ok.error());
  if (auto ok = CheckPressurePa(p_pa); !ok) return std::unexpected(ok.error());
  return t_k * std::pow(kReferencePressurePa / p_pa, kPoissonExponent);
}

Result<double> VapourPressurePa(double t_k, double rh_pct) {
  if (auto ok = CheckTemperatureK(t_k); !ok) return std::unexpected(ok.error());
  if (auto ok = CheckRelativeHumidityPct(rh_pct); !ok) return std::unexpected(ok.error());
  return atmosphere::VapourPressure(t_k, rh_pct);
}

Result<double> MixingRatio(double p_pa, double pv) {
  if (auto ok = CheckPressurePa(p_pa); !ok) return std::unexpected(ok.error());
  if (!(pv >= 0.0 && pv < 0.5 * p_pa)) {
    return std::unexpected(
        Bad("vapour pressure %g Pa is not between 0 and half the pressure", pv).error());
  }
  return kEpsilon * pv / (p_pa - pv);
}

Result<double> VirtualPotentialTemperatureK(double t_k, double p_pa, double rh_pct) {
  auto theta = PotentialTemperatureK(t_k, p_pa);
  if (!theta) return theta;
  auto pv = VapourPressurePa(t_k, rh_pct);
  if (!pv) return pv;
  auto r = MixingRatio(p_pa, *pv);
  if (!r) return r;
  return (1.0 + 0.61 * *r) * *theta;
}

Result<ThermodynamicSeries> ComputeThermodynamics(std::span<const double> t,
                                                  std::span<const double> p,
                                                  std::span<const double> rh) {
  if (t.size() != p.size() || t.size() != rh.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "thermodynamics: temperature, pressure and humidity series differ in length");
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ThermodynamicSeries out;
  const std::size_t n = t.size();
  out.potential_temperature_k.assign(n, kNaN);
  out.virtual_potential_temperature_k.assign(n, kNaN);
  out.vapour_pressure_pa.assign(n, kNaN);
  out.mixing_ratio.assign(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(t[i]) || std::isnan(p[i])) continue;
    const auto at = [&](const Error& e) {
      return MakeError(e.code, "thermodynamics: sample " + std::to_string(i) + ": " + e.message);
    };
    auto theta = PotentialTemperatureK(t[i], p[i]);
    if (!theta) return at(theta.error());
    out.potential_temperature_k[i] = *theta;
    if (std::isnan(rh[i])) continue;
    auto thv = VirtualPotentialTemperatureK(t[i], p[i], rh[i]);
    if (!thv) return at(thv.error());
    out.virtual_potential_temperature_k[i] = *thv;
    out.vapour_pressure_pa[i] = atmosphere::VapourPressure(t[i], rh[i]);
    out.mixing_ratio[i] = kEpsilon * out.vapour_pressure_pa[i] / (p[i] - out.vapour_pressure_pa[i]);
  }
  return out;
}

}  // namespace probecal::thermodynamics
