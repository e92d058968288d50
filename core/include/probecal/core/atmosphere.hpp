// Air properties needed to turn a dynamic pressure into a speed: moist-air density, the
// compressible (isentropic, subsonic) airspeed and Mach number, viscosity and Reynolds number.
// SI throughout: pressures in Pa, temperatures in K, relative humidity in percent.
#pragma once

namespace probecal::atmosphere {

inline constexpr double kGasConstantDryAir = 287.058;       // J/(kg K)
inline constexpr double kGasConstantWaterVapour = 461.495;  // J/(kg K)
inline constexpr double kHeatCapacityRatio = 1.4;

// Saturation vapour pressure over water, paper 001 Eq. 16 (T in K, result in Pa).
double SaturationVapourPressure(double temperature_k);

// Partial pressure of water vapour (Pa) at relative humidity rh_percent.
double VapourPressure(double temperature_k, double rh_percent);

// rho = (p - e) / (R_d T) + e / (R_v T).
double MoistAirDensity(double pressure_pa, double temperature_k, double rh_percent);

// Subsonic isentropic flow: M^2 = 2/(g-1) * ((q/p + 1)^((g-1)/g) - 1).
double MachFromDynamicPressure(double q_pa, double static_pressure_pa);

// |U| = M * a with a^2 = g p / rho: the compressible counterpart of sqrt(2 q / rho), to which it
// tends for q << p. With static_pressure_pa not finite it falls back to sqrt(2 q / rho).
double AirspeedFromDynamicPressure(double q_pa, double static_pressure_pa, double density);

// Impact pressure of a flow at Mach number `mach` (inverse of MachFromDynamicPressure).
double DynamicPressureFromMach(double mach, double static_pressure_pa);

// Sutherland's law for air (Pa s).
double DynamicViscosity(double temperature_k);

double ReynoldsNumber(double density, double speed, double length_m, double temperature_k);

}  // namespace probecal::atmosphere
