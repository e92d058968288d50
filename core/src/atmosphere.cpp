#include "probecal/core/atmosphere.hpp"

#include <cmath>
#include <limits>

namespace probecal::atmosphere {

double SaturationVapourPressure(double temperature_k) {
  const double t = temperature_k;
  return std::exp(77.345 + 0.0057 * t - 7235.0 / t) / std::pow(t, 8.2);
}

double VapourPressure(double temperature_k, double rh_percent) {
  return rh_percent / 100.0 * SaturationVapourPressure(temperature_k);
}

double MoistAirDensity(double pressure_pa, double temperature_k, double rh_percent) {
  const double e = VapourPressure(temperature_k, rh_percent);
  return (pressure_pa - e) / (kGasConstantDryAir * temperature_k) +
         e / (kGasConstantWaterVapour * temperature_k);
}

double MachFromDynamicPressure(double q_pa, double static_pressure_pa) {
  constexpr double g = kHeatCapacityRatio;
  const double x = q_pa / static_pressure_pa;
  if (!(x > -1.0)) return std::numeric_limits<double>::quiet_NaN();
  // (1 + x)^k - 1 without cancellation at small q.
  const double m2 = 2.0 / (g - 1.0) * std::expm1((g - 1.0) / g * std::log1p(x));
  return std::copysign(std::sqrt(std::abs(m2)), m2);
}

double AirspeedFromDynamicPressure(double q_pa, double static_pressure_pa, double density) {
  if (!std::isfinite(static_pressure_pa)) {
    return std::copysign(std::sqrt(2.0 * std::abs(q_pa) / density), q_pa);
  }
  const double mach = MachFromDynamicPressure(q_pa, static_pressure_pa);
  return mach * std::sqrt(kHeatCapacityRatio * static_pressure_pa / density);
}

double DynamicPressureFromMach(double mach, double static_pressure_pa) {
  constexpr double g = kHeatCapacityRatio;
  return static_pressure_pa * std::expm1(g / (g - 1.0) * std::log1p(0.5 * (g - 1.0) * mach * mach));
}

double DynamicViscosity(double temperature_k) {
  constexpr double kMuRef = 1.716e-5;  // Pa s at 273.15 K
  constexpr double kTRef = 273.15;
  constexpr double kSutherland = 110.4;
  return kMuRef * std::pow(temperature_k / kTRef, 1.5) * (kTRef + kSutherland) /
         (temperature_k + kSutherland);
}

double ReynoldsNumber(double density, double speed, double length_m, double temperature_k) {
  return density * speed * length_m / DynamicViscosity(temperature_k);
}

}  // namespace probecal::atmosphere
