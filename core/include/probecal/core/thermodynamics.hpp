// Thermodynamics of the PTU sensor's samples (paper 001 Eqs. 13-16; REFERENCE: T in K, P in Pa,
// the vapour pressure in Pa): potential temperature, vapour pressure, mixing ratio and virtual
// potential temperature. Units are checked, not guessed: a temperature that is plausible only
// in degrees Celsius, a pressure that is plausible only in hPa or kPa, or a humidity outside
// 0-100 % (a fraction would be the common mistake) is an error naming the value.
#pragma once

#include <span>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::thermodynamics {

inline constexpr double kReferencePressurePa = 100000.0;
inline constexpr double kPoissonExponent = 0.286;  // R_d / c_p, Eq. 14
inline constexpr double kEpsilon = 0.622;          // R_d / R_v, Eq. 15

// Checks of one sample's units (plausible in the boundary layer: 180-340 K, 10-110 kPa, RH
// 0-100 % with 3 % of sensor overshoot allowed).
Status CheckTemperatureK(double t_k);
Status CheckPressurePa(double p_pa);
Status CheckRelativeHumidityPct(double rh_pct);

Result<double> PotentialTemperatureK(double t_k, double p_pa);       // Eq. 14
Result<double> VapourPressurePa(double t_k, double rh_pct);          // Eq. 16
Result<double> MixingRatio(double p_pa, double vapour_pressure_pa);  // Eq. 15, kg/kg
Result<double> VirtualPotentialTemperatureK(double t_k, double p_pa, double rh_pct);  // Eq. 13

// The series of a PTU stream (NaN samples stay NaN; the first sample with wrong units is an
// error naming its index).
struct ThermodynamicSeries {
  std::vector<double> potential_temperature_k, virtual_potential_temperature_k;
  std::vector<double> vapour_pressure_pa, mixing_ratio;
};
Result<ThermodynamicSeries> ComputeThermodynamics(std::span<const double> t_k,
                                                  std::span<const double> p_pa,
                                                  std::span<const double> rh_pct);

}  // namespace probecal::thermodynamics
